# Shared helpers for the rules: library inputs, chunking, variants.
from math import ceil

from pdnstudy.config import DEFAULT_VARIANT, effective_variant, sections, variant_config, variant_names

VARIANTS = variant_names(config)
CAL_CHUNKS = list(range(config["calibration"]["chunks"]))


wildcard_constraints:
    chunk=r"\d+",
    sp=r"\d+",
    variant="|".join(VARIANTS),


def lib(*modules):
    """Library modules a rule's script uses: editing one reruns the rule."""
    return [f"src/pdnstudy/{m}.py" for m in ("__init__", "config", "io", *modules)]


def vcfg(wildcards):
    return variant_config(config, wildcards.variant)
