"""Exact modal solution for the rectangular pressure pulse (paper Eqs. 20-23).

In modal coordinates ``d = V q`` the equation M d'' + K d = f(t) decouples into
``q_k'' + omega_k^2 q_k = g_k H(t0 - t)`` with ``g = (M V)^-1 f``.

Phase I (0 <= t <= t0, load on), from q(0) = q0, q'(0) = v0::

    q(t)  = q_s + (q0 - q_s) cos(omega t) + (v0 / omega) sin(omega t),   q_s = g / omega^2
    q'(t) = -(q0 - q_s) omega sin(omega t) + v0 cos(omega t)

Phase II (t > t0, free vibration from the state (q1, v1) at t0, Eq. 23)::

    q(t)  = q1 cos(omega tau) + (v1 / omega) sin(omega tau),   tau = t - t0

and in both phases ``q'' = g H(t0 - t) - omega^2 q``. No time stepping: the
solution is exact for the discrete system at any time, to round-off.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .errors import ParameterError
from .modes import Modes

__all__ = ["ImpulseSolution", "ModalHistory", "Response", "solve_impulse"]


@dataclass(frozen=True)
class ModalHistory:
    """Modal coordinates sampled at ``times``.

    Attributes
    ----------
    times : ndarray, shape (nt,)
        [s].
    q, qdot, qddot : ndarray, shape (nt, N)
        q [kg^1/2 m], its first and second time derivatives.
    """

    times: np.ndarray
    q: np.ndarray
    qdot: np.ndarray
    qddot: np.ndarray


@dataclass(frozen=True)
class Response:
    """Physical response at points and times.

    Attributes
    ----------
    times : ndarray, shape (nt,)
        [s].
    x, y : ndarray, shape (npts,)
        Point coordinates [m].
    displacement : ndarray, shape (nt, npts)
        w [m].
    velocity : ndarray, shape (nt, npts)
        dw/dt [m/s].
    acceleration : ndarray, shape (nt, npts)
        d^2w/dt^2 [m/s^2].
    """

    times: np.ndarray
    x: np.ndarray
    y: np.ndarray
    displacement: np.ndarray
    velocity: np.ndarray
    acceleration: np.ndarray


@dataclass(frozen=True)
class ImpulseSolution:
    """Response of the discrete plate to a rectangular pulse of duration t0.

    Attributes
    ----------
    modes : Modes
        Modal decomposition used.
    duration : float
        t0 [s].
    modal_force : ndarray, shape (N,)
        g = (M V)^-1 f during the pulse.
    q0, v0 : ndarray, shape (N,)
        Modal initial displacement and velocity at t = 0.
    q1, v1 : ndarray, shape (N,)
        Modal displacement and velocity at t = t0 (start of Phase II).
    """

    modes: Modes
    duration: float
    modal_force: np.ndarray
    q0: np.ndarray
    v0: np.ndarray
    q1: np.ndarray
    v1: np.ndarray

    def modal(self, times) -> ModalHistory:
        """Modal coordinates at ``times`` [s] (any order, shape (nt,))."""
        t = np.atleast_1d(np.asarray(times, dtype=float))
        if t.ndim != 1 or not np.all(np.isfinite(t)) or np.any(t < 0):
            raise ParameterError("times", "array", "a 1-D array of finite times >= 0 [s]")
        w = self.modes.angular_frequencies
        g = self.modal_force
        qs = g / w**2
        forced = t <= self.duration
        tau = np.where(forced, t, t - self.duration)[:, None]
        c, s = np.cos(w * tau), np.sin(w * tau)
        a = np.where(forced[:, None], self.q0 - qs, self.q1)
        base = np.where(forced[:, None], qs, 0.0)
        v = np.where(forced[:, None], self.v0, self.v1)
        q = base + a * c + (v / w) * s
        qdot = -a * w * s + v * c
        qddot = np.where(forced[:, None], g, 0.0) - w**2 * q
        return ModalHistory(t, q, qdot, qddot)

    def coefficients(self, times) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Basis coefficients d, d', d'' at ``times``, each shape (nt, N)."""
        h = self.modal(times)
        V = self.modes.vectors
        return h.q @ V.T, h.qdot @ V.T, h.qddot @ V.T

    def response(self, x, y, times) -> Response:
        """w, dw/dt and d^2w/dt^2 at the point pairs (x, y) [m] and ``times`` [s]."""
        x, y = np.broadcast_arrays(np.atleast_1d(np.asarray(x, float)), np.asarray(y, float))
        x, y = x.ravel(), y.ravel()
        S = self.modes.system.basis.values(x, y) @ self.modes.vectors  # (npts, N)
        h = self.modal(times)
        return Response(h.times, x, y, h.q @ S.T, h.qdot @ S.T, h.qddot @ S.T)

    def energy(self, times) -> np.ndarray:
        """Kinetic plus strain energy 1/2 d'^T M d' + 1/2 d^T K d [J], shape (nt,)."""
        d, dd, _ = self.coefficients(times)
        M, K = self.modes.system.M, self.modes.system.K
        return 0.5 * np.einsum("ti,ij,tj->t", dd, M, dd) + 0.5 * np.einsum("ti,ij,tj->t", d, K, d)


def solve_impulse(
    modes: Modes,
    force: np.ndarray,
    duration: float,
    displacement0: np.ndarray | None = None,
    velocity0: np.ndarray | None = None,
) -> ImpulseSolution:
    """Exact response to f(t) = force for 0 <= t <= duration, 0 after.

    Parameters
    ----------
    modes : Modes
        Modal decomposition of the system.
    force : ndarray, shape (N,)
        Load vector f [N] during the pulse.
    duration : float
        t0 [s], >= 0.
    displacement0, velocity0 : ndarray, shape (N,), optional
        Basis coefficients d(0) [m] and d'(0) [m/s]; zero by default.
    """
    if not (np.isfinite(duration) and duration >= 0):
        raise ParameterError("load.duration", duration, "a finite time >= 0 [s]")
    n = modes.vectors.shape[0]
    M = modes.system.M
    d0 = np.zeros(n) if displacement0 is None else np.asarray(displacement0, float)
    dv0 = np.zeros(n) if velocity0 is None else np.asarray(velocity0, float)
    g = modes.left @ np.asarray(force, float)
    q0 = modes.left @ (M @ d0)
    v0 = modes.left @ (M @ dv0)
    w = modes.angular_frequencies
    qs = g / w**2
    c, s = np.cos(w * duration), np.sin(w * duration)
    q1 = qs + (q0 - qs) * c + (v0 / w) * s
    v1 = -(q0 - qs) * w * s + v0 * c
    return ImpulseSolution(modes, float(duration), g, q0, v0, q1, v1)
