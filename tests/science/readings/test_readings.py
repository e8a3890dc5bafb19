"""Tests for the reading space: data/readings.yaml and its schema, a reading's config merge and
id, the design, the search, and the report tables on small synthetic audits."""

import copy
import itertools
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
    drawn_sample,
    full_audit,
    load_readings,
    toy_space,
)
from helpers_readings import axis as _axis
from helpers_readings import grid_space as _grid_space
from pdnstudy import readings as R
from pdnstudy.checks import check_config
from pdnstudy.method.workspace import workspace_points
from pdnstudy.readings.design import plausible_values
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
    d = R.design(space, cfg["seed"], 64)
    texts = [(a["id"], i, v["text"]) for a in space["axes"] for i, v in enumerate(a["values"]) if i]
    n_oat = sum(t != "contradicts" for _, _, t in texts)
    n_mis = sum(t == "contradicts" for _, _, t in texts)
    roles = pd.Series([r["role"] for r in d]).value_counts()
    assert roles["default"] == 1 and roles["one_at_a_time"] == n_oat and roles["misreport"] == n_mis
    assert 0 < roles["sample"] <= 64
    assert len(d) == 1 + n_oat + n_mis + roles["sample"]
    assert d[0]["reading_id"] == "default"
    keys = [tuple(r["reading"][a] for a in R.axis_ids(space)) for r in d]
    assert len(set(keys)) == len(keys) and len({r["reading_id"] for r in d}) == len(d)
    for r in d:                                                   # ids are the readings' own ids
        assert r["reading_id"] == R.reading_id(space, r["reading"])
    text = {(a["id"], i): v["text"] for a in space["axes"] for i, v in enumerate(a["values"])}
    for r in d:
        moved = [(a, i) for a, i in r["reading"].items() if i]
        if r["role"] in ("one_at_a_time", "misreport"):
            assert len(moved) == 1
            assert (text[moved[0]] == "contradicts") == (r["role"] == "misreport")
        if r["role"] == "sample":                                 # sampled over the plausible values only
            assert all(text[m] != "contradicts" for m in moved)
    # the sample is the balanced draw without the readings already in the design (dropped, not redrawn)
    seen, expected = {k for k, r in zip(keys, d) if r["role"] != "sample"}, []
    for reading in drawn_sample(space, cfg["seed"], 64):
        k = tuple(reading.values())
        if k not in seen:
            seen.add(k)
            expected.append(reading)
    assert [r["reading"] for r in d if r["role"] == "sample"] == expected
    assert [r["reading_id"] for r in R.design(space, cfg["seed"], 64)] == [r["reading_id"] for r in d]
    other = R.design(space, cfg["seed"] + 1, 64)
    sampled = {r["reading_id"] for r in d if r["role"] == "sample"}
    assert {r["reading_id"] for r in other if r["role"] == "sample"} != sampled
    assert [r["reading_id"] for r in other if r["role"] != "sample"] == \
        [r["reading_id"] for r in d if r["role"] != "sample"]   # the seed draws the sample only


def test_the_sample_leaves_out_the_excluded_values_and_stays_balanced(space, cfg):
    """The design's second stage: values refuted one at a time never occur in the sample; every other
    plausible value of every axis does, as often as the others of its axis, and no two axes are confounded."""
    from pdnstudy.readings.design import balanced_sample, confounded_pairs, plausible_values

    by_id = {a["id"]: a for a in space["axes"]}
    exclude = {"mc_horizon": [1], "settling_algorithm": [1, 2]}
    rng = np.random.default_rng(7)
    sample = balanced_sample(space, 64, rng, exclude=exclude)
    ids = R.axis_ids(space)
    cols = {a: [r[i] for r in sample] for i, a in enumerate(ids)}
    assert set(cols["mc_horizon"]) == {0} and set(cols["settling_algorithm"]) == {0}
    for a in ids:
        keep = plausible_values(by_id[a], exclude.get(a, ()))
        counts = pd.Series(cols[a]).value_counts()
        assert set(counts.index) == set(keep), a
        assert counts.max() - counts.min() <= 1, a
    assert not confounded_pairs({a: np.asarray(c) for a, c in cols.items() if len(set(c)) > 1})
    d = R.design(space, cfg["seed"], 64, exclude=exclude)
    assert all(r["reading"]["mc_horizon"] == 0 for r in d if r["role"] == "sample")
    assert any(r["reading"]["mc_horizon"] == 1 for r in d if r["role"] == "one_at_a_time")   # still run alone


def test_refuted_one_at_a_time_values_are_the_refuted_oat_readings(toy):
    from pdnstudy_workflow.readings import refuted_one_at_a_time

    rows = [{"reading_id": rid, "role": role, "reading": reading} for rid, role, reading in (
        ("default", "default", {}), ("o1", "one_at_a_time", {"sd": 1}), ("o2", "one_at_a_time", {"sd": 2}),
        ("o3", "one_at_a_time", {"band": 1}), ("m1", "misreport", {"perturbed": 1}),
        ("s1", "sample", {"sd": 1, "band": 2}))]
    got = refuted_one_at_a_time(toy, rows, {"default", "o2", "o3", "m1", "s1"})
    assert got == {"sd": [2], "band": [1]}                 # only one-at-a-time readings prune their value
    assert refuted_one_at_a_time(toy, rows, set()) == {}


def test_sampled_design_configs_pass_the_config_check(space, cfg, config_schema):
    """Single values are checked by validate_readings; combinations of them must pass too."""
    sample = [r for r in R.design(space, cfg["seed"], 64) if r["role"] == "sample"]
    assert len(sample) == 64
    for r in sample:
        check_config(R.reading_config(cfg, space, r["reading"]), config_schema)


def test_design_exhausts_a_small_space_and_honours_valid(toy):
    """A sample larger than the space holds each reading once (duplicates dropped, not redrawn: the
    sample stays the balanced draw), and ``valid`` leaves readings out without redrawing."""
    d = R.design(toy, 1, 64)
    keys = [tuple(r["reading"].values()) for r in d]
    assert len(set(keys)) == len(keys) <= 3 * 2 * 3                   # at most the whole factorial, once each
    assert len({r["reading_id"] for r in d}) == len(d)
    drawn = drawn_sample(toy, 1, 64)
    for aid, n in (("sd", 3), ("perturbed", 2), ("band", 3)):           # the draw is balanced
        counts = pd.Series([r[aid] for r in drawn]).value_counts()
        assert len(counts) == n and counts.max() - counts.min() <= 1
    design_part = {tuple(r["reading"].values()) for r in d if r["role"] != "sample"}
    assert {tuple(r["reading"].values()) for r in d if r["role"] == "sample"} == \
        {tuple(r.values()) for r in drawn} - design_part
    no_physical = R.design(toy, 1, 64, valid=lambda r: r["perturbed"] == 0)
    assert no_physical and all(r["reading"]["perturbed"] == 0 for r in no_physical)
    # the rejected readings are not replaced: the sample is the full design's with perturbed = v0
    assert [r for r in no_physical if r["role"] == "sample"] == \
        [r for r in d if r["role"] == "sample" and r["reading"]["perturbed"] == 0]
    assert len(no_physical) <= 9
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
    assert R.result_counts(no_kind)["n_result"] == 2 and R.score(no_kind) == 1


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
    rows = R.design(toy, 1, 0)                                           # default, one at a time, misreport
    assert [r["role"] for r in rows] == ["default", "one_at_a_time", "one_at_a_time", "misreport",
                                         "one_at_a_time", "one_at_a_time"]
    audits = {rows[0]["reading_id"]: audit({"a": REP, "b": NOT}),
              rows[1]["reading_id"]: audit({"a": REP, "b": REP, "c": PART}),
              rows[3]["reading_id"]: audit({"a": NOT})}
    t = R.readings_table(toy, rows, audits, refuted={rows[1]["reading_id"]: ["x", "y"]},
                         distances={rows[0]["reading_id"]: 1.5, rows[3]["reading_id"]: 4.0})
    assert list(t.columns) == ["reading_id", "sd", "perturbed", "band", "n_result", "n_reproduced", "n_partly",
                               "n_not_reproduced", "n_not_checkable", "role", "label", "refuted_by", "contradicts",
                               "admissible", "distance"]
    assert len(t) == 3                                                   # readings without audit left out
    assert t.iloc[0][["n_result", "n_reproduced", "n_not_reproduced"]].tolist() == [2, 1, 1]
    assert t.iloc[0][["refuted_by", "contradicts", "admissible", "distance"]].tolist() == ["", "", True, 1.5]
    assert t.iloc[1][["n_result", "n_reproduced", "n_partly", "sd", "refuted_by"]].tolist() == [3, 2, 1, "v1", "x;y"]
    assert not t.iloc[1]["admissible"] and math.isnan(t.iloc[1]["distance"])     # refuted
    assert t.iloc[2][["role", "label", "contradicts", "refuted_by", "distance"]].tolist() == [
        "misreport", "perturbed=v1", "perturbed=v1", "", 4.0]
    assert not t.iloc[2]["admissible"]                                   # contradicted, though not refuted


# ------------------------------------------------------------------ search
def test_coordinate_ascent_finds_the_optimum_of_a_separable_score():
    space = _grid_space([3, 4, 3])
    target = {"x0": 2, "x1": 1, "x2": 0}
    calls = []

    def evaluate(reading):
        calls.append(R.reading_id(space, reading))
        return audit_with_score(30 - sum(abs(reading[k] - target[k]) * (i + 1) for i, k in enumerate(target)))

    start = {"x0": 0, "x1": 3, "x2": 2}
    known = {R.reading_id(space, start): evaluate(start)}
    calls.clear()
    res = R.hill_climb(space, start, evaluate, known=known, max_rounds=10)
    assert res["best"] == target and res["score"] == 30
    assert res["start_score"] == 30 - (2 + 2 * 2 + 3 * 2)
    assert len(calls) == len(set(calls))                                 # nothing evaluated twice
    assert R.reading_id(space, start) not in calls                       # the known audit was reused
    assert res["path"][0] == res["start_id"] and res["path"][-1] == res["best_id"]
    assert res["rounds"] == 2 and res["converged"]                       # one round of moves, one to confirm
    limited = R.hill_climb(space, start, evaluate, known=known, max_rounds=1)
    assert limited["rounds"] == 1 and not limited["converged"]           # moved in its only round
    assert set(res["audits"]) == set(res["evaluated"])


def test_coordinate_ascent_stops_at_a_coordinatewise_optimum():
    """A score that rewards moving both axes at once: coordinate ascent keeps the start (documented)."""
    space = _grid_space([2, 2])

    def evaluate(reading):
        return audit_with_score({(0, 0): 10, (1, 0): 5, (0, 1): 5, (1, 1): 20}[(reading["x0"], reading["x1"])])

    res = R.hill_climb(space, {"x0": 0, "x1": 0}, evaluate, max_rounds=10)
    assert res["best"] == {"x0": 0, "x1": 0} and res["score"] == 10 and res["rounds"] == 1
    # axes are visited in file order: from (1, 0), x0 moves back to (0, 0) first and stays there
    res = R.hill_climb(space, {"x0": 1, "x1": 0}, evaluate, max_rounds=10)
    assert res["best"] == {"x0": 0, "x1": 0} and res["path"] == [res["start_id"], "default"]
    # from (0, 1), x0 reaches the optimum (1, 1)
    res = R.hill_climb(space, {"x0": 0, "x1": 1}, evaluate, max_rounds=10)
    assert res["best"] == {"x0": 1, "x1": 1} and res["score"] == 20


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
    rows = R.design(toy, 1, 0)                                           # scores 0 .. 5 in design order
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


@pytest.mark.parametrize("method", ["coordinate", "steepest"])
def test_search_frontier_replays_the_search_batch_by_batch(method):
    """A workflow that runs each frontier batch and asks again ends where the in-process search ends."""
    space = _grid_space([3, 4, 3, 2])
    target = {"x0": 1, "x1": 3, "x2": 0, "x3": 1}

    def evaluate(reading):
        return audit_with_score(30 - sum(abs(reading[k] - target[k]) for k in target)
                                 + 3 * (reading["x0"] == 1 and reading["x1"] == 3))

    start = {"x0": 0, "x1": 0, "x2": 2, "x3": 0}
    direct = R.hill_climb(space, start, evaluate, method=method, max_rounds=10)
    audits, batches = {}, 0
    while True:
        to_run, result = R.search_frontier(space, start, audits, method=method, max_rounds=10)
        if not to_run:
            break
        batches += 1
        assert all(R.reading_id(space, r) not in audits for r in to_run)      # never asks twice
        audits.update({R.reading_id(space, r): evaluate(r) for r in to_run})
    assert result["best"] == direct["best"] == target
    assert result["path"] == direct["path"] and result["score"] == direct["score"] == 33
    assert set(result["evaluated"]) == set(direct["evaluated"]) == set(audits)
    if method == "steepest":
        # one batch per round: the start, then a batch of all 8 neighbours per move
        assert batches == 1 + len(result["path"])
        assert len(R.neighbours(space, start)) == 2 + 3 + 2 + 1
    with pytest.raises(R.ReadingsError, match="method"):
        R.hill_climb(space, start, evaluate, method="annealing", max_rounds=10)


def test_best_reading_is_the_first_of_the_top_scores():
    audits = {"default": audit_with_score(3), "r1": audit_with_score(5), "r2": audit_with_score(5)}
    assert R.best_reading(audits) == "r1"
    with pytest.raises(R.ReadingsError):
        R.best_reading({})


def test_changed_keys_name_only_what_differs(cfg, toy):
    assert R.changed_keys(cfg, toy, {}) == []
    assert R.changed_keys(cfg, toy, {"perturbed": 1, "band": 1}) == [
        "metrics.settling_band", "montecarlo.mode", "montecarlo.perturb"]
    # perturb "all" is the default: a value that repeats the default changes nothing there
    half = copy.deepcopy(toy)
    half["axes"][1]["values"][1]["set"] = {"montecarlo": {"mode": "physical", "perturb": "all"}}
    assert R.changed_keys(cfg, half, {"perturbed": 1}) == ["montecarlo.mode"]


def test_blocked_design_shares_the_expensive_axes(space, cfg):
    expensive = R.axes_touching(space, ["workspace", "simulation", "plant", "metrics", "calibration", "controllers"])
    assert {"calibration_objective", "workspace_layout", "settling_band", "torque_saturation"} <= set(expensive)
    assert "mc_sd" not in expensive and "owl_geometry" not in expensive
    free = R.design(space, cfg["seed"], 64)
    blocked = R.design(space, cfg["seed"], 64, blocked_axes=expensive, n_blocks=16)
    assert [r["reading_id"] for r in blocked if r["role"] != "sample"] == \
        [r["reading_id"] for r in free if r["role"] != "sample"]            # same default and one-at-a-time part

    def combos(rows):
        return {tuple(r["reading"][a] for a in expensive) for r in rows if r["role"] == "sample"}

    assert len(combos(blocked)) <= 16 < len(combos(free))
    sample = [r for r in blocked if r["role"] == "sample"]
    assert 0 < len(sample) <= 64
    by = {a["id"]: a for a in space["axes"]}
    for a in expensive:                                                      # the blocks are balanced too
        assert {r["reading"][a] for r in sample} == set(plausible_values(by[a])), a
    assert len({r["reading_id"] for r in blocked}) == len(blocked)
    assert blocked == R.design(space, cfg["seed"], 64, blocked_axes=expensive, n_blocks=16)   # deterministic
    with pytest.raises(R.ReadingsError, match="blocked"):
        R.design(space, cfg["seed"], 4, blocked_axes=["nope"], n_blocks=2)
    # four blocks cannot hold four two-valued axes unconfounded (only three pairs of balanced columns differ)
    grid = _grid_space([2, 2, 2, 2, 3])
    with pytest.raises(R.ReadingsError, match="confounded"):
        R.design(grid, 1, 16, blocked_axes=["x0", "x1", "x2", "x3"], n_blocks=4)
    assert R.design(grid, 1, 16, blocked_axes=["x0", "x1", "x2"], n_blocks=4)


def test_blocked_design_exhausts_exactly_its_subspace(toy):
    # one block (the default's sd) x 2 x 3 = 6 pooled readings; the one-at-a-time part adds sd=v1, v2
    d = R.design(toy, 3, 64, blocked_axes=["sd"], n_blocks=1)
    assert sum(r["role"] != "sample" for r in d) == 1 + 2 + 1 + 2
    assert {r["reading"]["sd"] for r in d if r["role"] == "sample"} == {0}
    assert len(d) == 6 + 2                                                   # the pooled 6, plus sd = v1, v2


def test_report_tables_bundle(toy):
    """Every table from one small design: two sampled readings, two seed replicates of the default."""
    def row(role, reading):
        return {"reading_id": R.reading_id(toy, reading), "role": role, "reading": reading}

    rows = [row("default", {}), row("one_at_a_time", {"sd": 1}), row("sample", {"sd": 2, "band": 1}),
            row("sample", {"sd": 1, "band": 2}), *seed_rows(2)]
    d, b, s1, s2 = (r["reading_id"] for r in rows[:4])
    base = full_audit({"x": NOT, "y": REP})
    audits = {b: full_audit({"x": REP, "y": NOT}), d: base, s1: full_audit({"x": REP, "y": NOT}), s2: base,
              "seed1": base, "seed2": full_audit({"x": NOT, "y": PART})}
    t = R.report_tables(toy, rows, audits, settings=SETTINGS)
    assert set(t) == {"readings", "claim_robustness", "family_robustness", "axis_influence", "joint_inconsistency",
                      "refutations", "seed_replicates", "axis_reach", "reading_fit"}
    # sd=1 alone flips x and y against the default; the replicates flip y: x beyond noise
    assert t["axis_reach"][["axis", "n_changed", "n_beyond_noise", "families"]].values.tolist() == [["sd", 2, 1, "x"]]
    assert list(t["readings"]["reading_id"]) == [d, b, s1, s2]        # design order, not audit order; no seeds
    assert t["readings"]["admissible"].all()
    assert list(t["readings"]["distance"]) == [2.0, 2.0, 2.0, 2.0]     # (4 + 0) / 2: verdicts, no numbers
    assert set(zip(t["joint_inconsistency"]["claim_a"], t["joint_inconsistency"]["claim_b"])) == {("x", "y")}
    rob = t["claim_robustness"].set_index("claim_id")
    assert list(rob["robustness"]) == ["depends on reading"] * 2        # 1 of the 2 sampled readings each
    assert (rob["n_readings"] == 2).all()
    assert t["refutations"].empty
    seeds = t["seed_replicates"]
    assert sorted(set(seeds["seed"])) == [0, 1, 2] and len(seeds) == 6
    assert seeds.set_index(["claim_id", "seed"]).loc[("y", 2), "verdict"] == PART
    fam = t["family_robustness"].set_index("family")
    assert list(fam.index) == ["x", "y"] and list(fam["verdict_default"]) == [NOT, REP]
    assert fam.loc["x", "share_reproduced_admissible"] == 0.5 and fam.loc["x", "n_admissible"] == 2
    assert fam.loc["x", "flipping_axis"] == "sd" and fam.loc["x", "flip_effect"] == 1.0   # the first of sd, band
    assert fam.loc["x", "reached_by"] == b and fam.loc["y", "reached_by"] == d
    assert fam.loc["x", "var_readings"] == pytest.approx(8.0)           # terms 0 and 4
    assert fam.loc["x", "var_seeds"] == 0.0
    assert fam.loc["y", "var_seeds"] == pytest.approx(1 / 3)            # terms 0, 0, 1 (partly)
    eta = t["axis_influence"].set_index(["family", "axis"])["eta2"]
    assert eta[("x", "sd")] == 1.0 and eta[("x", "band")] == 1.0 and eta[("x", "perturbed")] == 0.0
    fit = t["reading_fit"]
    assert list(fit["reading_id"][:4]) == [d, b, s1, s2] and (fit["heldout_family"][:4] == "").all()
    held = fit[fit["heldout_family"] != ""]
    assert list(held["heldout_family"]) == ["7 Other"] and held["heldout_distance"].iloc[0] == 2.0
    with pytest.raises(R.ReadingsError, match="default"):
        R.report_tables(toy, rows, {b: audits[b]}, settings=SETTINGS)


def test_moot_axes_collapse_readings(cfg, schema, toy):
    """Under a value that makes an axis moot, readings differing only there are one reading."""
    m = copy.deepcopy(toy)
    m["axes"][1]["values"][1]["moot"] = ["sd"]            # physical payload: pretend the sd is unused
    R.validate_readings(m, cfg, schema)
    a, b = {"perturbed": 1, "sd": 2}, {"perturbed": 1}
    assert R.canonical_reading(m, a) == {"sd": 0, "perturbed": 1, "band": 0}
    assert R.reading_id(m, a) == R.reading_id(m, b) and R.reading_config(cfg, m, a) == R.reading_config(cfg, m, b)
    assert R.reading_id(m, {"sd": 2}) != R.reading_id(m, {"sd": 0})          # not moot under the default
    d = R.design(m, 1, 64)
    assert len({r["reading_id"] for r in d}) == len(d) <= 3 * 3 + 1 * 3       # sd only varies with perturbed = v0
    assert all(r["reading"]["sd"] == 0 for r in d if r["reading"]["perturbed"] == 1)
    drawn = drawn_sample(m, 1, 64)                                           # 32 draws with perturbed = v1 ...
    assert sum(r["perturbed"] == 1 for r in drawn) == 32
    assert {R.reading_id(m, r) for r in drawn if r["perturbed"] == 1} == {
        R.reading_id(m, {"perturbed": 1, "band": k}) for k in range(3)}     # ... are at most 3 readings
    assert {r["reading_id"] for r in d} == {r["reading_id"] for r in d if r["role"] != "sample"} | {
        R.reading_id(m, r) for r in drawn}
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


def test_searched_readings_can_be_best_but_do_not_count(toy):
    def row(role, reading):
        return {"reading_id": R.reading_id(toy, reading), "role": role, "reading": reading}

    rows = [row("default", {}), row("sample", {"sd": 1, "band": 1}), row("sample", {"sd": 2, "perturbed": 1})]
    ids = [r["reading_id"] for r in rows]
    audits = {ids[0]: full_audit({"x": NOT}), ids[1]: full_audit({"x": NOT}), ids[2]: full_audit({"x": PART}),
              "rsearch": full_audit({"x": REP})}
    rows = rows + [{"reading_id": "rsearch", "role": "search", "reading": {"sd": 1, "band": 2}},
                   {"reading_id": ids[1], "role": "search", "reading": rows[1]["reading"]}]   # revisited
    t = R.report_tables(toy, rows, audits, settings={**SETTINGS, "robust_fraction": 0.5})
    rob = t["claim_robustness"].iloc[0]
    assert rob["n_readings"] == 2 and rob["n_reproduced"] == 0                 # the balanced sample only
    assert rob["best_reading_id"] == "rsearch" and rob["verdict_best"] == REP
    assert rob["robustness"] == "robust"                                        # 1 of 2 = default's verdict
    assert list(t["readings"]["reading_id"]) == [*ids, "rsearch"]               # each reading once
    assert list(t["readings"]["role"]) == ["default", "sample", "sample", "search"]
    assert t["family_robustness"].set_index("family").loc["x", "reached_by"] == "rsearch"
    assert t["family_robustness"]["n_admissible"].tolist() == [2]               # the search is not sampled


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
    from pdnstudy_workflow.readings import blocked_sections, design_rows, reading_records
    from pdnstudy_workflow.registry import STAGES

    rows = design_rows(cfg, space)
    rec = reading_records(cfg, space, rows)
    cal_sections = {p.split(".")[0] for p in STAGES["calibration"].config + STAGES["workspace"].config}
    assert cal_sections <= set(blocked_sections())
    blocked = set(R.axes_touching(space, blocked_sections()))
    for r in rows:
        moved = {a for a, i in r["reading"].items() if i}
        same = rec[r["reading_id"]]["calibration"]["key"] == rec["default"]["calibration"]["key"]
        if not moved & blocked:
            assert same, r["reading_id"]
    assert len({v["calibration"]["key"] for v in rec.values()}) <= 1 + sum(
        len(a["values"]) - 1 for a in space["axes"] if a["id"] in blocked) + cfg["readings"]["n_blocks"]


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
    # its one-at-a-time reading refuted, x1's value is what the sample leaves out (jobs.refuted_one_at_a_time)
    assert got["sample_pruned"].tolist() == [False, True] and not reach["sample_pruned"].any()
    from pdnstudy_workflow.readings import refuted_one_at_a_time
    assert refuted_one_at_a_time(space, rows, {rows[2]["reading_id"]}) == {"x1": [1]}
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


def test_the_search_climbs_from_several_starts_and_keeps_the_best_end(cfg, monkeypatch):
    """Two local optima: from the design's best reading the climb stops at once (no neighbour is better);
    from the second-best it reaches the better optimum. One start keeps the first, two keep the second,
    and the result says where each climb began and ended."""
    from pdnstudy_workflow import readings as jobs

    space = _grid_space([3, 2, 3])
    score = {(0, 0, 0): 5.0, (2, 1, 1): 4.0, (2, 1, 2): 10.0, (1, 0, 0): 1.0}

    def by_reading(rid, reading, audit):
        full = R.full_reading(space, reading)
        return score.get(tuple(full[a] for a in R.axis_ids(space)), 0.0)

    monkeypatch.setattr(jobs, "scorer", lambda *a, **k: by_reading)
    monkeypatch.setattr(jobs, "reading_valid", lambda *a, **k: True)
    every = [dict(zip(R.axis_ids(space), idx)) for idx in itertools.product(range(3), range(2), range(3))]
    audits = {R.reading_id(space, r): pd.DataFrame() for r in every}
    rows = [{"reading_id": R.reading_id(space, dict(zip(R.axis_ids(space), idx))), "role": role,
             "reading": dict(zip(R.axis_ids(space), idx))}
            for idx, role in (((0, 0, 0), "default"), ((1, 0, 0), "one_at_a_time"), ((2, 1, 1), "sample"))]
    plans = {}
    for n in (1, 2):
        c = copy.deepcopy(cfg)
        c["readings"]["search_starts"] = n
        plans[n] = jobs.search_step(c, space, rows, audits, step=0, max_rounds=5, method="steepest")
    one, two = plans[1]["result"], plans[2]["result"]
    assert plans[1]["done"] and plans[2]["done"]
    assert one["best_id"] == rows[0]["reading_id"] and one["score"] == 5.0
    assert two["best_id"] == R.reading_id(space, {"x0": 2, "x1": 1, "x2": 2}) and two["score"] == 10.0
    assert plans[2]["start_ids"] == [rows[0]["reading_id"], rows[2]["reading_id"]]
    assert [(s["start_id"], s["best_id"]) for s in two["starts"]] == [
        (rows[0]["reading_id"], rows[0]["reading_id"]), (rows[2]["reading_id"], two["best_id"])]
    assert two["start_id"] == rows[2]["reading_id"] and two["converged"]
    assert set(one["evaluated"]) < set(two["evaluated"])
