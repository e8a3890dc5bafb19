"""docs/cluster.md's scale table is the one tests/slurm/scale.py writes from tests/slurm/scale_measured.csv.

No cluster needed: this checks the arithmetic and that nobody edited the generated block by hand.
"""

from __future__ import annotations

import importlib.util
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent


def _scale():
    spec = importlib.util.spec_from_file_location("pdnstudy_scale", HERE / "scale.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_doc_block_is_generated_from_the_measurements():
    scale = _scale()
    if not scale.MEASURED_CSV.is_file():
        pytest.skip("no tests/slurm/scale_measured.csv yet (run tests/slurm/scale.py against a cluster)")
    text = scale.DOC.read_text()
    block = text[text.index(scale.BEGIN):text.index(scale.END) + len(scale.END)]
    assert block == scale.extrapolation(scale.read_measured())


def test_extrapolation_is_linear_in_chunks_and_readings():
    scale = _scale()
    m = {"trials_per_setpoint": 10_000, "setpoints": 3, "chunk_size": 10_000, "bootstrap_resamples": 200,
         "sbatch_jobs": 9, "run_wall_s": 100, "load_average_1min": "1.0", "chunk_jobs": 3, "chunk_wall_s_max": 20,
         "chunk_cpu_s_mean": 18.0, "chunk_max_rss_mb": 160, "statistics_wall_s": 10, "statistics_cpu_s": 9.0,
         "statistics_max_rss_mb": 300, "montecarlo_bytes": 2e6, "statistics_bytes": 1e5}
    block = scale.extrapolation(m)
    # 3 set-points x 10 chunks x 1000 readings; 18 s per chunk; statistics 9 s x 10 (trials) x resamples ratio
    assert "30 per reading x 1000 = 30000" in block
    resamples = scale.yaml.safe_load((scale.hp.REPO / "config/config.yaml").read_text())["statistics"][
        "bootstrap_resamples"]
    core_h = 1000 * (30 * 18.0 + 9.0 * 10 * resamples / 200) / 3600
    assert f"| core-hours (chunks + statistics) |  | {core_h:.0f} |" in block
    assert f"| {(1000 * (2e6 * 10 + 1e5)) / 1e9:.0f} GB |" in block
