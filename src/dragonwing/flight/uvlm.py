"""The flapping wing with the unsteady vortex-lattice method, rigid and strongly coupled.

Frame: the body frame of :mod:`.kinematics` (X forward, Y to the tip, Z up), inertial
(hovering: the air at rest; forward flight: the air moves with the constant free stream
of :func:`~dragonwing.flight.run.free_stream`). The panels of
:func:`~dragonwing.aero.uvlm.geometry.flat_grid` (plate coordinates x along the span, y
along the chord from the leading edge) move with the wing frame W(t) and the deflection
w = Phi eta::

    P(t) = W(t) (X, xi, w),        V(t) = W(t) (Omega x (X, xi, w) + w' e_z),

Omega the frame's angular velocity in plate axes, (X, xi) the plate point's position from
the stroke axis (:func:`~dragonwing.flight.kinematics.local_position`); the wake is shed
from the trailing edge every step (:class:`~dragonwing.aero.uvlm.solver.Stepper`; the
flow starts impulsively at t = 0 without the start's added-mass impulse,
``initial_gamma = "first"``). The trailing-edge rings reach U_te dt / 4 beyond the edge,
U_te the span-mean speed of the rigid trailing edge relative to the air at that step
(Katz & Plotkin §13.8's 0.2-0.3 of the step's travel; section unverified); with
``uvlm.trailing = "relative"`` each edge point's ring ends at (V - v_TE) dt / 4 from it.

The elastic wing (``flapping.rigid = false``) obeys the modal equations of
:mod:`.periodic` in the moving frame,

    eta'' + 2 zeta w eta' + w^2 eta = g_in(t) - s(t) G eta + c(t) eta + g_air,

g_air = (M V)^-1 sum_p Phi_b(x_p, y_p) (F_p . W e_z) the panel forces' plate-normal
components at the panels' centres (F_p = dp A n, the unsteady Bernoulli pressure of the
step). They are advanced by the Newmark average-acceleration rule (gamma = 1/2, beta =
1/4: unconditionally stable, no numerical damping) and strongly coupled: at each step the
acceleration eta''_{n+1} is iterated (Aitken's dynamic relaxation, Küttler & Wall 2008,
Comput. Mech. 43:61-72) until the change of eta_{n+1} is below
``uvlm.coupling_tolerance`` times the largest ``|eta|`` so far, the UVLM re-solved on the
deformed, moving panels each pass, so that the air's added mass (dGamma/dt) and damping
(the circulation of the deflection's velocity) act on the wing through the model itself.
The wing starts on its vacuum periodic cycle (:func:`~dragonwing.flight.periodic.solve_periodic`
without air) at t = 0, when the air is switched on: no structural start-up transient.

Energy (tested): Newmark's rule gives per step exactly, with Delta eta = eta_{n+1} - eta_n,

    E_{n+1} - E_n = Delta eta . (g_{n+1} + g_n) / 2 - dt v_m . C v_m,
    v_m = (eta'_n + eta'_{n+1}) / 2,

E = ``|eta'|^2 / 2 + eta^T w^2 eta / 2`` the modal energy, C = 2 zeta w, g the loads (air,
d'Alembert, rotating-frame): the work of the air, ``air_work``, equals the change of the
modal energy plus the structural dissipation minus the work of the d'Alembert and
rotating-frame loads, to the coupling tolerance.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla

from ..aero.uvlm.biot_savart import run_kernel
from ..aero.uvlm.solver import Stepper
from ..errors import ParameterError
from ..params import MAX_WAKE_STRETCH
from .kinematics import Kinematics
from .lattice import (
    MAX_WAKE_FRAMES,
    FlapLattice,
    WakeSnapshot,
    run_pairs,
    steps_per_cycle,
    wake_steps,
)
from .wing import WingQuadrature

__all__ = ["MAX_COUPLING_ITERATIONS", "UvlmMarch", "march"]

#: Most coupling passes of one step before the run is refused.
MAX_COUPLING_ITERATIONS = 60


@dataclass(frozen=True, repr=False)
class UvlmMarch:
    """A flapping run of the vortex lattice (:func:`march`), nt steps, SI units.

    Attributes
    ----------
    times : ndarray, shape (nt,)
        [s].
    force, force_kj : ndarray, shape (nt, 3)
        The air force on the wing in body axes [N]: the sum of the Bernoulli panel forces
        (the one that loads the plate), and the Kutta-Joukowski segment forces plus the
        unsteady term (the leading-edge suction in it).
    power : ndarray, shape (nt,)
        Power of the air on the wing, the panel forces dotted with the surface's velocity
        [W] (the wing gives the air -power).
    eta, eta_dot, eta_ddot : ndarray, shape (N, nt)
        Modal coordinates and rates (zero on the rigid wing).
    air, inertial : ndarray, shape (N, nt)
        Modal air and d'Alembert loads [N / kg^1/2].
    rate, accel : ndarray, shape (nt, 3)
        Omega, Omega' in plate axes.
    spin, softening : ndarray, shape (nt,)
        s(t), c(t) [1/s^2] (zero without the rotating-frame terms).
    iterations : ndarray of int, shape (nt,)
        Coupling passes per step (1 on the rigid wing).
    energy : dict
        Sums over the steps [J]: ``air_work``, ``inertial_work``, ``rotating_work``,
        ``dissipation``, ``energy_change`` (module docstring) and ``residual``, ``|change +
        dissipation - works|`` over the largest of their magnitudes [-].
    wake_points : ndarray, shape (m + 1, ns + 1, 3)
        The wake at the last step [m].
    wake_gamma : ndarray, shape (m, ns)
    points : ndarray, shape (nc + 1, ns + 1, 3)
        The surface at the last step [m].
    panel_force : ndarray, shape (nt, nc, ns, 3)
        The Bernoulli panel forces [N] in body axes.
    tip_wake_stretch : float or None
        The largest travel of the tip's trailing edge relative to the air in one step, in
        chordwise panels (with ``panel_chord``).
    moment : ndarray, shape (nt, 3)
        Moment of the air on the wing about the body origin (the stroke pivot) in body
        axes [N m] (:class:`~dragonwing.aero.uvlm.solver.StepLoads`).
    pressure : ndarray, shape (nt, nc, ns)
        Pressure jump dp along the panels' normals [Pa].
    snapshots : tuple of WakeSnapshot
        The lattice at the steps ``keep`` of :func:`march` (times from t = 0).
    """

    times: np.ndarray
    force: np.ndarray
    force_kj: np.ndarray
    power: np.ndarray
    eta: np.ndarray
    eta_dot: np.ndarray
    eta_ddot: np.ndarray
    air: np.ndarray
    inertial: np.ndarray
    rate: np.ndarray
    accel: np.ndarray
    spin: np.ndarray
    softening: np.ndarray
    iterations: np.ndarray
    energy: dict
    wake_points: np.ndarray
    wake_gamma: np.ndarray
    points: np.ndarray
    panel_force: np.ndarray
    tip_wake_stretch: float | None = None
    moment: np.ndarray | None = None
    pressure: np.ndarray | None = None
    snapshots: tuple = ()


def _centres(grid: np.ndarray) -> np.ndarray:
    """Panel centres (nc, ns, k) of a grid of points (nc + 1, ns + 1, k)."""
    return 0.25 * (grid[:-1, :-1] + grid[1:, :-1] + grid[:-1, 1:] + grid[1:, 1:])


def march(
    wing: WingQuadrature,
    kin: Kinematics,
    grid: np.ndarray,
    v_inf,
    density: float,
    dt: float,
    steps: int,
    *,
    damping_ratio=0.0,
    elastic: bool = True,
    rotating_frame_terms: bool = True,
    initial=None,
    frozen: bool = False,
    wake_rows: int = 400,
    core: float = 0.0,
    wake: str = "prescribed",
    trailing: str = "chord",
    tolerance: float = 1e-8,
    panel_chord: float | None = None,
    key: tuple = ("uvlm.steps_per_cycle", None),
    keep=(),
) -> UvlmMarch:
    """March the flapping wing ``steps`` steps of ``dt`` [s] from t = 0 (module docstring).

    Parameters
    ----------
    wing : WingQuadrature
        The wing's modes and quadrature (its d'Alembert load and geometric stiffness).
    kin : Kinematics
        The rigid motion (any object with its ``frame``, ``angular_velocity`` and
        ``local``).
    grid : ndarray, shape (nc + 1, ns + 1, 2 or 3)
        The panels' corners in plate coordinates (x, y) [m].
    v_inf : array_like, shape (3,)
        Air velocity in body axes [m/s].
    density : float
        [kg/m^3].
    dt : float
        Step [s].
    steps : int
        Steps (the times k dt, k = 0 .. steps - 1).
    damping_ratio : float or ndarray, shape (N,)
        Modal damping zeta_k [-].
    elastic : bool
        The coupled elastic wing; False: the rigid wing (the panels on the kinematics
        alone, one UVLM step each).
    rotating_frame_terms : bool
        Softening and spin stiffening (:mod:`.periodic`).
    initial : tuple of ndarray, optional
        (eta, eta') at t = 0 (N,); default 0.
    frozen : bool
        The coupled path with the modes held at zero (eta = 0 whatever the loads): must
        equal the rigid wing (a test of the coupling's bookkeeping).
    wake_rows, core, wake, trailing
        As :class:`~dragonwing.aero.uvlm.solver.Stepper` and ``uvlm.trailing``.
    tolerance : float
        Relative change of eta_{n+1} that ends a step's coupling passes.
    panel_chord : float, optional
        Chordwise panel length [m]: when given, a step whose trailing edge travels more than
        ``MAX_WAKE_STRETCH`` panels relative to the air (mean over the span) is refused,
        naming ``key``, (name, value).
    keep : sequence of int
        Steps at which the lattice (surface, wake, circulations) is kept in
        ``snapshots``; only those (bounded memory: at most ``MAX_WAKE_FRAMES``).

    The kernel of the whole march is chosen by its size (:func:`.lattice.run_pairs`,
    :func:`~dragonwing.aero.uvlm.biot_savart.run_kernel`).
    """
    nc, ns = (n - 1 for n in np.shape(grid)[:2])
    pairs = run_pairs(nc, ns, steps, wake_rows, wake, elastic and not frozen)
    with run_kernel(pairs):
        return _march(
            wing, kin, grid, v_inf, density, dt, steps, damping_ratio=damping_ratio,
            elastic=elastic, rotating_frame_terms=rotating_frame_terms, initial=initial,
            frozen=frozen, wake_rows=wake_rows, core=core, wake=wake, tolerance=tolerance,
            panel_chord=panel_chord, key=key, keep=keep, trailing=trailing,
        )  # fmt: skip


def _march(
    wing, kin, grid, v_inf, density, dt, steps, *, damping_ratio, elastic,
    rotating_frame_terms, initial, frozen, wake_rows, core, wake, tolerance, panel_chord,
    key, keep, trailing,
) -> UvlmMarch:  # fmt: skip
    """:func:`march`, in the kernel of its run."""
    modes = wing.modes
    system = modes.system
    V = modes.vectors
    w = modes.angular_frequencies
    N = w.size
    zeta = np.broadcast_to(np.asarray(damping_ratio, float), w.shape)
    C = 2.0 * zeta * w
    v_inf = np.asarray(v_inf, float)
    g2 = np.asarray(grid, float)[..., :2]
    shape = g2.shape[:2]
    nc, ns = shape[0] - 1, shape[1] - 1
    xg, yg = g2[..., 0].ravel(), g2[..., 1].ravel()
    t = np.arange(int(steps)) * float(dt)
    nt = t.size
    frames = kin.frame(t)  # (nt, 3, 3)
    rate, accel = kin.angular_velocity(t)
    rho0 = kin.local(xg, yg)  # (npts, 3) plate-axis positions
    # the rigid surface and its velocity, for the trailing-edge offset and the wake limit
    v_rigid = np.cross(rate[:, None, :], rho0[None])  # (nt, npts, 3) plate axes
    te = slice((shape[0] - 1) * shape[1], shape[0] * shape[1])
    v_te = np.einsum("nij,nqj->nqi", frames, v_rigid[:, te])
    u_te = np.linalg.norm(v_inf[None, None] - v_te, axis=-1)  # (nt, ns + 1)
    if panel_chord is not None:
        # the span-mean travel of the trailing edge per step, in chordwise panels (the
        # tip's is larger: ``tip_wake_stretch`` in the result)
        u_mean = float(u_te.mean(axis=1).max())
        stretch = u_mean * dt / panel_chord
        if stretch > MAX_WAKE_STRETCH * (1 + 1e-12):
            need = int(np.ceil(u_mean / (MAX_WAKE_STRETCH * panel_chord) * kin.period))
            raise ParameterError(
                key[0], key[1], f"a step in which the trailing edge travels "
                f"at most {MAX_WAKE_STRETCH:g} chordwise panels relative to the air, mean "
                f"over the span (here {stretch:.3g}: at least {need} steps per cycle, or "
                "fewer chordwise panels; the wake's resolution limit)",
            )  # fmt: skip
    offsets = 0.25 * dt * u_te.mean(axis=1)
    tip_stretch = float(u_te[:, -1].max() * dt / panel_chord) if panel_chord else None
    stepper = Stepper(shape=(nc, ns), dt=dt, v_inf=v_inf, density=density, wake_rows=wake_rows,
                      core=core, wake=wake, initial_gamma="first")  # fmt: skip
    basis = system.basis
    phi = basis.values(xg, yg) @ V  # (npts, N)
    cen = _centres(g2).reshape(-1, 2)
    load_map = modes.left @ basis.values(cen[:, 0], cen[:, 1]).T  # (N, npanels)
    g_in = wing.inertial_load(rate, accel)  # (N, nt)
    if rotating_frame_terms and elastic:
        s = rate[:, 1] ** 2 + rate[:, 2] ** 2
        c = rate[:, 0] ** 2 + rate[:, 1] ** 2
        G = wing.modal_geometric_stiffness
    else:
        s = c = np.zeros(nt)
        G = None

    def surface(k, u, v):
        """Body-frame grid points and velocities at step k for eta = u, eta' = v."""
        rho = rho0.copy()
        if elastic:
            rho[:, 2] += phi @ u
            vel = np.cross(rate[k], rho)
            vel[:, 2] += phi @ v
        else:
            vel = v_rigid[k]
        W = frames[k]
        return (rho @ W.T).reshape(*shape, 3), (vel @ W.T).reshape(*shape, 3)

    def solve(k, u, v):
        p, vel = surface(k, u, v)
        off = offsets[k] if trailing == "chord" else 0.25 * dt * (v_inf - vel[-1])
        step = stepper.solve(p, vel, stepper.geometry(p, off), kutta_joukowski=False)
        if not elastic:
            return step, None, vel
        fz = step.panel_force.reshape(-1, 3) @ frames[k][:, 2]  # plate-normal components
        return step, load_map @ fz, vel

    def rotating(k, u):
        return (-(G @ u) * s[k] + u * c[k]) if G is not None else np.zeros(N)

    keep = sorted({int(j) for j in keep})
    if len(keep) > MAX_WAKE_FRAMES or (keep and not 0 <= keep[0] <= keep[-1] < nt):
        raise ParameterError("wake_frames", len(keep), f"at most {MAX_WAKE_FRAMES} steps")
    keep_set, snapshots = set(keep), []
    panel_force = np.zeros((nt, nc, ns, 3))
    pressure = np.zeros((nt, nc, ns))
    moment = np.zeros((nt, 3))
    force = np.zeros((nt, 3))
    force_kj = np.zeros((nt, 3))
    power = np.zeros(nt)
    eta = np.zeros((N, nt))
    eta_dot = np.zeros((N, nt))
    eta_ddot = np.zeros((N, nt))
    g_air = np.zeros((N, nt))
    iterations = np.ones(nt, dtype=int)
    work = {"air_work": 0.0, "inertial_work": 0.0, "rotating_work": 0.0, "dissipation": 0.0}
    if elastic and initial is not None and not frozen:
        eta[:, 0], eta_dot[:, 0] = (np.asarray(a, float) for a in initial)
    scale = 0.0
    step = None
    for k in range(nt):
        if k == 0 or not elastic:
            step, ga, vel = solve(k, eta[:, k], eta_dot[:, k])
            if elastic and not frozen:
                eta_ddot[:, 0] = (
                    g_in[:, 0] + ga + rotating(0, eta[:, 0]) - C * eta_dot[:, 0] - w**2 * eta[:, 0]
                )
        else:
            u0, v0, a0 = eta[:, k - 1], eta_dot[:, k - 1], eta_ddot[:, k - 1]
            K = np.diag(w**2) + (s[k] * G - c[k] * np.eye(N) if G is not None else 0.0)
            S = np.eye(N) + 0.5 * dt * np.diag(C) + 0.25 * dt**2 * K
            lu = sla.lu_factor(S)
            r0 = g_in[:, k] - C * (v0 + 0.5 * dt * a0) - K @ (u0 + dt * v0 + 0.25 * dt**2 * a0)
            a = a0 if k < 2 else 2 * a0 - eta_ddot[:, k - 2]  # predictor
            if frozen:
                a = np.zeros(N)
            res_old, omega = None, 0.5
            for it in range(1, MAX_COUPLING_ITERATIONS + 1):  # noqa: B007
                u = u0 + dt * v0 + 0.25 * dt**2 * (a0 + a)
                v = v0 + 0.5 * dt * (a0 + a)
                if frozen:
                    u, v = u0 * 0, v0 * 0
                step, ga, vel = solve(k, u, v)
                if frozen:
                    new = np.zeros(N)
                else:
                    new = sla.lu_solve(lu, r0 + ga)
                res = new - a
                scale = max(scale, float(np.abs(u).max()))
                change = 0.25 * dt**2 * float(np.abs(res).max())
                if change <= tolerance * max(scale, 1e-300) or frozen:
                    break
                if res_old is not None:
                    d = res - res_old
                    dd = float(d @ d)
                    if dd > 0:
                        omega = -omega * float(res_old @ d) / dd
                res_old = res
                a = a + omega * res
            else:
                raise ParameterError(
                    "uvlm.coupling_tolerance", tolerance, f"a tolerance the coupling passes "
                    f"reach: at t = {t[k]:.6g} s the change of eta is {change:.3g} of its "
                    f"scale after {MAX_COUPLING_ITERATIONS} passes (a larger tolerance, a "
                    "smaller step, or flapping.rigid = true)",
                )  # fmt: skip
            iterations[k] = it
            # the state of the accepted pass: eta'' from the last structural solve with the
            # loads of that pass (the modal equation holds exactly with them)
            an = new
            eta_ddot[:, k] = an
            eta[:, k] = u0 + dt * v0 + 0.25 * dt**2 * (a0 + an)
            eta_dot[:, k] = v0 + 0.5 * dt * (a0 + an)
        if elastic:
            g_air[:, k] = ga
            if k > 0:
                du = eta[:, k] - eta[:, k - 1]
                vm = 0.5 * (eta_dot[:, k] + eta_dot[:, k - 1])
                work["air_work"] += float(du @ (g_air[:, k] + g_air[:, k - 1])) / 2
                work["inertial_work"] += float(du @ (g_in[:, k] + g_in[:, k - 1])) / 2
                rw = rotating(k, eta[:, k]) + rotating(k - 1, eta[:, k - 1])
                work["rotating_work"] += float(du @ rw) / 2
                work["dissipation"] += dt * float(vm @ (C * vm))
        step = stepper.with_kutta_joukowski(step, vel)  # the accepted pass's
        force[k], force_kj[k], power[k] = step.force, step.force_kj, step.power
        panel_force[k] = step.panel_force
        pressure[k], moment[k] = step.pressure, step.moment
        if k in keep_set:
            p_k, _ = surface(k, eta[:, k], eta_dot[:, k])
            snapshots.append(WakeSnapshot(k, float(t[k]), p_k, step.wake_points.copy(),
                                          stepper.wake_gamma.copy()))  # fmt: skip
        if k < nt - 1:
            stepper.advance(step)

    def modal_energy(j):
        return 0.5 * float(eta_dot[:, j] @ eta_dot[:, j] + eta[:, j] @ (w**2 * eta[:, j]))

    work["energy_change"] = modal_energy(nt - 1) - modal_energy(0)
    terms = [abs(v) for v in work.values()]
    lhs = work["energy_change"] + work["dissipation"]
    rhs = work["air_work"] + work["inertial_work"] + work["rotating_work"]
    work["residual"] = abs(lhs - rhs) / max(max(terms), 1e-300)
    p_last, _ = surface(nt - 1, eta[:, -1], eta_dot[:, -1])
    return UvlmMarch(
        t, force, force_kj, power, eta, eta_dot, eta_ddot, g_air, g_in, rate, accel, s, c,
        iterations, work, step.wake_points, stepper.wake_gamma, p_last, panel_force,
        tip_stretch, moment, pressure, tuple(snapshots),
    )  # fmt: skip


def _tip_rows(system) -> tuple[np.ndarray, np.ndarray]:
    """(w, dw/dy) at the tip mid-chord per modal coordinate, each (N,)."""
    xt, yt = system.planform.tip_midchord
    basis = system.basis
    return basis.values(np.array([xt]), np.array([yt])), basis.values(
        np.array([xt]), np.array([yt]), dy=1
    )


def _trig(samples: np.ndarray, omega: float, t: np.ndarray) -> np.ndarray:
    """The trigonometric interpolant of periodic samples (M,) (t_k = k T / M) at times t."""
    M = samples.size
    c = np.fft.rfft(samples) / M
    c[1:] *= 2.0
    if M % 2 == 0:
        c[-1] = 0.0
    return np.real(c @ np.exp(1j * omega * np.multiply.outer(np.arange(c.size), t)))


def flap_uvlm(
    config, fl, modes, zeta, kin, wing, u, lift_dir, thrust_dir, helpers, wake_frames=None
) -> dict:
    """``dragonwing flap`` with ``air.model = "uvlm"``: the fields of the
    :class:`~dragonwing.flight.run.FlapResult` of the last of ``uvlm.cycles`` cycles
    marched from t = 0 (docs/uvlm.md, "Flapping"); the rigid wing beside the elastic one
    (unless ``flapping.rigid_reference`` is false: then its numbers are None), the vacuum
    periodic cycle beside both. ``helpers``: run.py's (kinematics keys echoed,
    inertial power, band-limited peak). ``wake_frames``: keep the lattice at that many
    evenly spaced steps of the last cycle (:func:`wake_steps`) in ``uvlm.snapshots``."""
    from ..aero.uvlm.cases import mesh
    from ..params import Uvlm
    from .periodic import PeriodicState, solve_periodic
    from .power import cycle_summary, power_balance

    _KINEMATICS_KEYS, _inertial_power, _peak = helpers

    uv, air = config.uvlm, config.air
    if air.added_mass != "none":  # the lattice carries the air's added mass itself
        raise ParameterError(
            "air.added_mass", air.added_mass, "'none' with air.model = 'uvlm' (the vortex "
            "lattice's dGamma/dt is the air's added mass)"
        )  # fmt: skip
    if uv.modes != Uvlm().modes:
        raise ParameterError(
            "uvlm.modes", uv.modes, f"the default {Uvlm().modes} on flap (the flapping wing "
            "keeps every mode of the plate, as with the other air models)"
        )  # fmt: skip
    if not fl.forward_flight and uv.wake == "prescribed":
        raise ParameterError(
            "uvlm.wake", uv.wake, "'free' when hovering (flapping.forward_flight = false): "
            "no free stream carries a prescribed wake away, the wing would flap through "
            "the sheets it shed, lying where they were shed (its lift falls cycle by cycle)"
        )  # fmt: skip
    system = modes.system
    m = mesh(config)
    T = kin.period
    n_c, dt, key = steps_per_cycle(config, T)
    cycles = int(uv.cycles)
    steps = cycles * n_c
    core = uv.core_radius * m.mean_chord
    common = {"wake_rows": uv.wake_rows, "core": core, "wake": uv.wake, "trailing": uv.trailing,
              "panel_chord": m.panel_chord, "key": key}  # fmt: skip
    rot, H = fl.rotating_frame_terms, fl.harmonics
    keep = [] if wake_frames is None else [steps - n_c + j for j in wake_steps(wake_frames, n_c)]
    rigid = None  # the run (flapping.rigid) or beside it unless rigid_reference = false
    if fl.rigid or fl.rigid_reference:
        rigid = march(wing, kin, m.points, u, air.density, dt, steps, elastic=False,
                      keep=keep if fl.rigid else (), **common)  # fmt: skip
    N = modes.angular_frequencies.size
    if fl.rigid:
        flex, vac_eta = rigid, np.zeros((N, 4 * H))
    else:
        vacuum = solve_periodic(wing, kin, zeta, H, rot, None, fl.tolerance)
        vac_eta = vacuum.eta
        flex = march(
            wing, kin, m.points, u, air.density, dt, steps, damping_ratio=zeta,
            rotating_frame_terms=rot, initial=(vacuum.eta[:, 0], vacuum.eta_dot[:, 0]),
            tolerance=uv.coupling_tolerance, keep=keep, **common,
        )  # fmt: skip
    last = slice(steps - n_c, steps)
    t_abs = flex.times[last]
    t = t_abs - t_abs[0]  # one period from the last cycle's start [s]
    tip, tip_y = (r @ modes.vectors for r in _tip_rows(system))
    w_tip = (tip @ flex.eta[:, last])[0]
    twist = (tip_y @ flex.eta[:, last])[0]
    w_vac = _trig((tip @ vac_eta)[0], kin.omega, t_abs)
    lift, thrust = flex.force[last] @ lift_dir, flex.force[last] @ thrust_dir
    f_r = None if rigid is None else rigid.force[last]  # None: rigid_reference = false
    lift_r, thrust_r = (None, None) if f_r is None else (f_r @ lift_dir, f_r @ thrust_dir)
    # the air's power and moment at the panels' centres (those of the modal loads)
    cen = _centres(m.points[..., :2]).reshape(-1, 2)
    phi_c = system.basis.values(cen[:, 0], cen[:, 1]) @ modes.vectors
    r = np.broadcast_to(kin.local(cen[:, 0], cen[:, 1]), (n_c, cen.shape[0], 3)).copy()
    r[..., 2] = (phi_c @ flex.eta[:, last]).T
    rate, accel = flex.rate[last], flex.accel[last]
    v_rot = np.cross(rate[:, None, :], r)
    frames = kin.frame(t_abs)
    F = np.einsum("nji,npj->npi", frames, flex.panel_force[last].reshape(n_c, -1, 3))
    p_moment = np.einsum("npi,npi->n", v_rot, F)
    p_air = -(p_moment + np.einsum("np,np->n", F[..., 2], (phi_c @ flex.eta_dot[:, last]).T))
    G = wing.modal_geometric_stiffness if rot else np.zeros((N, N))
    total_passes = int(flex.iterations.sum())
    state = PeriodicState(
        t, flex.eta[:, last], flex.eta_dot[:, last], flex.eta_ddot[:, last],
        flex.inertial[:, last], flex.air[:, last], flex.spin[last], flex.softening[last],
        rate, accel, total_passes, 0.0, np.asarray(zeta, float), G,
    )  # fmt: skip
    bal = power_balance(wing, kin, state, None, rot)
    p_drive = bal["inertial"] - p_moment
    resid = abs(p_drive.mean() - p_air.mean() - bal["mean_damping"] - bal["mean_membrane"])
    gross = float(np.abs(p_drive).mean())
    p_in = _inertial_power(wing, kin, rate, accel)
    energy = state.energy_terms(modes.angular_frequencies)
    per_cycle = [slice(j * n_c, (j + 1) * n_c) for j in range(cycles)]
    vac_peak = _peak((tip @ vac_eta)[0], H) if not fl.rigid else 0.0
    summary = {
        "frequency_hz": fl.frequency,
        "kinematics_preset": fl.preset,
        "kinematics": {k: getattr(fl, k) for k in _KINEMATICS_KEYS},
        "air_model": "uvlm",
        "added_mass": air.added_mass,
        "rigid": fl.rigid,
        "rotating_frame_terms": rot,
        "forward_flight": fl.forward_flight,
        "harmonics": H,
        "iterations": total_passes,
        "first_natural_frequency_hz": float(modes.frequencies_hz[0]),
        "max_tip_deflection": float(np.abs(w_tip).max()),
        "max_tip_twist_deg": float(np.degrees(np.arctan(np.abs(twist).max()))),
        "max_tip_deflection_vacuum": vac_peak,
        "max_tip_deflection_air_part": float(np.abs(w_tip - w_vac).max()),
        **cycle_summary(lift, thrust, lift_r, thrust_r, p_air, p_in, energy),
        "mean_drive_power": float(p_drive.mean()),
        "mean_membrane_power": bal["mean_membrane"],
        "power_balance_residual": float(resid / gross) if gross > 0 else 0.0,
        "peak_thrust": float(thrust.max()),
        "mean_lift_kutta_joukowski": float((flex.force_kj[last] @ lift_dir).mean()),
        "mean_thrust_kutta_joukowski": float((flex.force_kj[last] @ thrust_dir).mean()),
        "cycle_mean_lift": [float((flex.force[c] @ lift_dir).mean()) for c in per_cycle],
        "cycle_mean_thrust": [float((flex.force[c] @ thrust_dir).mean()) for c in per_cycle],
        "cycle_mean_lift_rigid": None
        if rigid is None
        else [float((rigid.force[c] @ lift_dir).mean()) for c in per_cycle],
        "uvlm": {
            "cycles": cycles,
            "steps_per_cycle": n_c,
            "time_step_s": dt,
            "chordwise_panels": uv.chordwise_panels,
            "spanwise_panels": uv.spanwise_panels,
            "wake": uv.wake,
            "wake_rings": int(flex.wake_gamma.size),
            "core_radius_m": core,
            "tip_wake_stretch": flex.tip_wake_stretch,
            "coupling_tolerance": uv.coupling_tolerance,
            "coupling_passes_max": int(flex.iterations.max()),
            "coupling_passes_mean": float(flex.iterations.mean()),
            "coupled_energy_residual": float(flex.energy["residual"]),
            "air_work_j": float(flex.energy["air_work"]),
        },
    }
    warnings = ()
    shots = tuple(WakeSnapshot(sn.step, sn.time - float(t_abs[0]), sn.points, sn.wake_points,
                               sn.wake_gamma) for sn in flex.snapshots)  # fmt: skip
    lattice = FlapLattice(
        t, flex.force[last], flex.force_kj[last], flex.moment[last], flex.power[last],
        flex.pressure[last], flex.points, flex.wake_points, flex.wake_gamma, shots,
    )  # fmt: skip
    return {
        "uvlm": lattice,
        "config": config, "times": t, "tip_deflection": w_tip, "tip_twist": twist,
        "tip_deflection_vacuum": w_vac, "lift": lift, "thrust": thrust, "lift_rigid": lift_r,
        "thrust_rigid": thrust_r, "aerodynamic_power": p_air, "inertial_power": p_in,
        "summary": summary, "state": state, "warnings": warnings, "drive_power": p_drive,
    }  # fmt: skip
