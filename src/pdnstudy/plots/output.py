"""Writing figures: a settled, frozen layout and deterministic PNG + PDF bytes."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from pdnstudy.io import atomic_path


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
    same figure twice gives identical files. Writes are atomic. Call it inside the
    same ``matplotlib.style.context`` as the drawing: the style's ``savefig.*``
    and ``pdf.fonttype`` settings are read when saving.
    """
    stem = Path(stem)
    png, pdf = stem.with_name(stem.name + ".png"), stem.with_name(stem.name + ".pdf")
    settle_layout(fig)
    with atomic_path(png) as tmp:
        fig.savefig(tmp, format="png", dpi=max(int(dpi), 150), metadata={"Software": None})
    with atomic_path(pdf) as tmp:
        fig.savefig(tmp, format="pdf", metadata={"CreationDate": None, "ModDate": None})
    return png, pdf
