"""Time marching of the unsteady vortex-lattice method (Katz & Plotkin §13.12).

The frame is the wing's (its undeformed position fixed); the air far from the wing moves
with the constant free stream V_inf. At each step k (time t_k):

1. The surface is at its grid ``points[k]``, moving with ``velocities[k]`` (the rigid
   motion and the deflection, both in this frame).
2. The wake, shed in earlier steps, keeps its rings' circulations (Kelvin: each ring is a
   material loop); its first row of corners is the current trailing edge of the rings.
3. The zero normal velocity at the collocation points (K&P Eq. 13.116 in the form of
   §13.12; equation number unverified)::

       sum_m a_km Gamma_m = -(V_inf - V_surface + V_wake)_k . n_k

   gives the ring circulations Gamma; a_km is the normal-wash of unit ring m at point k.
4. Loads: the pressure jump of the unsteady Bernoulli equation on each panel (K&P
   §13.12, the panel form of Eq. 13.150; equation number unverified)::

       dp_ij = rho [ Q_ij . tau_c (Gamma_ij - Gamma_i-1,j) / dc_ij
                   + Q_ij . tau_s (Gamma_ij - Gamma_i,j-1) / ds_ij
                   + dGamma_ij / dt (A_ring,ij / A_ij) ]

   with Q = V_inf - V_surface + V_wake at the collocation point (the bound rings of a
   flat lattice induce no velocity in its plane) and dGamma/dt acting over the ring's
   own area A_ring (the potential jump Gamma lies on the ring, a quarter panel aft of the
   panel; the trailing ring ends at the trailing-edge segment, U dt / 4 behind the edge,
   so that it is shorter than the panel when U dt < dc), plus, on the last row, the force of
   the trailing-edge segment rho Q . tau_c (Gamma_w0 - Gamma_TE) / dc: there the last
   ring's trailing leg and the first wake ring's leading leg (the vortex shed in the
   step, Gamma_w0 the trailing circulation of the step before) lie on one line, of net
   circulation -dt dGamma_TE/dt (zero in steady flow). The panel force is dp A n.
   Beside it, the Kutta-Joukowski force rho Gamma_s (V x l_s) of every bound segment at
   its midpoint, the trailing-edge one with the same net circulation (V: the free
   stream minus the surface's motion plus the velocity induced by every ring) plus
   rho dGamma/dt A_ring n: its component along the stream is the drag (induced drag and
   leading-edge suction included), its spanwise one the side force.
   Why the trailing-edge segment: the force of the air on the wing is minus the rate
   of change of the impulse rho int x x omega of all the vorticity, the wake's included
   (Saffman, *Vortex Dynamics*, §3.2; section unverified). Over one step of the lattice
   (2-D, prescribed wake: the bound vortices gamma_j at x_j, the step's shed vortex held
   at the trailing-edge segment x_e, the older wake moving with U) it changes by
   dt [rho U Gamma_TE(k-1) + rho sum_j (x_e - x_j) dgamma_j / dt]: the panel sum above
   (sum_j (x_e - x_j) dgamma_j = sum_i L_i dGamma_i, L_i the rings' lengths), whose
   circulatory part is rho U Gamma_TE(k) without the trailing segment. With both left
   out, the heaving wing's lift amplitude was 15 % too high at 4 x 16 panels (dt = dc /
   U), and the impact's added mass a quarter panel too long (docs/uvlm.md, "Loads";
   tests/test_uvlm_loads.py checks the force against -rho dI/dt of the lattice). These
   loads belong to the middle of the step (t_k - dt / 2): :func:`at_step_time` moves
   them to t_k (second order in dt).
5. Kutta condition: the trailing row sheds: the new first wake ring takes the trailing
   rings' circulation of this step (the wake's first ring spans the trailing edge's
   positions at two successive steps); then every wake corner moves with the local
   velocity over dt (``free``: V_inf plus the velocity induced by the wing and the wake;
   ``prescribed``: V_inf alone). Rings beyond ``wake_rows`` are dropped (oldest first).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
import scipy.linalg as sla

from ...errors import ParameterError
from .biot_savart import induced_velocity, unit_velocities
from .geometry import Lattice, _cross, _norm, incidence, lattice, segments

__all__ = ["StepLoads", "Stepper", "UvlmHistory", "at_step_time", "simulate", "steady"]


@dataclass(frozen=True, repr=False)
class UvlmHistory:
    """Histories of a UVLM run (SI units; nt steps, nc x ns panels).

    Attributes
    ----------
    times : ndarray, shape (nt,)
        [s].
    force : ndarray, shape (nt, 3)
        Sum of the panel forces dp A n of the unsteady Bernoulli equation [N].
    force_kj : ndarray, shape (nt, 3), or None
        Sum of the Kutta-Joukowski forces of the bound segments plus the unsteady term [N]
        (None when not asked for).
    power : ndarray, shape (nt,)
        Power of the air on the wing, sum of the panel forces dotted with the collocation
        points' velocities [W].
    gamma : ndarray, shape (nt, nc, ns)
        Ring circulations [m^2/s].
    pressure : ndarray, shape (nt, nc, ns)
        Pressure jump dp (lower minus upper side, along +n) [Pa].
    area : ndarray, shape (nc, ns)
        Panel areas at the last step [m^2].
    wake_points : ndarray, shape (m + 1, ns + 1, 3)
        The wake's corners at the last step [m] (first row: the trailing edge's rings).
    wake_gamma : ndarray, shape (m, ns)
        Its ring circulations [m^2/s].
    moment : ndarray, shape (nt, 3), or None
        Moment of the panel forces about ``moment_point`` [N m] (the parts of each panel's
        force where their vorticity lies: docs/uvlm.md, "Outputs").
    moment_point : ndarray, shape (3,), or None
        The point of ``moment`` [m], in the frame of ``points``.
    points : ndarray, shape (nc + 1, ns + 1, 3), or None
        The surface grid at the last step [m].
    """

    times: np.ndarray
    force: np.ndarray
    force_kj: np.ndarray
    power: np.ndarray
    gamma: np.ndarray
    pressure: np.ndarray
    area: np.ndarray
    wake_points: np.ndarray
    wake_gamma: np.ndarray
    moment: np.ndarray | None = None
    moment_point: np.ndarray | None = None
    points: np.ndarray | None = None


def _wake_lattice(lat: Lattice, rows: np.ndarray) -> np.ndarray:
    return np.concatenate([lat.corners[-1:], rows]) if rows.size else lat.corners[-1:]


def _influence(lat: Lattice, core: float, E: np.ndarray) -> np.ndarray:
    a, b, _ = segments(lat.corners, np.zeros(lat.shape))
    u = unit_velocities(lat.collocation.reshape(-1, 3), a, b, core)
    un = np.einsum("pji,pi->pj", u, lat.normal.reshape(-1, 3))
    return un @ E


#: Largest distance [relative to the grid's size] of a grid from a rigid motion of the
#: one the influence matrix was factored on, for which the factors are reused.
RIGID_TOLERANCE = 1e-12


def _rigidly_moved(p, q) -> bool:
    """Whether grid ``p`` is a proper rigid motion (rotation and translation) of grid
    ``q``, both (nc + 1, ns + 1, 3), to ``RIGID_TOLERANCE``: then its influence
    matrix (normal-wash of unit rings at the collocation points, invariant under a rigid
    motion) is q's, and its LU factors are reused. The fit of p onto q is Kabsch's (W.
    Kabsch 1976, "A solution for the best rotation to relate two sets of vectors", Acta
    Cryst. A32: 922-923): the SVD of the 3 x 3 cross-covariance of the centred grids."""
    p, q = p.reshape(-1, 3), q.reshape(-1, 3)
    pc, qc = p - p.mean(axis=0), q - q.mean(axis=0)
    size = float(np.abs(qc).max())
    if size == 0.0 or RIGID_TOLERANCE < 0.0:
        return False
    # a rigid motion keeps each point's distance from the centroid: a grid that changes
    # one by more than the fit below allows (sqrt(3) tol size, each point's distance) is
    # not one, and needs no SVD (a deforming wing, every step: the same answer, sooner)
    if np.abs(_norm(pc) - _norm(qc)).max() > 4.0 * RIGID_TOLERANCE * size:
        return False
    u, _, vt = np.linalg.svd(qc.T @ pc)
    d = np.sign(np.linalg.det(u @ vt))  # a proper rotation: no reflection
    rot = u @ np.diag([1.0, 1.0, d]) @ vt
    return bool(np.abs(qc @ rot - pc).max() <= RIGID_TOLERANCE * size)


def _wake_velocity(points, corners, gamma, core):
    if gamma.size == 0:
        return np.zeros((np.asarray(points).reshape(-1, 3).shape[0], 3))
    a, b, s = segments(corners, gamma)
    return induced_velocity(points, a, b, s, core)


def _loads(lat, gamma, dgdt, q, rho, shed=None, origin=None):
    """Unsteady Bernoulli loads of one step: (pressure jump (nc, ns) [Pa], panel forces
    (nc, ns, 3) [N], moment (3,) [N m] about ``origin``).

    ``shed`` (ns,) is the net circulation of the trailing-edge segment, where the last
    bound ring's trailing leg and the first wake ring's leading leg (the newest shed
    vortex) lie: the first wake ring's circulation minus the trailing rings' [m^2/s]
    (None: 0, a steady wake). Its force rho (Q . tau_c) shed dc, carried by the last row,
    is the rate of change of the impulse of the vortex the step holds on the edge
    (docs/uvlm.md, "Loads"); zero in steady flow. The moment takes each part of dp A n
    where its vorticity lies: the chordwise-gradient part on the ring's leading segment
    (the panel's quarter chord), the trailing part on the trailing-edge segment, the
    spanwise-gradient and the dGamma/dt parts at the collocation point."""
    gi = gamma - np.concatenate([np.zeros((1, gamma.shape[1])), gamma[:-1]], axis=0)
    gj = gamma - np.concatenate([np.zeros((gamma.shape[0], 1)), gamma[:, :-1]], axis=1)
    qc = np.einsum("ijk,ijk->ij", q, lat.chord_tangent)
    qs = np.einsum("ijk,ijk->ij", q, lat.span_tangent)
    bound = rho * qc * gi / lat.chord_length
    trailing = np.zeros_like(bound)
    if shed is not None:
        trailing[-1] = rho * qc[-1] * np.asarray(shed, float) / lat.chord_length[-1]
    span = rho * qs * gj / lat.span_length
    unsteady = rho * dgdt * _ring_area(lat) / lat.area
    dp = bound + trailing + span + unsteady
    an = lat.area[..., None] * lat.normal
    o = np.zeros(3) if origin is None else np.asarray(origin, float)
    r = lat.corners
    lead = 0.5 * (r[:-1, :-1] + r[:-1, 1:]) - o
    te = 0.5 * (r[-1, :-1] + r[-1, 1:]) - o
    centre = 0.25 * (r[:-1, :-1] + r[1:, :-1] + r[1:, 1:] + r[:-1, 1:]) - o
    moment = (
        _cross(lead, bound[..., None] * an).sum(axis=(0, 1))
        + _cross(te, trailing[-1][:, None] * an[-1]).sum(axis=0)
        + _cross(lat.collocation - o, span[..., None] * an).sum(axis=(0, 1))
        + _cross(centre, unsteady[..., None] * an).sum(axis=(0, 1))
    )
    return dp, dp[..., None] * an, moment


def _ring_area(lat) -> np.ndarray:
    """Area [m^2] (nc, ns) of each vortex ring: the panel's, shifted a quarter panel aft,
    but the trailing row's ends at the trailing-edge segment (U dt / 4 behind the edge in
    the time marching): the area over which the ring's potential jump Gamma lies."""
    r = lat.corners
    d1 = r[1:, 1:] - r[:-1, :-1]
    d2 = r[:-1, 1:] - r[1:, :-1]
    return 0.5 * _norm(_cross(d2, d1))


def at_step_time(half, previous_half):
    """Loads at the step's time t_k from those of the step (t_k-1, t_k] and of the one
    before, both of which belong to the middle of their steps (the rate of change of the
    vortex system's impulse over a step, docs/uvlm.md "Loads"): 3/2 half - 1/2 previous,
    second order in dt (arrays of any one shape)."""
    return 1.5 * np.asarray(half) - 0.5 * np.asarray(previous_half)


def _kj_force(lat, gamma, corner_vel, wake_corners, wake_gamma, v_inf, dgdt, rho, core):
    """Kutta-Joukowski force of the bound segments plus the unsteady term [N], (3,)."""
    a, b, s = segments(lat.corners, gamma)
    mid = 0.5 * (a + b)
    va, vb, _ = segments(corner_vel, np.zeros(gamma.shape))
    vmid = 0.5 * (va + vb)
    ind = induced_velocity(mid, a, b, s, core)
    if wake_gamma.size:  # the wake's first ring shares the trailing-edge segments
        ind = ind + _wake_velocity(mid, wake_corners, wake_gamma, core)
        nr, nte = gamma.shape
        s = s.copy()
        s[nr * nte : (nr + 1) * nte] += wake_gamma[0]  # the net, shed vortex there
    v = v_inf[None, :] - vmid + ind
    f = rho * s[:, None] * np.cross(v, b - a)
    unsteady = rho * ((dgdt * _ring_area(lat))[..., None] * lat.normal).sum(axis=(0, 1))
    return f.sum(axis=0) + unsteady


@dataclass(frozen=True, repr=False)
class StepLoads:
    """The solution of one UVLM step (:meth:`Stepper.solve`), SI units.

    Attributes
    ----------
    lattice : Lattice
        The panels of the step.
    gamma, dgdt : ndarray, shape (nc, ns)
        Ring circulations [m^2/s] and their rate [m^2/s^2].
    pressure : ndarray, shape (nc, ns)
        Pressure jump dp along +n [Pa].
    panel_force : ndarray, shape (nc, ns, 3)
        dp A n [N].
    force : ndarray, shape (3,)
        Their sum [N].
    force_kj : ndarray, shape (3,), or None
        The Kutta-Joukowski force of the bound segments plus the unsteady term [N].
    power : float
        Power of the air on the wing, the panel forces dotted with the collocation points'
        velocities [W].
    surface_velocity : ndarray, shape (nc, ns, 3)
        The surface's velocity at the collocation points [m/s].
    wake_points : ndarray, shape (m + 1, ns + 1, 3)
        The wake's corners the step saw [m] (first row: the trailing edge's rings).
    moment : ndarray, shape (3,)
        Moment of the panel forces about the stepper's ``moment_point`` [N m].
    half : dict
        The loads before :func:`at_step_time` (those of the step's middle).

    The loads of a step are the rate of change of the lattice's impulse over it, which
    belong to its middle (t - dt / 2); pressure, panel_force, force, force_kj, power and
    moment are moved to the step's time t with the accepted step before (:func:`at_step_time`;
    not after an impulsive start's first step, which carries the start's impulse).
    """

    lattice: Lattice
    gamma: np.ndarray
    dgdt: np.ndarray
    pressure: np.ndarray
    panel_force: np.ndarray
    force: np.ndarray
    force_kj: np.ndarray | None
    power: float
    surface_velocity: np.ndarray
    wake_points: np.ndarray
    moment: np.ndarray | None = None
    half: dict | None = None


class Stepper:
    """The UVLM one step at a time (module docstring): :meth:`solve` the step for the
    surface's points and velocities (no change of state: a coupled iteration may call it
    as often as it needs), then :meth:`advance` with the accepted step (dGamma/dt's
    reference, the Kutta shedding and the wake's convection over dt).

    Parameters
    ----------
    shape : tuple of int
        (nc, ns), the panels.
    dt : float
        Step [s] (0: a single step, no dGamma/dt).
    v_inf : array_like, shape (3,)
        Free stream [m/s] of the frame.
    density : float
        Air density [kg/m^3].
    wake_rows, core, wake, initial_gamma, kutta_joukowski
        As in :func:`simulate`.
    trailing_offset : float, optional
        The trailing-edge rings' offset beyond the edge [m] (default U dt / 4, U the free
        stream's speed; :func:`~dragonwing.aero.uvlm.geometry.ring_corners`).
    moment_point : array_like, shape (3,)
        Point [m] of the steps' moments (default the frame's origin).
    """

    def __init__(
        self,
        shape,
        dt: float,
        v_inf,
        density: float,
        *,
        wake_rows: int,
        core: float = 0.0,
        wake: str = "free",
        initial_gamma=None,
        kutta_joukowski: bool = True,
        trailing_offset: float | None = None,
        moment_point=(0.0, 0.0, 0.0),
    ) -> None:
        nc, ns = (int(n) for n in shape)
        self.shape = (nc, ns)
        self.dt = float(dt)
        self.v_inf = np.asarray(v_inf, dtype=float)
        self.density = density
        self.wake_rows = wake_rows
        self.core = core
        self.wake = wake
        self.kutta_joukowski = kutta_joukowski
        self.E = incidence(nc, ns)
        self.rows = np.zeros((0, ns + 1, 3))
        self.wake_gamma = np.zeros((0, ns))
        first = isinstance(initial_gamma, str) and initial_gamma == "first"
        if initial_gamma is None:
            self.prev = np.zeros((nc, ns))
        elif first:
            self.prev = None  # the first step's own
        else:
            self.prev = np.asarray(initial_gamma, float)
        if trailing_offset is None:
            dt = self.dt
            trailing_offset = 0.25 * float(np.linalg.norm(self.v_inf)) * dt if dt > 0 else None
        self.trailing_offset = trailing_offset
        self._factored = None  # (grid, trailing offset, LU) of the last factorisation
        self.moment_point = np.asarray(moment_point, dtype=float)
        # the accepted step's loads of its middle, for at_step_time (None: the first
        # step, or the step after an impulsive start's first, which carries its impulse)
        self._last_half: dict | None = None
        self._impulsive_first = initial_gamma is None

    def geometry(self, points, trailing_offset=None) -> tuple[Lattice, tuple]:
        """(lattice, LU factors of its influence matrix) of the grid ``points``; the
        trailing offset [m] of the stepper unless given. The factors of the last grid
        factored are reused when ``points`` is a rigid motion of it (a fixed, heaving or
        rigidly flapping wing: factored once; ``_rigidly_moved``)."""
        off = self.trailing_offset if trailing_offset is None else trailing_offset
        lat = lattice(points, off)
        last = self._factored
        # a displaced trailing row (an array offset): reused only if the rings moved rigidly
        key, ref = ("displaced", lat.corners) if np.ndim(off) == 2 else (off, lat.points)
        if last is None or last[1] != key or not _rigidly_moved(ref, last[0]):
            lu = sla.lu_factor(_influence(lat, self.core, self.E))
            self._factored = last = (ref.copy(), key, lu)
        return lat, last[2]

    def solve(self, points, velocities, geometry=None, kutta_joukowski=None) -> StepLoads:
        """The step's circulations and loads for the grid ``points`` (nc + 1, ns + 1, 3)
        [m] moving at ``velocities`` (same shape) [m/s]; ``geometry``: the
        :meth:`geometry` of ``points`` when the caller has it (a fixed wing);
        ``kutta_joukowski``: the segment forces (default: the stepper's choice; a coupled
        iteration leaves them to the accepted pass, :meth:`with_kutta_joukowski`)."""
        nc, ns = self.shape
        lat, lu = self.geometry(points) if geometry is None else geometry
        vg = velocities
        v_inf, wg, core, density, dt = self.v_inf, self.wake_gamma, self.core, self.density, self.dt
        corners = _wake_lattice(lat, self.rows)
        vs = lat.at_collocation(vg)
        cp = lat.collocation.reshape(-1, 3)
        vw = _wake_velocity(cp, corners, wg, core).reshape(nc, ns, 3)
        rhs = -np.einsum("ijk,ijk->ij", v_inf - vs + vw, lat.normal).ravel()
        g = sla.lu_solve(lu, rhs).reshape(nc, ns)
        prev = g if self.prev is None else self.prev
        dgdt = (g - prev) / dt if dt > 0 else np.zeros_like(g)
        shed = (wg[0] if wg.size else prev[-1]) - g[-1]  # the trailing-edge segment's
        dp, f, mom = _loads(lat, g, dgdt, v_inf - vs + vw, density, shed, self.moment_point)
        half = {"pressure": dp, "panel_force": f, "force": f.sum(axis=(0, 1)),
                "power": float(np.einsum("ijk,ijk->", f, vs)), "moment": mom}  # fmt: skip
        last = self._last_half
        at = {k: at_step_time(v, last[k]) if last else v for k, v in half.items()}
        at["power"] = float(at["power"])
        step = StepLoads(
            lat, g, dgdt, at["pressure"], at["panel_force"], at["force"], None, at["power"],
            vs, corners, at["moment"], half,
        )  # fmt: skip
        kj = self.kutta_joukowski if kutta_joukowski is None else kutta_joukowski
        return self.with_kutta_joukowski(step, vg) if kj else step

    def with_kutta_joukowski(self, step: StepLoads, velocities) -> StepLoads:
        """``step`` with its Kutta-Joukowski force (the grid's ``velocities`` [m/s])."""
        vg = velocities
        corner_vel = np.empty_like(vg)  # the grid's velocity moved to the ring corners
        corner_vel[:-1] = vg[:-1] + 0.25 * (vg[1:] - vg[:-1])
        corner_vel[-1] = vg[-1]
        fkj = _kj_force(
            step.lattice, step.gamma, corner_vel, step.wake_points, self.wake_gamma,
            self.v_inf, step.dgdt, self.density, self.core,
        )  # fmt: skip
        half = {**step.half, "force_kj": fkj}
        last = self._last_half
        if last and last.get("force_kj") is not None:
            fkj = at_step_time(fkj, last["force_kj"])
        return replace(step, force_kj=fkj, half=half)

    def advance(self, step: StepLoads) -> None:
        """Accept ``step``: its circulations become dGamma/dt's reference, the trailing
        row sheds (Kutta) and every wake corner moves over dt."""
        lat, g, corners, wg = step.lattice, step.gamma, step.wake_points, self.wake_gamma
        v_inf, core, dt = self.v_inf, self.core, self.dt
        self.prev = g
        if self._impulsive_first:  # the start's impulse: not extrapolated from
            self._impulsive_first = False
        else:
            self._last_half = step.half
        new_g = np.concatenate([g[-1:], wg])[: self.wake_rows]
        if self.wake == "free":
            a, b, s = segments(lat.corners, g)
            if wg.size:
                a2, b2, s2 = segments(corners, wg)
                a, b, s = np.concatenate([a, a2]), np.concatenate([b, b2]), np.concatenate([s, s2])
            ind = induced_velocity(corners.reshape(-1, 3), a, b, s, core)
            vel = v_inf + ind.reshape(corners.shape)
        else:
            vel = np.broadcast_to(v_inf, corners.shape)
        self.rows = (corners + dt * vel)[: self.wake_rows]
        self.wake_gamma = new_g


def simulate(
    points,
    velocities,
    times,
    v_inf,
    density: float,
    *,
    wake_rows: int,
    core: float = 0.0,
    wake: str = "free",
    initial_gamma=None,
    kutta_joukowski: bool = True,
    moment_point=(0.0, 0.0, 0.0),
    trailing: str = "chord",
) -> UvlmHistory:
    """March the UVLM over ``times`` (nt,) [s], equally spaced (a :class:`Stepper`).

    Parameters
    ----------
    points, velocities : ndarray, shape (nc + 1, ns + 1, 3) or (nt, nc + 1, ns + 1, 3)
        The surface grid [m] and its velocity [m/s] in the wing's frame, constant (a rigid
        fixed wing: the matrix is factored once) or at each step.
    times : ndarray, shape (nt,)
        Step times [s]; the first is the start (no wake yet).
    v_inf : array_like, shape (3,)
        Free stream [m/s].
    density : float
        Air density [kg/m^3].
    wake_rows : int
        Most wake rings kept per span station (the oldest dropped).
    core : float
        Vatistas core radius [m] of every segment (0: singular).
    wake : {"free", "prescribed"}
        Wake corners convected by the local velocity, or by the free stream alone.
    initial_gamma : ndarray, shape (nc, ns), or "first", optional
        Circulation before the first step, for dGamma/dt of the first step (default 0:
        an impulsive start, its added-mass impulse in the first step's force as
        rho Gamma A / dt); "first": the first step's own (no impulse in the forces).
    kutta_joukowski : bool
        Also the segment forces (drag, side force): one more velocity evaluation per step
        at the bound segments; without, ``force_kj`` is None.
    moment_point : array_like, shape (3,)
        Point [m] of the moment history (default the origin of the frame: on the
        dragonwing wing, the root's leading edge).
    trailing : {"chord", "relative"}
        Where the trailing row of rings ends, the latest shed vortex: ``"chord"`` (the
        default) U dt / 4 beyond the edge along the last panels' chord; ``"relative"``
        at a quarter of the edge's travel relative to the air in the step,
        (V_inf - v_TE) dt / 4 with v_TE the grid's velocity at the edge, on the path
        along which the step's wake leaves the edge (PteraSoftware's placement, after
        T. Lambert's thesis, pp. 37-39, as its source says: unverified). The two differ
        where the edge moves across the chord (a flapping or heaving wing), by
        ``|v_TE| dt / 4``: first order in dt, both converge to one limit; in the flapping
        wing's mean lift their difference grows as the amplitude squared
        (docs/uvlm_comparison.md, "A rigid flapping wing").
    """
    if trailing not in ("chord", "relative"):
        raise ParameterError("trailing", trailing, "chord or relative")
    t = np.asarray(times, dtype=float)
    dt = float(t[1] - t[0]) if t.size > 1 else 0.0
    p_all = np.asarray(points, dtype=float)
    v_all = np.asarray(velocities, dtype=float)
    moving = p_all.ndim == 4
    nc, ns = p_all.shape[-3] - 1, p_all.shape[-2] - 1
    stepper = Stepper(
        (nc, ns), dt, v_inf, density, wake_rows=wake_rows, core=core, wake=wake,
        initial_gamma=initial_gamma, kutta_joukowski=kutta_joukowski,
        moment_point=moment_point,
    )  # fmt: skip
    nt = t.size
    force = np.zeros((nt, 3))
    force_kj = np.zeros((nt, 3))
    power = np.zeros(nt)
    moment = np.zeros((nt, 3))
    gammas = np.zeros((nt, nc, ns))
    press = np.zeros((nt, nc, ns))
    geom = step = None
    for k in range(nt):
        p = p_all[k] if moving else p_all
        vg = v_all[k] if v_all.ndim == 4 else v_all
        if trailing == "relative" and dt > 0:  # the edge's travel relative to the air / 4
            geom = stepper.geometry(p, 0.25 * dt * (stepper.v_inf - vg[-1]))
        elif moving or geom is None:
            geom = stepper.geometry(p)
        step = stepper.solve(p, vg, geom)
        force[k], power[k], moment[k] = step.force, step.power, step.moment
        if kutta_joukowski:
            force_kj[k] = step.force_kj
        gammas[k], press[k] = step.gamma, step.pressure
        if k == nt - 1:
            break
        stepper.advance(step)
    kj = force_kj if kutta_joukowski else None
    return UvlmHistory(
        t, force, kj, power, gammas, press, step.lattice.area, step.wake_points,
        stepper.wake_gamma, moment, stepper.moment_point, step.lattice.points,
    )  # fmt: skip


def steady(
    points, v_inf, density: float, wake_length: float, core: float = 0.0,
    moment_point=(0.0, 0.0, 0.0),
):  # fmt: skip
    """Steady solution: a flat wake of ``wake_length`` [m] along V_inf from the trailing
    edge, each span station's wake ring of the trailing ring's circulation (the horseshoe
    limit of a long impulsive start, K&P §12.3). Returns a one-step :class:`UvlmHistory`
    (its moment about ``moment_point`` [m])."""
    p = np.asarray(points, dtype=float)
    v_inf = np.asarray(v_inf, dtype=float)
    lat = lattice(p)
    nc, ns = lat.shape
    E = incidence(nc, ns)
    A = _influence(lat, core, E)
    te = lat.corners[-1]
    wake = np.stack([te, te + wake_length * v_inf / np.linalg.norm(v_inf)])
    aw, bw, _ = segments(wake, np.zeros((1, ns)))
    uw = unit_velocities(lat.collocation.reshape(-1, 3), aw, bw, core)
    A[:, (nc - 1) * ns :] += np.einsum("pji,pi->pj", uw, lat.normal.reshape(-1, 3)) @ incidence(
        1, ns
    )
    rhs = -np.einsum("ijk,ijk->ij", np.broadcast_to(v_inf, lat.normal.shape), lat.normal).ravel()
    g = np.linalg.solve(A, rhs).reshape(nc, ns)
    wg = g[-1:]
    vw = _wake_velocity(lat.collocation.reshape(-1, 3), wake, wg, core).reshape(nc, ns, 3)
    zero = np.zeros_like(g)
    dp, f, mom = _loads(lat, g, zero, v_inf + vw, density, wg[0] - g[-1], moment_point)
    fkj = _kj_force(lat, g, np.zeros_like(p), wake, wg, v_inf, zero, density, core)
    return UvlmHistory(
        np.zeros(1), f.sum(axis=(0, 1))[None], fkj[None], np.zeros(1), g[None], dp[None],
        lat.area, wake, wg, mom[None], np.asarray(moment_point, float), lat.points,
    )  # fmt: skip
