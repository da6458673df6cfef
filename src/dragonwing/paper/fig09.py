"""Fig. 9 of the paper: lift, v_l = 0.02.

Curves: p0 = 1, 5, 10 Pa at v_l = 0.02 1/s. See :mod:`dragonwing.paper._figures`.
"""

from __future__ import annotations

from ..params import Config
from ._figures import Case, FigureData, lift_history, plot_curves

__all__ = ["cases", "compute", "plot"]

TITLE = "Lift, v_l = 0.02"


def cases(base: Config) -> tuple[Case, ...]:
    """The curves of Fig. 9."""
    return tuple(Case(f"p0 = {p0:g} Pa", p0, 0.02) for p0 in (1.0, 5.0, 10.0))


def compute(base: Config | None = None) -> FigureData:
    """Data of Fig. 9 for ``base`` (default :class:`Config()`), SI units."""
    base = Config() if base is None else base
    return lift_history(9, TITLE, base, cases(base))


def plot(data: FigureData, ax=None):
    """Plot Fig. 9; returns the Axes."""
    return plot_curves(data, ax)
