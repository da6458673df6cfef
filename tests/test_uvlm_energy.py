"""The coupled wing and lattice conserve energy (issue 17, "Coupled invariants";
docs/uvlm.md, "Energy of the coupled wing"): the physics, apart from Newmark's algebra.

``UvlmMarch.energy["residual"]`` (flight/uvlm.py; tests/test_flap_uvlm.py) is the
average-acceleration rule's own per-step identity, exact for any force: it cannot tell a
wrong modal air load from a right one. Here the work of the air is taken from what the
lattice computed, the panel forces F_p (``panel_force``) times the velocities of the
elastic deflection at the panels' centres, W e_z Phi(x_p) eta', integrated by the
trapezoid rule; the wing's energy from the plate's own matrices in basis coordinates
(q = V eta: q'^T M q' / 2 + q^T K q / 2), and the structural dissipation as the integral
of 2 zeta omega eta'^2. With no rigid motion (no d'Alembert or rotating-frame load) the
balance

    E(t_end) - E(0) + D = W_air

holds for the exact solution; the discrete residual is the trapezoid rule's error against
the time integrator's, O(dt^2): it falls by about 4 per halving of the step. A modal load
that is not the panels' force (a wrong map, point or sign) leaves an O(1) residual.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from dragonwing.aero.uvlm.geometry import flat_grid
from dragonwing.flight.kinematics import FourierAngle, Kinematics
from dragonwing.flight.uvlm import march
from dragonwing.flight.wing import WingQuadrature
from dragonwing.model import build_modes
from dragonwing.params import Config
from dragonwing.plate.planform import make_planform

ZETA = 0.02  # modal damping ratio of every mode
U = 20.0  # free stream [m/s]: U dt / dc from 1.6 (12 steps a period) to 0.4 (48)
STEPS = (12, 24, 48)  # steps per first period; one period is marched


def _centres(grid: np.ndarray) -> np.ndarray:
    """Panel centres (nc * ns, 2): the mean of each panel's four corners."""
    g = grid[..., :2]
    return (0.25 * (g[:-1, :-1] + g[1:, :-1] + g[:-1, 1:] + g[1:, 1:])).reshape(-1, 2)


@pytest.fixture(scope="module")
def balances() -> dict[int, dict[str, float]]:
    """The energy terms [J] of one first period of free vibration in the stream, per
    steps a period: 6 x 4 terms, 2 x 5 panels, the wing held still at zero incidence in
    a stream along its chord (the frame of tests/test_flap_uvlm.py's heaving plate), started
    from eta_1 = 1 / omega_1 (energy 1/2), the flow started with it."""
    cfg = Config.from_dict({"discretisation": {"nx": 6, "ny": 4}})
    modes = build_modes(cfg.plate, cfg.discretisation)
    w = modes.angular_frequencies
    rest = FourierAngle.sine(0.0, 0.0, 0.0)
    kin = Kinematics(50.0, rest, FourierAngle.sine(0.0, 0.0, 0.0, 2),
                     FourierAngle.sine(math.pi / 2, 0.0, 0.0), math.pi / 2)  # fmt: skip
    wing = WingQuadrature(modes, kin.root_offset, kin.pitch_axis_y, kin.pitch_axis_angle)
    grid = flat_grid(make_planform(cfg.plate), 2, 5)
    cen = _centres(grid)
    system = modes.system
    phi_c = system.basis.values(cen[:, 0], cen[:, 1]) @ modes.vectors  # (panels, N)
    eta0 = np.zeros(w.size)
    eta0[0] = 1.0 / w[0]
    period = 2 * math.pi / w[0]
    out = {}
    for n in STEPS:
        r = march(wing, kin, grid, [-U, 0.0, 0.0], 1.2, period / n, n + 1,
                  damping_ratio=ZETA, rotating_frame_terms=False,
                  initial=(eta0, np.zeros(w.size)), wake_rows=10**4)  # fmt: skip
        t = r.times
        assert not np.any(r.inertial)  # no rigid motion: the air is the only load
        normal = kin.frame(t)[:, :, 2]  # the plate's normal in body axes (nt, 3)
        f_n = np.einsum("npk,nk->np", r.panel_force.reshape(t.size, -1, 3), normal)
        p_air = np.einsum("np,pm,mn->n", f_n, phi_c, r.eta_dot)  # [W]
        q, qd = modes.vectors @ r.eta, modes.vectors @ r.eta_dot
        e = 0.5 * (np.einsum("in,ij,jn->n", qd, system.M, qd)
                   + np.einsum("in,ij,jn->n", q, system.K, q))  # fmt: skip
        diss = np.trapezoid((2 * ZETA * w[:, None] * r.eta_dot**2).sum(axis=0), t)
        out[n] = {"energy_change": float(e[-1] - e[0]), "dissipation": float(diss),
                  "air_work": float(np.trapezoid(p_air, t)), "initial": float(e[0]),
                  "newmark_residual": float(r.energy["residual"])}  # fmt: skip
    return out


def _residual(b: dict[str, float]) -> float:
    return abs(b["energy_change"] + b["dissipation"] - b["air_work"]) / abs(b["air_work"])


def test_the_terms_have_their_signs(balances):
    """The air damps the vibrating wing (it takes work), the structure dissipates, the
    wing loses energy; the air's share is not small (a third of the loss or more)."""
    for b in balances.values():
        np.testing.assert_allclose(b["initial"], 0.5, rtol=1e-10)  # eta_1 omega_1 = 1
        assert b["air_work"] < 0 < b["dissipation"] and b["energy_change"] < 0
        assert abs(b["air_work"]) > 0.3 * abs(b["energy_change"])


def test_work_of_the_panel_forces_balances_the_wing_energy_at_second_order(balances):
    """E(t_end) - E(0) + D = W_air from the lattice's panel forces: the residual falls by
    3.2 .. 5 per halving of the step (measured 3.9 and 4.1: 12 %, 3.1 %, 0.8 % of the air's
    work at 12, 24, 48 steps a period), while Newmark's own identity holds to round-off at
    every step size (it would for any force: with the modal air load 5 % too large, or
    taken 3 mm outboard of the panels' centres, it still does, and this residual stalls at
    4 % and 21 %)."""
    res = [_residual(balances[n]) for n in STEPS]
    for coarse, fine in itertools.pairwise(res):
        assert 3.2 < coarse / fine < 5.0, res
    assert res[-1] < 0.01, res
    assert all(balances[n]["newmark_residual"] < 1e-12 for n in STEPS)
