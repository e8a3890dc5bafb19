"""The paper's figures (Fig. 1-8) as pure functions returning ``matplotlib.figure.Figure``.

Conventions:

* Object-oriented Matplotlib only (``matplotlib.figure.Figure``); no pyplot and
  no global state. Each function reads arrays/DataFrames, never files, and
  draws with whatever rcParams are active: the workflow wraps the calls in
  ``matplotlib.style.context("workflow/report/pdnstudy.mplstyle")``.
* Series arrays are ``(K+1, C, 2)``: sample, controller (in ``controllers``
  order, by default ``experiments.CONTROLLERS``), joint. Errors are
  ``q̃ = q_d − q`` in degrees, speeds in deg/s, torques in N m.
* Every controller has a fixed colour (Okabe–Ito) *and* line style
  (PD solid, Tanh dashed, PDN dotted), so the figures survive grayscale.
* Units go in square brackets on every quantitative axis label: ``t [s]``.
* Every artist that shows a value printed in the paper has ``gid="paper"``
  (hatched bars, median and peak markers, the Fig. 7 dip box), so tests and
  readers can find them. Paper values are only drawn, never computed with.
* Figure-level legends sit below the panels (the suptitle owns the top), so
  no legend covers data.
* ``save`` settles and freezes the constrained layout, then writes
  ``<stem>.png`` and ``<stem>.pdf`` atomically with the timestamp/software
  metadata removed, so the same figure gives the same bytes.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Arc, Circle, FancyArrowPatch, Patch, Rectangle

from .experiments import CONTROLLERS
from .io import atomic_path
from .model import forward_kinematics

# Okabe–Ito: blue, vermillion, bluish green (first three colours of the style's cycle).
CONTROLLER_STYLE = {
    "PD": {"color": "#0072B2", "linestyle": "-"},
    "Tanh": {"color": "#D55E00", "linestyle": "--"},
    "PDN": {"color": "#009E73", "linestyle": ":"},
}
JOINT_STYLE = {
    0: {"color": "#000000", "linestyle": "-"},
    1: {"color": "#CC79A7", "linestyle": "--"},
}
LIMIT_STYLE = {"color": "0.45", "linestyle": "-.", "linewidth": 0.9}
PAPER_LABEL = "paper (Muñiz-Montero et al., 2025)"
OURS_LABEL = "this reproduction"
PAPER_GID = "paper"
TRAIN_STYLE = {"marker": "o", "color": "#0072B2"}    # Fig. 1b: marker shape and colour both differ
HELDOUT_STYLE = {"marker": "^", "color": "#E69F00"}
DEG = "deg"
_TWO_COLUMN_IN = 7.2


# --- helpers ----------------------------------------------------------------

def _figure(height_in: float, width_in: float = _TWO_COLUMN_IN) -> Figure:
    return Figure(figsize=(width_in, height_in), layout="constrained")


def controller_style(name: str) -> dict:
    """Colour, line style and label of one controller (unknown names get gray solid)."""
    return {**CONTROLLER_STYLE.get(name, {"color": "0.4", "linestyle": "-"}), "label": name}


def num(v, fmt="g") -> str:
    """A number with a typographic minus sign (as on Matplotlib's tick labels)."""
    return format(float(v), fmt).replace("-", "−")


def setpoint_text(setpoint_deg) -> str:
    """``q_d1 = −40°, q_d2 = 120°`` (mathtext)."""
    q1, q2 = (float(v) for v in setpoint_deg)
    return f"$q_{{d1}}$ = {num(q1)}°, $q_{{d2}}$ = {num(q2)}°"


def _check_series(name, arr, n_t, controllers):
    arr = np.asarray(arr, float)
    if arr.shape != (n_t, len(controllers), 2):
        raise ValueError(f"{name} must have shape ({n_t}, {len(controllers)}, 2), got {arr.shape}")
    return arr


def _controller_legend(fig: Figure, controllers, extra=(), ncol=None):
    """One legend for the whole figure, below the panels (it never covers data)."""
    handles = [Line2D([], [], **controller_style(c)) for c in controllers]
    handles += list(extra)
    fig.legend(handles=handles, loc="outside lower center", ncol=ncol or len(handles))


def _bar_legend_handles(with_paper: bool):
    hs = [Patch(facecolor="0.55", edgecolor="0.55", label=OURS_LABEL)]
    if with_paper:
        hs.append(Patch(facecolor="white", edgecolor="0.3", hatch="////", label=PAPER_LABEL))
    return hs


def pct_bars(ax, controllers, ours: dict, paper: dict | None, reference: str, ylabel: str) -> bool:
    """Bars of a quantity in % of ``reference``; the paper's % as hatched bars beside ours.

    ``paper`` maps controller -> percentage (or None). When the paper gives any
    value, its reference controller is drawn at 100 % (its definition).
    Returns whether paper bars were drawn.
    """
    paper = {c: v for c, v in (paper or {}).items() if v is not None and np.isfinite(float(v))}
    with_paper = bool(paper)
    if with_paper and reference not in paper:
        paper[reference] = 100.0
    x = np.arange(len(controllers), dtype=float)
    w = 0.38 if with_paper else 0.6
    off = w / 2 if with_paper else 0.0
    top = 100.0
    for i, c in enumerate(controllers):
        st = controller_style(c)
        v = float(ours[c])
        top = max(top, v)
        bars = ax.bar(x[i] - off, v, w, color=st["color"], edgecolor=st["color"])
        ax.bar_label(bars, fmt="%.1f", fontsize=6.5, padding=2, rotation=90)
        if c in paper:
            pv = float(paper[c])
            top = max(top, pv)
            pb = ax.bar(x[i] + off, pv, w, facecolor="white", edgecolor=st["color"], hatch="////",
                        linewidth=1.0, gid=PAPER_GID)
            for p in pb:
                p.set_gid(PAPER_GID)
            ax.bar_label(pb, fmt="%.1f", fontsize=6.5, padding=2, rotation=90, color="0.25")
    ax.axhline(100.0, color="0.3", linewidth=0.7, linestyle=(0, (1, 2)), zorder=0.5)
    ax.set_xticks(x, list(controllers))
    ax.set_ylim(0, top * 1.25)
    ax.set_ylabel(ylabel)
    ax.grid(axis="x", visible=False)
    return with_paper


def _zoom_inset(ax, t, curves, t0, t1, where: str, title: str, include_y=(), x0=0.48):
    """A zoom of ``curves`` (list of (y, kwargs) or (lo, hi, kwargs) bands) on ``t0 <= t <= t1``.

    ``where`` is ``"upper"`` or ``"lower"``: the inset sits right of ``x0`` (axes
    fraction) in that (empty) part, clear of the parent's tick labels. Returns the inset axes.
    """
    w = 0.98 - x0
    bounds = [x0, 0.55, w, 0.38] if where == "upper" else [x0, 0.15, w, 0.38]
    ins = ax.inset_axes(bounds)
    m = (t >= t0) & (t <= t1)
    lo, hi = np.inf, -np.inf
    for item in curves:
        if len(item) == 2:
            y, kw = item
            ins.plot(t[m], y[m], **kw)
            lo, hi = min(lo, np.nanmin(y[m])), max(hi, np.nanmax(y[m]))
        else:
            a, b, kw = item
            ins.fill_between(t[m], a[m], b[m], **kw)
            lo, hi = min(lo, np.nanmin(a[m])), max(hi, np.nanmax(b[m]))
    for y in include_y:
        lo, hi = min(lo, y), max(hi, y)
    pad = 0.08 * max(hi - lo, 1e-6)
    ins.set_xlim(t0, t1)
    ins.set_ylim(lo - pad, hi + pad)
    ins.tick_params(labelsize=6.5, length=2, pad=1)
    ins.set_title(title, fontsize=7, loc="right", pad=2)
    ins.set_facecolor("white")
    for s in ("top", "right"):
        ins.spines[s].set_visible(True)
    ins.grid(True, linewidth=0.4, alpha=0.4)
    return ins


def _time_xlim(ax, t, margin=0.015):
    """Time axis over the whole series, with a small left margin so values at t = 0 clear the spine."""
    span = float(t[-1] - t[0])
    ax.set_xlim(float(t[0]) - margin * span, float(t[-1]))


def _empty_side(y0: float) -> str:
    """Errors decay from ``y0`` to 0: the right half is empty below 0 if y0 < 0, above otherwise."""
    return "lower" if y0 < 0 else "upper"


# --- Fig. 1 -------------------------------------------------------------------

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

    fig = _figure(3.9, 5.4)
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
    fig = _figure(5.0, 6.4)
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

    ``net`` needs ``raw(qd_deg) -> (..., 2)`` (``rbf.GainNetwork``). The region
    where the raw interpolant falls below the floor is hatched and outlined.
    """
    floor = np.broadcast_to(np.asarray(floor, float), (2,))
    g1, g2 = np.meshgrid(np.linspace(*q1_range, n), np.linspace(*q2_range, n), indexing="xy")
    raw = np.asarray(net.raw(np.stack([g1, g2], -1)), float)
    fig = _figure(3.9)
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


# --- Fig. 3-4 -----------------------------------------------------------------

def fig03_regulation(t, err_deg, table_df, paper_pct, *, setpoint_deg=None, controllers=CONTROLLERS) -> Figure:
    """Fig. 3: (a) position errors q̃1, q̃2 vs t; (b) L2 in % of PDN, the paper's % beside ours."""
    t = np.asarray(t, float)
    err = _check_series("err_deg", err_deg, len(t), controllers)
    fig = _figure(4.4)
    axd = fig.subplot_mosaic([["e1", "bar"], ["e2", "bar"]], width_ratios=[2.1, 1.0])
    for j, key in enumerate(("e1", "e2")):
        ax = axd[key]
        for c_i, c in enumerate(controllers):
            ax.plot(t, err[:, c_i, j], **controller_style(c))
        ax.set_ylabel(rf"$\tilde{{q}}_{j + 1}$ [{DEG}]")
        _time_xlim(ax, t)
    axd["e1"].sharex(axd["e2"])
    axd["e1"].tick_params(labelbottom=False)
    axd["e2"].set_xlabel("t [s]")
    axd["e1"].set_title("(a) Position errors")
    ours = dict(zip(table_df["controller"], table_df["L2_pct_of_PDN"]))
    with_paper = pct_bars(axd["bar"], controllers, ours, paper_pct, "PDN", "$L_2$ [% of PDN]")
    axd["bar"].set_title("(b) Comparison of $L_2$ norms")
    _controller_legend(fig, controllers, _bar_legend_handles(with_paper))
    if setpoint_deg is not None:
        fig.suptitle(f"Responses for {setpoint_text(setpoint_deg)}")
    return fig


def fig04_torques_speeds(t, tau, qdot_dps, tau_max, qdot_max, *, setpoint_deg=None, paper_peaks=None,
                         controllers=CONTROLLERS) -> Figure:
    """Fig. 4: (a) torques with ±τ_max; (b) joint speeds with ±q̇_max.

    ``paper_peaks`` optionally maps ``"tau1"``/``"tau2"`` -> {controller: N m}:
    the paper's initial/peak torques, drawn as markers pointing at the t = 0 spike.
    """
    paper_peaks = paper_peaks or {}
    t = np.asarray(t, float)
    tau = _check_series("tau", tau, len(t), controllers)
    qdot = _check_series("qdot_dps", qdot_dps, len(t), controllers)
    tau_max = np.broadcast_to(np.asarray(tau_max, float), (2,))
    qdot_max = np.broadcast_to(np.asarray(qdot_max, float), (2,))
    fig = _figure(4.9)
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
            _time_xlim(ax, t)
        axes[1, col].set_xlabel("t [s]")
    axes[0, 0].set_title("(a) Torque responses")
    axes[0, 1].set_title("(b) Angular velocities")
    extra = [Line2D([], [], **LIMIT_STYLE, label="limits ±$\\tau_{max}$, ±$\\dot{q}_{max}$")]
    if any_paper:
        extra.append(Line2D([], [], marker="<", markersize=6.5, color="0.7", markeredgecolor="black",
                            markeredgewidth=0.6, linestyle="none", label="paper: initial/peak torque"))
    _controller_legend(fig, controllers, extra)
    if setpoint_deg is not None:
        fig.suptitle(f"Responses for {setpoint_text(setpoint_deg)}")
    return fig


# --- Fig. 5-6 -----------------------------------------------------------------

def fig05_montecarlo_bands(t, nominal_err_deg, mean_deg, sd_deg, *, controllers=CONTROLLERS, n_trials=None,
                           setpoint_deg=None, zoom_from_s=1.0) -> Figure:
    """Fig. 5: Monte Carlo mean ± 1 sd of q̃1, q̃2 per controller over the nominal response (black).

    A 2 x 3 grid (joints x controllers); each panel has an inset zoomed on
    ``t >= zoom_from_s`` where the bands are too thin to see at full scale.
    """
    t = np.asarray(t, float)
    nom = _check_series("nominal_err_deg", nominal_err_deg, len(t), controllers)
    mean = _check_series("mean_deg", mean_deg, len(t), controllers)
    sd = _check_series("sd_deg", sd_deg, len(t), controllers)
    fig = _figure(5.0)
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
            _time_xlim(ax, t)
            if zoom_from_s is not None and zoom_from_s < t1:
                _zoom_inset(ax, t, [band, mline, nline], zoom_from_s, t1, _empty_side(nom[0, c_i, j]),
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
    sp = f", {setpoint_text(setpoint_deg)}" if setpoint_deg is not None else ""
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
    fig = _figure(5.4)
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


# --- Fig. 7 -------------------------------------------------------------------

def fig07_disturbance(t, err_deg, pulse_start, pulse_end, *, controllers=CONTROLLERS, pulse_label=None,
                      title=None, zoom_s=(-0.3, 1.7), paper_q2_range_deg=None) -> Figure:
    """Fig. 7: q̃1 and q̃2 with the torque-pulse window shaded; insets zoom on the pulse.

    ``paper_q2_range_deg`` = (low, high) draws the paper's stated q̃2 excursion
    ("about −20 to −25 degrees") as a hatched box after the pulse (``gid="paper"``).
    """
    t = np.asarray(t, float)
    err = _check_series("err_deg", err_deg, len(t), controllers)
    fig = _figure(4.6)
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
        _time_xlim(ax, t)
        if zoom_s is not None:
            z0, z1 = max(t[0], pulse_start + zoom_s[0]), min(t[-1], pulse_end + zoom_s[1])
            extra_y = tuple(paper_q2_range_deg) if (j == 1 and paper_q2_range_deg is not None) else ()
            ins = _zoom_inset(ax, t, curves, z0, z1, _empty_side(err[0, 0, j]), "zoom on the pulse", extra_y,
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
    _controller_legend(fig, controllers, extra)
    if title:
        fig.suptitle(title)
    return fig


# --- Fig. 8 -------------------------------------------------------------------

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
    fig = _figure(9.0)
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
    for key, qd, name in (("c", qdot_tanh_dps, "Tanh"), ("d", qdot_pdn_dps, "PDN")):
        qd = np.asarray(qd, float)
        if qd.shape != (len(t), 2):
            raise ValueError(f"qdot_{name.lower()}_dps must have shape ({len(t)}, 2), got {qd.shape}")
        speeds[key] = qd
    peak = max(float(np.nanmax(np.abs(v))) for v in speeds.values())
    to_scale = peak >= limit_scale_fraction * float(qdot_max.min())
    y_max = 1.15 * (qdot_max.max() if to_scale else peak)
    for key, name in (("c", "Tanh"), ("d", "PDN")):
        ax, qd = axd[key], speeds[key]
        for j in range(2):
            ax.plot(t, qd[:, j], linewidth=0.7, **JOINT_STYLE[j])
            if to_scale:
                for sgn in (1, -1):
                    ax.axhline(sgn * qdot_max[j], color=JOINT_STYLE[j]["color"], linestyle="-.", linewidth=0.9,
                               alpha=0.8)
        if not to_scale:
            pk = np.nanmax(np.abs(qd), axis=0)
            ax.text(0.99, 0.97, "limits ±{:g}, ±{:g} deg/s: off scale\npeaks = {:.0f} %, {:.0f} % of them".format(
                        qdot_max[0], qdot_max[1], 100 * pk[0] / qdot_max[0], 100 * pk[1] / qdot_max[1]),
                    transform=ax.transAxes, ha="right", va="top", fontsize=7,
                    bbox={"boxstyle": "round,pad=0.2", "facecolor": "white", "edgecolor": "0.7", "alpha": 0.9})
        _time_xlim(ax, t)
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
               *_bar_legend_handles(wp1 or wp2),
               Line2D([], [], marker="o", markersize=5, color="#E69F00", linestyle="none", label="start")]
    fig.legend(handles=handles, loc="outside lower center", ncol=3)
    fig.suptitle('Point-to-point "owl" trajectory tracking')
    return fig


# --- output -------------------------------------------------------------------

def settle_layout(fig: Figure, max_iter: int = 6) -> Figure:
    """Run the layout engine until the axes stop moving, then freeze the layout.

    Constrained layout refines the previous draw's solution, so a figure drawn
    once and a figure drawn twice differ by a pixel here and there. Settling and
    freezing makes every later save of the figure byte-identical.
    """
    if fig.get_layout_engine() is None:
        return fig
    prev = None
    for _ in range(max_iter):
        fig.draw_without_rendering()
        pos = np.array([ax.get_position().bounds for ax in fig.axes])
        if prev is not None and pos.shape == prev.shape and np.allclose(pos, prev, rtol=0, atol=1e-9):
            break
        prev = pos
    fig.set_layout_engine("none")
    return fig


def save(fig: Figure, stem, *, dpi: int = 150) -> tuple[Path, Path]:
    """Write ``<stem>.png`` (``dpi`` ≥ 150) and ``<stem>.pdf`` with deterministic bytes.

    The layout is settled and frozen first (``settle_layout``); the PNG drops
    the ``Software`` text chunk and the PDF its ``CreationDate``, so saving the
    same figure twice gives identical files. Writes are atomic.
    """
    stem = Path(stem)
    png, pdf = stem.with_name(stem.name + ".png"), stem.with_name(stem.name + ".pdf")
    settle_layout(fig)
    with atomic_path(png) as tmp:
        fig.savefig(tmp, format="png", dpi=max(int(dpi), 150), metadata={"Software": None})
    with atomic_path(pdf) as tmp:
        fig.savefig(tmp, format="pdf", metadata={"CreationDate": None, "ModDate": None})
    return png, pdf
