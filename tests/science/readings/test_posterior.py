"""Tests for reading space v3: the interval likelihood (against its closed form by quadrature), the paper's printed
numbers read from raw text, the factorised posterior (the product of factors against the joint enumerated on a
small grid), the probability of reproduction without a claim's own family, the Bayes factors of contradicted
values, the check of the factorisation, the pinned latents (against a direct solve) and the calibration on
synthetic papers."""

import itertools
import math

import numpy as np
import pandas as pd
import pytest
from scipy.integrate import quad
from scipy.stats import norm

from helpers_readings import grid_space
from pdnstudy import readings as R
from pdnstudy.readings import latents as LT
from pdnstudy.readings import likelihood as L
from pdnstudy.readings import posterior as P


# ------------------------------------------------------------------ the likelihood
@pytest.mark.parametrize("p, h, x, s", [(1.0, 0.05, 1.02, 0.03), (-107.46, 0.005, -107.4, 0.1), (0.0, 0.5, 3.0, 1.0),
                                        (12.69, 0.005, 13.19, 0.0127), (1.0, 0.05, 0.9, 0.03),
                                        (-107.46, 0.005, -109.6, 0.5), (0.0, 0.5, -3.0, 1.0)])
def test_interval_likelihood_is_the_normal_mass_of_the_printed_interval(p, h, x, s):
    mass, _ = quad(lambda y: norm.pdf(y, x, s), p - h, p + h, epsabs=0, epsrel=1e-12, limit=200,
                   points=[x] if p - h < x < p + h else None)
    got = float(L.interval_loglik(p, h, x, s))
    if mass > 1e-300:
        assert got == pytest.approx(math.log(mass), rel=1e-9, abs=1e-12)
    # far in a tail the log stays finite and follows the Gaussian tail's log
    far = float(L.interval_loglik(p, h, p + 60 * s + h, s))
    assert math.isfinite(far) and far < -1000


@pytest.mark.parametrize("p, h, x, s", [(0.0, 0.5, 40.0, 1.0), (0.0, 0.5, -40.0, 1.0), (-22.5, 2.5, -12.3, 0.0225),
                                        (5.75, 0.005, 6.11, 0.00575), (1.0, 1e-4, 1.0 - 3e-3, 1e-4)])
def test_interval_likelihood_far_in_either_tail_against_arbitrary_precision(p, h, x, s):
    """Where the mass underflows a float, the log still matches an arbitrary-precision evaluation of
    log(Phi(b) - Phi(a)) (mpmath, 50 digits), on either side of the interval."""
    import mpmath

    mpmath.mp.dps = 50
    a, b = (mpmath.mpf(p) - h - x) / s, (mpmath.mpf(p) + h - x) / s
    if a + b > 0:                                  # both in the upper tail: the same mass from the lower one
        a, b = -b, -a
    exact = mpmath.log(mpmath.ncdf(b) - mpmath.ncdf(a))
    assert float(L.interval_loglik(p, h, x, s)) == pytest.approx(float(exact), rel=1e-9)


def test_interval_likelihood_without_spread_is_the_indicator():
    assert L.interval_loglik(1.0, 0.05, 1.04, 0.0) == 0.0
    assert L.interval_loglik(1.0, 0.05, 1.06, 0.0) == -math.inf
    both = L.interval_loglik([1.0, 1.0], [0.05, 0.05], [1.0, 1.2], [0.0, 0.1])
    assert both[0] == 0.0 and both[1] == pytest.approx(math.log(norm.cdf(-1.5) - norm.cdf(-2.5)))


def test_printed_intervals_read_the_raw_digits():
    text = """
- {id: a, kind: result, check: value, value: 157.20}
- {id: b, kind: result, check: value, value: 2.5, paper_text: around 2.5, rule: {half_width: 0.5}}
- {id: c, kind: result, check: value, value: {expr: x * 2, inputs: {x: 1}}}
- {id: d, kind: result, check: ranking, value: [PD, PDN]}
- {id: e, kind: result, check: value, value: 0.0050, paper_text: '0.0050'}
- {id: f, kind: result, check: value, value: -2.9}
"""
    import yaml

    claims = yaml.safe_load(text)
    got = L.printed_intervals(text, claims)
    assert got == {"a": (157.2, pytest.approx(0.005)), "b": (2.5, 0.5), "e": (0.005, pytest.approx(0.00005)),
                   "f": (-2.9, pytest.approx(0.05))}     # 157.20 keeps its trailing zero; implied and rankings out


def _audit(rows):
    cols = ["claim_id", "kind", "family", "role", "verdict", "rel_diff", "reproduced_value", "u_ours", "u_paper"]
    return pd.DataFrame(rows, columns=cols)


def test_member_loglik_composes_the_uncertainty_and_leaves_out_what_it_should():
    audit = _audit([
        ("mc_Ts", "result", "f1", "primary", "partly", 0.1, "1.1", 0.196, 0.098),
        ("tau", "result", "f2", "primary", "reproduced", -0.02, "-98", 0.0, 0.0),
        ("twin", "result", "f2", "twin", "reproduced", 0.0, "1", 0.0, 0.0),
        ("stand", "result", "f3", "primary", "reproduced", 0.0, "1", 0.0, 0.0),
        ("nc", "result", "f4", "primary", "not checkable", math.nan, "", math.nan, math.nan),
        ("setup", "setup", "s", "primary", "as configured", 0.0, "1", 0.0, 0.0),
    ])
    printed = {"mc_Ts": (1.0, 0.0005), "tau": (-100.0, 0.005), "twin": (1.0, 0.5), "stand": (1.0, 0.5),
               "nc": (1.0, 0.5), "setup": (1.0, 0.5)}
    cols = {"mc_Ts": "Ts1_s", "tau": "tau1_peak_Nm"}
    disc = {"time": 0.01, "amplitude": 0.001, "final_error": 0.05, "integral_error": 0.001}
    m = L.member_loglik(audit, printed, cols, disc, excluded_families={"f3"}, sample_period_s=0.0025).set_index(
        "claim_id")
    assert list(m.index) == ["mc_Ts", "tau", "nc"]            # twin, stand-in and setup left out
    assert m.at["mc_Ts", "ours"] == pytest.approx(1.1) and m.at["tau", "ours"] == pytest.approx(-102.0)
    s0 = math.sqrt((0.196 / L.Z95) ** 2 + (0.098 / L.Z95) ** 2 + 0.0025 ** 2 / 12)
    assert m.at["mc_Ts", "sigma0"] == pytest.approx(s0)
    assert m.at["mc_Ts", "sigma"] == pytest.approx(math.hypot(s0, 0.01 * 1.1))     # discrepancy of our value
    assert m.at["tau", "sigma"] == pytest.approx(0.102)       # deterministic: the discrepancy alone
    assert m.at["tau", "loglik"] == pytest.approx(float(L.interval_loglik(-100.0, 0.005, -102.0, 0.102)))
    assert m.at["nc", "loglik"] == -math.inf                  # not checkable here: this reading gives no number


def test_discrepancy_file_is_checked():
    good = {"discrepancy": {t: {"rel": 0.001, "reason": "why"} for t in ("time", "final_error", "integral_error",
                                                                          "amplitude")}}
    assert L.parse_discrepancy(good)["time"] == 0.001
    for broken, match in ((dict(good, discrepancy={"time": good["discrepancy"]["time"]}), "one entry"),
                          ({"discrepancy": {**good["discrepancy"], "time": {"rel": 1.5, "reason": "x"}}}, "fraction"),
                          ({"discrepancy": {**good["discrepancy"], "time": {"rel": 0.1, "reason": " "}}}, "empty")):
        with pytest.raises(ValueError, match=match):
            L.parse_discrepancy(broken, "f.yaml")


def test_excluded_families_are_the_stand_in_and_inconsistent_ones():
    claims = [{"id": "a", "kind": "result", "family": "fa", "stand_in": "points"},
              {"id": "b", "kind": "result", "cause": "stand-in input: the owl"},
              {"id": "c", "kind": "result", "family": "fc", "cause": "inconsistent in paper: -2.9 Nm"},
              {"id": "d", "kind": "result", "cause": "interpretation: the band"}, {"id": "e", "kind": "setup"}]
    assert L.excluded_families(claims) == {"fa", "b", "fc"}


# ------------------------------------------------------------------ the factorised posterior
FACTOR_OF = {"x0": P.SHARED, "x1": "montecarlo", "x2": "regulation"}


@pytest.fixture
def small():
    """Three axes: x0 shared (2 values), x1 the Monte Carlo's (3), x2 the regulation's (2); random
    log-likelihoods of three families (one per factor) for every reading of the space."""
    space = grid_space([2, 3, 2])
    rng = np.random.default_rng(7)
    readings = {R.reading_id(space, dict(zip(("x0", "x1", "x2"), idx))): dict(zip(("x0", "x1", "x2"), idx))
                for idx in itertools.product(range(2), range(3), range(2))}
    loglik = pd.DataFrame(rng.normal(0, 2, (len(readings), 3)), index=list(readings), columns=["fs", "fm", "fr"])
    fam = {"fs": P.SHARED, "fm": "montecarlo", "fr": "regulation"}
    return space, readings, loglik, fam


def test_the_grid_is_each_factor_crossed_at_the_default_and_the_shared_axes_one_at_a_time(small):
    space, readings, _, _ = small
    cells = P.grid_cells(space, FACTOR_OF)
    at_default = cells[cells["setting"] == "default"]
    assert sorted(at_default.groupby("factor").size().to_dict().items()) == [
        ("disturbance", 1), ("montecarlo", 3), ("regulation", 2), ("tracking", 1)]
    other = R.reading_id(space, {"x0": 1})
    assert set(cells["setting"]) == {"default", other}
    assert (cells.loc[cells["setting"] == other, "reading_id"] == other).all()
    assert cells.groupby(["factor", "setting"])["prior"].sum().eq(1.0).all()
    fewer = P.grid_cells(space, FACTOR_OF, available=[r for r in readings if readings[r]["x1"] != 2])
    assert fewer[(fewer["factor"] == "montecarlo") & (fewer["setting"] == "default")]["prior"].tolist() == [0.5, 0.5]


def test_the_posterior_on_a_small_grid_by_hand(small):
    """Settings compared with every factor at its default; each factor's cells within a setting."""
    space, readings, loglik, fam = small
    cells = P.grid_cells(space, FACTOR_OF)
    p_setting, p_given = P.combine(cells, loglik, fam)
    settings = list(dict.fromkeys(cells["setting"]))
    logs = np.array([math.log(1 / 2) + loglik.loc[sid, ["fs", "fm", "fr"]].sum() for sid in settings])
    w = np.exp(logs - logs.max())
    w /= w.sum()
    assert p_setting.to_numpy() == pytest.approx(w, rel=1e-12)
    for (factor, _sid), sub in cells.groupby(["factor", "setting"]):
        col = {"montecarlo": "fm", "regulation": "fr"}.get(factor)
        ll = loglik.loc[sub["reading_id"], col].to_numpy() if col else np.zeros(len(sub))
        expected = sub["prior"].to_numpy() * np.exp(ll - ll.max())
        assert p_given[sub.index].to_numpy() == pytest.approx(expected / expected.sum(), rel=1e-12)
    mass = P.axis_masses(space, FACTOR_OF, cells, p_setting, p_given, readings)
    at_default = cells[(cells["setting"] == "default") & (cells["factor"] == "montecarlo")]
    for v in range(3):                            # a factor's axis: its cells at the default setting
        hit = [readings[r]["x1"] == v for r in at_default["reading_id"]]
        assert mass["x1"][v] == pytest.approx(float(p_given[at_default.index][hit].sum()), rel=1e-12)
    assert mass["x0"].tolist() == pytest.approx([p_setting["default"], 1 - p_setting["default"]])


def test_a_setting_that_fits_as_well_as_the_default_ties_with_it_whatever_the_default_grids_fit(small):
    """Only the default setting holds each factor's whole grid: its best cells must not buy it mass the other
    settings cannot earn (a sum over the default's grids against the others' single cells would)."""
    space, readings, loglik, fam = small
    ll = loglik.copy()
    other = R.reading_id(space, {"x0": 1})
    ll.loc[other] = ll.loc["default"]                               # the other setting fits exactly as well
    best = R.reading_id(space, {"x1": 2})
    ll.loc[best, "fm"] = ll.loc["default", "fm"] + 500.0            # a Monte Carlo cell at the default fits far better
    p_setting, p_given = P.combine(P.grid_cells(space, FACTOR_OF), ll, fam)
    assert p_setting["default"] == pytest.approx(0.5) and p_setting[other] == pytest.approx(0.5)


def test_an_empty_posterior_is_an_error(small):
    space, readings, loglik, fam = small
    with pytest.raises(ValueError, match="empty"):
        P.combine(P.grid_cells(space, FACTOR_OF), loglik.assign(fs=-np.inf), fam)


def test_the_probability_of_reproduction_leaves_out_the_claims_own_family(small):
    space, readings, loglik, fam = small
    cells = P.grid_cells(space, FACTOR_OF)
    ll = loglik.copy()
    ll["fm"] = 0.0
    ll.loc[[r for r in readings if readings[r]["x1"] == 2], "fm"] = 50.0    # fm alone favours x1 = v2 ...
    ll["fm2"] = 0.0
    ll.loc[[r for r in readings if readings[r]["x1"] == 1], "fm2"] = 50.0   # ... fm2 alone x1 = v1
    fam = {**fam, "fm2": "montecarlo"}
    verdicts = pd.DataFrame({"m": ["reproduced" if readings[r]["x1"] == 2 else "not reproduced" for r in readings],
                             "m2": ["reproduced" if readings[r]["x1"] == 1 else "not reproduced"
                                    for r in readings]}, index=list(readings))
    claims = pd.DataFrame({"claim_id": ["m", "m2"], "family": ["fm", "fm2"], "factor": ["montecarlo"] * 2})
    p = P.claim_probabilities(cells, ll, fam, verdicts, claims)
    # without its own family, m's probability follows fm2 (which puts the mass on x1 = v1, where m fails)
    assert p["m"] < 1e-10 and p["m2"] < 1e-10
    # with its family in, it would be reproduced: the leave-out is what keeps the claim from confirming itself
    ps, pc = P.combine(cells, ll.drop(columns="fm2"), {k: v for k, v in fam.items() if k != "fm2"})
    inside = (cells["factor"] == "montecarlo") & (cells["setting"] == "default")
    hit = verdicts.reindex(cells.loc[inside, "reading_id"])["m"].eq("reproduced").to_numpy()
    assert float((pc[inside].to_numpy() * hit).sum()) > 0.99


def test_bayes_factors_of_contradicted_values_against_the_best_plausible_one():
    space = grid_space([3], contradicts={"x0": [2]})
    rows = [{"reading_id": R.reading_id(space, r), "role": role, "reading": r}
            for role, r in (("default", {}), ("one_at_a_time", {"x0": 1}), ("misreport", {"x0": 2}))]
    totals = {rows[0]["reading_id"]: -10.0, rows[1]["reading_id"]: -3.0, rows[2]["reading_id"]: -3.0 - math.log(100)}
    bf = P.bayes_factors(space, totals, rows)
    assert list(bf) == [("x0", 2)] and bf[("x0", 2)] == pytest.approx(-2.0)


def test_the_factorisation_check_finds_a_factor_axis_moving_another_experiment():
    space = grid_space([2, 2])
    factor_of = {"x0": "montecarlo", "x1": P.SHARED}
    rows = [{"reading_id": R.reading_id(space, r), "role": role, "reading": r}
            for role, r in (("default", {}), ("one_at_a_time", {"x0": 1}), ("one_at_a_time", {"x1": 1}))]
    base = pd.DataFrame({"claim_id": ["mc", "reg"], "verdict": ["reproduced"] * 2, "reproduced_value": ["1", "2"]})
    moved_reg = base.assign(reproduced_value=["1.5", "2.5"])
    audits = {rows[0]["reading_id"]: base, rows[1]["reading_id"]: base.assign(reproduced_value=["1.5", "2"]),
              rows[2]["reading_id"]: moved_reg}
    claim_factor = {"mc": "montecarlo", "reg": "regulation"}
    assert P.factorisation_violations(space, factor_of, rows, audits, claim_factor) == []   # shared moves both
    audits[rows[1]["reading_id"]] = moved_reg
    got = P.factorisation_violations(space, factor_of, rows, audits, claim_factor)
    assert len(got) == 1 and "reg" in got[0] and "x0" in got[0]


def test_credible_sets_and_identification():
    assert P.credible_set(np.array([0.05, 0.9, 0.05]), 0.9) == [1]
    assert P.credible_set(np.array([0.5, 0.3, 0.2]), 0.9) == [0, 1, 2]
    assert P.identified(np.array([0.5, 0.5]), np.array([0.95, 0.05]), 0.9)
    assert not P.identified(np.array([0.95, 0.05]), np.array([0.99, 0.01]), 0.9)   # the prior already had it
    assert P.identified(np.array([0.95, 0.05]), np.array([0.02, 0.98]), 0.9)       # moved to the other value


def test_synthetic_papers_are_covered_by_the_credible_sets(small):
    """Simulation-based calibration on a grid whose readings predict well-separated numbers: the posterior
    finds the truth (mode) and its 90 % sets cover it at least 85 % of the time."""
    space, readings, _, fam = small
    cells = P.grid_cells(space, FACTOR_OF)
    rows = []
    for rid, r in readings.items():
        rows += [{"reading_id": rid, "claim_id": "cs", "family": "fs", "ours": 10.0 + 3 * r["x0"], "half": 0.05,
                  "sigma0": 0.2, "delta": 0.0, "sigma": 0.2},
                 {"reading_id": rid, "claim_id": "cm", "family": "fm", "ours": 5.0 + 2 * r["x1"] + 0.5 * r["x0"],
                  "half": 0.05, "sigma0": 0.3, "delta": 0.0, "sigma": 0.3},
                 {"reading_id": rid, "claim_id": "cr", "family": "fr", "ours": 1.0 + r["x2"], "half": 0.005,
                  "sigma0": 0.1, "delta": 0.0, "sigma": 0.1}]
    members = pd.DataFrame(rows)
    out = P.sbc(space, FACTOR_OF, cells, members, fam, readings, n_papers=40, level=0.9,
                rng=np.random.default_rng(3))
    # 40 truths over the settings check x0, 40 at the default setting check x1 and x2
    assert len(out) == 40 + 40 * 2 and set(out.loc[out["truth_id"] < 40, "axis"]) == {"x0"}
    assert out["covered"].mean() >= 0.85
    assert (out["map"] == out["truth"]).mean() >= 0.85
    # a posterior that ignored the numbers (all readings alike) would not find the truth so often
    flat = members.assign(ours=1.0)
    blind = P.sbc(space, FACTOR_OF, cells, flat, fam, readings, n_papers=40, level=0.9, rng=np.random.default_rng(3))
    assert (blind["map"] == blind["truth"]).mean() < 0.85


# ------------------------------------------------------------------ latents
@pytest.fixture(scope="module")
def cfg():
    from pathlib import Path

    from pdnstudy.config import load_config

    return load_config(Path(__file__).resolve().parents[3] / "config" / "config.yaml")


def test_pinned_gains_at_rest_are_the_closed_form_and_later_a_solve_of_the_torques(cfg):
    from pdnstudy.dynamics.controllers import pd_gains

    tau = np.array([-102.48, 11.51])
    kp0 = LT.pinned_gains(cfg, 0.0, tau)
    err0 = np.deg2rad(cfg["regulation"]["setpoint_deg"])
    assert kp0 == pytest.approx(tau / err0)                 # hanging at rest: g(q0) = 0
    rho = cfg["controllers"]["pdn"]["rho"]
    at_0 = LT.torque_path(cfg, "pd", kp0, pd_gains(kp0, rho), np.array([0.0]))[0]
    assert at_0 == pytest.approx(tau, rel=1e-12)
    t = 0.001
    kp = LT.pinned_gains(cfg, t, tau)
    direct = LT.torque_path(cfg, "pd", kp, pd_gains(kp, rho), np.array([t]))[0]
    assert direct == pytest.approx(tau, abs=1e-6)           # the solve's gains give the printed torques at t
    assert np.all(kp > kp0)                                 # the torque falls off from t = 0: more gain needed


def test_the_instant_posterior_finds_the_instant_a_synthetic_paper_read(cfg):
    from pdnstudy.experiments.runs import control_laws, fixed_gains

    laws = control_laws(cfg)
    gains = fixed_gains(cfg)
    t_true = 0.0011
    pins = {"a": ("PD", 1), "b": ("PD", 2), "c": ("Tanh", 1), "d": ("Tanh", 2)}
    at = {c: LT.torque_path(cfg, laws[c], *gains[c], np.array([t_true]))[0] for c in ("PD", "Tanh")}
    printed = {cid: (round(float(at[c][j - 1]), 2), 0.005) for cid, (c, j) in pins.items()}
    t, ll = LT.instant_posterior(cfg, laws, printed, pins, 0.001, 101)
    t_map, lo, hi, w = LT.grid_summary(t, ll, 0.9)
    assert lo <= t_true <= hi + (t[1] - t[0]) and abs(t_map - t_true) <= 2 * (t[1] - t[0])
    assert w.sum() == pytest.approx(1.0)


def test_misfit_lists_the_most_likely_cells_worst_numbers_in_sigma(small):
    space, readings, loglik, fam = small
    cells = P.grid_cells(space, FACTOR_OF)
    p_setting, p_cell = P.combine(cells, loglik, fam)
    members = {rid: pd.DataFrame({"claim_id": ["cs", "cm", "cm2", "cr"], "family": ["fs", "fm", "fm", "fr"],
                                  "paper": [1.0, 2.0, 3.0, 4.0], "half": [0.05] * 4,
                                  "ours": [1.0, 2.35, 3.0, 4.05 + 0.2 * r["x2"]], "sigma": [0.1] * 4,
                                  "loglik": [0.0] * 4}) for rid, r in readings.items()}
    members[R.reading_id(space, {"x2": 1})].loc[3, "ours"] = np.nan      # a number this reading does not give
    out = P.misfit(cells, p_setting, p_cell, members, fam, top=2)
    mc = out[out["factor"] == "montecarlo"]
    inside = (cells["factor"] == "montecarlo") & (cells["setting"] == "default")   # read at the default setting
    assert (mc["reading_id"] == cells.at[p_cell[inside].idxmax(), "reading_id"]).all()
    assert list(mc["claim_id"]) == ["cm", "cm2"] and mc["z"].tolist() == pytest.approx([3.0, 0.0])  # (0.35-0.05)/0.1
    shared = out[out["factor"] == P.SHARED]
    assert list(shared["claim_id"]) == ["cs"] and shared["reading_id"].iloc[0] == p_setting.idxmax()
    reg = out[out["factor"] == "regulation"].iloc[0]
    x2 = readings[reg["reading_id"]]["x2"]
    assert reg["z"] == (math.inf if x2 == 1 else pytest.approx(max(abs(0.05 + 0.2 * x2) - 0.05, 0) / 0.1))
