"""Static deflection of the cantilever plate by Chang's (1980) superposition series.

Problem (paper §2, Eqs. 1-7)
----------------------------
A thin Kirchhoff plate ``0 <= x <= l``, ``0 <= y <= b`` is clamped at ``x = 0``
and free on ``x = l``, ``y = 0`` and ``y = b``. It carries the load
``q(x, y) = q0 x / l`` and obeys ``D ∇⁴w = q`` with ``D = E h³ / (12 (1 - ν²))``.

Ansatz (Chang's "generalised simply supported edges")
-----------------------------------------------------
Every edge is first treated as simply supported; the true edge conditions are
restored by superposing the response to unknown edge *moments* on the clamped
edge and unknown edge *deflections* on the free edges. With
``κ_j = jπ/b`` (``j = 1, 3, ..., 2N-1``, odd only because the load is symmetric
about ``y = b/2``), ``λ_i = iπ/l`` (``i = 1, ..., N``), ``α_j = κ_j l`` and
``β_i = λ_i b`` (Eq. 9)::

    w = x P(y)                                            exact particular part
      + Σ_j p_j Y_j(κ_j x) sin κ_j y                      its simply supported correction
      + Σ_j c_j F_j(κ_j x) sin κ_j y                      deflection of the edge x = l
      + Σ_j r_j / (D κ_j²) G_j(κ_j x) sin κ_j y           moment on the edge x = 0
      + Σ_i b_i H_i(λ_i y) sin λ_i x                      deflection of the edges y = 0, b
      + η x                                               rigid rotation (corner deflection)

with ``P(y) = q0 (y⁴ - 2 b y³ + b³ y) / (24 D l)`` (a simply supported strip under
the load; ``x P`` solves ``D ∇⁴w = q0 x / l`` exactly) and
``p_j = 4 q0 / (D jπ κ_j⁴)`` (so that ``l P(y) = Σ p_j sin κ_j y``). Every other
term is biharmonic. Each function of one variable ``X(ξ)`` solves
``X'''' - 2 X'' + X = 0`` on ``0 <= ξ <= α`` and is fixed by its values and
second derivatives at both ends (``'`` is ``d/dξ``):

=====  ===========  ===========  ===========  ===========  ==========================
fun    X(0)         X''(0)       X(α)         X''(α)       role
=====  ===========  ===========  ===========  ===========  ==========================
Y_j    0            0            -1           0            x P + Σ p_j Y_j sin is the
                                                           simply supported plate
F_j    0            0            1            ν            w(l, y) = c_j, M_x(l, y) = 0
G_j    0            -1           0            0            M_x(0, y) = r_j
H_i    1            ν            1            ν            w(x, 0) = w(x, b) = b_i,
                                                           M_y = 0 on y = 0, b
=====  ===========  ===========  ===========  ===========  ==========================

F, G and H are exactly Chang's functions of Eq. (8) (``F = (1-ν)/(2 sh α_j) {...}``,
``G = g / 2``, ``H = (1-ν)/2 {...}``), so ``c_j``, ``b_i``, ``r_j``, ``η`` have his
meaning: the deflection series of the free edge ``x = l``, of the free edges
``y = 0, b``, the bending-moment series of the clamped edge, and the rotation
that carries the corner deflection ``w(l, 0) = η l``.

By construction the ansatz satisfies *exactly* ``w(0, y) = 0``, ``M_x(l, y) = 0``
up to the truncated tail of the particular correction, ``M_y = 0`` on
``y = 0, b``, the plate equation, and symmetry about ``y = b/2``. The remaining
conditions fix the ``3N + 1`` unknowns ``(c, r, b, η)``:

* ``∂w/∂x(0, y) = 0``, projected on ``sin κ_j y`` (``N`` equations, Eq. 3);
* ``V_x(l, y) = 0``, projected on ``sin κ_j y`` (``N`` equations, Eq. 4);
* ``V_y(x, 0) = 0``, projected on ``sin λ_i x`` (``N`` equations, Eq. 5;
  ``y = b`` follows by symmetry, Eq. 6);
* the corner force ``2 D (1 - ν) ∂²w/∂x∂y (l, 0) = 0`` (one equation, Eq. 7).

All projections are closed-form integrals. The hyperbolic functions are held
in the exponentially scaled basis ``e^{-ξ}, ξ e^{-ξ}, e^{-(α-ξ)}, (α-ξ) e^{-(α-ξ)}``
so that nothing overflows for any number of terms.

The full derivation, every departure from the printed Eq. (8) and
App. (A.1)-(A.4), and a convergence table are in ``docs/chang.md``.

References
----------
Chang, F. V. (1980): Bending of uniformly cantilever rectangular plates.
*Applied Mathematics and Mechanics*, 1(3), 371-383.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import scipy.linalg

from .errors import ParameterError
from .params import Plate

__all__ = ["MAX_TERMS", "ChangSolution", "solve_chang"]

#: Largest accepted number of terms of each series.
MAX_TERMS = 400

# Relative tolerance used to accept points on the plate boundary.
_DOMAIN_TOL = 1e-9

# d/dξ acting on the coefficients of the basis
# [e^{-ξ}, ξ e^{-ξ}, e^{-(α-ξ)}, (α-ξ) e^{-(α-ξ)}, ξ, 1]:
# (ξ e^{-ξ})' = e^{-ξ} - ξ e^{-ξ},  ((α-ξ) e^{-(α-ξ)})' = (α-ξ) e^{-(α-ξ)} - e^{-(α-ξ)}.
_DXI = np.array(
    [
        [-1.0, 1.0, 0.0, 0.0, 0.0, 0.0],
        [0.0, -1.0, 0.0, 0.0, 0.0, 0.0],
        [0.0, 0.0, 1.0, -1.0, 0.0, 0.0],
        [0.0, 0.0, 0.0, 1.0, 0.0, 0.0],
        [0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [0.0, 0.0, 0.0, 0.0, 1.0, 0.0],
    ]
)


def _levy_coefficients(alpha: np.ndarray, ends: tuple[float, float, float, float]) -> np.ndarray:
    """Coefficients of ``X'''' - 2 X'' + X = 0`` on ``[0, α]`` from its end data.

    Parameters
    ----------
    alpha : ndarray, shape (n,)
        Interval lengths ``α`` (dimensionless, > 0).
    ends : tuple of 4 floats
        ``(X(0), X''(0), X(α), X''(α))``.

    Returns
    -------
    ndarray, shape (n, 6)
        Coefficients in the basis ``[e^{-ξ}, ξ e^{-ξ}, e^{-(α-ξ)}, (α-ξ) e^{-(α-ξ)}, ξ, 1]``
        (the last two are zero).
    """
    alpha = np.asarray(alpha, dtype=float)
    e = np.exp(-alpha)
    one = np.ones_like(alpha)
    zero = np.zeros_like(alpha)
    # rows: X(0), X''(0), X(α), X''(α); columns: the four exponential functions
    mat = np.stack(
        [
            np.stack([one, zero, e, alpha * e], axis=-1),
            np.stack([one, -2.0 * one, e, (alpha - 2.0) * e], axis=-1),
            np.stack([e, alpha * e, one, zero], axis=-1),
            np.stack([e, (alpha - 2.0) * e, one, -2.0 * one], axis=-1),
        ],
        axis=-2,
    )
    rhs = np.broadcast_to(np.asarray(ends, dtype=float), (alpha.size, 4))
    out = np.zeros((alpha.size, 6))
    out[:, :4] = np.linalg.solve(mat, rhs[..., None])[..., 0]
    return out


@dataclass(frozen=True)
class _Levy:
    """A family of functions ``X_n(k_n t)``, ``0 <= t <= L``, in the scaled exponential basis.

    Attributes
    ----------
    k : ndarray, shape (n,)
        Wavenumbers [1/length].
    length : float
        Interval length ``L``.
    coef : ndarray, shape (n, 6)
        Coefficients (see :data:`_DXI` for the basis).
    """

    k: np.ndarray
    length: float
    coef: np.ndarray

    @property
    def alpha(self) -> np.ndarray:
        return self.k * self.length

    def coef_derivative(self, order: int) -> np.ndarray:
        """Coefficients of ``d^order X / dξ^order`` (shape (n, 6))."""
        c = self.coef
        for _ in range(order):
            c = c @ _DXI.T
        return c

    def values(self, t: np.ndarray, order: int = 0) -> np.ndarray:
        """``d^order/dt^order X_n(k_n t)`` at ``t`` (shape t.shape + (n,))."""
        t = np.asarray(t, dtype=float)[..., None]
        xi = self.k * t
        e1 = np.exp(-xi)
        e3 = np.exp(-(self.alpha - xi))
        basis = (e1, xi * e1, e3, (self.alpha - xi) * e3, xi, np.ones_like(xi))
        c = self.coef_derivative(order)
        out = sum(c[:, m] * basis[m] for m in range(6))
        return out * self.k**order

    def ends(self, order: int) -> tuple[np.ndarray, np.ndarray]:
        """``d^order X/dξ^order`` at ``ξ = 0`` and ``ξ = α`` (no ``k`` factor)."""
        c = self.coef_derivative(order)
        e = np.exp(-self.alpha)
        a = self.alpha
        at0 = c[:, 0] + c[:, 2] * e + c[:, 3] * a * e + c[:, 5]
        at1 = c[:, 0] * e + c[:, 1] * a * e + c[:, 2] + c[:, 4] * a + c[:, 5]
        return at0, at1

    def sine_projection(self, order: int, n_modes: int) -> np.ndarray:
        """Sine coefficients ``(2/L) ∫_0^L X^(order)(k t) sin(mπt/L) dt``, ``m = 1..n_modes``.

        ``X^(order)`` is the ``order``-th derivative in ``ξ`` (no ``k`` factor).
        Returns shape ``(n, n_modes)``.
        """
        c = self.coef_derivative(order)
        big_l = self.length
        m = np.arange(1, n_modes + 1, dtype=float)
        mu = m * math.pi / big_l  # (M,)
        sign = np.where(np.arange(1, n_modes + 1) % 2 == 0, 1.0, -1.0)  # (-1)^m
        k = self.k[:, None]
        e = np.exp(-self.alpha)[:, None]
        den = k**2 + mu**2
        one_m = 1.0 - sign * e
        s1 = (2.0 / big_l) * mu * one_m / den
        s2 = (2.0 / big_l) * k * (-mu * sign * big_l * e / den + 2.0 * k * mu * one_m / den**2)
        s3 = -sign * s1
        s4 = -sign * s2
        s5 = np.broadcast_to(-2.0 * k * sign / mu, s1.shape)
        s6 = np.broadcast_to((2.0 / big_l) * (1.0 - sign) / mu, s1.shape)
        return (
            c[:, 0:1] * s1
            + c[:, 1:2] * s2
            + c[:, 2:3] * s3
            + c[:, 3:4] * s4
            + c[:, 4:5] * s5
            + c[:, 5:6] * s6
        )


def _sin_derivative(theta: np.ndarray, order: int) -> np.ndarray:
    """``d^order/dθ^order sin θ``."""
    return np.sin(theta + 0.5 * math.pi * order) if order % 4 else np.sin(theta)


@dataclass(frozen=True)
class _Series:
    """Geometry, material and the function families of one truncation."""

    length: float
    width: float
    rigidity: float
    nu: float
    pressure: float
    n_terms: int
    kappa: np.ndarray = field(repr=False)  # (N,) jπ/b, j odd
    lam: np.ndarray = field(repr=False)  # (N,) iπ/l
    p: np.ndarray = field(repr=False)  # (N,) 4 q0 / (D jπ κ⁴)
    fam_y: _Levy = field(repr=False)  # Y_j along x
    fam_f: _Levy = field(repr=False)  # F_j along x
    fam_g: _Levy = field(repr=False)  # G_j along x
    fam_h: _Levy = field(repr=False)  # H_i along y

    @classmethod
    def build(
        cls,
        length: float,
        width: float,
        rigidity: float,
        nu: float,
        pressure: float,
        n: int,
        ni: int | None = None,
    ) -> _Series:
        ni = n if ni is None else ni
        j = 2.0 * np.arange(n) + 1.0
        i = np.arange(1, ni + 1, dtype=float)
        kappa = j * math.pi / width
        lam = i * math.pi / length
        p = 4.0 * pressure / (rigidity * j * math.pi * kappa**4)
        alpha = kappa * length
        beta = lam * width
        return cls(
            length=length,
            width=width,
            rigidity=rigidity,
            nu=nu,
            pressure=pressure,
            n_terms=n,
            kappa=kappa,
            lam=lam,
            p=p,
            fam_y=_Levy(kappa, length, _levy_coefficients(alpha, (0.0, 0.0, -1.0, 0.0))),
            fam_f=_Levy(kappa, length, _levy_coefficients(alpha, (0.0, 0.0, 1.0, nu))),
            fam_g=_Levy(kappa, length, _levy_coefficients(alpha, (0.0, -1.0, 0.0, 0.0))),
            fam_h=_Levy(lam, width, _levy_coefficients(beta, (1.0, nu, 1.0, nu))),
        )

    # ------------------------------------------------------------------ system
    def system(self) -> tuple[np.ndarray, np.ndarray]:
        """Matrix and right-hand side for the unknowns ``[c (Nj), r (Nj), b (Ni), η]``."""
        nj = self.kappa.size
        ni = self.lam.size
        nu = self.nu
        d = self.rigidity
        q0 = self.pressure
        l = self.length
        b = self.width
        k = self.kappa
        lam = self.lam
        p = self.p
        j = 2 * np.arange(nj) + 1
        i = np.arange(1, ni + 1)
        sign_i = np.where(i % 2 == 0, 1.0, -1.0)
        fy, ff, fg, fh = self.fam_y, self.fam_f, self.fam_g, self.fam_h

        size = 2 * nj + ni + 1
        a = np.zeros((size, size))
        rhs = np.zeros(size)
        sc, sr, sb, se = slice(0, nj), slice(nj, 2 * nj), slice(2 * nj, 2 * nj + ni), size - 1
        dj = np.arange(nj)
        di = np.arange(ni)

        # projections of H_i(λ_i y) and H_i'' on sin(κ_j y), j odd: shape (Ni, Nj)
        odd = slice(0, 2 * nj, 2)
        h0 = fh.sine_projection(0, 2 * nj)[:, odd]
        h2 = fh.sine_projection(2, 2 * nj)[:, odd]

        # (A) rotation at the clamped edge, dw/dx(0, y) = 0, on sin κ_j y
        rows = slice(0, nj)
        a[rows, sc][dj, dj] = k * ff.ends(1)[0]
        a[rows, sr][dj, dj] = fg.ends(1)[0] / (d * k)
        a[rows, sb] = (lam[:, None] * h0).T
        a[rows, se] = 4.0 / (j * math.pi)
        rhs[rows] = -(p * k * fy.ends(1)[0] + p / l)

        # (B) Kirchhoff shear at the free edge x = l, on sin κ_j y
        rows = slice(nj, 2 * nj)

        def vx(fam: _Levy) -> np.ndarray:
            return fam.ends(3)[1] - (2.0 - nu) * fam.ends(1)[1]

        a[rows, sc][dj, dj] = k**3 * vx(ff)
        a[rows, sr][dj, dj] = k * vx(fg) / d
        a[rows, sb] = ((lam**3 * sign_i)[:, None] * (-h0 + (2.0 - nu) * h2)).T
        rhs[rows] = -(p * k**3 * vx(fy) - (2.0 - nu) * p * k**2 / l)

        # (C) Kirchhoff shear at the free edge y = 0, on sin λ_i x
        rows = slice(2 * nj, 2 * nj + ni)

        def vy(fam: _Levy) -> np.ndarray:
            return -fam.sine_projection(0, ni) + (2.0 - nu) * fam.sine_projection(2, ni)

        a[rows, sc] = (k[:, None] ** 3 * vy(ff)).T
        a[rows, sr] = (k[:, None] * vy(fg)).T / d
        h1 = fh.ends(1)[0]
        h3 = fh.ends(3)[0]
        a[rows, sb][di, di] = lam**3 * (h3 - (2.0 - nu) * h1)
        rhs[rows] = -((k[:, None] ** 3 * p[:, None] * vy(fy)).sum(axis=0))
        rhs[rows] -= q0 * b * sign_i / (d * i * math.pi)

        # (D) corner force at (l, 0): d2w/dxdy = 0
        a[se, sc] = k**2 * ff.ends(1)[1]
        a[se, sr] = fg.ends(1)[1] / d
        a[se, sb] = lam**2 * sign_i * fh.ends(1)[0]
        rhs[se] = -(np.sum(p * k**2 * fy.ends(1)[1]) + q0 * b**3 / (24.0 * d * l))
        return a, rhs

    # ------------------------------------------------------------- evaluation
    def evaluate(
        self,
        x: np.ndarray,
        y: np.ndarray,
        dx: int,
        dy: int,
        c: np.ndarray,
        r: np.ndarray,
        bcoef: np.ndarray,
        eta: float,
    ) -> np.ndarray:
        """``∂^(dx+dy) w / ∂x^dx ∂y^dy`` at broadcast points (x, y)."""
        x, y = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
        shape = x.shape
        xf = x.ravel()
        yf = y.ravel()
        k = self.kappa
        d = self.rigidity
        # series in sin κ_j y
        amp = (
            c[None, :] * self.fam_f.values(xf, dx)
            + (r / (d * k**2))[None, :] * self.fam_g.values(xf, dx)
            + self.p[None, :] * self.fam_y.values(xf, dx)
        )
        trig = _sin_derivative(k[None, :] * yf[:, None], dy) * k**dy
        out = np.sum(amp * trig, axis=1)
        # series in sin λ_i x
        lam = self.lam
        trig = _sin_derivative(lam[None, :] * xf[:, None], dx) * lam**dx
        out += np.sum(bcoef[None, :] * self.fam_h.values(yf, dy) * trig, axis=1)
        # exact particular part x P(y) and rigid rotation η x
        out += self._polynomial(xf, yf, dx, dy)
        if dy == 0 and dx == 0:
            out += eta * xf
        elif dy == 0 and dx == 1:
            out += eta
        return out.reshape(shape)

    def _polynomial(self, x: np.ndarray, y: np.ndarray, dx: int, dy: int) -> np.ndarray:
        """Derivatives of ``x P(y)``, ``P = q0 (y⁴ - 2 b y³ + b³ y) / (24 D l)``."""
        if dx >= 2:
            return np.zeros_like(x)
        b = self.width
        poly = np.array([1.0, -2.0 * b, 0.0, b**3, 0.0])  # y⁴ - 2 b y³ + b³ y
        poly = np.polyder(poly, dy) if dy else poly
        val = np.polyval(poly, y) * self.pressure / (24.0 * self.rigidity * self.length)
        return val * x if dx == 0 else val


def _check_terms(n_terms: Any) -> int:
    if isinstance(n_terms, bool) or not isinstance(n_terms, (int, np.integer)):
        raise ParameterError("n_terms", n_terms, f"an integer from 1 to {MAX_TERMS}")
    if not 1 <= int(n_terms) <= MAX_TERMS:
        raise ParameterError("n_terms", n_terms, f"an integer from 1 to {MAX_TERMS}")
    return int(n_terms)


def _check_pressure(pressure: Any) -> float:
    if isinstance(pressure, bool) or not isinstance(
        pressure, (int, float, np.floating, np.integer)
    ):
        raise ParameterError("pressure", pressure, "a finite real number [Pa]")
    value = float(pressure)
    if not math.isfinite(value):
        raise ParameterError("pressure", pressure, "a finite real number [Pa]")
    return value


@dataclass(frozen=True)
class ChangSolution:
    """Truncated superposition series for the clamped-free-free-free plate under ``q0 x / l``.

    The deflection is (see the module docstring for the functions ``Y, F, G, H``)::

        w = x P(y) + Σ_j [p_j Y_j + c_j F_j + r_j/(D κ_j²) G_j](κ_j x) sin κ_j y
            + Σ_i b_i H_i(λ_i y) sin λ_i x + η x

    Attributes
    ----------
    plate : Plate
        Geometry and material.
    pressure : float
        Load amplitude q0 [Pa]: ``q = q0 x / l``.
    n_terms : int
        Number ``N`` of terms of each series.
    j : ndarray of int, shape (N,)
        Odd chordwise harmonics ``1, 3, ..., 2N-1`` of ``sin(jπy/b)``.
    i : ndarray of int, shape (N,)
        Spanwise harmonics ``1, ..., N`` of ``sin(iπx/l)``.
    c : ndarray, shape (N,)
        Chang's ``c_j`` [m]: ``w(l, y) = η l + Σ c_j sin(jπy/b)``.
    r : ndarray, shape (N,)
        Chang's ``r_j`` [N m/m = N]: bending moment on the clamped edge,
        ``M_x(0, y) = Σ r_j sin(jπy/b)``.
    b : ndarray, shape (N,)
        Chang's ``b_i`` [m]: ``w(x, 0) = w(x, b) = η x + Σ b_i sin(iπx/l)``.
    eta : float
        Chang's ``η`` [-]: rigid rotation; the corner deflection is ``w(l, 0) = η l``.
    """

    plate: Plate
    pressure: float
    n_terms: int
    j: np.ndarray = field(repr=False)
    i: np.ndarray = field(repr=False)
    c: np.ndarray = field(repr=False)
    r: np.ndarray = field(repr=False)
    b: np.ndarray = field(repr=False)
    eta: float = 0.0
    _series: _Series | None = field(default=None, repr=False, compare=False)

    # ---------------------------------------------------------------- fields
    def _check_points(self, x: Any, y: Any) -> tuple[np.ndarray, np.ndarray]:
        x = np.asarray(x, dtype=float)
        y = np.asarray(y, dtype=float)
        l, b = self.plate.length, self.plate.width
        if not (np.all(np.isfinite(x)) and np.all(np.isfinite(y))):
            raise ParameterError("x, y", "non-finite", "finite coordinates")
        if np.any(x < -_DOMAIN_TOL * l) or np.any(x > (1 + _DOMAIN_TOL) * l):
            raise ParameterError("x", float(np.max(np.abs(x))), f"within [0, l = {l:g}] m")
        if np.any(y < -_DOMAIN_TOL * b) or np.any(y > (1 + _DOMAIN_TOL) * b):
            raise ParameterError("y", float(np.max(np.abs(y))), f"within [0, b = {b:g}] m")
        return np.clip(x, 0.0, l), np.clip(y, 0.0, b)

    def derivative(self, x: Any, y: Any, dx: int, dy: int) -> np.ndarray:
        """Partial derivative ``∂^(dx+dy) w / ∂x^dx ∂y^dy`` [m^(1-dx-dy)].

        Every term of the series is differentiated analytically, so any order
        is available; orders up to 4 are what the boundary conditions and the
        plate equation need.

        Parameters
        ----------
        x, y : array_like
            Coordinates [m] inside the plate (``0 <= x <= l``, ``0 <= y <= b``);
            broadcast against each other.
        dx, dy : int
            Derivative orders (>= 0).

        Returns
        -------
        ndarray
            The derivative, with the broadcast shape of ``x`` and ``y``.

        Raises
        ------
        ParameterError
            On a negative or non-integer order, or points outside the plate.
        """
        for name, val in (("dx", dx), ("dy", dy)):
            if isinstance(val, bool) or not isinstance(val, (int, np.integer)) or val < 0:
                raise ParameterError(name, val, "an integer >= 0")
        x, y = self._check_points(x, y)
        series = self._series
        assert series is not None
        return series.evaluate(x, y, int(dx), int(dy), self.c, self.r, self.b, self.eta)

    def deflection(self, x: Any, y: Any) -> np.ndarray:
        """Deflection ``w(x, y)`` [m] at broadcast points [m] inside the plate."""
        return self.derivative(x, y, 0, 0)

    @property
    def tip_deflection(self) -> float:
        """Deflection at the middle of the free tip, ``w(l, b/2)`` [m]."""
        return float(self.deflection(self.plate.length, 0.5 * self.plate.width))

    @property
    def span_integral(self) -> float:
        """``∫_0^l w(x, b/2) dx`` [m²], integrated term by term in closed form."""
        return float(self._span_integral())

    def _span_integral(self) -> float:
        s = self._series
        assert s is not None
        l, b = self.plate.length, self.plate.width
        k = s.kappa
        # ∫_0^l of each x-function in closed form: ∫ X(κx) dx = (1/κ) ∫_0^α X dξ
        total = 0.0
        sin_mid = np.sin(0.5 * k * b)  # (-1)^((j-1)/2)
        for fam, amp in (
            (s.fam_f, self.c),
            (s.fam_g, self.r / (s.rigidity * k**2)),
            (s.fam_y, s.p),
        ):
            total += np.sum(amp * sin_mid * _integral_levy(fam) / k)
        lam = s.lam
        hmid = s.fam_h.values(np.array([0.5 * b]), 0)[0]
        total += np.sum(self.b * hmid * (1.0 - np.cos(lam * l)) / lam)
        # x P(b/2) and η x
        pmid = s._polynomial(np.array([1.0]), np.array([0.5 * b]), 0, 0)[0]
        total += pmid * l**2 / 2.0 + self.eta * l**2 / 2.0
        return total

    # ------------------------------------------------------------- residuals
    def residuals(self, n_sample: int = 201) -> dict[str, float]:
        """Dimensionless max-norm residuals of the plate equation and of Eqs. (3)-(7).

        Each boundary quantity is sampled at ``n_sample`` equally spaced points
        on its edge, both corners included, and divided by the natural scale
        of the load (``q = |q0|``, ``w0 = q l⁴ / D``):

        ========================  ==================================  ==============
        key                       quantity                            scale
        ========================  ==================================  ==============
        ``"w_x0"``                ``w(0, y)``  (Eq. 3)                ``w0``
        ``"slope_x0"``            ``∂w/∂x(0, y)``  (Eq. 3)            ``w0 / l``
        ``"moment_xl"``           ``M_x(l, y)``  (Eq. 4)              ``q l²``
        ``"shear_xl"``            ``V_x(l, y)``  (Eq. 4)              ``q l``
        ``"moment_y0"``           ``M_y(x, 0)``  (Eq. 5)              ``q l²``
        ``"shear_y0"``            ``V_y(x, 0)``  (Eq. 5)              ``q l``
        ``"moment_yb"``           ``M_y(x, b)``  (Eq. 6)              ``q l²``
        ``"shear_yb"``            ``V_y(x, b)``  (Eq. 6)              ``q l``
        ``"corner"``              ``2D(1-ν) ∂²w/∂x∂y`` at (l,0),(l,b) ``q l²``
        ``"plate_equation"``      ``D ∇⁴w - q0 x/l`` on a grid        ``q``
        ========================  ==================================  ==============

        The plate-equation grid is ``n_sample x n_sample`` points interior
        to the plate (cell midpoints).

        Parameters
        ----------
        n_sample : int, optional
            Points per edge (>= 3).

        Returns
        -------
        dict of str to float
            Residual name to its dimensionless max-norm.

        Notes
        -----
        The shears and the slope are matched in the Fourier (weak) sense,
        so their residuals decay algebraically with ``n_terms``; the
        residual is largest next to the corners, where the sampled max-norm
        includes the Gibbs-like overshoot of the truncated series.
        """
        if isinstance(n_sample, bool) or not isinstance(n_sample, (int, np.integer)):
            raise ParameterError("n_sample", n_sample, "an integer >= 3")
        if n_sample < 3:
            raise ParameterError("n_sample", n_sample, "an integer >= 3")
        p = self.plate
        l, b, d, nu = p.length, p.width, p.flexural_rigidity, p.poisson_ratio
        q = abs(self.pressure) or 1.0
        w0 = q * l**4 / d
        xs = np.linspace(0.0, l, n_sample)
        ys = np.linspace(0.0, b, n_sample)
        der = self.derivative

        def mx(x: Any, y: Any) -> np.ndarray:
            return -d * (der(x, y, 2, 0) + nu * der(x, y, 0, 2))

        def my(x: Any, y: Any) -> np.ndarray:
            return -d * (der(x, y, 0, 2) + nu * der(x, y, 2, 0))

        def vx(x: Any, y: Any) -> np.ndarray:
            return -d * (der(x, y, 3, 0) + (2.0 - nu) * der(x, y, 1, 2))

        def vy(x: Any, y: Any) -> np.ndarray:
            return -d * (der(x, y, 0, 3) + (2.0 - nu) * der(x, y, 2, 1))

        def mx_norm(v: np.ndarray, scale: float) -> float:
            return float(np.max(np.abs(v)) / scale)

        corner = 2.0 * d * (1.0 - nu) * der(np.array([l, l]), np.array([0.0, b]), 1, 1)
        xm = (np.arange(n_sample) + 0.5) * l / n_sample
        ym = (np.arange(n_sample) + 0.5) * b / n_sample
        gx, gy = np.meshgrid(xm, ym, indexing="ij")
        bih = der(gx, gy, 4, 0) + 2.0 * der(gx, gy, 2, 2) + der(gx, gy, 0, 4)
        pde = d * bih - self.pressure * gx / l
        return {
            "w_x0": mx_norm(self.deflection(0.0, ys), w0),
            "slope_x0": mx_norm(der(0.0, ys, 1, 0), w0 / l),
            "moment_xl": mx_norm(mx(l, ys), q * l**2),
            "shear_xl": mx_norm(vx(l, ys), q * l),
            "moment_y0": mx_norm(my(xs, 0.0), q * l**2),
            "shear_y0": mx_norm(vy(xs, 0.0), q * l),
            "moment_yb": mx_norm(my(xs, b), q * l**2),
            "shear_yb": mx_norm(vy(xs, b), q * l),
            "corner": mx_norm(corner, q * l**2),
            "plate_equation": mx_norm(pde, q),
        }


def _integral_levy(fam: _Levy) -> np.ndarray:
    """``∫_0^α X(ξ) dξ`` for each member of a family (closed form)."""
    a = fam.alpha
    e = np.exp(-a)
    c = fam.coef
    i1 = 1.0 - e  # ∫ e^{-ξ}
    i2 = 1.0 - (1.0 + a) * e  # ∫ ξ e^{-ξ}
    return (
        c[:, 0] * i1 + c[:, 1] * i2 + c[:, 2] * i1 + c[:, 3] * i2 + c[:, 4] * a**2 / 2 + c[:, 5] * a
    )


def solve_chang(plate: Plate, pressure: float, n_terms: int = 40) -> ChangSolution:
    """Solve the cantilever plate under ``q = q0 x / l`` by Chang's superposition series.

    Parameters
    ----------
    plate : Plate
        Geometry and material (clamped at ``x = 0``, free elsewhere).
    pressure : float
        Load amplitude q0 [Pa] at the tip; any finite value (the solution is
        linear in it).
    n_terms : int, optional
        Number ``N`` of terms of each of the series ``c_j``, ``r_j`` (odd
        ``j = 1..2N-1``) and ``b_i`` (``i = 1..N``), from 1 to 400. The
        linear system has ``3N + 1`` unknowns.

    Returns
    -------
    ChangSolution
        Coefficients and evaluators of the truncated series.

    Raises
    ------
    ParameterError
        If ``plate`` is not a :class:`Plate`, ``pressure`` is not finite or
        ``n_terms`` is not an integer in [1, 400].
    """
    if not isinstance(plate, Plate):
        raise ParameterError("plate", plate, "a dragonwing.params.Plate instance")
    q0 = _check_pressure(pressure)
    n = _check_terms(n_terms)
    l = plate.length
    d = plate.flexural_rigidity
    nu = plate.poisson_ratio
    # Solve the dimensionless problem (l = 1, D = 1, q0 = 1) and rescale.
    unit = _Series.build(1.0, plate.width / l, 1.0, nu, 1.0, n)
    mat, rhs = unit.system()
    # equilibrate rows and columns before the LU solve
    row = 1.0 / np.max(np.abs(mat), axis=1)
    mat = mat * row[:, None]
    col = 1.0 / np.max(np.abs(mat), axis=0)
    sol = scipy.linalg.solve(mat * col[None, :], rhs * row, check_finite=False) * col
    w0 = q0 * l**4 / d
    c = sol[:n] * w0
    r = sol[n : 2 * n] * q0 * l**2
    bcoef = sol[2 * n : 3 * n] * w0
    eta = float(sol[3 * n] * w0 / l)
    series = _Series.build(l, plate.width, d, nu, q0, n)
    return ChangSolution(
        plate=plate,
        pressure=q0,
        n_terms=n,
        j=2 * np.arange(n) + 1,
        i=np.arange(1, n + 1),
        c=c,
        r=r,
        b=bcoef,
        eta=eta,
        _series=series,
    )
