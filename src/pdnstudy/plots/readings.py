"""Figures of the reading space (``pdnstudy.readings``), as pure functions returning ``Figure``.

* :func:`specification_curve`: the result verdicts of every claim under every reading, readings
  sorted by how many claims they reproduce (a specification curve, Simonsohn et al. 2020), the
  count per reading on top, the default and the best-fitting reading marked;
* :func:`axis_effects`: for each axis value, the number of reproduced claims of the
  one-at-a-time reading (the default with only that axis changed) and the spread over every
  reading that takes that value.

Object-oriented Matplotlib only (no pyplot, no global state, Agg-safe); the caller saves.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from matplotlib.colors import BoundaryNorm, ListedColormap
from matplotlib.figure import Figure
from matplotlib.patches import Patch

from ..readings import DEFAULT_READING_ID, RESULT_VERDICTS, VERDICT_RANK, axis_ids
from .style import VERDICT_COLORS

__all__ = ["VERDICT_COLORS", "axis_effects", "specification_curve"]

_MISSING = "#EEEEEE"


def specification_curve(matrix: pd.DataFrame, *, default_id: str = DEFAULT_READING_ID, best_id: str | None = None,
                        title: str | None = None) -> Figure:
    """Verdicts by claim x reading (``matrix`` from ``readings.verdict_matrix``).

    Readings (columns) are sorted by their number of reproduced claims, ascending, ties by
    column order; claims (rows) by the fraction of readings reproducing them, most robust on top.
    Returns a two-panel figure: reproduced count per reading (top), verdict raster (bottom).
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

    height = min(2.0 + 0.09 * len(rows), 16.0)
    fig = Figure(figsize=(7.2, height), layout="constrained")
    top, bottom = fig.subplots(2, 1, sharex=True, gridspec_kw={"height_ratios": [1, 4]})
    x = np.arange(len(cols))
    y = np.array([n_rep[c] for c in cols])
    top.plot(x, y, "o", ms=3, color="0.3")
    for rid, style in ((default_id, {"color": "#000000", "marker": "s", "label": f"default ({default_id})"}),
                       (best_id, {"color": "#009E73", "marker": "D", "label": f"best fit ({best_id})"})):
        if rid is not None and rid in cols:
            i = cols.index(rid)
            top.plot([i], [y[i]], ls="none", ms=6, gid=f"reading_{rid}", **style)
            bottom.axvline(i, color=style["color"], lw=0.8)
    top.set_ylabel("reproduced\n[claims]")
    top.legend(loc="upper left", fontsize="small", frameon=False)
    bottom.imshow(codes, aspect="auto", interpolation="nearest", cmap=cmap, norm=norm)
    bottom.set_yticks(np.arange(len(rows)), labels=rows, fontsize=max(3.0, min(7.0, 400.0 / max(len(rows), 1))))
    bottom.set_xlabel(f"reading (sorted by reproduced claims; {len(cols)} readings)")
    bottom.set_xticks([])
    handles = [Patch(facecolor=VERDICT_COLORS[v], label=v) for v in RESULT_VERDICTS]
    fig.legend(handles=handles, loc="outside lower center", ncol=len(handles), frameon=False, fontsize="small")
    fig.suptitle(title or "Verdicts of the result claims across the reading space")
    return fig


def axis_effects(space: dict, table: pd.DataFrame, *, default_id: str = DEFAULT_READING_ID,
                 count: str = "n_reproduced", title: str | None = None) -> Figure:
    """Each axis's effect on ``count`` (a column of ``readings.readings_table``).

    One row per (axis, value): a box of ``count`` over every reading with that value, a diamond
    at the one-at-a-time reading (the default with only this axis at this value; the default
    itself for the first value) and a vertical line at the default's count.
    """
    if default_id not in set(table["reading_id"]):
        raise ValueError(f"the readings table has no default reading {default_id!r}")
    default_row = table.set_index("reading_id").loc[default_id]
    others = axis_ids(space)
    labels, data, oat = [], [], []
    for axis in space["axes"]:
        aid = axis["id"]
        for v in axis["values"]:
            labels.append(f"{aid} = {v['id']}")
            data.append(table.loc[table[aid] == v["id"], count].to_numpy(float))
            is_oat = (table[aid] == v["id"]) & np.all(
                [table[o] == default_row[o] for o in others if o != aid], axis=0)
            hit = table.loc[is_oat, count]
            oat.append(float(hit.iloc[0]) if len(hit) else np.nan)
    fig = Figure(figsize=(7.2, 1.0 + 0.2 * len(labels)), layout="constrained")
    ax = fig.subplots()
    pos = np.arange(len(labels))[::-1]
    keep = [i for i, d in enumerate(data) if d.size]
    if keep:
        ax.boxplot([data[i] for i in keep], positions=pos[keep], orientation="horizontal", widths=0.6, showfliers=True,
                   flierprops={"markersize": 2}, medianprops={"color": "#0072B2"})
    ax.plot(oat, pos, "D", color="#D55E00", ms=4, ls="none", label="one axis changed from the default",
            gid="one_at_a_time")
    ax.axvline(float(default_row[count]), color="0.2", lw=0.8, ls="--", label=f"default ({default_row[count]:g})")
    ax.set_yticks(pos, labels=labels, fontsize="x-small")
    ax.set_xlabel(f"{count.replace('n_', '').replace('_', ' ')} result claims [count]")
    fig.legend(loc="outside lower center", ncol=2, frameon=False, fontsize="small")
    fig.suptitle(title or "Effect of each axis of the reading space")
    return fig
