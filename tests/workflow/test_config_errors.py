"""A bad config is refused at parse time with one readable message, before any job runs.

Each case writes the tiny .test config with one mistake, runs ``snakemake -n --cores 1 --configfile BAD``
in a temporary copy of the project and checks: non-zero exit, exactly one problem reported under
``pdnstudy: invalid configuration:``, naming the key, the bad value and (where the check knows it)
what is allowed; no Python traceback; nothing created under results/ or reports/.
"""

from __future__ import annotations

import copy
import os
from concurrent.futures import ThreadPoolExecutor

import pytest
import yaml

from helpers_pipeline import REPO, copy_project, load_test_config, output, snakemake, write_yaml
from pdnstudy.config import ConfigError

HEADER = "pdnstudy: invalid configuration:"


def setp(*path_and_value):
    """A mutation setting ``cfg[k1][k2]... = value``."""
    *keys, value = path_and_value

    def mutate(cfg):
        d = cfg
        for k in keys[:-1]:
            d = d[k]
        d[keys[-1]] = value
    return mutate


def rename_trials(cfg):
    cfg["montecarlo"]["trails"] = cfg["montecarlo"].pop("trials")


def strict_sigma(cfg):
    cfg["rbf"]["strict_condition11"] = True
    cfg["rbf"]["sigma_deg"] = [30.0, 13.8]


def add_variant(name, override):
    def mutate(cfg):
        cfg["sensitivity"]["variants"][name] = override
        cfg["sensitivity"]["run"] = [*cfg["sensitivity"]["run"], name]
    return mutate


def run_undefined_variant(cfg):
    cfg["sensitivity"]["run"] = [*cfg["sensitivity"]["run"], "nosuch"]


CASES = [
    pytest.param(setp("montecarlo", "trials", "many"), ["montecarlo.trials", '"many"', "integer"],
                 id="wrong-type-trials"),
    pytest.param(rename_trials, ["montecarlo", "unknown key", "trails", "allowed", "trials"],
                 id="typo-montecarlo-trails"),
    pytest.param(setp("metrics", "settling_band", 1.5), ["metrics.settling_band", "1.5", "maximum of 1"],
                 id="out-of-range-settling-band"),
    pytest.param(setp("metrics", "settling_band", 0), ["metrics.settling_band", "value 0", "minimum of 0"],
                 id="settling-band-zero"),
    pytest.param(setp("metrics", "settling_band", 1), ["metrics.settling_band", "value 1", "maximum of 1"],
                 id="settling-band-one"),
    pytest.param(setp("regulation", "setpoint_deg", [10]), ["regulation.setpoint_deg", "[10]", "2 entries"],
                 id="setpoint-wrong-length"),
    pytest.param(setp("regulation", "setpoint_deg", [-120, 120]),
                 ["regulation.setpoint_deg", "[-120, 120]", "outside the studied joint range", "-70.0, 10.0"],
                 id="setpoint-outside-joint-range"),
    pytest.param(setp("montecarlo", "setpoints_deg", [[-40.0, 120.0], [-120.0, 120.0]]),
                 ["montecarlo.setpoints_deg[1]", "[-120.0, 120.0]", "outside the studied joint range"],
                 id="montecarlo-setpoint-outside-joint-range"),
    pytest.param(setp("tracking", "owl_center_m", [2.0, 0.0]),
                 ["tracking.owl_center_m", "unreachable", "(0, 0.9]"], id="owl-out-of-reach"),
    pytest.param(setp("controllers", "pd", "kp", [0, 6.3]), ["controllers.pd.kp", "value 0", "minimum of 0"],
                 id="pd-gain-zero"),
    pytest.param(setp("controllers", "tanh", "kp", [100.0, -1.0]), ["controllers.tanh.kp", "-1.0", "minimum of 0"],
                 id="tanh-gain-negative"),
    pytest.param(setp("controllers", "pdn", "rho", [0.3, 1.0]), ["controllers.pdn.rho", "1.0", "maximum of 1"],
                 id="rho-one"),
    pytest.param(setp("controllers", "pd", "rho", [0.0, 0.45]), ["controllers.pd.rho", "value 0.0", "minimum of 0"],
                 id="rho-zero"),
    pytest.param(setp("montecarlo", "trials", 1), ["montecarlo.trials", "value 1", "minimum of 2"], id="one-trial"),
    pytest.param(strict_sigma, ["rbf.sigma_deg[0]", "30", "condition (11)", "allowed: sigma <"],
                 id="sigma-violates-condition-11"),
    pytest.param(setp("montecarlo", "chunk_size", 10), ["montecarlo.chunk_size", "10", "exceeds montecarlo.trials 6"],
                 id="chunk-larger-than-trials"),
    pytest.param(setp("montecarlo", "mode", "exact"), ["montecarlo.mode", '"exact"', "coefficients", "physical"],
                 id="unknown-montecarlo-mode"),
    pytest.param(setp("montecarlo", "horizon_s", 2.999),
                 ["montecarlo.horizon_s", "2.999", "whole number of samples", "0.0025"],
                 id="horizon-not-whole-samples"),
    pytest.param(setp("tracking", "n_points", 30), ["tracking.n_points", "30", "must divide the 2000 samples"],
                 id="owl-points-do-not-divide-duration"),
    pytest.param(add_variant("sd_big", {"montecarlo": {"rel_sd": 2.0}}),
                 ["sensitivity.variants.sd_big", "montecarlo.rel_sd", "2.0", "maximum of 1"],
                 id="variant-override-out-of-range"),
    pytest.param(add_variant("typo", {"montecarlo": {"trails": 5}}),
                 ["sensitivity.variants.typo", "unknown key", "trails"], id="variant-override-unknown-key"),
    pytest.param(add_variant("Bad-Name", {"metrics": {"settling_band": 0.02}}),
                 ["sensitivity.variants", "Bad-Name"], id="variant-bad-name"),
    pytest.param(run_undefined_variant, ["sensitivity.run", "nosuch", "not defined"], id="run-undefined-variant"),
    pytest.param(setp("simulation", "sample_period_s", float("nan")),
                 ["simulation.sample_period_s", "nan", "not a finite number"], id="nan-sample-period"),
    pytest.param(add_variant("nansd", {"montecarlo": {"rel_sd": float("nan")}}),
                 ["sensitivity.variants.nansd", "montecarlo.rel_sd", "nan", "not a finite number"],
                 id="variant-nan-rel-sd"),
    pytest.param(setp("tracking", "owl_height_m", float("inf")),
                 ["tracking.owl_height_m", "inf", "not a finite number"], id="inf-owl-height"),
    pytest.param(setp("montecarlo", "setpoints_deg", [[-40.0, 120.0], [10.0, 50.0]]),
                 ["montecarlo.setpoints_deg[1]", "[10.0, 50.0]", "outside the convex hull of the training points"],
                 id="setpoint-outside-training-hull"),
    pytest.param(setp("regulation", "horizon_s", 2.0),
                 ["regulation.horizon_s", "2.0", "montecarlo.horizon_s = 3.0", ">= montecarlo.horizon_s"],
                 id="regulation-shorter-than-montecarlo"),
    pytest.param(setp("montecarlo", "setpoints_deg", [[0.0, 90.0], [-40.0, 120.0]]),
                 ["montecarlo.setpoints_deg[0]", "[0.0, 90.0]", "regulation.setpoint_deg = [-40.0, 120.0]"],
                 id="montecarlo-first-setpoint-not-the-regulation-one"),
    pytest.param(add_variant("shorter", {"regulation": {"horizon_s": 1.0}}),
                 ["sensitivity.variants.shorter", "regulation.horizon_s", "1.0"], id="variant-breaks-horizon-rule"),
    pytest.param(add_variant("far", {"montecarlo": {"setpoints_deg": [[-120.0, 120.0]]}}),
                 ["sensitivity.variants.far", "montecarlo.setpoints_deg[0]", "outside the studied joint range"],
                 id="variant-override-setpoint-outside-joint-range"),
]


def _dry_run_bad(root, mutate):
    """Dry-run the .test config with one mistake in its own project copy: (exit code, output, copy)."""
    project = copy_project(root / "project")
    cfg = copy.deepcopy(load_test_config())
    mutate(cfg)
    bad = write_yaml(root / "bad.yaml", cfg)
    proc = snakemake(project, "-n", "--cores", "1", "--configfile", str(bad), timeout=180)
    return proc.returncode, output(proc), project


# The first SNAKEMAKE_CASES cases run through Snakemake itself (a Snakefile parse each, ~3 s of CPU; the
# fixture runs once per xdist worker); the rest go through the same check the Snakefile calls,
# in-process, to keep the suite fast.
SNAKEMAKE_CASES = 6


def _check_in_process(mutate):
    from pdnstudy.checks import check_config
    from pdnstudy.config import ConfigError

    cfg = copy.deepcopy(load_test_config())
    mutate(cfg)
    schema = yaml.safe_load((REPO / "workflow/schemas/config.schema.yaml").read_text())
    try:
        check_config(cfg, schema)
    except ConfigError as exc:
        return 1, f"pdnstudy: {exc}", None
    return 0, "accepted", None


@pytest.fixture(scope="module")
def refused(subprocesses, tmp_path_factory):
    """The Snakemake cases at once, as many in parallel as there are cores; the others in-process."""
    via_snakemake, in_process = CASES[:SNAKEMAKE_CASES], CASES[SNAKEMAKE_CASES:]
    roots = {c.id: tmp_path_factory.mktemp(c.id) for c in via_snakemake}
    with ThreadPoolExecutor(max_workers=max(2, os.cpu_count() or 1)) as pool:
        futures = {c.id: pool.submit(_dry_run_bad, roots[c.id], c.values[0]) for c in via_snakemake}
        out = {k: f.result() for k, f in futures.items()}
    out.update({c.id: _check_in_process(c.values[0]) for c in in_process})
    return out


@pytest.mark.parametrize("case", [pytest.param(c.id, id=c.id, marks=c.marks) for c in CASES])
def test_bad_config_is_refused_with_one_message(refused, case):
    returncode, out, project = refused[case]
    expected = next(c.values[1] for c in CASES if c.id == case)
    assert returncode != 0, f"snakemake accepted the bad config:\n{out[-2000:]}"
    assert "Traceback" not in out, out
    assert out.count(HEADER) == 1, out
    problems = [line for line in out[out.index(HEADER):].splitlines()[1:] if line.startswith("  - ")]
    assert len(problems) == 1, f"expected one problem, got {problems}"
    for text in expected:
        assert text in problems[0], f"{text!r} missing from: {problems[0]}"
    if project is not None:
        assert not (project / "results").exists() and not (project / "reports").exists()
        assert not (project / ".test/reports").exists()


def test_a_variant_that_sets_both_setpoints_may_move_the_montecarlo_one():
    from pdnstudy.checks import check_config

    cfg = copy.deepcopy(load_test_config())
    add_variant("elsewhere", {"regulation": {"setpoint_deg": [0.0, 90.0]},
                              "montecarlo": {"setpoints_deg": [[0.0, 90.0], [-40.0, 120.0]]}})(cfg)
    check_config(cfg)  # accepted: the variant says so itself
    add_variant("halfway", {"montecarlo": {"setpoints_deg": [[0.0, 90.0]]}})(cfg)
    check_config(cfg)  # also accepted: it sets the Monte Carlo set-points explicitly
    cfg["montecarlo"]["setpoints_deg"] = [[0.0, 90.0]]  # the default may not
    with pytest.raises(ConfigError, match=r"montecarlo.setpoints_deg\[0\]"):
        check_config(cfg)


def test_the_training_hull_check_agrees_with_scipy_delaunay():
    """The config check's hull test (facet equations of scipy's ConvexHull) against Delaunay.find_simplex."""
    import json

    import numpy as np

    from pdnstudy.checks import _inside_training_hull
    from pdnstudy.method.workspace import workspace_points
    from reference_method import in_hull

    cfg = load_test_config()
    cfg["workspace"]["layout"] = "scatter"  # any layout: the check builds the configured points
    pts = workspace_points(cfg)
    key = json.dumps([cfg["workspace"], cfg["plant"]["l_m"], cfg["seed"]], sort_keys=True)
    probe = np.random.default_rng(1).uniform([-75, 45], [15, 155], size=(500, 2))
    ours = np.array([_inside_training_hull(key, tuple(p)) for p in probe])
    assert 0.2 < ours.mean() < 0.95  # both answers occur
    np.testing.assert_array_equal(ours, in_hull(probe, pts["q_des_deg"][pts["train"]]))


def test_the_test_config_itself_is_valid(project_copy):
    proc = snakemake(project_copy, "-n", "--cores", "1", "--configfile",
                     ".test/config/config.yaml", "--quiet", "all", timeout=120)
    assert proc.returncode == 0, output(proc)[-3000:]
    assert HEADER not in output(proc)


@pytest.mark.parametrize("path", ["config/config.yaml", ".test/config/config.yaml", "config/default_only.yaml",
                                  "workflow/schemas/config.schema.yaml", "workflow/schemas/readings.schema.yaml",
                                  "data/readings.yaml", "data/claims.yaml"])
def test_the_fast_yaml_loader_reads_every_project_file_as_safe_load_does(path):
    """pdnstudy.config.load_yaml (libyaml's parser) gives exactly yaml.safe_load's objects."""
    import yaml

    from pdnstudy.config import load_yaml

    text = (REPO / path).read_text()
    assert load_yaml(text) == yaml.safe_load(text)


def test_a_bad_worker_count_stops_the_run_before_any_job(subprocesses, tmp_path, monkeypatch):
    """``PDNSTUDY_WORKERS`` is read when the Snakefile is parsed: a bad value is one line, and no job runs."""
    project = copy_project(tmp_path / "project")
    cfg = write_yaml(tmp_path / "test.yaml", load_test_config())
    monkeypatch.setenv("PDNSTUDY_WORKERS", "-1")
    proc = snakemake(project, "-n", "--cores", "1", "--configfile", str(cfg), timeout=180)
    assert proc.returncode != 0
    assert "pdnstudy: PDNSTUDY_WORKERS must be >= 0, got -1" in output(proc)
    assert "Job stats" not in output(proc)
