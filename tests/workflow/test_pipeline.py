"""Operational tests of the workflow on the tiny .test config, in temporary copies of the project.

One local run from nothing (``completed``) and one run from nothing through the cluster-generic
executor (``cluster``) are made once and shared; tests that change a run work on a copy of it.
"""

from __future__ import annotations

import json
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

import helpers_pipeline as hp
from helpers_pipeline import (
    TEST_CONFIG,
    TEST_REPORTS,
    copy_run,
    digests,
    dry_run,
    mtimes,
    snakemake,
    stage_file,
    write_yaml,
)
from pdnstudy.plots.figures import FIGURE_NAMES, SUMMARY_FIGURE_NAMES
from pdnstudy_workflow.registry import STAT_TABLES

pytestmark = [pytest.mark.pipeline, pytest.mark.usefixtures("subprocesses")]

REPORT_CSVS = (f"{TEST_REPORTS}/tables/*.csv", f"{TEST_REPORTS}/claims_audit.csv")
UPSTREAM = {"workspace", "calibration_sweep_chunk", "calibration_sweep", "calibration", "rbf", "regulation",
            "disturbance", "tracking", "montecarlo_chunk", "montecarlo"}


@pytest.fixture(scope="session")
def completed(completed_run):
    return completed_run


@pytest.fixture(scope="session")
def cluster(cluster_run):
    return cluster_run


def _append_comment(path):
    with open(path, "a") as fh:
        fh.write("\n# edited by tests/workflow/test_pipeline.py\n")


# --- end to end ---------------------------------------------------------------------------------

def test_end_to_end_produces_every_report(completed):
    print(f"\n.test pipeline wall time: {hp.TIMINGS.get('local .test run', float('nan')):.1f} s")
    readme = completed / TEST_REPORTS / "README.md"
    assert readme.is_file() and readme.stat().st_size > 1000
    audit = pd.read_csv(completed / TEST_REPORTS / "claims_audit.csv")
    assert list(audit.columns) == hp.AUDIT_COLUMNS
    assert len(audit) > 0 and audit["claim_id"].is_unique
    assert set(audit["verdict"]) <= hp.VERDICTS
    # every table the tables rule declares, and every figure of the registry (pdnstudy.plots.figures)
    declared = [f for f, rule in hp.summary_outputs(completed, "--configfile", TEST_CONFIG) if rule == "tables"]
    csvs = [f for f in declared if f.startswith(f"{TEST_REPORTS}/tables/") and f.endswith(".csv")]
    assert len(csvs) >= 10
    for f in declared:
        assert (completed / f).is_file() and (completed / f).stat().st_size > 0, f
    for fig in FIGURE_NAMES:
        png = completed / TEST_REPORTS / f"figures/{fig}.png"
        assert png.is_file(), png
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 5000, png


def test_contract_columns_of_the_main_tables(completed):
    regulation = pd.read_csv(completed / TEST_REPORTS / "tables/regulation.csv")
    assert list(regulation.columns) == [
        "controller", "kp1", "kp2", "kv1", "kv2", "L2_deg", "L2_pct_of_PDN", "ISE_deg2s", "energy_J",
        "tau1_peak_Nm", "tau2_peak_Nm", "tau1_final_Nm", "tau2_final_Nm", "Ts1_s", "Ts2_s", "overshoot1_pct",
        "overshoot2_pct", "qdot1_max_dps", "qdot2_max_dps"]
    assert sorted(regulation["controller"]) == ["PD", "PDN", "Tanh"]
    summary = pd.read_csv(completed / TEST_REPORTS / "tables/montecarlo_summary.csv")
    assert list(summary.columns) == ["scenario", "metric", "controller", "n", "median", "ci_low", "ci_high",
                                     "lilliefors_p", "kw_H", "kw_p", "n_censored"]
    assert {"sp1", "single", "pooled"} <= set(summary["scenario"])
    tracking = pd.read_csv(completed / TEST_REPORTS / "tables/tracking.csv")
    assert list(tracking.columns) == ["controller", "L2_deg", "L2_pct_of_PD", "energy_J", "energy_pct_of_Tanh"]


# --- determinism and self-contained jobs --------------------------------------------------------

def test_second_run_from_scratch_is_byte_identical(completed, cluster):
    """The cluster-generic run is the second run from nothing: another copy, other processes, other order."""
    first, second = digests(completed, REPORT_CSVS), digests(cluster, REPORT_CSVS)
    assert len(first) >= 10 and first.keys() == second.keys()
    differ = [k for k in first if first[k] != second[k]]
    assert not differ, f"not byte-identical between two runs from scratch: {differ}"


def test_cluster_generic_jobs_are_self_contained(completed, cluster):
    print(f"\ncluster-generic .test run wall time: {hp.TIMINGS.get('cluster-generic .test run', float('nan')):.1f} s")
    assert (cluster / TEST_REPORTS / "claims_audit.csv").is_file()
    state = cluster / ".snakemake/cluster-generic-local"
    exits = sorted(state.glob("*.exit"))
    assert len(exits) >= 10, "the jobs did not go through submit.sh"  # ~14 job scripts (MC etc. grouped)
    assert all(p.read_text().strip() == "0" for p in exits)
    first, second = digests(completed, REPORT_CSVS), digests(cluster, REPORT_CSVS)
    assert first == second


def test_chunk_size_does_not_change_the_results(completed, tmp_path):
    run = copy_run(completed, tmp_path / "project")
    override = write_yaml(tmp_path / "chunks.yaml", {"montecarlo": {"chunk_size": 2}})
    files = [stage_file("montecarlo", "trials"), *[stage_file("statistics", t) for t in STAT_TABLES]]
    rechunked = [stage_file("montecarlo", "trials", override),
                 *[stage_file("statistics", t, override) for t in STAT_TABLES]]
    assert set(files).isdisjoint(rechunked)  # chunk_size is part of the Monte Carlo key: new folders
    hp.check(snakemake(run, "--cores", "2", "--configfile", TEST_CONFIG, str(override), "--", *rechunked),
             "rerun with chunk_size 2")
    chunks = sorted((run / rechunked[0]).parent.glob("sp0/chunk*.npz"))
    assert len(chunks) == 3  # 6 trials in 3 chunks now
    for before, after in zip(files, rechunked):
        assert (completed / before).read_bytes() == (run / after).read_bytes(), after


# --- incremental reruns -------------------------------------------------------------------------

def _keys(run, stage):
    """The distinct ``stage`` keys of the default, the variants and the readings (logs/variants.tsv; the design
    is known at parse time, so a dry run knows them all)."""
    variants = pd.read_csv(run / "logs/variants.tsv", sep="\t")
    return variants[stage].nunique()


def _reading_only_key(run, stage):
    """A key of ``stage`` that only readings use (no default's or variant's job serves it)."""
    variants = pd.read_csv(run / "logs/variants.tsv", sep="\t")
    readings = variants["variant"].str.startswith("reading:")
    keys = sorted(set(variants.loc[readings, stage]) - set(variants.loc[~readings, stage]))
    assert keys, f"no {stage} key of the .test readings beyond the default's and the variants'"
    return keys[0]


def test_complete_run_has_nothing_to_do(completed):
    plan = dry_run(completed, "--configfile", TEST_CONFIG)
    assert "Nothing to be done" in plan.text and not plan.rules


def test_config_change_reruns_only_the_affected_stages(completed, tmp_path):
    override = write_yaml(tmp_path / "boot.yaml", {"statistics": {"bootstrap_resamples": 300}})
    plan = dry_run(completed, "--configfile", TEST_CONFIG, str(override))
    assert {"statistics", "audit", "sensitivity", "tables", "report_readme"} <= plan.rules
    assert plan.rules.isdisjoint(UPSTREAM), plan.jobs
    # a new statistics key, one job, for each statistics key of the default, the variants and the design's readings
    assert plan.jobs["statistics"] == _keys(completed, "statistics") > 3
    new = stage_file("statistics", "summary", override)
    assert any("Missing output files" in r and new in r for r in plan.reasons["statistics"])
    assert not any("Params have changed" in r for rs in plan.reasons.values() for r in rs)


def test_more_trials_rerun_the_monte_carlo_but_not_the_calibration(completed, tmp_path):
    override = write_yaml(tmp_path / "trials.yaml", {"montecarlo": {"trials": 8}})
    plan = dry_run(completed, "--configfile", TEST_CONFIG, str(override))
    assert {"montecarlo_chunk", "montecarlo", "statistics", "tables"} <= plan.rules
    assert plan.rules.isdisjoint({"workspace", "calibration_sweep_chunk", "calibration", "rbf", "regulation"}), \
        plan.jobs


def test_statistics_change_redraws_only_the_summary_figures(completed, tmp_path):
    """The paper's figures do not read the statistics; the dashboard and the forest plot (the audit's) do."""
    override = write_yaml(tmp_path / "boot.yaml", {"statistics": {"bootstrap_resamples": 300}})
    plan = dry_run(completed, "--configfile", TEST_CONFIG, str(override))
    assert sorted(re.findall(r"wildcards: figure=(\w+)", plan.text)) == sorted(SUMMARY_FIGURE_NAMES)


def test_touching_a_library_file_without_change_reruns_nothing(completed, tmp_path):
    """Snakemake 9 compares checksums of inputs that are only newer: a bare touch is not a change."""
    run = copy_run(completed, tmp_path / "project")
    (run / "src/pdnstudy/stats/analysis.py").touch()
    assert not dry_run(run, "--configfile", TEST_CONFIG).rules


def test_editing_analysis_reruns_statistics_not_calibration(completed, tmp_path):
    run = copy_run(completed, tmp_path / "project")
    _append_comment(run / "src/pdnstudy/stats/analysis.py")
    plan = dry_run(run, "--configfile", TEST_CONFIG)
    # every statistics key of the default, the variants and the readings: one job each
    assert plan.jobs.get("statistics") == _keys(completed, "statistics") > 3
    assert {"audit", "tables", "report_readme"} <= plan.rules
    assert plan.rules.isdisjoint(UPSTREAM), plan.jobs
    assert all("src/pdnstudy/stats/analysis.py" in r for r in plan.reasons["statistics"])


def test_editing_a_stage_module_reruns_its_rule_alone(completed, tmp_path):
    """A stage function's module is an input of its rule (stage_lib): an edit reruns every key of that stage,
    the readings' too, and what reads it, nothing upstream or beside it."""
    run = copy_run(completed, tmp_path / "project")
    _append_comment(run / "src/pdnstudy_workflow/stages/tracking.py")
    plan = dry_run(run, "--configfile", TEST_CONFIG)
    assert plan.jobs.get("tracking") == _keys(completed, "tracking") > 1
    assert plan.rules.isdisjoint(UPSTREAM - {"tracking"}), plan.jobs
    assert "statistics" not in plan.rules
    assert all("src/pdnstudy_workflow/stages/tracking.py" in r for r in plan.reasons["tracking"])


def test_editing_calibration_reruns_the_sweep_and_the_selections(completed, tmp_path):
    run = copy_run(completed, tmp_path / "project")
    _append_comment(run / "src/pdnstudy/method/calibration.py")
    plan = dry_run(run, "--configfile", TEST_CONFIG)
    # the 2 chunks of the one sweep the default and band_2pct share
    assert plan.jobs.get("calibration_sweep_chunk") == 2
    assert plan.jobs.get("calibration") == 2  # the default's and band_2pct's selections
    assert {"calibration_sweep", "rbf", "montecarlo_chunk", "statistics", "tables"} <= plan.rules
    assert "workspace" not in plan.rules
    assert all("src/pdnstudy/method/calibration.py" in r for r in plan.reasons["calibration_sweep_chunk"])


# --- failures -----------------------------------------------------------------------------------

def test_failing_job_leaves_no_partial_output_and_the_rerun_resumes(completed, tmp_path):
    run = copy_run(completed, tmp_path / "project")
    kept = ["results/calibration/**/*.csv", "results/rbf/**/*", "results/regulation/**/*", "results/montecarlo/**/*",
            "results/disturbance/**/*"]
    before = mtimes(run, kept)
    # a 10^6 N m pulse makes the RK4 integration blow up: the simulator raises SimulationDiverged
    diverge = write_yaml(tmp_path / "diverge.yaml", {"disturbance": {"torque_Nm": 1.0e6}})
    target = stage_file("disturbance", "table", diverge)
    proc = snakemake(run, "--cores", "2", "--configfile", TEST_CONFIG, str(diverge), "--", target)
    assert proc.returncode != 0
    out = hp.output(proc)
    assert "SimulationDiverged" in out and "Traceback" not in out  # one line; the traceback is in the rule log
    log = next((run / "logs/disturbance").glob(f"{target.split('/')[2]}.log"))
    assert "Traceback" in log.read_text()
    assert not (run / target).parent.exists() or not any((run / target).parent.iterdir())
    assert hp.stray_temp_files(run) == []
    incomplete = run / ".snakemake/incomplete"
    assert not incomplete.exists() or not any(incomplete.iterdir())  # nothing marked half-done
    assert mtimes(run, kept) == before  # nothing upstream recomputed, the good disturbance untouched
    # back to the good config: its disturbance exists under its own key, nothing to do
    assert not dry_run(run, "--configfile", TEST_CONFIG).rules


def test_interrupted_run_recovers_with_the_readme_command(completed, tmp_path):
    """SIGKILL of Snakemake mid-job leaves a lock and an incomplete output: the message names the one
    command (`snakemake --unlock`), and after it the plain command reruns the job (profile: rerun-incomplete)."""
    run = copy_run(completed, tmp_path / "project")
    # a script job (its own process, seconds of imports and simulation), not a run: job that may end in
    # the fraction of a second between its start and the kill
    target = str(Path(stage_file("calibration_sweep", "sweep")).parent / "chunks" / "0.npz")
    cmd = [sys.executable, "-m", "snakemake", "--cores", "1", "--configfile", TEST_CONFIG, "--forcerun",
           "calibration_sweep_chunk", "--", target]
    proc = subprocess.Popen(cmd, cwd=run, env=hp.env(), stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                            start_new_session=True)
    deadline = time.time() + 120
    for line in proc.stdout:
        if "rule calibration_sweep_chunk:" in line or time.time() > deadline:
            break
    time.sleep(0.3)  # the job has started (its output is marked incomplete), its script is still importing
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    marked = run / ".snakemake/incomplete"
    assert marked.is_dir() and any(marked.iterdir()), "the kill came too late to interrupt the job"
    locked = snakemake(run, "--cores", "2", "--configfile", TEST_CONFIG, "--", target)
    assert locked.returncode != 0
    assert "snakemake --unlock" in hp.output(locked)
    hp.check(snakemake(run, "--unlock", "--configfile", TEST_CONFIG), "snakemake --unlock")
    resumed = hp.check(snakemake(run, "--cores", "2", "--configfile", TEST_CONFIG, "--", target), "resumed run")
    assert "calibration_sweep_chunk" in hp.parse_plan(hp.output(resumed)).rules
    assert (run / target).read_bytes() == (completed / target).read_bytes()


# --- content-addressed stages ----------------------------------------------------------------------

def _variant_config(tmp_path, **variants):
    cfg = hp.load_test_config()["sensitivity"]
    return write_yaml(tmp_path / "variants.yaml", {"sensitivity": {
        "run": [*cfg["run"], *variants], "variants": {**cfg["variants"], **variants}}})


def test_sigma_variant_reruns_fit_rbf_and_after_not_before(completed, tmp_path):
    extra = _variant_config(tmp_path, wide={"rbf": {"sigma_deg": [9.0, 13.8]}})
    plan = dry_run(completed, "--configfile", TEST_CONFIG, str(extra))
    assert plan.jobs["rbf"] == 1
    assert {"regulation", "montecarlo_chunk", "montecarlo", "disturbance", "tracking", "statistics", "audit",
            "sensitivity", "tables"} <= plan.rules
    assert plan.rules.isdisjoint({"workspace", "calibration_sweep_chunk", "calibration_sweep", "calibration"}), \
        plan.jobs


def test_rho_variant_reruns_the_calibration_that_uses_it(completed, tmp_path):
    extra = _variant_config(tmp_path, rho={"controllers": {"pdn": {"rho": [0.35, 0.45]}}})
    plan = dry_run(completed, "--configfile", TEST_CONFIG, str(extra))
    assert plan.jobs["calibration_sweep_chunk"] == 2 and plan.jobs["calibration"] == 1 and plan.jobs["rbf"] == 1
    assert "workspace" not in plan.rules


def test_variants_with_identical_effective_inputs_share_their_outputs(completed, tmp_path):
    # a and b are the same reading; c restates a default value (no effective change at all)
    extra = _variant_config(tmp_path, a={"statistics": {"alpha": 0.01}}, b={"statistics": {"alpha": 0.01}},
                            c={"tracking": {"n_points": 40}})
    plan = dry_run(completed, "--configfile", TEST_CONFIG, str(extra))
    assert plan.jobs["statistics"] == 1 and plan.jobs["audit"] == 1, plan.jobs  # one job serves a and b
    assert plan.rules.isdisjoint(UPSTREAM), plan.jobs
    assert plan.rules == {"statistics", "audit", "sensitivity", "tables", "report_readme", "config_snapshot"}, \
        plan.jobs  # the variants' audits are not the default's: no figure, not even the dashboard, is redrawn


def _readings_axes(tmp_path, *axes):
    cfg = hp.load_test_config()["readings"]
    return write_yaml(tmp_path / "axes.yaml", {"readings": {"axes": [*cfg["axes"], *axes]}})


def test_a_reading_sharing_the_default_calibration_runs_no_calibration_job(completed, tmp_path):
    """A new axis of the Monte Carlo only: its readings run the Monte Carlo and after, never the calibration."""
    plan = dry_run(completed, "--configfile", TEST_CONFIG, str(_readings_axes(tmp_path, "mc_distribution")))
    assert {"montecarlo_chunk", "statistics", "readings_tables"} <= plan.rules, plan.jobs
    assert any(r.startswith("audit_batch_") for r in plan.rules), plan.jobs  # the readings' audits, in batches
    assert plan.rules.isdisjoint({"workspace", "calibration_sweep_chunk", "calibration_sweep", "calibration", "rbf"}), \
        plan.jobs


def test_a_reading_of_the_calibration_objective_reselects_without_simulating(completed, tmp_path):
    """The counterpart: each of the 3 other objectives (a shared axis: one at a time, never on a factor's grid)
    is a new selection, chosen from the default's sweep: no sweep job runs."""
    plan = dry_run(completed, "--configfile", TEST_CONFIG, str(_readings_axes(tmp_path, "calibration_objective")))
    assert plan.jobs["calibration"] == 3, plan.jobs
    assert plan.rules.isdisjoint({"workspace", "calibration_sweep_chunk", "calibration_sweep"}), plan.jobs


def test_summary_lists_every_result_file_with_its_one_rule(completed):
    """Snakemake's own metadata knows every file under results/: each is an output of exactly one rule of the
    DAG (`--summary`); the benchmark files are each of a rule of that DAG (`benchmark:`)."""
    declared = {}
    for f, rule in hp.summary_outputs(completed, "--configfile", TEST_CONFIG):
        declared.setdefault(f, set()).add(rule)
    assert all(len(rules) == 1 for rules in declared.values())
    rules = {r for rs in declared.values() for r in rs}
    files = [str(p.relative_to(completed)) for p in (completed / "results").rglob("*") if p.is_file()]
    benchmarks = [f for f in files if f.startswith("results/benchmarks/")]
    assert sorted(f for f in files if f not in benchmarks and f not in declared) == []
    assert benchmarks and {f.split("/")[2] for f in benchmarks} <= rules
    # the readings' stages among them, by the stages' own rules
    key = _reading_only_key(completed, "statistics")
    assert declared[f"results/statistics/{key}/summary.csv"] == {"statistics"}


def test_forcerun_reaches_a_readings_stage(completed, tmp_path):
    """`--forcerun statistics` reruns every statistics key, the readings' too; rerun, a reading's statistics
    key writes the same files, and its manifest names the rule to force."""
    key = _reading_only_key(completed, "statistics")
    plan = dry_run(completed, "--configfile", TEST_CONFIG, "--forcerun", "statistics")
    assert plan.jobs["statistics"] == _keys(completed, "statistics")
    assert f"results/statistics/{key}/summary.csv" in plan.text
    run = copy_run(completed, tmp_path / "project")
    folder = run / "results/statistics" / key

    def contents():
        return {f.name: f.read_bytes() for f in folder.iterdir()}

    before = contents()
    assert json.loads(before["manifest.json"])["written_by"] == "statistics"
    proc = hp.check(snakemake(run, "--cores", "2", "--configfile", TEST_CONFIG, "--forcerun", "statistics", "--",
                              f"results/statistics/{key}/manifest.json"), f"the statistics rule for {key}")
    assert hp.parse_plan(hp.output(proc)).jobs.get("statistics") == 1
    assert contents() == before


def test_readings_tables_and_figures_from_the_run(completed):
    tables = completed / TEST_REPORTS / "tables"
    readings = pd.read_csv(tables / "readings.csv")
    # the default, every value of the .test axes one at a time, and the Monte Carlo factor's grid: mc_sd x
    # ci_method (3 x 2) less the default and the three readings one axis away
    fixed = 1 + (3 - 1) + (2 - 1) + (2 - 1)
    grid = readings[readings["role"] == "grid"]
    assert len(readings) == fixed + len(grid) and len(grid) == 3 * 2 - 1 - (3 - 1) - (2 - 1)
    assert readings["reading_id"].iloc[0] == "default" and readings["reading_id"].is_unique
    assert "seed" not in set(readings["role"]) and readings["loglik"].notna().all()
    robust = pd.read_csv(tables / "claim_robustness.csv")
    audit = pd.read_csv(completed / TEST_REPORTS / "claims_audit.csv")
    assert set(robust["claim_id"]) == set(audit.loc[audit["kind"] == "result", "claim_id"])
    # a claim's fractions come from its own grid readings: a Monte Carlo claim's are the factor's 6 cells,
    # a tracking claim's the default and its one-at-a-time reading
    by = robust.set_index("claim_id")["n_readings"]
    assert by["mc1_Ts1_PDN_median"] == 3 * 2 and by["trk_L2_ranking"] == 2
    seeds = pd.read_csv(tables / "seed_replicates.csv")
    assert sorted(seeds["seed"].unique()) == list(range(hp.load_test_config()["draws"]))
    axes = pd.read_csv(tables / "posterior_axes.csv")
    assert set(axes["axis"]) == {"mc_sd", "ci_method", "tracking_start"}
    assert np.allclose(axes.groupby("axis")[["prior", "posterior"]].sum(), 1.0)
    assert np.allclose(axes.loc[axes["axis"] == "mc_sd", "prior"], 1 / 3)      # uniform over the factor's grid
    claims = pd.read_csv(tables / "posterior_claims.csv")
    assert set(claims["claim_id"]) == set(robust["claim_id"]) and claims["p_reproduced_loo"].between(0, 1).all()
    latent = pd.read_csv(tables / "posterior_latent.csv").set_index("latent")
    assert {"torque_instant_ms", "settling_band_pct", "pdn_kp1_Nm_per_rad", "pdn_kp2_Nm_per_rad"} <= set(latent.index)
    assert (latent["lo90"] <= latent["map"]).all() and (latent["map"] <= latent["hi90"]).all()
    assert 0 <= latent.at["torque_instant_ms", "map"] <= 1e3 * hp.load_test_config()["simulation"]["sample_period_s"]
    checks = pd.read_csv(tables / "posterior_checks.csv")
    assert list(checks.columns) == ["check", "predicted_lo", "predicted_hi", "paper", "inside"] and len(checks)
    sbc = pd.read_csv(tables / "sbc.csv")
    assert sbc["truth_id"].nunique() == hp.load_test_config()["readings"]["posterior"]["sbc_papers"]
    for fig in ("figR1_readings_spec_curve", "figR2_readings_axis_effects"):
        assert (completed / TEST_REPORTS / f"figures/{fig}.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    page = (completed / TEST_REPORTS / "readings.md").read_text()
    assert "## What the paper's numbers identify" in page and "## Predictive checks" in page


def test_readings_off_runs_the_default_alone(completed, tmp_path):
    plan = dry_run(completed, "--configfile", TEST_CONFIG, str(write_yaml(tmp_path / "off.yaml",
                                                                          {"readings": {"run": False}})))
    assert plan.rules.isdisjoint({"readings", "readings_tables", "audit", "statistics"}), \
        plan.jobs
    assert "report_readme" in plan.rules      # the report loses its reading-space section


def test_the_test_run_leaves_git_status_clean(completed):
    assert hp.git_status(completed) == ""
    assert not (completed / "reports").exists()  # the committed reports/ are never written by another config
    assert (completed / TEST_REPORTS / "README.md").is_file()


def test_manifests_record_the_key_and_the_counts(completed):
    manifest = json.loads((completed / stage_file("montecarlo", "manifest")).read_text())
    cfg = hp.run_config()["montecarlo"]
    assert manifest["stage"] == "montecarlo" and manifest["written_by"] == "montecarlo"
    assert manifest["config"]["montecarlo"]["trials"] == cfg["trials"]
    assert manifest["inputs"] == {"rbf": stage_file("rbf", "manifest").split("/")[2]}
    assert manifest["counts"]["rows"] == len(cfg["setpoints_deg"]) * 3 * cfg["trials"]
    assert manifest["files"]["trials.csv"]["rows"] == manifest["counts"]["rows"]


def _truncate_lines(path):
    lines = path.read_bytes().splitlines(keepends=True)
    path.write_bytes(b"".join(lines[: len(lines) // 2]))


def _truncate_bytes(path):
    data = path.read_bytes()
    path.write_bytes(data[: len(data) // 2 + 7])


@pytest.mark.parametrize("stage, name, cut, reader, producer", [
    ("montecarlo", "trials", _truncate_lines, "statistics", "montecarlo"),
    ("calibration", "gains", _truncate_bytes, "rbf", "calibration"),
    ("calibration_sweep", "sweep", _truncate_bytes, "calibration", "calibration_sweep"),
    ("montecarlo", "bands", _truncate_bytes, "statistics", "montecarlo"),
    ("rbf", "network", _truncate_bytes, "regulation", "rbf"),
], ids=["csv-at-a-line", "csv-at-a-byte", "sweep-npz", "npz", "json"])
def test_a_damaged_input_stops_with_one_line_naming_it(completed, tmp_path, stage, name, cut, reader, producer):
    run = copy_run(completed, tmp_path / "project")
    damaged = stage_file(stage, name)
    cut(run / damaged)
    target = stage_file(reader, "manifest")  # the stage that reads the damaged file
    proc = snakemake(run, "--cores", "1", "--configfile", TEST_CONFIG, "--", target)
    out = hp.output(proc)
    assert proc.returncode != 0
    assert "Traceback" not in out
    lines = [line for line in out.splitlines() if line.startswith("pdnstudy [")]
    assert len(lines) == 1, out[-3000:]
    assert damaged in lines[0] and "expected" in lines[0] and "found" in lines[0]
    assert f"--forcerun {producer}" in lines[0]


def test_a_damaged_stage_file_stops_a_figure_with_one_line_naming_it(completed, tmp_path):
    """The figures read the default's stage files; one cut at a line stops the figure rule in one line."""
    run = copy_run(completed, tmp_path / "project")
    damaged = stage_file("regulation", "table")
    _truncate_lines(run / damaged)
    proc = snakemake(run, "--cores", "1", "--configfile", TEST_CONFIG, "--forcerun", "figure", "--",
                     f"{TEST_REPORTS}/figures/fig03_regulation.png")
    out = hp.output(proc)
    assert proc.returncode != 0 and "Traceback" not in out
    lines = [line for line in out.splitlines() if line.startswith("pdnstudy [")]
    assert len(lines) == 1 and damaged in lines[0] and "expected" in lines[0], out[-3000:]
    assert "--forcerun regulation" in lines[0]


# --- execution profiles -------------------------------------------------------------------------

def test_slurm_profile_declares_generic_resources(completed):
    summary = stage_file("statistics", "summary")
    proc = hp.check(snakemake(completed, "-n", "--profile", "workflow/profiles/slurm", "--configfile", TEST_CONFIG,
                              "--forcerun", "statistics", "montecarlo_chunk", "--", summary),
                    "dry run with the slurm profile")
    out = hp.output(proc)
    # the default profile is found through the top-level link profiles -> workflow/profiles
    assert "Using profiles workflow/profiles/slurm and workflow specific profile profiles/default" in out
    blocks = {m.group(1): m.group(2)
              for m in re.finditer(r"^rule (\w+):\n(.*?)(?=\n\n|\n\[|\nrule |\nJob stats|\Z)", out,
                                   flags=re.DOTALL | re.MULTILINE)}  # a job's block ends where the next begins
    assert "mem_mb=16000" in blocks["statistics"] and "runtime=120" in blocks["statistics"]
    assert "mem_mb=2000" in blocks["montecarlo_chunk"] and "threads=1" in blocks["montecarlo_chunk"]
    # the default workflow profile, applied too, must not override the cluster settings
    probe = subprocess.run([sys.executable, "-c", "from snakemake.cli import parse_args; _, a = parse_args(['-n', "
                            "'--profile', 'workflow/profiles/slurm']); print(a.latency_wait, a.jobs, a.cores, "
                            "a.rerun_incomplete)"], cwd=completed, env=hp.env(), text=True, capture_output=True,
                           check=True)
    assert probe.stdout.split() == ["60", "100", "None", "True"]


def test_default_profile_is_picked_up_without_naming_it(completed):
    proc = hp.check(snakemake(completed, "-n", "--configfile", TEST_CONFIG, "--forcerun", "workspace", "--",
                              stage_file("workspace", "points")), "dry run")
    assert "Using workflow specific profile profiles/default" in hp.output(proc)
    assert (hp.REPO / "profiles").resolve() == (hp.REPO / "workflow/profiles").resolve()  # one profile, linked
    profile = yaml.safe_load((hp.REPO / "workflow/profiles/default/config.yaml").read_text())
    assert profile["rerun-incomplete"] is True and profile["show-failed-logs"] is False


def test_snakemake_html_report_is_built(completed, tmp_path):
    """`snakemake --report` works on a finished run: figures, tables and the audit are in it."""
    run = copy_run(completed, tmp_path / "project")
    html = tmp_path / "report.html"
    hp.check(hp.snakemake(run, "--configfile", TEST_CONFIG, "--report", str(html)), "snakemake --report")
    text = html.read_text(errors="replace")
    assert html.stat().st_size > 100_000
    for name in ("fig03_regulation", "claims_audit.csv", "regulation.csv", "4 Monte Carlo"):
        assert name in text, name
