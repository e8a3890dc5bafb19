"""The stage registry (pdnstudy_workflow.registry) against the rules that write the files: every registered file is
the output of exactly one rule, the manifest of the entry's rule, and no rule writes an unregistered file
into a stage's folder."""

from __future__ import annotations

import re
from collections import defaultdict

import pytest

from helpers_pipeline import REPO
from pdnstudy.audit import TABLE_COLUMNS
from pdnstudy_workflow.layout import MANIFEST, chunk_path, stage_path, table_paths
from pdnstudy_workflow.registry import AUDITED, STAGES, TABLES, chunk_count

# a rule, or a family of rules made in a loop (`rule:` with `name: f"<family>_{...}"`, indented once)
_RULE = re.compile(r'^(?:(?:rule|checkpoint) (\w+):'
                   r'|    rule:\n(?:        """[^\n]*\n)?        name:\n            f"(\w+?)_\{)', re.M)
_SECTION = re.compile(r"^    (\w+):", re.M)
_PATH = re.compile(r'"(results/[^"]+)"')


def rule_outputs(text: str) -> dict[str, list[str]]:
    """``{rule: [literal output paths under results/]}`` of a Snakefile's text."""
    out = {}
    starts = [(m.start(), m.group(1) or m.group(2)) for m in _RULE.finditer(text)] + [(len(text), None)]
    for (a, name), (b, _) in zip(starts, starts[1:]):
        body = text[a:b]
        if body.startswith("    rule:"):  # a family made in a loop: its directives one level deeper
            body = re.sub(r"^    ", "", body, flags=re.M)
        sections = [(m.start(), m.group(1)) for m in _SECTION.finditer(body)] + [(len(body), None)]
        out[name] = [p for (s, sec), (e, _) in zip(sections, sections[1:]) if sec == "output"
                     for p in _PATH.findall(body[s:e])]
    return out


@pytest.fixture(scope="module")
def outputs() -> dict[str, list[str]]:
    """Every rule of the workflow's output paths (a path -> the rules declaring it)."""
    by_path = defaultdict(list)
    for smk in sorted((REPO / "workflow/rules").glob("*.smk")):
        for rule, paths in rule_outputs(smk.read_text()).items():
            for p in paths:
                by_path[p].append(rule)
    return by_path


def test_the_parser_reads_a_rule_s_outputs_and_nothing_else():
    text = '''rule a:
    input:
        x="results/in/{key}/x.csv",
    output:
        y="results/a/{key}/y.csv",
        manifest="results/a/{key}/manifest.json",
    log:
        "logs/a/{key}.log",


rule b:
    output:
        "results/b/z.csv"
'''
    assert rule_outputs(text) == {"a": ["results/a/{key}/y.csv", "results/a/{key}/manifest.json"],
                                  "b": ["results/b/z.csv"]}


@pytest.mark.parametrize("stage", list(STAGES))
def test_every_registered_file_is_the_output_of_one_rule(stage, outputs):
    entry = STAGES[stage]
    rules = [entry.rule, *([f"{entry.rule}_batch"] if entry.batch else [])]  # and its batches' family, if any
    manifest = stage_path(stage, "{key}", "manifest")
    assert outputs.get(manifest) == rules, f"{manifest}: written by {outputs.get(manifest)}"
    for name in entry.files:
        path = stage_path(stage, "{key}", name)
        assert outputs.get(path) == rules, f"{path}: written by {outputs.get(path)}, not {rules}"
    if entry.chunks:
        pattern = f"results/{stage}/{{key}}/{entry.chunks}"
        assert len(outputs.get(pattern, [])) == 1, f"{pattern}: written by {outputs.get(pattern)}"


def test_no_rule_writes_an_unregistered_file_into_a_stage_folder(outputs):
    registered = {stage_path(s, "{key}", n) for s, e in STAGES.items() for n in [*e.files, "manifest"]}
    registered |= {f"results/{s}/{{key}}/{e.chunks}" for s, e in STAGES.items() if e.chunks}
    in_stage_folders = {p for p in outputs if p.split("/")[1] in STAGES}
    assert in_stage_folders - registered == set()


def test_stages_come_after_the_stages_they_read():
    order = list(STAGES)
    for stage, entry in STAGES.items():
        assert all(order.index(i) < order.index(stage) for i in entry.inputs), stage


def test_tables_name_registered_files_and_the_audit_reads_its_columns():
    for table, (stage, name) in TABLES.items():
        assert name in STAGES[stage].files, table
    assert set(AUDITED) == set(TABLE_COLUMNS)
    keys = {s: f"{i:012x}" for i, s in enumerate(STAGES)}
    paths = table_paths(keys)
    assert paths["montecarlo_summary"] == f"results/statistics/{keys['statistics']}/summary.csv"
    assert paths["tuning_rule"] == f"results/regulation/{keys['regulation']}/tuning_rule.csv"
    assert not any(p.endswith(MANIFEST) for p in paths.values())


def test_chunk_counts_and_paths():
    mc = {"montecarlo": {"trials": 600, "chunk_size": 200}}
    assert chunk_count("montecarlo", mc) == 3
    assert chunk_count("montecarlo", {"montecarlo": {"trials": 601, "chunk_size": 200}}) == 4
    assert chunk_count("calibration_sweep", {"calibration": {"chunks": 2}}) == 2
    with pytest.raises(ValueError, match="no chunk jobs"):
        chunk_count("rbf", {})
    assert chunk_path("montecarlo", "abc", sp=1, chunk=2) == "results/montecarlo/abc/sp1/chunk2.npz"
    assert chunk_path("calibration_sweep", "abc", chunk=0) == "results/calibration_sweep/abc/chunks/0.npz"


def test_the_architecture_table_lists_each_stage_s_inputs_as_registered():
    """docs/architecture.md's stage table (written for readers) says what the registry says."""
    rows = {}
    for line in (REPO / "docs/architecture.md").read_text().splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) == 4 and cells[0] in STAGES:
            rows[cells[0]] = () if cells[2] == "—" else tuple(c.strip() for c in cells[2].split(","))
    assert rows == {s: e.inputs for s, e in STAGES.items()}


def test_every_stage_is_one_unit_with_one_name():
    """Stage ``s``: its rules are in ``workflow/rules/s.smk`` and named ``s`` or ``s_<part>``, the rule writing
    its manifest among them; each rule's job runs the module of its own name (``run_stage("<rule>"``,
    ``stage_lib("<rule>")``) or a script of its name; its results are under ``results/s/`` (its benchmarks
    under ``results/benchmarks/<rule>/``) and its log under ``logs/<rule>/``."""
    for name, stage in STAGES.items():
        text = (REPO / "workflow/rules" / f"{name}.smk").read_text()
        blocks = dict(re.findall(r"^rule (\w+):\n(.*?)(?=^rule |\Z)", text, re.M | re.S))
        assert stage.rule in blocks and all(r == name or r.startswith(name + "_") for r in blocks), (name, list(blocks))
        for rule, body in blocks.items():
            ran = set(re.findall(r'run_stage\("(\w+)"', body)) | set(re.findall(r'stage_lib\("(\w+)"\)', body))
            scripts = set(re.findall(r'"\.\./scripts/(\w+)\.py"', body))
            assert ran | scripts == {rule}, (rule, ran, scripts)
            logs = re.findall(r'^    log:\n\s+f?"([^"]+)"', body, re.M)
            assert logs and all(p.startswith(f"logs/{rule}/") for p in logs), (rule, logs)
            for path in rule_outputs(f"rule {rule}:\n{body}")[rule]:
                assert path.startswith(f"results/{name}/"), (rule, path)
            for bench in re.findall(r'^    benchmark:\n\s+"([^"]+)"', body, re.M):
                assert bench.startswith(f"results/benchmarks/{rule}/"), (rule, bench)


def test_the_one_name_check_sees_a_rule_running_another_stage(tmp_path):
    body = 'rule rbf:\n    input:\n        lib=stage_lib("fit_rbf"),\n    run:\n        run_stage("fit_rbf", input)\n'
    blocks = dict(re.findall(r"^rule (\w+):\n(.*?)(?=^rule |\Z)", body, re.M | re.S))
    assert set(re.findall(r'run_stage\("(\w+)"', blocks["rbf"])) == {"fit_rbf"} != {"rbf"}
