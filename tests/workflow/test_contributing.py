"""CONTRIBUTING.md's worked examples, as written there: a published stage is two files (its module and its
rule file), and an axis of the reading space over an existing knob is one entry of data/readings.yaml."""

from __future__ import annotations

import re

import pandas as pd
import pytest
import yaml

from helpers_pipeline import (
    EXAMPLE_STAGE_FILES,
    REPO,
    TEST_CONFIG,
    TEST_REPORTS,
    check,
    copy_run,
    git_status,
    snakemake,
)
from helpers_pipeline import stage_file as hp_stage_file
from pdnstudy.checks import load_schema
from pdnstudy.config import load_config, load_yaml

GUIDE = (REPO / "CONTRIBUTING.md").read_text()


def _block_after(label: str) -> str:
    """The fenced code block that follows the line naming ``label`` in CONTRIBUTING.md."""
    m = re.search(rf"^`{re.escape(label)}`:\n\n```\w*\n(.*?)^```", GUIDE, re.M | re.S)
    assert m, f"CONTRIBUTING.md has no code block after `{label}`:"
    return m.group(1)


def _axis_block() -> str:
    m = re.search(r"^```yaml\n(  - id: bootstrap_count\n.*?)^```", GUIDE, re.M | re.S)
    assert m, "CONTRIBUTING.md has no worked example of an axis"
    return m.group(1)


STAGE_FILES = EXAMPLE_STAGE_FILES


def test_the_worked_stage_is_two_files_that_the_registry_reads(tmp_path):
    """The stage module's entry, read as the registry reads it (no import): a published, unaudited table."""
    from pdnstudy_workflow.registry import STAGE_DIR, load_stages

    folder = tmp_path / "stages"
    folder.mkdir()
    for p in STAGE_DIR.glob("*.py"):
        (folder / p.name).write_text(p.read_text())
    (folder / "trial_counts.py").write_text(_block_after(STAGE_FILES[0]))
    stages = load_stages(folder)
    order = list(stages)
    assert order.index("trial_counts") == order.index("statistics") + 1  # by rank: after the stage it reads
    new = stages["trial_counts"]
    assert new.inputs == ("montecarlo",) and new.rule == "trial_counts"
    assert {n: (t.file, t.audited) for n, t in new.tables.items()} == {"trial_counts": ("counts", False)}
    assert re.search(r"^rule trial_counts:", _block_after(STAGE_FILES[1]), re.M)


def test_a_stage_ranked_before_what_it_reads_is_refused(tmp_path):
    from pdnstudy_workflow.registry import load_stages

    (tmp_path / "a.py").write_text('STAGE = {"rank": 20, "config": (), "inputs": ("b",), "files": {}, "rule": "a"}\n')
    (tmp_path / "b.py").write_text('STAGE = {"rank": 30, "config": (), "inputs": (), "files": {}, "rule": "b"}\n')
    with pytest.raises(ValueError, match=r"stage a reads \['b'\], which are not stages ranked before it"):
        load_stages(tmp_path)


@pytest.mark.pipeline
def test_the_worked_stage_runs_in_a_finished_run_and_publishes_its_table(completed_run, tmp_path):
    """Its two files added to a finished `.test` run: the run makes its job and republishes the tables (and the
    page listing them), nothing upstream and no figure; its table is what the trials say."""
    root = copy_run(completed_run, tmp_path / "project")
    for path in STAGE_FILES:
        (root / path).write_text(_block_after(path))
    added = sorted(line.split()[-1] for line in git_status(root).splitlines())
    assert added == sorted(STAGE_FILES), added  # two files, nothing else touched
    proc = check(snakemake(root, "--cores", "2", "--configfile", TEST_CONFIG), "the run with the new stage")
    ran = set(re.findall(r"^(?:local)?rule (\w+):", proc.stdout + proc.stderr, re.M))
    assert ran == {"trial_counts", "tables", "report_readme", "all"}, ran  # nothing upstream, no figure
    table = pd.read_csv(root / TEST_REPORTS / "tables/trial_counts.csv")
    trials = pd.read_csv(root / hp_stage_file("montecarlo", "trials"))
    settled = trials["Ts1_s"].notna() & trials["Ts2_s"].notna()
    want = (trials.assign(s=settled).groupby(["setpoint_index", "controller"])["s"].agg(["size", "sum"])
            .reset_index())
    assert table["n"].tolist() == want["size"].tolist() and table["n_settled"].tolist() == want["sum"].tolist()
    assert 0 < table["n_settled"].sum() <= len(trials) == table["n"].sum()


def test_the_worked_axis_is_one_entry_that_the_design_runs_at_its_own_statistics(tmp_path):
    """The axis appended to data/readings.yaml: the space validates, the design runs its value one at a time and
    crosses it with the Monte Carlo factor's other axes on the grid, and that reading shares the default's
    simulations (same Monte Carlo key, another statistics key)."""
    from pdnstudy.readings import validate_readings
    from pdnstudy_workflow.readings import design_rows, load_space, reading_records

    text = (REPO / "data/readings.yaml").read_text()
    head, sep, tail = text.partition("\nchecks:")
    path = tmp_path / "readings.yaml"
    path.write_text(head.rstrip("\n") + "\n" + _axis_block() + sep + tail)
    cfg = load_config(REPO / "config/config.yaml")
    space = load_space(path, [])
    validate_readings(space, cfg, load_yaml((REPO / "workflow/schemas/readings.schema.yaml").read_text()),
                      load_schema())
    rows = design_rows(cfg, space, load_schema())
    mine = [r for r in rows if r["reading"].get("bootstrap_count") == 1 and r["role"] == "one_at_a_time"]
    crossed = [r for r in rows if r["reading"].get("bootstrap_count") == 1 and r["role"] == "grid"]
    from pdnstudy.readings.posterior import factor_grid
    from pdnstudy_workflow.readings import axis_factors

    assert axis_factors(space)["bootstrap_count"] == "montecarlo"
    mc_grid = factor_grid(space, axis_factors(space))["montecarlo"]
    assert len(mine) == 1 and len(mine) + len(crossed) == len(mc_grid) // 2     # half the factor's grid has it
    recs = reading_records(cfg, space, [rows[0], mine[0]])
    default, new = recs[rows[0]["reading_id"]], recs[mine[0]["reading_id"]]
    assert new["statistics"]["config"]["statistics"]["bootstrap_resamples"] == 10000
    assert new["montecarlo"]["key"] == default["montecarlo"]["key"]
    assert new["statistics"]["key"] != default["statistics"]["key"]
    assert yaml.safe_load(_axis_block())[0]["values"][0]["set"] == {"statistics": {"bootstrap_resamples": 2000}}
