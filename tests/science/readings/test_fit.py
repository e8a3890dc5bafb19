"""Tests for reading space v2: the balanced design, the printed precision, refutations in standard errors,
the distance to the paper and its held-out score, the noise baseline, and a search that never ends at a
contradicted or refuted reading. Small synthetic inputs; the one real-design test reads the real axis file."""

import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from scipy.stats import t as student_t

from helpers_readings import FIT, NOT, PART, REP, audit, audit_with_score, drawn_sample, full_audit, grid_space
from pdnstudy import readings as R
from pdnstudy.config import load_config, study_entropy
from pdnstudy.experiments.montecarlo import trial_factors
from pdnstudy.readings import fit as F
from pdnstudy.readings.design import balanced_column, confounded_pairs, plausible_values
from pdnstudy.readings.search import count_score
from pdnstudy.readings.space import axes_touching
from pdnstudy_workflow.readings import blocked_sections, design_rows, load_space

REPO = Path(__file__).resolve().parents[3]


# ------------------------------------------------------------------ the design
@pytest.fixture(scope="module")
def real():
    cfg = load_config(REPO / "config" / "config.yaml")
    space = load_space(REPO / "data" / "readings.yaml", [])
    return cfg, space, design_rows(cfg, space)


def test_the_real_design_samples_every_plausible_value_and_keeps_misreports_apart(real):
    cfg, space, rows = real
    rc = cfg["readings"]
    sample = [r for r in rows if r["role"] == "sample"]
    assert 0 < len(sample) <= rc["n_sample"]
    for a in space["axes"]:
        plausible = set(plausible_values(a))
        assert plausible == {i for i, v in enumerate(a["values"]) if v["text"] != "contradicts"}
        assert {r["reading"][a["id"]] for r in sample} == plausible, a["id"]     # every one, and only those
    # every contradicted value exactly once, as a misreport on the default; no other row takes one
    contradicted = sorted((a["id"], i) for a in space["axes"] for i, v in enumerate(a["values"])
                          if v["text"] == "contradicts")
    assert contradicted
    misreports = [r for r in rows if r["role"] == "misreport"]
    assert sorted(next((k, i) for k, i in r["reading"].items() if i) for r in misreports) == contradicted
    assert all(sum(i != 0 for i in r["reading"].values()) == 1 for r in misreports)
    for r in rows:
        if r["role"] != "misreport":
            assert not R.contradicted(space, r["reading"]), (r["role"], r["reading_id"])
    # no two axes confounded in the sample the study runs
    assert confounded_pairs({a: [r["reading"][a] for r in sample] for a in R.axis_ids(space)}) == []
    # blocking: at most n_blocks combinations of the axes that recalibrate
    blocked = axes_touching(space, blocked_sections())
    assert blocked
    assert len({tuple(r["reading"][a] for a in blocked) for r in sample}) <= rc["n_blocks"]
    # the draw itself is balanced: a free axis's values within one of each other, a blocked axis's within
    # one block's repeats (each block is taken n_sample / n_blocks times)
    drawn = drawn_sample(space, cfg["seed"], rc["n_sample"], blocked_axes=blocked, n_blocks=rc["n_blocks"])
    for a in space["axes"]:
        counts = pd.Series([r[a["id"]] for r in drawn]).value_counts()
        slack = -(-rc["n_sample"] // rc["n_blocks"]) if a["id"] in blocked else 1
        assert counts.max() - counts.min() <= slack, a["id"]
    # the noise baseline: the default under its further draws (draws - 1)
    seeds = [r for r in rows if r["role"] == "seed"]
    assert len(seeds) == cfg["draws"] - 1 > 0
    assert [r["overrides"]["montecarlo"]["replicate"] for r in seeds] == list(range(1, cfg["draws"]))
    assert all(r["reading"] == {} for r in seeds)
    assert len({r["reading_id"] for r in rows}) == len(rows)


def test_confounded_pairs_by_hand():
    assert confounded_pairs({"a": [0, 0, 1, 1], "b": [1, 1, 0, 0]}) == [("a", "b")]           # relabelled copy
    assert confounded_pairs({"a": [0, 1, 2, 0, 1, 2], "b": [2, 0, 1, 2, 0, 1]}) == [("a", "b")]
    assert confounded_pairs({"a": [0, 0, 1, 1], "b": [0, 1, 0, 1]}) == []                     # crossed
    assert confounded_pairs({"a": [0, 0, 0, 0], "b": [0, 0, 0, 0]}) == []                     # constant: no effect
    assert confounded_pairs({"a": [0, 1, 2, 0, 1, 2], "b": [0, 0, 1, 0, 0, 1]}) == []         # nested, not 1 to 1
    three = {"a": [0, 1, 0, 1, 0, 1], "b": [0, 0, 1, 1, 2, 2], "c": [1, 0, 1, 0, 1, 0]}
    assert confounded_pairs(three) == [("a", "c")]


def test_a_small_sample_is_redrawn_until_no_axes_are_confounded():
    """Two two-valued axes over four readings are confounded in a third of the balanced draws; the design
    redraws those, and a space that cannot be drawn unconfounded is refused."""
    space = grid_space([2, 2, 3])
    for seed in range(20):
        drawn = drawn_sample(space, seed, 4)
        assert confounded_pairs({a: [r[a] for r in drawn] for a in R.axis_ids(space)}) == [], seed
    with pytest.raises(R.ReadingsError, match="confounded"):
        drawn_sample(grid_space([2, 2]), 0, 2)                             # two readings: always 1 to 1


def test_balanced_column_counts():
    rng = np.random.default_rng(0)
    col = balanced_column([0, 2, 3], 10, rng)
    counts = pd.Series(col).value_counts()
    assert len(col) == 10 and set(counts.index) == {0, 2, 3}
    assert sorted(counts) == [3, 3, 4]                                     # n // k or one more
    assert sorted(pd.Series(balanced_column([5, 6], 7, rng)).value_counts()) == [3, 4]
    assert sorted(balanced_column([0, 1, 2, 3], 8, rng).tolist()) == [0, 0, 1, 1, 2, 2, 3, 3]
    orders = {tuple(balanced_column(range(4), 8, np.random.default_rng(s))) for s in range(5)}
    assert len(orders) > 1                                                 # a random order, not a fixed one


# ------------------------------------------------------------------ printed numbers
@pytest.mark.parametrize("text, expected", [
    ("0.260", (0.26, 0.0005)), ("3573", (3573.0, 0.5)), ("1.5e-3", (0.0015, 0.00005)), ("-2.9", (-2.9, 0.05)),
    (" 12.50 ", (12.5, 0.005)), ("2E+3", (2000.0, 500.0)), (3573, (3573.0, 0.5)), (0.26, (0.26, 0.005)),
])
def test_printed_number_gives_the_value_and_half_its_last_digit(text, expected):
    value, half = F.printed_number(text)
    assert value == pytest.approx(expected[0]) and half == pytest.approx(expected[1])


@pytest.mark.parametrize("text", ["< 0.5", "best PD", "", "n/a", "0.26 s", None, True, float("nan")])
def test_printed_number_refuses_what_is_not_a_plain_number(text):
    assert F.printed_number(text) is None


# ------------------------------------------------------------------ refutations
WIDTH = {"id": "w", "what": "a CI width", "kind": "width", "claims": ["lo", "hi"]}


def ci_audit(lo, hi, paper=("0.768", "0.779")) -> pd.DataFrame:
    return audit({"lo": REP, "hi": REP}, values={"lo": (paper[0], lo), "hi": (paper[1], hi)})


def test_refutation_boundary_in_standard_errors():
    """se = sqrt(2 s^2 + p^2): s the width's standard deviation over the seed draws, p the printed
    precision (half a unit of 0.768 and of 0.779, combined); refuted beyond Student's t critical value with
    one degree of freedom fewer than the draws (here 3 draws: t(0.995, 2))."""
    seeds = {0: ci_audit(0.70, 0.710), 1: ci_audit(0.70, 0.713), 2: ci_audit(0.70, 0.716)}   # 0.010, 0.013, 0.016
    s = 0.003
    p = math.hypot(0.0005, 0.0005)
    se = math.sqrt(2 * s * s + p * p)
    paper, z = 0.779 - 0.768, student_t.ppf(0.995, 2)
    audits = {"inside": ci_audit(0.70, 0.70 + paper + 0.999 * z * se),
              "outside": ci_audit(0.70, 0.70 + paper + 1.001 * z * se),
              "below": ci_audit(0.70, 0.70 + paper - 1.001 * z * se),
              "no_hi": audit({"lo": REP}, values={"lo": ("0.768", 0.70)}),
              "not_a_number": ci_audit(0.70, "PD 0.7; PDN 0.8")}
    t = F.refutations([WIDTH], audits, seeds, level=0.99).set_index("reading_id")
    assert t["critical"].tolist() == pytest.approx([z] * 5)
    assert t["se"].tolist() == pytest.approx([se] * 5)
    assert t["paper"].tolist() == pytest.approx([paper] * 5)
    assert t.loc["inside", "z_score"] == pytest.approx(0.999 * z)
    assert not t.loc["inside", "refuted"]
    assert t.loc["outside", "refuted"] and t.loc["below", "refuted"]
    for rid in ("no_hi", "not_a_number"):
        assert math.isnan(t.loc[rid, "reproduced"]) and math.isnan(t.loc[rid, "z_score"])
        assert not t.loc[rid, "refuted"]
    assert F.refuted_by(t.reset_index()) == {"outside": ["w"], "below": ["w"]}
    # the boundary tells the rule apart: with se = sqrt(s^2 + p^2) (the paper's width no draw) "inside" is refuted,
    # and so it is under a normal quantile (2.576) that ignores how few draws s comes from
    assert 0.999 * z * se > z * math.sqrt(s * s + p * p)
    assert 0.999 * z > 2.576


def test_refutation_without_a_printed_paper_number_refutes_nothing():
    seeds = {0: ci_audit(0.70, 0.710, ("0.768", "n/a")), 1: ci_audit(0.70, 0.713, ("0.768", "n/a"))}
    t = F.refutations([WIDTH], {"far": ci_audit(0.0, 5.0, ("0.768", "n/a"))}, seeds, level=0.99)
    assert math.isnan(t["paper"].iloc[0]) and math.isnan(t["se"].iloc[0]) and not t["refuted"].iloc[0]


def test_contradicted_and_admissible():
    space = grid_space([3, 2], contradicts={"x0": [2]})
    assert F.contradicted(space, {"x0": 2}) == ["x0=v2"] and F.contradicted(space, {"x0": 1, "x1": 1}) == []
    assert F.admissible(space, {"x0": 1}, [])
    assert not F.admissible(space, {"x0": 2}, [])                          # contradicted
    assert not F.admissible(space, {"x0": 1}, ["w"])                        # refuted


# ------------------------------------------------------------------ the distance
def test_member_terms_by_hand():
    """z2 = min(((ours - paper) / sigma)^2, max_z2), sigma^2 = h^2 + se^2 + (d paper)^2; else by verdict."""
    a = full_audit(
        {"mc1_m1": PART, "mc1_m2": NOT, "mc1_m3": REP, "mc1_tw": NOT, "trk_p": PART, "trk_q": NOT, "trk_big": NOT,
         "trk_nc": "not checkable", "trk_im": NOT, "trk_pr": NOT, "trk_du": NOT},
        values={"mc1_m1": ("0.260", 0.30), "mc1_m3": ("10", 10.5), "mc1_tw": ("0.260", 9.0),
                "trk_q": ("0.5", "PD 1; PDN 2"), "trk_big": ("1.0", 3.0)},
        families={"mc1_m2": "mc1_m1", "mc1_m3": "mc1_m1", "mc1_tw": "mc1_m1", "trk_im": "trk_x", "trk_pr": "trk_x",
                  "trk_du": "trk_x"},
        roles={"mc1_m3": "bound", "mc1_tw": "twin", "trk_im": "implied", "trk_pr": "probe", "trk_du": "duplicate"})
    spread = pd.Series({"mc1_m1": 0.01, "mc1_m3": np.nan})
    m = F.member_terms(a, spread, FIT).set_index("claim_id")
    assert list(m.columns) == ["family", "experiment", "z2"]
    assert list(m.index) == ["mc1_m1", "mc1_m2", "mc1_m3", "trk_p", "trk_q", "trk_big"]   # no twin, nc, ...
    assert m.loc["mc1_m1", "z2"] == pytest.approx(0.04 ** 2 / (0.0005 ** 2 + 0.01 ** 2 + (0.05 * 0.26) ** 2))
    assert m.loc["mc1_m3", "z2"] == pytest.approx(0.5 ** 2 / (0.5 ** 2 + 0 + 0.5 ** 2))       # unknown spread: 0
    assert m.loc["mc1_m2", "z2"] == 4.0 and m.loc["trk_p", "z2"] == 1.0                      # no numbers: verdict
    assert m.loc["trk_q", "z2"] == 4.0                                                      # ours not a number
    assert m.loc["trk_big", "z2"] == 16.0                                                   # 2^2 / 0.005, capped
    assert m.loc["mc1_m1", "experiment"] == "4 Monte Carlo" and m.loc["trk_p", "experiment"] == "6 Tracking"
    # without the seed spread the first member is further off
    bare = F.member_terms(a, None, FIT).set_index("claim_id")
    assert bare.loc["mc1_m1", "z2"] == pytest.approx(0.04 ** 2 / (0.0005 ** 2 + (0.05 * 0.26) ** 2))
    # one term per family: the mean of its members; the family of excluded members has none
    t = F.family_terms(a, spread, FIT).set_index("family")
    assert list(t.index) == ["mc1_m1", "trk_p", "trk_q", "trk_big"]
    z1 = m.loc[["mc1_m1", "mc1_m2", "mc1_m3"], "z2"].mean()
    assert t.loc["mc1_m1", "term"] == pytest.approx(z1) and t.loc["mc1_m1", "experiment"] == "4 Monte Carlo"
    assert F.distance(t.reset_index()) == pytest.approx((z1 + 1 + 4 + 16) / 4)
    assert F.distance(t.reset_index(), ["4 Monte Carlo"]) == pytest.approx(z1)
    assert F.distance(t.reset_index(), ["4 Monte Carlo"], exclude=True) == pytest.approx(7.0)
    assert math.isnan(F.distance(t.reset_index(), ["3 Regulation"]))


def test_a_family_weighs_one_term_whatever_its_members():
    three = full_audit({"f_a": NOT, "f_b": NOT, "f_c": NOT, "g": REP}, families={"f_b": "f_a", "f_c": "f_a"})
    one = full_audit({"f_a": NOT, "g": REP})
    assert F.distance(F.family_terms(three, None, FIT)) == F.distance(F.family_terms(one, None, FIT)) == 2.0
    assert F.member_terms(three, None, FIT)["z2"].mean() == 3.0             # what a per-member mean would give


def test_fit_table_holds_one_experiment_out():
    """A fits best in-sample, B best on X's families when Y is the one fitted; C fits all but is refuted."""
    def terms(x1, x2, y1):
        return pd.DataFrame({"family": ["fx1", "fx2", "fy1"], "experiment": ["X", "X", "Y"], "term": [x1, x2, y1]})

    t = {"default": terms(2, 2, 2), "A": terms(0, 0, 3), "B": terms(1, 1, 1.5), "C": terms(0, 0, 0)}
    f = F.fit_table(t, ["default", "A", "B"], converged=False)
    assert list(f.columns) == ["reading_id", "admissible", "distance", "heldout_family", "heldout_distance",
                               "default_heldout_distance", "converged"]
    inside = f[f["heldout_family"] == ""].set_index("reading_id")
    assert inside["distance"].to_dict() == pytest.approx({"default": 2.0, "A": 1.0, "B": 3.5 / 3, "C": 0.0})
    assert inside["admissible"].to_dict() == {"default": True, "A": True, "B": True, "C": False}
    assert min(["default", "A", "B"], key=inside["distance"].get) == "A"
    held = f[f["heldout_family"] != ""].set_index("heldout_family")
    assert list(held.index) == ["X", "Y"]
    # X held out: fitted on Y, B (1.5) beats A (3) and the default (2); scored on X: B 1, the default 2
    assert held.loc["X", "reading_id"] == "B" and held.loc["X", "distance"] == 1.5
    assert held.loc["X", "heldout_distance"] == 1.0 and held.loc["X", "default_heldout_distance"] == 2.0
    # Y held out: fitted on X, A (0) wins; scored on Y: A 3, the default 2
    assert held.loc["Y", "reading_id"] == "A" and held.loc["Y", "distance"] == 0.0
    assert held.loc["Y", "heldout_distance"] == 3.0 and held.loc["Y", "default_heldout_distance"] == 2.0
    assert not f["converged"].any() and held["admissible"].all()
    assert len(F.fit_table(t, [], converged=True)) == 4                    # no admissible reading: no held-out rows


# ------------------------------------------------------------------ the search
@pytest.mark.parametrize("method", ["coordinate", "steepest"])
def test_the_search_never_ends_at_a_contradicted_or_refuted_reading(method):
    """x0 = v2 is contradicted and x1 = v2 refuted; both would score best."""
    space = grid_space([3, 3], contradicts={"x0": [2]})
    evaluated = []

    def evaluate(reading):
        evaluated.append(dict(reading))
        return audit_with_score(10 + 5 * reading["x0"] + 5 * reading["x1"])

    def score_fn(rid, reading, audit):
        return -math.inf if reading["x1"] == 2 else count_score(rid, reading, audit)

    res = R.hill_climb(space, {"x0": 0, "x1": 0}, evaluate, max_rounds=10, method=method, score_fn=score_fn)
    assert res["best"] == {"x0": 1, "x1": 1} and res["score"] == 20 and res["converged"]
    assert all(r["x0"] != 2 for r in evaluated)                            # never even run
    refuted = {R.reading_id(space, r) for r in evaluated if r["x1"] == 2}
    assert refuted and all(res["evaluated"][rid] == -math.inf for rid in refuted)   # run, scored -inf, not chosen
    plain = R.hill_climb(space, {"x0": 0, "x1": 0}, evaluate, max_rounds=10, method=method)
    assert plain["best"] == {"x0": 1, "x1": 2}                             # the refuted reading, by count alone
    assert R.best_reading({"a": audit_with_score(3), "b": audit_with_score(9)},
                          {"a": {"x1": 0}, "b": {"x1": 2}}, score_fn) == "a"


def test_neighbours_skip_contradicted_values_unless_asked():
    space = grid_space([3, 3], contradicts={"x0": [2]})
    assert R.neighbours(space, {}) == [{"x0": 1, "x1": 0}, {"x0": 0, "x1": 1}, {"x0": 0, "x1": 2}]
    assert R.neighbours(space, {}, plausible_only=False) == [
        {"x0": 1, "x1": 0}, {"x0": 2, "x1": 0}, {"x0": 0, "x1": 1}, {"x0": 0, "x1": 2}]
    assert R.neighbours(space, {"x0": 1}, "x0") == [{"x0": 0, "x1": 0}]
    # from a contradicted reading the search can step back to a plausible value only
    assert R.neighbours(space, {"x0": 2}, "x0") == [{"x0": 0, "x1": 0}, {"x0": 1, "x1": 0}]


def test_the_scorer_puts_inadmissible_readings_at_minus_infinity():
    space = {**grid_space([2, 2], contradicts={"x1": [1]}), "checks": [WIDTH]}
    rows = [{"reading_id": "default", "role": "default", "reading": {}},
            {"reading_id": "seed1", "role": "seed", "reading": {}, "overrides": {"montecarlo": {"replicate": 1}}},
            {"reading_id": "seed2", "role": "seed", "reading": {}, "overrides": {"montecarlo": {"replicate": 2}}}]
    audits = {"default": ci_audit(0.70, 0.711), "seed1": ci_audit(0.70, 0.713), "seed2": ci_audit(0.70, 0.709)}
    score = F.scorer(space, rows, audits, {"refute_level": 0.99, "fit": FIT})
    ok = score("r", {"x0": 1}, ci_audit(0.70, 0.712))
    assert math.isfinite(ok) and ok == pytest.approx(-F.distance(F.family_terms(
        ci_audit(0.70, 0.712), F.seed_spread(F.seed_replicates(F.seed_audits_of(rows, audits))), FIT)))
    assert score("r", {"x1": 1}, ci_audit(0.70, 0.712)) == -math.inf      # contradicted
    assert score("r", {"x0": 1}, ci_audit(0.70, 0.90)) == -math.inf       # refuted: width 0.2


# ------------------------------------------------------------------ the noise baseline
def test_seed_replicates_spread_and_flips_by_hand():
    def draw(a_value, b_verdict, b_value):
        return audit({"a": REP, "b": b_verdict, "c": REP, "k": "consistent"}, kinds={"k": "consistency"},
                     values={"a": ("1", a_value), "b": ("0.5", b_value), "c": ("2", 2.0)})

    seeds = {0: draw(1.0, NOT, 0.5), 1: draw(2.0, PART, "n/a"), 2: draw(3.0, NOT, 0.7)}
    rep = F.seed_replicates(seeds)
    assert list(rep.columns) == ["claim_id", "seed", "verdict", "reproduced_value"]
    assert len(rep) == 9 and "k" not in set(rep["claim_id"])               # result claims only
    assert rep[rep["claim_id"] == "b"]["verdict"].tolist() == [NOT, PART, NOT]
    assert rep["seed"].tolist() == [0, 0, 0, 1, 1, 1, 2, 2, 2]
    spread = F.seed_spread(rep)
    assert spread["a"] == pytest.approx(1.0) and spread["b"] == pytest.approx(np.std([0.5, 0.7], ddof=1))
    assert spread["c"] == 0.0
    flips = F.seed_flips(rep).set_index("claim_id")
    assert list(flips.columns) == ["n_seeds", "verdict_mode", "stability", "flips"]
    assert flips.loc["a"].tolist() == [3, REP, 1.0, False]
    assert flips.loc["b", "verdict_mode"] == NOT and flips.loc["b", "stability"] == pytest.approx(2 / 3)
    assert flips.loc["b", "flips"] and not flips.loc["c", "flips"]
    one = F.seed_spread(F.seed_replicates({0: seeds[0]}))
    assert one.isna().all()                                                # one draw: no spread
    assert F.seed_replicates({}).empty


def test_seed_audits_of_the_rows():
    rows = [{"reading_id": "default", "role": "default", "reading": {}},
            {"reading_id": "seed1", "role": "seed", "reading": {}, "overrides": {"montecarlo": {"replicate": 1}}},
            {"reading_id": "seed2", "role": "seed", "reading": {}, "overrides": {"montecarlo": {"replicate": 2}}},
            {"reading_id": "r1", "role": "sample", "reading": {"x": 1}}]
    audits = {"default": audit({"a": REP}), "seed2": audit({"a": NOT}), "r1": audit({"a": PART})}
    got = F.seed_audits_of(rows, audits)
    assert sorted(got) == [0, 2] and got[0] is audits["default"] and got[2] is audits["seed2"]


# ------------------------------------------------------------------ the seed replicates' streams
def test_study_entropy_keeps_the_study_and_draws_replicates_apart():
    cfg = load_config(REPO / "config" / "config.yaml")
    assert cfg["montecarlo"]["replicate"] == 0
    assert study_entropy(cfg) == cfg["seed"]

    def factors(entropy):
        return trial_factors(entropy, 0, np.arange(6), 12, 0.05, 0.15)

    study = factors(study_entropy(cfg))
    assert np.array_equal(study, factors(cfg["seed"]))                   # replicate 0 is the study's own draw
    r1 = {**cfg, "montecarlo": {**cfg["montecarlo"], "replicate": 1}}
    r2 = {**cfg, "montecarlo": {**cfg["montecarlo"], "replicate": 2}}
    assert study_entropy(r1) == [cfg["seed"], 1]
    assert not np.allclose(factors(study_entropy(r1)), study)
    assert not np.allclose(factors(study_entropy(r1)), factors(study_entropy(r2)))
    assert not np.allclose(factors(study_entropy(r1)), factors(cfg["seed"] + 1))   # not the next seed either
