"""Stage `disturbance` (Fig. 7): regulation, then a torque pulse on one joint."""
import numpy as np

from pdnstudy.experiments import CONTROLLERS, disturbance
from pdnstudy.io import write_csv, write_npz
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
write_npz(out.series, t_s=res.t_s, q_rad=res.q_rad, qd_rad=res.qd_rad, tau_Nm=res.tau_Nm,
          controllers=np.array(CONTROLLERS))
write_csv(table, out.table)
finish_job(snakemake, {"controllers": len(CONTROLLERS), "samples": len(res.t_s)})  # noqa: F821
