"""``[uvlm] trailing``: the latest shed vortex's placement as a key, on every path.

tests/test_uvlm_trailing.py checks the placement in :func:`~dragonwing.aero.uvlm.simulate`
(the formula, Galilean invariance, time-step convergence). Here: the key takes effect on
the fixed wing, the impact and the flapping lattice (CLI, API); the flapping march's own
implementation of the relative placement equals simulate's on the same rigid motion (two
codes, one placement); a bad value is one line.
"""

from __future__ import annotations

import json

import numpy as np
import pytest

import dragonwing as dw
from dragonwing.aero.uvlm.geometry import flat_grid
from dragonwing.aero.uvlm.solver import simulate
from dragonwing.cli.app import main
from dragonwing.config import dumps
from dragonwing.flight.run import build_kinematics, free_stream
from dragonwing.flight.uvlm import march
from dragonwing.flight.wing import WingQuadrature
from dragonwing.model import build_modes
from dragonwing.params import Config
from dragonwing.plate.planform import make_planform

#: A small rigid forward flight: 6 x 4 terms, 2 x 5 panels, 24 steps per cycle, 1 cycle.
SMALL = {
    "discretisation": {"nx": 6, "ny": 4},
    "uvlm": {"chordwise_panels": 2, "spanwise_panels": 5, "steps_per_cycle": 24, "cycles": 1},
    "flapping": {"forward_flight": True, "rigid": True},
    "air": {"inflow_speed": 3.0, "model": "uvlm"},
}


def _json(argv, capsys) -> dict:
    assert main([*argv, "--json"]) == 0
    return json.loads(capsys.readouterr().out)


def test_the_fixed_wing_reads_it_on_the_cli_and_the_api(capsys):
    """`aero --trailing relative` moves the steady-started lift (the stream is not along
    the chord at 5 deg: the last rings tilt), and dw.fixed_wing gives the same number."""
    args = ["aero", "--chordwise-panels", "2", "--spanwise-panels", "6"]
    chord = _json(args, capsys)["lift_coefficient"]
    rel = _json([*args, "--trailing", "relative"], capsys)["lift_coefficient"]
    assert rel != chord and abs(rel / chord - 1) < 0.01
    uvlm = {"chordwise_panels": 2, "spanwise_panels": 6, "trailing": "relative"}
    api = dw.fixed_wing(air={"model": "uvlm"}, uvlm=uvlm)
    assert api.summary["lift_coefficient"] == pytest.approx(rel, rel=1e-12)


def test_the_flapping_lattice_reads_it_on_the_cli_and_the_api(capsys, tmp_path):
    cfg = tmp_path / "c.toml"
    cfg.write_text(dumps(Config.from_dict(SMALL)))
    chord = _json(["flap", "--config", str(cfg)], capsys)["mean_lift"]
    rel = _json(["flap", "--config", str(cfg), "--trailing", "relative"], capsys)["mean_lift"]
    assert rel != chord
    api = dw.flap({**SMALL, "uvlm": {**SMALL["uvlm"], "trailing": "relative"}})
    assert api.summary["mean_lift"] == pytest.approx(rel, rel=1e-12)


def test_the_flapping_march_places_it_as_simulate_does():
    """The rigid flapping march with ``trailing="relative"`` equals simulate driven with the
    same surface and velocities (the kinematics' frames, omega x r) and the same
    placement, step by step, to round-off: two implementations of (V - v_TE) dt / 4."""
    c = Config.from_dict(SMALL)
    modes = build_modes(c.plate, c.discretisation)
    kin = build_kinematics(c, modes.system)
    wing = WingQuadrature(modes, kin.root_offset, kin.pitch_axis_y, kin.pitch_axis_angle)
    u = np.asarray(free_stream(c)[0], float)
    grid = flat_grid(make_planform(c.plate), 2, 5)
    dt, n = 1.0 / (kin.frequency * 24), 24
    r = march(wing, kin, grid, u, 1.2, dt, n, elastic=False, wake_rows=10**4,
              trailing="relative")  # fmt: skip
    t = r.times
    g = np.asarray(grid, float)
    rho0 = kin.local(g[..., 0].ravel(), g[..., 1].ravel())
    frames = kin.frame(t)
    rate, _ = kin.angular_velocity(t)
    pts = np.einsum("nij,qj->nqi", frames, rho0).reshape(n, *g.shape[:2], 3)
    vel = np.einsum("nij,nqj->nqi", frames, np.cross(rate[:, None, :], rho0[None]))
    vel = vel.reshape(n, *g.shape[:2], 3)
    ref = simulate(pts, vel, t, u, 1.2, wake_rows=10**4, wake="prescribed",
                   initial_gamma="first", kutta_joukowski=False, trailing="relative")  # fmt: skip
    scale = np.abs(ref.force).max()
    np.testing.assert_allclose(r.force, ref.force, rtol=0, atol=1e-9 * scale)
    chord = march(wing, kin, grid, u, 1.2, dt, n, elastic=False, wake_rows=10**4)
    assert np.abs(chord.force - ref.force).max() > 1e-4 * scale  # the key matters here


def test_the_impact_reads_it(capsys):
    args = ["lift", "--air-model", "uvlm", "--chordwise-panels", "2", "--spanwise-panels", "6"]
    chord = _json(args, capsys)["peak_ratio_uvlm_to_eq31"]
    rel = _json([*args, "--trailing", "relative"], capsys)["peak_ratio_uvlm_to_eq31"]
    assert rel != chord and abs(rel / chord - 1) < 1e-6  # the bending edge moves slowly


def test_a_bad_placement_is_one_line(capsys):
    assert main(["aero", "--trailing", "downstream"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "uvlm.trailing" in err[0] and "'relative'" in err[0]
