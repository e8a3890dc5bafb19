"""Tests for pdnstudy.dynamics.metric_bank: every definition the Monte Carlo measures in one pass equals the same
definition computed from a separate run, the audit reads the configured one, and Holm's family follows it."""

import copy
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from pdnstudy.audit import definitions as AD
from pdnstudy.dynamics import metric_bank as MB
from pdnstudy.dynamics.metrics import settling_time_s
from pdnstudy.dynamics.model import Coefficients
from pdnstudy.dynamics.simulate import constant_schedule, simulate
from pdnstudy.experiments import montecarlo as MC
from pdnstudy.stats.analysis import analyze

ROOT = Path(__file__).resolve().parents[3]
PDN_KP = np.array([120.0, 5.0])


@pytest.fixture(scope="module")
def cfg():
    base = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    out = copy.deepcopy(base)
    out["montecarlo"].update(trials=4, chunk_size=4, horizon_s=1.0)
    return out


def constant_map(q):
    return np.broadcast_to(PDN_KP, np.shape(q)).copy()


def stepinfo_by_loop(t, y, threshold, reference):
    """The oracle: stepinfo's settling time of one response, written as the definition reads."""
    y_final = y[-1]
    dev = [abs(v - y_final) for v in y]
    ref = abs(y_final - y[0]) if reference == "span" else max(dev)
    last_outside = None
    for k, d in enumerate(dev):
        if d > threshold * ref:
            last_outside = k
    if last_outside is None:
        return t[0]
    return t[min(last_outside + 1, len(t) - 1)]


@pytest.mark.parametrize("reference", ["span", "peak"])
def test_stepinfo_matches_a_loop_over_the_samples(reference):
    rng = np.random.default_rng(3)
    t = np.arange(400) * 0.0025
    y = 40 * (1 - np.exp(-t / 0.2))[:, None] * np.array([1.0, -0.5]) + rng.normal(0, 0.05, (400, 2))
    got = MB.stepinfo_settling_s(t, y, 0.02, reference)
    want = [stepinfo_by_loop(t, y[:, j], 0.02, reference) for j in range(2)]
    assert got == pytest.approx(want)
    assert 0 < got[0] < t[-1]


def test_stepinfo_band_references_differ_after_an_overshoot():
    """With an overshoot larger than the step, the peak deviation exceeds the span: a wider band, an
    earlier settling time (so the two definitions are not the same column under another name)."""
    t = np.arange(1000) * 0.0025
    y = 10 + 20 * np.exp(-t / 0.3) * np.cos(12 * t) - 10 * np.exp(-t / 0.05)   # starts at 20, ends at 10
    span, peak = MB.stepinfo_settling_s(t, y, 0.02, "span"), MB.stepinfo_settling_s(t, y, 0.02, "peak")
    assert peak < span


def test_bank_columns_equal_a_separate_run_with_each_definition(cfg):
    """The bank's columns of a Monte Carlo chunk equal each definition computed by hand from a separate
    simulation of the same trial (the plant rebuilt from the chunk's factors)."""
    sp = 0
    cols, _ = MC.run_chunk(cfg, constant_map, sp, [0, 1, 2, 3])
    df = pd.DataFrame(cols)
    assert set(MB.BANK_METRICS) <= set(df.columns)
    coef, g = cfg["plant"]["coefficients"], cfg["plant"]["gravity_mps2"]
    nominal = Coefficients(**{k: float(v) for k, v in coef.items()}, gravity_mps2=g)
    q_des = np.deg2rad(np.asarray(cfg["montecarlo"]["setpoints_deg"][sp], float))
    ctl, s, mc = cfg["controllers"], cfg["simulation"], cfg["montecarlo"]
    row = df[(df["controller"] == "PD") & (df["trial"] == 2)].iloc[0]
    plant = Coefficients(**{k: float(v) * float(row[f"factor_{k}"]) for k, v in coef.items()}, gravity_mps2=g)
    kp = np.asarray(ctl["pd"]["kp"], float)
    res = simulate(plant, nominal, "pd", constant_schedule(q_des, kp, np.asarray(ctl["pd"]["rho"]) * kp),
                   t_end_s=mc["horizon_s"], sample_period_s=s["sample_period_s"], substeps=s["rk4_substeps"],
                   record=True)
    t = res.t_s
    q_deg, err = np.rad2deg(res.q_rad[:, 0, :]), np.rad2deg(res.q_des_rad[:, 0, :] - res.q_rad[:, 0, :])
    window = t >= t[-1] - mc["final_window_s"] - 1e-12
    for j in (1, 2):
        y = q_deg[:, j - 1]
        assert row[f"Ts{j}_stepinfo_s"] == pytest.approx(stepinfo_by_loop(t, y, mc["stepinfo_threshold"], "span"))
        assert row[f"Ts{j}_stepinfo_peak_s"] == pytest.approx(
            stepinfo_by_loop(t, y, mc["stepinfo_threshold"], "peak"))
        assert row[f"e{j}_final_signed_deg"] == pytest.approx(err[-1, j - 1], rel=1e-9, abs=1e-12)
        assert abs(row[f"e{j}_final_signed_deg"]) == pytest.approx(row[f"e{j}_final_deg"], rel=1e-9, abs=1e-12)
        assert row[f"e{j}_window_deg"] == pytest.approx(np.abs(err[window, j - 1]).mean(), rel=1e-9)
        ts = settling_time_s(t, err[:, j - 1], cfg["metrics"]["settling_band"], cfg["metrics"]["settling_min_step_deg"])
        k = len(t) - 1 if np.isnan(ts) else int(np.argmin(np.abs(t - ts)))
        assert row[f"e{j}_at_settling_deg"] == pytest.approx(abs(err[k, j - 1]), rel=1e-9, abs=1e-12)
        if np.isfinite(ts):   # inside the band at its settling time, outside one sample before
            band = cfg["metrics"]["settling_band"] * max(abs(err[0, j - 1]), cfg["metrics"]["settling_min_step_deg"])
            assert abs(err[k, j - 1]) <= band < abs(err[k - 1, j - 1])


def test_definitions_schema_lists_the_bank():
    schema = yaml.safe_load((ROOT / "workflow" / "schemas" / "config.schema.yaml").read_text())
    props = schema["properties"]["definitions"]["properties"]
    assert {k: props[k]["enum"] for k in props} == {k: list(v) for k, v in AD.AXES.items()}
    assert set(MB.DEFINITIONS) | set(MB.TABLE_DEFINITIONS) | {"ranking"} == set(AD.AXES)


def _stats_tables(seed=1):
    rng = np.random.default_rng(seed)
    rows = []
    for c, shift in (("PD", 0.0), ("Tanh", 0.4), ("PDN", -0.2)):
        for trial in range(30):
            rec = {"setpoint_index": 0, "controller": c, "trial": trial, "settled1": True, "settled2": True}
            for m in ("Ts1_s", "Ts2_s", "e1_final_deg", "e2_final_deg", "ISE_deg2s", "ISE_over_T_deg2", "L2_deg"):
                rec[m] = 1.0 + shift * (m != "e1_final_deg") + rng.normal(0, 0.3)
            for m in MB.BANK_METRICS:
                rec[m] = 2.0 - shift + rng.normal(0, 0.3)
            rows.append(rec)
    return pd.DataFrame(rows)


def test_apply_definitions_reads_the_chosen_definition_and_holm_follows_it():
    trials = _stats_tables()
    tables = analyze(trials, seed=5, alpha=0.05, ci_level=0.95, n_resamples=50, ci_method="percentile")
    assert set(MB.BANK_METRICS) <= set(tables["summary"]["metric"])
    # the study's own definitions: the bank rows are gone, the rest as analysed
    same = AD.apply_definitions(tables, {"settling": "last_exit", "e_final": "abs_at_T"})
    for name, df in same.items():
        assert not df["metric"].isin(MB.BANK_METRICS).any(), name
        pd.testing.assert_frame_equal(df, tables[name][~tables[name]["metric"].isin(MB.BANK_METRICS)]
                                      .reset_index(drop=True))
    # stepinfo: the Ts rows are the bank's, renamed, and Holm runs over the family they now form
    got = AD.apply_definitions(tables, {"settling": "stepinfo", "e_final": "abs_at_T"})
    summ = got["summary"].set_index(["scenario", "metric", "controller"])
    bank = tables["summary"].set_index(["scenario", "metric", "controller"])
    for j in (1, 2):
        assert summ.loc[("sp1", f"Ts{j}_s", "PD"), "median"] == bank.loc[("sp1", f"Ts{j}_stepinfo_s", "PD"), "median"]
        assert summ.loc[("sp1", f"Ts{j}_s", "PD"), "median"] != bank.loc[("sp1", f"Ts{j}_s", "PD"), "median"]
    swapped = trials.copy()
    for j in (1, 2):
        swapped[f"Ts{j}_s"] = trials[f"Ts{j}_stepinfo_s"]
    oracle = analyze(swapped, seed=5, alpha=0.05, ci_level=0.95, n_resamples=50, ci_method="percentile",
                     metrics=("Ts1_s", "Ts2_s", "e1_final_deg", "e2_final_deg", "ISE_deg2s", "ISE_over_T_deg2",
                              "L2_deg"))
    for name in ("kruskal_wallis", "pairwise"):
        key = ["scenario", "metric"] + (["a", "b"] if name == "pairwise" else [])
        a = got[name].set_index(key)["p_holm"].sort_index()
        b = oracle[name].set_index(key)["p_holm"].sort_index()
        pd.testing.assert_series_equal(a, b, check_exact=False, rtol=1e-12)


def test_unknown_definition_is_refused():
    with pytest.raises(ValueError, match="definitions.settling"):
        AD.substitutions({"settling": "by_eye"})
