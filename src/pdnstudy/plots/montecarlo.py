"""Fig. 5 (Monte Carlo error bands) and Fig. 6 (Monte Carlo boxplots)."""

from __future__ import annotations

import logging

import numpy as np
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from pdnstudy.experiments.runs import CONTROLLERS
from pdnstudy.plots.figures import FIGURES, paper_values
from pdnstudy.plots.panels import check_series, empty_side, time_xlim, zoom_inset
from pdnstudy.plots.style import DEG, OURS_LABEL, PAPER_GID, controller_style, new_figure, setpoint_mathtext

log = logging.getLogger(__name__)


def fig05_montecarlo_bands(t, nominal_err_deg, mean_deg, sd_deg, *, controllers=CONTROLLERS, n_trials=None,
                           setpoint_deg=None, zoom_from_s=1.0) -> Figure:
    """Fig. 5: Monte Carlo mean ± 1 sd of q̃1, q̃2 per controller over the nominal response (black).

    A 2 x 3 grid (joints x controllers); each panel has an inset zoomed on
    ``t >= zoom_from_s`` where the bands are too thin to see at full scale.
    """
    t = np.asarray(t, float)
    nom = check_series("nominal_err_deg", nominal_err_deg, len(t), controllers)
    mean = check_series("mean_deg", mean_deg, len(t), controllers)
    sd = check_series("sd_deg", sd_deg, len(t), controllers)
    fig = new_figure(5.0)
    axes = fig.subplots(2, len(controllers), sharex=True, sharey="row", squeeze=False)
    t1 = t[-1]
    for c_i, c in enumerate(controllers):
        st = controller_style(c)
        for j in range(2):
            ax = axes[j, c_i]
            band = (mean[:, c_i, j] - sd[:, c_i, j], mean[:, c_i, j] + sd[:, c_i, j],
                    {"color": st["color"], "alpha": 0.35, "linewidth": 0})
            mline = (mean[:, c_i, j], {"color": st["color"], "linewidth": 1.0, "linestyle": st["linestyle"]})
            nline = (nom[:, c_i, j], {"color": "black", "linewidth": 0.9})
            ax.fill_between(t, band[0], band[1], **band[2])
            ax.plot(t, mline[0], **mline[1])
            ax.plot(t, nline[0], **nline[1])
            time_xlim(ax, t)
            if zoom_from_s is not None and zoom_from_s < t1:
                zoom_inset(ax, t, [band, mline, nline], zoom_from_s, t1, empty_side(nom[0, c_i, j]),
                            f"zoom t ≥ {zoom_from_s:g} s")
            if c_i == 0:
                ax.set_ylabel(rf"$\tilde{{q}}_{j + 1}$ [{DEG}]")
            if j == 1:
                ax.set_xlabel("t [s]")
        axes[0, c_i].set_title(f"({'abcdef'[c_i]}) {c}", color=st["color"], fontweight="bold")
    n_txt = f" (n = {int(n_trials)})" if n_trials is not None else ""
    handles = [Line2D([], [], color="black", linewidth=0.9, label="nominal plant"),
               Line2D([], [], color="0.45", linewidth=1.0, label="Monte Carlo mean (controller colour)"),
               Patch(facecolor="0.45", alpha=0.35, label=f"mean ± 1 sd{n_txt}")]
    fig.legend(handles=handles, loc="outside lower center", ncol=3)
    sp = f", {setpoint_mathtext(setpoint_deg)}" if setpoint_deg is not None else ""
    fig.suptitle(f"Monte Carlo robustness under parametric uncertainty{sp}")
    return fig


FIG06_METRICS = (
    ("Ts1_s", "(a) Settling time, joint 1", "$T_s(q_1)$ [s]"),
    ("Ts2_s", "(b) Settling time, joint 2", "$T_s(q_2)$ [s]"),
    ("e1_final_deg", "(c) Final error, joint 1", f"$|e_1(t_s)|$ [{DEG}]"),
    ("e2_final_deg", "(d) Final error, joint 2", f"$|e_2(t_s)|$ [{DEG}]"),
    ("ISE_deg2s", "(e) ISE", f"ISE [{DEG}² s]"),
    ("ISE_over_T_deg2", "(f) ISE/T — the paper's 'L2'", f"ISE/T [{DEG}²]"),
)


def fig06_boxplots(trials_df, paper_medians, *, controllers=CONTROLLERS, title=None) -> Figure:
    """Fig. 6: boxplots of the Monte Carlo metrics per controller at one set-point.

    ``paper_medians`` maps metric column -> {controller: median}; each value is
    drawn as a marker pointing at the box (``gid="paper"``).
    """
    paper_medians = paper_medians or {}
    fig = new_figure(5.4)
    axes = fig.subplots(2, 3).ravel()
    x = np.arange(1, len(controllers) + 1)
    any_paper = False
    for ax, (col, ttl, ylab) in zip(axes, FIG06_METRICS):
        data = [trials_df.loc[trials_df["controller"] == c, col].dropna().to_numpy(float) for c in controllers]
        bp = ax.boxplot(data, positions=x, widths=0.5, patch_artist=True, tick_labels=list(controllers),
                        medianprops={"color": "black", "linewidth": 1.3},
                        flierprops={"marker": ".", "markersize": 3, "markeredgecolor": "0.3"},
                        whiskerprops={"linewidth": 0.8}, capprops={"linewidth": 0.8})
        for patch, c, hatch in zip(bp["boxes"], controllers, ("", "\\\\\\", "...")):
            st = controller_style(c)
            patch.set(facecolor=st["color"], alpha=0.45, edgecolor=st["color"], hatch=hatch)
        for c, v in (paper_medians.get(col) or {}).items():
            if v is None or c not in controllers:
                continue
            any_paper = True
            xi = x[list(controllers).index(c)]
            ax.plot(xi + 0.36, float(v), marker="<", markersize=7, color="black", linestyle="none",
                    gid=PAPER_GID, zorder=5)
        ax.set_title(ttl)
        ax.set_ylabel(ylab)
        ax.grid(axis="x", visible=False)
        ax.set_xlim(0.4, len(controllers) + 0.7)
    handles = [Patch(facecolor="0.6", alpha=0.45, edgecolor="0.3",
                     label=f"{OURS_LABEL}: median, IQR box, 1.5 IQR whiskers")]
    if any_paper:
        handles.append(Line2D([], [], marker="<", markersize=7, color="black", linestyle="none",
                              label="paper median (Muñiz-Montero et al., 2025)"))
    fig.legend(handles=handles, loc="outside lower center", ncol=len(handles))
    if title:
        fig.suptitle(title)
    return fig


# --- from the pipeline's loaded inputs (pdnstudy.plots.figures names them) ---------------------------

def build_fig05_montecarlo_bands(data: dict, cfg: dict) -> Figure:
    """Fig. 5 at Monte Carlo set-point 0; the nominal curve is the regulation series over the MC horizon."""
    mc, reg_sp = cfg["montecarlo"], cfg["regulation"]["setpoint_deg"]
    sp0 = mc["setpoints_deg"][0]
    if not np.allclose(sp0, reg_sp):
        log.warning("Monte Carlo set-point 0 %s differs from the regulation set-point %s: Fig. 5's nominal "
                    "curve is not the same experiment", sp0, reg_sp)
    reg = data["regulation_series"].select(CONTROLLERS)
    bands = data["bands"]
    mean, sd, n = bands["sp0_mean_deg"], bands["sp0_sd_deg"], float(bands["sp0_n"])
    k = int(np.sum(reg.t_s <= mc["horizon_s"] + 1e-9))
    if k != len(mean):
        raise ValueError(f"regulation series has {k} samples within the Monte Carlo horizon "
                         f"{mc['horizon_s']} s, the bands have {len(mean)}")
    return fig05_montecarlo_bands(reg.t_s[:k], reg.err_deg[:k], mean, sd, n_trials=n, setpoint_deg=sp0)


def build_fig06_boxplots(data: dict, cfg: dict) -> Figure:
    """Fig. 6 from the trials at Monte Carlo set-point 0, the paper's medians beside ours."""
    mc = cfg["montecarlo"]
    trials = data["trials"]
    single = trials[trials["setpoint_index"] == 0]
    n_per = single.groupby("controller").size()
    title = (f"Boxplots of robustness metrics, {setpoint_mathtext(mc['setpoints_deg'][0])}\n"
             f"±{100 * mc['rel_bound']:g} % parametric uncertainty, {int(n_per.min())} Monte Carlo trials per "
             "controller")
    return fig06_boxplots(single, paper_values(data["claims"], FIGURES["fig06_boxplots"].paper), title=title)
