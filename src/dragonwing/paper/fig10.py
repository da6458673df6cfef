"""Fig. 10 of the paper: max dynamic and static deflection, p0 = 5.

Curves: v_l = 0.02, 0.1, 0.2 1/s at p0 = 5 Pa. See :mod:`dragonwing.paper._figures`.
"""

from __future__ import annotations

from ..params import Config
from ._figures import Case, FigureData, plot_curves, span_maxima

__all__ = ["cases", "compute", "plot"]

TITLE = "Max dynamic and static deflection, p0 = 5 Pa"


def cases(base: Config) -> tuple[Case, ...]:
    """The curves of Fig. 10."""
    return tuple(Case(f"v_l = {vl:g} 1/s", 5.0, vl) for vl in (0.02, 0.1, 0.2))


def compute(base: Config | None = None) -> FigureData:
    """Data of Fig. 10 for ``base`` (default :class:`Config()`), SI units."""
    base = Config() if base is None else base
    return span_maxima(10, TITLE, base, cases(base))


def plot(data: FigureData, ax=None):
    """Plot Fig. 10; returns the Axes."""
    return plot_curves(data, ax)
