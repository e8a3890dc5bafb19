"""config/README.md documents config/config.yaml: every section, every key, every default as configured.

Fast (no Snakemake, no subprocess). The README has one table per top-level section with the columns
``key | unit | default | paper | meaning``; the key column starts with the dotted path in backticks
(``montecarlo.rel_sd``), the default column holds the value in backticks, written in YAML.

Leaf paths are the dotted paths down to a non-mapping value, except the mappings documented as one row
(their default printed as a YAML flow mapping): ``sensitivity.variants.<name>``, each variant a partial config
(one row per variant).
"""

import copy
import re
from pathlib import Path

import pytest
import yaml

REPO = Path(__file__).resolve().parents[2]
CONFIG = REPO / "config" / "config.yaml"
README = REPO / "config" / "README.md"

# Mappings documented as one row: a path equal to one of these, or one level below a prefix.
WHOLE: set[str] = set()
WHOLE_CHILDREN = {"sensitivity.variants"}
# Keys other tools and scripts set by name: the README marks them.
STABLE = ["seed", "simulation.sample_period_s", "metrics.settling_band", "regulation.setpoint_deg",
          "montecarlo.trials", "montecarlo.setpoints_deg", "montecarlo.rel_sd", "montecarlo.rel_bound",
          "montecarlo.mode", "montecarlo.horizon_s"]
COLUMNS = ["key", "unit", "default", "paper", "meaning"]
CELL_SPLIT = re.compile(r"(?<!\\)\|")
CODE = re.compile(r"`([^`]+)`")


def leaf_paths(cfg: dict, prefix: str = "") -> dict:
    """``{dotted path: value}`` of every documented leaf of a config mapping."""
    out = {}
    for key, value in cfg.items():
        path = f"{prefix}.{key}" if prefix else str(key)
        if isinstance(value, dict) and path not in WHOLE and prefix not in WHOLE_CHILDREN:
            out.update(leaf_paths(value, path))
        else:
            out[path] = value
    return out


def headings(text: str) -> list[str]:
    return [line for line in text.splitlines() if re.match(r"#{1,6}\s", line)]


def table_rows(text: str) -> dict:
    """``{key: row}`` over every table whose header is COLUMNS; a row maps column name -> cell text."""
    rows, header = {}, None
    for line in text.splitlines():
        line = line.strip()
        if not line.startswith("|"):
            header = None
            continue
        cells = [c.strip() for c in CELL_SPLIT.split(line.strip("|"))]
        if header is None:
            header = cells
            continue
        if header != COLUMNS or set(line) <= set("|-: "):
            continue
        assert len(cells) == len(COLUMNS), f"config/README.md: row with {len(cells)} cells: {line}"
        key = CODE.search(cells[0])
        assert key, f"config/README.md: key cell without a `key`: {line}"
        assert key.group(1) not in rows, f"config/README.md documents {key.group(1)} twice"
        rows[key.group(1)] = dict(zip(COLUMNS, cells))
    return rows


def normalise(value):
    """Compare as parsed values: numbers as floats (so `[-40, 120]` equals [-40.0, 120.0])."""
    if isinstance(value, bool) or value is None:
        return value
    if isinstance(value, (int, float)):
        return float(value)
    if isinstance(value, str):
        try:
            return float(value)   # PyYAML reads e.g. 1e-6 (no dot) as a string
        except ValueError:
            return value
    if isinstance(value, (list, tuple)):
        return [normalise(v) for v in value]
    if isinstance(value, dict):
        return {str(k): normalise(v) for k, v in value.items()}
    return value


def printed_default(cell: str):
    code = CODE.fullmatch(cell.strip())
    assert code, f"default cell is not one `value`: {cell!r}"
    return yaml.safe_load(code.group(1))


def problems(cfg: dict, text: str) -> list[str]:
    """Everything the README gets wrong about ``cfg`` (empty: it documents it)."""
    errs = []
    heads = headings(text)
    errs += [f"section {s}: no heading naming `{s}`" for s in cfg if not any(f"`{s}`" in h for h in heads)]
    rows = table_rows(text)
    leaves = leaf_paths(cfg)
    errs += [f"{p}: not documented" for p in leaves if p not in rows]
    errs += [f"{k}: documented but not in config.yaml" for k in rows if k not in leaves]
    for path, value in leaves.items():
        if path not in rows:
            continue
        try:
            shown = printed_default(rows[path]["default"])
        except (AssertionError, yaml.YAMLError) as exc:
            errs.append(f"{path}: unreadable default {rows[path]['default']!r} ({exc})")
            continue
        if normalise(shown) != normalise(value):
            errs.append(f"{path}: README default {shown!r} != config.yaml {value!r}")
    errs += [f"{k}: not marked (stable)" for k in STABLE if k in rows and "stable" not in rows[k]["key"]]
    return errs


@pytest.fixture(scope="module")
def cfg() -> dict:
    return yaml.safe_load(CONFIG.read_text())


@pytest.fixture(scope="module")
def text() -> str:
    return README.read_text()


def test_every_section_has_a_heading(cfg, text):
    heads = headings(text)
    missing = [s for s in cfg if not any(f"`{s}`" in h for h in heads)]
    assert not missing, f"config/README.md has no heading for the sections {missing}"


def test_every_key_is_documented(cfg, text):
    rows = table_rows(text)
    leaves = leaf_paths(cfg)
    assert not [p for p in leaves if p not in rows], "undocumented keys of config/config.yaml"
    assert not [k for k in rows if k not in leaves], "config/README.md documents keys config.yaml lacks"


def test_every_default_equals_the_config(cfg, text):
    errs = [e for e in problems(cfg, text) if "default" in e]
    assert not errs, "config/README.md defaults differ from config/config.yaml:\n" + "\n".join(errs)


def test_stable_keys_are_marked(cfg, text):
    rows = table_rows(text)
    assert all(k in leaf_paths(cfg) for k in STABLE)
    assert not [k for k in STABLE if "stable" not in rows[k]["key"]]


def test_all_problems_empty(cfg, text):
    assert problems(cfg, text) == []


def test_the_checks_can_fail(cfg, text):
    """An added key, an added section, a changed value and a dropped marker are each caught."""
    added = copy.deepcopy(cfg)
    added["montecarlo"]["new_knob"] = 1
    assert problems(added, text) == ["montecarlo.new_knob: not documented"]

    section = copy.deepcopy(cfg)
    section["newsection"] = {"x": 1}
    assert problems(section, text) == ["section newsection: no heading naming `newsection`",
                                       "newsection.x: not documented"]

    variant = copy.deepcopy(cfg)
    variant["sensitivity"]["variants"]["new_variant"] = {"metrics": {"settling_band": 0.1}}
    assert problems(variant, text) == ["sensitivity.variants.new_variant: not documented"]

    changed = copy.deepcopy(cfg)
    changed["montecarlo"]["rel_sd"] = 0.06
    changed["regulation"]["setpoint_deg"] = [-40.0, 121.0]
    changed["readings"]["posterior"]["credible"] = 0.8
    assert problems(changed, text) == [
        "regulation.setpoint_deg: README default [-40.0, 120.0] != config.yaml [-40.0, 121.0]",
        "montecarlo.rel_sd: README default 0.05 != config.yaml 0.06",
        "readings.posterior.credible: README default 0.9 != config.yaml 0.8"]

    removed = copy.deepcopy(cfg)
    del removed["tracking"]["reference"]
    assert problems(removed, text) == ["tracking.reference: documented but not in config.yaml"]

    unmarked = text.replace("`montecarlo.trials` **(stable)**", "`montecarlo.trials`")
    assert problems(cfg, unmarked) == ["montecarlo.trials: not marked (stable)"]

    assert normalise(yaml.safe_load("[-40, 120]")) == normalise([-40.0, 120.0])
    assert normalise(yaml.safe_load("1e-6")) == normalise(1.0e-6)
    assert normalise(yaml.safe_load("[1, 2]")) != normalise([1.0, 2.5])
