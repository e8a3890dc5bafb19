"""Configuration: schema and semantic checks, variants, and objects built from config.

The config (``config/config.yaml``) is validated against
``workflow/schemas/config.schema.yaml`` (JSON Schema 2020-12) and then checked
for what a schema cannot say (set-points inside the studied joint range, a
reachable owl, condition (11) when asked to be strict, ...). Every problem is
reported in one ``ConfigError`` naming the key, the value and what is allowed.

Sensitivity variants (``sensitivity.variants``) are partial configs merged
over the default; ``variant_config`` builds them.
"""

from __future__ import annotations

import copy
import hashlib
import json

import numpy as np

from .model import Coefficients, PhysicalParams

DEFAULT_VARIANT = "default"


class ConfigError(ValueError):
    """The configuration is invalid; the message lists every problem."""


def deep_merge(base: dict, override: dict) -> dict:
    """A copy of ``base`` with ``override`` merged in, recursively."""
    out = copy.deepcopy(base)
    for k, v in override.items():
        out[k] = deep_merge(out[k], v) if isinstance(v, dict) and isinstance(out.get(k), dict) else copy.deepcopy(v)
    return out


def variant_names(cfg: dict) -> list[str]:
    """The default and the variants listed in ``sensitivity.run`` (a list, so a config file can replace it)."""
    return [DEFAULT_VARIANT, *cfg.get("sensitivity", {}).get("run", [])]


def variant_config(cfg: dict, variant: str) -> dict:
    """The config of a sensitivity variant (the default config for ``"default"``)."""
    if variant == DEFAULT_VARIANT:
        return cfg
    variants = cfg.get("sensitivity", {}).get("variants", {})
    if variant not in variants:
        raise ConfigError(f"unknown sensitivity variant {variant!r}; known: {sorted(variants)}")
    return deep_merge(cfg, variants[variant])


# Which top-level config sections each variant-aware stage reads. A variant
# that overrides none of them reuses the default's output (no work done twice).
# The same tuples are the rules' params, so a variant reruns exactly the stages whose params it changes.
STAGE_SECTIONS = {
    "montecarlo": ("seed", "simulation", "plant", "controllers", "metrics", "montecarlo"),
    "regulation": ("simulation", "plant", "controllers", "metrics", "regulation"),
    "tracking": ("simulation", "plant", "controllers", "metrics", "tracking"),
}


def effective_variant(cfg: dict, variant: str, stage: str) -> str:
    """The variant whose output ``stage`` should use for ``variant``."""
    if variant == DEFAULT_VARIANT:
        return variant
    overrides = cfg.get("sensitivity", {}).get("variants", {}).get(variant, {})
    return variant if set(overrides) & set(STAGE_SECTIONS[stage]) else DEFAULT_VARIANT


def sections(cfg: dict, *names: str) -> dict:
    """The named top-level sections of a config (a rule's ``params``)."""
    return {n: cfg[n] for n in names}


def config_hash(cfg: dict) -> str:
    """A short stable hash of a config (sorted JSON)."""
    return hashlib.sha256(json.dumps(cfg, sort_keys=True, default=float).encode()).hexdigest()[:12]


# --- objects from config ------------------------------------------------------

def nominal_coefficients(cfg: dict) -> Coefficients:
    p = cfg["plant"]
    return Coefficients.from_mapping({**p["coefficients"], "gravity_mps2": p["gravity_mps2"]})


def physical_params(cfg: dict) -> PhysicalParams:
    p = cfg["plant"]
    return PhysicalParams(l1_m=p["l_m"][0], l2_m=p["l_m"][1], b1=p["coefficients"]["b1"],
                          b2=p["coefficients"]["b2"], gravity_mps2=p["gravity_mps2"], **p["physical"])


def sim_kwargs(cfg: dict) -> dict:
    """Keyword arguments of ``simulate`` shared by every stage."""
    s, p, m = cfg["simulation"], cfg["plant"], cfg["metrics"]
    return {
        "sample_period_s": s["sample_period_s"], "substeps": s["rk4_substeps"],
        "q0_rad": tuple(np.deg2rad(s["initial_q_deg"])), "qdot0_rad_s": tuple(np.deg2rad(s["initial_qdot_dps"])),
        "tau_max_Nm": p["tau_max_Nm"], "saturate": s["saturate_torque"],
        "settling_band": m["settling_band"], "settling_min_step_deg": m["settling_min_step_deg"],
    }


# --- semantic checks ----------------------------------------------------------

def schema_errors(cfg: dict, schema: dict) -> list[str]:
    """JSON-schema problems, one line each: key path, value, what is allowed."""
    from jsonschema import Draft202012Validator

    out = []
    for err in sorted(Draft202012Validator(schema).iter_errors(cfg), key=lambda e: list(e.absolute_path)):
        key = ".".join(str(p) for p in err.absolute_path) or "(top level)"
        if err.validator == "additionalProperties":
            extra = sorted(set(err.instance) - set(err.schema.get("properties", {})))
            out.append(f"{key}: unknown key(s) {extra}; allowed: {sorted(err.schema.get('properties', {}))}")
        else:
            out.append(f"{key}: value {json.dumps(err.instance, default=str)} is invalid: {err.message}")
    return out


def semantic_errors(cfg: dict) -> list[str]:
    """Problems a schema cannot express (the config has passed the schema)."""
    from .model import inverse_kinematics
    from .rbf import max_offdiag_activation, sigma_rule11
    from .workspace import grid_points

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
    h = cfg["simulation"]["sample_period_s"]
    for key, t in [("regulation.horizon_s", cfg["regulation"]["horizon_s"]), ("montecarlo.horizon_s", mc["horizon_s"]),
                   ("calibration.horizon_s", cfg["calibration"]["horizon_s"]),
                   ("disturbance.horizon_s", cfg["disturbance"]["horizon_s"]), ("tracking.duration_s", cfg["tracking"]["duration_s"])]:
        if abs(round(t / h) * h - t) > 1e-9 * max(t, 1.0):
            errs.append(f"{key}: value {t} is not a whole number of samples of simulation.sample_period_s = {h}")
    d = cfg["disturbance"]
    if d["start_s"] + d["duration_s"] > d["horizon_s"]:
        errs.append(f"disturbance: the pulse ends at {d['start_s'] + d['duration_s']} s, after horizon_s = {d['horizon_s']}")
    tr = cfg["tracking"]
    if round(tr["duration_s"] / h) % tr["n_points"]:
        errs.append(f"tracking.n_points: value {tr['n_points']} must divide the {round(tr['duration_s'] / h)} samples")
    if not errs:
        try:
            pts = grid_points(ws["q1_range_deg"], ws["q2_range_deg"], ws["grid"], cfg["plant"]["l_m"])
        except ValueError as exc:
            errs.append(f"workspace: {exc}")
        else:
            rb = cfg["rbf"]
            if rb["strict_condition11"] and rb["sigma_rule"] == "fixed":
                centers = pts["qd_deg"][pts["train"]]
                for i, s in enumerate(rb["sigma_deg"]):
                    act = max_offdiag_activation(centers, s)
                    if act >= 0.5:
                        errs.append(f"rbf.sigma_deg[{i}]: value {s} violates condition (11) on the training "
                                    f"centres (activation {act:.3f} >= 0.5); allowed: sigma < "
                                    f"{sigma_rule11(centers, 1.0):.3f}")
        try:
            from .owl import owl_outline
            xy = owl_outline(tr["n_points"], center_xy_m=tuple(tr["owl_center_m"]), height_m=tr["owl_height_m"])
            inverse_kinematics(xy, *cfg["plant"]["l_m"])
        except ValueError as exc:
            errs.append(f"tracking.owl_center_m / owl_height_m: the owl leaves the workspace: {exc}")
    return errs


def check_config(cfg: dict, schema: dict) -> None:
    """Raise one ``ConfigError`` listing every schema and semantic problem."""
    errs = schema_errors(cfg, schema)
    if not errs:
        errs = semantic_errors(cfg)
    unknown = [] if errs else [v for v in cfg["sensitivity"]["run"] if v not in cfg["sensitivity"]["variants"]]
    if unknown:
        errs.append(f"sensitivity.run: {unknown} are not defined in sensitivity.variants "
                    f"(defined: {sorted(cfg['sensitivity']['variants'])})")
    if not errs:
        for name in cfg["sensitivity"]["run"]:
            merged = variant_config(cfg, name)
            problems = schema_errors(merged, schema) or semantic_errors(merged)
            errs += [f"sensitivity.variants.{name} -> {e}" for e in problems]
    if errs:
        raise ConfigError("invalid configuration:\n  - " + "\n  - ".join(errs))
