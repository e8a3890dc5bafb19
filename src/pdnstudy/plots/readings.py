"""Figures of the reading space (``pdnstudy.readings``), as pure functions returning ``Figure``.

* :func:`specification_curve`: the result verdicts of every claim under every reading, readings
  sorted by how many claims they reproduce (a specification curve, Simonsohn et al. 2020), the
  count per reading on top, the default and the best-fitting reading marked;
* :func:`axis_effects`: an axis x claim-family heatmap of the share of each family's distance to the
  paper (minus its log-likelihood) that each axis explains over the admissible grid readings.

Object-oriented Matplotlib only (no pyplot, no global state, Agg-safe); the caller saves.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from matplotlib.colors import BoundaryNorm, ListedColormap
from matplotlib.figure import Figure
from matplotlib.patches import Patch

from pdnstudy.plots.style import VERDICT_COLORS
from pdnstudy.readings import DEFAULT_READING_ID, RESULT_VERDICTS, VERDICT_RANK

__all__ = ["VERDICT_COLORS", "axis_effects", "specification_curve"]

_MISSING = "#EEEEEE"


def specification_curve(matrix: pd.DataFrame, *, default_id: str = DEFAULT_READING_ID, best_id: str | None = None,
                        readings: pd.DataFrame | None = None, space: dict | None = None,
                        title: str | None = None) -> Figure:
    """Verdicts by claim x reading (``matrix`` from ``readings.verdict_matrix``).

    Readings (columns) are sorted by their number of reproduced claims, ascending, ties by
    column order; claims (rows) by the fraction of readings reproducing them, most robust on top.
    Panels: reproduced count per reading (top; with ``readings``, the ``readings_table``, inadmissible
    readings hollow), the verdict raster, and with ``space`` a dashboard of each reading's axis values
    under the curve (the default's value light, any other value dark, a contradicted one red).
    """
    if matrix.empty:
        raise ValueError("the verdict matrix is empty")
    n_rep = (matrix == "reproduced").sum(axis=0)
    cols = sorted(matrix.columns, key=lambda c: (n_rep[c], list(matrix.columns).index(c)))
    frac = (matrix == "reproduced").mean(axis=1)
    rank = matrix.apply(lambda col: col.map(VERDICT_RANK)).mean(axis=1)
    rows = sorted(matrix.index, key=lambda r: (-frac[r], -rank[r], list(matrix.index).index(r)))
    m = matrix.loc[rows, cols]
    codes = np.full(m.shape, len(RESULT_VERDICTS), dtype=float)
    for i, v in enumerate(RESULT_VERDICTS):
        codes[(m == v).to_numpy()] = i
    cmap = ListedColormap([VERDICT_COLORS[v] for v in RESULT_VERDICTS] + [_MISSING])
    norm = BoundaryNorm(np.arange(len(RESULT_VERDICTS) + 2) - 0.5, cmap.N)
    dash = space is not None and readings is not None
    n_axes = len(space["axes"]) if dash else 0
    height = min(2.0 + 0.09 * len(rows) + 0.1 * n_axes, 18.0)
    fig = Figure(figsize=(7.2, height), layout="constrained")
    ratios = [1, 4] + ([max(1, n_axes * 4 // max(len(rows), 1) + 1)] if dash else [])
    panels = fig.subplots(len(ratios), 1, sharex=True, gridspec_kw={"height_ratios": ratios})
    top, bottom = panels[0], panels[1]
    x = np.arange(len(cols))
    y = np.array([n_rep[c] for c in cols])
    ok = np.ones(len(cols), bool)
    if readings is not None and "admissible" in readings.columns:
        adm = readings.set_index("reading_id")["admissible"].astype(bool)
        ok = np.array([bool(adm.get(c, True)) for c in cols])
    top.plot(x[ok], y[ok], "o", ms=3, color="0.3", ls="none", label="admissible")
    top.plot(x[~ok], y[~ok], "o", ms=3, mfc="none", color="0.55", ls="none", label="refuted or misreport")
    for rid, style in ((default_id, {"color": "#000000", "marker": "s", "label": f"default ({default_id})"}),
                       (best_id, {"color": "#009E73", "marker": "D", "label": f"best fit ({best_id})"})):
        if rid is not None and rid in cols:
            i = cols.index(rid)
            top.plot([i], [y[i]], ls="none", ms=6, gid=f"reading_{rid}", **style)
            bottom.axvline(i, color=style["color"], lw=0.8)
    top.set_ylabel("reproduced\n[claims]")
    top.legend(loc="upper left", fontsize="x-small", frameon=False, ncol=2)
    bottom.imshow(codes, aspect="auto", interpolation="nearest", cmap=cmap, norm=norm)
    bottom.set_yticks(np.arange(len(rows)), labels=rows, fontsize=max(3.0, min(7.0, 400.0 / max(len(rows), 1))))
    bottom.set_xticks([])
    last = bottom
    if dash:
        last = panels[2]
        table = readings.set_index("reading_id")
        grid = np.zeros((n_axes, len(cols)))
        for a_i, axis in enumerate(space["axes"]):
            text = {v["id"]: v.get("text") for v in axis["values"]}
            first = axis["values"][0]["id"]
            for c_i, c in enumerate(cols):
                v = table.at[c, axis["id"]] if c in table.index else first
                grid[a_i, c_i] = 0 if v == first else 2 if text.get(v) == "contradicts" else 1
        last.imshow(grid, aspect="auto", interpolation="nearest",
                    cmap=ListedColormap(["#F0F0F0", "#4D4D4D", "#D55E00"]), norm=BoundaryNorm([-0.5, 0.5, 1.5, 2.5], 3))
        last.set_yticks(np.arange(n_axes), labels=[a["id"] for a in space["axes"]], fontsize="xx-small")
        last.set_xticks([])
    last.set_xlabel(f"reading (sorted by reproduced claims; {len(cols)} readings)")
    handles = [Patch(facecolor=VERDICT_COLORS[v], label=v) for v in RESULT_VERDICTS]
    if dash:
        handles += [Patch(facecolor="#4D4D4D", label="axis off default"),
                    Patch(facecolor="#D55E00", label="contradicted value")]
    fig.legend(handles=handles, loc="outside lower center", ncol=min(len(handles), 4), frameon=False,
               fontsize="small")
    fig.suptitle(title or "Verdicts of the result claims across the reading space")
    return fig


def axis_effects(influence: pd.DataFrame, families: pd.DataFrame, *, title: str | None = None) -> Figure:
    """Axis x claim-family influence heatmap: ``eta2`` of ``readings.family_table``'s ``axis_influence``
    (the share of the variance of a family's minus log-likelihood over the admissible grid readings that an axis
    explains), families grouped by experiment (``families``, its ``family_robustness``); families without
    variance are left out."""
    if influence.empty:
        raise ValueError("the axis influence table is empty")
    wide = influence.pivot(index="family", columns="axis", values="eta2")
    order = [f for f in families["family"] if f in wide.index and wide.loc[f].notna().any()]
    axes = list(dict.fromkeys(influence["axis"]))
    fig = Figure(figsize=(7.2, 1.6 + 0.16 * len(order)), layout="constrained")
    ax = fig.subplots()
    if not order:   # a design too small for any family's distance to vary (e.g. the .test config)
        ax.text(0.5, 0.5, "no family's likelihood varies over the admissible grid readings", ha="center",
                va="center", transform=ax.transAxes)
        ax.set_axis_off()
        fig.suptitle(title or "Which axis moves which claim family (admissible grid readings)")
        return fig
    w = wide.loc[order, axes].to_numpy(float)
    im = ax.imshow(np.nan_to_num(w, nan=0.0), aspect="auto", interpolation="nearest", cmap="viridis", vmin=0, vmax=1)
    ax.set_xticks(np.arange(len(axes)), labels=axes, rotation=70, ha="right", fontsize="xx-small")
    ax.set_yticks(np.arange(len(order)), labels=order, fontsize=max(3.0, min(7.0, 300.0 / len(order))))
    fig.colorbar(im, ax=ax, label="share of the family's log-likelihood variance (eta^2)", shrink=0.6)
    fig.suptitle(title or "Which axis moves which claim family (admissible grid readings)")
    return fig
