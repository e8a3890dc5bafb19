"""Axes helpers shared by the figure families: series checks, legends, % bars, zoom insets, time axes."""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from pdnstudy.plots.style import OURS_LABEL, PAPER_GID, PAPER_LABEL, controller_style


def check_series(name, arr, n_t, controllers):
    """``arr`` as floats, checked to be ``(n_t, len(controllers), 2)``: sample, controller, joint."""
    arr = np.asarray(arr, float)
    if arr.shape != (n_t, len(controllers), 2):
        raise ValueError(f"{name} must have shape ({n_t}, {len(controllers)}, 2), got {arr.shape}")
    return arr


def controller_legend(fig: Figure, controllers, extra=(), ncol=None):
    """One legend for the whole figure, below the panels (it never covers data)."""
    handles = [Line2D([], [], **controller_style(c)) for c in controllers]
    handles += list(extra)
    fig.legend(handles=handles, loc="outside lower center", ncol=ncol or len(handles))


def bar_legend_handles(with_paper: bool):
    """Legend patches for "ours" (filled) and, if drawn, "paper" (hatched) bars."""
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


def zoom_inset(ax, t, curves, t0, t1, where: str, title: str, include_y=(), x0=0.48):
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


def time_xlim(ax, t, margin=0.015):
    """Time axis over the whole series, with a small left margin so values at t = 0 clear the spine."""
    span = float(t[-1] - t[0])
    ax.set_xlim(float(t[0]) - margin * span, float(t[-1]))


def empty_side(y0: float) -> str:
    """Errors decay from ``y0`` to 0: the right half is empty below 0 if y0 < 0, above otherwise."""
    return "lower" if y0 < 0 else "upper"
