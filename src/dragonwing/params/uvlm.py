"""The ``[uvlm]`` section: the unsteady vortex-lattice method (:class:`Uvlm`,
docs/uvlm.md)."""

from __future__ import annotations

from dataclasses import dataclass

from ..errors import ParameterError
from .checks import bounded, choice, integer, optional
from .defaults import _f, _Section

__all__ = ["MAX_UVLM_PANELS", "MAX_WAKE_STRETCH", "UVLM_TRAILING", "UVLM_WAKES", "Uvlm"]

#: Wake models of the vortex lattice (``uvlm.wake``).
UVLM_WAKES = ("free", "prescribed")
#: Placements of the latest shed vortex (``uvlm.trailing``; docs/uvlm_comparison.md).
UVLM_TRAILING = ("chord", "relative")
#: Most panels of a vortex lattice (its matrix is dense: panels^2 doubles).
MAX_UVLM_PANELS = 4096
#: Largest free-stream travel per step over the chordwise panel length, U dt / dc: the
#: shed rings are then at most this many panels long, the wake's resolution limit (a
#: chosen bound: docs/uvlm.md's time-step study has the impulsive-start lift at 2 chords
#: within 0.4 % of the finest step at U dt = 2 dc, and 1.3 % off at 3 dc).
MAX_WAKE_STRETCH = 2.0


@dataclass(frozen=True)
class Uvlm(_Section):
    """The unsteady vortex-lattice method (``--air-model uvlm``; docs/uvlm.md).

    Attributes
    ----------
    chordwise_panels, spanwise_panels : int
        Panels along the chord and the span (uniform), at most ``MAX_UVLM_PANELS`` in all.
    time_step : float or None
        Step dt [s]; None: the smaller of dc / U (the free stream travels one chordwise
        panel per step) and T / ``steps_per_cycle`` (lift). U dt / dc at most ``MAX_WAKE_STRETCH``.
    steps_per_cycle : int
        Steps per natural period T of the fastest mode kept (``modes``) on ``dragonwing
        lift`` (the impact): the response is resolved as well as the wake; on ``dragonwing
        flap``, steps per flapping cycle. No cycle on ``dragonwing aero``.
    modes : int
        On ``dragonwing lift``: the lowest active modes of the response that move the
        panels (Eq. 31 beside it on the same modes); the step resolves the fastest.
    wake_rows : int
        Most wake rings kept behind each span station (the oldest are dropped).
    core_radius : float
        Vatistas (n = 2) core radius of every vortex segment, a fraction of the mean chord
        [-] (0: the singular Biot-Savart law).
    wake : {"free", "prescribed"}
        Wake corners moved by the local velocity (the wing's and the wake's induced
        velocity added to the stream) or by the free stream alone.
    trailing : {"chord", "relative"}
        Where the trailing-edge rings end, the latest shed vortex: ``"chord"`` a quarter of
        the free stream's travel U dt beyond the edge along the last panels' chord;
        ``"relative"`` a quarter of the edge's travel relative to the air, (V - v_TE) dt / 4
        (PteraSoftware's placement, Galilean invariant; docs/uvlm_comparison.md). They
        differ where the edge moves across the chord (the impact's bending, flapping), by
        a first-order error in dt: the flapping wing's mean lift at 15 deg by 3.7 %, the
        fixed wing's by 0.1 %, the impact's peak ratio by 1e-9.
    cycles : int
        On ``dragonwing flap``: flapping cycles marched from the start; the last is
        reported, the mean lift of each beside it (its convergence).
    coupling_tolerance : float
        On ``dragonwing flap`` (the elastic wing): the coupling passes of a step end when
        eta changes by less than this fraction of the largest ``|eta|`` so far [-].
    """

    section = "uvlm"
    chordwise_panels: int = _f(4, integer(1, 64), "panels along the chord")
    spanwise_panels: int = _f(12, integer(1, 256), "panels along the span")
    time_step: float | None = _f(
        None, optional(bounded(1e-9, 1e3, " s")), "time step [s] (none: dc/U or T/steps)"
    )
    steps_per_cycle: int = _f(40, integer(4, 100_000), "steps per period of the fastest mode")
    modes: int = _f(1, integer(1, 10_000), "lowest active modes moving the panels (lift)")
    wake_rows: int = _f(400, integer(1, 100_000), "most wake rings per span station")
    core_radius: float = _f(0.0, bounded(0.0, 1.0), "vortex core radius / mean chord [-]")
    wake: str = _f("prescribed", choice(*UVLM_WAKES), "wake: free or prescribed (stream only)")
    trailing: str = _f(
        "chord", choice(*UVLM_TRAILING), "latest shed vortex: chord (U dt/4) or relative"
    )
    cycles: int = _f(3, integer(1, 1000), "flap: flapping cycles marched (the last reported)")
    coupling_tolerance: float = _f(
        1e-8, bounded(1e-14, 1e-2), "flap: relative change of eta ending a step's coupling"
    )

    def _check_relations(self) -> None:
        n = self.chordwise_panels * self.spanwise_panels
        if n > MAX_UVLM_PANELS:
            raise ParameterError(
                "uvlm.spanwise_panels",
                self.spanwise_panels,
                f"at most {MAX_UVLM_PANELS // self.chordwise_panels} with "
                f"{self.chordwise_panels} chordwise panels ({MAX_UVLM_PANELS} panels in all)",
            )
