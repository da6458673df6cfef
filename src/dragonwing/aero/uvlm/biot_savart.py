"""Biot-Savart law of straight vortex segments with a regularised core (vectorised).

A segment from A to B of circulation Gamma induces at a point P (Katz & Plotkin,
*Low-Speed Aerodynamics*, 2nd ed., §2.14 and §10.4.5, Eq. 10.115; numbers unverified)::

    q = Gamma / (4 pi) (r1 x r2) / |r1 x r2|^2  r0 . (r1 / |r1| - r2 / |r2|)

with r1 = P - A, r2 = P - B, r0 = B - A. The singular 1 / h of the distance
``h = |r1 x r2| / |r0|`` from the segment's line is regularised with the Vatistas n = 2 core
(Vatistas, Kozel & Mih 1991, *Exp. Fluids* 11: v(h) = Gamma h / (2 pi sqrt(h^4 + r_c^4)),
equation number unverified), i.e. the factor h^2 / sqrt(h^4 + r_c^4) on the line vortex::

    q = Gamma / (4 pi) (r1 x r2) r0 . (r1 / |r1| - r2 / |r2|) / sqrt(|r1 x r2|^4 + r_c^4 |r0|^4)

A core radius r_c = 0 gives the singular law; then a point closer to the segment's line
than ``SINGULAR * |r0|`` (:data:`SINGULAR`; on the segment or its extension) gets no
velocity from it (the principal value of a straight filament at its own line).

Two implementations of the same sums (:func:`set_kernel`): ``numpy``, vectorised over
blocks of point-segment pairs, the reference and the only one without numba; and
``numba`` (the optional ``numba`` extra, ``_numba_kernel.py``), one compiled loop over
the pairs, taken by the default ``"auto"`` where its start-up cost pays: for every call
of a run that declares itself large enough (:func:`run_kernel`, :data:`NUMBA_RUN_PAIRS`;
the flapping march), else for a call large enough (:data:`NUMBA_MIN_PAIRS`). The choice
depends on the call and on the run it belongs to, never on what the process computed
before: the same run gives the same bits every time. They agree to 1e-13 of the largest
velocity (tests/test_uvlm_kernel.py); the numba one is several times faster per call
(``python benchmarks/uvlm.py``, docs/uvlm.md "Speed").
"""

from __future__ import annotations

import contextlib
import contextvars

import numpy as np

from ...errors import ParameterError

__all__ = [
    "BLOCK",
    "KERNELS",
    "NUMBA_MIN_PAIRS",
    "NUMBA_RUN_PAIRS",
    "SINGULAR",
    "get_kernel",
    "induced_velocity",
    "run_kernel",
    "set_kernel",
    "unit_velocities",
]

#: Relative distance ``h / |r0|`` below which a singular (r_c = 0) segment induces nothing.
SINGULAR = 1e-9
#: Point-segment pairs per block (16 384: the fastest of 4 096 .. 262 144, docs/uvlm.md).
BLOCK = 1 << 14
_FOUR_PI = 4.0 * np.pi
#: The implementations of the sums (:func:`set_kernel`).
KERNELS = ("auto", "numpy", "numba")
#: Fewest point-segment pairs of one call for which ``"auto"`` uses numba outside a large
#: run (:func:`run_kernel`): 1e6 (0.05 s of the numpy kernel). Importing numba and loading
#: the compiled kernel from its cache costs a new process 1.0 s of CPU and saves 35-50 ns
#: a pair on calls of 3e4-1e6 pairs (benchmarks/uvlm_calls.json), so a call pays its share
#: of that only in a run of many such calls: the fixed wing, its free wake and the impact
#: (largest calls 1.1e5, 5.7e5, 2.6e5) stay on numpy and never pay it (2e5 before, for
#: the flapping march, which now chooses by its run). The choice depends on the call (and
#: its run) alone, never on what the process computed before: the same call gives the
#: same bits every time (docs/uvlm.md, "Speed").
NUMBA_MIN_PAIRS = 1_000_000
#: Fewest point-segment pairs of a whole run (the caller's estimate, :func:`run_kernel`)
#: for which ``"auto"`` uses numba for every call of the run, the small ones included.
#: Set from the measurement (docs/uvlm.md, "Speed"): numba's one-off cost in a new process
#: (1.0 s of CPU) over the CPU it saves a pair (35-50 ns in single calls of 3e4-1e6 pairs,
#: 69-88 ns over whole flapping runs) is 1.1e7-2.9e7 pairs.
NUMBA_RUN_PAIRS = 20_000_000
_state = {"choice": "auto"}
#: Whether the run being computed (:func:`run_kernel`) takes numba for every call.
_RUN_NUMBA = contextvars.ContextVar("dragonwing_uvlm_run_numba", default=False)
_compiled = None  # the numba module (._numba_kernel) once it is loaded


def _load_numba() -> str | None:
    """Import and compile (or load) the numba kernel; None, or why it cannot be used."""
    global _compiled
    if _compiled is not None:
        return None
    try:
        from . import _numba_kernel
    except ImportError:
        return "numba is not installed: pip install 'dragonwing[numba]'"
    try:
        _numba_kernel.warm_up()
    except Exception as exc:  # a numba that cannot compile here (LLVM, numpy versions)
        return f"numba cannot compile the kernel here ({type(exc).__name__}: {exc})"
    _compiled = _numba_kernel
    return None


def set_kernel(name: str = "auto") -> str:
    """Choose the implementation of :func:`unit_velocities` and :func:`induced_velocity`
    for this process, and return the choice.

    ``"numpy"``: the vectorised reference; ``"numba"``: compiled (the ``numba`` extra),
    loaded now, for every call; ``"auto"`` (the default): numba for a call of at least
    :data:`NUMBA_MIN_PAIRS` point-segment pairs when numba is installed and compiles,
    numpy for the others. The two agree to 1e-13 of the largest velocity. Raises
    :class:`~dragonwing.errors.ParameterError` for another name, or for ``"numba"`` when
    numba is not installed or cannot compile."""
    if name not in KERNELS:
        raise ParameterError("uvlm kernel", name, "one of " + ", ".join(KERNELS))
    why = _load_numba() if name == "numba" else None
    if why is not None:
        raise ParameterError("uvlm kernel", name, f"numpy or auto ({why})")
    _state["choice"] = name
    return name


@contextlib.contextmanager
def run_kernel(pairs: float):
    """Within the block, one run of about ``pairs`` point-segment pairs in all (the
    caller's estimate): under ``"auto"``, numba for every call of the run
    when ``pairs >= NUMBA_RUN_PAIRS`` and numba is installed and compiles (loaded now),
    the rule by call size (:data:`NUMBA_MIN_PAIRS`) otherwise; ``"numpy"`` and
    ``"numba"`` chosen by :func:`set_kernel` are kept. Yields ``"numba"`` when the run
    takes numba for every call, else the rule in force (``"auto"``, ``"numpy"``).

    Why a run and not a call: numba pays once per process (its import and the kernel
    loaded from its cache) and then saves 35-90 ns a pair on every call, the small ones
    included; whether that pays is a property of the whole run (its total pairs), which
    the run knows before its first step. The choice depends on the run alone, so a run
    repeated in one process gives the same bits (docs/uvlm.md, "Speed")."""
    use = _state["choice"] == "auto" and pairs >= NUMBA_RUN_PAIRS
    if use and _load_numba() is not None:
        _state["choice"] = "numpy"  # not installed or not usable: numpy from now on
        use = False
    token = _RUN_NUMBA.set(use)
    try:
        yield "numba" if use else _state["choice"]
    finally:
        _RUN_NUMBA.reset(token)


def get_kernel(pairs: int | None = None) -> str:
    """The implementation a call of ``pairs`` point-segment pairs uses here (in the run
    of :func:`run_kernel` if any), ``"numpy"`` or ``"numba"`` (None: the choice of
    :func:`set_kernel`, ``"auto"`` included); loads nothing."""
    choice = _state["choice"]
    if pairs is None or choice != "auto":
        return choice
    if _RUN_NUMBA.get():
        return "numba"
    return "numba" if pairs >= NUMBA_MIN_PAIRS and _compiled is not None else "numpy"


def _use_numba(pairs: int) -> bool:
    choice = _state["choice"]
    if choice != "auto":
        return choice == "numba"
    if _RUN_NUMBA.get():  # a large run (run_kernel): numba is loaded
        return True
    if pairs < NUMBA_MIN_PAIRS:
        return False
    if _load_numba() is not None:
        _state["choice"] = "numpy"  # not installed or not usable: numpy from now on
        return False
    return True


def _kernel(p, a, b, core: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Unit-circulation velocity components of every segment at every point, each
    (np, ns): the arithmetic on components, in place (no (np, ns, 3) temporaries)."""
    r0 = b - a
    l2 = np.einsum("ji,ji->j", r0, r0)
    r1x = p[:, 0:1] - a[None, :, 0]
    r1y = p[:, 1:2] - a[None, :, 1]
    r1z = p[:, 2:3] - a[None, :, 2]
    r2x = r1x - r0[:, 0]
    r2y = r1y - r0[:, 1]
    r2z = r1z - r0[:, 2]
    cx = r1y * r2z
    cx -= r1z * r2y
    cy = r1z * r2x
    cy -= r1x * r2z
    cz = r1x * r2y
    cz -= r1y * r2x
    d1 = r1x * r0[:, 0]
    d1 += r1y * r0[:, 1]
    d1 += r1z * r0[:, 2]
    n1 = r1x * r1x
    n1 += r1y * r1y
    n1 += r1z * r1z
    np.sqrt(n1, out=n1)
    n2 = r2x * r2x
    n2 += r2y * r2y
    n2 += r2z * r2z
    np.sqrt(n2, out=n2)
    c2 = cx * cx
    c2 += cy * cy
    c2 += cz * cz
    with np.errstate(divide="ignore", invalid="ignore"):
        k = d1 / n1
        k -= (d1 - l2) / n2  # r0 . r2 = r0 . r1 - |r0|^2
        den = c2 * c2
        if core > 0.0:
            den += (core * core * l2) ** 2
        np.sqrt(den, out=den)
        den *= _FOUR_PI
        k /= den
    if core == 0.0:  # on the segment's line: no velocity (with a core, c = 0 there)
        k[c2 <= (SINGULAR * SINGULAR) * l2 * l2] = 0.0
    k[~np.isfinite(k)] = 0.0  # a point on an endpoint
    cx *= k
    cy *= k
    cz *= k
    return cx, cy, cz


def unit_velocities(points, a, b, core: float = 0.0) -> np.ndarray:
    """Velocity [m/s per m^2/s] of each unit-circulation segment at each point.

    Parameters
    ----------
    points : ndarray, shape (np, 3)
        Field points [m].
    a, b : ndarray, shape (ns, 3)
        Start and end of each segment [m]; circulation positive by the right-hand rule
        about A -> B.
    core : float
        Vatistas (n = 2) core radius r_c [m], >= 0 (0: the singular law).

    Returns
    -------
    ndarray, shape (np, ns, 3)
    """
    p = np.asarray(points, dtype=float).reshape(-1, 3)
    a = np.asarray(a, dtype=float).reshape(-1, 3)
    b = np.asarray(b, dtype=float).reshape(-1, 3)
    out = np.empty((p.shape[0], a.shape[0], 3))
    if _use_numba(p.shape[0] * a.shape[0]):
        A, B = np.ascontiguousarray(a.T), np.ascontiguousarray(b.T)
        _compiled.unit_velocities(np.ascontiguousarray(p), A, B, float(core), SINGULAR, out)
        return out
    step = max(1, BLOCK // max(1, a.shape[0]))
    for i in range(0, p.shape[0], step):
        out[i : i + step] = np.stack(_kernel(p[i : i + step], a, b, core), axis=-1)
    return out


def induced_velocity(points, a, b, gamma, core: float = 0.0) -> np.ndarray:
    """Velocity [m/s] induced at ``points`` (np, 3) by segments A -> B of circulation
    ``gamma`` [m^2/s] (ns,), summed over the segments, shape (np, 3); memory-bounded."""
    p = np.asarray(points, dtype=float).reshape(-1, 3)
    a = np.asarray(a, dtype=float).reshape(-1, 3)
    b = np.asarray(b, dtype=float).reshape(-1, 3)
    g = np.asarray(gamma, dtype=float).ravel()
    keep = g != 0.0
    a, b, g = a[keep], b[keep], g[keep]
    out = np.zeros((p.shape[0], 3))
    if g.size == 0:
        return out
    if _use_numba(p.shape[0] * a.shape[0]):
        A, B = np.ascontiguousarray(a.T), np.ascontiguousarray(b.T)
        p, g = np.ascontiguousarray(p), np.ascontiguousarray(g)
        _compiled.induced_velocity(p, A, B, g, float(core), SINGULAR, out)
        return out
    step = max(1, BLOCK // g.size)
    for i in range(0, p.shape[0], step):
        ux, uy, uz = _kernel(p[i : i + step], a, b, core)
        out[i : i + step] = np.stack([ux @ g, uy @ g, uz @ g], axis=-1)
    return out
