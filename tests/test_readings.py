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

from pdnstudy import readings as R
from pdnstudy.checks import check_config
from pdnstudy.workspace import workspace_points

matplotlib.use("Agg")
REPO = Path(__file__).resolve().parents[1]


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


def _axis(aid, *sets):
    return {"id": aid, "what": f"axis {aid}", "paper": {"section": "4", "quote": "a quote", "says": "silent"},
            "values": [{"id": f"v{i}", "reason": "a reason long enough", "set": s} for i, s in enumerate(sets)]}


@pytest.fixture
def toy(cfg):
    """Three axes over real config keys; value 0 is the default."""
    mc = cfg["montecarlo"]
    return {"version": 1, "checks": [], "axes": [
        _axis("sd", {"montecarlo": {"rel_sd": mc["rel_sd"]}}, {"montecarlo": {"rel_sd": 0.025}},
              {"montecarlo": {"rel_sd": 0.075}}),
        _axis("perturbed", {"montecarlo": {"mode": "coefficients", "perturb": "all"}},
              {"montecarlo": {"mode": "physical", "perturb": "payload"}}),
        _axis("band", {"metrics": {"settling_band": 0.05}}, {"metrics": {"settling_band": 0.02}},
              {"metrics": {"settling_band": 0.1}}),
    ]}


# ------------------------------------------------------------------ the axis file
def test_axis_file_is_valid_and_every_value_gives_a_valid_config(cfg, schema, config_schema, monkeypatch):
    """load_readings runs check_config on every non-default value (counted here) and the default
    is the first value of every axis."""
    checked = []
    monkeypatch.setattr(R.space, "check_config", lambda c, s: (checked.append(c), check_config(c, s)))
    space = R.load_readings(REPO / "data" / "readings.yaml", cfg, schema, config_schema)
    assert len(checked) == sum(len(a["values"]) - 1 for a in space["axes"])
    for axis in space["axes"]:
        assert R.deep_merge(cfg, axis["values"][0]["set"]) == cfg, axis["id"]     # first value = default
        assert all(R.deep_merge(cfg, v["set"]) != cfg for v in axis["values"][1:]), axis["id"]


def test_axis_file_covers_the_issue_axes_and_more(space):
    ids = set(R.axis_ids(space))
    issue = {"mc_sd", "mc_distribution", "mc_perturbed", "mc_controller_gravity", "settling_band",
             "settling_reference", "mc_horizon", "calibration_objective", "workspace_layout", "workspace_region",
             "owl_geometry", "tracking_start", "disturbance_window"}
    assert issue <= ids
    assert len(ids - issue) >= 5
    by = {a["id"]: a for a in space["axes"]}
    assert [v["set"]["montecarlo"]["rel_sd"] for v in by["mc_sd"]["values"]] == [0.05, 0.025, 0.075]
    assert len(by["calibration_objective"]["values"]) >= 3
    for axis in space["axes"]:
        assert axis["paper"]["quote"] and axis["paper"]["section"]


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
    n_oat = sum(len(a["values"]) - 1 for a in space["axes"])
    roles = pd.Series([r["role"] for r in d]).value_counts()
    assert roles["default"] == 1 and roles["one_at_a_time"] == n_oat and roles["sample"] == 64
    assert len(d) == 1 + n_oat + 64
    assert d[0]["reading_id"] == "default"
    keys = [tuple(r["reading"][a] for a in R.axis_ids(space)) for r in d]
    assert len(set(keys)) == len(keys) and len({r["reading_id"] for r in d}) == len(d)
    for r in d:                                                   # ids are the readings' own ids
        assert r["reading_id"] == R.reading_id(space, r["reading"])
    for r in d:
        if r["role"] == "one_at_a_time":
            assert sum(v != 0 for v in r["reading"].values()) == 1
    assert [r["reading_id"] for r in R.design(space, cfg["seed"], 64)] == [r["reading_id"] for r in d]
    other = R.design(space, cfg["seed"] + 1, 64)
    sampled = {r["reading_id"] for r in d if r["role"] == "sample"}
    assert {r["reading_id"] for r in other if r["role"] == "sample"} != sampled
    # a longer sample extends the shorter one (same stream)
    longer = R.design(space, cfg["seed"], 80)
    assert [r["reading_id"] for r in longer[:len(d)]] == [r["reading_id"] for r in d]


def test_sampled_design_configs_pass_the_config_check(space, cfg, config_schema):
    """Single values are checked by load_readings; combinations of them must pass too."""
    sample = [r for r in R.design(space, cfg["seed"], 64) if r["role"] == "sample"]
    assert len(sample) == 64
    for r in sample:
        check_config(R.reading_config(cfg, space, r["reading"]), config_schema)


def test_design_exhausts_a_small_space_and_honours_valid(toy):
    d = R.design(toy, 1, 64)
    assert len(d) == 3 * 2 * 3                                        # the whole factorial, once each
    assert len({r["reading_id"] for r in d}) == 18
    no_physical = R.design(toy, 1, 64, valid=lambda r: r["perturbed"] == 0)
    assert len(no_physical) == 9 and all(r["reading"]["perturbed"] == 0 for r in no_physical)
    t = R.design_table(toy, d[:3])
    assert list(t.columns) == ["reading_id", "sd", "perturbed", "band", "role", "label"]
    assert list(t["sd"]) == ["v0", "v1", "v2"]


# ------------------------------------------------------------------ synthetic audits
def audit(verdicts: dict, kinds: dict | None = None, values: dict | None = None) -> pd.DataFrame:
    rows = []
    for cid, v in verdicts.items():
        row = {"claim_id": cid, "verdict": v}
        if kinds is not None:
            row["kind"] = kinds.get(cid, "result")
        if values is not None and cid in values:
            row["paper_value"], row["reproduced_value"] = values[cid]
        rows.append(row)
    return pd.DataFrame(rows)


REP, PART, NOT, NC = "reproduced", "partly", "not reproduced", "not checkable"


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
    t = R.claim_robustness(ten_audits, threshold=0.9).set_index("claim_id")
    assert list(t.index) == ["a", "b", "c"]                              # consistency claim left out
    assert list(t.columns) == ["verdict_default", "n_readings", "n_reproduced", "fraction_reproduced",
                               "best_reading_id", "verdict_best", "robustness", "fraction_same_as_default"]
    assert t.loc["a", "n_reproduced"] == 9 and t.loc["a", "fraction_reproduced"] == pytest.approx(0.9)
    assert t.loc["a", "robustness"] == "robust"                          # 9/10 >= 90 %
    assert t.loc["b", "verdict_default"] == NOT and t.loc["b", "n_reproduced"] == 2
    assert t.loc["b", "fraction_same_as_default"] == pytest.approx(0.7)
    assert t.loc["b", "robustness"] == "depends on reading"
    assert t.loc["b", "best_reading_id"] == "r7"                          # r3 and r7 tie; r7 fits better
    assert t.loc["b", "verdict_best"] == REP
    assert t.loc["c", "robustness"] == "robust"                           # 9/10 partly, like the default
    assert t.loc["c", "best_reading_id"] == "r7" and t.loc["c", "verdict_best"] == REP
    assert (t["n_readings"] == 10).all()
    # a: every reproducing reading scores; default (score 1) vs r7 (3): r7 wins the tie on verdict
    assert t.loc["a", "best_reading_id"] == "r7"
    # at 8 of 10 the threshold decides
    t80 = R.claim_robustness(ten_audits, threshold=0.7).set_index("claim_id")
    assert t80.loc["b", "robustness"] == "robust"
    with pytest.raises(R.ReadingsError, match="default"):
        R.claim_robustness({"r1": ten_audits["r1"]}, threshold=0.9)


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
    checks = [{"id": "width", "what": "a CI", "kind": "width", "claims": ["lo", "hi"], "max_factor": 3.0},
              {"id": "ratio", "what": "ISE / L2", "kind": "ratio", "claims": ["ise", "l2"], "max_factor": 1.1}]
    verd = {"lo": REP, "hi": REP, "ise": REP, "l2": REP}
    audits = {
        "default": audit(verd, values={"lo": ("0.768", "0.760"), "hi": ("0.779", "0.790"),       # width 0.030
                                       "ise": ("3573", "3600"), "l2": ("1191", "1200")}),         # 3.0
        "wide": audit(verd, values={"lo": ("0.768", "0.70"), "hi": ("0.779", "0.80"),            # width 0.10
                                    "ise": ("3573", "6000"), "l2": ("1191", "1200")}),            # 5.0
        "flat": audit(verd, values={"lo": ("0.768", "0.77"), "hi": ("0.779", "0.77"),            # width 0
                                    "ise": ("3573", "p = 0.1"), "l2": ("1191", "1200")}),         # not a number
    }
    t = R.refutations(checks, audits).set_index(["reading_id", "check_id"])
    assert t.loc[("default", "width"), "factor"] == pytest.approx(0.030 / 0.011)
    assert not t.loc[("default", "width"), "refuted"] and not t.loc[("default", "ratio"), "refuted"]
    assert t.loc[("wide", "width"), "refuted"] and t.loc[("wide", "ratio"), "refuted"]
    assert t.loc[("wide", "ratio"), "factor"] == pytest.approx(5.0 / (3573 / 1191))
    assert t.loc[("flat", "width"), "refuted"]                           # a zero-width interval
    assert math.isnan(t.loc[("flat", "ratio"), "factor"]) and not t.loc[("flat", "ratio"), "refuted"]
    assert R.refuted_by(R.refutations(checks, audits)) == {"wide": ["width", "ratio"], "flat": ["width"]}


def test_real_checks_name_audited_claims(space):
    ids = {c["id"] for c in yaml.safe_load((REPO / "data" / "claims.yaml").read_text())}
    for c in space["checks"]:
        assert set(c["claims"]) <= ids, c["id"]


def test_readings_table_by_hand(toy):
    rows = R.design(toy, 1, 0)                                           # default + one at a time
    audits = {rows[0]["reading_id"]: audit({"a": REP, "b": NOT}),
              rows[1]["reading_id"]: audit({"a": REP, "b": REP, "c": PART})}
    t = R.readings_table(toy, rows, audits, refuted={rows[1]["reading_id"]: ["x", "y"]})
    assert list(t.columns) == ["reading_id", "sd", "perturbed", "band", "n_result", "n_reproduced", "n_partly",
                               "n_not_reproduced", "n_not_checkable", "role", "label", "refuted_by"]
    assert len(t) == 2                                                   # readings without audit left out
    assert t.iloc[0][["n_result", "n_reproduced", "n_not_reproduced"]].tolist() == [2, 1, 1]
    assert t.iloc[1][["n_result", "n_reproduced", "n_partly", "sd", "refuted_by"]].tolist() == [3, 2, 1, "v1", "x;y"]


# ------------------------------------------------------------------ search
def _grid_space(sizes):
    return {"version": 1, "checks": [], "axes": [
        {"id": f"x{i}", "what": "w", "paper": {"section": "1", "quote": "q", "says": "silent"},
         "values": [{"id": f"v{k}", "reason": "r", "set": {"s": {f"x{i}": k}}} for k in range(n)]}
        for i, n in enumerate(sizes)]}


def _audit_with_score(n: int) -> pd.DataFrame:
    return audit({f"c{i}": REP if i < n else NOT for i in range(40)})


def test_coordinate_ascent_finds_the_optimum_of_a_separable_score():
    space = _grid_space([3, 4, 3])
    target = {"x0": 2, "x1": 1, "x2": 0}
    calls = []

    def evaluate(reading):
        calls.append(R.reading_id(space, reading))
        return _audit_with_score(30 - sum(abs(reading[k] - target[k]) * (i + 1) for i, k in enumerate(target)))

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
        return _audit_with_score({(0, 0): 10, (1, 0): 5, (0, 1): 5, (1, 1): 20}[(reading["x0"], reading["x1"])])

    res = R.hill_climb(space, {"x0": 0, "x1": 0}, evaluate, max_rounds=10)
    assert res["best"] == {"x0": 0, "x1": 0} and res["score"] == 10 and res["rounds"] == 1
    # axes are visited in file order: from (1, 0), x0 moves back to (0, 0) first and stays there
    res = R.hill_climb(space, {"x0": 1, "x1": 0}, evaluate, max_rounds=10)
    assert res["best"] == {"x0": 0, "x1": 0} and res["path"] == [res["start_id"], "default"]
    # from (0, 1), x0 reaches the optimum (1, 1)
    res = R.hill_climb(space, {"x0": 0, "x1": 1}, evaluate, max_rounds=10)
    assert res["best"] == {"x0": 1, "x1": 1} and res["score"] == 20


# ------------------------------------------------------------------ figures
def test_figures_draw_every_reading_and_axis_value(toy, ten_audits):
    from pdnstudy.plots import readings as P

    m = R.verdict_matrix(ten_audits)
    assert m.shape == (3, 10)
    fig = P.specification_curve(m, best_id="r7")
    raster = fig.axes[1].images[0].get_array()
    assert raster.shape == (3, 10)
    # sorted by reproduced count: the best reading (3 reproduced) is the last column
    assert [a.get_gid() for a in fig.axes[0].lines if a.get_gid()] == ["reading_default", "reading_r7"]
    assert fig.axes[0].lines[0].get_ydata()[-1] == 3
    rows = R.design(toy, 1, 64)
    audits = {r["reading_id"]: _audit_with_score(r["reading"]["sd"] + 2 * r["reading"]["band"]) for r in rows}
    table = R.readings_table(toy, rows, audits)
    fig = P.axis_effects(toy, table)
    labels = [t.get_text() for t in fig.axes[0].get_yticklabels()]
    assert len(labels) == 8 and labels[0] == "sd = v0"
    oat = next(ln for ln in fig.axes[0].lines if ln.get_gid() == "one_at_a_time")
    assert list(oat.get_xdata()) == [0, 1, 2, 0, 0, 0, 2, 4]


@pytest.mark.parametrize("method", ["coordinate", "steepest"])
def test_search_frontier_replays_the_search_batch_by_batch(method):
    """A workflow that runs each frontier batch and asks again ends where the in-process search ends."""
    space = _grid_space([3, 4, 3, 2])
    target = {"x0": 1, "x1": 3, "x2": 0, "x3": 1}

    def evaluate(reading):
        return _audit_with_score(30 - sum(abs(reading[k] - target[k]) for k in target)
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
    audits = {"default": _audit_with_score(3), "r1": _audit_with_score(5), "r2": _audit_with_score(5)}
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
    blocked = R.design(space, cfg["seed"], 64, blocked_axes=expensive, n_blocks=4)
    assert [r["reading_id"] for r in blocked if r["role"] != "sample"] == \
        [r["reading_id"] for r in free if r["role"] != "sample"]            # same default and one-at-a-time part

    def combos(rows):
        return {tuple(r["reading"][a] for a in expensive) for r in rows if r["role"] == "sample"}

    assert len(combos(blocked)) <= 4 < len(combos(free))
    assert sum(r["role"] == "sample" for r in blocked) == 64
    assert len({r["reading_id"] for r in blocked}) == len(blocked)
    assert blocked == R.design(space, cfg["seed"], 64, blocked_axes=expensive, n_blocks=4)   # deterministic
    with pytest.raises(R.ReadingsError, match="blocked"):
        R.design(space, cfg["seed"], 4, blocked_axes=["nope"], n_blocks=2)


def test_blocked_design_exhausts_exactly_its_subspace(toy):
    # one block (the default's sd) x 2 x 3 = 6 pooled readings; the one-at-a-time part adds sd=v1, v2
    d = R.design(toy, 3, 64, blocked_axes=["sd"], n_blocks=1)
    assert sum(r["role"] != "sample" for r in d) == 1 + 2 + 1 + 2
    assert {r["reading"]["sd"] for r in d if r["role"] == "sample"} == {0}
    assert len(d) == 6 + 2                                                   # the pooled 6, plus sd = v1, v2


def test_report_tables_bundle(toy):
    rows = R.design(toy, 1, 0)
    a, b = rows[0]["reading_id"], rows[1]["reading_id"]
    audits = {b: audit({"x": REP, "y": NOT}), a: audit({"x": NOT, "y": REP})}
    t = R.report_tables({**toy, "checks": []}, rows, audits, threshold=0.9)
    assert list(t["readings"]["reading_id"]) == [a, b]                     # design order, not audit order
    assert set(zip(t["joint_inconsistency"]["claim_a"], t["joint_inconsistency"]["claim_b"])) == {("x", "y")}
    assert list(t["claim_robustness"]["robustness"]) == ["depends on reading"] * 2
    assert t["refutations"].empty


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
    assert len(d) == 3 * 3 + 1 * 3                                          # sd only varies with perturbed = v0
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


def test_searched_readings_can_be_best_but_do_not_count(toy):
    rows = R.design(toy, 1, 0)[:3]
    ids = [r["reading_id"] for r in rows]
    audits = {ids[0]: audit({"x": NOT}), ids[1]: audit({"x": NOT}), ids[2]: audit({"x": PART}),
              "rsearch": audit({"x": REP})}
    rows = rows + [{"reading_id": "rsearch", "role": "search", "reading": {"sd": 1, "band": 1}},
                   {"reading_id": ids[1], "role": "search", "reading": rows[1]["reading"]}]   # revisited
    t = R.report_tables(toy, rows, audits, threshold=0.5)
    rob = t["claim_robustness"].iloc[0]
    assert rob["n_readings"] == 3 and rob["n_reproduced"] == 0                 # the design only
    assert rob["best_reading_id"] == "rsearch" and rob["verdict_best"] == REP
    assert rob["robustness"] == "robust"                                        # 2 of 3 = default's verdict
    assert list(t["readings"]["reading_id"]) == [*ids, "rsearch"]               # each reading once
    assert list(t["readings"]["role"]) == ["default", "one_at_a_time", "one_at_a_time", "search"]


# ------------------------------------------------------------------ readings as DAG variants
def test_reused_stage_fraction_by_hand():
    from pdnstudy.readings.jobs import added_stage_keys, reused_stage_fraction

    rec = {"default": {"cal": {"key": "c0"}, "mc": {"key": "m0"}},
           "r1": {"cal": {"key": "c0"}, "mc": {"key": "m1"}},      # shares the calibration
           "r2": {"cal": {"key": "c0"}, "mc": {"key": "m1"}}}      # the same jobs as r1
    assert added_stage_keys(rec) == {("mc", "m1")}
    assert reused_stage_fraction(rec) == pytest.approx(1 - 1 / 4)
    assert reused_stage_fraction({"default": rec["default"]}) == 0.0


def test_design_readings_share_the_default_calibration_unless_they_change_its_inputs(cfg, space):
    from pdnstudy.keys import STAGES
    from pdnstudy.readings.jobs import blocked_sections, design_rows, reading_records

    rows = design_rows(cfg, space)
    rec = reading_records(cfg, space, rows)
    cal_sections = {p.split(".")[0] for p in STAGES["calibration"][0] + STAGES["workspace"][0]}
    assert cal_sections <= set(blocked_sections())
    blocked = set(R.axes_touching(space, blocked_sections()))
    for r in rows:
        moved = {a for a, i in r["reading"].items() if i}
        same = rec[r["reading_id"]]["calibration"]["key"] == rec["default"]["calibration"]["key"]
        if not moved & blocked:
            assert same, r["reading_id"]
    assert len({v["calibration"]["key"] for v in rec.values()}) <= 1 + sum(
        len(a["values"]) - 1 for a in space["axes"] if a["id"] in blocked) + cfg["readings"]["n_blocks"]
