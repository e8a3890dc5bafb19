"""Tests for pdnstudy.experiments.montecarlo: the truncated-Gaussian factors (docs/interpretations.md §9), their
reproducibility and chunk invariance, run_chunk (common random numbers, gains,
independent re-simulation), the physically consistent mode (docs/interpretations.md §7) and the
pooling of the Fig. 5 bands."""

import copy
import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml
from scipy import stats

from pdnstudy.config import nominal_coefficients, physical_params
from pdnstudy.dynamics.model import COEFFICIENT_NAMES, Coefficients, mass_matrix
from pdnstudy.dynamics.simulate import constant_schedule, simulate
from pdnstudy.experiments import montecarlo as MC
from pdnstudy.method.rbf import fit_network

CONFIG = Path(__file__).resolve().parents[3] / "config" / "config.yaml"
PDN_KP = np.array([120.0, 5.0])  # deliberately different from PD (157, 6.3) and Tanh (100, 6.3)


@pytest.fixture(scope="module")
def base_cfg():
    with open(CONFIG) as fh:
        return yaml.safe_load(fh)


@pytest.fixture
def tiny_cfg(base_cfg):
    cfg = copy.deepcopy(base_cfg)
    cfg["montecarlo"].update(trials=4, chunk_size=4, horizon_s=0.5)
    return cfg


@pytest.fixture(scope="module")
def network(base_cfg):
    """A GainNetwork whose training gains are PDN_KP at every centre, one centre at each MC set-point."""
    sps = np.asarray(base_cfg["montecarlo"]["setpoints_deg"], float)
    centers = np.vstack([sps, [[-60.0, 60.0], [5.0, 145.0]]])
    net, _ = fit_network(centers, np.tile(PDN_KP, (len(centers), 1)), [7.8, 13.8], [1.0, 0.1])
    return net


def constant_map(q):
    return np.broadcast_to(PDN_KP, np.shape(q)).copy()


def frame(cols):
    df = pd.DataFrame(cols)
    return df.sort_values(["controller", "trial"], kind="stable").reset_index(drop=True)


# ------------------------------------------------------------ trial factors
@pytest.mark.parametrize("rel_sd, rel_bound", [(0.05, 0.15), (0.10, 0.15)])
def test_trial_factors_distribution_matches_scipy_truncnorm(rel_sd, rel_bound):
    n_rows, n_params = 20000, 12
    f = MC.trial_factors(7, 0, np.arange(n_rows), n_params, rel_sd, rel_bound)
    assert f.shape == (n_rows, n_params)
    assert np.all(f >= 1 - rel_bound) and np.all(f <= 1 + rel_bound)
    a = rel_bound / rel_sd
    oracle = stats.truncnorm(-a, a, loc=1.0, scale=rel_sd)
    x = f.ravel()
    n = x.size
    sd_true = oracle.std()
    # standard error of the sample sd: sqrt(mu4 - sigma^4) / (2 sigma sqrt(n))
    mu4 = stats.truncnorm(-a, a, scale=rel_sd).moment(4)
    se_sd = math.sqrt(mu4 - sd_true**4) / (2 * sd_true * math.sqrt(n))
    assert abs(x.std(ddof=1) - sd_true) < 5 * se_sd
    # the truncation matters for (0.10, 0.15): the untruncated sd would be far outside the band
    if a < 2:
        assert abs(x.std(ddof=1) - rel_sd) > 50 * se_sd
    assert abs(x.mean() - 1.0) < 5 * sd_true / math.sqrt(n)
    # whole distribution: KS against the truncated normal (fixed seed, deterministic)
    assert stats.kstest(x[:20000], oracle.cdf).pvalue > 1e-3
    # columns are independent
    r = np.corrcoef(f, rowvar=False)
    off = r[~np.eye(n_params, dtype=bool)]
    assert np.max(np.abs(off)) < 5 / math.sqrt(n_rows)


def test_trial_factors_reproducible_and_chunk_invariant():
    args = (12, 0.05, 0.15)
    whole = MC.trial_factors(2025, 1, np.arange(10), *args)
    again = MC.trial_factors(2025, 1, np.arange(10), *args)
    split = np.vstack([MC.trial_factors(2025, 1, np.arange(5), *args),
                       MC.trial_factors(2025, 1, np.arange(5, 10), *args)])
    np.testing.assert_array_equal(whole, again)
    np.testing.assert_array_equal(whole, split)
    # row i depends only on trial index: a reordered request gives reordered rows
    np.testing.assert_array_equal(MC.trial_factors(2025, 1, [7, 3], *args), whole[[7, 3]])
    # rows differ from each other, and seed / set-point index change everything
    assert len(np.unique(whole[:, 0])) == 10
    other_seed = MC.trial_factors(2026, 1, np.arange(10), *args)
    other_sp = MC.trial_factors(2025, 2, np.arange(10), *args)
    assert np.mean(other_seed != whole) > 0.99
    assert np.mean(other_sp != whole) > 0.99


# ---------------------------------------------------------------- run_chunk
def test_run_chunk_is_deterministic(tiny_cfg, network):
    a, ba = MC.run_chunk(tiny_cfg, network, 0, [0, 1, 2, 3])
    b, bb = MC.run_chunk(tiny_cfg, network, 0, [0, 1, 2, 3])
    assert a.keys() == b.keys()
    for k in a:
        np.testing.assert_array_equal(a[k], b[k], err_msg=k)
    np.testing.assert_array_equal(ba["mean_deg"], bb["mean_deg"])
    assert len(a["trial"]) == 12


def test_run_chunk_is_chunk_invariant(tiny_cfg, network):
    whole, bw = MC.run_chunk(tiny_cfg, network, 2, [0, 1, 2, 3])
    p1, b1 = MC.run_chunk(tiny_cfg, network, 2, [0, 1])
    p2, b2 = MC.run_chunk(tiny_cfg, network, 2, [2, 3])
    w = frame(whole)
    s = frame(pd.concat([pd.DataFrame(p1), pd.DataFrame(p2)], ignore_index=True))
    pd.testing.assert_frame_equal(w, s, check_exact=False, rtol=1e-12, atol=1e-12)
    # pooling the two chunks' bands gives the bands of the whole chunk
    pooled = MC.combine_bands([b1, b2])
    assert float(pooled["n"]) == 4
    np.testing.assert_allclose(pooled["mean_deg"], bw["mean_deg"], rtol=1e-10, atol=1e-10)
    np.testing.assert_allclose(pooled["sd_deg"], bw["sd_deg"], rtol=1e-8, atol=1e-10)


def test_run_chunk_common_random_numbers(tiny_cfg, network):
    df = pd.DataFrame(MC.run_chunk(tiny_cfg, network, 0, [0, 1, 2, 3])[0])
    fcols = [c for c in df.columns if c.startswith("factor_")]
    assert fcols == [f"factor_{n}" for n in COEFFICIENT_NAMES]
    assert sorted(df["controller"].unique()) == ["PD", "PDN", "Tanh"]
    for _, g in df.groupby("trial"):
        assert len(g) == 3
        vals = g[fcols].to_numpy()
        np.testing.assert_array_equal(vals, np.broadcast_to(vals[0], vals.shape))
    # different trials see different plants
    per_trial = df[df["controller"] == "PD"][fcols].to_numpy()
    assert len(np.unique(per_trial[:, 0])) == 4
    # the factors are the ones trial_factors gives for (seed, set-point, trial)
    mc = tiny_cfg["montecarlo"]
    expect = MC.trial_factors(tiny_cfg["seed"], 0, [0, 1, 2, 3], 12, mc["rel_sd"], mc["rel_bound"])
    np.testing.assert_array_equal(per_trial, expect)


def test_run_chunk_initial_torque_reveals_the_gains(tiny_cfg, network):
    """At t = 0 the arm hangs at q = 0 (g = 0), so τ(0) = Kp q̃(0) (PD) or Kp tanh(q̃(0)) (Tanh);
    at (−40°, 120°) that sample is the torque peak of the PD-type laws."""
    df = pd.DataFrame(MC.run_chunk(tiny_cfg, network, 0, [0, 1, 2, 3])[0])
    e0 = np.deg2rad(np.array(tiny_cfg["montecarlo"]["setpoints_deg"][0]))
    c = tiny_cfg["controllers"]
    expect = {"PD": np.asarray(c["pd"]["kp"]) * e0, "PDN": PDN_KP * e0}
    for name, tau0 in expect.items():
        d = df[df["controller"] == name]
        np.testing.assert_allclose(d["tau1_peak_Nm"], tau0[0], rtol=1e-12)
        np.testing.assert_allclose(d["tau2_peak_Nm"], tau0[1], rtol=1e-12)
    d = df[df["controller"] == "Tanh"]
    assert np.all(np.abs(d["tau2_peak_Nm"]) >= np.asarray(c["tanh"]["kp"])[1] * np.tanh(e0[1]) - 1e-12)


@pytest.mark.parametrize("kp_map_kind", ["network", "callable"])
def test_run_chunk_matches_independent_resimulation(tiny_cfg, network, kp_map_kind):
    kp_map = network if kp_map_kind == "network" else constant_map
    sp = 0
    cols, _ = MC.run_chunk(tiny_cfg, kp_map, sp, [0, 1, 2, 3])
    df = pd.DataFrame(cols)
    coef = tiny_cfg["plant"]["coefficients"]
    g = tiny_cfg["plant"]["gravity_mps2"]
    nominal = Coefficients(**{k: float(v) for k, v in coef.items()}, gravity_mps2=g)
    q_des = np.deg2rad(np.asarray(tiny_cfg["montecarlo"]["setpoints_deg"][sp], float))
    ctl = tiny_cfg["controllers"]
    gains = {"PD": ("pd", np.asarray(ctl["pd"]["kp"]), np.asarray(ctl["pd"]["rho"])),
             "Tanh": ("tanh", np.asarray(ctl["tanh"]["kp"]), np.asarray(ctl["tanh"]["rho"])),
             "PDN": ("pd", PDN_KP, np.asarray(ctl["pdn"]["rho"]))}
    s = tiny_cfg["simulation"]
    metric_cols = ["L2_deg", "ISE_deg2s", "energy_J", "tau1_peak_Nm", "tau2_peak_Nm", "qdot1_max_dps",
                   "qdot2_max_dps", "e1_final_deg", "e2_final_deg", "overshoot1_pct", "overshoot2_pct"]
    for trial in (0, 3):
        for name, (law, kp, rho) in gains.items():
            row = df[(df["controller"] == name) & (df["trial"] == trial)]
            assert len(row) == 1
            row = row.iloc[0]
            plant = Coefficients(**{k: float(v) * float(row[f"factor_{k}"]) for k, v in coef.items()},
                                 gravity_mps2=g)
            res = simulate(plant, nominal, law, constant_schedule(q_des, kp, rho * kp),
                           t_end_s=tiny_cfg["montecarlo"]["horizon_s"], sample_period_s=s["sample_period_s"],
                           substeps=s["rk4_substeps"], settling_band=tiny_cfg["metrics"]["settling_band"])
            m = res.metrics
            ours = {"L2_deg": m["L2_deg"][0], "ISE_deg2s": m["ISE_deg2s"][0], "energy_J": m["energy_J"][0],
                    "tau1_peak_Nm": m["tau_peak_Nm"][0, 0], "tau2_peak_Nm": m["tau_peak_Nm"][0, 1],
                    "qdot1_max_dps": m["qdot_max_dps"][0, 0], "qdot2_max_dps": m["qdot_max_dps"][0, 1],
                    "e1_final_deg": m["e_final_deg"][0, 0], "e2_final_deg": m["e_final_deg"][0, 1],
                    "overshoot1_pct": m["overshoot_pct"][0, 0], "overshoot2_pct": m["overshoot_pct"][0, 1]}
            for c in metric_cols:
                assert row[c] == pytest.approx(ours[c], rel=1e-9, abs=1e-9), (name, trial, c)


def test_run_chunk_controllers_differ(tiny_cfg, network):
    """The PDN row is not a copy of the PD row (different gains give different runs)."""
    df = pd.DataFrame(MC.run_chunk(tiny_cfg, network, 0, [0, 1])[0])
    pd_l2 = df[df["controller"] == "PD"]["L2_deg"].to_numpy()
    pdn_l2 = df[df["controller"] == "PDN"]["L2_deg"].to_numpy()
    assert np.all(np.abs(pd_l2 - pdn_l2) > 1e-3)


# ------------------------------------------------------------ physical mode
def _christoffel_residual(c: Coefficients, q, qdot):
    """q̇ᵀ(Ṁ − 2C)q̇ with C the Christoffel matrix built from (c12) and Ṁ from (m11_cos, m12_cos)."""
    s2 = np.sin(q[:, 1])
    w1, w2 = qdot[:, 0], qdot[:, 1]
    h = c.c12 * s2
    C = np.stack([np.stack([-h * w2, -h * (w1 + w2)], -1), np.stack([h * w1, np.zeros_like(h)], -1)], -2)
    md11 = -c.m11_cos * s2 * w2
    md12 = -c.m12_cos * s2 * w2
    Md = np.stack([np.stack([md11, md12], -1), np.stack([md12, np.zeros_like(md11)], -1)], -2)
    return np.einsum("ni,nij,nj->n", qdot, Md - 2 * C, qdot)


def test_physical_mode_is_physically_consistent(base_cfg):
    n = 500
    names = MC.parameter_names("physical")
    f = MC.trial_factors(11, 0, np.arange(n), len(names), 0.05, 0.15)
    plants = MC.perturbed_plant(nominal_coefficients(base_cfg), physical_params(base_cfg), "physical", f)
    rng = np.random.default_rng(3)
    q = rng.uniform(-np.pi, np.pi, (n, 2))
    qdot = rng.normal(0, 3, (n, 2))
    M = mass_matrix(plants, q)
    np.testing.assert_array_equal(M, np.swapaxes(M, -1, -2))
    assert np.all(np.linalg.eigvalsh(M) > 0)
    # Christoffel relations hold for every perturbed plant
    np.testing.assert_allclose(plants.c11, 2 * plants.c12, rtol=1e-14)
    np.testing.assert_allclose(plants.c12, plants.c21, rtol=1e-14)
    np.testing.assert_allclose(plants.m11_cos, plants.c11, rtol=1e-14)
    np.testing.assert_allclose(plants.m11_cos, 2 * plants.m12_cos, rtol=1e-14)
    np.testing.assert_allclose(plants.m12_const, plants.m22, rtol=1e-14)
    assert np.max(np.abs(_christoffel_residual(plants, q, qdot))) < 1e-12
    # the perturbation really acts: the plants differ, and scaling is by the named parameters
    assert np.std(plants.g1) > 0.01 * np.mean(plants.g1)
    phys = physical_params(base_cfg)
    i_m1, i_lc1, i_m2 = names.index("m1_kg"), names.index("lc1_m"), names.index("m2_kg")
    g1 = phys.m1_kg * f[:, i_m1] * phys.lc1_m * f[:, i_lc1] + phys.m2_kg * f[:, i_m2] * phys.l1_m
    np.testing.assert_allclose(plants.g1, g1, rtol=1e-13)


def test_coefficients_mode_breaks_christoffel_relations(base_cfg):
    n = 500
    f = MC.trial_factors(11, 0, np.arange(n), 12, 0.05, 0.15)
    nominal = nominal_coefficients(base_cfg)
    plants = MC.perturbed_plant(nominal, physical_params(base_cfg), "coefficients", f)
    # each coefficient is scaled on its own
    for i, name in enumerate(COEFFICIENT_NAMES):
        np.testing.assert_allclose(getattr(plants, name), getattr(nominal, name) * f[:, i], rtol=1e-14)
    rel = np.abs(plants.c11 - 2 * plants.c12) / plants.c11
    assert np.median(rel) > 0.02
    rng = np.random.default_rng(4)
    q, qdot = rng.uniform(-np.pi, np.pi, (n, 2)), rng.normal(0, 3, (n, 2))
    # Christoffel form built from c12 with Ṁ from the (independently perturbed) m11_cos, m12_cos
    assert np.median(np.abs(_christoffel_residual(plants, q, qdot))) > 1e-3
    M = mass_matrix(plants, q)
    assert np.all(np.linalg.eigvalsh(M) > 0)


def test_physical_params_nominal_reproduce_table1(base_cfg):
    """docs/interpretations.md §7: the physical set reproduces Table 1 to its printed precision."""
    c = physical_params(base_cfg).coefficients()
    t1 = base_cfg["plant"]["coefficients"]
    for k in COEFFICIENT_NAMES:
        assert getattr(c, k) == pytest.approx(t1[k], abs=1.5e-3), k


def test_run_chunk_physical_mode(tiny_cfg, network):
    cfg = copy.deepcopy(tiny_cfg)
    cfg["montecarlo"]["mode"] = "physical"
    df = pd.DataFrame(MC.run_chunk(cfg, network, 0, [0, 1])[0])
    fcols = [c for c in df.columns if c.startswith("factor_")]
    assert fcols == [f"factor_{n}" for n in MC.PHYSICAL_NAMES]
    assert np.all(np.isfinite(df["L2_deg"]))


# ------------------------------------------------------------ combine_bands
def test_combine_bands_equals_direct_pooling():
    rng = np.random.default_rng(0)
    sizes = [5, 9, 1]
    samples = [rng.normal(loc=i, scale=1 + i, size=(n, 7, 3, 2)) for i, n in enumerate(sizes)]
    parts = [{"n": np.array(n), "mean_deg": x.mean(0), "sd_deg": x.std(0, ddof=1 if n > 1 else 0)}
             for n, x in zip(sizes, samples)]
    allx = np.concatenate(samples)
    out = MC.combine_bands(parts)
    assert float(out["n"]) == sum(sizes)
    np.testing.assert_allclose(out["mean_deg"], allx.mean(0), rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(out["sd_deg"], allx.std(0, ddof=1), rtol=1e-12, atol=1e-12)
    # two parts, as the brief says
    two = MC.combine_bands(parts[:2])
    np.testing.assert_allclose(two["sd_deg"], np.concatenate(samples[:2]).std(0, ddof=1), rtol=1e-12)



# ------------------------------------------------------- config and variants
def test_tiny_config_is_valid_and_variants_reach_the_montecarlo(base_cfg, tiny_cfg):
    from pdnstudy.checks import check_config
    from pdnstudy.config import variant_config, variant_names
    from pdnstudy_workflow.keys import stage_keys

    def effective_variant(cfg, variant, stage):
        """The first variant (the default first) whose ``stage`` key ``variant`` shares."""
        mine = stage_keys(variant_config(cfg, variant))[stage]
        return next(v for v in variant_names(cfg) if stage_keys(variant_config(cfg, v))[stage] == mine)

    schema_path = CONFIG.parents[1] / "workflow" / "schemas" / "config.schema.yaml"
    with open(schema_path) as fh:
        schema = yaml.safe_load(fh)
    check_config(base_cfg, schema)
    check_config(tiny_cfg, schema)          # the shrunken config used here is a legal config
    assert variant_config(base_cfg, "physical")["montecarlo"]["mode"] == "physical"
    assert variant_config(base_cfg, "sd_10pct")["montecarlo"]["rel_sd"] == 0.10
    assert base_cfg["montecarlo"]["rel_sd"] == 0.05          # the default is not modified
    # a variant that changes nothing the Monte Carlo reads reuses the default's trials
    assert effective_variant(base_cfg, "bca", "montecarlo") == "default"
    assert effective_variant(base_cfg, "horizon_5s", "tracking") == "default"
    for v in ("sd_10pct", "physical", "horizon_5s", "band_2pct"):
        assert effective_variant(base_cfg, v, "montecarlo") == v
    # the settling band enters the regulation table's Ts: the 2 % variant reruns regulation, others do not
    assert effective_variant(base_cfg, "band_2pct", "regulation") == "band_2pct"
    for v in ("sd_10pct", "physical", "horizon_5s", "bca"):
        assert effective_variant(base_cfg, v, "regulation") == "default"


def test_sd_variant_changes_the_factors_not_the_streams(base_cfg):
    """The sd_10pct variant draws from the same uniforms: same ordering of trials, wider spread."""
    a = MC.trial_factors(base_cfg["seed"], 0, np.arange(2000), 12, 0.05, 0.15)
    b = MC.trial_factors(base_cfg["seed"], 0, np.arange(2000), 12, 0.10, 0.15)
    assert np.all(np.sign(a - 1) == np.sign(b - 1))
    assert b.std() > 1.3 * a.std()
    assert np.all(np.abs(b - 1) <= 0.15)
