"""The vortex lattice's loads (issue 17, docs/uvlm.md "Loads"): the Bernoulli panel
pressure and the Kutta-Joukowski segment force agree in unsteady flow (the trailing-edge
segment's force, the step's shed vortex), heaving and pitching wings approach Theodorsen
as the aspect ratio grows, the moment, and the outputs (to_xarray, aero --plot / --out).

Coarse meshes (2 or 4 chordwise panels), two or three cycles; the finer trends are in
docs/uvlm.md (``python benchmarks/uvlm_loads.py``)."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

import dragonwing as dw
from dragonwing.aero.uvlm import simulate, steady
from dragonwing.aero.uvlm.analytic import heave_lift, pitch_lift, theodorsen
from dragonwing.aero.uvlm.geometry import flat_grid, lattice, segments
from dragonwing.cli import main
from dragonwing.plate.planform import Rectangle

K = 0.5236  # omega c / 2U: 24 steps per period at dt = dc / U with 4 chordwise panels


def _oscillate(motion: str, ar: float, nc: int, ns: int, cycles: int = 2):
    """(Bernoulli, Kutta-Joukowski) complex lift per span over Theodorsen's of a chord-1
    rectangle heaving (0.01 c) or pitching (0.01 rad about the quarter chord), rho = U =
    1, dt = dc / U, the last cycle fitted; and the run's history."""
    p0 = flat_grid(Rectangle(ar, 1.0), nc, ns)
    omega = 2.0 * K
    period = 2 * math.pi / omega
    spc = round(period * nc)
    t = np.arange(cycles * spc + 1) * (period / spc)
    amp = 0.01
    pts = np.broadcast_to(p0, (t.size, *p0.shape)).copy()
    vel = np.zeros_like(pts)
    if motion == "heave":
        pts[..., 2] = (amp * np.sin(omega * t))[:, None, None]
        vel[..., 2] = (amp * omega * np.cos(omega * t))[:, None, None]
        ref = heave_lift(K, 1.0, 1.0, 1.0)
    else:
        al, ald = amp * np.sin(omega * t), amp * omega * np.cos(omega * t)
        dy = p0[None, ..., 1] - 0.25
        pts[..., 1] = 0.25 + dy * np.cos(al)[:, None, None]
        pts[..., 2] = -dy * np.sin(al)[:, None, None]
        vel[..., 1] = -dy * (np.sin(al) * ald)[:, None, None]
        vel[..., 2] = -dy * (np.cos(al) * ald)[:, None, None]
        ref = pitch_lift(K, 1.0, 1.0, 1.0, 0.25)
    h = simulate(pts, vel, t, [0.0, 1.0, 0.0], 1.0, wake_rows=10**4, wake="prescribed")
    last = t >= t[-1] - period + 1e-9
    m = np.stack([np.ones(last.sum()), np.cos(omega * t[last]), np.sin(omega * t[last])], 1)
    out = []
    for f in (h.force[:, 2], h.force_kj[:, 2]):
        _, bc, bs = np.linalg.lstsq(m, f[last], rcond=None)[0]
        out.append(complex(bs, bc) / amp / ar / ref)
    return out[0], out[1], h


def test_pitch_lift_limits():
    """Theodorsen's pitching lift: k -> 0 is the steady 2 pi rho U^2 b alpha (any
    axis); about the three-quarter chord (a = 1/2) the circulatory part is C(k) times
    the quasi-steady one, the rest the added mass pi rho b^2 (i omega U + b omega^2 / 2)."""
    np.testing.assert_allclose(pitch_lift(1e-6, 1.0, 1.0, 1.0, 0.4), 2 * math.pi * 0.5,
                               rtol=1e-4)  # fmt: skip
    k, b = 0.8, 0.5
    w = 2 * k
    am = math.pi * b * b * (1j * w + b * 0.5 * w**2)
    np.testing.assert_allclose(pitch_lift(k, 1.0, 1.0, 1.0, 0.75) - am,
                               2 * math.pi * b * theodorsen(k), rtol=1e-12)  # fmt: skip


def test_bernoulli_and_segment_lift_agree_on_a_heaving_wing():
    """The regression of issue 17: the panel pressure (K&P's form) left out the force of
    the trailing-edge segment (the step's shed vortex), and its lift amplitude was 15 %
    above the segment force's at dt = dc / U with 4 chordwise panels (33 % in this case,
    2 x 8: benchmarks/uvlm.json, ``limits_before_load_fix``). Now the two agree; the
    histories agree step by step too."""
    b, kj, h = _oscillate("heave", 4.0, 2, 8, cycles=3)
    assert abs(abs(b) / abs(kj) - 1) < 2e-3 and abs(np.angle(b / kj)) < 1e-3, (b, kj)
    scale = np.abs(h.force_kj[:, 2]).max()
    np.testing.assert_allclose(h.force[:, 2], h.force_kj[:, 2], atol=5e-3 * scale)


def _impulse(points, h, dt: float) -> np.ndarray:
    """The vortex system's impulse / rho, sum of Gamma S over all rings, S = 1/2 loop x
    x dl the vector area (Saffman, Vortex Dynamics, §3.2; section unverified): every
    segment's net circulation times 1/2 a x b, the wing's rings and the wake's."""
    a, b, s = segments(lattice(points, 0.25 * dt).corners, h.gamma[-1])
    a2, b2, s2 = segments(h.wake_points, h.wake_gamma)
    a, b, s = np.concatenate([a, a2]), np.concatenate([b, b2]), np.concatenate([s, s2])
    return 0.5 * (s[:, None] * np.cross(a, b)).sum(axis=0)


@pytest.mark.parametrize("dt", [0.5, 0.125])
def test_the_force_is_the_rate_of_change_of_the_impulse(dt):
    """An independent reference: the force of the air on the wing is -rho dI/dt, I the
    impulse of all the vorticity (the wake's too). Over each step of a heaving wing
    (prescribed wake) the lattice's Bernoulli force equals it, moved to the step's time
    (3/2 of the last step's minus 1/2 of the one before), to 1e-4: at U dt = dc and at
    U dt = dc / 4, where the trailing ring is shorter than the panel. Before the fix the
    lift was 15 % (U dt = dc) and 23 % (dc / 4) off it."""
    p0 = flat_grid(Rectangle(4.0, 1.0), 2, 4)
    n, omega = 14, 1.0472
    t = np.arange(n) * dt
    pts = np.broadcast_to(p0, (n, *p0.shape)).copy()
    pts[..., 2] = (0.01 * np.sin(omega * t))[:, None, None]
    vel = np.zeros_like(pts)
    vel[..., 2] = (0.01 * omega * np.cos(omega * t))[:, None, None]
    imp = {}
    for m in (n - 2, n - 1, n):
        h = simulate(pts[:m], vel[:m], t[:m], [0, 1.0, 0], 1.0, wake_rows=100,
                     wake="prescribed")  # fmt: skip
        imp[m] = _impulse(pts[m - 1], h, dt)
    f1, f0 = -(imp[n] - imp[n - 1]) / dt, -(imp[n - 1] - imp[n - 2]) / dt
    ref = 1.5 * f1 - 0.5 * f0
    assert abs(h.force[-1, 2] / ref[2] - 1) < 1e-4, (h.force[-1], ref)
    assert abs(h.force_kj[-1, 2] / ref[2] - 1) < 1e-4


@pytest.fixture(scope="module")
def trend() -> dict:
    """Heave and pitch at AR 4 and 8, 4 chordwise panels, one spanwise per chord."""
    return {(m, ar): _oscillate(m, ar, 4, int(ar))[:2] for m in ("heave", "pitch")
            for ar in (4.0, 8.0)}  # fmt: skip


@pytest.mark.parametrize("motion", ["heave", "pitch"])
def test_oscillating_wing_approaches_theodorsen_from_below(trend, motion):
    """|L| / |L_Theodorsen| below 1 (a finite wing) and rising with the aspect ratio;
    the phase error shrinking and under 6 degrees (docs/uvlm.md has AR 4 .. 32). Before
    the fix the Bernoulli amplitude exceeded Theodorsen's 2-D one at AR 8."""
    (b4, _), (b8, k8) = trend[(motion, 4.0)], trend[(motion, 8.0)]
    assert abs(b4) < abs(b8) < 1.0, (abs(b4), abs(b8))
    assert abs(b8) > 0.95
    assert abs(np.angle(b8)) < abs(np.angle(b4)) < math.radians(6.0)
    assert abs(abs(k8) / abs(b8) - 1) < 2e-3  # the two paths, pitching too


def test_moment_centre_of_pressure_and_moment_point():
    """Steady AR 8 at 5 degrees: the centre of pressure near the quarter chord (thin
    airfoil theory; the lattice's lumped vortices put it there exactly in 2-D); the
    moment about another point is M + (o - o') x F."""
    a = math.radians(5.0)
    v = np.array([0.0, math.cos(a), math.sin(a)])
    p = flat_grid(Rectangle(8.0, 1.0), 4, 16)
    h = steady(p, v, 1.0, 1e3)
    f, mo = h.force[0], h.moment[0]
    y_cp = mo[0] / f[2]  # M_x = sum y f_z on the flat wing (z = 0)
    assert abs(y_cp - 0.25) < 0.01, y_cp
    assert abs(-mo[1] / f[2] - 4.0) < 0.05  # spanwise centre near mid-span (symmetric)
    o = np.array([1.0, 0.3, 0.2])
    h2 = steady(p, v, 1.0, 1e3, moment_point=o)
    np.testing.assert_allclose(h2.moment[0], mo + np.cross(-o, f), rtol=1e-10, atol=1e-14)
    np.testing.assert_allclose(h2.moment_point, o)


UV = {"air": {"model": "uvlm"}, "uvlm": {"chordwise_panels": 2, "spanwise_panels": 4}}


def test_fixed_wing_and_impact_to_xarray():
    """The histories, the pressure (time, chordwise, spanwise) and the final wake in the
    dataset; the pressure integrates to the force, and the impact's dataset carries both
    lifts."""
    pytest.importorskip("xarray")
    fw = dw.fixed_wing(UV, chords=2.0)
    ds = fw.to_xarray()
    h = fw.history
    nt = h.times.size
    assert ds["pressure"].shape == (nt, 2, 4) and ds["moment"].shape == (nt, 3)
    assert ds["wake_corners"].shape == h.wake_points.shape
    np.testing.assert_array_equal(ds["wake_gamma"].values, h.wake_gamma)
    np.testing.assert_array_equal(ds["lift"].values, fw.lift)
    f = (ds["pressure"].values[..., None] * (h.area[..., None] * [0, 0, 1])).sum(axis=(1, 2))
    np.testing.assert_allclose(f, ds["force"].values, rtol=1e-12, atol=1e-18)
    assert ds.attrs["lift_coefficient"] == fw.summary["lift_coefficient"]
    imp = dw.uvlm_lift({**UV, "uvlm": {**UV["uvlm"], "steps_per_cycle": 8},
                        "time": {"end": 0.0045}})  # fmt: skip
    di = imp.to_xarray()
    np.testing.assert_array_equal(di["lift_eq31"].values, imp.lift_eq31)
    np.testing.assert_array_equal(di["power"].values, imp.power)
    assert di["grid"].shape == (3, 5, 3) and di.attrs["modes"] == [0]
    assert np.ptp(di["grid"].values[..., 2]) > 0  # the deflected surface at the last step


def _run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_aero_plot_and_out(capsys, tmp_path):
    """--plot draws the wing and wake, --out writes the dataset of dw.fixed_wing; a
    second run on the same files is refused (exit 2, files unchanged), --overwrite
    replaces; a --out that is not .nc or is the config file is refused before any work."""
    xr = pytest.importorskip("xarray")
    png, nc = tmp_path / "wake.png", tmp_path / "aero.nc"
    flags = ["--chordwise-panels", "2", "--spanwise-panels", "4", "--chords", "2"]
    code, out, err = _run(capsys, "aero", "--json", *flags, "--plot", str(png), "--out", str(nc))
    assert code == 0, err
    data = json.loads(out)
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 10_000
    with xr.open_dataset(nc) as ds:
        res = dw.fixed_wing(UV, chords=2.0)
        np.testing.assert_allclose(ds["moment"].values, res.moment, rtol=1e-12)
        assert ds["wake_gamma"].shape == res.history.wake_gamma.shape
    assert data["moment_root_le_Nm"] == res.moment.tolist()
    before = nc.read_bytes()
    code, out, err = _run(capsys, "aero", *flags, "--out", str(nc))
    assert code == 2 and err.count("\n") == 1 and "--out" in err and nc.read_bytes() == before
    code, _, err = _run(capsys, "aero", *flags, "--out", str(nc), "--overwrite")
    assert code == 0, err
    cfg = tmp_path / "c.toml"
    cfg.write_text("")
    for bad, name in ((str(tmp_path / "a.csv"), "--out"), (str(cfg), "--out")):
        code, _, err = _run(capsys, "aero", "--config", str(cfg), *flags, "--out", bad)
        assert code == 2 and name in err, err
    code, _, err = _run(capsys, "aero", *flags, "--plot", str(tmp_path / "w.gif"))
    assert code == 2 and "--plot" in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["aero.nc", "c.toml", "wake.png"]
