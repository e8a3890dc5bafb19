"""What the README's two environments cost to make here: install time and size on disk.

Run on demand (not collected by pytest), from the repository root:

    python benchmarks/bench_install.py            # both environments, in temporary folders
    python benchmarks/bench_install.py --record   # and add the numbers to benchmarks/measured.json

The reproduction's environment: a fresh venv, ``pip install -r requirements/lock-runtime.txt`` and
``pip install --no-deps -e .`` (the README's first command before ``snakemake``); the tests' environment: a fresh venv,
``pip install -e ".[test]"`` (the newest versions the ranges allow; the second command before ``pytest``). Each is
timed (wall, pip's downloads included: the registry this machine reaches) and measured on disk (``du``).

The last line printed is machine-readable: ``RESULT runtime_s=<float> runtime_mb=<int> test_s=<float> test_mb=<int>``
"""

from __future__ import annotations

import argparse
import json
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
MEASURED = REPO / "benchmarks/measured.json"


def du_mb(path: Path) -> int:
    return sum(f.stat().st_size for f in path.rglob("*") if f.is_file() and not f.is_symlink()) // 2**20


def make_env(root: Path, *installs: list[str]) -> tuple[float, int]:
    """(seconds, MB) of a fresh venv at ``root`` with each ``pip install`` argument list run in it."""
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-m", "venv", str(root)], check=True)
    pip = [str(root / "bin/python"), "-m", "pip", "install", "-q"]
    for args in installs:
        proc = subprocess.run([*pip, *args], cwd=REPO, capture_output=True, text=True)
        if proc.returncode:
            sys.exit(f"bench_install: pip install {' '.join(args)} failed:\n{proc.stderr[-2000:]}")
    return time.perf_counter() - t0, du_mb(root)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0], allow_abbrev=False)
    ap.add_argument("--record", action="store_true", help="add the numbers to benchmarks/measured.json")
    a = ap.parse_args()
    tmp = Path(tempfile.mkdtemp(prefix="bench_install_"))
    try:
        runtime = make_env(tmp / "repro", ["-r", "requirements/lock-runtime.txt"], ["--no-deps", "-e", "."])
        test = make_env(tmp / "test", ["-e", ".[test]"])
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    result = {"runtime_s": round(runtime[0], 1), "runtime_mb": runtime[1], "test_s": round(test[0], 1),
              "test_mb": test[1]}
    print(f"reproduction environment: {runtime[0]:.0f} s, {runtime[1]} MB; tests' environment: {test[0]:.0f} s, "
          f"{test[1]} MB")
    print("RESULT " + " ".join(f"{k}={v}" for k, v in result.items()))
    if a.record:
        data = json.loads(MEASURED.read_text()) if MEASURED.is_file() else {}
        MEASURED.write_text(json.dumps({**data, "install": result}, indent=1) + "\n")
        print(f"recorded in {MEASURED}")


if __name__ == "__main__":
    main()
