"""The two packages: the science (``pdnstudy``) imports nothing of the workflow (``pdnstudy_workflow``) nor
Snakemake; the workflow runs the science below it. Read from the import graph (``ast``: module-level and
function-level imports alike), so a lazy import inside a function counts too."""

import ast
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
SRC = REPO / "src"


def _imports(path: Path, src: Path) -> set[str]:
    """Every module a file imports, relative imports resolved against its package (every module, not only the
    project's as ``pdnstudy_workflow.deps`` keeps: this test must see Snakemake's too)."""
    parts = list(path.relative_to(src).with_suffix("").parts)
    package = parts[:-1]
    found = set()
    for node in ast.walk(ast.parse(path.read_text(), filename=str(path))):
        if isinstance(node, ast.Import):
            found |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom):
            base = package[: len(package) - node.level + 1] if node.level else []
            module = ".".join([*base, node.module] if node.module else base)
            found.add(module)
            found |= {f"{module}.{a.name}" for a in node.names}
    return found


def _edges(source: str, target: str, src: Path = SRC) -> list[tuple[str, str]]:
    """(file, module) for every import of ``target`` (or a module under it) by a file of package ``source``."""
    return sorted((f.relative_to(src).as_posix(), m) for f in (src / source).rglob("*.py") for m in _imports(f, src)
                  if m == target or m.startswith(target + "."))


def test_the_science_package_imports_nothing_of_the_workflow():
    assert _edges("pdnstudy", "pdnstudy_workflow") == []


@pytest.mark.parametrize("package", ["snakemake", "snakemake_interface_common"])
def test_the_science_package_does_not_import_snakemake(package):
    assert _edges("pdnstudy", package) == []


def test_the_workflow_package_runs_the_science_below_it():
    """The stages import the science they run (an edge the other way is the normal direction)."""
    targets = {m for _, m in _edges("pdnstudy_workflow", "pdnstudy")}
    assert {"pdnstudy.experiments.runs", "pdnstudy.stats.analysis", "pdnstudy.audit"} <= targets


def test_the_edge_check_sees_an_edge(tmp_path):
    """The check can fail: a science module with a lazy (function-level) or relative import is an edge."""
    (tmp_path / "pdnstudy" / "sub").mkdir(parents=True)  # "from .. import io" is pdnstudy.io
    (tmp_path / "pdnstudy" / "x.py").write_text("def f():\n    from pdnstudy_workflow import keys\n")
    (tmp_path / "pdnstudy" / "sub" / "y.py").write_text("from .. import io\nimport pdnstudy_workflow.layout\n")
    assert _edges("pdnstudy", "pdnstudy_workflow", tmp_path) == [
        ("pdnstudy/sub/y.py", "pdnstudy_workflow.layout"), ("pdnstudy/x.py", "pdnstudy_workflow"),
        ("pdnstudy/x.py", "pdnstudy_workflow.keys")]
    assert _edges("pdnstudy", "pdnstudy.io", tmp_path) == [("pdnstudy/sub/y.py", "pdnstudy.io")]
