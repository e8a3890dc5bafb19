"""Operational tests of the workflow on the tiny .test config, in temporary copies of the project.

One local run from nothing (``completed``) and one run from nothing through the cluster-generic
executor (``cluster``) are made once and shared; tests that change a run work on a copy of it.
"""

from __future__ import annotations

import re

import pandas as pd
import pytest
import yaml

import helpers_pipeline as hp
from helpers_pipeline import TEST_CONFIG, copy_run, digests, dry_run, mtimes, snakemake, write_yaml
from pdnstudy.figures import FIGURE_NAMES

pytestmark = pytest.mark.pipeline

REPORT_CSVS = ("reports/tables/*.csv", "reports/claims_audit.csv")
UPSTREAM = {"workspace", "calibrate_chunk", "gather_calibration", "fit_rbf", "regulation", "disturbance", "tracking",
            "montecarlo_chunk", "montecarlo_gather"}


@pytest.fixture(scope="session")
def completed(tmp_path_factory):
    return hp.completed_run(tmp_path_factory)


@pytest.fixture(scope="session")
def cluster(tmp_path_factory):
    return hp.cluster_run(tmp_path_factory)


def _append_comment(path):
    with open(path, "a") as fh:
        fh.write("\n# edited by tests/test_pipeline.py\n")


# --- end to end ---------------------------------------------------------------------------------

def test_end_to_end_produces_every_report(completed):
    print(f"\n.test pipeline wall time: {hp.TIMINGS.get('local .test run', float('nan')):.1f} s")
    readme = completed / "reports/README.md"
    assert readme.is_file() and readme.stat().st_size > 1000
    audit = pd.read_csv(completed / "reports/claims_audit.csv")
    assert list(audit.columns) == hp.AUDIT_COLUMNS
    assert len(audit) > 0 and audit["claim_id"].is_unique
    assert set(audit["verdict"]) <= hp.VERDICTS
    # every table the tables rule declares, and every figure of the registry (pdnstudy.figures)
    declared = [f for f, rule in hp.summary_outputs(completed, "--configfile", TEST_CONFIG) if rule == "tables"]
    csvs = [f for f in declared if f.startswith("reports/tables/") and f.endswith(".csv")]
    assert len(csvs) >= 10
    for f in declared:
        assert (completed / f).is_file() and (completed / f).stat().st_size > 0, f
    for fig in FIGURE_NAMES:
        png = completed / f"reports/figures/{fig}.png"
        assert png.is_file(), png
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 5000, png


def test_contract_columns_of_the_main_tables(completed):
    regulation = pd.read_csv(completed / "reports/tables/regulation.csv")
    assert list(regulation.columns) == [
        "controller", "kp1", "kp2", "kv1", "kv2", "L2_deg", "L2_pct_of_PDN", "ISE_deg2s", "energy_J",
        "tau1_peak_Nm", "tau2_peak_Nm", "tau1_final_Nm", "tau2_final_Nm", "Ts1_s", "Ts2_s", "overshoot1_pct",
        "overshoot2_pct", "qdot1_max_dps", "qdot2_max_dps"]
    assert sorted(regulation["controller"]) == ["PD", "PDN", "Tanh"]
    summary = pd.read_csv(completed / "reports/tables/montecarlo_summary.csv")
    assert list(summary.columns) == ["scenario", "metric", "controller", "n", "median", "ci_low", "ci_high",
                                     "lilliefors_p", "kw_H", "kw_p", "n_censored"]
    assert {"sp1", "single", "pooled"} <= set(summary["scenario"])
    tracking = pd.read_csv(completed / "reports/tables/tracking.csv")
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
    assert (cluster / "reports/claims_audit.csv").is_file()
    state = cluster / ".snakemake/cluster-generic-local"
    exits = sorted(state.glob("*.exit"))
    assert len(exits) >= 10, "the jobs did not go through submit.sh"  # ~14 job scripts (MC etc. grouped)
    assert all(p.read_text().strip() == "0" for p in exits)
    first, second = digests(completed, REPORT_CSVS), digests(cluster, REPORT_CSVS)
    assert first == second


def test_chunk_size_does_not_change_the_results(completed, tmp_path):
    run = copy_run(completed, tmp_path / "project")
    override = write_yaml(tmp_path / "chunks.yaml", {"montecarlo": {"chunk_size": 2}})
    targets = ["results/default/montecarlo/trials.csv", "results/default/stats/summary.csv"]
    hp.check(snakemake(run, "--cores", "2", "--configfile", TEST_CONFIG, str(override), "--", *targets),
             "rerun with chunk_size 2")
    assert (run / "results/default/montecarlo/sp0/chunk2.npz").is_file()  # 6 trials in 3 chunks now
    patterns = ["results/default/montecarlo/trials.csv", "results/default/stats/*.csv"]
    before, after = digests(completed, patterns), digests(run, patterns)
    assert len(before) >= 8 and before.keys() == after.keys()
    assert [k for k in before if before[k] != after[k]] == []


# --- incremental reruns -------------------------------------------------------------------------

def test_complete_run_has_nothing_to_do(completed):
    plan = dry_run(completed, "--configfile", TEST_CONFIG)
    assert "Nothing to be done" in plan.text and not plan.rules


def test_config_change_reruns_only_the_affected_stages(completed, tmp_path):
    override = write_yaml(tmp_path / "boot.yaml", {"statistics": {"bootstrap_resamples": 300}})
    plan = dry_run(completed, "--configfile", TEST_CONFIG, str(override))
    assert {"statistics", "audit", "sensitivity", "tables", "report_readme"} <= plan.rules
    assert plan.rules.isdisjoint(UPSTREAM), plan.jobs
    assert any("Params have changed" in r for r in plan.reasons["statistics"])


def test_more_trials_rerun_the_monte_carlo_but_not_the_calibration(completed, tmp_path):
    override = write_yaml(tmp_path / "trials.yaml", {"montecarlo": {"trials": 8}})
    plan = dry_run(completed, "--configfile", TEST_CONFIG, str(override))
    assert {"montecarlo_chunk", "montecarlo_gather", "statistics", "tables"} <= plan.rules
    assert plan.rules.isdisjoint({"workspace", "calibrate_chunk", "fit_rbf", "regulation"}), plan.jobs


def test_statistics_change_does_not_redraw_figures(completed, tmp_path):
    override = write_yaml(tmp_path / "boot.yaml", {"statistics": {"bootstrap_resamples": 300}})
    assert "figure" not in dry_run(completed, "--configfile", TEST_CONFIG, str(override)).rules


def test_touching_a_library_file_without_change_reruns_nothing(completed, tmp_path):
    """Snakemake 9 compares checksums of inputs that are only newer: a bare touch is not a change."""
    run = copy_run(completed, tmp_path / "project")
    (run / "src/pdnstudy/analysis.py").touch()
    assert not dry_run(run, "--configfile", TEST_CONFIG).rules


def test_editing_analysis_reruns_statistics_not_calibration(completed, tmp_path):
    run = copy_run(completed, tmp_path / "project")
    _append_comment(run / "src/pdnstudy/analysis.py")
    plan = dry_run(run, "--configfile", TEST_CONFIG)
    assert plan.jobs.get("statistics") == 3  # the default and every variant of .test
    assert {"audit", "tables", "report_readme"} <= plan.rules
    assert plan.rules.isdisjoint(UPSTREAM), plan.jobs
    assert all("src/pdnstudy/analysis.py" in r for r in plan.reasons["statistics"])


def test_editing_calibration_reruns_calibrate_chunk(completed, tmp_path):
    run = copy_run(completed, tmp_path / "project")
    _append_comment(run / "src/pdnstudy/calibration.py")
    plan = dry_run(run, "--configfile", TEST_CONFIG)
    assert plan.jobs.get("calibrate_chunk") == 2
    assert {"gather_calibration", "fit_rbf", "montecarlo_chunk", "statistics", "tables"} <= plan.rules
    assert "workspace" not in plan.rules
    assert all("src/pdnstudy/calibration.py" in r for r in plan.reasons["calibrate_chunk"])


# --- failures -----------------------------------------------------------------------------------

def test_failing_job_leaves_no_partial_output_and_the_rerun_resumes(completed, tmp_path):
    run = copy_run(completed, tmp_path / "project")
    kept = ["results/calibration/**/*.csv", "results/rbf/*", "results/default/regulation/*", "results/*/montecarlo/**/*"]
    before = mtimes(run, kept)
    # a 10^6 N m pulse makes the RK4 integration blow up: the simulator raises SimulationDiverged
    diverge = write_yaml(tmp_path / "diverge.yaml", {"disturbance": {"torque_Nm": 1.0e6}})
    target = "results/disturbance/disturbance.csv"
    proc = snakemake(run, "--cores", "2", "--configfile", TEST_CONFIG, str(diverge), "--", target)
    assert proc.returncode != 0
    assert "SimulationDiverged" in hp.output(proc)
    assert not (run / target).exists() and not (run / "results/disturbance/timeseries.npz").exists()
    assert hp.stray_temp_files(run) == []
    incomplete = run / ".snakemake/incomplete"
    assert not incomplete.exists() or not any(incomplete.iterdir())  # nothing marked half-done
    # back to the good config: only the failed stage runs again, nothing upstream is recomputed
    proc = hp.check(snakemake(run, "--cores", "2", "--configfile", TEST_CONFIG, "--", target), "resumed run")
    assert hp.parse_plan(hp.output(proc)).rules == {"disturbance"}
    assert mtimes(run, kept) == before
    assert (run / target).read_bytes() == (completed / target).read_bytes()
    assert hp.stray_temp_files(run) == []


# --- execution profiles -------------------------------------------------------------------------

def test_slurm_profile_declares_generic_resources(completed):
    proc = hp.check(snakemake(completed, "-n", "--profile", "workflow/profiles/slurm", "--configfile", TEST_CONFIG,
                              "--forcerun", "statistics", "montecarlo_chunk", "--", "results/default/stats/summary.csv"),
                    "dry run with the slurm profile")
    out = hp.output(proc)
    assert "Using profile workflow/profiles/slurm" in out
    blocks = {m.group(1): m.group(2) for m in re.finditer(r"^rule (\w+):\n(.*?)(?:\n\n|\Z)", out, flags=re.S | re.M)}
    assert "mem_mb=16000" in blocks["statistics"] and "runtime=120" in blocks["statistics"]
    assert "mem_mb=2000" in blocks["montecarlo_chunk"] and "threads=1" in blocks["montecarlo_chunk"]


def test_default_profile_sets_two_cores(completed):
    proc = hp.check(snakemake(completed, "-n", "--workflow-profile", "workflow/profiles/default", "--configfile",
                              TEST_CONFIG, "--forcerun", "workspace", "--", "results/workspace/points.csv"),
                    "dry run with the default profile")
    assert "Using workflow specific profile workflow/profiles/default" in hp.output(proc)
    profile = yaml.safe_load((hp.REPO / "workflow/profiles/default/config.yaml").read_text())
    assert profile["cores"] == 2 and profile["rerun-incomplete"] is True


def test_snakemake_html_report_is_built(completed, tmp_path):
    """`snakemake --report` works on a finished run: figures, tables and the audit are in it."""
    run = copy_run(completed, tmp_path / "project")
    html = tmp_path / "report.html"
    hp.check(hp.snakemake(run, "--configfile", TEST_CONFIG, "--report", str(html)), "snakemake --report")
    text = html.read_text(errors="replace")
    assert html.stat().st_size > 100_000
    for name in ("fig03_regulation", "claims_audit.csv", "regulation.csv", "4 Monte Carlo"):
        assert name in text, name
