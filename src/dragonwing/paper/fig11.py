"""Fig. 11 of the paper: tip deflection, p0 = 5.

Curves: v_l = 0.02, 0.1, 0.2 1/s at p0 = 5 Pa. See :mod:`dragonwing.paper._figures`.
"""

from __future__ import annotations

from ..params import Config
from ._figures import FigureData, plot_curves, tip_history
from .fig10 import cases  # the same curves as Fig. 10

__all__ = ["cases", "compute", "plot"]

TITLE = "Tip deflection, p0 = 5 Pa"


def compute(base: Config | None = None) -> FigureData:
    """Data of Fig. 11 for ``base`` (default :class:`Config()`), SI units."""
    base = Config() if base is None else base
    return tip_history(11, TITLE, base, cases(base))


def plot(data: FigureData, ax=None):
    """Plot Fig. 11; returns the Axes."""
    return plot_curves(data, ax)
