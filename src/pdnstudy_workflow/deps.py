"""The library files a workflow script uses, from its import graph (transitively).

Each rule lists ``script_deps(<its script>)`` as inputs, so editing any module a
stage imports, directly or through other modules, reruns that stage and only the
stages that import it. Imports are read with ``ast`` (module level and inside
functions alike); nothing is executed.
"""

from __future__ import annotations

import ast
from functools import cache
from pathlib import Path

PACKAGES = ("pdnstudy", "pdnstudy_workflow")  # the science and the workflow package


def _module_file(src: Path, module: str) -> Path | None:
    """The file of a module ``pdnstudy.x.y`` under ``src`` (a module or a package's ``__init__``), or None."""
    parts = module.split(".")
    base = src.joinpath(*parts)
    for cand in (base.with_suffix(".py"), base / "__init__.py"):
        if cand.is_file():
            return cand
    return None


def _package_of(src: Path, path: Path) -> str:
    """The package a file's relative imports start from (its folder under ``src``, dotted)."""
    return ".".join(path.relative_to(src).parts[:-1])


def _imported_modules(src: Path, path: Path) -> frozenset[str]:
    """The project's modules (both packages) one file imports (``import``, ``from ... import``, relative imports).

    Parsed once per version of the file (its size and modification time): the workflow asks for the
    import graph of every script, and the scripts share most of the library."""
    st = path.stat()
    return _parsed_imports(str(src), str(path), st.st_mtime_ns, st.st_size)


@cache
def _parsed_imports(src_dir: str, file: str, _mtime_ns: int, _size: int) -> frozenset[str]:
    src, path = Path(src_dir), Path(file)
    tree = ast.parse(path.read_text(), filename=str(path))
    pkg = _package_of(src, path) if path.is_relative_to(src) else ""
    found: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = pkg.split(".")[: len(pkg.split(".")) - node.level + 1] if pkg else []
                mod = ".".join([*base, node.module] if node.module else base)
            else:
                mod = node.module or ""
            found.add(mod)
            found.update(f"{mod}.{a.name}" for a in node.names)  # `from pkg import submodule`
    return frozenset(m for m in found if any(m == p or m.startswith(p + ".") for p in PACKAGES))


@cache
def module_deps(src: str, start: str) -> tuple[str, ...]:
    """Every library file reachable from the file ``start`` through imports, sorted (paths as strings)."""
    srcp = Path(src)
    seen: set[Path] = set()
    todo = [Path(start)]
    while todo:
        f = todo.pop()
        for mod in _imported_modules(srcp, f):
            parts = mod.split(".")
            # importing pdnstudy.a.b runs pdnstudy/__init__.py and pdnstudy/a/__init__.py too
            for i in range(1, len(parts) + 1):
                target = _module_file(srcp, ".".join(parts[:i]))
                if target is not None and target not in seen:
                    seen.add(target)
                    todo.append(target)
    return tuple(sorted(str(p) for p in seen))


def script_deps(script, src="src", root=".") -> list[str]:
    """Library files (relative to ``root``) that the workflow script ``script`` imports, transitively."""
    root = Path(root)
    files = module_deps(str(root / src), str(root / script))
    return [str(Path(f).relative_to(root)) for f in files]
