"""Shared defaults of every figure: controller colours and line styles, labels, number formatting.

* Every controller has a fixed colour (Okabe–Ito) *and* line style
  (PD solid, Tanh dashed, PDN dotted), so the figures survive grayscale.
* Units go in square brackets on every quantitative axis label: ``t [s]``.
* Every artist that shows a value printed in the paper has ``gid=PAPER_GID``.
* Figures are object-oriented Matplotlib (``matplotlib.figure.Figure``, no
  pyplot, no global state), two-column wide, with constrained layout.
"""

from __future__ import annotations

from matplotlib.figure import Figure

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
#: Result verdicts (Okabe–Ito), best darkest-blue; a claim resting on an input the paper never published
#: is reddish purple, one not checkable at all grey.
VERDICT_COLORS = {"reproduced": "#0072B2", "partly": "#56B4E9", "not reproduced": "#D55E00",
                  "not checkable: stand-in input": "#CC79A7", "not checkable": "#999999"}
_TWO_COLUMN_IN = 7.2


def new_figure(height_in: float, width_in: float = _TWO_COLUMN_IN) -> Figure:
    """An empty figure with constrained layout, ``width_in`` x ``height_in`` inches."""
    return Figure(figsize=(width_in, height_in), layout="constrained")


def controller_style(name: str) -> dict:
    """Colour, line style and label of one controller (unknown names get gray solid)."""
    return {**CONTROLLER_STYLE.get(name, {"color": "0.4", "linestyle": "-"}), "label": name}


def num(v, fmt="g") -> str:
    """A number with a typographic minus sign (as on Matplotlib's tick labels)."""
    return format(float(v), fmt).replace("-", "−")


def setpoint_mathtext(setpoint_deg) -> str:
    """``q_d1 = −40°, q_d2 = 120°`` (mathtext)."""
    q1, q2 = (float(v) for v in setpoint_deg)
    return f"$q_{{d1}}$ = {num(q1)}°, $q_{{d2}}$ = {num(q2)}°"
