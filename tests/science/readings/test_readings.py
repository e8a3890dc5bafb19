"""Tests for the reading space: data/readings.yaml and its schema, a reading's config merge and
id, the design, the search, and the report tables on small synthetic audits."""

import copy
import math
from pathlib import Path

import matplotlib
import numpy as np
import pandas as pd
import pytest
import yaml

from helpers_readings import (
    NC,
    NOT,
    PART,
    REP,
    SETTINGS,
    audit,
    audit_with_score,
    full_audit,
    load_readings,
    toy_space,
)
from helpers_readings import axis as _axis
from helpers_readings import grid_space as _grid_space
from pdnstudy import readings as R
from pdnstudy.checks import check_config
from pdnstudy.method.workspace import workspace_points
from pdnstudy.readings.tables import CLAIM_ROBUSTNESS_COLUMNS
from pdnstudy_workflow.readings import seed_rows

matplotlib.use("Agg")
REPO = Path(__file__).resolve().parents[3]


@pytest.fixture(scope="module")
def cfg():
    return yaml.safe_load((REPO / "config" / "config.yaml").read_text())


@pytest.fixture(scope="module")
def schema():
    return yaml.safe_load((REPO / "workflow" / "schemas" / "readings.schema.yaml").read_text())


@pytest.fixture(scope="module")
def config_schema():
    return yaml.safe_load((REPO / "workflow" / "schemas" / "config.schema.yaml").read_text())


@pytest.fixture(scope="module")
def raw_space():
    return yaml.safe_load((REPO / "data" / "readings.yaml").read_text())


@pytest.fixture(scope="module")
def space(cfg, schema, raw_space):
    R.validate_readings(raw_space, cfg, schema)
    return raw_space


@pytest.fixture
def toy(cfg):
    """Three axes over real config keys (sd: 3 values, perturbed: 2, band: 3); value 0 is the default."""
    return toy_space(cfg)


# ------------------------------------------------------------------ the axis file
def test_axis_file_is_valid_and_every_value_gives_a_valid_config(cfg, schema, config_schema, monkeypatch):
    """validate_readings runs check_config on every non-default value (counted here) and the default
    is the first value of every axis."""
    checked = []
    monkeypatch.setattr(R.space, "check_config", lambda c, s: (checked.append(c), check_config(c, s)))
    space = load_readings(REPO / "data" / "readings.yaml", cfg, schema, config_schema)
    assert len(checked) == sum(len(a["values"]) - 1 for a in space["axes"])
    for axis in space["axes"]:
        assert R.deep_merge(cfg, axis["values"][0]["set"]) == cfg, axis["id"]     # first value = default
        assert all(R.deep_merge(cfg, v["set"]) != cfg for v in axis["values"][1:]), axis["id"]


def test_axis_file_covers_the_issue_axes_and_more(space):
    ids = set(R.axis_ids(space))
    issue = {"mc_sd", "mc_distribution", "mc_perturbed", "mc_controller_gravity", "settling_band",
             "settling_reference", "mc_horizon", "calibration_objective", "workspace_layout", "workspace_region",
             "owl_geometry", "tracking_start"}
    assert issue <= ids
    assert "disturbance_window" not in ids                                  # removed in version 2
    assert len(ids - issue) >= 5
    by = {a["id"]: a for a in space["axes"]}
    assert [v["set"]["montecarlo"]["rel_sd"] for v in by["mc_sd"]["values"]] == [0.05, 0.025, 0.075]
    assert len(by["calibration_objective"]["values"]) >= 3
    assert space["version"] == 2
    for axis in space["axes"]:
        assert axis["paper"]["quote"] and axis["paper"]["section"]
        assert {v["text"] for v in axis["values"]} <= {"states", "allows", "contradicts"}, axis["id"]
        assert axis["values"][0]["text"] != "contradicts", axis["id"]      # the default is a plausible reading
    texts = [v["text"] for a in space["axes"] for v in a["values"]]
    assert "contradicts" in texts and "states" in texts                     # misreport hypotheses are declared
    assert "ise_over_l2_pooled" not in {c["id"] for c in space["checks"]}
    assert all("max_factor" not in c for c in space["checks"])


def test_workspace_readings_keep_the_setpoints_inside_the_training_hull(cfg, space):
    """The workspace stage stops when a set-point leaves the training hull: no reading may do that."""
    from scipy.spatial import ConvexHull

    by = {a["id"]: a for a in space["axes"]}
    sps = np.array([cfg["regulation"]["setpoint_deg"], *cfg["montecarlo"]["setpoints_deg"]], float)
    combos = 0
    for region in by["workspace_region"]["values"]:
        for layout in by["workspace_layout"]["values"]:
            for split in by["training_split"]["values"]:
                c = R.deep_merge(R.deep_merge(R.deep_merge(cfg, region["set"]), layout["set"]), split["set"])
                pts = workspace_points(c)
                eq = ConvexHull(pts["q_des_deg"][pts["train"]]).equations            # facets A x + b <= 0
                inside = np.all(sps @ eq[:, :2].T + eq[:, 2] <= 1e-9, axis=1)
                assert inside.all(), (region["id"], layout["id"], split["id"])
                combos += 1
    assert combos == 12


@pytest.mark.parametrize("mutate, message", [
    (lambda s: s["axes"][0]["values"].__setitem__(
        0, {**s["axes"][0]["values"][0], "set": {"montecarlo": {"rel_sd": 0.07}}}),
     "must be the default config"),
    (lambda s: s["axes"][2]["values"][1]["set"].update({"montecarlo": {"rel_sd": 0.025}}),
     "both set montecarlo.rel_sd"),
    (lambda s: s["axes"][0]["values"][1]["set"].update({"montecarlo": {"rel_sdev": 0.025}}), "not a config key"),
    (lambda s: s["axes"][0]["values"][1].pop("reason"), "reason"),
    (lambda s: s["axes"][0]["paper"].update(says="unclear"), "says"),
    (lambda s: s["axes"][1].update(id="sd"), "used more than once"),
    (lambda s: s["axes"][0]["values"][1].pop("text"), "text"),
    (lambda s: s["axes"][0]["values"][1].update(text="implies"), "implies"),
    (lambda s: s.update(version=1), "version"),
    (lambda s: s["checks"].append({"id": "w", "what": "a width", "kind": "width", "claims": ["a", "b"],
                                   "max_factor": 3.0}), "max_factor"),
    (lambda s: s["checks"].append({"id": "r", "what": "a ratio", "kind": "ratio", "claims": ["a", "b"],
                                   "implies": {"axis": "sd", "value": "v7", "why": "a number pins it"}}),
     "implies sd: v7, which is not a value"),
])
def test_invalid_spaces_are_refused(cfg, schema, toy, mutate, message):
    R.validate_readings(toy, cfg, schema)          # the toy space itself is valid
    bad = copy.deepcopy(toy)
    mutate(bad)
    with pytest.raises(R.ReadingsError, match=message):
        R.validate_readings(bad, cfg, schema)


def test_a_value_giving_an_invalid_config_is_refused(cfg, schema, config_schema, toy):
    bad = copy.deepcopy(toy)
    bad["axes"][0]["values"][1]["set"] = {"montecarlo": {"rel_sd": 0.2}}     # above rel_bound 0.15
    R.validate_readings(bad, cfg, schema)                                     # no config check asked
    with pytest.raises(R.ReadingsError, match="rel_sd"):
        R.validate_readings(bad, cfg, schema, config_schema)


# ------------------------------------------------------------------ readings
def test_reading_overrides_and_config_merge(cfg, toy):
    before = copy.deepcopy(cfg)
    over = R.reading_overrides(toy, {"sd": 2, "perturbed": 1})
    assert over == {"montecarlo": {"rel_sd": 0.075, "mode": "physical", "perturb": "payload"},
                    "metrics": {"settling_band": 0.05}}
    c = R.reading_config(cfg, toy, {"sd": 2, "perturbed": 1})
    assert cfg == before                                                     # the default is not modified
    assert c["montecarlo"]["rel_sd"] == 0.075 and c["montecarlo"]["mode"] == "physical"
    assert c["montecarlo"]["trials"] == cfg["montecarlo"]["trials"]          # siblings kept
    changed = {k for k, v in R.leaf_paths(c).items() if R.leaf_paths(cfg)[k] != v}
    assert changed == {("montecarlo", "rel_sd"), ("montecarlo", "mode"), ("montecarlo", "perturb")}
    assert R.reading_config(cfg, toy, {}) == cfg


def test_conflicting_overrides_are_refused(cfg, toy):
    clash = copy.deepcopy(toy)
    clash["axes"].append(_axis("clash", {"metrics": {"settling_band": 0.05}}, {"montecarlo": {"rel_sd": 0.1}}))
    with pytest.raises(R.ReadingsError, match="conflicting overrides of montecarlo.rel_sd"):
        R.reading_overrides(clash, {"sd": 1, "clash": 1})
    # the same value from two axes is no conflict
    assert R.reading_overrides(clash, {"band": 0, "clash": 0})["metrics"] == {"settling_band": 0.05}
    with pytest.raises(R.ReadingsError, match="unknown axis"):
        R.reading_overrides(toy, {"nope": 1})
    with pytest.raises(R.ReadingsError, match="value index"):
        R.reading_overrides(toy, {"sd": 3})


def test_reading_ids_are_stable(toy):
    assert R.reading_id(toy, {}) == R.reading_id(toy, {"sd": 0, "band": 0}) == "default"
    a = R.reading_id(toy, {"sd": 1, "band": 2})
    assert a == R.reading_id(toy, {"sd": 1, "perturbed": 0, "band": 2})
    assert a.startswith("r") and len(a) == 11
    grown = copy.deepcopy(toy)
    grown["axes"].insert(0, _axis("new", {"metrics": {"settling_min_step_deg": 1.0}},
                                  {"metrics": {"settling_min_step_deg": 0.5}}))
    grown["axes"].reverse()
    assert R.reading_id(grown, {"sd": 1, "band": 2}) == a                   # new axis, new order: same id
    assert R.reading_id(grown, {"sd": 1, "band": 2, "new": 1}) != a
    assert R.reading_label(toy, {"sd": 1, "band": 2}) == "sd=v1; band=v2"
    ids = {R.reading_id(toy, dict(zip(["sd", "perturbed", "band"], idx)))
           for idx in np.ndindex(3, 2, 3)}
    assert len(ids) == 18


# ------------------------------------------------------------------ design
def test_design_sizes_determinism_and_dedup(space, cfg):
    from pdnstudy.readings.posterior import factor_grid
    from pdnstudy_workflow.readings import axis_factors

    grid = [r for rs in factor_grid(space, axis_factors(space)).values() for r in rs]
    d = R.design(space, grid=grid)
    texts = [(a["id"], i, v["text"]) for a in space["axes"] for i, v in enumerate(a["values"]) if i]
    n_oat = sum(t != "contradicts" for _, _, t in texts)
    n_mis = sum(t == "contradicts" for _, _, t in texts)
    roles = pd.Series([r["role"] for r in d]).value_counts()
    assert roles["default"] == 1 and roles["one_at_a_time"] == n_oat and roles["misreport"] == n_mis
    keys = [tuple(r["reading"][a] for a in R.axis_ids(space)) for r in d]
    assert len(set(keys)) == len(keys) and len({r["reading_id"] for r in d}) == len(d)
    # the grid's readings all appear, once (those one axis away are already one-at-a-time readings)
    assert {tuple(R.full_reading(space, r).values()) for r in grid} <= set(keys)
    assert len(d) == len({tuple(R.full_reading(space, r).values()) for r in grid} | set(keys))
    assert d[0]["reading_id"] == "default"
    for r in d:                                                   # ids are the readings' own ids
        assert r["reading_id"] == R.reading_id(space, r["reading"])
    text = {(a["id"], i): v["text"] for a in space["axes"] for i, v in enumerate(a["values"])}
    for r in d:
        moved = [(a, i) for a, i in r["reading"].items() if i]
        if r["role"] in ("one_at_a_time", "misreport"):
            assert len(moved) == 1
            assert (text[moved[0]] == "contradicts") == (r["role"] == "misreport")
        if r["role"] == "grid":                                   # the grid holds plausible values only
            assert len(moved) >= 2 and all(text[m] != "contradicts" for m in moved)
    assert [r["reading_id"] for r in R.design(space, grid=grid)] == [r["reading_id"] for r in d]


def test_grid_design_configs_pass_the_config_check(space, cfg, config_schema):
    """Single values are checked by validate_readings; the grid's combinations must pass too."""
    grid = [r for r in design_rows_of(space, cfg) if r["role"] == "grid"]
    assert len(grid) > 100
    for r in grid[::7]:
        check_config(R.reading_config(cfg, space, r["reading"]), config_schema)


def design_rows_of(space, cfg):
    from pdnstudy_workflow.readings import design_rows

    return design_rows(cfg, space)


def test_design_exhausts_a_small_space_and_honours_valid(toy):
    """The grid's readings join the design once each, and ``valid`` leaves readings out."""
    every = [dict(zip(("sd", "perturbed", "band"), idx)) for idx in np.ndindex(3, 2, 3)]
    d = R.design(toy, grid=every)
    keys = [tuple(r["reading"].values()) for r in d]
    assert len(set(keys)) == len(keys) == 3 * 2 * 3                   # the whole factorial, once each
    assert len({r["reading_id"] for r in d}) == len(d)
    no_physical = R.design(toy, valid=lambda r: r["perturbed"] == 0, grid=every)
    assert len(no_physical) == 9 and all(r["reading"]["perturbed"] == 0 for r in no_physical)
    t = R.design_table(toy, d[:3])
    assert list(t.columns) == ["reading_id", "sd", "perturbed", "band", "role", "label"]
    assert list(t["sd"]) == ["v0", "v1", "v2"]


# ------------------------------------------------------------------ synthetic audits
def test_verdict_counts_and_kind():
    a = audit({"a": REP, "b": PART, "c": NOT, "d": REP, "k": "consistent"},
              kinds={"k": "consistency", "d": None})
    assert R.result_counts(a) == {"n_result": 4, "n_reproduced": 2, "n_partly": 1, "n_not_reproduced": 1,
                                   "n_not_checkable": 0}
    no_kind = audit({"a": REP, "b": NC})
    assert R.result_counts(no_kind)["n_result"] == 2 and R.result_counts(no_kind)["n_reproduced"] == 1


@pytest.fixture
def ten_audits():
    """Ten readings over claims a, b, c (and a consistency claim that must be ignored).

    a: reproduced in 9 of 10 (default too)            -> robust
    b: default not reproduced, 8 of 10 not reproduced -> depends on reading (0.8 < 0.9)
       reproduced by r3 and r7, partly by r5
    c: partly everywhere                               -> robust, never reproduced
    """
    out = {}
    for i in range(10):
        rid = "default" if i == 0 else f"r{i}"
        a = NOT if i == 4 else REP
        b = REP if i in (3, 7) else NOT
        b = PART if i == 5 else b
        out[rid] = audit({"a": a, "b": b, "c": PART, "k": "inconsistent in paper"}, kinds={"k": "consistency"})
    # r7 also reproduces c: it fits best overall (3 reproduced)
    out["r7"] = audit({"a": REP, "b": REP, "c": REP, "k": "consistent"}, kinds={"k": "consistency"})
    return out


def test_claim_robustness_by_hand(ten_audits):
    """The sample is r1 .. r9, r3 refuted; fit (minus the distance) breaks ties of the best verdict.

    a: not reproduced only at r4: 8 of 9 sampled, 7 of the 8 admissible (0.875)   -> robust at 0.85
    b: default not reproduced; reproduced at r3 (refuted) and r7; 6 of 8 keep it   -> depends on reading
    c: partly, reproduced at r7 only: 7 of 8 keep the default's partly             -> robust at 0.85
    """
    default = ten_audits["default"]
    sample = {rid: a for rid, a in ten_audits.items() if rid != "default"}
    ok = ["default", *(f"r{i}" for i in range(1, 10) if i != 3)]
    fit = {"default": -2.0, "r2": -0.5, "r3": 0.0, "r7": -1.0}          # r3 fits best but is not admissible
    readings = pd.DataFrame({"reading_id": list(ten_audits), "ax1": "lo", "ax2": "x"})
    readings.loc[readings["reading_id"].isin(["r5", "r7"]), "ax1"] = "hi"
    readings.loc[readings["reading_id"] == "r4", "ax2"] = "y"
    kw = dict(admissible_ids=ok, candidates=ten_audits, fit=fit, readings=readings, axes=["ax1", "ax2"])
    t = R.claim_robustness(sample, default, threshold=0.85, **kw).set_index("claim_id")
    assert list(t.index) == ["a", "b", "c"]                              # consistency claim left out
    assert list(t.columns) == CLAIM_ROBUSTNESS_COLUMNS[1:]
    assert (t["n_readings"] == 9).all() and (t["n_admissible"] == 8).all()
    assert t.loc["a", "n_reproduced"] == 8 and t.loc["a", "fraction_reproduced"] == pytest.approx(8 / 9)
    assert t.loc["a", "n_reproduced_admissible"] == 7
    assert t.loc["a", "fraction_reproduced_admissible"] == pytest.approx(7 / 8)
    assert t.loc["a", "fraction_same_as_default"] == pytest.approx(7 / 8)
    assert t.loc["a", "robustness"] == "robust"
    assert t.loc["a", "best_reading_id"] == "r2"                         # the best fit among the reproducing
    assert t.loc["a", "influential_axis"] == "ax2"                       # r4 alone has ax2 = y: 1 - 0
    assert t.loc["b", "verdict_default"] == NOT and t.loc["b", "n_reproduced"] == 2
    assert t.loc["b", "n_reproduced_admissible"] == 1                    # r3 is refuted
    assert t.loc["b", "fraction_same_as_default"] == pytest.approx(6 / 8)
    assert t.loc["b", "robustness"] == "depends on reading"
    assert t.loc["b", "best_reading_id"] == "r7" and t.loc["b", "verdict_best"] == REP   # not r3
    assert t.loc["b", "influential_axis"] == "ax1"                       # ax1 = hi: 1 of 2; lo: 0 of 6
    assert t.loc["c", "robustness"] == "robust" and t.loc["c", "verdict_default"] == PART
    assert t.loc["c", "best_reading_id"] == "r7" and t.loc["c", "verdict_best"] == REP
    # at 0.9 the threshold decides
    t90 = R.claim_robustness(sample, default, threshold=0.9, **kw).set_index("claim_id")
    assert list(t90["robustness"]) == ["depends on reading"] * 3
    # without axes no axis is named; without an admissible sampled reading robustness is not assessed
    assert (R.claim_robustness(sample, default, threshold=0.85, **{**kw, "axes": []})["influential_axis"]
            == "none").all()
    none = R.claim_robustness(sample, default, threshold=0.85, **{**kw, "admissible_ids": ["default"]})
    none = none.set_index("claim_id")
    assert (none["robustness"] == "no admissible reading").all() and (none["n_admissible"] == 0).all()
    assert none["fraction_reproduced_admissible"].isna().all() and (none["n_readings"] == 9).all()
    assert (none["influential_axis"] == "none").all()
    assert none.loc["a", "best_reading_id"] == "default" and none.loc["b", "verdict_best"] == NOT


def test_joint_inconsistency_by_hand():
    audits = {
        "r1": audit({"a": REP, "b": REP, "c": NOT, "d": NOT}),
        "r2": audit({"a": NOT, "b": NOT, "c": REP, "d": PART}),
        "r3": audit({"a": REP, "b": NOT, "c": REP, "d": NOT}),
    }
    j = R.joint_inconsistency(audits)
    # (a, b): r1; (a, c): r3; (b, c): never together; d is never reproduced, so never paired
    assert j.to_dict("records") == [{"claim_a": "b", "claim_b": "c", "n_reproduced_a": 1, "n_reproduced_b": 2,
                                     "reading_a": "r1", "reading_b": "r2"}]
    audits["r4"] = audit({"a": NOT, "b": REP, "c": REP, "d": REP})
    j = R.joint_inconsistency(audits)
    assert set(zip(j["claim_a"], j["claim_b"])) == {("a", "d")}
    assert R.joint_inconsistency({"r1": audit({"a": REP, "b": NOT})}).empty


def test_refutations_by_hand():
    """z = (ours - paper) / se, se = sqrt(2 s^2 + p^2): s over the seed draws, p the printed precision;
    refuted beyond Student's t at the level with (draws - 1) degrees of freedom: 3 draws, t(0.995, 2) = 9.92."""
    checks = [{"id": "width", "what": "a CI", "kind": "width", "claims": ["lo", "hi"]},
              {"id": "ratio", "what": "ISE / L2", "kind": "ratio", "claims": ["ise", "l2"]}]
    verd = {"lo": REP, "hi": REP, "ise": REP, "l2": REP}

    def run(lo, hi, ise, l2=1200.0):
        return audit(verd, values={"lo": ("0.768", lo), "hi": ("0.779", hi), "ise": ("3573", ise),
                                   "l2": ("1191", l2)})

    seeds = {0: run(0.760, 0.770, 3600.0), 1: run(0.760, 0.772, 3630.0), 2: run(0.760, 0.774, 3570.0)}
    audits = {"default": seeds[0],
              "wide": run(0.70, 0.80, 6000.0),                         # width 0.10, ratio 5.0
              "flat": run(0.77, 0.77, "p = 0.1")}                      # width 0, ratio not a number
    t = R.refutations(checks, audits, seeds, level=0.99)
    assert list(t.columns) == ["reading_id", "check_id", "reproduced", "paper", "se", "z_score", "critical",
                               "refuted"]
    assert t["critical"].tolist() == pytest.approx([9.9248] * len(t), rel=1e-4)
    t = t.set_index(["reading_id", "check_id"])
    se_w = math.sqrt(2 * 0.002 ** 2 + 2 * 0.0005 ** 2)                 # widths 0.010, 0.012, 0.014
    se_r = math.sqrt(2 * 0.025 ** 2 + 3.0 ** 2 * ((0.5 / 3573) ** 2 + (0.5 / 1191) ** 2))   # 3.0, 3.025, 2.975
    assert t.loc[("default", "width"), "paper"] == pytest.approx(0.011)
    assert t.loc[("default", "width"), "se"] == pytest.approx(se_w)
    assert t.loc[("default", "width"), "z_score"] == pytest.approx((0.010 - 0.011) / se_w)
    assert t.loc[("default", "ratio"), "paper"] == pytest.approx(3.0)
    assert t.loc[("default", "ratio"), "se"] == pytest.approx(se_r)
    assert not t.loc[("default", "width"), "refuted"] and not t.loc[("default", "ratio"), "refuted"]
    assert t.loc[("wide", "width"), "refuted"] and t.loc[("wide", "ratio"), "refuted"]
    assert t.loc[("wide", "ratio"), "z_score"] == pytest.approx((5.0 - 3.0) / se_r)
    assert t.loc[("flat", "width"), "z_score"] == pytest.approx(-0.011 / se_w)       # -3.8 standard errors
    assert not t.loc[("flat", "width"), "refuted"]                                   # within t(0.995, 2)
    assert math.isnan(t.loc[("flat", "ratio"), "z_score"]) and not t.loc[("flat", "ratio"), "refuted"]
    assert R.refuted_by(t.reset_index()) == {"wide": ["width", "ratio"]}
    # at 90 % the critical value is t(0.95, 2) = 2.92: the zero-width interval is refuted too
    assert R.refuted_by(R.refutations(checks, audits, seeds, level=0.9)) == {"wide": ["width", "ratio"],
                                                                             "flat": ["width"]}
    # one draw has no spread: the error is undefined and nothing is refuted
    single = R.refutations(checks, audits, {0: seeds[0]}, level=0.99)
    assert single["se"].isna().all() and not single["refuted"].any()


def test_real_checks_name_audited_claims(space):
    ids = {c["id"] for c in yaml.safe_load((REPO / "data" / "claims.yaml").read_text())}
    for c in space["checks"]:
        assert set(c["claims"]) <= ids, c["id"]


def test_readings_table_by_hand(cfg):
    toy = toy_space(cfg, contradicts={"perturbed": [1]})
    rows = R.design(toy)                                                 # default, one at a time, misreport
    assert [r["role"] for r in rows] == ["default", "one_at_a_time", "one_at_a_time", "misreport",
                                         "one_at_a_time", "one_at_a_time"]
    audits = {rows[0]["reading_id"]: audit({"a": REP, "b": NOT}),
              rows[1]["reading_id"]: audit({"a": REP, "b": REP, "c": PART}),
              rows[3]["reading_id"]: audit({"a": NOT})}
    t = R.readings_table(toy, rows, audits, refuted={rows[1]["reading_id"]: ["x", "y"]},
                         logliks={rows[0]["reading_id"]: -1.5, rows[3]["reading_id"]: -4.0})
    assert list(t.columns) == ["reading_id", "sd", "perturbed", "band", "n_result", "n_reproduced", "n_partly",
                               "n_not_reproduced", "n_not_checkable", "role", "label", "refuted_by", "contradicts",
                               "admissible", "loglik"]
    assert len(t) == 3                                                   # readings without audit left out
    assert t.iloc[0][["n_result", "n_reproduced", "n_not_reproduced"]].tolist() == [2, 1, 1]
    assert t.iloc[0][["refuted_by", "contradicts", "admissible", "loglik"]].tolist() == ["", "", True, -1.5]
    assert t.iloc[1][["n_result", "n_reproduced", "n_partly", "sd", "refuted_by"]].tolist() == [3, 2, 1, "v1", "x;y"]
    assert not t.iloc[1]["admissible"] and math.isnan(t.iloc[1]["loglik"])       # refuted
    assert t.iloc[2][["role", "label", "contradicts", "refuted_by", "loglik"]].tolist() == [
        "misreport", "perturbed=v1", "perturbed=v1", "", -4.0]
    assert not t.iloc[2]["admissible"]                                   # contradicted, though not refuted


# ------------------------------------------------------------------ search
# ------------------------------------------------------------------ figures
def test_figures_draw_every_reading_and_axis_value(cfg, ten_audits):
    from pdnstudy.plots import readings as P

    m = R.verdict_matrix(ten_audits)
    assert m.shape == (3, 10)
    fig = P.specification_curve(m, best_id="r7")
    assert len(fig.axes) == 2                                            # no dashboard without the space
    raster = fig.axes[1].images[0].get_array()
    assert raster.shape == (3, 10)
    # sorted by reproduced count: the best reading (3 reproduced) is the last column
    assert [a.get_gid() for a in fig.axes[0].lines if a.get_gid()] == ["reading_default", "reading_r7"]
    assert fig.axes[0].lines[0].get_ydata()[-1] == 3
    # with the space: an axis dashboard under the curve; the misreport is drawn hollow
    toy = toy_space(cfg, contradicts={"perturbed": [1]})
    rows = R.design(toy)                                                 # scores 0 .. 5 in design order
    audits = {r["reading_id"]: audit_with_score(i) for i, r in enumerate(rows)}
    table = R.readings_table(toy, rows, audits)
    fig = P.specification_curve(R.verdict_matrix(audits), best_id=rows[5]["reading_id"], readings=table,
                                space=toy)
    assert len(fig.axes) == 3
    dash = np.asarray(fig.axes[2].images[0].get_array())
    assert dash.tolist() == [[0, 1, 1, 0, 0, 0],                        # sd: rows 1, 2 off the default
                             [0, 0, 0, 2, 0, 0],                        # perturbed = v1 is contradicted
                             [0, 0, 0, 0, 1, 1]]
    assert [t.get_text() for t in fig.axes[2].get_yticklabels()] == ["sd", "perturbed", "band"]
    hollow = fig.axes[0].lines[1]
    assert list(hollow.get_ydata()) == [3] and hollow.get_markerfacecolor() == "none"
    assert len(fig.axes[0].lines[0].get_ydata()) == 5
    # axis effects: an axis x family heatmap of eta2, families in the order of the family table
    families = pd.DataFrame({"family": ["f2", "f1", "f3"]})
    influence = pd.DataFrame([("f1", "sd", 0.8), ("f1", "band", 0.1), ("f2", "sd", 0.0), ("f2", "band", 0.5),
                              ("f3", "sd", np.nan), ("f3", "band", np.nan)], columns=["family", "axis", "eta2"])
    fig = P.axis_effects(influence, families)
    heat = fig.axes[0].images[0].get_array()
    assert np.allclose(heat, [[0.0, 0.5], [0.8, 0.1]])                  # f3 has no variance: left out
    assert [t.get_text() for t in fig.axes[0].get_yticklabels()] == ["f2", "f1"]
    assert [t.get_text() for t in fig.axes[0].get_xticklabels()] == ["sd", "band"]
    flat = P.axis_effects(influence[influence["family"] == "f3"], families)
    assert not flat.axes[0].images and "no family" in flat.axes[0].texts[0].get_text()
    with pytest.raises(ValueError, match="empty"):
        P.axis_effects(influence.iloc[:0], families)


def test_changed_keys_name_only_what_differs(cfg, toy):
    assert R.changed_keys(cfg, toy, {}) == []
    assert R.changed_keys(cfg, toy, {"perturbed": 1, "band": 1}) == [
        "metrics.settling_band", "montecarlo.mode", "montecarlo.perturb"]
    # perturb "all" is the default: a value that repeats the default changes nothing there
    half = copy.deepcopy(toy)
    half["axes"][1]["values"][1]["set"] = {"montecarlo": {"mode": "physical", "perturb": "all"}}
    assert R.changed_keys(cfg, half, {"perturbed": 1}) == ["montecarlo.mode"]


def members(x: float, y: float) -> pd.DataFrame:
    """A reading's likelihood members: claims x and y, each its own family, with these log-likelihoods."""
    return pd.DataFrame({"claim_id": ["x", "y"], "family": ["x", "y"], "loglik": [x, y]})


def test_report_tables_bundle(toy):
    """Every table from one small design: two grid readings, two seed replicates of the default."""
    def row(role, reading):
        return {"reading_id": R.reading_id(toy, reading), "role": role, "reading": reading}

    rows = [row("default", {}), row("one_at_a_time", {"sd": 1}), row("grid", {"sd": 2, "band": 1}),
            row("grid", {"sd": 1, "band": 2}), *seed_rows(2)]
    d, b, s1, s2 = (r["reading_id"] for r in rows[:4])
    base = full_audit({"x": NOT, "y": REP})
    audits = {b: full_audit({"x": REP, "y": NOT}), d: base, s1: full_audit({"x": REP, "y": NOT}), s2: base,
              "seed1": base, "seed2": full_audit({"x": NOT, "y": PART})}
    mem = {d: members(-4, 0), b: members(0, -4), s1: members(0, -4), s2: members(-4, 0), "seed1": members(-4, 0),
           "seed2": members(-4, -1)}
    t = R.report_tables(toy, rows, audits, settings=SETTINGS, members=mem)
    assert set(t) == {"readings", "claim_robustness", "family_robustness", "axis_influence", "joint_inconsistency",
                      "refutations", "seed_replicates", "axis_reach"}
    # sd=1 alone flips x and y against the default; the replicates flip y: x beyond noise
    assert t["axis_reach"][["axis", "n_changed", "n_beyond_noise", "families"]].values.tolist() == [["sd", 2, 1, "x"]]
    assert list(t["readings"]["reading_id"]) == [d, b, s1, s2]        # design order, not audit order; no seeds
    assert t["readings"]["admissible"].all()
    assert list(t["readings"]["loglik"]) == [-4.0, -4.0, -4.0, -4.0]    # the members' sum
    assert set(zip(t["joint_inconsistency"]["claim_a"], t["joint_inconsistency"]["claim_b"])) == {("x", "y")}
    rob = t["claim_robustness"].set_index("claim_id")
    assert list(rob["robustness"]) == ["depends on reading"] * 2        # 2 of the 4 plausible readings each
    assert (rob["n_readings"] == 4).all()                                # the grid's cells: not the misreports
    # a claim's scope restricts its readings (posterior.claim_scope): x is read on d and s1 only
    scoped = R.report_tables(toy, rows, audits, settings=SETTINGS, members=mem, scope={"x": [d, s1], "y": [d]})
    srob = scoped["claim_robustness"].set_index("claim_id")
    assert srob.loc["x", "n_readings"] == 2 and srob.loc["y", "n_readings"] == 1
    assert srob.loc["y", "robustness"] == "robust"
    assert t["refutations"].empty
    seeds = t["seed_replicates"]
    assert sorted(set(seeds["seed"])) == [0, 1, 2] and len(seeds) == 6
    assert seeds.set_index(["claim_id", "seed"]).loc[("y", 2), "verdict"] == PART
    fam = t["family_robustness"].set_index("family")
    assert list(fam.index) == ["x", "y"] and list(fam["verdict_default"]) == [NOT, REP]
    assert fam.loc["x", "share_reproduced_admissible"] == 0.5 and fam.loc["x", "n_admissible"] == 4
    assert fam.loc["x", "flipping_axis"] == "sd" and fam.loc["x", "flip_effect"] == 1.0   # the first of sd, band
    assert fam.loc["x", "reached_by"] == b and fam.loc["y", "reached_by"] == d
    assert fam.loc["x", "var_readings"] == pytest.approx(16 / 3)        # terms 4, 0, 0, 4 (minus the log-likelihood)
    assert fam.loc["x", "var_seeds"] == 0.0
    assert fam.loc["y", "var_seeds"] == pytest.approx(1 / 3)            # terms 0, 0, 1
    eta = t["axis_influence"].set_index(["family", "axis"])["eta2"]
    # x's terms by sd: v0 {4}, v1 {0, 4}, v2 {0}; by band: v0 {4, 0}, v1 {0}, v2 {4}: half the variance each
    assert eta[("x", "sd")] == 0.5 and eta[("x", "band")] == 0.5 and eta[("x", "perturbed")] == 0.0
    with pytest.raises(R.ReadingsError, match="default"):
        R.report_tables(toy, rows, {b: audits[b]}, settings=SETTINGS, members=mem)


def test_moot_axes_collapse_readings(cfg, schema, toy):
    """Under a value that makes an axis moot, readings differing only there are one reading."""
    m = copy.deepcopy(toy)
    m["axes"][1]["values"][1]["moot"] = ["sd"]            # physical payload: pretend the sd is unused
    R.validate_readings(m, cfg, schema)
    a, b = {"perturbed": 1, "sd": 2}, {"perturbed": 1}
    assert R.canonical_reading(m, a) == {"sd": 0, "perturbed": 1, "band": 0}
    assert R.reading_id(m, a) == R.reading_id(m, b) and R.reading_config(cfg, m, a) == R.reading_config(cfg, m, b)
    assert R.reading_id(m, {"sd": 2}) != R.reading_id(m, {"sd": 0})          # not moot under the default
    every = [dict(zip(("sd", "perturbed", "band"), idx)) for idx in np.ndindex(3, 2, 3)]
    d = R.design(m, grid=every)
    assert len({r["reading_id"] for r in d}) == len(d) == 3 * 3 + 1 * 3       # sd only varies with perturbed = v0
    assert all(r["reading"]["sd"] == 0 for r in d if r["reading"]["perturbed"] == 1)
    bad = copy.deepcopy(m)
    bad["axes"][1]["values"][1]["moot"] = ["perturbed"]
    with pytest.raises(R.ReadingsError, match="moot"):
        R.validate_readings(bad, cfg, schema)
    bad["axes"][1]["values"][1]["moot"] = []
    bad["axes"][1]["values"][0]["moot"] = ["sd"]
    with pytest.raises(R.ReadingsError, match="moot"):
        R.validate_readings(bad, cfg, schema)


def test_schemas_are_valid_json_schemas(schema, config_schema):
    from jsonschema import Draft202012Validator

    Draft202012Validator.check_schema(schema)
    Draft202012Validator.check_schema(config_schema)


# ------------------------------------------------------------------ readings as DAG variants
def test_reused_stage_fraction_by_hand():
    from pdnstudy_workflow.readings import added_stage_keys, reused_stage_fraction

    rec = {"default": {"cal": {"key": "c0"}, "mc": {"key": "m0"}},
           "r1": {"cal": {"key": "c0"}, "mc": {"key": "m1"}},      # shares the calibration
           "r2": {"cal": {"key": "c0"}, "mc": {"key": "m1"}}}      # the same jobs as r1
    assert added_stage_keys(rec) == {("mc", "m1")}
    assert reused_stage_fraction(rec) == pytest.approx(1 - 1 / 4)
    assert reused_stage_fraction({"default": rec["default"]}) == 0.0


def test_design_readings_share_the_default_calibration_unless_they_change_its_inputs(cfg, space):
    """Only a shared axis recalibrates (posterior.SHARED, from the stages that read its keys): every grid reading
    of an experiment's factor shares the default's calibration and networks, and the design holds one
    calibration per shared axis value at most."""
    from pdnstudy.readings.posterior import SHARED
    from pdnstudy_workflow.readings import axis_factors, design_rows, reading_records

    rows = design_rows(cfg, space)
    rec = reading_records(cfg, space, rows)
    factors = axis_factors(space)
    shared = {a for a, f in factors.items() if f == SHARED}
    assert {"calibration_objective", "workspace_region", "settling_band", "rbf_sigma"} <= shared
    assert factors["mc_sd"] == "montecarlo" and factors["torque_instant"] == "regulation"
    for r in rows:
        moved = {a for a, i in r["reading"].items() if i}
        for stage in ("calibration", "rbf"):
            same = rec[r["reading_id"]][stage]["key"] == rec["default"][stage]["key"]
            if not moved & shared:
                assert same, (r["reading_id"], stage)
        if r["role"] == "grid":                                  # a grid reading moves one factor's axes
            assert len({factors[a] for a in moved}) == 1 and not moved & shared, r["reading_id"]
    assert len({v["calibration"]["key"] for v in rec.values()}) <= 1 + sum(
        len(a["values"]) - 1 for a in space["axes"] if a["id"] in shared)


def test_axis_reach_says_what_each_axis_moves_alone_and_which_axes_are_moot():
    """x0's value changes the families of claims a and b (b through a family of two); x1's value changes
    only claim c, which the seed replicates flip: x1 is moot at the default, x0 is not."""
    space = _grid_space([2, 2])
    rows = [{"reading_id": R.reading_id(space, r), "role": role, "reading": r}
            for role, r in (("default", {}), ("one_at_a_time", {"x0": 1}), ("one_at_a_time", {"x1": 1}))]
    fam = {"b": "fam_b", "b2": "fam_b"}
    verdicts = [{"a": NOT, "b": NOT, "b2": REP, "c": REP}, {"a": REP, "b": REP, "b2": REP, "c": REP},
                {"a": NOT, "b": NOT, "b2": REP, "c": PART}]
    audits = {r["reading_id"]: full_audit(v, families=fam) for r, v in zip(rows, verdicts)}
    table = R.readings_table(space, rows, audits)
    flips = pd.DataFrame({"claim_id": ["a", "b", "b2", "c"], "flips": [False, False, False, True]})
    reach = R.tables.axis_reach(space, table, audits, flips).set_index("axis")
    assert reach.loc["x0", "n_changed"] == 2 and reach.loc["x0", "n_beyond_noise"] == 2
    assert reach.loc["x0", "families"] == "a;fam_b" and not reach.loc["x0", "axis_moot"]
    assert reach.loc["x1", "n_changed"] == 1 and reach.loc["x1", "n_beyond_noise"] == 0
    assert reach.loc["x1", "axis_moot"]
    assert list(reach["n_plausible"]) == [1, 1] and not reach["value_refuted"].any()
    refuted = table.assign(refuted_by=["", "", "some_check"])
    got = R.tables.axis_reach(space, refuted, audits, flips).set_index("axis")
    assert got["value_refuted"].tolist() == [False, True]
    # its one-at-a-time reading refuted, x1's value is refuted alone
    assert got["refuted_alone"].tolist() == [False, True] and not reach["refuted_alone"].any()
    # without the noise baseline's flip, x1 moves claim c: no longer moot
    still = R.tables.axis_reach(space, table, audits, flips.assign(flips=False)).set_index("axis")
    assert not still.loc["x1", "axis_moot"]


def test_restricting_the_axes_drops_the_pins_of_the_axes_left_out():
    from pdnstudy_workflow.readings import restrict_space

    space = _grid_space([2, 2])
    space["checks"] = [{"id": "c0", "what": "a ratio", "kind": "ratio", "claims": ["a", "b"],
                        "implies": {"axis": "x0", "value": "v1", "why": "a number pins it"}},
                       {"id": "c1", "what": "a ratio", "kind": "ratio", "claims": ["a", "b"],
                        "implies": {"axis": "x1", "value": "v1", "why": "a number pins it"}}]
    kept = restrict_space(space, ["x1"])
    assert R.axis_ids(kept) == ["x1"] and [c["id"] for c in kept["checks"]] == ["c0", "c1"]
    assert "implies" not in kept["checks"][0] and kept["checks"][1]["implies"]["axis"] == "x1"
    assert restrict_space(space, []) is space

