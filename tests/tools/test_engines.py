"""The simulator and the model against MuJoCo and Pinocchio (tools/engine_check.py).

Marked ``engines``. The engines are in the ``test`` extra; without them the tests that
need them are skipped with the reason shown in the summary (``-ra``), the others run;
under CI (``CI=true``) a missing engine is an error, not a skip.
"""

import copy
import importlib
import os
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import engine_check as E
from pdnstudy.dynamics.model import coriolis_vector, gravity_torque, mass_matrix
from pdnstudy.report.engines import engine_check_line, read_engine_table

pytestmark = pytest.mark.engines

TABLE = Path(__file__).resolve().parents[2] / "data" / "engine_check.csv"
CSV_RTOL = 1e-9   # io.write_csv keeps 10 significant digits


def _engine(module: str, name: str):
    """The engine module; skipped (reason in the summary) when absent, an error under CI
    (``.ci/run`` sets ``CI=true`` and installs the test extra, so there they must run)."""
    if os.environ.get("CI", "").lower() == "true":
        return importlib.import_module(module)
    return pytest.importorskip(module, reason=f"{name} not installed (pip install -e '.[test]')")


@pytest.fixture(scope="module")
def mujoco():
    return _engine("mujoco", "MuJoCo")


@pytest.fixture(scope="module")
def pinocchio():
    return _engine("pinocchio", "Pinocchio")


@pytest.fixture(scope="module")
def table(mujoco, pinocchio, _default_cfg):
    return E.engine_table(_default_cfg)


# ------------------------------------------------------------------ MuJoCo
def test_mjcf_is_the_config_arm(mujoco, paper_cfg, physical, table1):
    """The compiled MuJoCo model carries the config's masses, COMs, inertias, damping, gravity,
    RK4 at the sample period, and its M(q) and bias forces equal the project's model."""
    h = paper_cfg["simulation"]["sample_period_s"]
    m = mujoco.MjModel.from_xml_string(E.arm_mjcf(physical, h))
    assert m.opt.integrator == mujoco.mjtIntegrator.mjINT_RK4 and m.opt.timestep == h
    np.testing.assert_array_equal(m.body_mass[1:], [physical.m1_kg, physical.m2_kg])
    np.testing.assert_array_equal(m.body_ipos[1:, 2], [-physical.lc1_m, -physical.lc2_m])
    np.testing.assert_array_equal(m.body_inertia[1:, 1], [physical.I1_kgm2, physical.I2_kgm2])
    np.testing.assert_array_equal(m.dof_damping, [physical.b1, physical.b2])
    assert m.opt.gravity[2] == -paper_cfg["plant"]["gravity_mps2"]
    d = mujoco.MjData(m)
    c = physical.coefficients()
    q, w = E.random_states(50, paper_cfg["seed"])
    for qi, wi in zip(q, w):
        d.qpos[:], d.qvel[:] = qi, wi
        mujoco.mj_forward(m, d)
        full = np.zeros((2, 2))
        mujoco.mj_fullM(m, d, full)
        np.testing.assert_allclose(full, mass_matrix(c, qi), rtol=1e-12)
        # qfrc_bias = C q̇ + g; qfrc_passive = −B q̇
        gq = gravity_torque(c, qi)
        np.testing.assert_allclose(d.qfrc_bias, coriolis_vector(c, qi, wi) + gq, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(d.qfrc_passive, -np.array([c.b1, c.b2]) * wi, rtol=1e-14)
    # Table 1's rounded C q̇ (c21 = 0.084 against m2 l1 lc2 = 0.0838) is visibly not MuJoCo's
    assert np.max(np.abs(coriolis_vector(table1, q, w) - coriolis_vector(c, q, w))) > 1e-3


def test_regulation_agrees_with_mujoco(table):
    reg = table[table["engine"] == "MuJoCo"]
    assert set(reg["controller"]) == set(E.ENGINE_CONTROLLERS)
    assert len(reg) == len(E.ENGINE_CONTROLLERS) * len(E.REGULATION_QUANTITIES)
    assert np.all(np.isfinite(reg[["ours", "engine_value"]].to_numpy()))
    bad = reg[~reg["passes"]]
    assert bad.empty, bad.to_string()


def test_mujoco_comparison_detects_a_wrong_plant(mujoco, paper_cfg):
    """1 % more shoulder damping in the engine's arm only: the check must fail, by more than
    rounding but by about what 1 % of b1 does to the response (well under 1 %)."""
    wrong = copy.deepcopy(paper_cfg)
    wrong["plant"]["coefficients"]["b1"] *= 1.01
    ours = E.ours_regulation(paper_cfg, "PD")["metrics"]
    eng = E.mujoco_regulation(wrong, "PD")["metrics"]
    r = E.rel_diff(ours["L2_deg"], eng["L2_deg"])
    assert E.TOLERANCES["regulation"] < 1e-6 < r < 1e-2
    r_speed = E.rel_diff(ours["qdot_max_dps"][0], eng["qdot_max_dps"][0])
    assert r_speed > E.TOLERANCES["regulation"]


def test_table1_rounding_is_what_separates_table1_from_the_engine(mujoco, paper_cfg, table1):
    """Our simulator on Table 1's rounded coefficients vs MuJoCo on the physical arm differs by
    Table 1's rounding (~0.1 %): above the engine tolerance, below 1 %."""
    from pdnstudy.config import sim_kwargs
    from pdnstudy.dynamics.metrics import series_metrics
    from pdnstudy.dynamics.simulate import constant_schedule, simulate

    kw = sim_kwargs(paper_cfg)
    law, kp, kv, q_des = E._regulation_setup(paper_cfg, "PD")
    res = simulate(table1, table1, law, constant_schedule(q_des, kp, kv),
                   t_end_s=paper_cfg["regulation"]["horizon_s"], record=True, **kw)
    ours = series_metrics(res.t_s, res.q_des_rad[:, 0], res.q_rad[:, 0], res.qdot_rad_s[:, 0], res.tau_Nm[:, 0],
                          kw["settling_band"], kw["settling_min_step_deg"])
    eng = E.mujoco_regulation(paper_cfg, "PD")["metrics"]
    r = max(E.rel_diff(ours["L2_deg"], eng["L2_deg"]),
            *(E.rel_diff(a, b) for a, b in zip(ours["qdot_max_dps"], eng["qdot_max_dps"])))
    assert 1e-5 < r < 1e-2


# --------------------------------------------------------------- Pinocchio
def test_dynamics_agree_with_pinocchio(table):
    dyn = table[table["engine"] == "Pinocchio"]
    assert list(dyn["quantity"]) == list(E.DYNAMICS_QUANTITIES)
    assert np.all(dyn["engine_value"] > 0)
    bad = dyn[~dyn["passes"]]
    assert bad.empty, bad.to_string()


def test_pinocchio_tree_is_independent_of_the_model(pinocchio, physical, paper_cfg):
    """Pinocchio's arm: hanging at q = 0 (g = 0), M(q) symmetric positive definite, and a
    changed lc2 changes its M — so the agreement above is not a tautology."""
    q, w = E.random_states(20, paper_cfg["seed"])
    out = E.pinocchio_dynamics(physical, np.vstack([np.zeros(2), q]), np.vstack([np.zeros(2), w]))
    np.testing.assert_allclose(out["g"][0], 0.0, atol=1e-15)
    assert np.all(np.linalg.eigvalsh(out["M"]) > 0)
    np.testing.assert_array_equal(out["M"], np.swapaxes(out["M"], -1, -2))
    from dataclasses import replace

    other = E.pinocchio_dynamics(replace(physical, lc2_m=physical.lc2_m * 1.01), q, w)
    assert np.max(np.abs(other["M"] - out["M"][1:])) > 1e-4


# ---------------------------------------------------------- committed table
def test_committed_table_is_current(table):
    """data/engine_check.csv is what tools/engine_check.py writes today (not stale, not typed).

    The engines' versions are recorded in the table but not compared: a newer MuJoCo or Pinocchio that
    gives the same numbers within tolerance leaves the committed table current."""
    committed = pd.read_csv(TABLE, keep_default_na=False)
    assert list(committed.columns) == list(E.COLUMNS)
    key = ["engine", "quantity", "controller"]
    assert committed[key].values.tolist() == table[key].values.tolist(), \
        "data/engine_check.csv is stale: run python tools/engine_check.py"
    for col in ("ours", "engine_value", "tolerance"):
        np.testing.assert_allclose(committed[col], table[col], rtol=CSV_RTOL, atol=0, err_msg=col)
    assert np.all(committed["rel_diff"] <= committed["tolerance"])
    assert committed["passes"].astype(str).tolist() == table["passes"].astype(str).tolist()


# ------------------------------------------------------- the report's line
def test_engine_check_line_from_committed_table():
    df = read_engine_table(TABLE)
    line = engine_check_line(df)
    versions = dict(df.groupby("engine")["engine_version"].first())
    assert line.startswith(f"checked against MuJoCo {versions['MuJoCo']} and Pinocchio {versions['Pinocchio']}: ")
    reg = df[df["engine"] == "MuJoCo"]
    worst = reg.loc[reg["rel_diff"].idxmax()]
    assert f"({worst['quantity']}, {worst['controller']})" in line
    assert f"all {len(df)} comparisons within tolerance" in line


def test_engine_check_line_reports_failures():
    df = read_engine_table(TABLE)
    df.loc[3, ["rel_diff", "passes"]] = [0.5, False]
    line = engine_check_line(df)
    assert f"0.5 ({df.loc[3, 'quantity']}, {df.loc[3, 'controller']})" in line
    assert f"1 of {len(df)} comparisons OUTSIDE tolerance" in line


def test_the_engines_check_the_tanh_law_the_config_reads(paper_cfg):
    """``controllers.tanh.velocity: linear`` (eq. (18) with q̇ outside the tanh) is the law the engine check
    runs for Tanh, not always the saturated one; an unknown controller is named."""
    from pdnstudy.config import deep_merge

    assert E._regulation_setup(paper_cfg, "Tanh")[0] == "tanh"
    linear = deep_merge(paper_cfg, {"controllers": {"tanh": {"velocity": "linear"}}})
    assert E._regulation_setup(linear, "Tanh")[0] == "tanh_p"
    assert E._regulation_setup(linear, "PD")[0] == "pd"
    with pytest.raises(ValueError, match="PDN"):
        E._regulation_setup(paper_cfg, "PDN")
