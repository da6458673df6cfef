"""The unsteady vortex-lattice method (issue 17, docs/uvlm.md): the kernel against
closed forms, the fixed wing against lifting-surface, Wagner and Theodorsen values as
trends with the aspect ratio, the impact beside Eq. 31, and bad input.

Coarse meshes throughout (4 chordwise panels, two spanwise per unit of aspect ratio);
the finer studies are in docs/uvlm.md and benchmarks/uvlm.py."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

import dragonwing as dw
from dragonwing.aero.uvlm import simulate, steady
from dragonwing.aero.uvlm.analytic import heave_lift, helmbold, theodorsen, wagner, wagner_jones
from dragonwing.aero.uvlm.biot_savart import induced_velocity, unit_velocities
from dragonwing.aero.uvlm.geometry import flat_grid, lattice
from dragonwing.cli import main
from dragonwing.errors import ParameterError
from dragonwing.plate.planform import Rectangle

ALPHA = math.radians(5.0)
V_INF = np.array([0.0, math.cos(ALPHA), math.sin(ALPHA)])
E_LIFT = np.array([0.0, -math.sin(ALPHA), math.cos(ALPHA)])


def _grid(ar: float, nc: int = 4) -> np.ndarray:
    return flat_grid(Rectangle(ar, 1.0), nc, round(ar * nc / 2))


def _cl(force, ar: float) -> float:
    return float(force @ E_LIFT / (0.5 * ar))  # rho = U = c = 1


# ---------------------------------------------------------------------------
# kernel


def test_long_segment_is_the_line_vortex_and_the_core_is_vatistas():
    """A segment 2e4 long at distance h from its midpoint: Gamma / (2 pi h), along
    e_segment x e_r; with the Vatistas core the factor h^2 / sqrt(h^4 + r_c^4)."""
    a, b = np.array([[-1e4, 0.0, 0.0]]), np.array([[1e4, 0.0, 0.0]])
    for h in (0.1, 1.0):
        v = induced_velocity([[0.0, h, 0.0]], a, b, [2.0])[0]
        np.testing.assert_allclose(v, [0.0, 0.0, 2.0 / (2 * np.pi * h)], rtol=1e-7)
        vc = induced_velocity([[0.0, h, 0.0]], a, b, [2.0], core=0.5)[0]
        np.testing.assert_allclose(vc[2] / v[2], h**2 / math.sqrt(h**4 + 0.5**4), rtol=1e-7)
    # on the line itself: nothing (singular law), finite with a core
    assert np.all(induced_velocity([[0.0, 0.0, 0.0], a[0]], a, b, [1.0]) == 0.0)


def test_square_ring_at_its_centre():
    """Four sides a: 2 sqrt(2) Gamma / (pi a) at the centre (each side Gamma sqrt(2) /
    (2 pi a)), normal to the ring; the unit influences sum to the same."""
    c = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], dtype=float)
    a, b = c, np.roll(c, -1, axis=0)
    v = induced_velocity([[0.5, 0.5, 0.0]], a, b, np.ones(4))[0]
    np.testing.assert_allclose(v, [0, 0, 2 * math.sqrt(2) / math.pi], rtol=1e-12)
    u = unit_velocities([[0.5, 0.5, 0.0]], a, b).sum(axis=1)[0]
    np.testing.assert_allclose(u, v, rtol=1e-12)


def test_lattice_geometry_of_a_flat_rectangle():
    lat = lattice(_grid(2.0))
    np.testing.assert_allclose(lat.area.sum(), 2.0, rtol=1e-12)
    np.testing.assert_allclose(lat.normal[..., 2], 1.0)
    np.testing.assert_allclose(lat.collocation[0, 0], [0.25, 0.1875, 0.0])  # 3/4 chord


def test_wagner_integral_against_jones_and_the_limits():
    s = np.array([0.0, 2.0, 16.0, 60.0])
    phi = wagner(s)
    assert phi[0] == 0.5 and abs(phi[-1] - 1) < 0.02
    np.testing.assert_allclose(phi[1:], wagner_jones(s[1:]), atol=0.01)
    np.testing.assert_allclose(theodorsen(0.5), 0.5979 - 0.1507j, atol=2e-4)  # tabulated


# ---------------------------------------------------------------------------
# fixed wing


@pytest.fixture(scope="module")
def steady_slopes() -> dict[float, float]:
    out = {}
    for ar in (4.0, 8.0):
        h = steady(flat_grid(Rectangle(ar, 1.0), 4, int(4 * ar)), V_INF, 1.0, 1e3)  # square
        out[ar] = _cl(h.force[0], ar) / ALPHA
    return out


def test_steady_lift_slope_against_helmbold(steady_slopes):
    """Within 6 % of Helmbold's slope at aspect ratios 4 and 8 (4 x 4 AR square panels;
    docs/uvlm.md has the mesh study), and rising toward 2 pi with the aspect ratio."""
    for ar, slope in steady_slopes.items():
        assert abs(slope / helmbold(ar) - 1) < 0.06, (ar, slope, helmbold(ar))
    assert steady_slopes[4.0] < steady_slopes[8.0] < 2 * math.pi


def test_bernoulli_and_kutta_joukowski_lift_agree_and_symmetry():
    """Two paths to one lift (the panel pressures, the segment forces) within 2 %; a
    symmetric wing at an angle of attack has no side force and a symmetric circulation."""
    h = steady(_grid(4.0), V_INF, 1.0, 1e3)
    cl, cl_kj = _cl(h.force[0], 4.0), _cl(h.force_kj[0], 4.0)
    assert abs(cl_kj / cl - 1) < 0.02
    assert abs(h.force_kj[0][0]) < 1e-12 * abs(cl)
    np.testing.assert_allclose(h.gamma[0], h.gamma[0][:, ::-1], rtol=1e-10, atol=1e-14)
    cd = float(h.force_kj[0] @ V_INF / 2.0)
    e = cl_kj**2 / (math.pi * 4.0 * cd)  # span efficiency of the near-field drag
    assert 0.8 < e < 1.2


@pytest.fixture(scope="module")
def impulsive() -> dict[float, np.ndarray]:
    """CL(t) of the impulsive start at AR 4 and 8, dt = dc / U, 8 chords of travel."""
    out = {}
    for ar in (4.0, 8.0):
        p = _grid(ar)
        t = np.arange(33) * 0.25
        h = simulate(p, np.zeros_like(p), t, V_INF, 1.0, wake_rows=1000, wake="prescribed")
        out[ar] = h.force @ E_LIFT / (0.5 * ar)
    return out


def test_impulsive_start_tends_to_the_steady_solution(impulsive, steady_slopes):
    """The long start (8 chords) within 2 % of the steady solve; rising throughout."""
    for ar, cl in impulsive.items():
        ref = _cl(steady(_grid(ar), V_INF, 1.0, 1e3).force[0], ar)  # the same mesh
        assert abs(cl[-1] / ref - 1) < 0.02
        assert np.all(np.diff(cl[2:]) > 0)


def test_impulsive_start_approaches_wagner_as_the_aspect_ratio_grows(impulsive):
    """CL(s) / CL_steady (the steady solve of the same mesh) against phi(s) at s = 2, 4,
    8 semichords: a finite wing reaches its steady lift sooner (the trailing vortices), and
    less so at the larger AR; the excess is docs/uvlm.md's table (``python
    benchmarks/uvlm.py --limits``; before the load fix 0.243, 0.188, 0.129 at AR 4)."""
    s = np.array([2.0, 4.0, 8.0])
    i = (s / 2 / 0.25).astype(int)  # s = 2 U t / c, dt = 0.25
    phi = wagner(s)
    err = {}
    for ar, cl in impulsive.items():
        ratio = cl[i] / _cl(steady(_grid(ar), V_INF, 1.0, 1e3).force[0], ar)
        err[ar] = ratio - phi
        assert np.all(err[ar] > 0)
    assert np.all(err[8.0] < err[4.0])
    np.testing.assert_allclose(err[4.0], [0.205, 0.175, 0.126], atol=1e-3)
    np.testing.assert_allclose(err[8.0], [0.138, 0.123, 0.097], atol=1e-3)


def _heave(ar: float, k: float) -> complex:
    """Complex lift per span / heave amplitude of the last of 2.5 cycles."""
    p0 = _grid(ar)
    omega = 2 * k
    period = 2 * math.pi / omega
    n = round(2.5 * period / 0.25)
    dt = 2.5 * period / n
    t = np.arange(n + 1) * dt
    h0 = 0.01
    pts = np.broadcast_to(p0, (t.size, *p0.shape)).copy()
    pts[..., 2] = (h0 * np.sin(omega * t))[:, None, None]
    vel = np.zeros_like(pts)
    vel[..., 2] = (h0 * omega * np.cos(omega * t))[:, None, None]
    res = simulate(pts, vel, t, [0.0, 1.0, 0.0], 1.0, wake_rows=10**4, wake="prescribed",
                   kutta_joukowski=False)  # fmt: skip
    last = t >= t[-1] - period - 1e-9
    m = np.stack([np.ones(last.sum()), np.cos(omega * t[last]), np.sin(omega * t[last])], 1)
    _, bc, bs = np.linalg.lstsq(m, res.force[last, 2], rcond=None)[0]
    return complex(bs, bc) / h0 / ar


def test_heaving_plate_approaches_theodorsen_as_the_aspect_ratio_grows():
    """k = 0.5: the phase error to Theodorsen shrinks from AR 4 to AR 8; the amplitude
    rises toward Theodorsen's from below, within 12 % (docs/uvlm.md: AR 4 .. 32)."""
    ref = heave_lift(0.5, 1.0, 1.0, 1.0)
    phase, amp = {}, {}
    for ar in (4.0, 8.0):
        lc = _heave(ar, 0.5)
        amp[ar] = abs(lc) / abs(ref)
        assert abs(amp[ar] - 1) < 0.12, (ar, amp[ar])
        phase[ar] = abs(np.angle(lc / ref))
    assert amp[4.0] < amp[8.0] < 1.0
    assert phase[8.0] < phase[4.0] < math.radians(15)


def test_free_wake_and_core_change_little_at_a_small_angle():
    """A free wake and a core of 2 % of the chord move C_L by under 1 % at 5 degrees."""
    p = _grid(4.0)
    t = np.arange(13) * 0.25
    base = simulate(p, np.zeros_like(p), t, V_INF, 1.0, wake_rows=100, wake="prescribed")
    free = simulate(p, np.zeros_like(p), t, V_INF, 1.0, wake_rows=100, wake="free", core=0.02)
    assert abs(free.force[-1] @ E_LIFT / (base.force[-1] @ E_LIFT) - 1) < 0.01
    assert not np.allclose(free.wake_points, base.wake_points)  # the free wake did move


# ---------------------------------------------------------------------------
# the command line, the API, bad input

COARSE = ["--chordwise-panels", "2", "--spanwise-panels", "4"]


def _run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_aero_cli_equals_the_api(capsys):
    code, out, err = _run(capsys, "aero", "--json", "--start", "steady", *COARSE)
    assert code == 0, err
    data = json.loads(out)
    cfg = {"air": {"model": "uvlm"}, "uvlm": {"chordwise_panels": 2, "spanwise_panels": 4}}
    res = dw.fixed_wing(cfg, start="steady")
    assert data["lift_coefficient"] == res.summary["lift_coefficient"]
    assert data["lift"] == pytest.approx(
        data["lift_coefficient"] * 0.5 * 1.29 * 1.649**2 * 0.03 * 0.009, rel=1e-12
    )
    assert abs(data["side_force"]) < 1e-12 * data["lift"]


def test_lift_uvlm_cli_equals_the_api_and_the_default_is_eq31(capsys):
    flags = [*COARSE, "--steps-per-cycle", "8", "--t-end", "0.0045"]
    code, out, err = _run(capsys, "lift", "--json", "--air-model", "uvlm", *flags)
    assert code == 0, err
    data = json.loads(out)
    res = dw.uvlm_lift(
        {"uvlm": {"chordwise_panels": 2, "spanwise_panels": 4, "steps_per_cycle": 8},
         "time": {"end": 0.0045}}
    )  # fmt: skip
    assert data["lift_N"] == res.lift.tolist() and data["lift_peak_N"] > 0
    assert 0.5 < data["peak_ratio_uvlm_to_eq31"] < 1.5
    # the same response read by Eq. 31 on the UVLM's steps
    assert data["lift_eq31_N"] == res.lift_eq31.tolist()
    code, plain, _ = _run(capsys, "lift", "--json")
    code2, qs, _ = _run(capsys, "lift", "--json", "--air-model", "quasi-steady")
    assert code == code2 == 0 and plain == qs


@pytest.mark.parametrize(
    ("argv", "name"),
    [
        (["aero", "--chordwise-panels", "0"], "uvlm.chordwise_panels"),
        (["aero", "--spanwise-panels", "0"], "uvlm.spanwise_panels"),
        (["aero", "--chordwise-panels", "64", "--spanwise-panels", "256"],
         "uvlm.spanwise_panels"),
        (["aero", "--time-step", "0.01"], "uvlm.time_step"),
        (["aero", "--steps-per-cycle", "10"], "--steps-per-cycle"),
        (["aero", "--air-model", "quasi-steady"], "air.model"),
        (["aero", "--air-model", "vortex"], "air.model"),
        (["aero", "--wake", "rigid"], "uvlm.wake"),
        (["aero", "--angle-of-attack", "45"], "angle_of_attack"),
        (["lift", "--air-model", "uvlm", "--steps-per-cycle", "0"], "uvlm.steps_per_cycle"),
        (["lift", "--air-model", "uvlm", "--time-step", "1e-2"], "uvlm.time_step"),
        (["flap", "--air-model", "uvlm"], "uvlm.wake"),  # hovering: a prescribed wake
        (["lift", "--air-model", "uvlm", "--added-mass", "strip"], "air.added_mass"),
    ],
)  # fmt: skip
def test_bad_input_one_line_exit_2(capsys, tmp_path, monkeypatch, argv, name):
    monkeypatch.chdir(tmp_path)
    code, out, err = _run(capsys, *argv)
    assert code == 2 and out == "" and err.count("\n") == 1 and name in err, err
    assert list(tmp_path.iterdir()) == []  # nothing written


def test_a_mesh_the_planform_cannot_take():
    class Pinched(Rectangle):  # no chord over the outer half of the span
        def chord(self, x, order: int = 0):
            return np.where(np.asarray(x) > 0.5, 0.0, 1.0)

    with pytest.raises(ParameterError, match="uvlm.spanwise_panels"):
        flat_grid(Pinched(1.0, 1.0), 2, 4)


def test_api_refuses_what_it_would_ignore(tmp_path):
    with pytest.raises(ParameterError, match="air.model"):
        dw.lift({"air": {"model": "uvlm"}})
    with pytest.raises(ParameterError, match="air.model"):
        dw.fixed_wing()  # the default air model is flap's and lift's quasi-steady one
    with pytest.raises(ParameterError, match="uvlm.steps_per_cycle"):  # the impact's key
        dw.fixed_wing({"air": {"model": "uvlm"}, "uvlm": {"steps_per_cycle": 10}})
    study = tmp_path / "s.toml"
    study.write_text('[axes]\n"uvlm.core_radius" = {values = [0.0, 0.1]}\n[outputs]\n'
                     'names = ["frequencies"]\n')  # fmt: skip
    from dragonwing.studies.study import load_study

    with pytest.raises(ParameterError, match=r"uvlm\.core_radius"):
        load_study(study)


def test_paper_comparison_says_by_how_much_and_why():
    """compute() on a coarse mesh: both histories on the same steps, Eq. 31 = its two
    terms, and a verdict that carries the numbers; plot() draws."""
    from dragonwing.paper import uvlm_lift

    cfg = dw.as_config({"uvlm": {"chordwise_panels": 2, "spanwise_panels": 4,
                                 "steps_per_cycle": 8}, "time": {"end": 0.0045}})  # fmt: skip
    res = uvlm_lift.compute(cfg)
    np.testing.assert_allclose(
        res.lift_eq31, res.lift_eq31_circulatory + res.lift_eq31_added_mass, rtol=1e-10
    )
    s = res.summary
    assert f"k = {s['reduced_frequency_mode1']:.2g}" in res.verdict
    assert ("above" in res.verdict) == (s["peak_ratio_uvlm_to_eq31"] < 1)
    ax = uvlm_lift.plot(res)
    assert len(ax.lines) == 4
    import matplotlib.pyplot as plt

    plt.close(ax.figure)


def test_mesh_and_wake_length_convergence_trends():
    """Steady AR 4: C_L's change halves (or better) with each halving of the panels, and
    with the wake's length (10, 25, 100, 1000 chords) it converges monotonically."""
    cl = [_cl(steady(flat_grid(Rectangle(4.0, 1.0), n, 4 * n), V_INF, 1.0, 1e3).force[0], 4.0)
          for n in (2, 4, 8)]  # fmt: skip
    assert abs(cl[2] - cl[1]) < 0.6 * abs(cl[1] - cl[0])
    p = _grid(4.0)
    wl = [_cl(steady(p, V_INF, 1.0, length).force[0], 4.0) for length in (10, 25, 100, 1000)]
    d = np.abs(np.diff(wl))
    assert np.all(np.diff(wl) > 0) and d[2] < d[1] < d[0] and d[2] < 1e-4 * wl[-1]
