"""The docs cannot name what is not there: every repository path and every ``pdnstudy.…`` name that the
README, CONTRIBUTING.md and ``docs/`` mention exists (a renamed module or a deleted file fails here)."""

import importlib
import re
from pathlib import Path

import pytest

from helpers_pipeline import EXAMPLE_STAGE_FILES

REPO = Path(__file__).resolve().parents[2]
DOCS = sorted([REPO / "README.md", REPO / "CONTRIBUTING.md", REPO / "config/README.md", *(REPO / "docs").glob("*.md")])
# Top-level folders and files of the repository a doc may point into (what a run makes is not among them).
TRACKED_ROOTS = ("src/", "workflow/", "tests/", "docs/", "data/", "config/", "benchmarks/", "requirements/",
                 "profiles/", ".ci/", ".test/config/", "reports/", "tools/")
# Written by a run, git-ignored: a doc may name them, they need not exist in a checkout.
RUN_OUTPUTS = ("reports/snakemake-report.html", "benchmarks/results/")

PLACEHOLDER = re.compile(r"[<>{}*]|\.\.\.|…")
CODE_SPAN = re.compile(r"`([^`\s]+)`")
LINK = re.compile(r"\]\(([^)#\s]+)(?:#[^)]*)?\)")
NAME = re.compile(r"(?<![/\w.-])pdnstudy(?:_workflow)?(?:\.[A-Za-z_][A-Za-z0-9_]*)+(?!\.?[\w/-])")
FILE_SUFFIXES = (".yaml", ".py", ".md", ".csv", ".json", ".smk")


def _exists(path: Path) -> bool:
    """A path, or a test id ``tests/x.py::test_name`` (the file holds that test)."""
    file, _, test = str(path).partition("::")
    if not test:
        return path.exists()
    return Path(file).is_file() and re.search(rf"^def {re.escape(test)}\(", Path(file).read_text(), re.M) is not None


def _paths(doc: Path) -> set[Path]:
    """Repository paths the doc names: code spans that start at a tracked root, and relative links."""
    text = doc.read_text()
    out = set()
    for span in CODE_SPAN.findall(text):
        span = span.rstrip(".,:;")
        if (span.startswith(TRACKED_ROOTS) and not span.startswith(RUN_OUTPUTS) and not PLACEHOLDER.search(span)
                and span not in EXAMPLE_STAGE_FILES):
            out.add(REPO / span)
    for target in LINK.findall(text):
        if "://" not in target and not target.startswith("mailto:") and not PLACEHOLDER.search(target):
            out.add((doc.parent / target).resolve())
    return out


def _resolves(name: str) -> bool:
    """``pdnstudy.a.b.c``: the longest importable module prefix, then attributes for the rest."""
    parts = name.split(".")
    for cut in range(len(parts), 0, -1):
        try:
            obj = importlib.import_module(".".join(parts[:cut]))
        except ImportError:
            continue
        for attr in parts[cut:]:
            if not hasattr(obj, attr):
                return False
            obj = getattr(obj, attr)
        return True
    return False


@pytest.mark.parametrize("doc", [d for d in DOCS if d.exists()], ids=lambda d: d.name)
def test_every_path_a_doc_names_exists(doc):
    missing = sorted(str(p.relative_to(REPO)) if p.is_relative_to(REPO) else str(p)
                     for p in _paths(doc) if not _exists(p))
    assert not missing, f"{doc.relative_to(REPO)} names paths that do not exist: {missing}"


@pytest.mark.parametrize("doc", [d for d in DOCS if d.exists()], ids=lambda d: d.name)
def test_every_library_name_a_doc_uses_exists(doc):
    names = sorted({n for n in NAME.findall(doc.read_text()) if not n.endswith(FILE_SUFFIXES)})
    missing = [n for n in names if not _resolves(n)]
    assert not missing, f"{doc.relative_to(REPO)} names library objects that do not exist: {missing}"


def test_the_checks_can_fail(tmp_path):
    """The extraction sees a missing path and a missing name (so the tests above are not vacuous)."""
    doc = tmp_path / "x.md"
    doc.write_text("See `src/pdnstudy/no_such_module.py`, [a link](no_such_file.md) and "
                   "`pdnstudy_workflow.keys.NO_SUCH_NAME`, but not `results/<stage>/<key>/`.")
    paths = _paths(doc)
    assert REPO / "src/pdnstudy/no_such_module.py" in paths and (tmp_path / "no_such_file.md") in paths
    assert not any("results" in str(p) for p in paths)
    assert not _exists(REPO / "tests/workflow/test_docs.py::test_no_such_test")
    assert _exists(REPO / "tests/workflow/test_docs.py::test_the_checks_can_fail")
    assert not _resolves("pdnstudy_workflow.keys.NO_SUCH_NAME") and _resolves("pdnstudy_workflow.registry.STAGES")
    assert NAME.findall(doc.read_text()) == ["pdnstudy_workflow.keys.NO_SUCH_NAME"]


# --- the architecture's stage table, field by field against the stage registry ----------------------------

def _expand(span: str) -> set[str]:
    """``a.{b,c}`` -> {a.b, a.c}; a plain dotted path as it is."""
    m = re.fullmatch(r"([\w.]*)\{([\w,]+)\}", span)
    return {m.group(1) + part for part in m.group(2).split(",")} if m else {span}


def _stage_table(text: str) -> dict[str, dict[str, str]]:
    """The rows of the table whose header is ``| stage | reads from the config | ...``."""
    lines = text.splitlines()
    head = next(i for i, line in enumerate(lines) if line.startswith("| stage | reads from the config"))
    cols = [c.strip() for c in lines[head].strip("|").split("|")]
    rows = {}
    for line in lines[head + 2:]:
        if not line.startswith("|"):
            break
        cells = [c.strip() for c in line.strip("|").split("|")]
        rows[cells[0]] = dict(zip(cols, cells))
    return rows


def test_the_architecture_stage_table_is_the_registry():
    """Each keyed stage of ``pdnstudy_workflow.registry.STAGES`` is a row saying exactly the config entries its
    key covers, the stages it reads and the files it writes (a changed registry must change the doc)."""
    from pdnstudy_workflow.registry import STAGES, STAT_TABLES

    rows = _stage_table((REPO / "docs/architecture.md").read_text())
    assert set(rows) == set(STAGES) | {"readings"}, sorted(set(rows) ^ set(STAGES))  # readings: not keyed
    for name, stage in STAGES.items():
        row = rows[name]
        spans = [s for s in CODE_SPAN.findall(row["reads from the config"]) if "/" not in s]  # not a file it reads
        config = set().union(*(_expand(s) for s in spans))
        assert config == set(stage.config), (name, sorted(config ^ set(stage.config)))
        reads = {s.strip() for s in row["reads from stages"].split(",")} - {"—"}
        assert reads == set(stage.inputs), (name, sorted(reads ^ set(stage.inputs)))
        written = {s for s in CODE_SPAN.findall(row[next(c for c in row if c.startswith("writes"))])
                   if "{" not in s and "<" not in s and s != "pdnstudy.dynamics.metric_bank"}  # not chunk patterns
        files = set(stage.files.values()) if name != "statistics" else {"registry.STAT_TABLES"}
        assert written == files, (name, sorted(written ^ files))
    assert len(STAT_TABLES) > 1


def test_the_stage_table_check_can_fail():
    text = ("| stage | reads from the config | reads from stages | writes |\n|---|---|---|---|\n"
            "| workspace | `workspace`, `plant.{l_m,x}` | — | `points.csv` |\n")
    row = _stage_table(text)["workspace"]
    assert set().union(*(_expand(s) for s in CODE_SPAN.findall(row["reads from the config"]))) == {
        "workspace", "plant.l_m", "plant.x"}


def test_the_readme_quotes_its_times_and_sizes_from_the_benchmarks():
    """The quick start's times and sizes are benchmarks/measured.json's (bench_study.py --record, bench_install.py
    --record), rounded as written: a new measurement that is not copied into the README fails here."""
    import json

    m = json.loads((REPO / "benchmarks/measured.json").read_text())
    i = m["install"]
    quick = (REPO / "README.md").read_text().split("### Common tasks")[0]
    text = " ".join(quick.split())
    for quoted in (f"**{round(m['full_s'] / 60)} min on {m['cores']} cores**",
                   f"default reading alone {round(m['default_s'] / 60)} min",
                   f"~{round(i['runtime_mb'], -1):.0f} MB, ~{max(1, round(i['runtime_s'] / 60))} min to install",
                   f"~{i['test_mb'] / 1024:.1f} GB"):
        assert quoted in text, f"the README's quick start does not say {quoted!r} (benchmarks/measured.json)"
    pins = [ln for ln in (REPO / "requirements/lock-runtime.txt").read_text().splitlines() if "==" in ln]
    assert f"the {len(pins)} packages the pipeline needs" in text
