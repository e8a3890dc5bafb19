"""The verdict dashboard and the forest plot (pdnstudy.plots.summary) on constructed rows."""

import numpy as np
import pandas as pd
import pytest
from matplotlib.colors import to_hex

from pdnstudy.plots import summary as S
from pdnstudy.plots.style import PAPER_GID, VERDICT_COLORS


def _families():
    return pd.DataFrame({
        "experiment": ["Regulation", "Regulation", "Monte Carlo"],
        "family": ["L2 of PD in % of PDN", "tau1 peak of PD", "Ts(q1) of PDN"],
        "verdict": ["reproduced", "not reproduced", "partly"],
        "cause": [np.nan, "interpretation", np.nan],
        "share_admissible": [0.9, 0.25, np.nan],
        "seed_stability": [1.0, 0.8, 0.55],
    })


def _texts(fig):
    return [t.get_text() for ax in fig.axes for t in ax.texts]


def test_dashboard_shows_every_family_under_its_experiment_with_its_verdict_colour():
    fig = S.verdict_dashboard(_families())
    texts = _texts(fig)
    for name in [*_families()["family"], "Regulation", "Monte Carlo", "interpretation"]:
        assert name in texts
    assert texts.index("Regulation") < texts.index("L2 of PD in % of PDN") < texts.index("Monte Carlo")
    cells = [to_hex(p.get_facecolor()) for p in fig.axes[0].patches]
    assert cells == [VERDICT_COLORS[v].lower() for v in _families()["verdict"]]
    assert "90 %" in texts and "25 %" in texts and "—" in texts  # a share not measured is a dash, not 0 %
    legend = [t.get_text() for t in fig.legends[0].get_texts()]
    assert legend == ["reproduced (1)", "partly (1)", "not reproduced (1)"]


def test_dashboard_shows_a_cause_by_its_category_and_a_duplicate_as_not_counted():
    fam = _families()
    fam.loc[1, "cause"] = "interpretation: the band is not stated (docs/interpretations.md §8)"
    fam.loc[2, "verdict"] = S.DUPLICATE
    fig = S.verdict_dashboard(fam, share_of="admissible readings")
    texts = _texts(fig)
    assert "interpretation" in texts and not any("§8" in t for t in texts)
    assert "repeats another family: not counted" in texts
    assert fig._suptitle.get_text().startswith("The paper's claims, 2 families")
    assert any("admissible readings" in ax.get_title(loc="left") for ax in fig.axes)


def test_dashboard_refuses_missing_columns_and_empty_tables():
    with pytest.raises(ValueError, match="missing columns"):
        S.verdict_dashboard(_families().drop(columns="cause"))
    with pytest.raises(ValueError, match="no rows"):
        S.verdict_dashboard(_families().iloc[:0])


def _forest_rows():
    return pd.DataFrame({
        "panel": ["Ts(q1) [s]", "Ts(q1) [s]", "ISE [deg²·s]"],
        "label": ["PDN (−40°, 120°)", "PDN pooled", "Tanh (−40°, 120°)"],
        "paper": [0.773, 0.7725, 3573.0], "paper_low": [0.768, np.nan, np.nan],
        "paper_high": [0.779, np.nan, np.nan],
        "ours": [0.84, 0.875, 3511.0], "ours_low": [0.83, 0.86, 3400.0], "ours_high": [0.85, 0.89, 3600.0],
        "verdict": ["not reproduced", "not reproduced", "partly"],
    })


def test_forest_draws_the_paper_and_ours_with_their_intervals_per_panel():
    fig = S.forest(_forest_rows(), ci_pct=95)
    assert [ax.get_title(loc="left") for ax in fig.axes] == ["Ts(q1) [s]", "ISE [deg²·s]"]
    top = fig.axes[0]
    paper = [ln for ln in top.lines if ln.get_gid() == PAPER_GID]
    # two paper points, one with its printed CI: 3 paper artists; ours: 2 points + 2 intervals
    assert len(paper) == 3 and len(top.lines) - len(paper) == 4
    ci = next(ln for ln in paper if len(ln.get_xdata()) == 2)
    assert list(ci.get_xdata()) == [0.768, 0.779]
    assert [t.get_text() for t in top.get_yticklabels()] == ["PDN (−40°, 120°)", "PDN pooled"]


def test_forest_refuses_missing_columns():
    with pytest.raises(ValueError, match="missing columns"):
        S.forest(_forest_rows().drop(columns="ours_low"), ci_pct=95)


# --- the rows, from the claims and the tables ---------------------------------------------------
from pdnstudy.report import summary as R  # noqa: E402

SETPOINTS = [[-40.0, 120.0], [0.0, 90.0]]


def _claims():
    med = {"kind": "result", "check": "value", "unit": "s"}
    return [
        {**med, "id": "a", "value": 0.773, "rule": {"family": "mc", "paper_ci": [0.768, 0.779]},
         "quantity": {"table": "montecarlo_summary", "column": "median",
                      "where": {"scenario": "single", "metric": "Ts1_s", "controller": "PDN"}}},
        {**med, "id": "a_rms", "value": 0.773, "rule": {"family": "mc"},  # the same printed number, another metric
         "quantity": {"table": "montecarlo_summary", "column": "median",
                      "where": {"scenario": "single", "metric": "Ts2_s", "controller": "PDN"}}},
        {**med, "id": "b", "value": 1.1, "rule": {"family": "mc"},
         "quantity": {"table": "montecarlo_summary", "column": "median",
                      "where": {"scenario": "pooled", "metric": "Ts2_s", "controller": "Tanh"}}},
        {**med, "id": "implied", "value": {"expr": "x", "inputs": {"x": 1}}, "rule": {},
         "quantity": {"table": "montecarlo_summary", "column": "median",
                      "where": {"scenario": "pooled", "metric": "Ts2_s", "controller": "PD"}}},
        {**med, "id": "ci", "value": 0.768, "rule": {},
         "quantity": {"table": "montecarlo_summary", "column": "ci_low",
                      "where": {"scenario": "single", "metric": "Ts1_s", "controller": "PDN"}}},
    ]


def _summary():
    return pd.DataFrame({"scenario": ["single", "single", "pooled", "pooled"],
                         "metric": ["Ts1_s", "Ts2_s", "Ts2_s", "Ts2_s"], "controller": ["PDN", "PDN", "Tanh", "PD"],
                         "median": [0.84, 1.2, 1.145, 1.3], "ci_low": [0.83, 1.1, 1.10, 1.2],
                         "ci_high": [0.85, 1.3, 1.19, 1.4]})


def test_forest_rows_are_the_printed_medians_once_each_with_our_row_and_verdict():
    audit = pd.DataFrame({"claim_id": ["a", "b"], "verdict": ["not reproduced", "partly"]})
    rows = R.forest_rows(_claims(), _summary(), audit, SETPOINTS)
    assert list(rows["claim_id"]) == ["a", "b"]  # no implied value, no CI bound, the probe once
    a, b = rows.iloc[0], rows.iloc[1]
    assert (a["paper"], a["paper_low"], a["paper_high"]) == (0.773, 0.768, 0.779)
    assert (a["ours"], a["ours_low"], a["ours_high"]) == (0.84, 0.83, 0.85)
    assert a["label"] == "PDN (−40°, 120°)" and a["panel"] == "Ts(q1) [s]" and a["verdict"] == "not reproduced"
    assert b["label"] == "Tanh pooled" and np.isnan(b["paper_low"]) and b["ours"] == 1.145


def test_forest_rows_refuse_an_ambiguous_table_row():
    doubled = pd.concat([_summary(), _summary().iloc[:1]])
    with pytest.raises(ValueError, match="claim a: 2 montecarlo_summary rows"):
        R.forest_rows(_claims(), doubled, pd.DataFrame({"claim_id": [], "verdict": []}), SETPOINTS)


def test_scenario_labels():
    assert R.scenario_label("sp2", SETPOINTS) == "(0°, 90°)"
    assert R.scenario_label("single", SETPOINTS) == "(−40°, 120°)"


def _audit_v3():
    return pd.DataFrame({
        "claim_id": ["trk_L2_PDN_pct", "reg_L2_PD_pct", "reg_L2_ranking", "cfg_PD_kp1"],
        "kind": ["result", "result", "result", "setup"],
        "family": ["trk_L2", "reg_L2", "reg_L2", "cfg_PD_kp1"],
        "family_verdict": ["not checkable: stand-in input", "not reproduced", "not reproduced", "as configured"],
        "cause": ["stand-in input", "interpretation (§9)", "interpretation (§9)", np.nan],
        "verdict": ["not reproduced", "not reproduced", "reproduced", "as configured"]})


def test_dashboard_families_one_row_per_result_family_by_experiment():
    rob = pd.DataFrame({"claim_id": ["reg_L2_PD_pct", "reg_L2_ranking", "trk_L2_PDN_pct"],
                        "fraction_reproduced": [0.2, 0.6, 0.0]})
    seeds = pd.DataFrame({"claim_id": ["reg_L2_PD_pct"] * 4, "seed": range(4),
                          "verdict": ["partly", "partly", "partly", "not reproduced"]})
    fam = R.dashboard_families(_audit_v3(), rob, seeds)
    assert list(fam["family"]) == ["reg_L2", "trk_L2"]  # experiments in order; setup claims are not families
    reg = fam.iloc[0]
    assert reg["experiment"] == "3 Regulation" and reg["verdict"] == "not reproduced"
    assert reg["share_admissible"] == pytest.approx(0.4) and reg["seed_stability"] == pytest.approx(0.75)
    assert fam.iloc[1]["cause"] == "stand-in input" and fam.iloc[1]["share_admissible"] == 0.0
    assert np.isnan(fam.iloc[1]["seed_stability"])  # no seed replicate of that family
    none = R.dashboard_families(_audit_v3())
    assert none["share_admissible"].isna().all() and none["seed_stability"].isna().all()


def test_dashboard_families_prefer_admissible_readings_and_refuse_an_old_audit():
    rob = pd.DataFrame({"claim_id": ["reg_L2_PD_pct"], "fraction_reproduced": [0.9],
                        "fraction_reproduced_admissible": [0.1]})
    assert R.dashboard_families(_audit_v3(), rob).iloc[0]["share_admissible"] == pytest.approx(0.1)
    with pytest.raises(ValueError, match="audit v3"):
        R.dashboard_families(_audit_v3().drop(columns="family_verdict"))


def test_forest_title_counts_the_trials_of_one_set_point_not_the_pooled_ones():
    summary = _summary().assign(n=[200, 200, 400, 400])  # pooled over 2 set-points: twice the trials
    audit = pd.DataFrame({"claim_id": ["a", "b"], "verdict": ["not reproduced", "partly"]})
    cfg = {"montecarlo": {"setpoints_deg": SETPOINTS}, "statistics": {"ci_level": 0.95}}
    fig = S.build_forest_montecarlo_medians({"claims": _claims(), "montecarlo_summary": summary, "audit": audit}, cfg)
    assert "(200 trials per controller and set-point; pooled: 2 set-points)" in fig._suptitle.get_text()


def test_the_spread_figure_draws_the_margin_curve_and_the_draws_range():
    from pdnstudy.plots.summary import verdict_spread

    curve = pd.DataFrame([(f, v, n) for f, counts in ((0.5, (28, 14, 19)), (1.0, (30, 16, 15)), (2.0, (30, 18, 13)))
                          for v, n in zip(("reproduced", "partly", "not reproduced"), counts)],
                         columns=["factor", "family_verdict", "n_families"])
    draws = pd.DataFrame({"family_verdict": ["reproduced", "partly", "not reproduced", "duplicate"],
                          "study": [30, 16, 15, 1], "min": [28, 16, 14, 1], "max": [30, 17, 17, 1]})
    fig = verdict_spread(curve, draws)
    left, right = fig.axes[:2]
    lines = {ln.get_label(): list(ln.get_ydata()) for ln in left.get_lines() if not ln.get_label().startswith("_")}
    assert lines == {"reproduced": [28, 30, 30], "partly": [14, 16, 18],
                     "not reproduced": [19, 15, 13]}
    assert [round(b.get_width()) for b in right.patches] == [30, 16, 15]   # the duplicate is not drawn
    (segments,) = [c for c in right.collections]
    assert [tuple(seg[:, 0]) for seg in segments.get_segments()] == [(28, 30), (16, 17), (14, 17)]
    with pytest.raises(ValueError):
        verdict_spread(curve.drop(columns="n_families"), draws)
