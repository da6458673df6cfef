"""Parameter validation, TOML configuration and the command line."""

from __future__ import annotations

import json
import math
import subprocess
import sys
from dataclasses import replace

import pytest

from dragonwing import Air, Config, Discretisation, InitialConditions, Load, Plate, TimeWindow
from dragonwing.cli import main
from dragonwing.config import dumps, load, loads, write_atomic
from dragonwing.errors import ParameterError

BAD_PARAMS = [
    (Plate, "length", 0.0, "plate.length"),
    (Plate, "length", -0.03, "plate.length"),
    (Plate, "width", math.inf, "plate.width"),
    (Plate, "thickness", math.nan, "plate.thickness"),
    (Plate, "youngs_modulus", 0.0, "plate.youngs_modulus"),
    (Plate, "density", -1.0, "plate.density"),
    (Plate, "poisson_ratio", 0.5, "plate.poisson_ratio"),
    (Plate, "poisson_ratio", -1.0, "plate.poisson_ratio"),
    (Plate, "length", "0.03", "plate.length"),
    (Plate, "length", True, "plate.length"),
    (Load, "pressure", math.nan, "load.pressure"),
    (Load, "duration", -1e-3, "load.duration"),
    (Load, "include_weight", "yes", "load.include_weight"),
    (InitialConditions, "velocity_gradient", math.inf, "initial.velocity_gradient"),
    (Air, "inflow_speed", 0.0, "air.inflow_speed"),
    (Air, "averaging_time", -1.0, "air.averaging_time"),
    (Discretisation, "nx", 0, "discretisation.nx"),
    (Discretisation, "ny", 61, "discretisation.ny"),
    (Discretisation, "nx", 2.5, "discretisation.nx"),
    (Discretisation, "basis", "fourier", "discretisation.basis"),
    (Discretisation, "form", "strong", "discretisation.form"),
    (Discretisation, "roots", "approx", "discretisation.roots"),
    (Discretisation, "projection", "lsq", "discretisation.projection"),
    (TimeWindow, "end", 0.0, "time.end"),
    (TimeWindow, "samples", 1, "time.samples"),
]


@pytest.mark.parametrize("cls,key,value,name", BAD_PARAMS)
def test_bad_parameters_rejected_by_api(cls, key, value, name):
    with pytest.raises(ParameterError) as info:
        cls(**{key: value})
    assert info.value.name == name
    assert name in str(info.value) and "must be" in str(info.value)


def test_replace_revalidates():
    with pytest.raises(ParameterError, match="plate.thickness"):
        replace(Plate(), thickness=-1.0)


def test_choice_message_lists_valid_options():
    with pytest.raises(ParameterError, match="'beam', 'legendre'"):
        Discretisation(basis="x")


def test_defaults_are_the_papers_values():
    p = Plate()
    assert (p.length, p.width, p.thickness) == (0.030, 0.009, 5e-4)
    assert (p.youngs_modulus, p.poisson_ratio, p.density) == (7.8e9, 0.3, 1200.0)
    assert Air().density == 1.29
    assert InitialConditions().displacement_amplitude == 0.0


def test_toml_round_trip():
    cfg = Config(plate=Plate(thickness=4e-4), discretisation=Discretisation(nx=7, form="galerkin"))
    assert loads(dumps(cfg)) == cfg


def test_toml_partial_and_integer_for_float():
    cfg = loads("[plate]\nyoungs_modulus = 7000000000\n")
    assert cfg.plate.youngs_modulus == 7e9 and isinstance(cfg.plate.youngs_modulus, float)
    assert cfg.load == Load()


@pytest.mark.parametrize(
    "text,name",
    [
        ("[plates]\nlength = 1.0\n", "config section"),
        ("[plate]\nlenght = 1.0\n", "plate key"),
        ("[plate]\nlength = -1.0\n", "plate.length"),
        ("[plate]\nlength = nan\n", "plate.length"),
        ("[discretisation]\nbasis = 'x'\n", "discretisation.basis"),
        ("plate = 3\n", "plate"),
        ("[plate\n", "config"),
    ],
)
def test_bad_toml_rejected(text, name):
    with pytest.raises(ParameterError) as info:
        loads(text)
    assert info.value.name == name


def test_write_atomic_leaves_no_partial_file(tmp_path):
    target = tmp_path / "a" / "out.txt"
    write_atomic(target, "hello")
    assert target.read_text() == "hello"
    with pytest.raises(TypeError):
        write_atomic(target, 3)  # type: ignore[arg-type]
    assert target.read_text() == "hello"
    assert [p.name for p in target.parent.iterdir()] == ["out.txt"]


def run(capsys, *argv):
    code = main(list(argv))
    out = capsys.readouterr()
    return code, out.out, out.err


def test_cli_modes_json(capsys):
    code, out, _ = run(capsys, "modes", "--json", "--nx", "6", "--ny", "6")
    data = json.loads(out)
    assert code == 0
    assert len(data["frequencies_hz"]) == 6 and len(data["lambda"]) == 6
    assert data["mode_kind"][0] == "bending"


def test_cli_static_and_impulse_json(capsys):
    code, out, _ = run(capsys, "static", "--json", "--p0", "1")
    assert code == 0 and json.loads(out)["tip_deflection_m"] == pytest.approx(8.757326e-7, rel=1e-6)
    assert "span_integral_m2" in json.loads(out)
    code, out, _ = run(capsys, "impulse", "--json", "--samples", "501")
    data = json.loads(out)
    for key in ("max_tip_deflection_m", "static_tip_deflection_m", "time_of_max_s", "period_s"):
        assert key in data
    assert data["max_tip_deflection_m"] > data["static_tip_deflection_m"]


def test_cli_table_output(capsys):
    code, out, _ = run(capsys, "modes")
    assert code == 0 and "frequency [Hz]" in out and "torsion" in out


def test_cli_config_round_trip(tmp_path, capsys):
    code, out, _ = run(capsys, "config", "--nx", "7", "--p0", "2.5")
    assert code == 0
    path = tmp_path / "c.toml"
    path.write_text(out)
    cfg = load(path)
    assert cfg.discretisation.nx == 7 and cfg.load.pressure == 2.5
    code, out2, _ = run(capsys, "config", "--config", str(path))
    assert out2 == out


@pytest.mark.parametrize(
    "argv,needle",
    [
        (["modes", "--nx", "0"], "discretisation.nx"),
        (["modes", "--nx", "1000"], "discretisation.nx"),
        (["modes", "--basis", "fourier"], "discretisation.basis"),
        (["modes", "--form", "x"], "discretisation.form"),
        (["modes", "--roots", "x"], "discretisation.roots"),
        (["static", "--p0", "nan"], "load.pressure"),
        (["impulse", "--t0", "-1"], "load.duration"),
        (["impulse", "--t-end", "0"], "time.end"),
        (["impulse", "--vl", "inf"], "initial.velocity_gradient"),
        (["modes", "--p0", "abc"], "--p0"),
        (["modes", "--config", "/nonexistent/file.toml"], "--config"),
        (["modes", "--bogus"], "--bogus"),
        (["frobnicate"], "frobnicate"),
    ],
)
def test_cli_bad_input_one_line_exit_2(capsys, argv, needle):
    code, out, err = run(capsys, *argv)
    assert code == 2
    assert out == ""
    assert needle in err and err.count("\n") == 1 and "Traceback" not in err


def test_cli_bad_config_file_contents(tmp_path, capsys):
    path = tmp_path / "bad.toml"
    path.write_text("[plate]\nthickness = -1\n")
    code, _out, err = run(capsys, "modes", "--config", str(path))
    assert code == 2 and "plate.thickness" in err and err.count("\n") == 1


def test_cli_subprocess_exit_code():
    """The installed entry point: non-zero exit, one line on stderr, no traceback."""
    res = subprocess.run(
        [sys.executable, "-m", "dragonwing.cli", "modes", "--ny", "-3"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert res.returncode == 2
    assert res.stderr.strip().count("\n") == 0 and "discretisation.ny" in res.stderr


@pytest.mark.parametrize(
    "argv,needle",
    [
        (["modes", "--count", "0"], "--count"),
        (["modes", "--count", "-1"], "--count"),
        (["modes", "--nx", "60", "--ny", "60"], "discretisation.nx * ny"),
        (["lift", "--u0", "1e-320"], "air.inflow_speed"),
        (["lift", "--u0", "nan"], "air.inflow_speed"),
        (["lift", "--dt", "1e-320"], "air.averaging_time"),
        (["lift", "--p0", "-5"], "load.pressure"),
        (["lift", "--p0", "0"], "load.pressure"),
        (["lift", "--samples", "2"], "time.samples"),
        (["impulse", "--t-end", "1e12", "--samples", "3"], "time.end"),
        (["impulse", "--t-end", "100", "--samples", "3"], "time.samples"),
        (["lift", "--t-end", "1e-4"], "time.end"),
        (["lift", "--t0", "1e308"], "load.duration"),
        (["lift", "--maxima", "peak"], "lift.maxima"),
        (["lift", "--chord", "edge"], "lift.chord"),
        (["lift", "--static-baseline", "fem"], "lift.static_method"),
        (["lift", "--terms", "0"], "static.series_terms"),
        (["convergence", "--nx", "4"], "--nx"),
        (["reproduce", "--p0", "3"], "--p0"),
        (["reproduce", "--vl", "0.1"], "--vl"),
        (["reproduce", "--maxima", "peak"], "lift.maxima"),
        (["static", "--method", "chang", "--terms", "401"], "static.series_terms"),
        (["impulse", "--weight", "maybe"], "--weight"),
    ],
)
def test_cli_more_bad_input(capsys, argv, needle):
    code, out, err = run(capsys, *argv)
    assert code == 2 and out == ""
    assert needle in err and err.count("\n") == 1 and "Traceback" not in err


def test_cli_unwritable_outputs(tmp_path, capsys):
    code, _, err = run(capsys, "convergence", "--plot", str(tmp_path))
    assert code == 2 and str(tmp_path) in err and err.count("\n") == 1
    blocker = tmp_path / "file"
    blocker.write_text("x")
    code, _, err = run(capsys, "reproduce", "--out", str(blocker))
    assert code == 2 and "--out" in err and err.count("\n") == 1
    assert blocker.read_text() == "x"


def test_cli_config_file_errors(tmp_path, capsys):
    binary = tmp_path / "bin.toml"
    binary.write_bytes(b"\xff\xfe\x00[plate]")
    code, _, err = run(capsys, "modes", "--config", str(binary))
    assert code == 2 and "UTF-8" in err and err.count("\n") == 1
    unknown = tmp_path / "unknown.toml"
    unknown.write_text("[plate]\nlenght = 0.03\n")
    code, _, err = run(capsys, "lift", "--config", str(unknown))
    assert code == 2 and "plate key" in err
    code, _, err = run(capsys, "modes", "--config", str(tmp_path))
    assert code == 2 and "--config" in err
    empty = tmp_path / "empty.toml"
    empty.write_text("")
    assert run(capsys, "modes", "--config", str(empty), "--count", "1")[0] == 0


def test_plate_magnitudes_that_overflow_are_refused():
    with pytest.raises(ParameterError, match="plate"):
        Plate(youngs_modulus=1e308, thickness=10.0)
