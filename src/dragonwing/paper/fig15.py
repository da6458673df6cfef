"""Fig. 15 of the paper: lift, several t0.

Curves: t0 = 0.1, 0.2, 0.3159 T (T the first natural period) at p0 = 5 Pa,
v_l = 0.02 1/s. See :mod:`dragonwing.paper._figures`.
"""

from __future__ import annotations

from ..params import Config
from ._figures import FigureData, lift_history, plot_curves
from .fig13 import cases  # the same curves as Fig. 13

__all__ = ["cases", "compute", "plot"]

TITLE = "Lift, several t0\np0 = 5 Pa, v_l = 0.02 1/s"


def compute(base: Config | None = None) -> FigureData:
    """Data of Fig. 15 for ``base`` (default :class:`Config()`), SI units."""
    base = Config() if base is None else base
    return lift_history(15, TITLE, base, cases(base))


def plot(data: FigureData, ax=None):
    """Plot Fig. 15; returns the Axes."""
    return plot_curves(data, ax)
