"""The mutation test on real data: the tables a `.test` run simulated, with the cells each result
claim reads moved across each decision boundary of its rule, must give the rule's verdicts; so every
result claim's real verdict flips when its real cells cross a boundary (tests/science/audit/test_verdicts.py does
the same on synthetic tables)."""

import pytest

import helpers_pipeline as hp
from helpers_probes import MARGINS, probe_tables
from pdnstudy import audit as A
from pdnstudy.config import variant_config
from pdnstudy.io import read_csv
from pdnstudy_workflow.keys import stage_keys
from pdnstudy_workflow.layout import audit_table_paths


@pytest.fixture(scope="module")
def real_tables(completed_run):
    """The audited tables of the cached .test run (through the ``completed_run`` fixture: slow tier)."""
    root = completed_run
    keys = stage_keys(variant_config(hp.run_config(), "default"))
    return {k: read_csv(root / p) for k, p in audit_table_paths(keys).items()}


def test_every_result_claim_flips_on_the_real_tables(real_tables):
    claims = [c for c in A.load_claims(hp.REPO / "data" / "claims.yaml")
              if c["kind"] == "result" and c["check"] != "not_checkable"]
    assert len(claims) > 80
    real = A.run_audit(claims, real_tables, MARGINS).set_index("claim_id")
    for c in claims:
        cases = probe_tables(c, real_tables)
        got = [A.audit_claim(c, t, MARGINS)["verdict"] for t, _ in cases]
        want = [v for _, v in cases]
        assert got == want, (c["id"], got, want)
        assert any(v != real.loc[c["id"], "verdict"] for v in got), c["id"]  # the real verdict can flip
        # the probes change only the table the claim reads
        for t, _ in cases:
            changed = [k for k in t if not t[k].equals(real_tables[k])]
            assert set(changed) <= {c["quantity"]["table"], "paired"}, (c["id"], changed)
