"""The independence of the headline's families (data/claims.yaml): a family lumps claims on one quantity of
one controller, and what the paper states once is counted once."""
from collections import defaultdict

import pytest

from helpers_probes import ROOT
from pdnstudy import audit as A

CLAIMS = A.load_claims(ROOT / "data" / "claims.yaml")
BY_ID = {c["id"]: c for c in CLAIMS}


def _subject(c):
    """(controller, quantity) a value claim reads: the controller, or for a percentage the one it improves."""
    q = c["quantity"]
    where = q.get("where") or {}
    return str(where.get("controller") or where.get("a")), str(where.get("metric") or q["column"])


def families():
    out = defaultdict(list)
    for c in CLAIMS:
        if c["kind"] == "result":
            out[c.get("family", c["id"])].append(c)
    return out


def test_a_family_lumps_one_quantity_of_one_controller():
    for fam, members in families().items():
        subjects = {_subject(c) for c in members if c["check"] == "value" and c.get("role", "primary") == "primary"}
        assert len(subjects) <= 1, (fam, subjects)


@pytest.mark.parametrize("ids", [
    ("mc1_all_settled", "mcp_all_settled"),        # one Discussion sentence
    ("reg_tau2_limit", "reg_tau2_peak_PDN"),       # one number: PDN's tau2 peak
    ("mc1_q1_quickest_PD", "mc1_Ts1_ranking"),     # the same PD-PDN pair of Ts1
    ("mc1_q2_poorer_Tanh", "mc1_e2_ranking"),      # the same e2 pairs
])
def test_what_the_paper_states_once_is_one_family(ids):
    assert len({BY_ID[i].get("family", i) for i in ids}) == 1, ids


def test_the_check_sees_a_family_of_two_controllers():
    members = [BY_ID["reg_tau2_peak_PD"], {**BY_ID["reg_tau2_peak_PDN"], "family": "reg_tau2_peak_PD"}]
    assert len({_subject(c) for c in members}) == 2
