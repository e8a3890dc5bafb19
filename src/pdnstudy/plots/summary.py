"""The audit at a glance: the verdict dashboard and the forest plot of the Monte Carlo medians.

* :func:`verdict_dashboard`: one row per claim family, grouped by experiment, with the default
  reading's verdict (a coloured cell), its cause when it is not reproduced, the share of admissible
  readings that reproduce it and how stable the verdict is over bootstrap or simulation seeds;
* :func:`forest`: the paper's medians against ours with their 95 % CIs, one panel per metric.

Pure functions over DataFrames returning ``Figure`` (object-oriented Matplotlib, no pyplot); the
rows are built from the pipeline's tables by ``pdnstudy.report.summary``. Verdict colours: ``VERDICT_COLORS``.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from matplotlib.figure import Figure
from matplotlib.patches import Patch

from pdnstudy.plots.style import OURS_LABEL, PAPER_GID, PAPER_LABEL, VERDICT_COLORS, new_figure

DASHBOARD_COLUMNS = ("experiment", "family", "verdict", "cause", "share_admissible", "seed_stability")
FOREST_COLUMNS = ("panel", "label", "paper", "paper_low", "paper_high", "ours", "ours_low", "ours_high", "verdict")
_ROW_IN = 0.19       # height of one family row
#: A family that repeats another one arithmetically (a pooled value equal to one set-point's): shown, not counted.
DUPLICATE = "duplicate"
_FAMILY_COLORS = {**VERDICT_COLORS, DUPLICATE: "#E5E5E5"}
_HEADER_IN = 0.26    # height of an experiment's header row


def _check(df: pd.DataFrame, columns, what: str) -> None:
    missing = [c for c in columns if c not in df.columns]
    if missing:
        raise ValueError(f"{what}: missing columns {missing}")
    if df.empty:
        raise ValueError(f"{what}: no rows")


def _bar(ax, y, share, color):
    """A bar of ``share`` (0..1) in row ``y`` of a share column, with its percentage; '—' for NaN."""
    if share is None or not np.isfinite(share):
        ax.text(0.5, y, "—", ha="center", va="center", fontsize=7, color="0.5")
        return
    ax.barh(y, share, height=0.62, color=color, edgecolor="none")
    ax.barh(y, 1.0, height=0.62, color="none", edgecolor="0.75", linewidth=0.5)
    ax.text(1.03, y, f"{100 * share:.0f} %", ha="left", va="center", fontsize=6.5)


def verdict_dashboard(families: pd.DataFrame, *, share_of: str = "readings", title: str | None = None) -> Figure:
    """The verdict of every claim family at a glance (``families``: ``DASHBOARD_COLUMNS``, one row per
    family, in the order to show; ``experiment`` groups consecutive rows under a header). The cause
    column shows the cause's category (its text up to the first colon); ``share_of`` names what the
    share column counts (e.g. "admissible readings")."""
    _check(families, DASHBOARD_COLUMNS, "verdict dashboard")
    rows = []  # (kind, payload): headers and families, top to bottom
    for experiment, group in families.groupby("experiment", sort=False):
        rows.append(("header", experiment))
        rows += [("family", r) for r in group.itertuples(index=False)]
    height = sum(_HEADER_IN if k == "header" else _ROW_IN for k, _ in rows) + 1.1
    fig = new_figure(height)
    grid = fig.add_gridspec(1, 4, width_ratios=[4.2, 2.3, 1.5, 1.5])
    ax_name, ax_cause, ax_share, ax_seed = (fig.add_subplot(grid[0, i]) for i in range(4))
    n = len(rows)
    for ax, head in zip((ax_name, ax_cause, ax_share, ax_seed),
                        ("claim family — default reading's verdict", "cause (when not reproduced)",
                         f"{share_of}\nthat reproduce it", "same verdict\nover seeds")):
        ax.set_ylim(n - 0.5, -0.5)
        ax.set_axis_off()
        ax.set_title(head, fontsize=7.5, loc="left", pad=4)
    ax_share.set_xlim(0, 1.35)
    ax_seed.set_xlim(0, 1.35)
    ax_name.set_xlim(0, 1)
    for y, (kind, payload) in enumerate(rows):
        if kind == "header":
            ax_name.text(0.0, y, str(payload), ha="left", va="center", fontsize=7.5, fontweight="bold")
            continue
        color = _FAMILY_COLORS.get(payload.verdict, "#FFFFFF")
        ax_name.add_patch(_cell(y, color))
        ax_name.text(0.085, y, str(payload.family), ha="left", va="center", fontsize=6.5)
        cause = "" if pd.isna(payload.cause) else str(payload.cause).split(":", 1)[0]
        if payload.verdict == DUPLICATE:
            cause = "repeats another family: not counted"
        ax_cause.text(0.0, y, cause, ha="left", va="center", fontsize=6.5, color="0.25")
        _bar(ax_share, y, _float(payload.share_admissible), VERDICT_COLORS["reproduced"])
        _bar(ax_seed, y, _float(payload.seed_stability), "0.55")
    counts = families["verdict"].value_counts()
    handles = [Patch(color=c, label=f"{v} ({counts.get(v, 0)})") for v, c in _FAMILY_COLORS.items()
               if counts.get(v, 0)]
    fig.legend(handles=handles, loc="outside lower center", ncols=3, fontsize=7, frameon=False)
    counted = int((families["verdict"] != DUPLICATE).sum())
    fig.suptitle(title or f"The paper's claims, {counted} families: verdicts of the default reading", fontsize=9)
    return fig


def _cell(y, color):
    from matplotlib.patches import Rectangle

    return Rectangle((0.0, y - 0.36), 0.07, 0.72, color=color, linewidth=0)


def _float(v) -> float:
    try:
        return float(v)
    except (TypeError, ValueError):
        return float("nan")


def forest(rows: pd.DataFrame, *, ci_pct: float, title: str | None = None) -> Figure:
    """The paper's values against ours with their intervals, one panel per ``panel`` value (a metric
    and its unit), one row per ``label``. The paper's points (open, ``gid='paper'``) and ours
    (filled, coloured by verdict); a NaN bound draws the point without its interval."""
    _check(rows, FOREST_COLUMNS, "forest plot")
    panels = list(dict.fromkeys(rows["panel"]))
    heights = [max(len(rows[rows["panel"] == p]), 1) for p in panels]
    fig = new_figure(0.3 * sum(heights) + 0.45 * len(panels) + 0.9)
    fig.get_layout_engine().set(w_pad=0.12)  # room for the row labels at any dpi (the default pad is a few px)
    grid = fig.add_gridspec(len(panels), 1, height_ratios=heights)
    for i, panel in enumerate(panels):
        ax = fig.add_subplot(grid[i, 0])
        part = rows[rows["panel"] == panel].reset_index(drop=True)
        y = np.arange(len(part))
        for j, r in part.iterrows():
            color = VERDICT_COLORS.get(r["verdict"], "0.4")
            _interval(ax, j - 0.14, r["paper"], r["paper_low"], r["paper_high"], "0.2",
                      dict(marker="o", mfc="white", mec="0.2"), gid=PAPER_GID)
            _interval(ax, j + 0.14, r["ours"], r["ours_low"], r["ours_high"], color,
                      dict(marker="s", mfc=color, mec=color))
        ax.set_yticks(y, part["label"], fontsize=7)
        ax.set_ylim(len(part) - 0.5, -0.5)
        ax.set_title(str(panel), fontsize=8, loc="left")
        ax.tick_params(axis="x", labelsize=7)
        ax.grid(axis="x", linewidth=0.4, alpha=0.5)
    handles = [Patch(facecolor="white", edgecolor="0.2", label=f"{PAPER_LABEL}, its CI where printed"),
               Patch(color=VERDICT_COLORS["reproduced"],
                     label=f"{OURS_LABEL} (colour: verdict), bootstrap {ci_pct:g} % CI")]
    fig.legend(handles=handles, loc="outside lower center", ncols=2, fontsize=7, frameon=False)
    fig.suptitle(title or "Monte Carlo medians: the paper's against ours", fontsize=9)
    return fig


def _interval(ax, y, value, low, high, color, marker, gid=None):
    if not np.isfinite(_float(value)):
        return
    if np.isfinite(_float(low)) and np.isfinite(_float(high)):
        ax.plot([low, high], [y, y], color=color, linewidth=1.2, gid=gid)
    ax.plot([value], [y], linestyle="none", markersize=4.5, gid=gid, **marker)


def build_dashboard_verdicts(data: dict, cfg: dict) -> Figure:
    """The dashboard from the claims audit and, when the reading space ran, its claim robustness."""
    from pdnstudy.report.summary import dashboard_families

    families = dashboard_families(data["audit"], data.get("claim_robustness"), data.get("seed_replicates"))
    return verdict_dashboard(families, share_of=families.attrs["share_of"])


def build_forest_montecarlo_medians(data: dict, cfg: dict) -> Figure:
    """The forest plot from the claims, the Monte Carlo summary table and the audit's verdicts."""
    from pdnstudy.report.summary import forest_rows

    rows = forest_rows(data["claims"], data["montecarlo_summary"], data["audit"],
                       cfg["montecarlo"]["setpoints_deg"])
    summary = data["montecarlo_summary"]
    n = int(summary.loc[summary["scenario"] != "pooled", "n"].max())
    n_sp = len(cfg["montecarlo"]["setpoints_deg"])
    return forest(rows, ci_pct=100 * cfg["statistics"]["ci_level"],
                  title=f"Monte Carlo medians: the paper's against ours\n({n} trials per controller and set-point; "
                        f"pooled: {n_sp} set-points)")


#: The verdicts the spread figure draws (the families the headline counts as decided).
SPREAD_VERDICTS = ("reproduced", "partly", "not reproduced")
MARGIN_CURVE_COLUMNS = ("factor", "family_verdict", "n_families")
DRAW_COUNT_COLUMNS = ("family_verdict", "study", "min", "max")


def verdict_spread(curve: pd.DataFrame, draws: pd.DataFrame, *, title: str | None = None) -> Figure:
    """How much the headline rests on the margins and on the draw: left, the result families per verdict
    with every relevance margin scaled by each factor (``curve``: ``pdnstudy.audit.evaluate.margin_curve``);
    right, each verdict's count in draw 0 (the study's) with its range over the Monte Carlo draws (``draws``:
    ``pdnstudy.audit.draws.count_range``)."""
    _check(curve, MARGIN_CURVE_COLUMNS, "margin curve")
    _check(draws, DRAW_COUNT_COLUMNS, "draw counts")
    fig = new_figure(2.6)
    left, right = fig.subplots(1, 2, gridspec_kw={"width_ratios": [1.4, 1.0]})
    for v in SPREAD_VERDICTS:
        part = curve[curve["family_verdict"] == v].sort_values("factor")
        left.plot(part["factor"], part["n_families"], marker="o", color=VERDICT_COLORS[v], label=v)
    factors = sorted(curve["factor"].unique())
    left.set_xscale("log")
    left.set_xticks(factors, [f"×{f:g}" for f in factors])
    left.minorticks_off()
    left.axvline(1.0, color="0.6", lw=0.8, ls=":")
    left.set_xlabel("every relevance margin (data/margins.yaml) scaled")
    left.set_ylabel("result families")
    left.set_ylim(bottom=0)
    left.legend(frameon=False, fontsize="small")
    d = draws.set_index("family_verdict").loc[list(SPREAD_VERDICTS)]
    y = range(len(d))
    right.barh(list(y), d["study"], color=[VERDICT_COLORS[v] for v in d.index], height=0.6)
    right.errorbar(d["study"], list(y), xerr=[d["study"] - d["min"], d["max"] - d["study"]], fmt="none",
                   ecolor="k", capsize=4, lw=1)
    right.set_yticks(list(y), list(d.index))
    right.invert_yaxis()
    right.set_xlim(left=0)
    right.set_xlabel("result families: draw 0 (bar), all draws (range)")
    fig.suptitle(title or "How much the verdicts rest on the margins and on the Monte Carlo draw")
    return fig


def build_verdict_spread(data: dict, cfg: dict) -> Figure:
    """The spread figure from the margin curve and the draws' count range (rule audit_draws)."""
    return verdict_spread(data["margin_curve"], data["draw_counts"],
                          title=f"How much the verdicts rest on the margins and on the draw ({cfg['draws']} draws)")
