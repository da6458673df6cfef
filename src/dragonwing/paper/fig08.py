"""Fig. 8 of the paper: tip deflection, v_l = 0.02.

Curves: p0 = 1, 5, 10 Pa at v_l = 0.02 1/s. See :mod:`dragonwing.paper._figures`.
"""

from __future__ import annotations

from ..params import Config
from ._figures import FigureData, plot_curves, tip_history
from .fig07 import cases  # the same curves as Fig. 7

__all__ = ["cases", "compute", "plot"]

TITLE = "Tip deflection, v_l = 0.02 1/s"


def compute(base: Config | None = None) -> FigureData:
    """Data of Fig. 8 for ``base`` (default :class:`Config()`), SI units."""
    base = Config() if base is None else base
    return tip_history(8, TITLE, base, cases(base))


def plot(data: FigureData, ax=None):
    """Plot Fig. 8; returns the Axes."""
    return plot_curves(data, ax)
