"""The docs cannot name what is not there: every repository path and every ``pdnstudy.…`` name that the
README, CONTRIBUTING.md and ``docs/`` mention exists (a renamed module or a deleted file fails here)."""

import importlib
import re
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
DOCS = sorted([REPO / "README.md", REPO / "CONTRIBUTING.md", *(REPO / "docs").glob("*.md")])
# Top-level folders and files of the repository a doc may point into (what a run makes is not among them).
TRACKED_ROOTS = ("src/", "workflow/", "tests/", "docs/", "data/", "config/", "benchmarks/", "requirements/",
                 "profiles/", ".ci/", ".test/config/", "reports/")
# Written by a run, git-ignored: a doc may name them, they need not exist in a checkout.
RUN_OUTPUTS = ("reports/snakemake-report.html", "benchmarks/results/")
PLACEHOLDER = re.compile(r"[<>{}*]|\.\.\.|…")
CODE_SPAN = re.compile(r"`([^`\s]+)`")
LINK = re.compile(r"\]\(([^)#\s]+)(?:#[^)]*)?\)")
NAME = re.compile(r"(?<![/\w.-])pdnstudy(?:\.[A-Za-z_][A-Za-z0-9_]*)+(?!\.?[\w/-])")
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
        if span.startswith(TRACKED_ROOTS) and not span.startswith(RUN_OUTPUTS) and not PLACEHOLDER.search(span):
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
