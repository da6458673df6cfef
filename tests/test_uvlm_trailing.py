"""Where the latest shed vortex lies: ``simulate(..., trailing="relative")`` (issue 17).

The flapping wing's mean lift parted from PteraSoftware's as the amplitude squared
(docs/uvlm_comparison.md, "A rigid flapping wing"): PteraSoftware ends the trailing row of
rings at a quarter of the edge's travel relative to the air in the step, (V - v_TE) dt / 4,
dragonwing's default along the chord, U dt / 4. Checked here: the placement itself, the
Galilean invariance that only the relative placement keeps exactly, and the time-step
convergence of the flapping wing's mean lift, in which both placements reach one limit
and the relative one is the nearer at a coarse step.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from dragonwing.aero.uvlm import simulate
from dragonwing.errors import ParameterError

U = 10.0  # [m/s]


def _grid(nc: int, ns: int, span: float) -> np.ndarray:
    """Flat rectangle, chord 1 m along +y, span along +x, in z = 0."""
    p = np.zeros((nc + 1, ns + 1, 3))
    p[..., 0] = np.linspace(0.0, span, ns + 1)[None]
    p[..., 1] = np.linspace(0.0, 1.0, nc + 1)[:, None]
    return p


def test_the_relative_trailing_row_is_a_quarter_of_the_edges_travel_relative_to_the_air():
    p0, dt, w = _grid(2, 3, 3.0), 0.05, 2.0
    t = np.arange(4) * dt
    pts = np.broadcast_to(p0, (4, *p0.shape)).copy()
    pts[..., 2] += w * t[:, None, None]
    vel = np.zeros_like(pts)
    vel[..., 2] = w  # heaving up at w
    v_inf = np.array([0.0, U, 0.0])
    rel = simulate(pts, vel, t, v_inf, 1.0, wake_rows=10, wake="prescribed", trailing="relative")
    chord = simulate(pts, vel, t, v_inf, 1.0, wake_rows=10, wake="prescribed")
    edge = pts[-1, -1]
    # the wake's first row is the trailing row of the last step's rings
    expect = edge + 0.25 * dt * (v_inf - np.array([0.0, 0.0, w]))
    np.testing.assert_allclose(rel.wake_points[0], expect, rtol=0, atol=1e-14)
    np.testing.assert_allclose(chord.wake_points[0], edge + np.array([0.0, 0.25 * U * dt, 0.0]),
                               atol=1e-14)  # fmt: skip


def _start(moving: bool, trailing: str, w: float = 2.0, nt: int = 12):
    """An impulsive start: the wing at zero incidence sinking at w in the stream U (moving),
    or held fixed in the stream (0, U, w), the same motion relative to the air."""
    p0, dt = _grid(2, 4, 2.0), 0.05
    t = np.arange(nt) * dt
    if moving:
        pts = np.broadcast_to(p0, (nt, *p0.shape)).copy()
        pts[..., 2] -= w * t[:, None, None]
        vel = np.zeros_like(pts)
        vel[..., 2] = -w
        v_inf = [0.0, U, 0.0]
    else:
        pts, vel, v_inf = p0, np.zeros_like(p0), [0.0, U, w]
    h = simulate(pts, vel, t, v_inf, 1.0, wake_rows=nt, wake="prescribed", trailing=trailing)
    return h.force, h.force_kj


def test_only_the_relative_placement_keeps_galilean_invariance():
    # Potential flow depends on the motion relative to the air alone: a sinking wing and
    # the fixed wing in the oblique stream feel the same force at every step.
    pairs = zip(_start(True, "relative"), _start(False, "relative"), strict=True)
    for k, (a, b) in enumerate(pairs):
        np.testing.assert_allclose(a, b, rtol=0, atol=1e-10 * np.abs(b).max(), err_msg=str(k))
    pairs = zip(_start(True, "chord"), _start(False, "chord"), strict=True)
    chord = [np.abs(a - b).max() / np.abs(b).max() for a, b in pairs]
    # along the chord, U dt / 4 against |V| dt / 4 off the stream: 0.5 % apart here
    assert min(chord) > 1e-3


def _flap_mean_cl(steps_per_cycle: int, trailing: str, phi0: float = 15.0) -> float:
    """Mean Kutta-Joukowski C_L over the third cycle of a 2 x 4 wing (AR 2, alpha 5 deg)
    flapping rigidly about its root chord, phi = phi0 sin(2 pi t / T), T = 0.6 s (k = 0.52),
    driven with the exact rigid velocity omega x r."""
    nc, ns, span, period = 2, 4, 2.0, 0.6
    p0 = _grid(nc, ns, span)
    dt = period / steps_per_cycle
    nt = 3 * steps_per_cycle + 1
    t = np.arange(nt) * dt
    om = 2.0 * math.pi / period
    phi = math.radians(phi0) * np.sin(om * t)
    dphi = math.radians(phi0) * om * np.cos(om * t)
    x = p0[..., 0]
    pts = np.broadcast_to(p0, (nt, *p0.shape)).copy()
    pts[..., 0] = x * np.cos(phi)[:, None, None]
    pts[..., 2] = x * np.sin(phi)[:, None, None]
    vel = np.zeros_like(pts)
    vel[..., 0] = -x * (np.sin(phi) * dphi)[:, None, None]
    vel[..., 2] = x * (np.cos(phi) * dphi)[:, None, None]
    a = math.radians(5.0)
    v_inf = U * np.array([0.0, math.cos(a), math.sin(a)])
    e_l = np.array([0.0, -math.sin(a), math.cos(a)])
    h = simulate(pts, vel, t, v_inf, 1.0, wake_rows=nt, wake="prescribed", trailing=trailing)
    return float((h.force_kj @ e_l)[-steps_per_cycle:].mean() / (0.5 * U**2 * span))


@pytest.fixture(scope="module")
def flap_convergence():
    return {(n, tr): _flap_mean_cl(n, tr) for n in (12, 24, 48) for tr in ("chord", "relative")}


def test_both_placements_converge_to_one_flapping_lift_the_relative_one_faster(flap_convergence):
    c = flap_convergence
    # first-order Richardson extrapolation of each placement to dt -> 0
    lim = {tr: 2.0 * c[48, tr] - c[24, tr] for tr in ("chord", "relative")}
    assert lim["chord"] == pytest.approx(lim["relative"], rel=1e-3)
    ref = lim["relative"]
    err = {tr: abs(c[12, tr] - ref) for tr in ("chord", "relative")}
    # at 12 steps a cycle (the edge's tip moves up to 0.55 U): the chord placement's mean is
    # 2.3 % low, the relative one's 0.5 %
    assert err["relative"] < 0.35 * err["chord"]
    assert err["relative"] / ref < 0.01


def test_a_placement_that_does_not_exist():
    p = _grid(1, 1, 1.0)
    with pytest.raises(ParameterError, match="trailing"):
        simulate(p, np.zeros_like(p), [0.0, 0.1], [0, U, 0], 1.0, wake_rows=2, trailing="span")
