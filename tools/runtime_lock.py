"""requirements/lock-runtime.txt: the pins of requirements/lock.txt that the pipeline itself needs.

Run by hand in the environment the lock describes (after regenerating requirements/lock.txt):

    python tools/runtime_lock.py            # writes requirements/lock-runtime.txt
    python tools/runtime_lock.py --check    # exit 1 if the file is not what this would write

The runtime set is the closure, over the installed distributions' own requirements (their markers evaluated
here, extras followed where a requirement names them), of pyproject.toml's ``dependencies`` and its ``workflow``
extra: what ``snakemake --cores 2`` imports. The test extra's packages (MuJoCo, Pinocchio, sympy, selenium,
pytest, ...) are left out unless the runtime needs them too. Every pin is lock.txt's.
"""

from __future__ import annotations

import argparse
import sys
import tomllib
from importlib.metadata import PackageNotFoundError, distribution
from pathlib import Path

from packaging.requirements import Requirement
from packaging.utils import canonicalize_name

REPO = Path(__file__).resolve().parents[1]
LOCK, RUNTIME = REPO / "requirements/lock.txt", REPO / "requirements/lock-runtime.txt"
HEADER = """# The pins of requirements/lock.txt that the pipeline needs to run (no test-only packages), made by
# tools/runtime_lock.py from the installed environment of the lock. The README's first command installs it:
#   pip install -r requirements/lock-runtime.txt && pip install --no-deps -e .
"""


def lock_pins(text: str) -> dict[str, str]:
    """``{canonical name: version}`` of a pip freeze file (comments skipped)."""
    pins = {}
    for line in text.splitlines():
        line = line.strip()
        if line and not line.startswith("#"):
            name, _, version = line.partition("==")
            pins[canonicalize_name(name)] = version
    return pins


def roots(pyproject: dict) -> list[Requirement]:
    project = pyproject["project"]
    own = canonicalize_name(project["name"])
    reqs = [Requirement(r) for r in (*project["dependencies"], *project["optional-dependencies"]["workflow"])]
    return [r for r in reqs if canonicalize_name(r.name) != own]


def closure(start: list[Requirement]) -> set[str]:
    """Canonical names of ``start`` and everything they require here, transitively (markers evaluated, extras
    followed)."""
    seen: set[str] = set()
    todo = [(r, frozenset(r.extras)) for r in start]
    done: set[tuple[str, frozenset]] = set()
    while todo:
        req, extras = todo.pop()
        name = canonicalize_name(req.name)
        if (name, extras) in done:
            continue
        done.add((name, extras))
        try:
            dist = distribution(req.name)
        except PackageNotFoundError:
            raise SystemExit(f"runtime_lock: {req.name} is not installed here "
                             "(run it in the lock's environment)") from None
        seen.add(name)
        for text in dist.requires or []:
            sub = Requirement(text)
            envs = [{"extra": e} for e in extras] or [{"extra": ""}]
            if sub.marker is None or any(sub.marker.evaluate(env) for env in envs):
                todo.append((sub, frozenset(sub.extras)))
    return seen


def runtime_text() -> str:
    pins = lock_pins(LOCK.read_text())
    names = closure(roots(tomllib.loads((REPO / "pyproject.toml").read_text())))
    missing = sorted(names - set(pins))
    if missing:
        raise SystemExit(f"runtime_lock: {missing} are needed at runtime but not pinned in {LOCK}")
    lines = [line for line in LOCK.read_text().splitlines()
             if line.strip() and not line.startswith("#") and canonicalize_name(line.split("==")[0]) in names]
    return HEADER + "\n".join(lines) + "\n"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0], allow_abbrev=False)
    ap.add_argument("--check", action="store_true", help="compare with the file instead of writing it")
    a = ap.parse_args()
    text = runtime_text()
    if a.check:
        if not RUNTIME.is_file() or RUNTIME.read_text() != text:
            sys.exit(f"runtime_lock: {RUNTIME} is stale; rerun python tools/runtime_lock.py")
        print(f"{RUNTIME}: up to date")
        return
    RUNTIME.write_text(text)
    print(f"wrote {RUNTIME} ({text.count(chr(10)) - HEADER.count(chr(10))} pins of {len(lock_pins(LOCK.read_text()))})")


if __name__ == "__main__":
    main()
