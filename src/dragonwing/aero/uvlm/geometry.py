"""Ring-vortex panels on a mid-surface given by its grid points (Katz & Plotkin §12.3).

The surface is a grid of points ``P[i, j]`` (i = 0 .. nc along the chord, leading edge
first; j = 0 .. ns along the span), shape (nc + 1, ns + 1, 3). Panel (i, j) has the
corners P[i, j], P[i + 1, j], P[i + 1, j + 1], P[i, j + 1]. As in Katz & Plotkin §12.3
(the vortex-ring lattice, Fig. 12.21 of the 2nd ed.; figure number unverified), each
panel's vortex ring lies a quarter panel chord downstream of the panel (its leading
segment on the panel's quarter-chord line, the last row's trailing segment a quarter
panel beyond the trailing edge) and its collocation point is at the panel's three-quarter
chord, mid-span. The normal n is the unit cross product of the ring's diagonals, turned
so that on a flat wing in the x-y plane with the chord along +y and the span along +x
it is +z.

A ring's circulation Gamma is positive clockwise seen from +n about (i, j + 1) ->
(i, j) -> (i + 1, j) -> (i + 1, j + 1): on the wing above, a positive Gamma gives a
downwash inside the ring and positive lift in a stream along +y.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ...errors import ParameterError

__all__ = ["Lattice", "flat_grid", "incidence", "lattice", "ring_corners", "segments"]


def ring_corners(points: np.ndarray, trailing_offset=None) -> np.ndarray:
    """Vortex-ring corners of the grid ``points`` (nc + 1, ns + 1, 3), the same shape: each
    row moved a quarter of its panel chord downstream; the last, the trailing-edge row,
    ``trailing_offset`` [m] beyond the trailing edge along the last panels' chord
    (default: a quarter of their chord). The time marching puts it at a quarter of the
    stream's travel in one step, U dt / 4, where the latest shed vortex lies (Katz &
    Plotkin §13.8 place it at 0.2-0.3 U dt behind the edge; section unverified): with
    U dt = dc it is the same, and a steady solution does not depend on it (the trailing
    segment and the wake's first cancel). An array ``trailing_offset`` of shape
    (ns + 1, 3) is the trailing row's displacement [m] from the edge's points itself
    (:func:`~dragonwing.aero.uvlm.solver.simulate`'s ``trailing="relative"``)."""
    p = np.asarray(points, dtype=float)
    r = np.empty_like(p)
    r[:-1] = p[:-1] + 0.25 * (p[1:] - p[:-1])
    d = p[-1] - p[-2]
    if trailing_offset is None:
        r[-1] = p[-1] + 0.25 * d
    elif np.ndim(trailing_offset) == 2:
        r[-1] = p[-1] + np.asarray(trailing_offset, dtype=float)
    else:
        r[-1] = p[-1] + trailing_offset * d / np.linalg.norm(d, axis=-1)[..., None]
    return r


def segments(corners: np.ndarray, gamma: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The distinct segments of a ring lattice and their net circulation.

    Parameters
    ----------
    corners : ndarray, shape (nr + 1, ns + 1, 3)
        Ring corners [m].
    gamma : ndarray, shape (nr, ns)
        Ring circulations [m^2/s] (the orientation of :mod:`geometry`).

    Returns
    -------
    a, b : ndarray, shape (nseg, 3)
        Segment ends [m]: first the (nr + 1) x ns spanwise segments (i, j + 1) -> (i, j)
        of circulation Gamma[i, j] - Gamma[i - 1, j], then the nr x (ns + 1) chordwise
        segments (i, j) -> (i + 1, j) of circulation Gamma[i, j] - Gamma[i, j - 1]
        (a missing ring counts as 0).
    strength : ndarray, shape (nseg,)
    """
    c = np.asarray(corners, dtype=float)
    g = np.asarray(gamma, dtype=float)
    nr, ns = g.shape
    gi = np.zeros((nr + 1, ns))
    gi[:-1] += g
    gi[1:] -= g
    gj = np.zeros((nr, ns + 1))
    gj[:, :-1] += g
    gj[:, 1:] -= g
    a = np.concatenate([c[:, 1:].reshape(-1, 3), c[:-1].reshape(-1, 3)])
    b = np.concatenate([c[:, :-1].reshape(-1, 3), c[1:].reshape(-1, 3)])
    return a, b, np.concatenate([gi.ravel(), gj.ravel()])


def incidence(nr: int, ns: int) -> np.ndarray:
    """Matrix E (nseg, nr ns): segment circulations (:func:`segments`) = E @ ring
    circulations (raveled, row-major)."""
    eye = np.eye(nr * ns).reshape(nr, ns, nr * ns)
    gi = np.zeros((nr + 1, ns, nr * ns))
    gi[:-1] += eye
    gi[1:] -= eye
    gj = np.zeros((nr, ns + 1, nr * ns))
    gj[:, :-1] += eye
    gj[:, 1:] -= eye
    return np.concatenate([gi.reshape(-1, nr * ns), gj.reshape(-1, nr * ns)])


@dataclass(frozen=True)
class Lattice:
    """The panels of one surface at one instant.

    Attributes
    ----------
    points : ndarray, shape (nc + 1, ns + 1, 3)
        The grid on the mid-surface [m].
    corners : ndarray, shape (nc + 1, ns + 1, 3)
        Vortex-ring corners [m] (:func:`ring_corners`).
    collocation : ndarray, shape (nc, ns, 3)
        Three-quarter-chord, mid-span point of each panel [m].
    normal : ndarray, shape (nc, ns, 3)
        Unit normal of each panel.
    area : ndarray, shape (nc, ns)
        Panel area [m^2] (half the cross product of the grid panel's diagonals).
    chord_tangent, span_tangent : ndarray, shape (nc, ns, 3)
        Unit tangents along the chord (i increasing) and the span (j increasing).
    chord_length, span_length : ndarray, shape (nc, ns)
        Panel sizes [m] along them (mean of the two opposite edges).
    """

    points: np.ndarray
    corners: np.ndarray
    collocation: np.ndarray
    normal: np.ndarray
    area: np.ndarray
    chord_tangent: np.ndarray
    span_tangent: np.ndarray
    chord_length: np.ndarray
    span_length: np.ndarray

    @property
    def shape(self) -> tuple[int, int]:
        return self.area.shape

    def at_collocation(self, grid_values: np.ndarray) -> np.ndarray:
        """Bilinear value at the collocation points of a quantity on the grid points
        (nc + 1, ns + 1, ...) -> (nc, ns, ...)."""
        v = np.asarray(grid_values, dtype=float)
        q = v[:-1] + 0.75 * (v[1:] - v[:-1])
        return 0.5 * (q[:, :-1] + q[:, 1:])


def _cross(a, b) -> np.ndarray:
    """a x b over the last axis (of length 3), broadcast: ``np.cross``'s arithmetic (the
    same bits) without its overheads, which on the lattice's small arrays were most of
    its time (the impact calls it some eight times a step)."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    out = np.empty(np.broadcast_shapes(a.shape, b.shape))
    a0, a1, a2 = a[..., 0], a[..., 1], a[..., 2]
    b0, b1, b2 = b[..., 0], b[..., 1], b[..., 2]
    np.subtract(a1 * b2, a2 * b1, out=out[..., 0])
    np.subtract(a2 * b0, a0 * b2, out=out[..., 1])
    np.subtract(a0 * b1, a1 * b0, out=out[..., 2])
    return out


def _norm(v) -> np.ndarray:
    """|v| over the last axis (of length 3): ``np.linalg.norm(v, axis=-1)``'s sum in its
    order (the same bits), without its overheads."""
    v = np.asarray(v, dtype=float)
    x, y, z = v[..., 0], v[..., 1], v[..., 2]
    return np.sqrt(x * x + y * y + z * z)


def _unit(v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    n = _norm(v)
    with np.errstate(invalid="ignore", divide="ignore"):
        return v / n[..., None], n


def lattice(points, trailing_offset=None) -> Lattice:
    """The :class:`Lattice` of the grid ``points`` (nc + 1, ns + 1, 3) [m], its
    trailing-edge rings ``trailing_offset`` [m] beyond the edge (:func:`ring_corners`)."""
    p = np.asarray(points, dtype=float)
    if p.ndim != 3 or p.shape[2] != 3 or p.shape[0] < 2 or p.shape[1] < 2:
        raise ParameterError("uvlm grid", p.shape, "shape (nc + 1, ns + 1, 3), nc, ns >= 1")
    r = ring_corners(p, trailing_offset)
    # the normal of the rings along the chord (a displaced trailing row does not tilt it)
    rn = ring_corners(p) if np.ndim(trailing_offset) == 2 else r
    d1 = rn[1:, 1:] - rn[:-1, :-1]
    d2 = rn[:-1, 1:] - rn[1:, :-1]
    normal, _ = _unit(_cross(d2, d1))
    g1 = p[1:, 1:] - p[:-1, :-1]
    g2 = p[:-1, 1:] - p[1:, :-1]
    area = 0.5 * _norm(_cross(g2, g1))
    q = p[:-1] + 0.75 * (p[1:] - p[:-1])
    colloc = 0.5 * (q[:, :-1] + q[:, 1:])
    dc = 0.5 * ((p[1:, :-1] - p[:-1, :-1]) + (p[1:, 1:] - p[:-1, 1:]))
    ds = 0.5 * ((p[:-1, 1:] - p[:-1, :-1]) + (p[1:, 1:] - p[1:, :-1]))
    tc, lc = _unit(dc)
    ts, ls = _unit(ds)
    return Lattice(p, r, colloc, normal, area, tc, ts, lc, ls)


def flat_grid(planform, chordwise: int, spanwise: int) -> np.ndarray:
    """Grid points (nc + 1, ns + 1, 3) [m] on a dragonwing planform in the plane z = 0.

    Span stations x_j = j l / ns (j = 0 .. ns, the root x = 0 first), chord stations
    y = y_le(x) + (i / nc) c(x): uniform in both directions, the chord along +y from the
    leading edge. Raises :class:`ParameterError` when a panel has no area (a chord of
    zero at a station other than a single tip point) or the mesh is not 1 .. the limits.
    """
    length = float(planform.length)
    x = np.linspace(0.0, length, spanwise + 1)
    le = np.asarray(planform.leading_edge(x), dtype=float)
    c = np.asarray(planform.chord(x), dtype=float)
    eta = np.linspace(0.0, 1.0, chordwise + 1)
    p = np.zeros((chordwise + 1, spanwise + 1, 3))
    p[..., 0] = x[None, :]
    p[..., 1] = le[None, :] + eta[:, None] * c[None, :]
    lat = lattice(p)
    if not np.all(np.isfinite(lat.area)) or np.any(lat.area <= 1e-9 * lat.area.max()):
        raise ParameterError(
            "uvlm.spanwise_panels",
            spanwise,
            f"a mesh whose every panel has an area on this planform (with "
            f"{chordwise} chordwise panels a panel has none: fewer spanwise panels)",
        )
    return p
