"""Fig. 7 of the paper: max dynamic and static deflection, v_l = 0.02.

Curves: p0 = 1, 5, 10 Pa at v_l = 0.02 1/s. See :mod:`dragonwing.paper._figures`.
"""

from __future__ import annotations

from ..params import Config
from ._figures import Case, FigureData, plot_curves, span_maxima

__all__ = ["cases", "compute", "plot"]

TITLE = "Max dynamic and static deflection, v_l = 0.02 1/s"


def cases(base: Config) -> tuple[Case, ...]:
    """The curves of Fig. 7."""
    return tuple(Case(f"p0 = {p0:g} Pa", p0, 0.02) for p0 in (1.0, 5.0, 10.0))


def compute(base: Config | None = None) -> FigureData:
    """Data of Fig. 7 for ``base`` (default :class:`Config()`), SI units."""
    base = Config() if base is None else base
    return span_maxima(7, TITLE, base, cases(base))


def plot(data: FigureData, ax=None):
    """Plot Fig. 7; returns the Axes."""
    return plot_curves(data, ax)
