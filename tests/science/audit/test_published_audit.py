"""The committed report's verdicts, from the committed files alone (no run): `reports/audit_inputs/` holds the
tables the default's audit read, whole. Every verdict of `reports/claims_audit.csv` is recomputed from them, and
every result claim's published verdict flips when its published cells cross a boundary of its rule (the
mutation test of tests/science/audit/test_audit_real.py, on what a reader of the repository has)."""

import math

import pandas as pd
import pytest

from helpers_probes import MARGINS, ROOT, probe_tables
from pdnstudy import audit as A
from pdnstudy.audit.causes import stand_in_axes, with_cause_evidence
from pdnstudy.audit.claims import TABLE_COLUMNS
from pdnstudy.audit.definitions import apply_definitions, claims_under
from pdnstudy.audit.draws import with_pooled
from pdnstudy.config import load_yaml
from pdnstudy.io import read_csv

REPORTS = ROOT / "reports"


@pytest.fixture(scope="module")
def published():
    definitions = load_yaml((ROOT / "config" / "config.yaml").read_text())["definitions"]
    folder = REPORTS / "audit_inputs"
    assert sorted(p.stem for p in folder.glob("*.csv")) == sorted(TABLE_COLUMNS), "reports/audit_inputs/ is not whole"
    tables = apply_definitions({p.stem: read_csv(p) for p in folder.glob("*.csv")}, definitions)
    claims = claims_under(A.load_claims(ROOT / "data" / "claims.yaml"), definitions)
    return claims, tables, pd.read_csv(REPORTS / "claims_audit.csv", keep_default_na=False, na_values=[""])


def _as_published(audit, claims):
    """As the tables rule makes it: the verdicts that move between the committed draws decided on their pooled
    evidence (pdnstudy.audit.draws), the causes on the committed evidence (pdnstudy.audit.causes)."""
    t = REPORTS / "tables"
    audit = with_pooled(audit, read_csv(t / "draws.csv"), claims)
    ran = "Not run for this report" not in (REPORTS / "readings.md").read_text()   # the reading space's evidence
    optional = {n: read_csv(t / f"{n}.csv") for n in ("claim_robustness", "axis_reach") if ran}
    space = load_yaml((ROOT / "data" / "readings.yaml").read_text())
    return with_cause_evidence(audit, sensitivity=read_csv(t / "sensitivity.csv"),
                               robustness=optional.get("claim_robustness"), axis_reach=optional.get("axis_reach"),
                               stand_in=stand_in_axes(space) if optional else {})


def test_every_published_verdict_is_recomputed_from_the_published_inputs(published):
    claims, tables, audit = published
    again = _as_published(A.run_audit(claims, tables, MARGINS), claims)
    assert list(again["claim_id"]) == list(audit["claim_id"])
    for col in ("verdict", "verdict_draw0", "family_verdict", "cause", "cause_evidence", "margin_source", "note"):
        bad = again.index[again[col].fillna("").astype(str) != audit[col].fillna("").astype(str)]
        assert bad.empty, (col, list(again.loc[bad, "claim_id"])[:5])
    for col in ("rel_diff", "margin", "stability", "family_stability"):
        for a, b, cid in zip(again[col], audit[col], again["claim_id"]):
            assert (math.isnan(a) and math.isnan(b)) or math.isclose(a, b, rel_tol=1e-9, abs_tol=1e-12), (cid, col)


def test_every_published_result_claim_flips_on_its_published_cells(published):
    claims, tables, audit = published
    results = [c for c in claims if c["kind"] == "result" and c["check"] != "not_checkable"]
    verdict = audit.set_index("claim_id")["verdict_draw0"]   # the verdict of the draw whose cells are published
    assert len(results) > 80
    for c in results:
        got = [(A.audit_claim(c, t, MARGINS)["verdict"], want) for t, want in probe_tables(c, tables)]
        assert all(g == w for g, w in got), (c["id"], got)
        assert any(g != verdict[c["id"]] for g, _ in got), c["id"]   # the published verdict can flip
