"""Tests for pdnstudy.method.calibration_sweep: the selection from one sweep is what the one-pass calibration
(tests/reference_method.py's calibrate, the oracle) returns, bit for bit, for every objective and settling
definition of the bank; readings that change only the selection share the sweep's key; a damaged sweep
stops its reader with one line."""

import copy
from pathlib import Path

import numpy as np
import pytest
import yaml

import reference_method as REF
from pdnstudy.config import deep_merge, nominal_coefficients, sim_kwargs
from pdnstudy.io import write_npz
from pdnstudy.method import calibration as CAL
from pdnstudy.method import calibration_sweep as SW
from pdnstudy_workflow.keys import stage_keys
from pdnstudy_workflow.verify import StageInputError, check_inputs, write_manifest

ROOT = Path(__file__).resolve().parents[3]
POINTS = np.array([[-40.0, 120.0], [0.0, 90.0], [-20.0, 140.0]])
COARSE, REFINE, HORIZON = [4, 4], [3, 3], 3.0
BANK = {"bands": [0.02, 0.05], "min_step_deg": [0.1, 1.0, 20.0]}


@pytest.fixture(scope="module")
def cfg():
    with open(ROOT / "config" / "config.yaml") as fh:
        return yaml.safe_load(fh)


def sim_for(cfg, band, min_step):
    """``calibrate``'s sim argument under one settling definition (the stage's, via config.sim_kwargs)."""
    c = copy.deepcopy(cfg)
    c["metrics"] = {"settling_band": band, "settling_min_step_deg": min_step}
    nominal = nominal_coefficients(c)
    return {**sim_kwargs(c), "plant": nominal, "nominal": nominal, "horizon_s": HORIZON}


def run_sweep(cfg, points=POINTS, max_batch=SW.MAX_BATCH, limits=None):
    cal = cfg["calibration"]
    return SW.sweep(points, rho=cfg["controllers"]["pdn"]["rho"], kp1_bounds=cal["kp1_bounds"],
                    kp2_bounds=cal["kp2_bounds"], coarse_grid=COARSE, refine_grid=REFINE,
                    limits=cal["limits"] if limits is None else limits, sim=sim_for(cfg, 0.05, 1.0),
                    settling_bank=BANK, max_batch=max_batch)


def run_calibrate(cfg, objective, band, min_step, limits=None):
    cal = cfg["calibration"]
    return REF.calibrate(POINTS, rho=cfg["controllers"]["pdn"]["rho"], kp1_bounds=cal["kp1_bounds"],
                         kp2_bounds=cal["kp2_bounds"], coarse_grid=COARSE, refine_grid=REFINE,
                         limits=cal["limits"] if limits is None else limits, sim=sim_for(cfg, band, min_step),
                         objective=objective)


@pytest.fixture(scope="module")
def swept(cfg):
    # an odd batch size: the recorded simulate calls cut the candidates anywhere, within points too
    return run_sweep(cfg, max_batch=37)


def assert_same(got: dict, want: dict):
    assert list(got) == list(want)
    for k in want:
        assert got[k].dtype == want[k].dtype, k
        assert np.array_equal(got[k], want[k], equal_nan=True), k


@pytest.mark.parametrize("objective", CAL.OBJECTIVES)
def test_selection_equals_the_one_pass_calibration_bit_for_bit(cfg, swept, objective):
    for band, min_step in SW.bank_entries(BANK):
        got = SW.select(swept, objective=objective, settling_band=band, settling_min_step_deg=min_step,
                        limits=cfg["calibration"]["limits"])
        assert_same(got, run_calibrate(cfg, objective, band, min_step))


def test_from_the_previous_point_the_selection_is_the_calibration_started_there(cfg):
    """``calibration.initial_state: previous_point``: each point's runs start at rest on the point before it
    (the first from hanging); the sweep's selection is still calibrate's, bit for bit (the prefix pruning
    holds from any state at rest), and the gains differ from the hanging start's."""
    q0 = CAL.initial_states(POINTS, "previous_point", cfg["simulation"]["initial_q_deg"])
    np.testing.assert_array_equal(q0, np.vstack([[0.0, 0.0], POINTS[:-1]]))
    assert CAL.initial_states(POINTS, "hanging", [0.0, 0.0]) is None
    cal = cfg["calibration"]
    kw = dict(rho=cfg["controllers"]["pdn"]["rho"], kp1_bounds=cal["kp1_bounds"], kp2_bounds=cal["kp2_bounds"],
              coarse_grid=COARSE, refine_grid=REFINE, limits=cal["limits"])
    sw = SW.sweep(POINTS, **kw, sim=sim_for(cfg, 0.05, 1.0), settling_bank=BANK, max_batch=37, q0_deg=q0)
    for objective in ("min_L2", "max_gain"):
        got = SW.select(sw, objective=objective, settling_band=0.05, settling_min_step_deg=1.0, limits=cal["limits"])
        want = REF.calibrate(POINTS, **kw, sim=sim_for(cfg, 0.05, 1.0), objective=objective, q0_deg=q0)
        assert_same(got, want)
        hanging = run_calibrate(cfg, objective, 0.05, 1.0)
        assert np.array_equal(got["kp"][0], hanging["kp"][0])      # the first point starts hanging either way
        assert not np.array_equal(got["kp"][1:], hanging["kp"][1:])
    with pytest.raises(ValueError, match="calibration.initial_state"):
        CAL.initial_states(POINTS, "somewhere", [0.0, 0.0])


def test_the_settling_definitions_of_the_bank_give_different_choices(cfg, swept):
    """The bank is not decoration: the definitions change the settling times the selection sees."""
    ts = {e: SW.select(swept, objective="min_settling", settling_band=e[0], settling_min_step_deg=e[1],
                       limits=cfg["calibration"]["limits"])["Ts_s"] for e in SW.bank_entries(BANK)}
    assert len({v.tobytes() for v in ts.values()}) > 1


def test_the_sweep_simulates_once_what_the_selections_visit(swept):
    p_, c_ = len(POINTS), COARSE[0] * COARSE[1]
    blocks = len(swept["fine_cell"])
    assert p_ <= blocks <= p_ * c_
    # each distinct (point, gains) once: the coarse grid, then the blocks' candidates not run yet
    distinct = {(p, *k) for p in range(p_) for k in map(tuple, swept["coarse_kp"])}
    distinct |= {(int(p), *k) for p, block in zip(swept["fine_point"], swept["fine_kp"]) for k in map(tuple, block)}
    assert int(swept["prefix_runs"]) == len(distinct)   # a short run each (the bounds), a full run if needed
    ran = {(int(p), *swept["coarse_kp"][c]) for p, c in np.argwhere(swept["coarse_run"])}
    ran |= {(int(p), *k) for p, block, flags in zip(swept["fine_point"], swept["fine_kp"], swept["fine_run"])
            for k, r in zip(map(tuple, block), flags) if r}
    runs = len(ran)
    assert int(swept["simulated"]) == runs < len(distinct) < p_ * c_ + blocks * (REFINE[0] * REFINE[1] + 1)
    assert sorted(swept) == sorted(SW.SWEEP_ARRAYS)


def test_gathered_chunks_are_the_whole_sweep(cfg, swept):
    parts = [run_sweep(cfg, POINTS[:1]), run_sweep(cfg, POINTS[1:])]
    whole = SW.gather(parts)
    assert_same(whole, swept)


def test_a_definition_outside_the_bank_is_a_one_line_miss(cfg, swept):
    with pytest.raises(SW.SweepMiss, match="settling_bank") as exc:
        SW.select(swept, objective="min_L2", settling_band=0.1, settling_min_step_deg=1.0,
                  limits=cfg["calibration"]["limits"])
    assert "\n" not in str(exc.value) and SW.SweepMiss.one_line


def test_other_criteria_than_the_sweeps_are_refused(cfg, swept):
    """The refine blocks and the pruning are those of the sweep's criteria (in its key): other limits stop."""
    limits = copy.deepcopy(cfg["calibration"]["limits"])
    limits["tau_Nm"] = [60.0, limits["tau_Nm"][1]]
    with pytest.raises(SW.SweepMiss, match="calibration.limits"):
        SW.select(swept, objective="max_gain", settling_band=0.05, settling_min_step_deg=1.0, limits=limits)


def test_pruned_candidates_are_infeasible_and_the_rest_is_simulated(cfg, swept):
    """The short runs skip candidates (the torque at t = 0 grows with k_p), and only infeasible ones."""
    assert not swept["coarse_run"].all() and swept["coarse_run"].any()
    limits = cfg["calibration"]["limits"]
    skipped = np.argwhere(~swept["coarse_run"])[:6]
    for p, c in skipped:   # re-simulated in full: each breaks a torque or velocity limit
        m, _ = REF.evaluate(POINTS[p:p + 1], swept["coarse_kp"][c][None, None], cfg["controllers"]["pdn"]["rho"],
                            sim_for(cfg, 0.05, 1.0), limits)
        over = np.any(np.abs(m["tau_peak_Nm"][0, 0]) >= limits["tau_Nm"]) or np.any(
            m["qdot_max_dps"][0, 0] >= limits["qdot_dps"])
        assert over, (p, c)


def test_a_point_where_nothing_is_feasible_is_simulated_whole_and_ranked_by_violation(cfg):
    limits = copy.deepcopy(cfg["calibration"]["limits"])
    limits["qdot_dps"] = [1.0, 1.0]   # nothing moves that slowly and settles in time
    sw = run_sweep(cfg, limits=limits)
    assert sw["coarse_run"].all()
    for objective in ("min_L2", "max_gain"):
        got = SW.select(sw, objective=objective, settling_band=0.05, settling_min_step_deg=1.0, limits=limits)
        assert not got["feasible"].any()
        assert_same(got, run_calibrate(cfg, objective, 0.05, 1.0, limits))


def test_a_config_whose_settling_definition_is_not_banked_stops_before_any_job(full_cfg):
    from pdnstudy.checks import check_config
    from pdnstudy.config import ConfigError

    check_config(deep_merge(full_cfg, {"metrics": {"settling_band": 0.02}}))     # banked: fine
    with pytest.raises(ConfigError, match="calibration.settling_bank.bands"):
        check_config(deep_merge(full_cfg, {"metrics": {"settling_band": 0.1}}))


# --- keys: which readings share a sweep -----------------------------------------------------------

@pytest.fixture(scope="module")
def full_cfg():
    from pdnstudy.config import load_config

    return load_config(ROOT / "config/config.yaml")


@pytest.mark.parametrize("override", [
    {"calibration": {"objective": "max_gain"}},
    {"calibration": {"objective": "min_settling"}},
    {"metrics": {"settling_band": 0.02}},
    {"metrics": {"settling_min_step_deg": 20.0}},
], ids=["max_gain", "min_settling", "band2", "min_step20"])
def test_a_selection_only_reading_shares_the_sweep(full_cfg, override):
    a, b = stage_keys(full_cfg), stage_keys(deep_merge(full_cfg, override))
    assert a["calibration_sweep"] == b["calibration_sweep"]
    assert a["calibration"] != b["calibration"]


@pytest.mark.parametrize("override", [
    {"calibration": {"horizon_s": 3.0}},
    {"simulation": {"saturate_torque": True}},
    {"calibration": {"coarse_grid": [12, 12]}},
    {"controllers": {"pdn": {"rho": [0.35, 0.45]}}},
    {"calibration": {"initial_state": "previous_point"}},
], ids=["horizon", "saturation", "candidates", "rho", "start"])
def test_what_changes_a_trajectory_is_a_new_sweep(full_cfg, override):
    assert stage_keys(full_cfg)["calibration_sweep"] != stage_keys(deep_merge(full_cfg, override))["calibration_sweep"]


def test_the_reading_design_needs_fewer_sweeps_than_selections(full_cfg):
    """Over the default, the variants and the reading design, the objective and settling readings of the
    default's workspace reuse the default's sweep (docs/reading_space.md)."""
    from pdnstudy.checks import load_schema
    from pdnstudy_workflow.keys import variant_records
    from pdnstudy_workflow.readings import design_rows, load_space, reading_records

    space = load_space(ROOT / "data/readings.yaml", full_cfg["readings"]["axes"])
    recs = {**variant_records(full_cfg), **reading_records(full_cfg, space, design_rows(full_cfg, space,
                                                                                         load_schema()))}
    sweeps = {r["calibration_sweep"]["key"] for r in recs.values()}
    selections = {r["calibration"]["key"] for r in recs.values()}
    assert len(sweeps) < len(selections)
    default = recs["default"]["calibration_sweep"]["config"], recs["default"]["workspace"]["key"]
    # the readings on the default's trajectories (same sweep config and points) but another selection
    others = [r for r in recs.values() if (r["calibration_sweep"]["config"], r["workspace"]["key"]) == default
              and r["calibration"]["key"] != recs["default"]["calibration"]["key"]]
    objectives = {r["calibration"]["config"]["calibration"]["objective"] for r in others}
    assert set(CAL.OBJECTIVES) - {"min_L2"} <= objectives   # every other objective is among them
    assert {r["calibration_sweep"]["key"] for r in others} == {recs["default"]["calibration_sweep"]["key"]}


# --- the sweep file is checked like every stage file ----------------------------------------------

def test_a_damaged_sweep_stops_its_reader_with_one_line(tmp_path, monkeypatch, swept):
    monkeypatch.chdir(tmp_path)
    folder = tmp_path / "results/calibration_sweep/0123456789ab"
    folder.mkdir(parents=True)
    path = "results/calibration_sweep/0123456789ab/sweep.npz"
    write_npz(path, **swept)
    record = {"stage": "calibration_sweep", "key": "0123456789ab", "config": {}, "inputs": {}}
    write_manifest(folder / "manifest.json", record, "calibration_sweep", {"sweep": path})
    check_inputs({"sweep": path}, {"calibration_sweep": "0123456789ab"})   # whole: passes
    data = Path(path).read_bytes()
    Path(path).write_bytes(data[: len(data) // 2])
    with pytest.raises(StageInputError) as exc:
        check_inputs({"sweep": path}, {"calibration_sweep": "0123456789ab"})
    msg = str(exc.value)
    assert "\n" not in msg and msg.startswith(path) and "--forcerun calibration_sweep" in msg
