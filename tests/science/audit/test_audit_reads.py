"""What each comparison claim reads: claim -> (table, scenario, metric or column, comparator), reviewed
against the paper's sentence (the quote), and the claims file checked against it; and the families
of data/claims.yaml (a family's members read the same quantity)."""

from pathlib import Path

import pytest

from pdnstudy import audit as A
from pdnstudy.audit import verdicts as V

ROOT = Path(__file__).resolve().parents[3]

# Reviewed against Section 4.2/4.3: (table, scenario, metric/column, a, b) for "a is x % better than b";
# (table, scenario, metric/column, stated order) for rankings. mc1 = the paper's set-point, mcp = pooled.
PCT_READS = {
    "mc1_Ts1_pct": ("pairwise", "single", "Ts1_s", "PDN", "Tanh"),          # "56.1% improvement over ... (Tanh)"
    "mc1_Ts2_pct": ("pairwise", "single", "Ts2_s", "Tanh", "PDN"),          # "19.0% better than the worst (PDN)"
    "mc1_e2_pct": ("pairwise", "single", "e2_final_deg", "PD", "Tanh"),     # "32.8% reduction relative to Tanh"
    "mc1_ISE_pct": ("pairwise", "single", "ISE_deg2s", "Tanh", "PDN"),      # "about 8.2% better than PDN"
    "mc1_L2_pct": ("pairwise", "single", "ISE_over_T_deg2", "Tanh", "PDN"),
    "mcp_Ts1_pct": ("pairwise", "pooled", "Ts1_s", "PDN", "Tanh"),          # "56.2% over the worst (Tanh)"
    "mcp_Ts2_pct": ("pairwise", "pooled", "Ts2_s", "Tanh", "PDN"),          # "19.1% improvement over the worst (PDN)"
    "mcp_e2_pct": ("pairwise", "pooled", "e2_final_deg", "PDN", "Tanh"),    # "55.9% reduction ... (Tanh)"
    "mcp_ISE_pct": ("pairwise", "pooled", "ISE_deg2s", "Tanh", "PDN"),      # "each 9.3% better than the worst (PDN)"
    "mcp_L2_pct": ("pairwise", "pooled", "ISE_over_T_deg2", "Tanh", "PDN"),
}
RANKING_READS = {
    "mc1_q1_quickest_PD": ("pairwise", "single", "Ts1_s", {"best": "PD"}),
    "mc1_q2_poorer_Tanh": ("pairwise", "single", "e2_final_deg", {"worst": "Tanh"}),
    "mc1_Ts1_ranking": ("pairwise", "single", "Ts1_s", {"best": "PDN", "worst": "Tanh"}),
    "mc1_Ts2_ranking": ("pairwise", "single", "Ts2_s", {"best": "Tanh", "worst": "PDN"}),
    "mc1_e2_ranking": ("pairwise", "single", "e2_final_deg", {"best": "PD"}),
    "mc1_ISE_ranking": ("pairwise", "single", "ISE_deg2s", {"best": "Tanh"}),
    "mc1_L2_ranking": ("pairwise", "single", "ISE_over_T_deg2", {"best": "Tanh", "worst": "PDN"}),
    "mcp_Ts1_ranking": ("pairwise", "pooled", "Ts1_s", {"best": "PDN", "worst": "Tanh"}),
    "mcp_Ts2_ranking": ("pairwise", "pooled", "Ts2_s", {"best": "Tanh", "worst": "PDN"}),
    "mcp_e2_ranking": ("pairwise", "pooled", "e2_final_deg", {"best": "PDN", "worst": "Tanh"}),
    "mcp_ISE_ranking": ("pairwise", "pooled", "ISE_deg2s", {"best": "Tanh", "worst": "PDN"}),
    "mcp_L2_ranking": ("pairwise", "pooled", "ISE_over_T_deg2", {"best": "Tanh", "worst": "PDN"}),
    "mc1_q1_dispersion_PD": ("robustness", "single", "q1_band_sd_mean_deg", {"best": "PD"}),
    "mc1_q2_spread_Tanh": ("robustness", "single", "q2_band_sd_mean_deg", {"worst": "Tanh"}),
    "reg_L2_ranking": ("regulation", None, "L2_deg", ["Tanh", "PD", "PDN"]),
    "reg_tau1_lower_Tanh": ("regulation", None, "tau1_peak_Nm", {"best": "Tanh"}),
    "reg_tau2_lower_Tanh": ("regulation", None, "tau2_peak_Nm", {"best": "Tanh"}),
    "reg_Tanh_damped_q1": ("regulation", None, "qdot1_max_dps", {"best": "Tanh"}),
    "reg_tau1_Tanh_slower": ("regulation", None, "tau1_settle_s", {"worst": "Tanh"}),
    "dist_excursion_ranking": ("disturbance", None, "q2_min_deg", ["PD", "PDN", "Tanh"]),
    "dist_recovery_ranking": ("disturbance", None, "recovery_s", ["PD", "PDN", "Tanh"]),
    "trk_L2_ranking": ("tracking", None, "L2_deg", ["PDN", "Tanh", "PD"]),
    "trk_energy_ranking": ("tracking", None, "energy_J", ["PDN", "PD", "Tanh"]),
    "trk_Tanh_higher_speed_q1": ("tracking", None, "qdot1_max_dps", ["Tanh", "PDN"]),
    "trk_Tanh_higher_speed_q2": ("tracking", None, "qdot2_max_dps", ["Tanh", "PDN"]),
}


@pytest.fixture(scope="module")
def claims():
    return {c["id"]: c for c in A.load_claims(ROOT / "data" / "claims.yaml")}


def test_every_percentage_claim_reads_the_scenario_metric_and_comparator_of_its_text(claims):
    pct = {k for k, c in claims.items() if isinstance(c.get("quantity"), dict) and c["quantity"]["column"] == "pct"}
    assert pct == set(PCT_READS)
    for cid, (table, scenario, metric, a, b) in PCT_READS.items():
        q = claims[cid]["quantity"]
        assert (q["table"], q["where"]["scenario"], q["where"]["metric"], q["where"]["a"], q["where"]["b"]) == \
            (table, scenario, metric, a, b), cid
        assert b in claims[cid]["quote"], cid            # the comparator the sentence names
        assert {"mc1": "single", "mcp": "pooled"}[cid[:3]] == scenario, cid


def test_every_ranking_claim_reads_the_quantity_and_order_of_its_text(claims):
    ranking = {k for k, c in claims.items() if c["check"] == "ranking"}
    assert ranking == set(RANKING_READS)
    for cid, (table, scenario, column, order) in RANKING_READS.items():
        c = claims[cid]
        q = c["quantity"]
        read = q["where"]["metric"] if q["table"] == "pairwise" else q["column"]
        assert (q["table"], (q.get("where") or {}).get("scenario"), read, c["value"]) == \
            (table, scenario, column, order), cid


#: Families of one sentence the audit reads at the study's set-point and pooled over the set-points.
ONE_SENTENCE_AT_BOTH_SCENARIOS = {"all_settled"}


def test_family_members_read_one_quantity(claims):
    """A family's members share the scenario (pooled vs single never mixed, but for one sentence the audit
    reads at both: "reliability in realistic operating conditions", all_settled) and, for Monte Carlo
    values, the metric or its ISE/T twin (a probe reads its alternative reading)."""
    fams = {}
    for c in claims.values():
        if c["kind"] == "result":
            fams.setdefault(c.get("family", c["id"]), []).append(c)
    for fam, members in fams.items():
        scen = {(m["quantity"].get("where") or {}).get("scenario") for m in members
                if isinstance(m.get("quantity"), dict)}
        assert len(scen) <= 1 or fam in ONE_SENTENCE_AT_BOTH_SCENARIOS, fam
        assert any(m.get("role", "primary") == "primary" for m in members), fam
        metrics = {(m["quantity"].get("where") or {}).get("metric") for m in members  # a probe reads another reading
                   if isinstance(m.get("quantity"), dict) and m.get("role") != "probe"
                   and m["quantity"]["table"] in ("montecarlo_summary", "pairwise")}
        assert metrics <= {None, "ISE_deg2s", "ISE_over_T_deg2"} or len(metrics) == 1, (fam, metrics)
        stand = {m.get("stand_in") for m in members}
        assert len(stand) == 1, fam   # a family rests on a stand-in as a whole or not at all
        causes = [m["cause"] for m in members if m.get("cause")]
        assert len(causes) <= 1 and all(x.startswith(V.CAUSES) for x in causes), fam


def test_claims_on_unpublished_inputs_are_marked(claims):
    for cid, c in claims.items():
        if c["kind"] == "result" and cid.startswith("trk_"):
            assert c.get("stand_in") == "owl", cid
        if c["kind"] == "result" and cid.startswith("calib_"):
            assert c.get("stand_in") == "points", cid
