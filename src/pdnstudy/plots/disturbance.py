"""Fig. 7: rejection of a torque pulse."""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure
from matplotlib.patches import Patch, Rectangle

from pdnstudy.experiments.runs import CONTROLLERS
from pdnstudy.plots.figures import FIGURES, paper_range
from pdnstudy.plots.panels import check_series, controller_legend, empty_side, time_xlim, zoom_inset
from pdnstudy.plots.style import DEG, PAPER_GID, controller_style, new_figure, num, setpoint_mathtext


def fig07_disturbance(t, err_deg, pulse_start, pulse_end, *, controllers=CONTROLLERS, pulse_label=None,
                      title=None, zoom_s=(-0.3, 1.7), paper_q2_range_deg=None) -> Figure:
    """Fig. 7: q̃1 and q̃2 with the torque-pulse window shaded; insets zoom on the pulse.

    ``paper_q2_range_deg`` = (low, high) draws the paper's stated q̃2 excursion
    ("about −20 to −25 degrees") as a hatched box after the pulse (``gid="paper"``).
    """
    t = np.asarray(t, float)
    err = check_series("err_deg", err_deg, len(t), controllers)
    fig = new_figure(4.6)
    axes = fig.subplots(2, 1, sharex=True)
    pulse_kw = {"color": "#F0E442", "alpha": 0.55, "linewidth": 0}
    for j, ax in enumerate(axes):
        ax.axvspan(pulse_start, pulse_end, **pulse_kw)
        ax.axvline(pulse_start, color="#D55E00", linestyle="--", linewidth=0.8)
        curves = []
        for c_i, c in enumerate(controllers):
            st = controller_style(c)
            ax.plot(t, err[:, c_i, j], **st)
            curves.append((err[:, c_i, j], {k: v for k, v in st.items() if k != "label"}))
        ax.set_ylabel(rf"$\tilde{{q}}_{j + 1}$ [{DEG}]")
        time_xlim(ax, t)
        if zoom_s is not None:
            z0, z1 = max(t[0], pulse_start + zoom_s[0]), min(t[-1], pulse_end + zoom_s[1])
            extra_y = tuple(paper_q2_range_deg) if (j == 1 and paper_q2_range_deg is not None) else ()
            ins = zoom_inset(ax, t, curves, z0, z1, empty_side(err[0, 0, j]), "zoom on the pulse", extra_y,
                              x0=min(0.9, (pulse_end - t[0]) / (t[-1] - t[0]) + 0.06))
            ins.axvspan(pulse_start, pulse_end, **pulse_kw)
            ins.axvline(pulse_start, color="#D55E00", linestyle="--", linewidth=0.7)
            if extra_y:
                lo, hi = sorted(extra_y)
                for a in (ax, ins):
                    a.add_patch(Rectangle((pulse_end, lo), 0.5, hi - lo, facecolor="none", edgecolor="0.25",
                                          hatch="////", linewidth=0.8, gid=PAPER_GID, zorder=1))
                y0, y1 = ax.get_ylim()
                ax.set_ylim(min(y0, lo - 0.04 * (y1 - lo)), y1)
    axes[1].set_xlabel("t [s]")
    axes[0].set_title("(a) Joint 1 position error")
    axes[1].set_title("(b) Joint 2 position error")
    lab = pulse_label or f"torque pulse {pulse_start:g}–{pulse_end:g} s"
    extra = [Patch(**pulse_kw, label=lab)]
    if paper_q2_range_deg is not None:
        lo, hi = sorted(paper_q2_range_deg)
        extra.append(Patch(facecolor="none", edgecolor="0.25", hatch="////",
                           label=f"paper: $\\tilde{{q}}_2$ dip about {num(hi)} to {num(lo)}°"))
    controller_legend(fig, controllers, extra)
    if title:
        fig.suptitle(title)
    return fig


# --- from the pipeline's loaded inputs (pdnstudy.plots.figures names them) ---------------------------

def build_fig07_disturbance(data: dict, cfg: dict) -> Figure:
    """Fig. 7 from the disturbance series, with the pulse of the config and the paper's q̃2 dip."""
    d = cfg["disturbance"]
    dist = data["disturbance_series"].select(CONTROLLERS)
    return fig07_disturbance(
        dist.t_s, dist.err_deg, d["start_s"], d["start_s"] + d["duration_s"],
        pulse_label=f"{d['torque_Nm']:g} N m, {d['duration_s']:g} s pulse at joint {d['joint']}",
        title=f"Disturbance rejection, {setpoint_mathtext(d['setpoint_deg'])}",
        paper_q2_range_deg=paper_range(data["claims"], FIGURES["fig07_disturbance"].paper["q2_dip"]))
