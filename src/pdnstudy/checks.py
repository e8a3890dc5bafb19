"""Checks of a configuration, complete before any job runs.

The config (``config/config.yaml``) is checked for non-finite numbers (YAML's
``.nan``/``.inf`` pass a JSON schema), validated against the schema
(``workflow/schemas/config.schema.yaml``, shipped in the package as
``pdnstudy/config.schema.yaml``), then for what a schema cannot say: set-points
inside the studied joint range and inside the convex hull of the training
points, a reachable owl, condition (11) when asked to be strict, horizons that
fit each other, ... Every variant (a partial config merged over the default) is
checked the same way. All problems are reported in one ``ConfigError`` naming
the key, the value and what is allowed.
"""

from __future__ import annotations

import json
import math
from functools import lru_cache
from importlib.resources import files

import numpy as np

from pdnstudy.config import ConfigError, load_yaml, variant_config


def load_schema() -> dict:
    """The config schema shipped with the package (works for non-editable installs too)."""
    return load_yaml(files("pdnstudy").joinpath("config.schema.yaml").read_text())


def nonfinite_errors(node, key: str = "") -> list[str]:
    """One line per NaN or infinite number anywhere in ``node``, naming its dotted key."""
    if isinstance(node, dict):
        return [e for k, v in node.items() for e in nonfinite_errors(v, f"{key}.{k}" if key else str(k))]
    if isinstance(node, list):
        return [e for i, v in enumerate(node) for e in nonfinite_errors(v, f"{key}[{i}]")]
    if isinstance(node, float) and not math.isfinite(node):
        return [f"{key or '(top level)'}: value {node} is not a finite number"]
    return []


_VALIDATORS: dict = {}


def _validator(schema: dict):
    """One compiled validator per schema (checking hundreds of variants stays fast)."""
    from jsonschema import Draft202012Validator

    key = json.dumps(schema, sort_keys=True, default=str)
    if key not in _VALIDATORS:
        _VALIDATORS[key] = Draft202012Validator(schema)
    return _VALIDATORS[key]


def schema_errors(cfg: dict, schema: dict) -> list[str]:
    """JSON-schema problems, one line each: key path, value, what is allowed."""
    out = []
    for err in sorted(_validator(schema).iter_errors(cfg), key=lambda e: list(e.absolute_path)):
        key = ".".join(str(p) for p in err.absolute_path) or "(top level)"
        if err.validator == "additionalProperties":
            extra = sorted(set(err.instance) - set(err.schema.get("properties", {})))
            out.append(f"{key}: unknown key(s) {extra}; allowed: {sorted(err.schema.get('properties', {}))}")
        else:
            out.append(f"{key}: value {json.dumps(err.instance, default=str)} is invalid: {err.message}")
    return out


def variant_schema_errors(merged: dict, override: dict, schema: dict) -> list[str]:
    """``schema_errors`` of a variant's merged config, limited to the sections its override touches
    (the rest is the default's, already checked)."""
    allowed = schema.get("properties", {})
    unknown = sorted(set(override) - set(allowed))
    if unknown:
        return [f"(top level): unknown key(s) {unknown}; allowed: {sorted(allowed)}"]
    out = []
    for section in override:
        sub = {"$defs": schema.get("$defs", {}), **allowed[section]}
        out += [f"{section}.{e}" if not e.startswith("(top level)") else section + e[len("(top level)"):]
                for e in schema_errors(merged[section], sub)]
    return out


def semantic_errors(cfg: dict, overrides: dict | None = None) -> list[str]:
    """Problems a schema cannot express (the config has passed the schema).

    ``overrides``: for a variant, its partial config; a variant that sets the regulation or the
    Monte Carlo set-points itself may make them differ (the ``mc1_*`` claims then do not apply).
    """
    from pdnstudy.method.rbf import max_offdiag_activation, sigma_rule11
    from pdnstudy.method.workspace import workspace_points

    errs = []
    ws = cfg["workspace"]
    lo = np.array([ws["q1_range_deg"][0], ws["q2_range_deg"][0]])
    hi = np.array([ws["q1_range_deg"][1], ws["q2_range_deg"][1]])
    if np.any(lo >= hi):
        errs.append(f"workspace: ranges must be increasing, got q1 {ws['q1_range_deg']}, q2 {ws['q2_range_deg']}")
    named = [("regulation.setpoint_deg", cfg["regulation"]["setpoint_deg"]),
             ("disturbance.setpoint_deg", cfg["disturbance"]["setpoint_deg"])]
    named += [(f"montecarlo.setpoints_deg[{i}]", sp) for i, sp in enumerate(cfg["montecarlo"]["setpoints_deg"])]
    for key, sp in named:
        if len(sp) != 2:
            errs.append(f"{key}: value {sp} must have 2 entries (q1, q2) in degrees")
        elif np.any(np.asarray(sp) < lo) or np.any(np.asarray(sp) > hi):
            errs.append(f"{key}: value {sp} is outside the studied joint range q1 {ws['q1_range_deg']}, "
                        f"q2 {ws['q2_range_deg']} deg")
    mc = cfg["montecarlo"]
    if mc["rel_sd"] > mc["rel_bound"]:
        errs.append(f"montecarlo.rel_sd: value {mc['rel_sd']} exceeds montecarlo.rel_bound {mc['rel_bound']}")
    if mc["chunk_size"] > mc["trials"]:
        errs.append(f"montecarlo.chunk_size: value {mc['chunk_size']} exceeds montecarlo.trials {mc['trials']}")
    n_points = ws["grid"][0] * ws["grid"][1]
    if cfg["calibration"]["chunks"] > n_points:
        errs.append(f"calibration.chunks: value {cfg['calibration']['chunks']} exceeds the {n_points} workspace points")
    bank = cfg["calibration"]["settling_bank"]   # the calibration sweep keeps these settling definitions only
    for key, bank_key in (("settling_band", "bands"), ("settling_min_step_deg", "min_step_deg")):
        if float(cfg["metrics"][key]) not in [float(v) for v in bank[bank_key]]:
            errs.append(f"metrics.{key}: value {cfg['metrics'][key]} is not in calibration.settling_bank.{bank_key} "
                        f"{bank[bank_key]} (the settling definitions the calibration sweep keeps)")
    h = cfg["simulation"]["sample_period_s"]
    for key, t in [("regulation.horizon_s", cfg["regulation"]["horizon_s"]),
                   ("montecarlo.horizon_s", mc["horizon_s"]),
                   ("calibration.horizon_s", cfg["calibration"]["horizon_s"]),
                   ("disturbance.horizon_s", cfg["disturbance"]["horizon_s"]),
                   ("tracking.duration_s", cfg["tracking"]["duration_s"])]:
        if abs(round(t / h) * h - t) > 1e-9 * max(t, 1.0):
            errs.append(f"{key}: value {t} is not a whole number of samples of simulation.sample_period_s = {h}")
    d = cfg["disturbance"]
    if d["start_s"] + d["duration_s"] > d["horizon_s"]:
        errs.append(f"disturbance: the pulse ends at {d['start_s'] + d['duration_s']} s, "
                    f"after horizon_s = {d['horizon_s']}")
    tr = cfg["tracking"]
    if round(tr["duration_s"] / h) % tr["n_points"]:
        errs.append(f"tracking.n_points: value {tr['n_points']} must divide the {round(tr['duration_s'] / h)} samples")
    if cfg["regulation"]["horizon_s"] < mc["horizon_s"]:
        errs.append(f"regulation.horizon_s: value {cfg['regulation']['horizon_s']} is shorter than "
                    f"montecarlo.horizon_s = {mc['horizon_s']} (Fig. 5 draws the nominal regulation over the "
                    "Monte Carlo horizon); allowed: >= montecarlo.horizon_s")
    setpoint_errors = any(e.startswith(("regulation.setpoint_deg", "montecarlo.setpoints_deg")) for e in errs)
    says_otherwise = setpoint_errors or overrides is not None and (
        "setpoints_deg" in overrides.get("montecarlo", {}) or "setpoint_deg" in overrides.get("regulation", {}))
    if (not says_otherwise and len(mc["setpoints_deg"][0]) == 2
            and not np.allclose(mc["setpoints_deg"][0], cfg["regulation"]["setpoint_deg"])):
        errs.append(f"montecarlo.setpoints_deg[0]: value {mc['setpoints_deg'][0]} differs from "
                    f"regulation.setpoint_deg = {cfg['regulation']['setpoint_deg']} (Fig. 5 and the mc1_* claims are "
                    "the regulation experiment under uncertainty); allowed: equal, or set both in a variant")
    if not errs:
        try:
            pts = workspace_points(cfg)
        except ValueError as exc:
            errs.append(f"workspace: {exc}")
        else:
            hull_of = json.dumps([ws, cfg["plant"]["l_m"], cfg.get("seed")], sort_keys=True)
            inside = [_inside_training_hull(hull_of, tuple(map(float, sp))) for _, sp in named]
            errs += [f"{key}: value {sp} lies outside the convex hull of the training points (the PDN gains "
                     "would be extrapolated); allowed: a set-point inside the hull of the workspace's training grid"
                     for (key, sp), ok in zip(named, inside) if not ok]
            rb = cfg["rbf"]
            if rb["strict_condition11"] and rb["sigma_rule"] == "fixed":
                centers = pts["q_des_deg"][pts["train"]]
                for i, s in enumerate(rb["sigma_deg"]):
                    act = max_offdiag_activation(centers, s)
                    if act >= 0.5:
                        errs.append(f"rbf.sigma_deg[{i}]: value {s} violates condition (11) on the training "
                                    f"centres (activation {act:.3f} >= 0.5); allowed: sigma < "
                                    f"{sigma_rule11(centers, 1.0):.3f}")
        owl_error = _owl_error(json.dumps([tr, cfg["plant"]["l_m"]], sort_keys=True))
        if owl_error:
            errs.append(f"tracking.owl_center_m / owl_height_m: the owl leaves the workspace: {owl_error}")
    return errs


@lru_cache(maxsize=64)
def _training_hull(ws_and_l_m: str) -> np.ndarray:
    """Facet equations ``a q1 + b q2 + c <= 0`` of the convex hull of a workspace's training points
    (any layout: ``ws_and_l_m`` is the JSON of ``[workspace section, plant.l_m, seed]``)."""
    from scipy.spatial import ConvexHull

    from pdnstudy.method.workspace import workspace_points

    ws, l_m, seed = json.loads(ws_and_l_m)
    pts = workspace_points({"workspace": ws, "plant": {"l_m": l_m}, "seed": seed})
    return ConvexHull(pts["q_des_deg"][pts["train"]]).equations


@lru_cache(maxsize=4096)
def _inside_training_hull(ws_and_l_m: str, point: tuple) -> bool:
    """Whether ``point`` (deg) lies in the training hull (within 1e-9 deg, as a closed set)."""
    eq = _training_hull(ws_and_l_m)
    return bool(np.all(eq[:, :2] @ np.asarray(point) + eq[:, 2] <= 1e-9))


@lru_cache(maxsize=64)
def _owl_error(tracking_and_l_m: str) -> str:
    """Why the owl of a tracking section leaves the workspace, or "" (cached by value)."""
    from pdnstudy.dynamics.model import inverse_kinematics
    from pdnstudy.method.owl import owl_outline

    tr, l_m = json.loads(tracking_and_l_m)
    try:
        xy = owl_outline(tr["n_points"], center_xy_m=tuple(tr["owl_center_m"]), height_m=tr["owl_height_m"])
        inverse_kinematics(xy, *l_m)
    except ValueError as exc:
        return str(exc)
    return ""


def check_config(cfg: dict, schema: dict | None = None) -> None:
    """Raise one ``ConfigError`` listing every problem of the config and of each variant it runs."""
    schema = load_schema() if schema is None else schema
    errs = nonfinite_errors(cfg)
    errs = errs or schema_errors(cfg, schema)
    if not errs:
        errs = semantic_errors(cfg)
    unknown = [] if errs else [v for v in cfg["sensitivity"]["run"] if v not in cfg["sensitivity"]["variants"]]
    if unknown:
        errs.append(f"sensitivity.run: {unknown} are not defined in sensitivity.variants "
                    f"(defined: {sorted(cfg['sensitivity']['variants'])})")
    if not errs:
        for name in cfg["sensitivity"]["run"]:
            override = cfg["sensitivity"]["variants"][name]
            merged = variant_config(cfg, name)
            problems = (nonfinite_errors(override) or variant_schema_errors(merged, override, schema)
                        or semantic_errors(merged, override))
            errs += [f"sensitivity.variants.{name} -> {e}" for e in problems]
    if errs:
        raise ConfigError("invalid configuration:\n  - " + "\n  - ".join(errs))
