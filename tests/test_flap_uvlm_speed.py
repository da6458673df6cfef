"""Issue 17, speed: the switch that skips the rigid wing beside the elastic one
(``flapping.rigid_reference``) on every path, and the flapping march's kernel chosen by
the size of its run (``biot_savart.run_kernel``, ``flight.lattice.run_pairs``). Small
meshes throughout (6 x 4 terms, 2 x 5 panels, 24 steps per cycle)."""

from __future__ import annotations

import csv
import importlib.util
import json
import warnings

import numpy as np
import pytest

import dragonwing as dw
from dragonwing.aero.uvlm import biot_savart as bs
from dragonwing.errors import ParameterError
from dragonwing.flight import lattice as flight_lattice
from dragonwing.flight import uvlm as flight_uvlm
from dragonwing.params import Config

HAS_NUMBA = importlib.util.find_spec("numba") is not None

#: The small forward-flight case of tests/test_flap_uvlm.py.
SMALL = {
    "discretisation": {"nx": 6, "ny": 4},
    "uvlm": {"chordwise_panels": 2, "spanwise_panels": 5, "steps_per_cycle": 24, "cycles": 2},
    "flapping": {"forward_flight": True, "harmonics": 8},
    "air": {"inflow_speed": 3.0, "model": "uvlm"},
    "damping": {"ratio": 0.02},
}
ALONE = {"flapping": {"forward_flight": True, "harmonics": 8, "rigid_reference": False}}
RIGID_KEYS = ("mean_lift_rigid", "mean_thrust_rigid", "cycle_mean_lift_rigid")


def _flap(*sections):
    with pytest.warns(dw.ValidityWarning):  # 1.1 mm of tip deflection on a 0.5 mm plate
        return dw.flap(*sections)


@pytest.fixture(scope="module")
def pair():
    """The small uvlm flap with and without the rigid wing beside it."""
    return _flap(SMALL), _flap(SMALL, ALONE)


def _same_elastic(with_rigid, alone, rigid_keys=RIGID_KEYS):
    """The elastic wing's numbers equal to the bit; the rigid ones None."""
    for name in ("times", "lift", "thrust", "tip_deflection", "tip_twist", "aerodynamic_power",
                 "inertial_power", "drive_power"):  # fmt: skip
        assert np.array_equal(getattr(with_rigid, name), getattr(alone, name)), name
    assert np.array_equal(with_rigid.state.eta, alone.state.eta)
    assert alone.lift_rigid is None and alone.thrust_rigid is None
    for key, value in with_rigid.summary.items():
        if key in rigid_keys:
            assert value is not None and alone.summary[key] is None, key
        elif key != "kinematics":
            assert alone.summary[key] == value, key


def test_uvlm_elastic_numbers_are_bit_identical_without_the_rigid_run(pair):
    with_rigid, alone = pair
    assert with_rigid.lift_rigid is not None and np.all(np.isfinite(with_rigid.lift_rigid))
    _same_elastic(with_rigid, alone)
    ds = alone.to_xarray()
    assert "lift_rigid" not in ds and "thrust_rigid" not in ds and "lift" in ds
    assert "lift_rigid" in with_rigid.to_xarray()


def test_quasi_steady_flap_skips_its_rigid_wing_too():
    """The quasi-steady flap evaluates the rigid wing in the same air beside the elastic
    one: the key skips it there too, the elastic numbers unchanged."""
    qs = {**SMALL, "air": {"inflow_speed": 3.0, "model": "quasi-steady"}}
    with_rigid, alone = _flap(qs), _flap(qs, ALONE)
    _same_elastic(with_rigid, alone, RIGID_KEYS[:2])
    assert "cycle_mean_lift_rigid" not in alone.summary


def test_cli_flag_and_sweep_honour_the_key(pair, tmp_path, capsys, monkeypatch):
    """``flap --rigid-reference false``: the JSON's rigid numbers null, the table says so,
    the plot drawn without them; a sweep on a base with the key runs one march a case,
    with the API's numbers."""
    from dragonwing.cli.app import main
    from dragonwing.config import dumps
    from dragonwing.studies.batch import FLAP_OUTPUTS

    with_rigid, alone = pair
    cfg = tmp_path / "c.toml"
    cfg.write_text(dumps(Config.from_dict(SMALL)))
    args = ["flap", "--config", str(cfg), "--rigid-reference", "false", "--cycles", "1"]
    assert main([*args, "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert all(data[k] is None for k in RIGID_KEYS)
    assert data["mean_lift"] == alone.summary["cycle_mean_lift"][0]
    assert data["mean_lift"] == with_rigid.summary["cycle_mean_lift"][0]
    assert main([*args, "--plot", str(tmp_path / "f.png")]) == 0
    text = capsys.readouterr().out
    assert "not run (rigid_reference = false)" in text and (tmp_path / "f.png").stat().st_size
    # the sweep: the key in the study's base, one march (the elastic wing) a case
    base = tmp_path / "b.toml"
    base.write_text(dumps(Config.from_dict(ALONE, Config.from_dict(SMALL))))
    study = tmp_path / "s.toml"
    study.write_text(
        f'[base]\nfile = "{base.name}"\n[[axis]]\nkey = "uvlm.cycles"\nvalues = [2]\n'
        "[outputs]\nnames = [" + ", ".join(f'"{o}"' for o in FLAP_OUTPUTS) + "]\n"
    )
    calls = []
    march = flight_uvlm.march
    monkeypatch.setattr(flight_uvlm, "march", lambda *a, **k: calls.append(k) or march(*a, **k))
    out = tmp_path / "o.csv"
    assert main(["sweep", str(study), "--csv", str(out)]) == 0, capsys.readouterr().err
    assert len(calls) == 1 and calls[0].get("elastic", True)
    (row,) = list(csv.DictReader(out.open()))
    for name in FLAP_OUTPUTS:
        assert float(row[name]) == alone.summary[name], name


@pytest.mark.parametrize(
    "sections",
    [
        {"flapping": {"rigid": True, "rigid_reference": False}},  # the run is the rigid wing
        {"air": {"model": "none"}, "flapping": {"rigid_reference": False}},  # no air
    ],
)
def test_the_key_is_refused_where_no_rigid_wing_is_run(sections, capsys):
    from dragonwing.cli.app import main

    with pytest.raises(ParameterError, match=r"flapping\.rigid_reference"):
        dw.flap(discretisation={"nx": 4, "ny": 3}, **sections)  # keyword: checked
    flags = ["--rigid", "true"] if sections["flapping"].get("rigid") else ["--air-model", "none"]
    assert main(["flap", "--nx", "4", "--ny", "3", *flags, "--rigid-reference", "false"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "rigid_reference" in err[0]


def test_the_key_is_documented_and_checked():
    from dragonwing.params import Flapping
    from dragonwing.params.config import field_docs

    assert "rigid" in field_docs("flapping")["rigid_reference"]
    assert Flapping().rigid_reference is True
    with pytest.raises(ParameterError, match="rigid_reference"):
        Flapping(rigid_reference="maybe")


def test_run_pairs_counts_the_march_calls(monkeypatch):
    """The estimate against the pairs the march's calls really take (one pass a step on
    the rigid wing: within 5 %; the elastic wing's passes add to it)."""
    counted = []
    use = bs._use_numba
    monkeypatch.setattr(bs, "_use_numba", lambda pairs: counted.append(pairs) or use(pairs))
    free = {**SMALL, "uvlm": {**SMALL["uvlm"], "wake": "free"}}
    cfg = Config.from_dict(free)
    for elastic in (False, True):
        counted.clear()
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", dw.ValidityWarning)
            dw.flap(free, {"flapping": {"rigid": not elastic}})
        est = flight_lattice.run_pairs(2, 5, 48, cfg.uvlm.wake_rows, "free", elastic)
        ratio = sum(counted) / est
        assert (0.95 <= ratio <= 1.05) if not elastic else 1.0 <= ratio <= 3.0, ratio


def test_run_kernel_rule_and_default_cases(monkeypatch):
    """A run of NUMBA_RUN_PAIRS or more takes numba for every call (when numba loads),
    a smaller one the rule by call size; a forced kernel is kept; the default hovering
    and forward-flight marches are large runs, the tests' small ones are not."""
    before = bs._state["choice"]
    try:
        bs.set_kernel("auto")
        with bs.run_kernel(bs.NUMBA_RUN_PAIRS - 1) as k:
            assert k == "auto" and bs.get_kernel(10) == "numpy"
        if HAS_NUMBA:
            with bs.run_kernel(bs.NUMBA_RUN_PAIRS) as k:
                assert k == "numba" and bs.get_kernel(10) == "numba" and bs._use_numba(10)
        assert bs.get_kernel(10) == "numpy" and not bs._use_numba(10)  # restored
        bs.set_kernel("numpy")
        with bs.run_kernel(1e12) as k:
            assert k == "numpy" and not bs._use_numba(10**9)
    finally:
        bs.set_kernel(before)
    cfg = Config()
    rows, n = cfg.uvlm.wake_rows, cfg.uvlm.steps_per_cycle * cfg.uvlm.cycles
    nc, ns = cfg.uvlm.chordwise_panels, cfg.uvlm.spanwise_panels
    for wake in ("free", "prescribed"):  # hovering, forward flight
        for elastic in (False, True):
            assert flight_lattice.run_pairs(nc, ns, n, rows, wake, elastic) >= bs.NUMBA_RUN_PAIRS
    assert flight_lattice.run_pairs(2, 5, 48, rows, "free", True) < bs.NUMBA_RUN_PAIRS / 4


def test_numba_run_equals_numpy_run_of_a_flap_march():
    """The march under numba for every call (a large run) against numpy: 1e-12."""
    if not HAS_NUMBA:
        pytest.skip("numba is not installed")
    before = bs._state["choice"]
    one = {"uvlm": {**SMALL["uvlm"], "cycles": 1}}
    try:
        out = {}
        for name in ("numpy", "numba"):
            bs.set_kernel(name)
            out[name] = _flap(SMALL, ALONE, one)
    finally:
        bs.set_kernel(before)
    a, b = out["numpy"], out["numba"]
    for name in ("lift", "thrust", "tip_deflection"):
        x, y = getattr(a, name), getattr(b, name)
        assert np.max(np.abs(x - y)) <= 1e-12 * np.max(np.abs(x)), name


def test_animate_flap_without_the_rigid_wing_draws_no_rigid_curve(tmp_path, capsys, monkeypatch):
    """`animate --flap --rigid-reference false`: the GIF is written whole (3 frames) from
    frames whose ``lift_rigid`` is None (no rigid curve in the lift panel); the default's
    frames carry it."""
    from PIL import Image

    from dragonwing.cli.app import main
    from dragonwing.viz import flapping as viz_flapping

    seen = []
    real = viz_flapping.flap_frames

    def spy(*args, **kwargs):
        frames = real(*args, **kwargs)
        seen.append(frames.lift_rigid is None)
        return frames

    monkeypatch.setattr(viz_flapping, "flap_frames", spy)
    base = ["animate", "--flap", "--nx", "4", "--ny", "3", "--frames", "3", "--harmonics", "4",
            "--stroke-amplitude", "30", "--json"]  # fmt: skip
    for name, flag in (("alone", ["--rigid-reference", "false"]), ("beside", [])):
        out = tmp_path / f"{name}.gif"
        assert main([*base, "--out", str(out), *flag]) == 0, capsys.readouterr().err
        capsys.readouterr()
        with Image.open(out) as im:
            assert im.n_frames == 3
    assert seen == [True, False]
