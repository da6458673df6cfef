"""The two uses of the vortex lattice: a fixed wing in a stream, the paper's impact.

Frame (both): the plate's, x along the span from the clamped root, y along the chord from
the leading edge, z = w (the deflection's direction). The free stream of speed U =
``air.inflow_speed`` comes along +y turned up by the angle of attack alpha about -x:
V_inf = U (0, cos alpha, sin alpha); lift is along e_L = (0, -sin alpha, cos alpha), drag
along V_inf / U, side force along x.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ...errors import ParameterError
from ...params import MAX_WAKE_STRETCH, Config
from .geometry import flat_grid
from .solver import UvlmHistory, simulate, steady

__all__ = [
    "FixedWing",
    "Impact",
    "Mesh",
    "fixed_wing",
    "impact",
    "impact_steps",
    "mesh",
    "time_step",
]

#: Most steps of one run (each keeps its wake: memory and time grow with the steps).
MAX_STEPS = 20_000
#: Longest travel of a fixed-wing run, in mean chords.
MAX_CHORDS = 1000.0
START_CHOICES = ("impulsive", "steady")
#: The [uvlm] keys only the flapping wing reads (flight/uvlm.py).
_FLAP_KEYS = ("cycles", "coupling_tolerance")


@dataclass(frozen=True)
class Mesh:
    """The flat lattice of a configuration's planform (SI units).

    Attributes
    ----------
    points : ndarray, shape (nc + 1, ns + 1, 3)
        Panel corners [m].
    mean_chord : float
        Area / span [m].
    area : float
        Planform area S [m^2].
    span : float
        Span l [m].
    panel_chord : float
        Mean chord / chordwise panels [m].
    """

    points: np.ndarray  # (nc + 1, ns + 1, 3) [m]
    mean_chord: float  # area / span [m]
    area: float  # planform area S [m^2]
    span: float  # l [m]
    panel_chord: float  # mean chord / chordwise panels [m]


def mesh(config: Config) -> Mesh:
    """The grid of ``[uvlm]`` on the planform of ``[plate]``."""
    from ...plate.planform import make_planform

    planform = make_planform(config.plate)
    u = config.uvlm
    pts = flat_grid(planform, u.chordwise_panels, u.spanwise_panels)
    area = float(planform.area)
    span = float(planform.length)
    c = area / span
    return Mesh(pts, c, area, span, c / u.chordwise_panels)


def time_step(config: Config, m: Mesh, period: float | None = None) -> float:
    """dt [s]: ``uvlm.time_step``, else min(dc / U, period / ``steps_per_cycle``);
    refused when U dt exceeds ``MAX_WAKE_STRETCH`` chordwise panels (the wake's
    resolution limit)."""
    u, speed = config.uvlm, config.air.inflow_speed
    limit = MAX_WAKE_STRETCH * m.panel_chord / speed
    if u.time_step is not None:
        dt = float(u.time_step)
        if dt > limit * (1 + 1e-12):
            raise ParameterError(
                "uvlm.time_step",
                dt,
                f"<= {limit:.6g} s (U dt at most {MAX_WAKE_STRETCH:g} chordwise panels of "
                f"{m.panel_chord:.6g} m at U = {speed:g} m/s: the wake's resolution limit)",
            )
        return dt
    dt = m.panel_chord / speed
    if period is not None:
        dt = min(dt, period / u.steps_per_cycle)
    return dt


def _steps(duration: float, dt: float, what: str, value) -> int:
    n = math.floor(duration / dt * (1 + 1e-12)) + 1
    if n > MAX_STEPS:
        raise ParameterError(what, value, f"at most {MAX_STEPS} time steps (here {n})")
    return n


def _free_stream(speed: float, alpha_deg: float) -> tuple[np.ndarray, np.ndarray]:
    a = math.radians(alpha_deg)
    return speed * np.array([0.0, math.cos(a), math.sin(a)]), np.array(
        [0.0, -math.sin(a), math.cos(a)]
    )


@dataclass(frozen=True, repr=False)
class FixedWing:
    """A rigid flat wing in the stream (:func:`fixed_wing`); forces [N], times [s].

    ``lift`` (Bernoulli panel forces on e_L), ``drag`` and ``side_force`` (the
    Kutta-Joukowski segment forces on V_inf / U and x), ``lift_kj`` (the same on e_L);
    coefficients on q S, q = rho U^2 / 2, S the planform area. ``moment`` (nt, 3) [N m]:
    the panel forces' moment about the root's leading edge in the wing frame (x span, y
    chord, z up; its x component, positive trailing edge up, is the pitching moment);
    ``history.pressure`` and the wake in :meth:`to_xarray`."""

    history: UvlmHistory
    times: np.ndarray
    lift: np.ndarray
    lift_kj: np.ndarray
    drag: np.ndarray
    side_force: np.ndarray
    dynamic_pressure_area: float
    summary: dict = field(default_factory=dict)

    @property
    def moment(self) -> np.ndarray:
        """Moment about the root's leading edge [N m], shape (nt, 3)."""
        return self.history.moment

    @property
    def power(self) -> np.ndarray:
        """Power of the air on the wing [W], shape (nt,) (zero: the wing does not move)."""
        return self.history.power

    def to_xarray(self):
        """``xarray.Dataset``: the histories on ``time`` (lift, lift_kj, drag, side_force
        [N], force (time, xyz) [N], moment (time, xyz) [N m], power [W]), the pressure
        jump (time, chordwise, spanwise) [Pa] and circulation, the grid and the final
        wake's corners (wake_row, wake_station, xyz) [m] and ring circulations; the
        summary as attributes."""
        return _dataset(self.history, self.summary, {
            "lift": ("time", self.lift, {"units": "N", "long_name": "Bernoulli lift"}),
            "lift_kj": ("time", self.lift_kj, {"units": "N", "long_name": "segment lift"}),
            "drag": ("time", self.drag, {"units": "N"}),
            "side_force": ("time", self.side_force, {"units": "N"}),
        })  # fmt: skip


def fixed_wing(
    config: Config, angle_of_attack: float = 5.0, start: str = "impulsive", chords: float = 10.0
) -> FixedWing:
    """The wing of ``[plate]`` as a rigid flat plate at ``angle_of_attack`` [deg] in the
    stream ``air.inflow_speed``: started impulsively and run for ``chords`` mean chords of
    travel, or ``steady`` (a straight wake of ``wake_rows`` steps along the stream)."""
    if start not in START_CHOICES:
        raise ParameterError("start", start, "one of " + ", ".join(START_CHOICES))
    if not (isinstance(angle_of_attack, (int, float)) and -30.0 <= angle_of_attack <= 30.0):
        raise ParameterError("angle_of_attack", angle_of_attack, "-30 .. 30 deg (a thin wing)")
    if not (isinstance(chords, (int, float)) and 0.0 < chords <= MAX_CHORDS):
        raise ParameterError("chords", chords, f"> 0 and <= {MAX_CHORDS:g} mean chords")
    u, air = config.uvlm, config.air
    from ...params import Uvlm

    for key in (*_FLAP_KEYS, "steps_per_cycle", "modes"):  # no cycle, no modes here
        if getattr(u, key) != getattr(Uvlm(), key):
            raise ParameterError(
                f"uvlm.{key}", getattr(u, key), f"the default {getattr(Uvlm(), key)} on a "
                "fixed wing (rigid, no cycle: uvlm.time_step sets its step)"
            )  # fmt: skip
    m = mesh(config)
    dt = time_step(config, m)
    v_inf, e_l = _free_stream(air.inflow_speed, angle_of_attack)
    core = u.core_radius * m.mean_chord
    if start == "steady":
        wake_length = u.wake_rows * air.inflow_speed * dt
        h = steady(m.points, v_inf, air.density, wake_length, core, m.points[0, 0])
    else:
        n = _steps(chords * m.mean_chord / air.inflow_speed, dt, "chords", chords)
        t = np.arange(n) * dt
        h = simulate(
            m.points, np.zeros_like(m.points), t, v_inf, air.density,
            wake_rows=u.wake_rows, core=core, wake=u.wake, moment_point=m.points[0, 0],
            trailing=u.trailing,
        )  # fmt: skip
    e_d = v_inf / air.inflow_speed
    qs = 0.5 * air.density * air.inflow_speed**2 * m.area
    lift, lift_kj = h.force @ e_l, h.force_kj @ e_l
    drag, side = h.force_kj @ e_d, h.force_kj[:, 0]
    summary = {
        "air_model": "uvlm",
        "start": start,
        "angle_of_attack_deg": float(angle_of_attack),
        "lift_coefficient": float(lift[-1] / qs),
        "lift": float(lift[-1]),
        "lift_coefficient_kutta_joukowski": float(lift_kj[-1] / qs),
        "drag_coefficient": float(drag[-1] / qs),
        "drag": float(drag[-1]),
        "side_force": float(side[-1]),
        "pitching_moment_coefficient_root_le": float(-h.moment[-1, 0] / (qs * m.mean_chord)),
        "lift_slope_per_rad": float(lift[-1] / qs / math.radians(angle_of_attack))
        if angle_of_attack != 0
        else None,
        "aspect_ratio": m.span**2 / m.area,
        "planform_area_m2": m.area,
        "mean_chord_m": m.mean_chord,
        "inflow_speed_m_s": air.inflow_speed,
        "time_step_s": dt,
        "steps": int(h.times.size),
        "travel_chords": float(h.times[-1] * air.inflow_speed / m.mean_chord),
        "chordwise_panels": u.chordwise_panels,
        "spanwise_panels": u.spanwise_panels,
        "wake": u.wake if start == "impulsive" else "prescribed (steady)",
        "wake_rings": int(h.wake_gamma.size),
        "core_radius_m": core,
    }
    return FixedWing(h, h.times, lift, lift_kj, drag, side, qs, summary)


@dataclass(frozen=True, repr=False)
class Impact:
    """UVLM lift of the deforming wing under the pulse, beside Eq. 31 (:func:`impact`).

    Both lifts in the paper's sign: the air's force on the wing along -w (Eq. 31 is
    positive for dw/dt > 0, and so is the force of the air on a plate moving along +w
    in the stream, opposite to it), [N] at ``times`` [s]. The start of the initial
    velocity at t = 0 is an impulse (``summary["initial_impulse_N_s"]``), not in ``lift``."""

    history: UvlmHistory
    times: np.ndarray
    lift: np.ndarray
    lift_eq31: np.ndarray
    power: np.ndarray
    summary: dict = field(default_factory=dict)

    @property
    def moment(self) -> np.ndarray:
        """Moment of the air on the wing about the root's leading edge [N m], (nt, 3),
        in the plate's frame (x span, y chord, z = w)."""
        return self.history.moment

    def to_xarray(self):
        """``xarray.Dataset``: lift and lift_eq31 [N] (the paper's sign), force and
        moment (time, xyz), power [W], the pressure jump (time, chordwise, spanwise)
        [Pa], the circulation, the final grid and wake; the summary as attributes."""
        return _dataset(self.history, self.summary, {
            "lift": ("time", self.lift, {"units": "N", "long_name": "UVLM lift along -w"}),
            "lift_eq31": ("time", self.lift_eq31, {"units": "N", "long_name": "Eq. 31"}),
        })  # fmt: skip


def _attr(value):
    if isinstance(value, bool):
        return int(value)
    if isinstance(value, (int, float, str)):
        return value
    if isinstance(value, (list, tuple)) and all(isinstance(v, (int, float)) for v in value):
        return list(value)
    return None  # None and the rest: left out (netCDF has no null attribute)


def _dataset(h: UvlmHistory, summary: dict, extra: dict):
    from ...errors import require

    xr = require("xarray", "study", "to_xarray()")
    data = {
        **extra,
        "force": (("time", "xyz"), h.force, {"units": "N", "long_name": "Bernoulli force"}),
        "moment": (("time", "xyz"), h.moment, {"units": "N m", "long_name":
                   "moment of the panel forces about moment_point"}),
        "power": ("time", h.power, {"units": "W", "long_name": "power of the air on the wing"}),
        "pressure": (("time", "chordwise", "spanwise"), h.pressure,
                     {"units": "Pa", "long_name": "pressure jump along +n"}),
        "gamma": (("time", "chordwise", "spanwise"), h.gamma, {"units": "m^2/s"}),
        "area": (("chordwise", "spanwise"), h.area, {"units": "m^2"}),
        "grid": (("chord_station", "span_station", "xyz"), h.points,
                 {"units": "m", "long_name": "surface grid at the last step"}),
        "wake_corners": (("wake_row", "wake_station", "xyz"), h.wake_points,
                         {"units": "m", "long_name": "final wake corners (row 0: the "
                          "trailing edge's rings)"}),
        "wake_gamma": (("wake_ring", "spanwise"), h.wake_gamma,
                       {"units": "m^2/s", "long_name": "final wake ring circulations"}),
    }  # fmt: skip
    attrs = {k: a for k, v in summary.items() if (a := _attr(v)) is not None}
    attrs["moment_point_m"] = [float(v) for v in h.moment_point]
    return xr.Dataset(
        data,
        coords={"time": ("time", h.times, {"units": "s"}), "xyz": ["x", "y", "z"]},
        attrs=attrs,
    )


class _Modes:
    """A response read on a subset ``k`` of its active modes (for Eq. 31 beside the UVLM)."""

    def __init__(self, solution, k: np.ndarray) -> None:
        self.modes, self.active, self._solution = solution.modes, k, solution

    def projected(self, times, shapes, derivatives: int = 2, k=None):
        return self._solution.projected(times, shapes, derivatives, self.active if k is None else k)


def impact_steps(config: Config, solution) -> tuple[Mesh, np.ndarray, float, np.ndarray]:
    """What :func:`impact` runs on, checked (cheap: no lattice is solved): the mesh, the
    lowest ``uvlm.modes`` active modes of ``solution`` (indices), the step dt [s] and the
    step times [s], shape (n,). Raises :class:`~dragonwing.errors.ParameterError` for what
    the impact refuses (a strip added mass beside the lattice's own, a flapping key, a mesh
    the planform cannot take, a step beyond the wake's limit, too many steps)."""
    from ...params import Uvlm

    u, air = config.uvlm, config.air
    if getattr(air, "added_mass", "none") != "none":  # the lattice carries the air's
        raise ParameterError(  # added mass itself: the fluid would be counted twice
            "air.added_mass", air.added_mass, "'none' with air.model = 'uvlm' (the vortex "
            "lattice's dGamma/dt is the air's added mass)"
        )  # fmt: skip
    for key in _FLAP_KEYS:
        if getattr(u, key) != getattr(Uvlm(), key):
            raise ParameterError(
                f"uvlm.{key}", getattr(u, key), f"the default {getattr(Uvlm(), key)} on the "
                "impact (a key of dragonwing flap)"
            )  # fmt: skip
    m = mesh(config)
    k = np.sort(np.asarray(solution.active))[: u.modes]  # the lowest active modes
    period = float(solution.modes.periods_s[k[-1]])  # of the fastest mode kept
    dt = time_step(config, m, period)
    end = float(config.time.end)
    n = _steps(end, dt, "uvlm.time_step", u.time_step if u.time_step is not None else dt)
    return m, k, dt, np.arange(n) * dt


def impact(config: Config, solution) -> Impact:
    """The paper's impact with the vortex lattice: the panels move with the modal
    deflection w(x, y, t) of ``solution`` (a :class:`~dragonwing.dynamics.modal.ModalResponse`
    of ``config``, resolved window), read on its ``uvlm.modes`` lowest active modes, in the
    stream ``air.inflow_speed`` at zero angle of attack; the Eq. 31 lift of the same modes
    on the same times beside it (both resolve the fastest mode kept with
    ``uvlm.steps_per_cycle`` steps per period: the lift's added-mass term weighs each mode's
    acceleration, and an unresolved mode would make the peaks a matter of sampling)."""
    from ..lift import lift_history

    u, air = config.uvlm, config.air
    m, k, dt, t = impact_steps(config, solution)
    n, modes = t.size, solution.modes
    period = float(modes.periods_s[k[-1]])  # of the fastest mode kept
    xy = m.points[..., :2].reshape(-1, 2)
    shapes = modes.system.basis.values(xy[:, 0], xy[:, 1]) @ modes.vectors[:, k]
    _, w, v, _a = solution.projected(t, shapes, derivatives=2, k=k)
    pts = np.broadcast_to(m.points, (n, *m.points.shape)).copy()
    pts[..., 2] = w.reshape(n, *m.points.shape[:2])
    vel = np.zeros_like(pts)
    vel[..., 2] = v.reshape(n, *m.points.shape[:2])
    v_inf = np.array([0.0, air.inflow_speed, 0.0])
    core = u.core_radius * m.mean_chord
    # no Kutta-Joukowski segment forces: the impact reports the Bernoulli lift alone, and
    # the segments' velocities (the wake's at every bound segment) were half of its time
    h = simulate(pts, vel, t, v_inf, air.density, wake_rows=u.wake_rows, core=core, wake=u.wake,
                 kutta_joukowski=False, moment_point=m.points[0, 0],
                 trailing=u.trailing)  # fmt: skip
    lift = -h.force[:, 2]
    eq31 = lift_history(
        _Modes(solution, k), t, air.inflow_speed, air.density, config.lift.chord,
        config.lift.span_points,
    )[0]  # fmt: skip
    summary = _impact_summary(config, m, t, lift, eq31, float(modes.periods_s[0]), dt, h)
    summary["modes"] = [int(i) for i in k]
    # the initial velocity (v_l) starts at t = 0 from rest: its added-mass impulse (a delta
    # in the force, which Eq. 31 leaves out too) is reported apart, not in lift(t)
    from .geometry import lattice
    from .solver import _ring_area

    ring0 = _ring_area(lattice(pts[0], 0.25 * air.inflow_speed * dt))  # as the loads' own
    summary["initial_impulse_N_s"] = float(-air.density * (h.gamma[0] * ring0).sum())
    summary["fastest_mode_period_s"] = period
    return Impact(h, t, lift, eq31, h.power, summary)


def _impact_summary(config, m, t, lift, eq31, period, dt, h) -> dict:
    from .analytic import helmbold, theodorsen

    u, air = config.uvlm, config.air
    # the first step is the start of the initial velocity from rest, an impulsive start
    # (no wake yet) that Eq. 31 does not have: the peaks and the rms are over the others
    t, lift, eq31 = t[1:], lift[1:], eq31[1:]
    i, j = int(np.argmax(lift)), int(np.argmax(eq31))
    k1 = math.pi * m.mean_chord / (period * air.inflow_speed)  # omega_1 c / (2 U)
    rms = float(np.sqrt(np.mean(eq31**2)))
    return {
        "air_model": "uvlm",
        "lift_peak_N": float(lift[i]),
        "time_of_lift_peak_s": float(t[i]),
        "lift_peak_eq31_N": float(eq31[j]),
        "time_of_lift_peak_eq31_s": float(t[j]),
        "peak_ratio_uvlm_to_eq31": float(lift[i] / eq31[j]) if eq31[j] != 0 else None,
        "rms_difference_to_eq31_rms": float(np.sqrt(np.mean((lift - eq31) ** 2)) / rms)
        if rms > 0
        else None,
        "mean_lift_N": float(np.mean(lift)),
        "mean_lift_eq31_N": float(np.mean(eq31)),
        "reduced_frequency_mode1": k1,
        "theodorsen_abs_mode1": float(abs(theodorsen(k1))),
        "helmbold_over_2pi": float(helmbold(m.span**2 / m.area) / (2 * math.pi)),
        "aspect_ratio": m.span**2 / m.area,
        "time_step_s": dt,
        "steps": int(t.size),
        "chordwise_panels": u.chordwise_panels,
        "spanwise_panels": u.spanwise_panels,
        "wake": u.wake,
        "wake_rings": int(h.wake_gamma.size),
        "inflow_speed_m_s": air.inflow_speed,
    }
