"""Stage `rbf`: eq. (9), (11), (12), held-out validation and the positivity check."""

from __future__ import annotations

from pdnstudy.io import read_csv, write_csv, write_json
from pdnstudy.method.rbf import fit_network, fit_table, positivity_report, sigma_rule11, validation_table
from pdnstudy_workflow.verify import finish_job, start_job

#: The stage's registry entry (pdnstudy_workflow.registry reads it from this file, without importing it).
STAGE = {
    "rank": 40,
    "config": ("rbf", "workspace", "controllers.pdn.rho"),
    "inputs": ("calibration",),
    "files": {"network": "network.json", "validation": "validation.csv", "fit": "rbf_fit.csv"},
    "rule": "rbf",
    # the validation on held-out points is published, not audited: no claim of the paper is about it
    "tables": {"rbf_fit": {"file": "fit", "rank": 60},
               "rbf_validation": {"file": "validation", "rank": 61, "audited": False}},
}


def run(job) -> None:
    cfg, log = start_job(job)
    rb, ws = cfg["rbf"], cfg["workspace"]
    gains = read_csv(job.input.gains)
    train, held = gains[gains["split"] == "train"], gains[gains["split"] == "heldout"]
    centers = train[["q_des1_deg", "q_des2_deg"]].to_numpy()
    if not train["feasible"].all():
        log.warning("training points without a feasible calibration: %s",
                    train.loc[~train["feasible"], "point_id"].tolist())
    sigma = rb["sigma_deg"] if rb["sigma_rule"] == "fixed" else [sigma_rule11(centers)] * 2
    net, report = fit_network(centers, train[["kp1", "kp2"]].to_numpy(), sigma, rb["kp_floor"],
                              max_condition_number=rb["max_condition_number"],
                              strict_condition11=rb["strict_condition11"])
    for j in report["joints"]:
        log.info("joint %d: sigma = %.4g deg, largest off-diagonal activation %.4f (condition (11) %s), "
                 "cond = %.3g", j["joint"], j["sigma_deg"], j["max_offdiag_activation"],
                 "holds" if j["condition11_holds"] else "VIOLATED", j["condition_number"])
    pos = positivity_report(net, ws["q1_range_deg"], ws["q2_range_deg"], rb["positivity_grid"])
    for j in pos["joints"]:
        log.info("joint %d: min raw k_p over the workspace grid %.4g at (%.1f, %.1f) deg; floor %.3g acts on "
                 "%.1f %%", j["joint"], j["kp_min"], j["at_q1_deg"], j["at_q2_deg"], j["floor"],
                 100 * j["floor_fraction"])
    val = validation_table(net, held)
    fit = fit_table(report, pos, val, n_train=len(train), n_train_infeasible=int((~train["feasible"]).sum()))
    for r in fit.itertuples():
        log.info("held-out relative error of k_p%d: median %.3g, max %.3g", r.joint, r.heldout_rel_err_median,
                 r.heldout_rel_err_max)
    write_csv(val, job.output.validation)
    write_csv(fit, job.output.fit)
    write_json({"network": net.to_dict(), "rho": cfg["controllers"]["pdn"]["rho"], "fit": report,
                "positivity": pos, "sigma_rule": rb["sigma_rule"], "key": job.params.record["key"]},
               job.output.network)
    finish_job(job, {"centers": len(train), "heldout": len(held)})
