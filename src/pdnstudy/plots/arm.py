"""Fig. 1a (the arm), Fig. 1b (the desired positions in the workspace) and Fig. 2 (the gain maps)."""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Arc, Circle, FancyArrowPatch, Patch, Rectangle

from pdnstudy.dynamics.model import forward_kinematics
from pdnstudy.plots.style import DEG, HELDOUT_STYLE, TRAIN_STYLE, new_figure, num


def _arc(ax, center, radius, a0_deg, a1_deg, color="0.15"):
    """An angle arc from ``a0`` to ``a1`` (deg from +x, counter-clockwise positive), arrowhead at ``a1``."""
    cx, cy = center
    ax.add_patch(Arc(center, 2 * radius, 2 * radius, theta1=min(a0_deg, a1_deg), theta2=max(a0_deg, a1_deg),
                     color=color, linewidth=1.1))
    th = np.deg2rad(np.linspace(a0_deg, a1_deg, 60))
    p_end = (cx + radius * np.cos(th[-1]), cy + radius * np.sin(th[-1]))
    p_before = (cx + radius * np.cos(th[-5]), cy + radius * np.sin(th[-5]))
    ax.add_patch(FancyArrowPatch(p_before, p_end, arrowstyle="-|>", mutation_scale=10, color=color,
                                 linewidth=0, shrinkA=0, shrinkB=0, zorder=4))


def fig01a_arm(q_deg, l_m, *, title="(a) Two-DOF manipulator diagram") -> Figure:
    """Fig. 1a: the arm at ``q_deg``; q1 from the downward vertical, q2 relative to link 1, y up."""
    q_deg = np.asarray(q_deg, float)
    l1, l2 = (float(v) for v in l_m)
    reach = l1 + l2
    q = np.deg2rad(q_deg)
    elbow = np.array([l1 * np.sin(q[0]), -l1 * np.cos(q[0])])
    tip = forward_kinematics(q, l1, l2)
    a1 = q_deg[0] - 90.0             # direction of link 1 from +x (deg)
    a2 = q_deg[0] + q_deg[1] - 90.0  # direction of link 2
    u = lambda a: np.array([np.cos(np.deg2rad(a)), np.sin(np.deg2rad(a))])  # noqa: E731

    fig = new_figure(3.9, 5.4)
    ax = fig.add_subplot()
    # base: a fixed mount above the shoulder
    s = reach / 0.9
    ax.add_patch(Rectangle((-0.09 * s, 0.035 * s), 0.18 * s, 0.045 * s, facecolor="0.88", edgecolor="0.2",
                           hatch="////", linewidth=0.8))
    ax.plot([0, 0], [0, 0.035 * s], color="0.2", linewidth=2.5)
    ax.text(0.11 * s, 0.055 * s, "base", ha="left", va="center", fontsize=8)
    # references: the downward vertical at the shoulder, link 1 produced beyond the elbow
    ax.plot([0, 0], [0, -0.3 * reach], color="0.45", linestyle="--", linewidth=0.9)
    ext = elbow + 0.22 * reach * u(a1)
    ax.plot([elbow[0], ext[0]], [elbow[1], ext[1]], color="0.45", linestyle="--", linewidth=0.9)
    # links, joints, end effector
    ax.plot([0, elbow[0]], [0, elbow[1]], color="#0072B2", linewidth=6, solid_capstyle="round", zorder=3)
    ax.plot([elbow[0], tip[0]], [elbow[1], tip[1]], color="#56B4E9", linewidth=5, solid_capstyle="round",
            zorder=3)
    for p, r in ((np.zeros(2), 0.022 * s), (elbow, 0.018 * s)):
        ax.add_patch(Circle(p, r, facecolor="white", edgecolor="black", linewidth=1.3, zorder=4))
    ax.plot(*tip, marker="o", markersize=5, color="black", zorder=5)
    ax.annotate(f"end effector\n(x, y) = ({num(tip[0], '.2f')}, {num(tip[1], '.2f')}) m", tip, xytext=(6, 8),
                textcoords="offset points", fontsize=8, ha="left", va="bottom")
    # link labels, upright along each link, on the side away from that joint's angle arc
    for a, b, text, away, at in ((np.zeros(2), elbow, f"$l_1$ = {l1:.2f} m", u(0.5 * (a1 - 90.0)), 0.5),
                                 (elbow, tip, f"$l_2$ = {l2:.2f} m", u(0.5 * (a1 + a2)), 0.62)):
        d = (b - a) / np.linalg.norm(b - a)
        n = np.array([-d[1], d[0]])
        if n @ away > 0:
            n = -n
        m = a + at * (b - a) + 0.055 * s * n
        angle = (np.rad2deg(np.arctan2(d[1], d[0])) + 90.0) % 180.0 - 90.0
        ax.text(*m, text, ha="center", va="center", fontsize=9, rotation=angle, rotation_mode="anchor")
    # joint angles
    _arc(ax, (0, 0), 0.17 * s, -90.0, a1)
    lab1 = u(0.5 * (-90.0 + a1))
    ax.annotate(f"$q_1$ = {num(q_deg[0])}°", 0.17 * s * lab1, xytext=(0.06 * s, -0.2 * s), fontsize=10,
                ha="left", va="center", arrowprops={"arrowstyle": "-", "color": "0.4", "linewidth": 0.6})
    _arc(ax, tuple(elbow), 0.09 * s, a1, a2)
    mid2 = u(0.5 * (a1 + a2))
    ax.text(*(elbow + 0.15 * s * mid2), f"$q_2$ = {num(q_deg[1])}°", fontsize=10, ha="center", va="center")
    # gravity
    gx = 0.55 * reach
    ax.add_patch(FancyArrowPatch((gx, 0.0), (gx, -0.18 * s), arrowstyle="-|>", mutation_scale=14, color="black",
                                 linewidth=1.4))
    ax.text(gx + 0.025 * s, -0.09 * s, "$g$", fontsize=12, va="center")
    ax.text(-0.1 * s, 0.0, "shoulder (origin)", ha="right", va="center", fontsize=8)
    ax.set_xlim(-0.58 * reach, 0.72 * reach)
    ax.set_ylim(-0.68 * reach, 0.12 * reach)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(f"{title} at $q$ = ({num(q_deg[0])}°, {num(q_deg[1])}°)")
    return fig


def fig01b_workspace(points_df, owl_xy, l_m, setpoints_deg, *,
                     title="(b) Desired positions in the workspace for RBF training") -> Figure:
    """Fig. 1b: the 100 desired positions (training vs held-out), reach, owl path and Monte Carlo set-points."""
    l1, l2 = (float(v) for v in l_m)
    reach = l1 + l2
    fig = new_figure(5.0, 6.4)
    ax = fig.add_subplot()
    th = np.linspace(0, 2 * np.pi, 721)
    cx, cy = reach * np.cos(th), reach * np.sin(th)
    lower = cy <= 0
    ax.plot(np.where(lower, np.nan, cx), np.where(lower, np.nan, cy), color="0.6", linewidth=0.8, linestyle="--")
    ax.plot(np.where(lower, cx, np.nan), np.where(lower, cy, np.nan), color="0.25", linewidth=1.6,
            label=f"reach $l_1 + l_2$ = {reach:.2f} m (lower half)")
    if abs(l1 - l2) > 1e-9:
        r0 = abs(l1 - l2)
        ax.plot(r0 * np.cos(th), r0 * np.sin(th), color="0.25", linewidth=1.0, label=f"inner reach {r0:.2f} m")
    owl = np.asarray(owl_xy, float)
    if owl.size:
        closed = np.vstack([owl, owl[:1]])
        ax.plot(closed[:, 0], closed[:, 1], color="0.55", linewidth=0.8, alpha=0.7, label="owl path (Fig. 8a)")
    split = points_df["split"].astype(str).str.lower()
    train = points_df[split == "train"]
    held = points_df[split != "train"]
    ax.plot(train["x_m"], train["y_m"], linestyle="none", markersize=5, markeredgecolor="white",
            markeredgewidth=0.4, **TRAIN_STYLE, label=f"training centre ({len(train)})")
    ax.plot(held["x_m"], held["y_m"], linestyle="none", markersize=5.5, markeredgecolor="white",
            markeredgewidth=0.4, **HELDOUT_STYLE, label=f"held-out ({len(held)})")
    sp = np.asarray(setpoints_deg, float).reshape(-1, 2)
    sxy = forward_kinematics(np.deg2rad(sp), l1, l2)
    ax.plot(sxy[:, 0], sxy[:, 1], linestyle="none", marker="*", markersize=13, color="black",
            markeredgecolor="white", markeredgewidth=0.6, zorder=5, label="Monte Carlo set-points")
    # set-point labels in the empty band right of the points, with leader lines, spread vertically
    x_lab = max(float(points_df["x_m"].max()), float(sxy[:, 0].max())) + 0.05 * reach
    order = np.argsort(-sxy[:, 1])
    y_lab = np.linspace(0.0, -0.5 * reach, max(len(sp), 2))[: len(sp)] - 0.05 * reach
    for k, i in enumerate(order):
        ax.annotate(f"({num(sp[i, 0])}°, {num(sp[i, 1])}°)", sxy[i], xytext=(x_lab, y_lab[k]), fontsize=8,
                    va="center", ha="left", arrowprops={"arrowstyle": "-", "color": "0.3", "linewidth": 0.6,
                                                        "shrinkB": 5})
    ax.plot(0, 0, marker="+", markersize=10, color="black", linestyle="none", label="shoulder (origin)")
    ax.set_aspect("equal")
    ax.set_xlim(-1.05 * reach, 1.05 * reach)
    ax.set_ylim(-1.05 * reach, 0.3 * reach)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(title)
    fig.legend(loc="outside lower center", ncol=3)
    return fig


# --- Fig. 2 -------------------------------------------------------------------

def fig02_gains(net, q1_range, q2_range, centers_deg, floor, *, n=201,
                title="Interpolation of $k_{p1}(q_{d1}, q_{d2})$ and $k_{p2}(q_{d1}, q_{d2})$") -> Figure:
    """Fig. 2: the gain maps used by PDN (eq. 9 clamped at ``floor``) over the joint box.

    ``net`` needs ``raw(q_des_deg) -> (..., 2)`` (``rbf.GainNetwork``). The region
    where the raw interpolant falls below the floor is hatched and outlined.
    """
    floor = np.broadcast_to(np.asarray(floor, float), (2,))
    g1, g2 = np.meshgrid(np.linspace(*q1_range, n), np.linspace(*q2_range, n), indexing="xy")
    raw = np.asarray(net.raw(np.stack([g1, g2], -1)), float)
    fig = new_figure(3.9)
    axes = fig.subplots(1, 2)
    centers = np.asarray(centers_deg, float).reshape(-1, 2)
    any_floor = False
    for i, ax in enumerate(axes):
        k = np.maximum(raw[..., i], floor[i])
        cs = ax.contourf(g1, g2, k, levels=14)
        cb = fig.colorbar(cs, ax=ax, shrink=0.95, pad=0.02)
        cb.set_label(f"$k_{{p{i + 1}}}$ [N m/rad]")
        below = raw[..., i] < floor[i]
        if below.any():
            any_floor = True
            hatched = ax.contourf(g1, g2, raw[..., i], levels=[np.nanmin(raw[..., i]) - 1.0, floor[i]],
                                  colors="none", hatches=["////"])
            hatched.set_hatchcolor("white")
            ax.contour(g1, g2, raw[..., i], levels=[floor[i]], colors="#D55E00", linewidths=1.0)
        ax.plot(centers[:, 0], centers[:, 1], linestyle="none", marker="o", markersize=3.2, color="white",
                markeredgecolor="black", markeredgewidth=0.6, clip_on=False, zorder=5)
        ax.set_xlabel(f"$q_{{d1}}$ [{DEG}]")
        ax.set_ylabel(f"$q_{{d2}}$ [{DEG}]")
        ax.set_title(f"({'ab'[i]}) $k_{{p{i + 1}}}(q_{{d1}}, q_{{d2}})$, σ = {float(net.sigma_deg[i]):g}°"
                     if hasattr(net, "sigma_deg") else f"({'ab'[i]}) $k_{{p{i + 1}}}(q_{{d1}}, q_{{d2}})$")
        ax.grid(False)
    handles = [Line2D([], [], linestyle="none", marker="o", markersize=4, color="white", markeredgecolor="black",
                      label=f"RBF centres $C_j$ ({len(centers)})")]
    if any_floor:
        proxy = Patch(facecolor="0.35", edgecolor="#D55E00", hatch="////",
                      label=f"raw eq. (9) below the floor ({floor[0]:g}, {floor[1]:g} N m/rad): clamped")
        proxy.set_hatchcolor("white")
        handles.append(proxy)
    else:
        mins = raw.reshape(-1, 2).min(0)
        handles.append(Line2D([], [], linestyle="none", label=f"raw eq. (9) above the floor everywhere (min "
                                                               f"{mins[0]:.3g}, {mins[1]:.3g} N m/rad)"))
    fig.legend(handles=handles, loc="outside lower center", ncol=len(handles))
    fig.suptitle(title)
    return fig


# --- from the pipeline's loaded inputs (pdnstudy.plots.figures names them) ---------------------------

def build_fig01a_arm(data: dict, cfg: dict) -> Figure:
    """Fig. 1a at the regulation set-point."""
    return fig01a_arm(cfg["regulation"]["setpoint_deg"], cfg["plant"]["l_m"])


def build_fig01b_workspace(data: dict, cfg: dict) -> Figure:
    """Fig. 1b from the workspace points and the owl, with the Monte Carlo set-points."""
    owl_xy = data["owl"][["x_m", "y_m"]].to_numpy(float)
    return fig01b_workspace(data["points"], owl_xy, cfg["plant"]["l_m"], cfg["montecarlo"]["setpoints_deg"])


def build_fig02_gains(data: dict, cfg: dict) -> Figure:
    """Fig. 2 from the fitted network over the studied joint box."""
    net, ws = data["network"], cfg["workspace"]
    return fig02_gains(net, ws["q1_range_deg"], ws["q2_range_deg"], net.centers_deg, cfg["rbf"]["kp_floor"])
