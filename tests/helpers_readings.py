"""Shared helpers of the reading-space tests (tests/science/readings/test_readings.py,
tests/science/readings/test_fit.py, tests/science/report/test_pages.py): toy spaces in the version-2 format (every
value says what the text does with it) and synthetic audits."""

from pathlib import Path

import pandas as pd

REP, PART, NOT, NC = "reproduced", "partly", "not reproduced", "not checkable"

#: the parts of config ``readings`` the report tables read.
SETTINGS = {"refute_level": 0.99, "robust_fraction": 0.9}


# ------------------------------------------------------------------ toy spaces
def value(i: int, s: dict, text: str | None = None) -> dict:
    """Value ``v<i>`` setting ``s``; the default states it, the others are allowed, unless ``text`` says."""
    return {"id": f"v{i}", "text": text or ("states" if i == 0 else "allows"), "reason": "a reason long enough",
            "set": s}


def axis(aid: str, *sets: dict, texts: dict | None = None) -> dict:
    """An axis of ``sets`` (value 0 the default); ``texts``: ``{value index: text}`` overrides."""
    texts = texts or {}
    return {"id": aid, "what": f"axis {aid}", "paper": {"section": "4", "quote": "a quote", "says": "silent"},
            "values": [value(i, s, texts.get(i)) for i, s in enumerate(sets)]}


def toy_space(cfg: dict, contradicts: dict | None = None) -> dict:
    """Three axes over real config keys (sd: 3 values, perturbed: 2, band: 3); value 0 is the default.
    ``contradicts``: ``{axis id: [value indices]}`` the text contradicts."""
    contradicts = contradicts or {}
    mc = cfg["montecarlo"]

    def t(aid):
        return {i: "contradicts" for i in contradicts.get(aid, ())}

    return {"version": 2, "checks": [], "axes": [
        axis("sd", {"montecarlo": {"rel_sd": mc["rel_sd"]}}, {"montecarlo": {"rel_sd": 0.025}},
             {"montecarlo": {"rel_sd": 0.075}}, texts=t("sd")),
        axis("perturbed", {"montecarlo": {"mode": "coefficients", "perturb": "all"}},
             {"montecarlo": {"mode": "physical", "perturb": "payload"}}, texts=t("perturbed")),
        axis("band", {"metrics": {"settling_band": 0.05}}, {"metrics": {"settling_band": 0.02}},
             {"metrics": {"settling_band": 0.1}}, texts=t("band")),
    ]}


def grid_space(sizes, contradicts: dict | None = None) -> dict:
    """Axes ``x0, x1, ...`` of ``sizes`` values over fake keys (no config behind them: for the search);
    ``contradicts``: ``{axis id: [value indices]}``."""
    contradicts = contradicts or {}
    return {"version": 2, "checks": [], "axes": [
        {"id": f"x{i}", "what": "w", "paper": {"section": "1", "quote": "q", "says": "silent"},
         "values": [{"id": f"v{k}", "reason": "r",
                     "text": "contradicts" if k in contradicts.get(f"x{i}", ()) else "allows",
                     "set": {"s": {f"x{i}": k}}} for k in range(n)]}
        for i, n in enumerate(sizes)]}


# ------------------------------------------------------------------ synthetic audits
def audit(verdicts: dict, kinds: dict | None = None, values: dict | None = None) -> pd.DataFrame:
    """``claim_id, verdict`` (and ``kind``, ``paper_value``, ``reproduced_value`` when given)."""
    rows = []
    for cid, v in verdicts.items():
        row = {"claim_id": cid, "verdict": v}
        if kinds is not None:
            row["kind"] = kinds.get(cid, "result")
        if values is not None and cid in values:
            row["paper_value"], row["reproduced_value"] = values[cid]
        rows.append(row)
    return pd.DataFrame(rows)


def full_audit(verdicts: dict, values: dict | None = None, families: dict | None = None,
               roles: dict | None = None) -> pd.DataFrame:
    """An audit with every column the fit and the family tables read: ``claim_id, kind, family, role,
    paper_value, reproduced_value, verdict, family_verdict``. A claim is its own family unless
    ``families`` says; ``values``: ``{claim_id: (paper_value, reproduced_value)}`` (else ``n/a``, NaN);
    the family verdict is the verdict of the family's first member."""
    values, families, roles = values or {}, families or {}, roles or {}
    rows = []
    for cid, v in verdicts.items():
        paper, ours = values.get(cid, ("n/a", float("nan")))
        rows.append({"claim_id": cid, "kind": "result", "family": families.get(cid, cid),
                     "role": roles.get(cid, "primary"), "paper_value": paper, "reproduced_value": ours,
                     "verdict": v})
    df = pd.DataFrame(rows)
    first = df.drop_duplicates("family").set_index("family")["verdict"]
    return df.assign(family_verdict=df["family"].map(first))


def audit_with_score(n: int) -> pd.DataFrame:
    """40 result claims, the first ``n`` reproduced (``count_score`` ``n``)."""
    return audit({f"c{i}": REP if i < n else NOT for i in range(40)})


def load_readings(path, cfg: dict, schema: dict, config_schema: dict | None = None) -> dict:
    """Read ``data/readings.yaml`` and validate it as the Snakefile does (``readings.validate_readings``)."""
    from pdnstudy.config import load_yaml
    from pdnstudy.readings import validate_readings

    space = load_yaml(Path(path).read_text())
    validate_readings(space, cfg, schema, config_schema)
    return space
