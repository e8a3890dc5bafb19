"""CITATION.cff stays in step with pyproject.toml (one source for the version and licence)."""

import tomllib
from pathlib import Path

import yaml

REPO = Path(__file__).resolve().parents[2]


def test_citation_matches_pyproject():
    cff = yaml.safe_load((REPO / "CITATION.cff").read_text())
    project = tomllib.loads((REPO / "pyproject.toml").read_text())["project"]
    assert cff["cff-version"] == "1.2.0"
    assert str(cff["version"]) == project["version"]
    assert cff["license"] == project["license"]
    paper = [r for r in cff["references"] if r["type"] == "article"]
    assert len(paper) == 1
    assert [a["family-names"] for a in paper[0]["authors"]] == ["Muñiz-Montero", "Sánchez-Gaspariano", "Lemus-López"]
    assert paper[0]["year"] == 2025
