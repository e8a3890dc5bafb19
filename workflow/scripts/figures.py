"""Stage `figure`: one figure of the registry (the paper's, or a summary of the audit),
``reports/figures/{figure}.png`` and ``.pdf``.

The registry ``pdnstudy.plots.figures`` names each figure's inputs (read here by their kind), its config
entries (a config snapshot, ``input.cfg``) and the ``pdnstudy.plots`` function that draws it; paper values are only
drawn as markers beside ours.
"""
import json
from pathlib import Path

import matplotlib.style
import numpy as np

from pdnstudy import plots
from pdnstudy.audit import load_claims
from pdnstudy.dynamics.simulate import SimResult
from pdnstudy.io import read_csv
from pdnstudy.method.rbf import GainNetwork
from pdnstudy.plots.figures import FIGURES, INPUT_KINDS
from pdnstudy_workflow.job import run_script
from pdnstudy_workflow.verify import check_inputs, stage_keys_of


def read_arrays(path):
    with np.load(path, allow_pickle=False) as z:
        return {k: z[k] for k in z.files}


READ = {"table": read_csv, "network": GainNetwork.from_json, "series": SimResult.load, "arrays": read_arrays,
        "claims": load_claims}


def main(sm, log):
    name = sm.wildcards.figure
    check_inputs(sm.input, stage_keys_of(sm.input))  # each stage file is the one its manifest describes
    data = {k: READ[INPUT_KINDS[k]](getattr(sm.input, k)) for k in FIGURES[name].inputs if k in sm.input.keys()}
    with matplotlib.style.context(str(sm.input.style)):  # the style's savefig/pdf settings apply to saving too
        cfg = json.loads(Path(sm.input.cfg).read_text())
        png, pdf = plots.save(plots.build(name, data, cfg), Path(sm.output.png).with_suffix(""))
    if (str(png), str(pdf)) != (sm.output.png, sm.output.pdf):
        raise ValueError(f"{name}: wrote {png} and {pdf}, the rule declares {sm.output.png} and {sm.output.pdf}")
    log.info("wrote %s and %s from %s", png, pdf, ", ".join(FIGURES[name].inputs) or "the config alone")


run_script(snakemake, main)  # noqa: F821
