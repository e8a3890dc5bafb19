"""requirements/lock.txt pins every dependency pyproject.toml declares, at a version it allows,
and the conda env of the rules installs from the same lock."""

import tomllib
from pathlib import Path

import yaml
from packaging.requirements import Requirement
from packaging.utils import canonicalize_name

REPO = Path(__file__).resolve().parents[2]


def _lock() -> dict[str, str]:
    pins = {}
    for line in (REPO / "requirements/lock.txt").read_text().splitlines():
        line = line.strip()
        if line and not line.startswith("#"):
            name, _, version = line.partition("==")
            assert version, f"requirements/lock.txt: {line!r} is not pinned with =="
            pins[canonicalize_name(name)] = version
    return pins


def test_lock_pins_every_declared_dependency_within_its_range():
    project = tomllib.loads((REPO / "pyproject.toml").read_text())["project"]
    extras = project["optional-dependencies"]
    declared = [*project["dependencies"], *extras["workflow"], *extras["test"]]
    pins = _lock()
    for spec in map(Requirement, declared):
        name = canonicalize_name(spec.name)
        if name == canonicalize_name(project["name"]):  # an extra of the project itself (test -> workflow)
            assert spec.extras <= set(extras), f"pyproject.toml: {spec} names an extra it does not declare"
            continue
        assert name in pins, f"{spec.name} is declared in pyproject.toml but not pinned in requirements/lock.txt"
        assert spec.specifier.contains(pins[name], prereleases=True), \
            f"{spec.name}=={pins[name]} in the lock is outside pyproject's {spec.specifier}"


def test_conda_env_installs_from_the_lock():
    env = yaml.safe_load((REPO / "workflow/envs/pdnstudy.yaml").read_text())
    pip = next(d["pip"] for d in env["dependencies"] if isinstance(d, dict) and "pip" in d)
    assert "-r ../../requirements/lock.txt" in pip
    python = next(d for d in env["dependencies"] if isinstance(d, str) and d.startswith("python"))
    assert python.startswith("python=3.11")  # the lock was made with Python 3.11


def test_the_runtime_lock_is_the_lock_without_the_test_only_packages():
    """requirements/lock-runtime.txt (tools/runtime_lock.py) pins what the pipeline needs at the lock's versions:
    every runtime dependency of pyproject.toml, none of the test extra's own packages."""
    runtime = {}
    for line in (REPO / "requirements/lock-runtime.txt").read_text().splitlines():
        if line.strip() and not line.startswith("#"):
            name, _, version = line.partition("==")
            runtime[canonicalize_name(name)] = version
    pins = _lock()
    assert runtime and all(pins.get(n) == v for n, v in runtime.items()), "a runtime pin differs from the lock's"
    project = tomllib.loads((REPO / "pyproject.toml").read_text())["project"]
    own = canonicalize_name(project["name"])
    needed = [Requirement(r) for r in (*project["dependencies"], *project["optional-dependencies"]["workflow"])]
    assert {canonicalize_name(r.name) for r in needed} - {own} <= set(runtime)
    test_only = {canonicalize_name(Requirement(r).name) for r in project["optional-dependencies"]["test"]} - \
        {canonicalize_name(r.name) for r in needed} - {own}
    assert test_only and not test_only & set(runtime), sorted(test_only & set(runtime))
