"""pdnstudy_workflow.measured: the run's opening line finds this machine's measured time for its config only, and
never fails on a damaged benchmarks/measured.json."""

import json

import pytest

from helpers_pipeline import REPO
from pdnstudy.config import load_config
from pdnstudy_workflow.measured import measured_seconds, study_hash


def test_the_default_only_config_finds_the_default_s_time_and_another_config_none(tmp_path):
    full = load_config(REPO / "config/config.yaml")
    alone = load_config(REPO / "config/config.yaml", REPO / "config/default_only.yaml")
    assert study_hash(full) == study_hash(alone)  # where the reports go and readings.run change no measured job
    path = tmp_path / "measured.json"
    path.write_text(json.dumps({"full_s": 456.0, "default_s": 115.0, "cores": 2, "date": "2026-12-25",
                                "study_hash": study_hash(full)}))
    assert measured_seconds(path, full, True)[0] == 456.0
    assert measured_seconds(path, alone, False)[0] == 115.0
    other = load_config(REPO / "config/config.yaml", REPO / ".test/config/config.yaml")
    assert measured_seconds(path, other, True) is None


@pytest.mark.parametrize("text", ["", "[1, 2]", "{broken", '{"full_s": "fast", "study_hash": "x"}',
                                  '{"full_s": 10, "cores": 2, "date": "d"}'])
def test_a_damaged_measurement_is_no_measurement(tmp_path, text):
    path = tmp_path / "measured.json"
    path.write_text(text)
    assert measured_seconds(path, load_config(REPO / "config/config.yaml"), True) is None
    assert measured_seconds(tmp_path / "missing.json", {}, True) is None
