"""Stage `disturbance` (Fig. 7): regulation, then a torque pulse on one joint."""

from __future__ import annotations

from pdnstudy.experiments.runs import CONTROLLERS, disturbance
from pdnstudy.experiments.tables import disturbance_table
from pdnstudy.io import write_csv
from pdnstudy.method.rbf import GainNetwork
from pdnstudy_workflow.verify import finish_job, start_job

#: The stage's registry entry (pdnstudy_workflow.registry reads it from this file, without importing it).
STAGE = {
    "rank": 70,
    "config": ("simulation", "plant", "controllers", "metrics", "disturbance"),
    "inputs": ("rbf",),
    "files": {"series": "timeseries.npz", "table": "disturbance.csv"},
    "rule": "disturbance",
    "tables": {"disturbance": {"file": "table", "rank": 30}},
}


def run(job) -> None:
    cfg, log = start_job(job)
    out = job.output
    d = cfg["disturbance"]
    res, _ = disturbance(cfg, GainNetwork.from_json(job.input.network))
    table = disturbance_table(res, d["start_s"], d["start_s"] + d["duration_s"], d["recovery_band_deg"])
    log.info("disturbance of %g N m on joint %d at %g s for %g s:\n%s", d["torque_Nm"], d["joint"], d["start_s"],
             d["duration_s"], table.to_string(index=False))
    res.save(out.series)
    write_csv(table, out.table)
    finish_job(job, {"controllers": len(CONTROLLERS), "samples": len(res.t_s)})
