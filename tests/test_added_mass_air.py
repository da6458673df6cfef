"""The wing in air: ``[air] added_mass`` on every path (docs/air.md).

References, independent of the assembly:
- the closed form of a chord-rigid mode of a uniform rectangle: f_air / f_vac =
  (1 + rho0 pi c^2 / (4 m'))^-1/2 in bending (m' = rho h c) and (1 + 3 pi rho0 c /
  (32 rho h))^-1/2 in torsion (rho0 pi c^4 / 128 against rho h c^3 / 12): exact for a
  chord family of heave and roll only (Legendre ny = 2), within the anticlastic
  coupling for the full basis;
- invariants: the static deflection and the receptance at 0 Hz of a load do not see the
  air; free vibration conserves the energy with the fluid's kinetic energy in M;
- the flapping model with a chord-rigid basis, where the strip operator and the
  quasi-steady model's mid-chord added mass are the same term (counted once).
"""

from __future__ import annotations

import json
import re
import warnings
from pathlib import Path

import numpy as np
import pytest

import dragonwing as dw
from dragonwing.cli import main
from dragonwing.errors import ParameterError
from dragonwing.params import Config, field_docs
from dragonwing.studies.batch import evaluate

RHO0 = 1.29
AIR = {"air": {"added_mass": "strip"}}
LEG = {"discretisation": {"nx": 6, "ny": 4, "basis": "legendre"}}
RIGID_CHORD = {"discretisation": {"nx": 6, "ny": 2, "basis": "legendre"}}


def _cfg(*parts, **air):
    data: dict = {}
    for p in parts:
        for k, v in p.items():
            data.setdefault(k, {}).update(v)
    if air:
        data.setdefault("air", {}).update(air)
    return data


def _closed_forms(plate):
    c, rho_h = plate.width, plate.density * plate.thickness
    bending = (1 + RHO0 * np.pi * c / (4 * rho_h)) ** -0.5
    torsion = (1 + 3 * np.pi * RHO0 * c / (32 * rho_h)) ** -0.5
    return bending, torsion


def test_chord_rigid_modes_match_the_closed_form_exactly():
    m = dw.modes(_cfg(RIGID_CHORD, AIR))
    ratio = m.frequencies / m.vacuum_frequencies
    bending, torsion = _closed_forms(m.config.plate)
    kinds = np.array(m.kinds)
    assert set(kinds) == {"bending", "torsion"}
    np.testing.assert_allclose(ratio[kinds == "bending"], bending, rtol=1e-12)
    np.testing.assert_allclose(ratio[kinds == "torsion"], torsion, rtol=1e-12)


def test_paper_plate_first_modes_near_the_closed_form():
    m = dw.modes(AIR)  # the paper's plate, beam 10 x 10: b / l = 0.3, nearly chord-rigid
    ratio = m.frequencies[:3] / m.vacuum_frequencies[:3]
    bending, torsion = _closed_forms(m.config.plate)
    assert m.kinds[:3] == ("bending", "bending", "torsion")
    assert ratio[0] == pytest.approx(bending, rel=1e-5)  # loose: vs the reference
    assert ratio[2] == pytest.approx(torsion, rel=1e-5)
    assert m.frequencies[0] == pytest.approx(232.30173345953, rel=1e-10)  # tight: pin
    assert m.vacuum_frequencies[0] == pytest.approx(234.0612252104039, rel=1e-12)
    assert m.medium == "strip" and dw.modes().medium == "vacuum"
    df = m.to_dataframe(3)
    np.testing.assert_array_equal(df["vacuum_frequency_hz"], m.vacuum_frequencies[:3])
    assert "vacuum_frequency_hz" not in dw.modes().to_dataframe(3)


def test_density_scaling_and_the_vacuum_limit():
    f_vac = dw.modes(LEG).frequencies[:4]
    f1 = dw.modes(_cfg(LEG, AIR)).frequencies[:4]
    f_thin = dw.modes(_cfg(LEG, AIR, density=1e-9)).frequencies[:4]
    np.testing.assert_allclose(f_thin, f_vac, rtol=1e-10)
    # 1 / f^2 is linear in the added mass, hence in rho0 (for the lowest mode to first
    # order: check the trend and its sign)
    f2 = dw.modes(_cfg(LEG, AIR, density=2 * RHO0)).frequencies[:4]
    assert np.all(f2 < f1) and np.all(f1 < f_vac)
    d1, d2 = f_vac**-2 - f1**-2, f_vac**-2 - f2**-2
    np.testing.assert_allclose(d2 / d1, 2.0, rtol=2e-2)


def test_default_is_the_vacuum_bit_for_bit():
    assert Config().air.added_mass == "none"
    a, b = dw.modes(), dw.modes(air={"added_mass": "none"})
    with pytest.raises(ParameterError, match="air.density = 3.0 .* air.added_mass = 'strip'"):
        dw.modes(air={"added_mass": "none", "density": 3.0})  # the vacuum reads no density
    assert np.array_equal(a.frequencies, b.frequencies)
    assert np.array_equal(a.frequencies, a.vacuum_frequencies)
    assert "added_mass" in field_docs("air")


@pytest.fixture(scope="module")
def in_air():
    cfg = _cfg(LEG, AIR)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", dw.ValidityWarning)
        return cfg, dw.modes(cfg), dw.respond(cfg), dw.respond(LEG)


def test_every_path_gives_the_same_frequencies(in_air, capsys):
    cfg, m, r, _ = in_air
    # CLI
    assert main(["modes", "--nx", "6", "--ny", "4", "--basis", "legendre",
                 "--added-mass", "strip", "--json"]) == 0  # fmt: skip
    out = json.loads(capsys.readouterr().out)
    np.testing.assert_allclose(out["frequencies_hz"], m.frequencies[:6], rtol=1e-13)
    np.testing.assert_allclose(out["vacuum_frequencies_hz"], m.vacuum_frequencies[:6], rtol=1e-13)
    assert out["added_mass"] == "strip" and out["air_density_kg_m3"] == RHO0
    # the response, the FRF and a study's case use the same wing
    assert np.array_equal(r.modes.frequencies_hz, m.frequencies)
    frf = dw.frequency_response(cfg, frequencies=[0.0, 10.0])
    assert np.array_equal(frf.modes.frequencies_hz, m.frequencies)
    res = evaluate([dw.as_config(cfg)], ["frequencies"], 4)
    np.testing.assert_allclose(res["frequencies"][0], m.frequencies[:4], rtol=1e-13)


def test_cli_text_shows_both_columns(capsys):
    assert main(["modes", "--nx", "6", "--ny", "4", "--basis", "legendre",
                 "--added-mass", "strip", "--air-density", "1.2"]) == 0  # fmt: skip
    text = capsys.readouterr().out
    assert "in air [Hz]" in text and "vacuum [Hz]" in text and "rho0 = 1.2 kg/m^3" in text


def test_static_and_zero_frequency_do_not_see_the_air(in_air):
    cfg, *_ = in_air
    assert dw.static(cfg).tip_deflection == pytest.approx(dw.static(LEG).tip_deflection, rel=1e-13)
    h_air = dw.frequency_response(cfg, frequencies=[0.0]).receptance[0]
    h_vac = dw.frequency_response(LEG, frequencies=[0.0]).receptance[0]
    assert h_air == pytest.approx(h_vac, rel=1e-10)


def test_response_in_air_conserves_energy_and_starts_from_the_state(in_air):
    cfg, _, r, r_vac = in_air
    sol = r.solution
    t = np.linspace(1.2 * sol.duration + 1e-4, 2.0 * sol.duration + 2e-4, 7)
    e = sol.energy(t)  # after the pulse: free vibration of plate + fluid
    assert np.ptp(e) < 1e-9 * e.max()
    # the initial velocity v_l x is the same field in air (projected on the structure)
    assert r.tip_velocity[0] == pytest.approx(r_vac.tip_velocity[0], rel=1e-12)
    assert r.max_tip_deflection != r_vac.max_tip_deflection
    lift = dw.lift(cfg)
    assert lift.xi == pytest.approx(dw.lift(r).xi, rel=1e-13)  # one response, two paths


def test_root_motion_carries_the_air_of_the_rigid_motion():
    # a chord-rigid narrow plate in quasi-static heave: the load per span is
    # (rho h c + rho0 pi c^2 / 4) a, so H(0) scales by 1 + rho0 pi c / (4 rho h)
    root = {"distribution": {"kind": "root", "heave_acceleration": 1.0}}
    h_vac = dw.frequency_response(_cfg(RIGID_CHORD, root), frequencies=[0.0]).receptance[0]
    h_air = dw.frequency_response(_cfg(RIGID_CHORD, root, AIR), frequencies=[0.0]).receptance[0]
    p = Config().plate
    assert h_air / h_vac == pytest.approx(
        1 + RHO0 * np.pi * p.width / (4 * p.density * p.thickness), rel=1e-11
    )


def test_flapping_counts_the_fluid_once():
    quiet = {"flapping": {"harmonics": 6}}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", dw.ValidityWarning)
        # a chord family of heave only: the strip operator is the quasi-steady model's
        # mid-chord term (replaced, not added: the results are the same)
        heave = {"discretisation": {"nx": 6, "ny": 1, "basis": "legendre"}}
        a = dw.flap(_cfg(heave, quiet)).summary
        b = dw.flap(_cfg(heave, quiet, AIR)).summary
        for key in ("mean_lift", "peak_lift", "max_tip_deflection", "mean_aerodynamic_power"):
            assert b[key] == pytest.approx(a[key], rel=1e-12, abs=1e-18)
        # with roll in the chord family the strip adds the fluid's pitch inertia, which
        # the mid-chord term lacks: the twist is resisted, the results differ
        c = dw.flap(_cfg(RIGID_CHORD, quiet)).summary
        d = dw.flap(_cfg(RIGID_CHORD, quiet, AIR)).summary
        assert 1e-8 < abs(d["mean_lift"] / c["mean_lift"] - 1) < 1e-3
        # the rigid wing's lift does not depend on the added-mass model
        rigid = _cfg(LEG, quiet, {"flapping": {"rigid": True}})
        ra, rb = dw.flap(rigid).summary, dw.flap(_cfg(rigid, AIR)).summary
        assert rb["mean_lift"] == pytest.approx(ra["mean_lift"], rel=1e-12)
        # vacuum aerodynamics with the strip added mass: a conservative load, the
        # energy balance closes and the mean power to the air vanishes
        s = dw.flap(_cfg(LEG, quiet, AIR, model="none")).summary
        assert s["added_mass"] == "strip" and s["energy_balance_residual"] < 1e-9
        f1 = dw.modes(_cfg(LEG, AIR)).frequencies[0]
        assert s["first_natural_frequency_in_air_hz"] == pytest.approx(f1, rel=1e-6)
        assert abs(s["mean_aerodynamic_power"]) < 1e-12 * s["peak_inertial_power"]


def test_flapping_wet_frequency_agrees_with_modes():
    from dragonwing.flight.air import QuasiSteady
    from dragonwing.flight.run import build_kinematics, free_stream
    from dragonwing.flight.wing import WingQuadrature

    cfg = dw.as_config(_cfg(LEG, AIR))
    vac = dw.modes(LEG).modes
    kin = build_kinematics(cfg, vac.system)
    wing = WingQuadrature(vac, kin.root_offset, kin.pitch_axis_y)
    qs = QuasiSteady(wing, kin, RHO0, free_stream(cfg)[0], 32, strip=True)
    _, ww, _ = qs.wet_modes(np.zeros(vac.angular_frequencies.size))
    f_modes = dw.modes(cfg).frequencies[:3]
    np.testing.assert_allclose(ww[:3] / (2 * np.pi), f_modes, rtol=1e-6)


@pytest.mark.parametrize(
    "argv, name",
    [
        (["modes", "--added-mass", "panel"], "air.added_mass"),
        (["modes", "--added-mass", "strip", "--air-density", "-1"], "air.density"),
        (["flap", "--added-mass", "potential"], "air.added_mass"),
    ],
)
def test_bad_input_one_line_exit_2(argv, name, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and name in err[0]
    assert ("'none', 'strip'" if "added_mass" in name else "from 1e-09") in err[0]


def test_reproduce_refuses_air(tmp_path, capsys):
    cfg = tmp_path / "air.toml"
    cfg.write_text('[air]\nadded_mass = "strip"\n')
    out = tmp_path / "out"
    assert main(["reproduce", "--config", str(cfg), "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "air.added_mass" in err[0]
    assert not out.exists()
    with pytest.raises(ParameterError, match="air.added_mass"):
        Config.from_dict({"air": {"added_mass": "Strip"}})


def test_docs_show_real_output(capsys):
    doc = (Path(__file__).resolve().parents[1] / "docs" / "air.md").read_text()
    block = re.search(r"```\n\$ dragonwing (modes [^\n]*)\n(.*?)```", doc, re.S)
    assert main(block.group(1).split()) == 0
    assert capsys.readouterr().out == block.group(2)
