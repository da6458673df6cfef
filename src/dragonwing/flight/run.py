"""The flapping wing from a configuration: kinematics, solution and its per-cycle outputs.

``flap_solution(config)`` solves the periodic state with the configured air model, and
beside it the same kinematics in the vacuum (the inertial share of the deformation, as
Combes & Daniel's helium) and the rigid wing in air (rigid against flexible).

Outputs per cycle (means are cycle averages over the n_t = 4 H sample times, exact for
the band-limited series):

* ``max_tip_deflection`` [m]: ``max |w(l, mid-chord)|`` over the cycle, w relative to the
  rigid wing (the plate's deflection in the wing frame), of the H-harmonic series on a
  grid 16 times finer than the n_t samples; ``max_tip_twist_deg`` [deg]: ``max |dw/dy|`` at
  the tip mid-chord, as an angle;
* ``mean_lift`` [N]: the air force normal to the free stream, upward (hovering: the
  vertical force, +Z); ``mean_thrust`` [N]: along the flight direction (hovering: +X);
* ``mean_aerodynamic_power`` [W]: the power the flapping wing gives the air, -<F . v>,
  v the wing's velocity in the body frame (the drive's aerodynamic power; in forward
  flight the work of the free stream, thrust times speed, is not in it);
  ``peak_inertial_power`` [W]: the largest rate of change of the rigid wing's kinetic
  energy (its mean is zero); ``deflection_load_power`` [W]: the cycle mean of the power
  of the d'Alembert and air loads on the elastic deflection, <eta'^T (g_in + g_air)>
  (``deflection_inertial_power`` + ``deflection_air_power``; not a rate of elastic
  energy, whose cycle mean is zero): over a periodic cycle it equals ``damping_power``
  (the modal damping) plus ``parametric_power`` (the power the deflection gives back to
  the drive through the rotating-frame terms); ``energy_balance_residual``: ``|load -
  damping - parametric|`` relative to the mean absolute power of the loads on the
  deflection, <``|eta'^T (g_in + g_air)|``>: a check that the computed cycle satisfies its
  own modal equation (the harmonic balance converged), not an independent check of the
  loads;
* ``mean_drive_power`` [W]: the power the drive gives the wing through its root, Omega
  times the moment about the stroke axis found from the wing's angular momentum balance
  (:mod:`.power`); ``mean_membrane_power`` [W]: the power the centrifugal membrane tension
  takes from the bending; ``power_balance_residual``: ``|<P_drive> - <P_air> - <P_damping>
  - <P_membrane>|`` relative to <``|P_drive|``>, the balance of the cycle's histories by
  quadrature, independent of the modal equation's residual.
"""

from __future__ import annotations

from dataclasses import dataclass, field, fields, replace
from typing import Any

import numpy as np

from ..errors import ParameterError, require
from ..model import build_modes, damping_vector
from ..params import Air, Config, Flapping
from ..threads import limited
from .air import QuasiSteady
from .kinematics import FourierAngle, Kinematics, fit_fourier, read_kinematics
from .periodic import PeriodicState, solve_periodic
from .power import cycle_summary, power_balance
from .presets import resolve_flapping
from .wing import WingQuadrature, pitch_axis_line

__all__ = ["FlapResult", "build_kinematics", "flap_solution", "free_stream"]

_SINE_KEYS = (
    "stroke_amplitude",
    "stroke_phase",
    "deviation_amplitude",
    "deviation_phase",
    "pitch_mean",
    "pitch_amplitude",
    "pitch_phase",
)


#: The resolved [flapping] keys echoed in the output's ``kinematics``.
_KINEMATICS_KEYS = ("frequency", *_SINE_KEYS, "stroke_plane_angle", "pitch_axis", "root_offset")


def build_kinematics(config: Config, system) -> Kinematics:
    """The configured :class:`Kinematics` on the wing of ``system``.

    The pitch axis is the line through ``pitch_axis`` of the local chord
    (:func:`~dragonwing.flight.wing.pitch_axis_line`: on a trapezoid a straight line at an
    angle to the plate's x).
    """
    fl = config.flapping
    y_axis, delta = pitch_axis_line(system.planform, fl.pitch_axis)
    d = np.radians
    if fl.file is None:
        stroke = FourierAngle.sine(0.0, d(fl.stroke_amplitude), d(fl.stroke_phase))
        dev = FourierAngle.sine(0.0, d(fl.deviation_amplitude), d(fl.deviation_phase), 2)
        pitch = FourierAngle.sine(d(fl.pitch_mean), d(fl.pitch_amplitude), d(fl.pitch_phase))
    else:
        default = Flapping()
        for key in _SINE_KEYS:
            if getattr(fl, key) != getattr(default, key):
                raise ParameterError(
                    f"flapping.{key}",
                    getattr(fl, key),
                    "left at its default with flapping.file (the file replaces the angles)",
                )
        column, t, angles = read_kinematics(fl.file, fl.file_harmonics)
        if column == "t":
            phase = (t - t[0]) * fl.frequency
            limit = f"times spanning less than one period 1/f = {1 / fl.frequency:.6g} s"
        else:
            phase = t
            limit = "phase values in [0, 1) (fractions of one cycle)"
        if phase[0] < 0 or phase[-1] >= 1.0:
            raise ParameterError("flapping.file", fl.file, f"one cycle: {limit}")
        if column == "t":
            phase = t * fl.frequency
        stroke, dev, pitch = (fit_fourier(phase, angles[:, k], fl.file_harmonics) for k in range(3))
    return Kinematics(
        fl.frequency, stroke, dev, pitch, d(fl.stroke_plane_angle), fl.root_offset, y_axis, delta
    )


def free_stream(config: Config) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(air velocity, lift direction, thrust direction) in body axes, each (3,).

    Hovering (``flapping.forward_flight = false``): no free stream, lift +Z, thrust +X
    (``air.inflow_angle`` must then be 0, and ``air.inflow_speed`` left at its default,
    the paper's u0, which hovering does not use: any other speed is refused rather than
    silently ignored). Forward flight: the air moves along -X turned
    up about Y by gamma = ``air.inflow_angle``, U (-cos gamma, 0, sin gamma); lift
    (sin gamma, 0, cos gamma), thrust (cos gamma, 0, -sin gamma).
    """
    air, fl = config.air, config.flapping
    if not fl.forward_flight:
        if air.inflow_angle != 0.0:
            raise ParameterError(
                "air.inflow_angle", air.inflow_angle, "0 when hovering (flapping.forward_flight "
                "= false), or set flapping.forward_flight = true"
            )  # fmt: skip
        if air.inflow_speed != Air().inflow_speed:
            raise ParameterError(
                "air.inflow_speed", air.inflow_speed, f"left at its default "
                f"{Air().inflow_speed:g} m/s when hovering (flapping.forward_flight = false "
                "ignores it), or set flapping.forward_flight = true"
            )  # fmt: skip
        return np.zeros(3), np.array([0.0, 0.0, 1.0]), np.array([1.0, 0.0, 0.0])
    g = np.radians(air.inflow_angle)
    u = air.inflow_speed * np.array([-np.cos(g), 0.0, np.sin(g)])
    return u, np.array([np.sin(g), 0.0, np.cos(g)]), np.array([np.cos(g), 0.0, -np.sin(g)])


@dataclass(frozen=True, repr=False)
class FlapResult:
    """One periodic flapping cycle (``dw.flap``).

    Attributes
    ----------
    config : Config
    times : ndarray, shape (n_t,)
        One period [s].
    tip_deflection, tip_twist : ndarray, shape (n_t,)
        w [m] and dw/dy [rad] at the tip mid-chord, relative to the rigid wing.
    tip_deflection_vacuum : ndarray, shape (n_t,)
        The same kinematics without air [m].
    lift, thrust : ndarray, shape (n_t,)
        Air force components [N] of the flexible wing.
    lift_rigid, thrust_rigid : ndarray, shape (n_t,), or None
        The same of the rigid wing in the same air; None when it was not run
        (``flapping.rigid_reference = false``; the summary's ``mean_lift_rigid``,
        ``mean_thrust_rigid`` and ``cycle_mean_lift_rigid`` are then None too).
    aerodynamic_power, inertial_power : ndarray, shape (n_t,)
        Power given to the air and the rate of the rigid wing's kinetic energy [W].
    drive_power : ndarray, shape (n_t,)
        Power the drive gives the wing through the root, Omega . M_drive [W]
        (:mod:`.power`).
    summary : dict
        The per-cycle numbers (module docstring), JSON-ready.
    state : PeriodicState
        The modal solution.
    warnings : tuple of str
    uvlm : FlapLattice or None
        With ``air.model = "uvlm"``: the lattice's histories of the cycle (force, moment,
        power, pressure) and the final wake (:class:`~dragonwing.flight.lattice.FlapLattice`).
    """

    config: Config
    times: np.ndarray
    tip_deflection: np.ndarray
    tip_twist: np.ndarray
    tip_deflection_vacuum: np.ndarray
    lift: np.ndarray
    thrust: np.ndarray
    lift_rigid: np.ndarray | None
    thrust_rigid: np.ndarray | None
    aerodynamic_power: np.ndarray
    inertial_power: np.ndarray
    summary: dict[str, Any]
    state: PeriodicState = field(repr=False)
    warnings: tuple[str, ...] = ()
    drive_power: np.ndarray | None = field(repr=False, default=None)
    uvlm: Any = field(repr=False, default=None)

    def __getattr__(self, name: str) -> Any:
        summary = object.__getattribute__(self, "summary")
        if name in summary:
            return summary[name]
        raise AttributeError(name)

    def __repr__(self) -> str:
        s = self.summary
        return (
            f"FlapResult({s['frequency_hz']:g} Hz, air {s['air_model']}"
            f"{', rigid' if s['rigid'] else ''}: max tip {s['max_tip_deflection']:.4g} m, "
            f"mean lift {s['mean_lift']:.4g} N, mean thrust {s['mean_thrust']:.4g} N, "
            f"P_aero {s['mean_aerodynamic_power']:.4g} W)"
        )

    def to_xarray(self):
        """``xarray.Dataset`` of the cycle's histories on ``time``; the summary as attributes.
        With the vortex lattice also its force, force_kj, moment (time, xyz), power,
        pressure (time, chordwise, spanwise), the last grid and the final wake
        (:meth:`~dragonwing.flight.lattice.FlapLattice.data_vars`)."""
        xr = require("xarray", "study", "to_xarray()")
        from ..config import dumps

        units = {
            "tip_deflection": "m",
            "tip_twist": "rad",
            "tip_deflection_vacuum": "m",
            "lift": "N",
            "thrust": "N",
            "lift_rigid": "N",
            "thrust_rigid": "N",
            "aerodynamic_power": "W",
            "inertial_power": "W",
            "drive_power": "W",
        }
        data = {
            k: ("time", getattr(self, k), {"units": u})
            for k, u in units.items()
            if getattr(self, k) is not None
        }
        attrs = {}
        for k, v in self.summary.items():
            items = ((f"{k}_{kk}", vv) for kk, vv in v.items()) if isinstance(v, dict) else [(k, v)]
            for name, value in items:  # netCDF attributes: numbers and strings
                attrs[name] = (
                    int(value) if isinstance(value, bool) else "" if value is None else value
                )
        attrs["config"] = dumps(self.config)
        coords = {"time": ("time", self.times, {"units": "s"})}
        if self.uvlm is not None:
            data |= self.uvlm.data_vars()
            coords["xyz"] = ["x", "y", "z"]
        return xr.Dataset(data, coords=coords, attrs=attrs)


#: Oversampling of the band-limited tip histories for their maxima.
OVERSAMPLE = 16


def _peak(series: np.ndarray, harmonics: int) -> float:
    """max |x(t)| of the truncated Fourier series sampled in ``series`` (n_t,): the largest
    of a grid OVERSAMPLE times finer, refined by Newton steps on x'(t) = 0."""
    n = series.size
    E = np.fft.rfft(series)[: harmonics + 1] / n
    E[1:] *= 2.0
    k = np.arange(E.size)
    fine = np.fft.irfft(np.fft.rfft(series)[: harmonics + 1], n=OVERSAMPLE * n) * OVERSAMPLE
    i = int(np.argmax(np.abs(fine)))
    tau = 2 * np.pi * i / (OVERSAMPLE * n)
    for _ in range(4):
        z = E * np.exp(1j * k * tau)
        d1, d2 = np.real(1j * k * z).sum(), np.real(-(k**2) * z).sum()
        if d2 == 0:
            break
        step = d1 / d2
        if abs(step) > 2 * np.pi / (OVERSAMPLE * n):
            break
        tau -= step
    return float(max(abs(np.real(E * np.exp(1j * k * tau)).sum()), np.abs(fine).max()))


def _rigid_state(wing: WingQuadrature, kin: Kinematics, harmonics: int, zeta) -> PeriodicState:
    nt = 4 * harmonics
    t = np.arange(nt) * (kin.period / nt)
    rate, accel = kin.angular_velocity(t)
    N = wing.modes.angular_frequencies.size
    z = np.zeros((N, nt))
    zs = np.zeros(nt)
    return PeriodicState(t, z, z, z, z, z, zs, zs, rate, accel, 0, 0.0, zeta, np.zeros((N, N)))


def _inertial_power(wing: WingQuadrature, kin: Kinematics, rate, accel) -> np.ndarray:
    """d/dt of the rigid wing's kinetic energy, sum of rho h dA v . a [W], (n_t,)."""
    x, y, w = wing.rule
    rho = kin.local(x, y)  # (q, 3)
    m = wing.mass_density * w
    v = np.cross(rate[:, None, :], rho[None, :, :])
    a = np.cross(accel[:, None, :], rho[None, :, :]) + np.cross(rate[:, None, :], v)
    return np.einsum("q,nqi,nqi->n", m, v, a)


@limited
def flap_solution(config: Config, wake_frames: int | None = None) -> FlapResult:
    """Solve the configured flapping wing (module docstring); ``wake_frames``: the
    lattice's snapshots of the last cycle (``air.model = "uvlm"`` only)."""
    if wake_frames is not None and config.air.model != "uvlm":
        raise ParameterError(
            "wake_frames", wake_frames, "None unless air.model = 'uvlm' (no wake otherwise)"
        )
    if config.discretisation.form != "ritz":
        raise ParameterError(
            "discretisation.form", config.discretisation.form, "'ritz' for flap (the energy "
            "balance needs the symmetric form)"
        )  # fmt: skip
    fl = resolve_flapping(config.flapping)
    if fl is not config.flapping:
        config = replace(config, flapping=fl)
    modes = build_modes(config.plate, config.discretisation)
    system = modes.system
    zeta = damping_vector(config.damping, modes)
    kin = build_kinematics(config, system)
    wing = WingQuadrature(modes, kin.root_offset, kin.pitch_axis_y, kin.pitch_axis_angle)
    u, lift_dir, thrust_dir = free_stream(config)
    if config.air.rotational_rate != Air().rotational_rate and config.air.model != "quasi-steady":
        raise ParameterError(
            "air.rotational_rate", config.air.rotational_rate, f"{Air().rotational_rate!r} (the "
            "default) unless air.model = 'quasi-steady' (the quasi-steady rotational force's)"
        )  # fmt: skip
    if config.air.model == "uvlm":  # the vortex lattice, marched (flight/uvlm.py)
        from .uvlm import flap_uvlm

        helpers = (_KINEMATICS_KEYS, _inertial_power, _peak)
        return FlapResult(
            **flap_uvlm(
                config, fl, modes, zeta, kin, wing, u, lift_dir, thrust_dir, helpers, wake_frames
            )
        )
    air = None
    strip = config.air.added_mass == "strip"  # replaces the model's added mass (docs/air.md)
    if config.air.model == "quasi-steady" or strip:
        circulatory = config.air.model == "quasi-steady"
        air = QuasiSteady(wing, kin, config.air.density, u, fl.strips, False, strip, circulatory,
                          rotational_rate=config.air.rotational_rate)  # fmt: skip
    H = fl.harmonics
    rot = fl.rotating_frame_terms
    if fl.rigid:
        state = vacuum = _rigid_state(wing, kin, H, zeta)
    else:
        vacuum = solve_periodic(wing, kin, zeta, H, rot, None, fl.tolerance)
        state = (
            vacuum if air is None else solve_periodic(wing, kin, zeta, H, rot, air, fl.tolerance)
        )
    t, rate, accel = state.times, state.rate, state.accel
    xt, yt = system.planform.tip_midchord
    basis, V = system.basis, modes.vectors
    tip = (basis.values(np.array([xt]), np.array([yt])) @ V)[0]
    tip_y = (basis.values(np.array([xt]), np.array([yt]), dy=1) @ V)[0]
    w_tip, twist, w_vac = tip @ state.eta, tip_y @ state.eta, tip @ vacuum.eta
    nt = t.size
    zeros = np.zeros(nt)
    if air is not None:
        ev = air.evaluate(t, rate, accel, state.eta, state.eta_dot, state.eta_ddot)
        lift, thrust = ev["force"] @ lift_dir, ev["force"] @ thrust_dir
        if fl.rigid or fl.rigid_reference:  # the rigid wing beside (None: not run)
            z = np.zeros_like(state.eta)
            ev_rigid = air.evaluate(t, rate, accel, z, z, z)
            lift_r, thrust_r = ev_rigid["force"] @ lift_dir, ev_rigid["force"] @ thrust_dir
        else:
            lift_r = thrust_r = None
        p_air = ev["power"]
    else:
        lift = thrust = lift_r = thrust_r = p_air = zeros
    p_in = _inertial_power(wing, kin, rate, accel)
    balance = power_balance(wing, kin, state, ev if air is not None else None, rot)
    energy = state.energy_terms(modes.angular_frequencies)
    summary = {
        "frequency_hz": fl.frequency,
        "kinematics_preset": fl.preset,
        "kinematics": {k: getattr(fl, k) for k in _KINEMATICS_KEYS},
        "air_model": config.air.model,
        "added_mass": config.air.added_mass,
        "rotational_rate": config.air.rotational_rate,
        "rigid": fl.rigid,
        "rotating_frame_terms": rot,
        "forward_flight": fl.forward_flight,
        "harmonics": H,
        "iterations": state.iterations,
        "first_natural_frequency_hz": float(modes.frequencies_hz[0]),
        "max_tip_deflection": _peak(w_tip, H),
        "max_tip_twist_deg": float(np.degrees(np.arctan(_peak(twist, H)))),
        "max_tip_deflection_vacuum": _peak(w_vac, H),
        "max_tip_deflection_air_part": _peak(w_tip - w_vac, H),
        **cycle_summary(lift, thrust, lift_r, thrust_r, p_air, p_in, energy),
        "mean_drive_power": balance["mean_drive"],
        "mean_membrane_power": balance["mean_membrane"],
        "power_balance_residual": balance["residual"],
    }
    if strip:  # the wing's first natural frequency with the strip added mass (docs/air.md)
        summary["first_natural_frequency_in_air_hz"] = float(
            air.wet_modes(zeta)[1][0] / (2 * np.pi)
        )
    return FlapResult(
        config,
        t,
        w_tip,
        twist,
        w_vac,
        lift,
        thrust,
        lift_r,
        thrust_r,
        p_air,
        p_in,
        summary,
        state,
        drive_power=balance["drive"],
    )


FLAP_FIELDS = tuple(f.name for f in fields(FlapResult))
