"""Fig. 8 of the paper: tip deflection, v_l = 0.02.

Curves: p0 = 1, 5, 10 Pa at v_l = 0.02 1/s. See :mod:`dragonwing.paper._figures`.
"""

from __future__ import annotations

from ..params import Config
from ._figures import Case, FigureData, plot_curves, tip_history

__all__ = ["cases", "compute", "plot"]

TITLE = "Tip deflection, v_l = 0.02"


def cases(base: Config) -> tuple[Case, ...]:
    """The curves of Fig. 8."""
    return tuple(Case(f"p0 = {p0:g} Pa", p0, 0.02) for p0 in (1.0, 5.0, 10.0))


def compute(base: Config | None = None) -> FigureData:
    """Data of Fig. 8 for ``base`` (default :class:`Config()`), SI units."""
    base = Config() if base is None else base
    return tip_history(8, TITLE, base, cases(base))


def plot(data: FigureData, ax=None):
    """Plot Fig. 8; returns the Axes."""
    return plot_curves(data, ax)
