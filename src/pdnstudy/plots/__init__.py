"""The figures (the paper's Fig. 1-8, the summary and reading-space figures) as pure functions returning
``matplotlib.figure.Figure``.

One module per figure family: ``arm`` (Fig. 1a, 1b, 2), ``regulation`` (Fig. 3-4),
``montecarlo`` (Fig. 5-6), ``disturbance`` (Fig. 7), ``tracking`` (Fig. 8), ``summary`` (the
verdict dashboard, the forest plot), ``readings`` (the reading space's figures); shared
defaults in ``style`` and ``panels``, writing in ``output``. What each registered figure is,
shows and reads is in the registry ``pdnstudy.plots.figures`` (the reading space's two figures are drawn by
its own rule, ``readings_tables``).

Conventions:

* Object-oriented Matplotlib only (``matplotlib.figure.Figure``); no pyplot and
  no global state. Each function reads arrays/DataFrames, never files, and
  draws with whatever rcParams are active: the workflow wraps the calls in
  ``matplotlib.style.context("workflow/report/pdnstudy.mplstyle")``.
* Series arrays are ``(K+1, C, 2)``: sample, controller (in ``controllers``
  order, by default ``experiments.runs.CONTROLLERS``), joint. Errors are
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
* ``build(name, data, cfg)`` draws registry figure ``name`` from the
  pipeline's loaded inputs (``data``, keyed by the registry's input names).
"""

from __future__ import annotations

from importlib import import_module

from matplotlib.figure import Figure

from pdnstudy.plots.figures import FIGURES
from pdnstudy.plots.output import save, settle_layout
from pdnstudy.plots.panels import pct_bars
from pdnstudy.plots.style import (
    CONTROLLER_STYLE,
    DEG,
    HELDOUT_STYLE,
    JOINT_STYLE,
    LIMIT_STYLE,
    OURS_LABEL,
    PAPER_GID,
    PAPER_LABEL,
    TRAIN_STYLE,
    controller_style,
    num,
    setpoint_mathtext,
)

#: The figure functions, each imported from its family module on first use (PEP 562), so importing
#: the package imports no family: a script's imports (``pdnstudy_workflow.deps``) name the families it uses.
#: A paper figure's function is in the family module its registry entry names (``FigureSpec.module``).
_FAMILY_OF = {**{name: spec.module for name, spec in FIGURES.items() if spec.kind == "paper"},
              "FIG06_METRICS": "montecarlo"}


def __getattr__(name: str):
    if name in _FAMILY_OF:
        return getattr(import_module(f"{__name__}.{_FAMILY_OF[name]}"), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")

__all__ = [
    "CONTROLLER_STYLE", "DEG", "FIG06_METRICS", "HELDOUT_STYLE", "JOINT_STYLE", "LIMIT_STYLE", "OURS_LABEL",
    "PAPER_GID", "PAPER_LABEL", "TRAIN_STYLE", "build", "builder", "controller_style", "fig01a_arm",
    "fig01b_workspace", "fig02_gains", "fig03_regulation", "fig04_torques_speeds", "fig05_montecarlo_bands",
    "fig06_boxplots", "fig07_disturbance", "fig08_tracking", "num", "pct_bars", "save", "setpoint_mathtext",
    "settle_layout",
]


def builder(name: str):
    """The function ``build_<name>(data, cfg)`` of the module the registry names for figure ``name``."""
    if name not in FIGURES:
        raise ValueError(f"unknown figure {name!r}; the registry (pdnstudy.plots.figures) has {list(FIGURES)}")
    return getattr(import_module(f"{__name__}.{FIGURES[name].module}"), f"build_{name}")


def build(name: str, data: dict, cfg: dict) -> Figure:
    """Draw registry figure ``name`` from loaded inputs ``data`` (every name in its ``inputs``) and ``cfg``."""
    spec = FIGURES.get(name)
    missing = [k for k in spec.inputs if k not in data and k not in spec.optional] if spec else []
    if missing:
        raise ValueError(f"figure {name} needs the inputs {missing}")
    return builder(name)(data, cfg)
