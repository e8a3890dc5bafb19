# Shared helpers for the rules: library inputs, chunking, variants.
from math import ceil
from pathlib import Path

from pdnstudy.config import STAGE_SECTIONS, effective_variant, sections, variant_config, variant_names
from pdnstudy.figures import FIGURE_NAMES, FIGURE_STAGE, FIGURES, INPUT_KINDS, config_subset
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


# --- figures (the registry pdnstudy.figures says what each one reads; the files are named here) ---

# The files behind each input name of the figure registry (pdnstudy.figures.INPUT_KINDS).
FIGURE_INPUT_PATHS = {
    "points": "results/workspace/points.csv",
    "network": "results/rbf/network.json",
    "regulation_series": "results/default/regulation/timeseries.npz",
    "regulation_table": "results/default/regulation/regulation.csv",
    "bands": "results/default/montecarlo/bands.npz",
    "trials": "results/default/montecarlo/trials.csv",
    "disturbance_series": "results/disturbance/timeseries.npz",
    "tracking_series": "results/default/tracking/timeseries.npz",
    "tracking_table": "results/default/tracking/tracking.csv",
    "owl": "results/default/tracking/owl.csv",
    "claims": "data/claims.yaml",
}


def figure_inputs(wildcards):
    """What one figure reads (its registry entry's inputs), its style, and the code that draws it."""
    spec = FIGURES[wildcards.figure]
    readers = {"series": "simulate", "network": "rbf"}  # the library code that reads an input of that kind
    code = ["figures", "plots/__init__", "plots/style", "plots/panels", "plots/output", f"plots/{spec.module}",
            "model", *sorted({readers[INPUT_KINDS[k]] for k in spec.inputs if INPUT_KINDS[k] in readers})]
    return {**{k: FIGURE_INPUT_PATHS[k] for k in spec.inputs}, "style": "workflow/report/pdnstudy.mplstyle",
            "lib": lib(*code)}


def figure_caption(wildcards):
    """The figure's caption (workflow/report/<figure>.rst), passed to the report through ../report/figure.rst."""
    return Path(workflow.basedir, "workflow/report", f"{wildcards.figure}.rst").read_text()
