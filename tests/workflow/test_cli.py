"""The ``pdnstudy`` command line: help, one regulation run from a pipeline-made network, and user mistakes.

User mistakes must give a non-zero exit and one line on stderr starting ``pdnstudy: error:``, never a
traceback. The commands run in-process (``cli.main``), so an unexpected exception fails the test itself;
one test runs the installed console script. The network comes from the .test pipeline run shared with
tests/workflow/test_pipeline.py (or, when this file runs alone, from ``snakemake <the network of the .test config>``
in a temporary copy).
"""

from __future__ import annotations

import shutil
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import pytest

import helpers_pipeline as hp
from pdnstudy_workflow import cli

PREFIX = "pdnstudy: error:"


@dataclass
class Result:
    returncode: int
    stdout: str
    stderr: str


@pytest.fixture
def pdnstudy(capsys, monkeypatch):
    """Run ``pdnstudy <args>`` in-process (in ``cwd``), as the console script would: exit code and output."""
    def run(*args, cwd=None) -> Result:
        if cwd is not None:
            monkeypatch.chdir(cwd)
        try:
            rc = cli.main([str(a) for a in args])
        except SystemExit as exc:  # argparse: --help (0) and usage errors (2)
            rc = exc.code if isinstance(exc.code, int) else int(exc.code is not None)
        out = capsys.readouterr()
        return Result(rc, out.out, out.err)
    return run


@pytest.fixture
def console_script(subprocesses) -> list[str]:
    """The installed ``pdnstudy`` console script (a subprocess: the slow tier)."""
    exe = Path(sys.executable).parent / "pdnstudy"
    return [str(exe)] if exe.exists() else ([shutil.which("pdnstudy")] if shutil.which("pdnstudy")
                                            else [sys.executable, "-m", "pdnstudy_workflow.cli"])


def assert_user_error(proc: Result, *expected: str) -> None:
    assert proc.returncode != 0
    assert "Traceback" not in proc.stderr + proc.stdout, proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1, f"expected one line on stderr, got:\n{proc.stderr}"
    assert lines[0].startswith(PREFIX), lines[0]
    for text in expected:
        assert text in lines[0], f"{text!r} missing from {lines[0]!r}"


@pytest.fixture(scope="module")
def project(network_run) -> Path:
    return network_run


@pytest.mark.parametrize("args", [["--help"], ["simulate", "--help"], ["audit", "--help"]], ids=" ".join)
def test_help(pdnstudy, args):
    proc = pdnstudy(*args)
    assert proc.returncode == 0, proc.stderr
    assert "usage: pdnstudy" in proc.stdout


def test_the_console_script_runs(console_script, tmp_path):
    proc = subprocess.run([*console_script, "simulate", "--controller", "pid", "--setpoint", "-40", "120"],
                          cwd=tmp_path, env=hp.env(), text=True, capture_output=True, timeout=300)
    assert proc.returncode == 2 and proc.stderr.startswith(PREFIX) and "Traceback" not in proc.stderr


def test_simulate_prints_metrics_and_plots(pdnstudy, project, tmp_path):
    png = tmp_path / "pd.png"
    proc = pdnstudy("simulate", "--controller", "pd", "--setpoint", "-40", "120",
                    "--config", str(hp.REPO / "config/config.yaml"),
                    "--network", str(project / hp.stage_file("rbf", "network")), "--plot", str(png), cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    for metric in ("L2_deg", "ISE_deg2s", "energy_J", "Ts1_s", "Ts2_s", "tau1_final_Nm"):
        assert metric in proc.stdout, metric
    values = {line.split("=")[0].strip(): line.split("=")[1].strip() for line in proc.stdout.splitlines()
              if "=" in line and "gains" not in line}
    assert float(values["L2_deg"]) > 0
    assert abs(float(values["tau1_final_Nm"]) + 22.9) < 0.1  # at rest tau = g(q_d); g1(-40, 120) = -22.9 N m
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_simulate_pdn_uses_the_network(pdnstudy, project, tmp_path):
    proc = pdnstudy("simulate", "--controller", "pdn", "--setpoint", "-20", "100",
                    "--config", str(hp.REPO / "config/config.yaml"),
                    "--network", str(project / hp.stage_file("rbf", "network")), cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.startswith("PDN at q_d = (-20, 100) deg")


def test_unknown_controller_is_one_error_line(pdnstudy, tmp_path):
    proc = pdnstudy("simulate", "--controller", "pid", "--setpoint", "-40", "120", cwd=tmp_path)
    assert_user_error(proc, "pid")


def test_unknown_controller_is_refused_without_traceback(pdnstudy, tmp_path):
    proc = pdnstudy("simulate", "--controller", "pid", "--setpoint", "-40", "120", cwd=tmp_path)
    assert proc.returncode != 0 and "Traceback" not in proc.stderr
    assert "invalid choice: 'pid'" in proc.stderr


def test_setpoint_out_of_range(pdnstudy, tmp_path):
    proc = pdnstudy("simulate", "--controller", "pd", "--setpoint", "-120", "120",
                    "--config", str(hp.REPO / "config/config.yaml"), "--network", str(tmp_path / "none.json"),
                    cwd=tmp_path)
    assert_user_error(proc, "set-point", "-120", "outside the studied joint range")


def test_missing_network_file(pdnstudy, tmp_path):
    proc = pdnstudy("simulate", "--controller", "pdn", "--setpoint", "-40", "120",
                    "--config", str(hp.REPO / "config/config.yaml"), "--network", str(tmp_path / "missing.json"),
                    cwd=tmp_path)
    assert_user_error(proc, "network", "missing.json")


def test_missing_config_file(pdnstudy, tmp_path):
    proc = pdnstudy("simulate", "--controller", "pd", "--setpoint", "-40", "120",
                    "--config", str(tmp_path / "nope.yaml"), cwd=tmp_path)
    assert_user_error(proc, "config", "nope.yaml")


def test_invalid_config_file(pdnstudy, tmp_path):
    bad = hp.load_test_config()
    bad["montecarlo"]["trials"] = "many"
    path = hp.write_yaml(tmp_path / "bad.yaml", bad)
    proc = pdnstudy("simulate", "--controller", "pd", "--setpoint", "-40", "120", "--config", str(path),
                    cwd=tmp_path)
    assert_user_error(proc, "montecarlo.trials", "many")


def test_audit_without_results(pdnstudy, tmp_path):
    proc = pdnstudy("audit", "--root", str(tmp_path), "--config", str(hp.REPO / "config/config.yaml"), cwd=tmp_path)
    assert_user_error(proc, "no results to audit", "table(s) missing, e.g. ", "/results/")
    proc = pdnstudy("audit", "--root", str(tmp_path), cwd=tmp_path)  # no config in that folder
    assert_user_error(proc, "config file not found")


def test_audit_of_a_completed_run(pdnstudy, completed_run):
    root = completed_run
    proc = pdnstudy("audit", "--root", str(root), "--configfile", str(root / hp.TEST_CONFIG), cwd=root)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.splitlines()[-1].startswith("counts: ")


def test_simulate_finds_the_network_of_its_config(pdnstudy, project):
    """Without --network the CLI looks where the pipeline writes the network for this config (its key)."""
    proc = pdnstudy("simulate", "--controller", "pdn", "--setpoint", "-40", "120", "--config", "config/config.yaml",
                    "--configfile", hp.TEST_CONFIG, cwd=project)
    assert proc.returncode == 0, proc.stderr
    proc = pdnstudy("simulate", "--controller", "pdn", "--setpoint", "-40", "120", "--config", "config/config.yaml",
                    cwd=project)  # the default config's network was never made in this copy
    assert_user_error(proc, "gain network not found", "results/rbf/")


def test_audit_of_a_variant_uses_the_shared_outputs(pdnstudy, completed_run):
    root = completed_run
    proc = pdnstudy("audit", "--root", str(root), "--configfile", str(root / hp.TEST_CONFIG), "--variant", "bca",
                    cwd=root)
    assert proc.returncode == 0, proc.stderr
    unknown = pdnstudy("audit", "--root", str(root), "--configfile", str(root / hp.TEST_CONFIG), "--variant", "nosuch",
                       cwd=root)
    assert_user_error(unknown, "nosuch")


def test_the_schema_is_package_data():
    """The CLI validates with the schema shipped inside the package (a non-editable install has no workflow/)."""
    from importlib.resources import files

    import yaml

    shipped = files("pdnstudy").joinpath("config.schema.yaml")
    assert shipped.is_file()
    in_repo = hp.REPO / "workflow/schemas/config.schema.yaml"
    assert yaml.safe_load(shipped.read_text()) == yaml.safe_load(in_repo.read_text())


def _fresh_clone(tmp_path: Path) -> Path:
    """A folder as a fresh clone has it for the audit: the config, the claims and the committed claims audit, no
    results."""
    for rel in ("config/config.yaml", "data/claims.yaml", "data/margins.yaml", cli.COMMITTED_AUDIT):
        (tmp_path / rel).parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(hp.REPO / rel, tmp_path / rel)
    return tmp_path


def test_audit_of_one_claim_in_a_fresh_clone_reads_the_committed_audit(pdnstudy, tmp_path):
    """`--claim ID` prints that claim's row (its note, unit and cause) from the committed claims audit when the
    folder has no results; `--claim` is never read as `--claims` (no abbreviations)."""
    import pandas as pd

    root = _fresh_clone(tmp_path)
    row = pd.read_csv(root / cli.COMMITTED_AUDIT).set_index("claim_id").loc["reg_L2_PD_pct"]
    proc = pdnstudy("audit", "--claim", "reg_L2_PD_pct", cwd=root)
    assert proc.returncode == 0, proc.stderr
    assert "committed reports/claims_audit.csv" in proc.stdout.splitlines()[0]
    assert f"unit: {row['unit']}" in proc.stdout and f"verdict: {row['verdict']}" in proc.stdout
    assert f"note: {row['note']}" in proc.stdout and f"cause: {row['cause']}" in proc.stdout
    assert_user_error(pdnstudy("audit", "--claim", "reg_L2_PD", cwd=root), "unknown claim 'reg_L2_PD'",
                      "reg_L2_PD_pct")
    assert_user_error(pdnstudy("audit", "--clai", "reg_L2_PD_pct", cwd=root), "unrecognized arguments")


def test_audit_filters_by_family_and_verdict(pdnstudy, tmp_path):
    import pandas as pd

    root = _fresh_clone(tmp_path)
    audit = pd.read_csv(root / cli.COMMITTED_AUDIT)
    proc = pdnstudy("audit", "--verdict", "not reproduced", cwd=root)
    assert proc.returncode == 0, proc.stderr
    expected = audit[(audit["verdict"] == "not reproduced") | (audit["family_verdict"] == "not reproduced")]
    shown = [line.split()[0] for line in proc.stdout.splitlines()[2:-1]]
    assert shown == list(expected["claim_id"]) and proc.stdout.splitlines()[-1] == \
        f"{len(expected)} of {len(audit)} claims shown"
    family = audit["family"].iloc[0]
    proc = pdnstudy("audit", "--family", family, cwd=root)
    assert [line.split()[0] for line in proc.stdout.splitlines()[2:-1]] == \
        list(audit.loc[audit["family"] == family, "claim_id"])
    assert_user_error(pdnstudy("audit", "--verdict", "fine", cwd=root), "unknown verdict 'fine'", "reproduced")


@pytest.mark.parametrize("name", ["PD", "Tanh", "PDN", "pdn"])
def test_controller_names_are_case_insensitive(name):
    assert cli.build_parser().parse_args(["simulate", "--controller", name, "--setpoint", "0", "0"]).controller == \
        name.lower()
