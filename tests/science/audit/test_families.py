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
    """...or one number the paper prints once for several controllers ("stabilizes to tau_2 = 1.79 Nm",
    "about -20 to -25 degrees"): one number, one family."""
    for fam, members in families().items():
        prim = [c for c in members if c["check"] == "value" and c.get("role", "primary") == "primary"]
        subjects = {_subject(c) for c in prim}
        one_number = len({(str(c["value"]), c["quote"]) for c in prim}) == 1
        assert len(subjects) <= 1 or one_number, (fam, subjects)


@pytest.mark.parametrize("ids", [
    ("mc1_all_settled", "mcp_all_settled"),        # one Discussion sentence
    ("reg_tau2_limit", "reg_tau2_peak_PDN"),       # one number: PDN's tau2 peak
    ("mc1_q1_quickest_PD", "mc1_Ts1_ranking"),     # the same PD-PDN pair of Ts1
    ("mc1_q2_poorer_Tanh", "mc1_e2_ranking"),      # the same e2 pairs
])
def test_what_the_paper_states_once_is_one_family(ids):
    assert len({BY_ID[i].get("family", i) for i in ids}) == 1, ids


def test_one_number_printed_for_several_controllers_is_one_family_and_two_numbers_are_two():
    assert len({BY_ID[f"reg_tau2_final_{k}"]["family"] for k in ("PD", "PDN", "Tanh")}) == 1
    assert len({BY_ID[f"dist_q2_min_{k}"]["family"] for k in ("PD", "PDN", "Tanh")}) == 1
    assert BY_ID["reg_tau2_peak_PD"]["family"] != BY_ID["reg_tau2_peak_PDN"]["family"]   # 12.69 and 11.51 Nm
