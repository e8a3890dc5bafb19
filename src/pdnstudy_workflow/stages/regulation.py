"""Stage `regulation` (Fig. 3-4): PD, Tanh and PDN at one set-point on the nominal plant."""

from __future__ import annotations

from pdnstudy.config import nominal_coefficients
from pdnstudy.dynamics.stability import lyapunov_table
from pdnstudy.experiments.runs import CONTROLLERS, regulation, regulation_continuous
from pdnstudy.experiments.tables import regulation_table, tuning_rule_table
from pdnstudy.io import write_csv
from pdnstudy.method.rbf import GainNetwork
from pdnstudy_workflow.verify import finish_job, start_job

#: The stage's registry entry (pdnstudy_workflow.registry reads it from this file, without importing it).
STAGE = {
    "rank": 50,
    "config": ("simulation", "plant", "controllers", "metrics", "regulation"),
    "inputs": ("rbf",),
    "files": {"series": "timeseries.npz", "table": "regulation.csv", "stability": "stability.csv",
              "tuning": "tuning_rule.csv"},
    "rule": "regulation",
    "tables": {"regulation": {"file": "table", "rank": 10}, "tuning_rule": {"file": "tuning", "rank": 70},
               "stability": {"file": "stability", "rank": 71}},
}


def run(job) -> None:
    cfg, log = start_job(job)
    out = job.output
    net = GainNetwork.from_json(job.input.network)
    res, gains = regulation(cfg, net)
    table = regulation_table(res, gains, settling_band=cfg["metrics"]["settling_band"],
                             continuous=regulation_continuous(cfg, gains))
    log.info("regulation at %s deg:\n%s", cfg["regulation"]["setpoint_deg"], table.to_string(index=False))
    nominal = nominal_coefficients(cfg)
    stab = lyapunov_table(nominal, res, gains, CONTROLLERS, cfg["regulation"]["lyapunov_tolerance_rel"],
                          min_step_deg=cfg["metrics"]["settling_min_step_deg"])
    log.info("Lyapunov check:\n%s", stab.to_string(index=False))
    res.save(out.series)
    write_csv(table, out.table)
    write_csv(stab, out.stability)
    write_csv(tuning_rule_table(cfg, cfg["regulation"]["setpoint_deg"]), out.tuning)
    finish_job(job, {"controllers": len(CONTROLLERS), "samples": len(res.t_s)})
