"""Fig. 3 (regulation errors and L2) and Fig. 4 (torques and joint speeds) at one set-point."""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from pdnstudy.experiments.runs import CONTROLLERS
from pdnstudy.plots.figures import FIGURES, paper_values
from pdnstudy.plots.panels import bar_legend_handles, check_series, controller_legend, pct_bars, time_xlim
from pdnstudy.plots.style import (
    CONTROLLER_STYLE,
    DEG,
    LIMIT_STYLE,
    PAPER_GID,
    controller_style,
    new_figure,
    setpoint_mathtext,
)


def fig03_regulation(t, err_deg, table_df, paper_pct, *, setpoint_deg=None, controllers=CONTROLLERS) -> Figure:
    """Fig. 3: (a) position errors q̃1, q̃2 vs t; (b) L2 in % of PDN, the paper's % beside ours."""
    t = np.asarray(t, float)
    err = check_series("err_deg", err_deg, len(t), controllers)
    fig = new_figure(4.4)
    axd = fig.subplot_mosaic([["e1", "bar"], ["e2", "bar"]], width_ratios=[2.1, 1.0])
    for j, key in enumerate(("e1", "e2")):
        ax = axd[key]
        for c_i, c in enumerate(controllers):
            ax.plot(t, err[:, c_i, j], **controller_style(c))
        ax.set_ylabel(rf"$\tilde{{q}}_{j + 1}$ [{DEG}]")
        time_xlim(ax, t)
    axd["e1"].sharex(axd["e2"])
    axd["e1"].tick_params(labelbottom=False)
    axd["e2"].set_xlabel("t [s]")
    axd["e1"].set_title("(a) Position errors")
    ours = dict(zip(table_df["controller"], table_df["L2_pct_of_PDN"]))
    with_paper = pct_bars(axd["bar"], controllers, ours, paper_pct, "PDN", "$L_2$ [% of PDN]")
    axd["bar"].set_title("(b) Comparison of $L_2$ norms")
    controller_legend(fig, controllers, bar_legend_handles(with_paper))
    if setpoint_deg is not None:
        fig.suptitle(f"Responses for {setpoint_mathtext(setpoint_deg)}")
    return fig


def fig04_torques_speeds(t, tau, qdot_dps, tau_max, qdot_max, *, setpoint_deg=None, paper_peaks=None,
                         controllers=CONTROLLERS) -> Figure:
    """Fig. 4: (a) torques with ±τ_max; (b) joint speeds with ±q̇_max.

    ``paper_peaks`` optionally maps ``"tau1"``/``"tau2"`` -> {controller: N m}:
    the paper's initial/peak torques, drawn as markers pointing at the t = 0 spike.
    """
    paper_peaks = paper_peaks or {}
    t = np.asarray(t, float)
    tau = check_series("tau", tau, len(t), controllers)
    qdot = check_series("qdot_dps", qdot_dps, len(t), controllers)
    tau_max = np.broadcast_to(np.asarray(tau_max, float), (2,))
    qdot_max = np.broadcast_to(np.asarray(qdot_max, float), (2,))
    fig = new_figure(4.9)
    axes = fig.subplots(2, 2, sharex=True)
    any_paper = False
    for col, (data, lim, sym, unit) in enumerate(((tau, tau_max, r"\tau", "N m"),
                                                  (qdot, qdot_max, r"\dot{q}", f"{DEG}/s"))):
        for j in range(2):
            ax = axes[j, col]
            for c_i, c in enumerate(controllers):
                ax.plot(t, data[:, c_i, j], **controller_style(c))
            for s in (1, -1):
                ax.axhline(s * lim[j], **LIMIT_STYLE)
            ax.text(t[-1], lim[j], f"+{lim[j]:g}", ha="right", va="bottom", fontsize=7, color="0.35")
            ax.text(t[-1], -lim[j], f"−{lim[j]:g}", ha="right", va="top", fontsize=7, color="0.35")
            ax.set_ylim(-1.18 * lim[j], 1.18 * lim[j])
            ax.set_ylabel(f"${sym}_{j + 1}$ [{unit}]")
            if col == 0:
                for c_i, c in enumerate(controllers):
                    v = (paper_peaks.get(f"tau{j + 1}") or {}).get(c)
                    if v is not None:
                        any_paper = True
                        ax.plot(t[0] + (0.05 + 0.035 * c_i) * (t[-1] - t[0]), float(v), marker="<", markersize=6.5,
                                color=CONTROLLER_STYLE.get(c, {}).get("color", "0.4"), markeredgecolor="black",
                                markeredgewidth=0.6, linestyle="none", gid=PAPER_GID, zorder=5)
            time_xlim(ax, t)
        axes[1, col].set_xlabel("t [s]")
    axes[0, 0].set_title("(a) Torque responses")
    axes[0, 1].set_title("(b) Angular velocities")
    extra = [Line2D([], [], **LIMIT_STYLE, label="limits ±$\\tau_{max}$, ±$\\dot{q}_{max}$")]
    if any_paper:
        extra.append(Line2D([], [], marker="<", markersize=6.5, color="0.7", markeredgecolor="black",
                            markeredgewidth=0.6, linestyle="none", label="paper: initial/peak torque"))
    controller_legend(fig, controllers, extra)
    if setpoint_deg is not None:
        fig.suptitle(f"Responses for {setpoint_mathtext(setpoint_deg)}")
    return fig


# --- from the pipeline's loaded inputs (pdnstudy.plots.figures names them) ---------------------------

def build_fig03_regulation(data: dict, cfg: dict) -> Figure:
    """Fig. 3 from the regulation series and table, the paper's L2 percentages beside ours."""
    reg = data["regulation_series"].select(CONTROLLERS)
    paper = paper_values(data["claims"], FIGURES["fig03_regulation"].paper)
    return fig03_regulation(reg.t_s, reg.err_deg, data["regulation_table"], paper,
                            setpoint_deg=cfg["regulation"]["setpoint_deg"])


def build_fig04_torques_speeds(data: dict, cfg: dict) -> Figure:
    """Fig. 4 from the regulation series, with the torque and speed limits and the paper's peak torques."""
    reg = data["regulation_series"].select(CONTROLLERS)
    paper = paper_values(data["claims"], FIGURES["fig04_torques_speeds"].paper)
    return fig04_torques_speeds(reg.t_s, reg.tau_Nm, np.rad2deg(reg.qdot_rad_s), cfg["plant"]["tau_max_Nm"],
                                cfg["calibration"]["limits"]["qdot_dps"],
                                setpoint_deg=cfg["regulation"]["setpoint_deg"], paper_peaks=paper)
