"""Causes with evidence (pdnstudy.audit.causes): a declared cause stays only with what supports it."""
import pandas as pd

from pdnstudy.audit.causes import stand_in_axes, with_cause_evidence


def _audit():
    rows = [  # claim, kind, verdict, family, family_verdict, cause, role
        ("a", "result", "not reproduced", "fa", "not reproduced", "interpretation: the band", "primary"),
        ("b", "result", "not reproduced", "fb", "not reproduced", "interpretation: the sd", "primary"),
        ("c", "result", "partly", "fc", "partly", "inconsistent in paper: contradicts k (consistency claim k)",
         "primary"),
        ("d", "result", "not reproduced", "fd", "not reproduced", "stand-in input: the points", "primary"),
        ("e", "result", "not reproduced", "fe", "not reproduced", "stand-in input: the points", "primary"),
        ("f", "result", "reproduced", "ff", "reproduced", "", "primary"),
        ("k", "consistency", "inconsistent in paper", "k", "inconsistent in paper", "", "primary"),
    ]
    df = pd.DataFrame(rows, columns=["claim_id", "kind", "verdict", "family", "family_verdict", "cause", "role"])
    return df.assign(cause_evidence="")


def test_a_cause_stays_only_with_its_evidence():
    sens = pd.DataFrame({"claim_id": ["a", "b"], "default": ["not reproduced"] * 2,
                         "band_2pct": ["reproduced", "not reproduced"], "band_2pct_value": [1.0, 2.0]})
    reach = pd.DataFrame({"axis": ["workspace_layout", "mc_sd"], "value": ["scatter", "sd2p5"],
                          "families": ["fd", "fe"]})
    out = with_cause_evidence(_audit(), sensitivity=sens, axis_reach=reach,
                              stand_in={"workspace_layout": "points"}).set_index("claim_id")
    assert out.loc["a", "cause"] == "interpretation: the band"
    assert out.loc["a", "cause_evidence"] == "variant band_2pct reproduces a"
    assert out.loc["b", "cause"] == "unexplained" and "declared 'interpretation'" in out.loc["b", "cause_evidence"]
    assert out.loc["c", "cause"].startswith("inconsistent in paper") and out.loc["c", "cause_evidence"] == \
        "k: inconsistent in paper"
    assert out.loc["d", "cause_evidence"] == "workspace_layout=scatter (points) moves it"
    # fe is moved only by an axis that is not a stand-in's: its declared stand-in has no evidence
    assert out.loc["e", "cause"] == "unexplained" and "stand-in" in out.loc["e", "cause_evidence"]
    assert out.loc["f", "cause"] == "" and out.loc["f", "cause_evidence"] == ""   # reproduced: no cause


def test_admissible_readings_are_evidence_and_no_evidence_table_supports_nothing():
    rob = pd.DataFrame({"claim_id": ["b"], "n_admissible": [40], "n_reproduced_admissible": [3]})
    out = with_cause_evidence(_audit(), robustness=rob).set_index("claim_id")
    assert out.loc["b", "cause_evidence"] == "3 of 40 admissible readings reproduce b"
    bare = with_cause_evidence(_audit()).set_index("claim_id")
    assert (bare.loc[["a", "b", "d", "e"], "cause"] == "unexplained").all()
    assert bare.loc["c", "cause"].startswith("inconsistent in paper")   # the audit itself is its evidence


def test_stand_in_axes_are_those_setting_a_stand_in_inputs_entries():
    space = {"axes": [
        {"id": "layout", "values": [{"set": {"workspace": {"layout": "grid"}}}]},
        {"id": "owl", "values": [{"set": {"tracking": {"owl_height_m": 0.2}}}]},
        {"id": "start", "values": [{"set": {"tracking": {"start": "rest"}}}]},
        {"id": "sd", "values": [{"set": {"montecarlo": {"rel_sd": 0.1}}}]}]}
    assert stand_in_axes(space) == {"layout": "points", "owl": "owl"}


def test_a_variant_reproducing_what_the_default_reproduces_is_no_evidence():
    audit = _audit()
    audit.loc[0, "verdict"] = "reproduced"   # a's family is not reproduced through another member
    extra = pd.DataFrame([("a2", "result", "not reproduced", "fa", "not reproduced", "", "primary", "")],
                         columns=audit.columns)
    sens = pd.DataFrame({"claim_id": ["a", "a2"], "default": ["reproduced", "not reproduced"],
                         "band_2pct": ["reproduced", "not reproduced"], "band_2pct_value": [1.0, 2.0]})
    out = with_cause_evidence(pd.concat([audit, extra], ignore_index=True), sensitivity=sens).set_index("claim_id")
    assert out.loc["a", "cause"] == "unexplained"


def test_a_stand_in_family_states_what_the_stand_in_axes_measured():
    audit = _audit()
    audit.loc[5, ["family_verdict", "cause", "cause_evidence"]] = ["not checkable: stand-in input", "stand-in input",
                                                                   "the owl"]
    reach = pd.DataFrame({"axis": ["owl_geometry"], "value": ["owl40cm"], "families": ["ff;fa"]})
    out = with_cause_evidence(audit, axis_reach=reach, stand_in={"owl_geometry": "owl"}).set_index("claim_id")
    assert out.loc["f", "cause_evidence"] == "the owl; measured: owl_geometry=owl40cm (owl) moves it"
    quiet = with_cause_evidence(audit, axis_reach=reach.assign(families="fa"), stand_in={"owl_geometry": "owl"})
    assert quiet.set_index("claim_id").loc["f", "cause_evidence"].endswith("no stand-in axis of the reading space "
                                                                           "moves it beyond noise")
