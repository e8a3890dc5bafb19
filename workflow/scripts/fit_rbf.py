"""Stage `fit_rbf`: eq. (9), (11), (12), held-out validation and the positivity check."""
import numpy as np
import pandas as pd

from pdnstudy.config import config_hash
from pdnstudy.io import get_logger, read_csv, write_csv, write_json
from pdnstudy.rbf import fit_network, positivity_report, sigma_rule11

cfg = snakemake.params.cfg  # noqa: F821
log = get_logger(snakemake.log[0])  # noqa: F821
rb, ws = cfg["rbf"], cfg["workspace"]
gains = read_csv(snakemake.input.gains)  # noqa: F821
train, held = gains[gains["split"] == "train"], gains[gains["split"] == "heldout"]
centers = train[["qd1_deg", "qd2_deg"]].to_numpy()
if not train["feasible"].all():
    log.warning("training points without a feasible calibration: %s", train.loc[~train["feasible"], "point_id"].tolist())
sigma = rb["sigma_deg"] if rb["sigma_rule"] == "fixed" else [sigma_rule11(centers)] * 2
net, report = fit_network(centers, train[["kp1", "kp2"]].to_numpy(), sigma, rb["kp_floor"],
                          max_condition_number=rb["max_condition_number"],
                          strict_condition11=rb["strict_condition11"])
for j in report["joints"]:
    log.info("joint %d: sigma = %.4g deg, largest off-diagonal activation %.4f (condition (11) %s), cond = %.3g",
             j["joint"], j["sigma_deg"], j["max_offdiag_activation"],
             "holds" if j["condition11_holds"] else "VIOLATED", j["condition_number"])
pos = positivity_report(net, ws["q1_range_deg"], ws["q2_range_deg"], rb["positivity_grid"])
for j in pos["joints"]:
    log.info("joint %d: min raw k_p over the workspace grid %.4g at (%.1f, %.1f) deg; floor %.3g acts on %.1f %%",
             j["joint"], j["kp_min"], j["at_q1_deg"], j["at_q2_deg"], j["floor"], 100 * j["floor_fraction"])
q_held = held[["qd1_deg", "qd2_deg"]].to_numpy()
pred = net(q_held)
val = pd.DataFrame({"point_id": held["point_id"].to_numpy(), "qd1_deg": q_held[:, 0], "qd2_deg": q_held[:, 1]})
for i in (1, 2):
    val[f"kp{i}_calibrated"] = held[f"kp{i}"].to_numpy()
    val[f"kp{i}_network"] = pred[:, i - 1]
    val[f"kp{i}_rel_err"] = (pred[:, i - 1] - val[f"kp{i}_calibrated"]) / val[f"kp{i}_calibrated"]
    log.info("held-out relative error of k_p%d: median %.3g, max %.3g", i,
             np.median(np.abs(val[f"kp{i}_rel_err"])), np.max(np.abs(val[f"kp{i}_rel_err"])))
write_csv(val, snakemake.output.validation)  # noqa: F821
fit = pd.DataFrame([{
    **j, "kp_min_workspace": p["kp_min"], "floor_fraction": p["floor_fraction"],
    "heldout_rel_err_median": float(np.median(np.abs(val[f"kp{j['joint']}_rel_err"]))),
    "heldout_rel_err_max": float(np.max(np.abs(val[f"kp{j['joint']}_rel_err"]))),
    "n_train": len(train), "n_heldout": len(held), "n_train_infeasible": int((~train["feasible"]).sum()),
} for j, p in zip(report["joints"], pos["joints"])])
write_csv(fit[["joint", "sigma_deg", "max_offdiag_activation", "condition11_holds", "condition_number",
               "kp_min_workspace", "floor_fraction", "heldout_rel_err_median", "heldout_rel_err_max",
               "n_train", "n_heldout", "n_train_infeasible"]], snakemake.output.fit)  # noqa: F821
write_json({"network": net.to_dict(), "rho": cfg["controllers"]["pdn"]["rho"], "fit": report,
            "positivity": pos, "sigma_rule": rb["sigma_rule"], "config_hash": config_hash(cfg)},
           snakemake.output.network)  # noqa: F821
