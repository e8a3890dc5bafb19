"""Stage `disturbance` (Fig. 7): regulation, then a torque pulse on one joint."""
from pdnstudy.experiments import CONTROLLERS, disturbance
from pdnstudy.io import write_csv
from pdnstudy.rbf import GainNetwork
from pdnstudy.tables import disturbance_table
from pdnstudy.verify import finish_job, start_job

cfg, log = start_job(snakemake)  # noqa: F821
out = snakemake.output  # noqa: F821
d = cfg["disturbance"]
res, _ = disturbance(cfg, GainNetwork.from_json(snakemake.input.network))  # noqa: F821
table = disturbance_table(res, d["start_s"], d["start_s"] + d["duration_s"], d["recovery_band_deg"])
log.info("disturbance of %g N m on joint %d at %g s for %g s:\n%s", d["torque_Nm"], d["joint"], d["start_s"],
         d["duration_s"], table.to_string(index=False))
res.save(out.series)
write_csv(table, out.table)
finish_job(snakemake, {"controllers": len(CONTROLLERS), "samples": len(res.t_s)})  # noqa: F821
