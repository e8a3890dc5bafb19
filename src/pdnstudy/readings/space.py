"""The axis file and its readings: validation, a reading as a partial and a full config, its stable id."""

from __future__ import annotations

import hashlib
import json
from collections.abc import Mapping, Sequence

import numpy as np

from pdnstudy.audit import KIND_VERDICTS
from pdnstudy.checks import check_config, schema_errors
from pdnstudy.config import ConfigError, deep_merge

DEFAULT_READING_ID = "default"
#: The verdicts a result claim can get (``audit.KIND_VERDICTS``), then ``not checkable``.
RESULT_VERDICTS = (*KIND_VERDICTS["result"], "not checkable")
#: Order of result verdicts, best first, for "the best verdict any reading gives".
VERDICT_RANK = {"reproduced": 3, "partly": 2, "not reproduced": 1, "not checkable": 0}
ROBUST, DEPENDS = "robust", "depends on reading"


class ReadingsError(ValueError):
    """The reading space or a reading is invalid; the message says which and why."""


# ------------------------------------------------------------------ the axis file
def leaf_paths(d: Mapping, prefix: tuple = ()) -> dict[tuple, object]:
    """``{key path: value}`` of a nested mapping; lists and scalars are leaves."""
    out = {}
    for k, v in d.items():
        if isinstance(v, Mapping) and v:
            out.update(leaf_paths(v, prefix + (k,)))
        else:
            out[prefix + (k,)] = v
    return out


def _get(cfg: Mapping, path: tuple):
    for k in path:
        if not isinstance(cfg, Mapping) or k not in cfg:
            raise KeyError(".".join(map(str, path)))
        cfg = cfg[k]
    return cfg


def validate_readings(space: dict, cfg: dict, schema: dict, config_schema: dict | None = None) -> None:
    """Raise one :class:`ReadingsError` listing every problem of the reading space ``space``.

    Checks the JSON schema (``workflow/schemas/readings.schema.yaml``), then: unique axis,
    value and check ids; every key a value sets exists in ``cfg``; no key set by two axes
    (so readings never conflict); the first value of each axis leaves ``cfg`` unchanged (it is
    the default); and, with ``config_schema``, every value's config passes ``check_config``.
    """
    errs = schema_errors(space, schema)
    if errs:
        raise ReadingsError("invalid reading space:\n  - " + "\n  - ".join(errs))
    ids = [a["id"] for a in space["axes"]]
    errs += [f"axis id {i!r} is used more than once" for i in sorted({i for i in ids if ids.count(i) > 1})]
    cids = [c["id"] for c in space["checks"]]
    errs += [f"check id {i!r} is used more than once" for i in sorted({i for i in cids if cids.count(i) > 1})]
    values = {a["id"]: [v["id"] for v in a["values"]] for a in space["axes"]}
    for c in space["checks"]:
        pin = c.get("implies")
        if pin and pin["value"] not in values.get(pin["axis"], ()):
            errs.append(f"check {c['id']}: implies {pin['axis']}: {pin['value']}, which is not a value of an axis")
    owner: dict[tuple, str] = {}
    for axis in space["axes"]:
        vids = [v["id"] for v in axis["values"]]
        errs += [f"axis {axis['id']}: value id {i!r} is used more than once"
                 for i in sorted({i for i in vids if vids.count(i) > 1})]
        paths = set()
        for v in axis["values"]:
            for path in leaf_paths(v["set"]):
                paths.add(path)
                try:
                    _get(cfg, path)
                except KeyError:
                    errs.append(f"axis {axis['id']}, value {v['id']}: sets {'.'.join(map(str, path))}, "
                                "which is not a config key")
        for path in sorted(paths, key=str):
            if path in owner and owner[path] != axis["id"]:
                errs.append(f"axes {owner[path]} and {axis['id']} both set {'.'.join(map(str, path))}")
            owner.setdefault(path, axis["id"])
        for v in axis["values"]:
            bad = [m for m in v.get("moot", ()) if m not in ids or m == axis["id"]]
            if bad:
                errs.append(f"axis {axis['id']}, value {v['id']}: moot axes {bad} must be other axes of the file")
        first = axis["values"][0]
        if first.get("moot"):
            errs.append(f"axis {axis['id']}: the default value {first['id']!r} cannot make other axes moot")
        if not errs and deep_merge(cfg, first["set"]) != cfg:
            changed = [".".join(map(str, p)) for p, val in leaf_paths(first["set"]).items() if _get(cfg, p) != val]
            errs.append(f"axis {axis['id']}: the first value {first['id']!r} must be the default config, "
                        f"but it changes {changed}")
    if not errs and config_schema is not None:
        for axis in space["axes"]:
            for v in axis["values"][1:]:
                try:
                    check_config(deep_merge(cfg, v["set"]), config_schema)
                except ConfigError as exc:
                    errs.append(f"axis {axis['id']}, value {v['id']}: {exc}")
    if errs:
        raise ReadingsError("invalid reading space:\n  - " + "\n  - ".join(errs))


# ------------------------------------------------------------------ readings
def axis_ids(space: dict) -> list[str]:
    return [a["id"] for a in space["axes"]]


def full_reading(space: dict, reading: Mapping[str, int]) -> dict[str, int]:
    """The reading with every axis present (missing axes at their default, index 0); checks indices."""
    axes = {a["id"]: a for a in space["axes"]}
    unknown = sorted(set(reading) - set(axes))
    if unknown:
        raise ReadingsError(f"unknown axis id(s) {unknown}; known: {sorted(axes)}")
    out = {}
    for aid, axis in axes.items():
        i = reading.get(aid, 0)
        if not isinstance(i, (int, np.integer)) or not 0 <= i < len(axis["values"]):
            raise ReadingsError(f"axis {aid}: value index {i!r} is not in 0..{len(axis['values']) - 1}")
        out[aid] = int(i)
    return out


def canonical_reading(space: dict, reading: Mapping[str, int]) -> dict[str, int]:
    """The full reading with every axis made moot by a chosen value set back to its default.

    A value may declare ``moot: [axis ids]``, axes that have no effect under it (e.g. a uniform
    perturbation has no sd), so readings differing only there are one reading: they get one id,
    one config, and the design holds them once.
    """
    full = full_reading(space, reading)
    moot = {m for a in space["axes"] for m in a["values"][full[a["id"]]].get("moot", ())}
    return {aid: (0 if aid in moot else i) for aid, i in full.items()}


def reading_overrides(space: dict, reading: Mapping[str, int]) -> dict:
    """The partial config of a (canonical) reading: the deep merge of its values' ``set``.

    Two values that set the same key to different values are refused (``ReadingsError``);
    the same key to the same value is allowed.
    """
    merged: dict = {}
    seen: dict[tuple, tuple[str, object]] = {}
    canon = canonical_reading(space, reading)
    for axis in space["axes"]:
        value = axis["values"][canon[axis["id"]]]
        for path, val in leaf_paths(value["set"]).items():
            if path in seen and seen[path][1] != val:
                raise ReadingsError(f"conflicting overrides of {'.'.join(map(str, path))}: "
                                    f"{seen[path][0]} sets {seen[path][1]!r}, {axis['id']}={value['id']} sets {val!r}")
            seen[path] = (f"{axis['id']}={value['id']}", val)
        merged = deep_merge(merged, value["set"])
    return merged


def reading_config(cfg: dict, space: dict, reading: Mapping[str, int]) -> dict:
    """The full config of a reading: its overrides merged over ``cfg`` (``cfg`` is not modified)."""
    return deep_merge(cfg, reading_overrides(space, reading))


def _choices(space: dict, reading: Mapping[str, int]) -> dict[str, str]:
    """``{axis id: value id}`` of the (canonical) reading's non-default choices."""
    full = canonical_reading(space, reading)
    return {a["id"]: a["values"][full[a["id"]]]["id"] for a in space["axes"] if full[a["id"]]}


def changed_keys(cfg: dict, space: dict, reading: Mapping[str, int]) -> list[str]:
    """The dotted config keys whose value the reading changes from ``cfg`` (sorted): what a
    content-addressed workflow hashes differently, so the stages reading none of them are shared
    with the default."""
    over = leaf_paths(reading_overrides(space, reading))
    return sorted(".".join(map(str, p)) for p, v in over.items() if _get(cfg, p) != v)


def reading_id(space: dict, reading: Mapping[str, int]) -> str:
    """A stable id: ``"default"``, or ``"r"`` + 10 hex digits of the hash of the non-default choices.

    It depends only on the (axis id, value id) pairs that differ from the default, so adding an
    axis or a value, or reordering them, keeps every existing reading's id.
    """
    choices = _choices(space, reading)
    if not choices:
        return DEFAULT_READING_ID
    return "r" + hashlib.sha256(json.dumps(choices, sort_keys=True).encode()).hexdigest()[:10]


def reading_label(space: dict, reading: Mapping[str, int]) -> str:
    """Human label: ``"default"`` or ``"axis=value; ..."`` over the non-default choices."""
    choices = _choices(space, reading)
    return "; ".join(f"{k}={v}" for k, v in choices.items()) or DEFAULT_READING_ID


def axes_touching(space: dict, section_names: Sequence[str]) -> list[str]:
    """The axes some value of which sets a key in one of the top-level config ``section_names``
    (e.g. the sections the calibration stage reads: the axes that make a reading recalibrate)."""
    names = set(section_names)
    return [a["id"] for a in space["axes"] if any(set(v["set"]) & names for v in a["values"])]
