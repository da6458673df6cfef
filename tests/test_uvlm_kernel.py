"""The vortex lattice's speed-ups keep its answers (issue 17, speed).

* the numba Biot-Savart kernel equals the numpy one (the reference) to 1e-13 (skipped
  only when numba is not installed);
* a rigidly moving lattice (heave, rotation) factors its influence matrix once, with the
  answers of a factorisation per step; a deforming one is factored every step.
"""

from __future__ import annotations

import importlib.util
import math
import sys

import numpy as np
import pytest

from dragonwing.aero.uvlm import biot_savart as bs
from dragonwing.aero.uvlm import simulate, solver
from dragonwing.aero.uvlm.geometry import flat_grid, incidence, lattice
from dragonwing.errors import ParameterError
from dragonwing.plate.planform import Rectangle

HAS_NUMBA = importlib.util.find_spec("numba") is not None
needs_numba = pytest.mark.skipif(not HAS_NUMBA, reason="numba is not installed")


@pytest.fixture
def kernel():
    """Restore the process's kernel after a test that changes it."""
    before = bs._state["choice"]
    yield bs.set_kernel
    bs.set_kernel(before)


def _cloud():
    """Points and segments, with points on a segment, on its line and at its ends."""
    rng = np.random.default_rng(17)
    a = rng.normal(size=(150, 3))
    b = a + 0.3 * rng.normal(size=(150, 3))
    p = rng.normal(size=(40, 3))
    p[0], p[1], p[2] = a[0], 0.5 * (a[1] + b[1]), 2.0 * b[2] - a[2]
    p[3] = b[3]
    g = rng.normal(size=150)
    return p, a, b, g


@needs_numba
@pytest.mark.parametrize("core", [0.0, 0.05])
def test_numba_kernel_equals_numpy(kernel, core):
    p, a, b, g = _cloud()
    kernel("numpy")
    u0, v0 = bs.unit_velocities(p, a, b, core), bs.induced_velocity(p, a, b, g, core)
    assert kernel("numba") == "numba" == bs.get_kernel()
    assert kernel("numpy") == "numpy" == bs.get_kernel()
    kernel("numba")
    u1, v1 = bs.unit_velocities(p, a, b, core), bs.induced_velocity(p, a, b, g, core)
    assert np.all(np.isfinite(u1)) and np.all(np.isfinite(v1))
    assert np.max(np.abs(u1 - u0)) <= 1e-13 * np.max(np.abs(u0))
    assert np.max(np.abs(v1 - v0)) <= 1e-13 * np.max(np.abs(v0))
    if core == 0.0:  # on the segment, its line and its ends: nothing from that segment
        assert np.all(u1[0, 0] == 0.0) and np.all(u1[1, 1] == 0.0)
        assert np.all(u1[2, 2] == 0.0) and np.all(u1[3, 3] == 0.0)


@needs_numba
def test_numba_run_equals_numpy_run(kernel):
    """A whole run (deforming grid, free wake, both loads) on either kernel."""
    p0 = flat_grid(Rectangle(3.0, 1.0), 2, 5)
    t = np.arange(9) * 0.1
    pts = np.broadcast_to(p0, (t.size, *p0.shape)).copy()
    pts[..., 2] = 0.05 * np.sin(4.0 * t)[:, None, None] * (p0[..., 0] / 3.0) ** 2
    vel = np.zeros_like(pts)
    vel[..., 2] = 0.2 * np.cos(4.0 * t)[:, None, None] * (p0[..., 0] / 3.0) ** 2
    v_inf = np.array([0.0, 5.0, 0.4])
    runs = {}
    for name in ("numpy", "numba"):
        kernel(name)
        runs[name] = simulate(pts, vel, t, v_inf, 1.2, wake_rows=50, core=0.01, wake="free")
    a, b = runs["numpy"], runs["numba"]
    for key in ("force", "force_kj", "power", "gamma", "wake_points"):
        x, y = getattr(a, key), getattr(b, key)
        assert np.max(np.abs(y - x)) <= 1e-12 * np.max(np.abs(x)), key


def test_set_kernel_refuses(kernel, monkeypatch):
    with pytest.raises(ParameterError, match="uvlm kernel"):
        kernel("fortran")
    import dragonwing.aero.uvlm as package

    monkeypatch.delattr(package, "_numba_kernel", raising=False)
    monkeypatch.setitem(sys.modules, "dragonwing.aero.uvlm._numba_kernel", None)
    monkeypatch.setattr(bs, "_compiled", None)
    with pytest.raises(ParameterError, match="numba is not installed"):
        kernel("numba")
    kernel("auto")  # without numba, auto stays with numpy for a call of any size
    monkeypatch.setattr(bs, "NUMBA_MIN_PAIRS", 10)
    p, a, b, g = _cloud()
    bs.induced_velocity(p, a, b, g)
    assert bs.get_kernel() == "numpy" == bs.get_kernel(10**9)
    assert kernel("numpy") == "numpy" == bs.get_kernel()


@needs_numba
def test_auto_uses_numba_for_large_calls_only(kernel, monkeypatch):
    """The kernel of a call depends on its size alone, never on the calls before: the same
    call gives the same bits whatever the process computed earlier."""
    p, a, b, g = _cloud()  # 40 x 150 = 6000 pairs
    kernel("numpy")
    ref = bs.induced_velocity(p, a, b, g)
    kernel("auto")
    monkeypatch.setattr(bs, "NUMBA_MIN_PAIRS", 6001)
    v0 = bs.induced_velocity(p, a, b, g)
    assert bs.get_kernel(6000) == "numpy" and np.array_equal(v0, ref)
    bs.induced_velocity(np.concatenate([p, p]), a, b, g)  # 12 000 pairs: numba
    assert bs.get_kernel(12_000) == "numba"
    assert np.array_equal(bs.induced_velocity(p, a, b, g), ref)  # the small call: numpy
    monkeypatch.setattr(bs, "NUMBA_MIN_PAIRS", 6000)
    v1 = bs.induced_velocity(p, a, b, g)
    assert np.max(np.abs(v1 - ref)) <= 1e-13 * np.max(np.abs(ref))


def _rotation(angle: float) -> np.ndarray:
    """About the chord (y) axis through the root: the flapping rotation."""
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def _d_rotation(angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[-s, 0.0, c], [0.0, 0.0, 0.0], [-c, 0.0, -s]])


def test_influence_matrix_is_rigid_invariant():
    """The normal-wash matrix of a rotated and moved lattice is the original's (the
    property the reuse of its factors rests on), computed from scratch for each."""
    p0 = flat_grid(Rectangle(2.0, 1.0), 3, 6)
    p1 = p0 @ _rotation(0.7).T + np.array([0.3, -0.2, 0.5])
    E = incidence(3, 6)
    A0 = solver._influence(lattice(p0, 0.05), 0.0, E)
    A1 = solver._influence(lattice(p1, 0.05), 0.0, E)
    assert np.max(np.abs(A1 - A0)) <= 1e-12 * np.max(np.abs(A0))
    assert solver._rigidly_moved(p1, p0)
    bent = p0.copy()
    bent[..., 2] += 0.1 * p0[..., 0] ** 2
    mirrored = bent * np.array([1.0, 1.0, -1.0])  # a reflection: no rigid motion
    assert solver._rigidly_moved(bent @ _rotation(0.2).T, bent)
    assert not solver._rigidly_moved(mirrored, bent)
    slightly = p0.copy()
    slightly[..., 2] += 1e-8 * p0[..., 0] ** 2  # a deflection of 4e-8 of the span
    assert not solver._rigidly_moved(slightly, p0)


def _flapping(nt: int = 12):
    """A rigid 2 x 6 wing flapping about its root chord, and its grid velocity."""
    p0 = flat_grid(Rectangle(3.0, 1.0), 2, 6)
    t = np.arange(nt) * 0.05
    phi = 0.4 * np.sin(3.0 * t)
    dphi = 1.2 * np.cos(3.0 * t)
    pts = np.stack([p0 @ _rotation(f).T for f in phi])
    vel = np.stack([d * (p0 @ _d_rotation(f).T) for f, d in zip(phi, dphi, strict=True)])
    return pts, vel, t


@pytest.mark.parametrize("motion", ["heave", "flap", "bend"])
def test_rigid_motion_factors_once(monkeypatch, motion):
    if motion == "flap":
        pts, vel, t = _flapping()
    else:
        p0 = flat_grid(Rectangle(3.0, 1.0), 2, 6)
        t = np.arange(12) * 0.05
        pts = np.broadcast_to(p0, (t.size, *p0.shape)).copy()
        shape = 1.0 if motion == "heave" else (p0[..., 0] / 3.0) ** 2
        pts[..., 2] += 0.1 * np.sin(3.0 * t)[:, None, None] * shape
        vel = np.zeros_like(pts)
        vel[..., 2] = 0.3 * np.cos(3.0 * t)[:, None, None] * shape
    v_inf = np.array([0.0, 5.0, 0.3])
    calls = []
    influence = solver._influence
    monkeypatch.setattr(solver, "_influence", lambda *a: calls.append(1) or influence(*a))
    h = simulate(pts, vel, t, v_inf, 1.2, wake_rows=40, wake="prescribed")
    assert len(calls) == (t.size if motion == "bend" else 1)
    calls.clear()
    monkeypatch.setattr(solver, "RIGID_TOLERANCE", -1.0)  # never reuse: a factor per step
    ref = simulate(pts, vel, t, v_inf, 1.2, wake_rows=40, wake="prescribed")
    assert len(calls) == t.size
    for key in ("force", "force_kj", "gamma"):
        x, y = getattr(ref, key), getattr(h, key)
        assert np.max(np.abs(y - x)) <= 1e-10 * np.max(np.abs(x)), key


def test_a_numba_that_cannot_compile_is_refused_or_skipped(kernel, monkeypatch):
    """numba installed but failing to compile: "numba" is refused naming why, "auto" stays
    with numpy (its answers are the same), never a traceback."""
    import types

    import dragonwing.aero.uvlm as package

    broken = types.ModuleType("dragonwing.aero.uvlm._numba_kernel")

    def warm_up():
        raise RuntimeError("no LLVM here")

    broken.warm_up = warm_up
    monkeypatch.delattr(package, "_numba_kernel", raising=False)
    monkeypatch.setitem(sys.modules, "dragonwing.aero.uvlm._numba_kernel", broken)
    monkeypatch.setattr(bs, "_compiled", None)
    with pytest.raises(ParameterError, match="cannot compile.*no LLVM here"):
        kernel("numba")
    kernel("auto")
    monkeypatch.setattr(bs, "NUMBA_MIN_PAIRS", 10)
    monkeypatch.setattr(bs, "_compiled", None)
    p, a, b, g = _cloud()
    v = bs.induced_velocity(p, a, b, g)
    assert bs.get_kernel() == "numpy" and np.all(np.isfinite(v))
