"""The readings' stage jobs: each reading's stage records among the workflow's (``docs/reading_space.md``).

Each reading of ``data/readings.yaml`` is a partial config over the default
(``pdnstudy.readings.reading_config``); its stage records (``pdnstudy_workflow.keys.stage_records``)
join the workflow's records, so a stage whose inputs two readings (or a reading and the
default) share has one key and runs once. Functions over configs and records, and the reading of
the readings' audits back from their files (``read_row_audits``, ``load_space``) and each axis's factor of the
posterior (``axis_factors``, from the stages that read its keys); the rules live in ``workflow/rules/readings.smk``.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

import pandas as pd

from pdnstudy.checks import check_config
from pdnstudy.config import ConfigError, config_hash, deep_merge, load_yaml
from pdnstudy.readings.design import design
from pdnstudy.readings.posterior import DEFINITION_FACTOR, SHARED, factor_grid
from pdnstudy.readings.space import ReadingsError, axis_ids, leaf_paths, reading_config
from pdnstudy_workflow.keys import stage_records
from pdnstudy_workflow.registry import STAGES

READING_PREFIX = "reading:"  # readings' names among the variants (logs/variants.tsv)


def restrict_space(space: dict, axes: Sequence[str]) -> dict:
    """The space with only the axes ``axes`` (config ``readings.axes``; empty: every axis); a check's
    ``implies`` of an axis left out is dropped (the check still refutes). Reading ids depend only on
    non-default choices, so a reading keeps its id in the restricted space."""
    if not axes:
        return space
    unknown = sorted(set(axes) - set(axis_ids(space)))
    if unknown:
        raise ReadingsError(f"readings.axes: unknown axis id(s) {unknown}; known: {axis_ids(space)}")
    keep = set(axes)
    checks = [{k: v for k, v in c.items() if k != "implies" or v["axis"] in keep} for c in space["checks"]]
    return {**space, "axes": [a for a in space["axes"] if a["id"] in keep], "checks": checks}


def load_space(path, axes: Sequence[str]) -> dict:
    """``data/readings.yaml`` restricted to ``axes`` (config ``readings.axes``; see ``restrict_space``)."""
    return restrict_space(load_yaml(Path(path).read_text()), axes)


def read_row_audits(rows: Sequence[Mapping]) -> dict:
    """``{reading_id: audit}`` of the rows (``{"reading_id", "audit_key", ...}``), each audit read from
    ``results/audit/<key>/audit.csv`` after checking it against its manifest. ``paper_value`` stays text:
    its printed digits are the paper's precision (``fit.printed_number``)."""
    from pdnstudy_workflow.layout import stage_path
    from pdnstudy_workflow.verify import check_inputs

    paths = [stage_path("audit", r["audit_key"], "audit") for r in rows]
    for key in {r["audit_key"] for r in rows}:
        check_inputs(paths, {"audit": key})
    return {r["reading_id"]: pd.read_csv(p, dtype={"paper_value": str}) for r, p in zip(rows, paths, strict=True)}


def without_variants(cfg: dict) -> dict:
    """The config with no sensitivity variant: what a reading's own validity depends on."""
    return {**cfg, "sensitivity": {"run": [], "variants": {}}}


def reading_valid(cfg: dict, space: dict, reading: Mapping[str, int], schema: dict | None = None) -> bool:
    """Whether the reading's merged config passes ``check_config`` (its own config, not the variants')."""
    try:
        check_config(reading_config(without_variants(cfg), space, reading), schema)
    except ConfigError:
        return False
    return True


SEED_PREFIX = "seed"  # the seed replicates' reading ids: seed1, seed2, ...


def seed_rows(n: int) -> list[dict]:
    """The noise baseline: the default reading under ``n`` further Monte Carlo draws (role ``seed``, ids
    ``seed1`` ... ``seed<n>``, each overriding ``montecarlo.replicate``; ``pdnstudy.config.study_entropy``).
    The default's calibration, networks and deterministic experiments are shared; its Monte Carlo,
    statistics and audit run once per replicate."""
    return [{"reading_id": f"{SEED_PREFIX}{r}", "role": "seed", "reading": {},
             "overrides": {"montecarlo": {"replicate": r}}} for r in range(1, n + 1)]


def design_rows(cfg: dict, space: dict, schema: dict | None = None) -> list[dict]:
    """The design of the config: the default, every axis one at a time (the contradicted values as
    ``misreport``), the posterior's factor grid (``posterior.factor_grid`` over :func:`axis_factors`: each
    experiment's product of its plausible values), then the default's further Monte Carlo draws (``draws`` − 1
    seed replicates, :func:`seed_rows`; the audit's stability reads the same draws). A reading whose merged
    config fails ``check_config`` is left out. Known at parse time: no reading waits for another's audit."""
    def valid(reading: dict) -> bool:
        return reading_valid(cfg, space, reading, schema)

    grid = [r for readings in factor_grid(space, axis_factors(space)).values() for r in readings]
    return design(space, valid, grid=grid) + seed_rows(cfg["draws"] - 1)


def reading_records(cfg: dict, space: dict, rows: Sequence[Mapping]) -> dict[str, dict[str, dict]]:
    """``{reading_id: {stage: record}}`` of the readings ``rows`` (each ``{"reading_id", "reading"}``, and
    optional ``overrides``, a partial config merged last, as the seed replicates have)."""
    return {r["reading_id"]: stage_records(deep_merge(reading_config(cfg, space, r["reading"]),
                                                      r.get("overrides", {}))) for r in rows}


def added_stage_keys(records: Mapping[str, Mapping[str, Mapping]], baseline: str = "default") -> set:
    """The ``(stage, key)`` pairs the readings other than ``baseline`` need beyond the baseline's: each runs
    once (its jobs), however many readings share it."""
    base = {(s, rec["key"]) for s, rec in records[baseline].items()}
    return {(s, rec["key"]) for rid, r in records.items() if rid != baseline for s, rec in r.items()} - base


def reused_stage_fraction(records: Mapping[str, Mapping[str, Mapping]], baseline: str = "default") -> float:
    """The share of the other readings' (reading, stage) pairs that no job of their own serves:
    ``1 − len(added_stage_keys) / ((readings − 1) × stages)`` (0 with no other reading)."""
    pairs = sum(len(r) for rid, r in records.items() if rid != baseline)
    return 1.0 - len(added_stage_keys(records, baseline)) / pairs if pairs else 0.0


def design_key(cfg: dict, rows: Sequence[Mapping], records: Mapping[str, Mapping[str, Mapping]]) -> str:
    """The key of the reading-space stage: the readings (id → audit key) and the ``readings`` settings, so a
    change of either is a new folder."""
    return config_hash({"readings": {r["reading_id"]: records[r["reading_id"]]["audit"]["key"] for r in rows},
                        "settings": cfg["readings"]})


def json_reading(reading: Mapping[str, int]) -> dict[str, int]:
    """A reading as plain ints (JSON)."""
    return {k: int(v) for k, v in reading.items()}


#: The experiment stages of each factor (``pdnstudy.readings.posterior.FACTORS``).
FACTOR_STAGES = {"regulation": {"regulation"}, "montecarlo": {"montecarlo", "statistics"},
                 "disturbance": {"disturbance"}, "tracking": {"tracking"}}


def _stages_reading(key: str) -> set[str]:
    """The keyed stages whose config covers the dotted ``key`` (``registry.STAGES``)."""
    return {s for s, st in STAGES.items() for p in st.config
            if key == p or key.startswith(p + ".") or p.startswith(key + ".")}


def axis_factors(space: dict) -> dict[str, str]:
    """``{axis id: factor}`` (``pdnstudy.readings.posterior``): an axis setting an audited definition belongs to
    that definition's factor (``posterior.DEFINITION_FACTOR``); one whose keys only one experiment's stages read
    to that experiment; any other (read upstream of the experiments, or by several) is shared."""
    out = {}
    for a in space["axes"]:
        keys = {".".join(k) for v in a["values"] for k in leaf_paths(v["set"])}
        defs = {k.split(".", 1)[1] for k in keys if k.startswith("definitions.")}
        if defs:
            facs = {DEFINITION_FACTOR[d] for d in defs}
        else:
            stages = set().union(*(_stages_reading(k) for k in keys))
            facs = {f for f, st in FACTOR_STAGES.items() if stages and stages <= st} or {SHARED}
        out[a["id"]] = facs.pop() if len(facs) == 1 else SHARED
    return out


def load_likelihood(path) -> dict:
    """``data/likelihood.yaml``: its ``discrepancy`` checked (``likelihood.parse_discrepancy``), ``latents`` and
    ``checks`` as written. Raises ``ValueError`` naming the file."""
    from pdnstudy.readings.likelihood import parse_discrepancy

    doc = load_yaml(Path(path).read_text())
    missing = [k for k in ("discrepancy", "latents", "checks") if k not in (doc or {})]
    if missing:
        raise ValueError(f"{path}: missing {missing}")
    return {**doc, "discrepancy": parse_discrepancy(doc, str(path))}


def result_claims_table(audit: pd.DataFrame) -> pd.DataFrame:
    """``claim_id, family, factor`` of an audit's result claims (``posterior.claim_factor`` of their report
    category)."""
    from pdnstudy.plots.figures import experiment_of
    from pdnstudy.readings.audits import result_claims
    from pdnstudy.readings.posterior import claim_factor

    res = result_claims(audit)
    return pd.DataFrame({"claim_id": res["claim_id"].to_numpy(), "family": res["family"].to_numpy(),
                         "factor": [claim_factor(experiment_of(c)) for c in res["claim_id"]]})


def posterior_report(cfg: dict, space: dict, rows: Sequence[Mapping], audits: Mapping[str, pd.DataFrame],
                     claims_text: str, likelihood: Mapping, series, settings: Mapping) -> dict[str, pd.DataFrame]:
    """Every table of the reading space (``tables.PUBLISHED_TABLES``) from the readings' audits: the
    likelihood of each (``likelihood.member_loglik``), the reading tables, the posterior on the grid
    (``posterior.posterior_tables``; its synthetic papers drawn from ``SeedSequence(seed, spawn_key=(5,))``),
    the latents and predictive checks (``latents.latent_tables``, on the default's regulation ``series``), and
    ``verdict_under_pinned`` of the checked claims, and ``uninformative`` (the families no reading gives a number
    of, left out of the likelihood). ``settings``: config ``readings``. Raises ``ValueError``
    when a factor's axis moves a claim of another experiment (the factorisation would not hold)."""
    import numpy as np

    from pdnstudy.experiments.runs import control_laws
    from pdnstudy.readings import latents as LT
    from pdnstudy.readings import likelihood as L
    from pdnstudy.readings import posterior as P
    from pdnstudy.readings.tables import report_tables

    claims = load_yaml(claims_text)
    printed = L.printed_intervals(claims_text, claims)
    columns = L.claim_columns_of(claims)
    excluded = L.excluded_families(claims)
    h = cfg["simulation"]["sample_period_s"]
    members = {rid: L.member_loglik(a, printed, columns, likelihood["discrepancy"], excluded, h)
               for rid, a in audits.items()}
    factors = axis_factors(space)
    table = result_claims_table(audits["default"])
    broken = P.factorisation_violations(space, factors, rows, audits, dict(zip(table["claim_id"], table["factor"])))
    if broken:
        raise ValueError("the posterior's factorisation does not hold: " + "; ".join(broken))
    rng = np.random.default_rng(np.random.SeedSequence(int(cfg["seed"]), spawn_key=(P.POSTERIOR_STREAM,)))
    post = P.posterior_tables(space, factors, rows, audits, members, table, settings["posterior"], rng)
    scope = P.claim_scope(post["cells"], table)
    tables = report_tables(space, rows, audits, settings=settings, members=members, scope=scope)
    lat = LT.latent_tables(cfg, likelihood, printed, likelihood["discrepancy"], series, control_laws(cfg),
                           float(settings["posterior"]["credible"]))
    inside = dict(zip(lat["posterior_checks"]["check"], lat["posterior_checks"]["inside"]))
    pc = post["posterior_claims"]
    pc["verdict_under_pinned"] = pc["claim_id"].map(
        lambda c: ("reproduced" if inside[c] else "not reproduced") if c in inside else "")
    return {**tables, "posterior_axes": post["posterior_axes"], "posterior_claims": pc,
            "posterior_latent": lat["posterior_latent"], "posterior_checks": lat["posterior_checks"],
            "posterior_misfit": post["posterior_misfit"], "sbc": post["sbc"], "uninformative": post["uninformative"]}
