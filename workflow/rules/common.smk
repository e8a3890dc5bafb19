# Shared helpers for the rules: library inputs, chunking, variants.
from math import ceil

from pdnstudy.config import STAGE_SECTIONS, effective_variant, sections, variant_config, variant_names
from pdnstudy.layout import STAT_TABLES, audit_table_paths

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


def mc_chunk_files(wildcards):
    cfg = vcfg(wildcards)
    n = ceil(cfg["montecarlo"]["trials"] / cfg["montecarlo"]["chunk_size"])
    return [f"results/{wildcards.variant}/montecarlo/sp{sp}/chunk{c}.npz"
            for sp in range(len(cfg["montecarlo"]["setpoints_deg"])) for c in range(n)]


def mc_source(wildcards):
    v = effective_variant(config, wildcards.variant, "montecarlo")
    return {"trials": f"results/{v}/montecarlo/trials.csv", "bands": f"results/{v}/montecarlo/bands.npz"}


def audit_tables(wildcards):
    """The result tables the audit of one variant reads."""
    v = wildcards.variant
    return audit_table_paths(v, tracking_variant=effective_variant(config, v, "tracking"),
                             regulation_variant=effective_variant(config, v, "regulation"))
