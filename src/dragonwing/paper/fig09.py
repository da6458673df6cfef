"""Fig. 9 of the paper: lift, v_l = 0.02.

Curves: p0 = 1, 5, 10 Pa at v_l = 0.02 1/s. See :mod:`dragonwing.paper._figures`.
"""

from __future__ import annotations

from ..params import Config
from ._figures import FigureData, lift_history, plot_curves
from .fig07 import cases  # the same curves as Fig. 7

__all__ = ["cases", "compute", "plot"]

TITLE = "Lift, v_l = 0.02 1/s"


def compute(base: Config | None = None) -> FigureData:
    """Data of Fig. 9 for ``base`` (default :class:`Config()`), SI units."""
    base = Config() if base is None else base
    return lift_history(9, TITLE, base, cases(base))


def plot(data: FigureData, ax=None):
    """Plot Fig. 9; returns the Axes."""
    return plot_curves(data, ax)
