"""Stage `regulation` (Fig. 3-4): PD, Tanh and PDN at one set-point on the nominal plant."""
from pdnstudy.config import nominal_coefficients
from pdnstudy.experiments import CONTROLLERS, regulation
from pdnstudy.io import write_csv
from pdnstudy.rbf import GainNetwork
from pdnstudy.stability import lyapunov_table
from pdnstudy.tables import regulation_table, tuning_rule_table
from pdnstudy.verify import finish_job, start_job

cfg, log = start_job(snakemake)  # noqa: F821
out = snakemake.output  # noqa: F821
net = GainNetwork.from_json(snakemake.input.network)  # noqa: F821
res, gains = regulation(cfg, net)
table = regulation_table(res, gains, settling_band=cfg["metrics"]["settling_band"])
log.info("regulation at %s deg:\n%s", cfg["regulation"]["setpoint_deg"], table.to_string(index=False))
nominal = nominal_coefficients(cfg)
stab = lyapunov_table(nominal, res, gains, CONTROLLERS, cfg["regulation"]["lyapunov_tolerance_rel"],
                      min_step_deg=cfg["metrics"]["settling_min_step_deg"])
log.info("Lyapunov check:\n%s", stab.to_string(index=False))
res.save(out.series)
write_csv(table, out.table)
write_csv(stab, out.stability)
write_csv(tuning_rule_table(cfg, cfg["regulation"]["setpoint_deg"]), out.tuning)
finish_job(snakemake, {"controllers": len(CONTROLLERS), "samples": len(res.t_s)})  # noqa: F821
