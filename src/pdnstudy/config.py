"""Configuration: schema and semantic checks, variants, and objects built from config.

The checks of a config (schema and semantics) live in ``pdnstudy.checks``;
stage keys in ``pdnstudy_workflow.keys``. Sensitivity variants (``sensitivity.variants``)
are partial configs merged over the default; ``variant_config`` builds them.
"""

from __future__ import annotations

import copy
import hashlib
import json

import numpy as np

from pdnstudy.dynamics.model import Coefficients, PhysicalParams

DEFAULT_VARIANT = "default"


class ConfigError(ValueError):
    """The configuration is invalid; the message lists every problem."""


def deep_merge(base: dict, override: dict) -> dict:
    """``base`` with ``override`` merged in, recursively, as a new dict.

    Sub-trees the override does not touch are shared with ``base``, not copied (merging hundreds of
    variants stays linear); treat the result as read-only.
    """
    out = dict(base)
    for k, v in override.items():
        out[k] = deep_merge(out[k], v) if isinstance(v, dict) and isinstance(out.get(k), dict) else copy.deepcopy(v)
    return out


def load_yaml(stream):
    """``yaml.safe_load`` with libyaml's parser when PyYAML has it (the same objects, ~10x faster on the
    schema and the axis file, which every Snakemake invocation reads)."""
    import yaml

    return yaml.load(stream, Loader=getattr(yaml, "CSafeLoader", yaml.SafeLoader))  # noqa: S506 - a safe loader


def load_config(*paths) -> dict:
    """The config Snakemake builds from ``config/config.yaml`` and ``--configfile`` files: each file
    merged over the ones before (dicts recursively, lists replaced)."""
    cfg: dict = {}
    for p in paths:
        with open(p) as fh:
            cfg = deep_merge(cfg, load_yaml(fh) or {})
    return cfg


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


def sections(cfg: dict, *names: str) -> dict:
    """The named top-level sections of a config (a rule's ``params``)."""
    return {n: cfg[n] for n in names}


def config_hash(cfg: dict) -> str:
    """A short stable hash of a config (sorted JSON)."""
    return hashlib.sha256(json.dumps(cfg, sort_keys=True, default=float).encode()).hexdigest()[:12]


# --- objects from config ------------------------------------------------------

def study_entropy(cfg: dict) -> int | list[int]:
    """The entropy of the Monte Carlo's and the bootstrap's streams (``SeedSequence(entropy, spawn_key=...)``).

    The config's ``seed``, or ``[seed, r]`` for the seed replicate ``r = montecarlo.replicate > 0``: an
    independent draw of the same study (the noise baseline of the reading space, docs/reading_space.md).
    Replicate 0 is the study itself, so its streams are those of ``seed`` alone.
    """
    r = int(cfg["montecarlo"]["replicate"])
    return int(cfg["seed"]) if r == 0 else [int(cfg["seed"]), r]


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
