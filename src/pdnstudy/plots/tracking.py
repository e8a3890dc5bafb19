"""Fig. 8: point-to-point tracking of the owl."""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from pdnstudy.dynamics.model import forward_kinematics
from pdnstudy.experiments.runs import CONTROLLERS
from pdnstudy.plots.figures import FIGURES, paper_values
from pdnstudy.plots.panels import bar_legend_handles, pct_bars, time_xlim
from pdnstudy.plots.style import CONTROLLER_STYLE, DEG, JOINT_STYLE, new_figure


def fig08_tracking(owl_xy, xy_tracked_pdn, t, qdot_tanh_dps, qdot_pdn_dps, qdot_max, tracking_df,
                   paper_l2_pct, paper_energy_pct, *, controllers=CONTROLLERS,
                   limit_scale_fraction=0.3) -> Figure:
    """Fig. 8: (a) ideal owl; (b) owl tracked with PDN; (c, d) joint speeds, Tanh and PDN;
    (e) L2 in % of PD; (f) energy in % of Tanh, the paper's % beside ours.

    The speed panels are drawn to the scale of the limits ±q̇_max when the peak
    speed reaches ``limit_scale_fraction`` of the smaller limit; otherwise to
    the data's scale, with the limits stated (and the peaks in % of them).
    """
    owl = np.asarray(owl_xy, float)
    trk = np.asarray(xy_tracked_pdn, float)
    t = np.asarray(t, float)
    qdot_max = np.broadcast_to(np.asarray(qdot_max, float), (2,))
    fig = new_figure(9.0)
    axd = fig.subplot_mosaic([["a", "b"], ["c", "d"], ["e", "f"]], height_ratios=[1.25, 1.0, 1.0])
    closed = np.vstack([owl, owl[:1]])
    pad = 0.1 * np.ptp(np.vstack([owl, trk]), axis=0).max()
    lo = np.minimum(owl.min(0), trk.min(0)) - pad
    hi = np.maximum(owl.max(0), trk.max(0)) + pad
    ax = axd["a"]
    ax.plot(closed[:, 0], closed[:, 1], color="black", linewidth=1.0)
    ax.plot(owl[:, 0], owl[:, 1], linestyle="none", marker=".", markersize=2.5, color="black")
    ax.plot(*owl[0], marker="o", markersize=5, color="#E69F00", linestyle="none", zorder=5)
    ax.set_title(f"(a) Ideal trajectory ({len(owl)} points)")
    ax = axd["b"]
    ax.plot(closed[:, 0], closed[:, 1], color="0.6", linewidth=2.5, alpha=0.5)
    ax.plot(trk[:, 0], trk[:, 1], color=CONTROLLER_STYLE["PDN"]["color"], linewidth=0.9)
    ax.plot(*owl[0], marker="o", markersize=5, color="#E69F00", linestyle="none", zorder=5)
    ax.set_title("(b) Trajectory with the PDN controller")
    for key in ("a", "b"):
        axd[key].set_xlim(lo[0], hi[0])
        axd[key].set_ylim(lo[1], hi[1])
        axd[key].set_aspect("equal")
        axd[key].set_xlabel("x [m]")
        axd[key].set_ylabel("y [m]")
    speeds = {}
    for key, speed, name in (("c", qdot_tanh_dps, "Tanh"), ("d", qdot_pdn_dps, "PDN")):
        speed = np.asarray(speed, float)
        if speed.shape != (len(t), 2):
            raise ValueError(f"qdot_{name.lower()}_dps must have shape ({len(t)}, 2), got {speed.shape}")
        speeds[key] = speed
    peak = max(float(np.nanmax(np.abs(v))) for v in speeds.values())
    to_scale = peak >= limit_scale_fraction * float(qdot_max.min())
    y_max = 1.15 * (qdot_max.max() if to_scale else peak)
    for key, name in (("c", "Tanh"), ("d", "PDN")):
        ax, speed = axd[key], speeds[key]
        for j in range(2):
            ax.plot(t, speed[:, j], linewidth=0.7, **JOINT_STYLE[j])
            if to_scale:
                for sgn in (1, -1):
                    ax.axhline(sgn * qdot_max[j], color=JOINT_STYLE[j]["color"], linestyle="-.", linewidth=0.9,
                               alpha=0.8)
        if not to_scale:
            pct = 100 * np.nanmax(np.abs(speed), axis=0) / qdot_max
            ax.text(0.99, 0.97, f"limits ±{qdot_max[0]:g}, ±{qdot_max[1]:g} deg/s: off scale\n"
                                f"peaks = {pct[0]:.0f} %, {pct[1]:.0f} % of them",
                    transform=ax.transAxes, ha="right", va="top", fontsize=7,
                    bbox={"boxstyle": "round,pad=0.2", "facecolor": "white", "edgecolor": "0.7", "alpha": 0.9})
        time_xlim(ax, t)
        ax.set_ylim(-y_max, 1.7 * y_max)  # headroom for the legend and the note
        speed_handles = [Line2D([], [], linewidth=1.0, **JOINT_STYLE[0], label="$\\dot{q}_1$"),
                         Line2D([], [], linewidth=1.0, **JOINT_STYLE[1], label="$\\dot{q}_2$")]
        if to_scale:
            speed_handles.append(Line2D([], [], color="0.4", linestyle="-.", label="±$\\dot{q}_{max}$"))
        ax.legend(handles=speed_handles, loc="upper left", ncol=1, borderaxespad=0.3)
        ax.set_xlabel("t [s]")
        ax.set_ylabel(f"$\\dot{{q}}$ [{DEG}/s]")
        ax.set_title(f"({key}) Actuator speed with the {name} controller")
    axd["d"].sharey(axd["c"])
    l2 = dict(zip(tracking_df["controller"], tracking_df["L2_pct_of_PD"]))
    en = dict(zip(tracking_df["controller"], tracking_df["energy_pct_of_Tanh"]))
    wp1 = pct_bars(axd["e"], controllers, l2, paper_l2_pct, "PD", "$L_2$ [% of PD]")
    wp2 = pct_bars(axd["f"], controllers, en, paper_energy_pct, "Tanh", "energy, eq. (20) [% of Tanh]")
    axd["e"].set_title("(e) Comparison of $L_2$ norms")
    axd["f"].set_title("(f) Comparison of energy consumption")
    # column-major fill: (ideal, tracked) (ours, paper) (start)
    handles = [Line2D([], [], color="black", label="ideal owl"),
               Line2D([], [], color=CONTROLLER_STYLE["PDN"]["color"], label="tracked, PDN"),
               *bar_legend_handles(wp1 or wp2),
               Line2D([], [], marker="o", markersize=5, color="#E69F00", linestyle="none", label="start")]
    fig.legend(handles=handles, loc="outside lower center", ncol=3)
    fig.suptitle('Point-to-point "owl" trajectory tracking')
    return fig


# --- from the pipeline's loaded inputs (pdnstudy.plots.figures names them) ---------------------------

def build_fig08_tracking(data: dict, cfg: dict) -> Figure:
    """Fig. 8 from the owl, the tracking series and table; the paper's percentages beside ours."""
    trk = data["tracking_series"].select(CONTROLLERS)
    i_pdn, i_tanh = CONTROLLERS.index("PDN"), CONTROLLERS.index("Tanh")
    xy_pdn = forward_kinematics(trk.q_rad[:, i_pdn], *cfg["plant"]["l_m"])
    qdot = np.rad2deg(trk.qdot_rad_s)
    paper = paper_values(data["claims"], FIGURES["fig08_tracking"].paper)
    return fig08_tracking(data["owl"][["x_m", "y_m"]].to_numpy(float), xy_pdn, trk.t_s, qdot[:, i_tanh],
                          qdot[:, i_pdn], cfg["calibration"]["limits"]["qdot_dps"], data["tracking_table"],
                          paper.get("L2", {}), paper.get("energy", {}))
