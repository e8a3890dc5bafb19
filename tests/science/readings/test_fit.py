"""Tests for the reading space's fit module: the printed precision, refutations in standard errors, admissibility
and the noise baseline. Small synthetic inputs."""

import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from scipy.stats import t as student_t

from helpers_readings import NOT, PART, REP, audit, grid_space
from pdnstudy.config import load_config, study_entropy
from pdnstudy.experiments.montecarlo import trial_factors
from pdnstudy.readings import fit as F

REPO = Path(__file__).resolve().parents[3]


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
# ------------------------------------------------------------------ the search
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
