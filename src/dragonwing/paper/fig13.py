"""Fig. 13 of the paper: max dynamic and static deflection, several t0.

Curves: t0 = 0.1, 0.2, 0.3159 T (T the first natural period) at p0 = 5 Pa,
v_l = 0.02 1/s. See :mod:`dragonwing.paper._figures`.
"""

from __future__ import annotations

from ..params import Config
from ._figures import Case, FigureData, period, plot_curves, span_maxima

__all__ = ["cases", "compute", "plot"]

TITLE = "Max dynamic and static deflection, several t0\np0 = 5 Pa, v_l = 0.02 1/s"

#: Pulse durations as fractions of the first natural period T (the paper: t0 <= 0.3159 T).
DURATION_FRACTIONS = (0.1, 0.2, 0.3159)


def cases(base: Config) -> tuple[Case, ...]:
    """The curves of Fig. 13."""
    T = period(base)
    return tuple(
        Case(f"t0 = {f:g} T ({1e3 * f * T:.3g} ms)", 5.0, 0.02, f * T) for f in DURATION_FRACTIONS
    )


def compute(base: Config | None = None) -> FigureData:
    """Data of Fig. 13 for ``base`` (default :class:`Config()`), SI units."""
    base = Config() if base is None else base
    return span_maxima(13, TITLE, base, cases(base))


def plot(data: FigureData, ax=None):
    """Plot Fig. 13; returns the Axes."""
    return plot_curves(data, ax)
