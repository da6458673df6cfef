"""Cross-checks of the scikit-fem finite-element plate model (dragonwing.verification.fem).

The numbers quoted in the comments were measured with scikit-fem 12.0.2; the
tolerances keep a margin of at least a few times the measured spread.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

skfem = pytest.importorskip("skfem")

from dragonwing.errors import ParameterError  # noqa: E402
from dragonwing.params import Plate  # noqa: E402
from dragonwing.verification import fem  # noqa: E402
from dragonwing.verification.fem import (  # noqa: E402
    fem_convergence,
    fem_modes,
    fem_static,
)

pytestmark = pytest.mark.fem

#: The paper's plate, spelled out (not taken from the defaults).
PAPER = Plate(
    length=0.030,
    width=0.009,
    thickness=5e-4,
    youngs_modulus=7.8e9,
    poisson_ratio=0.3,
    density=1200.0,
)

#: Euler-Bernoulli cantilever roots beta_n l.
BEAM_ROOTS = (1.8751040687, 4.6940911330, 7.8547574382)

#: Leissa (1969), Table 4.53: square cantilever plate, nu = 0.3, Ritz with beam
#: functions (upper bounds), lambda = omega a^2 sqrt(rho h / D).
LEISSA_SQUARE = np.array([3.4917, 8.5246, 21.429, 27.331, 31.111])

ARGYRIS_LEVELS = (1, 2, 3)
MORLEY_LEVELS = (2, 3, 4)


def _points(plate: Plate) -> np.ndarray:
    l, b = plate.length, plate.width
    return np.array([[l, b / 2], [l, 0.0], [l / 2, b / 2], [0.7 * l, 0.8 * b]])


@pytest.fixture(scope="module")
def argyris():
    freq = fem_convergence(PAPER, "frequencies", "argyris", levels=ARGYRIS_LEVELS)
    static = fem_convergence(
        PAPER, "static", "argyris", levels=ARGYRIS_LEVELS, points=_points(PAPER)
    )
    return freq, static


@pytest.fixture(scope="module")
def morley():
    freq = fem_convergence(PAPER, "frequencies", "morley", levels=MORLEY_LEVELS)
    static = fem_convergence(PAPER, "static", "morley", levels=MORLEY_LEVELS, points=_points(PAPER))
    return freq, static


def _rel(a, b):
    return np.abs(np.asarray(a) / np.asarray(b) - 1.0)


# --------------------------------------------------------------------------
# Convergence on the paper's plate
# --------------------------------------------------------------------------


def test_argyris_frequencies_decrease_monotonically(argyris, record_property):
    freq, _ = argyris
    v = freq.values
    assert v.shape == (3, 6)
    assert np.all(np.diff(freq.n_dofs) > 0)
    # conforming Rayleigh-Ritz on nested meshes: upper bounds, decreasing
    assert np.all(np.diff(v, axis=0) < 0)
    # and the decrements shrink by more than 2 per level
    d = np.abs(np.diff(v, axis=0))
    assert np.all(d[1] < 0.5 * d[0])
    # observed rates (levels 1-3): 2.44 2.10 1.38 1.89 1.37 1.73; they rise
    # with refinement (2.63 ... 2.00 from levels 2-4), pre-asymptotic
    record_property("argyris_frequency_rates", freq.observed_rate.tolist())
    assert np.all((freq.observed_rate > 1.0) & (freq.observed_rate < 4.0))
    assert np.all(freq.extrapolated < v[-1])
    # the finest level is already within 2e-5 of the extrapolation (measured 1.1e-5)
    assert np.all(_rel(v[-1], freq.extrapolated) < 2e-5)
    # first frequency ~ 232.90 Hz
    assert freq.extrapolated[0] == pytest.approx(232.9004, rel=2e-6)


def test_morley_frequencies_increase_monotonically(morley, record_property):
    freq, _ = morley
    v = freq.values
    # nonconforming Morley: lower bounds on these meshes, increasing
    assert np.all(np.diff(v, axis=0) > 0)
    d = np.abs(np.diff(v, axis=0))
    assert np.all(d[1] < 0.5 * d[0])
    # observed rates (levels 2-4): 1.67 1.91 1.84 1.95 1.88 1.95 (nominal 2)
    record_property("morley_frequency_rates", freq.observed_rate.tolist())
    assert np.all((freq.observed_rate > 1.3) & (freq.observed_rate < 2.5))
    assert np.all(freq.extrapolated > v[-1])


def test_elements_bracket_the_frequencies(argyris, morley):
    # Morley (from below) and Argyris (from above) bracket the exact values
    fa, _ = argyris
    fm, _ = morley
    assert np.all(fm.values[-1] < fa.values[-1])
    assert np.all(fm.values[-1] < fa.extrapolated)
    # (the Morley extrapolation is no bound: it overshoots Argyris level 3 by
    # up to 1.5e-5 for modes 1 and 6, because the Morley rates still rise)


def test_static_deflection_converges(argyris, morley, record_property):
    _, sa = argyris
    _, sm = morley
    for res, sign in ((sa, +1), (sm, -1)):
        v = res.values
        assert v.shape == (3, 4)
        assert np.all(v > 0)
        # Argyris (conforming, too stiff) grows; Morley (too flexible) shrinks
        assert np.all(sign * np.diff(v, axis=0) > 0)
        d = np.abs(np.diff(v, axis=0))
        assert np.all(d[1] < 0.5 * d[0])
    # measured rates: Argyris 2.45 2.39 2.40 2.21, Morley 1.66 1.67 1.70 1.74
    record_property("argyris_static_rates", sa.observed_rate.tolist())
    record_property("morley_static_rates", sm.observed_rate.tolist())
    assert np.all((sa.observed_rate > 1.5) & (sa.observed_rate < 4.0))
    assert np.all((sm.observed_rate > 1.3) & (sm.observed_rate < 2.5))
    # tip deflection for q0 = 1 Pa: 8.84473e-7 m
    assert sa.extrapolated[0] == pytest.approx(8.84473e-7, rel=5e-6)
    # the tip corner (l, 0) deflects slightly less than mid-chord (anticlastic
    # curvature): measured 0.05 %
    assert sa.extrapolated[1] < sa.extrapolated[0]
    assert _rel(sa.extrapolated[1], sa.extrapolated[0]) < 1e-2


def test_argyris_and_morley_extrapolations_agree(argyris, morley):
    """Independent elements, independent error signs: the extrapolations meet.

    Measured |Argyris(1-3) / Morley(2-4) - 1|: frequencies <= 2.3e-5, static
    <= 2.8e-5. The finer pair Argyris(2-4) / Morley(3-5) agrees to 3.3e-6 and
    1.0e-5, so the gap is the Morley extrapolation error, which is ~1e-5
    (Morley(2-4) vs Morley(3-5)). Tolerance 1e-4; in addition the gap must be
    far below the Morley Richardson correction itself (1.4e-4 to 1e-3).
    """
    fa, sa = argyris
    fm, sm = morley
    for a, m in ((fa, fm), (sa, sm)):
        gap = _rel(a.extrapolated, m.extrapolated)
        assert np.all(gap < 1e-4)
        correction = _rel(m.values[-1], m.extrapolated)
        assert np.all(gap < 0.25 * correction)


# --------------------------------------------------------------------------
# Shift / scale invariance (round-off of the element construction)
# --------------------------------------------------------------------------


@pytest.mark.parametrize(("element", "level"), [("argyris", 2), ("morley", 3)])
@pytest.mark.parametrize(
    ("shift", "scale"),
    [((3.0, -2.0), 1.0), ((0.0, 0.0), 0.03), ((0.0, 0.0), 40.0), ((3.0, -2.0), 0.03)],
)
def test_shift_and_scale_do_not_change_answers(element, level, shift, scale):
    """Measured max relative change: 2e-8 (frequencies and deflections).

    That is the floor set by assembly round-off amplified by the condition of
    the fourth-order problem (~eps * h^-4); scikit-fem's stock Argyris, with
    global monomials, moves lambda_1 by 30 % for the shift (3, -2) at level 3.
    """
    pts = _points(PAPER)
    m0 = fem_modes(PAPER, 6, element, level)
    s0 = fem_static(PAPER, 1.0, pts, element, level)
    m1 = fem_modes(PAPER, 6, element, level, shift=shift, scale=scale)
    s1 = fem_static(PAPER, 1.0, pts, element, level, shift=shift, scale=scale)
    assert m1.n_dofs == m0.n_dofs
    assert np.all(_rel(m1.lambdas, m0.lambdas) < 1e-6)
    assert np.all(_rel(s1.deflection, s0.deflection) < 1e-6)
    assert _rel(s1.tip_deflection, s0.tip_deflection) < 1e-6


# --------------------------------------------------------------------------
# Closed-form limits
# --------------------------------------------------------------------------


def test_narrow_plate_tends_to_euler_bernoulli_beam():
    """A narrow plate is a beam with E h^3 / 12 (not D), approached linearly in b/l.

    Measured (Argyris, 1 refinement): relative excess of lambda_1 over
    1.8751^2 sqrt(1 - nu^2) = 1.30 %, 0.72 %, 0.37 % and deficit of the tip
    deflection below 11 q0 l^4 / (120 E h^3 / 12) = 2.33 %, 1.26 %, 0.65 % for
    b/l = 0.2, 0.1, 0.05 (the clamp's restraint of anticlastic bending).
    """
    nu = PAPER.poisson_ratio
    lam_beam = BEAM_ROOTS[0] ** 2 * math.sqrt(1.0 - nu**2)
    l = PAPER.length
    ratios = (0.2, 0.1, 0.05)
    lam_err, tip_err = [], []
    for ratio in ratios:
        plate = replace(PAPER, width=ratio * l)
        lam = fem_modes(plate, 1, "argyris", 1).lambdas[0]
        tip = fem_static(plate, 1.0, None, "argyris", 1).tip_deflection
        ei = plate.youngs_modulus * plate.thickness**3 / 12.0
        tip_beam = 11.0 * l**4 / (120.0 * ei)
        lam_err.append(lam / lam_beam - 1.0)
        tip_err.append(1.0 - tip / tip_beam)
    lam_err, tip_err = np.array(lam_err), np.array(tip_err)
    # the plate is stiffer than the beam, and the gap closes monotonically ...
    assert np.all(lam_err > 0) and np.all(tip_err > 0)
    assert np.all(np.diff(lam_err) < 0) and np.all(np.diff(tip_err) < 0)
    # ... roughly in proportion to b/l
    assert np.all((lam_err / ratios > 0.05) & (lam_err / ratios < 0.09))
    assert np.all((tip_err / ratios > 0.10) & (tip_err / ratios < 0.15))
    assert lam_err[-1] < 5e-3 and tip_err[-1] < 1e-2


@pytest.mark.parametrize("ratio", [0.3, 2.0])
def test_poisson_zero_static_is_the_beam_solution(ratio):
    """With nu = 0 the beam deflection w(x) is an exact plate solution for any b.

    It is a quintic, so Argyris reproduces it to round-off (measured 3e-12).
    """
    plate = replace(PAPER, poisson_ratio=0.0, width=ratio * PAPER.length)
    l, b = plate.length, plate.width
    pts = np.array([[l, b / 2], [l, 0.0], [0.3 * l, b], [0.55 * l, 0.2 * b]])
    res = fem_static(plate, 2.5, pts, "argyris", 0)
    x = pts[:, 0]
    w = 2.5 / plate.flexural_rigidity * (x**5 / (120 * l) - l * x**3 / 12 + l**2 * x**2 / 6)
    assert np.all(_rel(res.deflection, w) < 1e-9)
    assert res.tip_deflection == pytest.approx(11 * 2.5 * l**4 / (120 * plate.flexural_rigidity))


def test_poisson_zero_spectrum_contains_beam_modes():
    """With nu = 0 the beam bending modes are exact plate modes (measured 1e-10)."""
    plate = replace(PAPER, poisson_ratio=0.0)
    lam = fem_modes(plate, 6, "argyris", 1).lambdas
    for root in BEAM_ROOTS:
        assert np.min(_rel(lam, root**2)) < 1e-7


def test_leissa_square_cantilever_upper_bounds():
    """Leissa's beam-function Ritz values are upper bounds; FEM sits 0.2-0.7 % below.

    Measured (Argyris, 2 refinements of a 10 x 10 grid): 3.47101, 8.50630,
    21.2841, 27.1987, 30.9546, i.e. 0.59, 0.21, 0.68, 0.48, 0.50 % below
    Table 4.53. Morley (3 refinements) lies below Argyris: the exact values
    are bracketed to <= 0.1 %.
    """
    square = replace(PAPER, width=PAPER.length)
    conv = fem_convergence(square, "frequencies", "argyris", levels=(0, 1, 2), n_modes=5)
    scale = square.frequency_scale / (2 * math.pi)
    lam = conv.values / scale
    assert np.all(np.diff(lam, axis=0) < 0)
    lam_fem = conv.extrapolated / scale
    deficit = 1.0 - lam_fem / LEISSA_SQUARE
    assert np.all((deficit > 1e-3) & (deficit < 1e-2))
    assert np.all(lam[-1] < LEISSA_SQUARE)
    lam_morley = fem_modes(square, 5, "morley", 3).lambdas
    assert np.all(lam_morley < lam_fem)
    assert np.all(_rel(lam_morley, lam_fem) < 1.5e-3)


# --------------------------------------------------------------------------
# API details
# --------------------------------------------------------------------------


def test_result_fields_and_scalings():
    m = fem_modes(PAPER, 4, "argyris", 1)
    assert (m.element, m.refinements) == ("argyris", 1)
    assert m.frequencies_hz.shape == m.lambdas.shape == (4,)
    assert np.all(np.diff(m.lambdas) > 0)
    np.testing.assert_allclose(
        m.frequencies_hz, m.lambdas * PAPER.frequency_scale / (2 * math.pi), rtol=1e-14
    )
    l, b = PAPER.length, PAPER.width
    s1 = fem_static(PAPER, 1.0, [[l, b / 2], [l / 2, 0.0]], "morley", 2)
    s2 = fem_static(PAPER, -3.0, [[l, b / 2], [l / 2, 0.0]], "morley", 2)
    assert s1.points.shape == (2, 2) and s1.deflection.shape == (2,)
    assert s1.tip_deflection == pytest.approx(s1.deflection[0], rel=1e-10)
    np.testing.assert_allclose(s2.deflection, -3.0 * s1.deflection, rtol=1e-10)
    single = fem_static(PAPER, 1.0, [0.0, b], "morley", 2)
    assert single.deflection.shape == (1,)
    assert abs(single.deflection[0]) < 1e-12 * abs(s1.tip_deflection)  # clamped edge
    default = fem_static(PAPER, 1.0, None, "morley", 2)
    assert default.points.shape == (4, 2)
    assert default.deflection[0] == pytest.approx(default.tip_deflection, rel=1e-10)


def test_base_grid():
    assert fem.base_grid(0.3) == (10, 3)
    assert fem.base_grid(1.0) == (10, 10)
    assert fem.base_grid(0.05) == (20, 1)
    assert fem.base_grid(2.0) == (5, 10)


# --------------------------------------------------------------------------
# Bad input
# --------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"plate": "wing"}, "plate"),
        ({"element": "hermite"}, "element"),
        ({"element": 3}, "element"),
        ({"refinements": -1}, "refinements"),
        ({"refinements": 1.5}, "refinements"),
        ({"refinements": True}, "refinements"),
        ({"refinements": 8}, "refinements"),
        ({"n_modes": 0}, "n_modes"),
        ({"n_modes": 51}, "n_modes"),
        ({"shift": (1.0,)}, "shift"),
        ({"shift": 3.0}, "shift"),
        ({"shift": (math.nan, 0.0)}, "shift"),
        ({"shift": ("a", 0.0)}, "shift"),
        ({"scale": 0.0}, "scale"),
        ({"scale": -1.0}, "scale"),
        ({"scale": math.inf}, "scale"),
    ],
)
def test_fem_modes_rejects_bad_input(kwargs, name):
    args = {"plate": PAPER, "n_modes": 3, "element": "morley", "refinements": 0}
    args.update(kwargs)
    with pytest.raises(ParameterError) as info:
        fem_modes(**args)
    assert info.value.name == name


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"pressure": math.nan}, "pressure"),
        ({"pressure": "1"}, "pressure"),
        ({"points": [[0.031, 0.0]]}, "points"),
        ({"points": [[0.01, -0.001]]}, "points"),
        ({"points": [0.01, 0.002, 0.003]}, "points"),
        ({"points": [[0.01, math.nan]]}, "points"),
        ({"points": np.zeros((0, 2))}, "points"),
        ({"points": [["x", 0.0]]}, "points"),
        ({"element": "argyris", "refinements": 9}, "refinements"),
    ],
)
def test_fem_static_rejects_bad_input(kwargs, name):
    args = {"plate": PAPER, "pressure": 1.0, "points": None, "element": "morley", "refinements": 0}
    args.update(kwargs)
    with pytest.raises(ParameterError) as info:
        fem_static(**args)
    assert info.value.name == name


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"quantity": "energy"}, "quantity"),
        ({"levels": (1, 2)}, "levels"),
        ({"levels": (1, 3, 5)}, "levels"),
        ({"levels": (3, 2, 1)}, "levels"),
        ({"levels": 3}, "levels"),
        ({"levels": (0, 1, 2.0)}, "levels"),
        ({"levels": (6, 7, 8)}, "levels"),
        ({"n_modes": -2}, "n_modes"),
        ({"quantity": "static", "pressure": math.inf}, "pressure"),
        ({"quantity": "static", "points": [[1.0, 1.0]]}, "points"),
        ({"plate": None}, "plate"),
    ],
)
def test_fem_convergence_rejects_bad_input(kwargs, name):
    args = {"plate": PAPER, "quantity": "frequencies", "element": "morley", "levels": (0, 1, 2)}
    args.update(kwargs)
    with pytest.raises(ParameterError) as info:
        fem_convergence(**args)
    assert info.value.name == name
