"""The fast tier's guard (tests/conftest.py) in an inner pytest session: a fast test's fixtures, module-scoped
ones included, run no pipeline; a fast test starts no subprocess; a test that requests `subprocesses` may."""

from __future__ import annotations

import re
import shutil
import subprocess
import sys

import helpers_pipeline as hp

PROBES = '''
import subprocess, sys
import pytest

@pytest.fixture(scope="module")
def runs_a_pipeline():
    subprocess.run([sys.executable, "-m", "snakemake", "--version"], capture_output=True)

@pytest.fixture(scope="module")
def runs_a_library_probe():
    subprocess.run(["true"])

def test_fast_fixture_running_snakemake(runs_a_pipeline):
    pass

def test_fast_test_starting_a_subprocess():
    subprocess.run(["true"])

def test_fast_fixture_with_a_library_probe(runs_a_library_probe):
    pass

def test_slow_test_starting_a_subprocess(subprocesses):
    subprocess.run(["true"], check=True)
'''


def test_the_fast_tier_refuses_pipelines_in_fixtures_and_subprocesses_in_tests(subprocesses, tmp_path):
    shutil.copy(hp.REPO / "tests/conftest.py", tmp_path / "conftest.py")
    (tmp_path / "test_probes.py").write_text(PROBES)
    proc = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "-p", "no:xdist",
                           "-rfE", str(tmp_path)], cwd=tmp_path, capture_output=True, text=True, timeout=300)
    out = proc.stdout + proc.stderr
    assert re.search(r"\b1 failed, 2 passed, .*1 error", out), out[-3000:]
    assert "ERROR test_probes.py::test_fast_fixture_running_snakemake" in out, out[-3000:]
    assert "FAILED test_probes.py::test_fast_test_starting_a_subprocess" in out, out[-3000:]
