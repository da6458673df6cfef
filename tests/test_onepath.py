"""One path from keys to a wing (issue 15): the CLI, the API and a study build the same wing.

Every path turns its keys into a :class:`~dragonwing.Config` by one rule (a plate's preset
and its overrides resolved by :class:`~dragonwing.Plate` itself, the given keys tracked
exactly), builds the wing by :func:`dragonwing.api.wing` and issues the validity warnings
of :func:`dragonwing.api.validity_warnings`. Each test here failed on the code before.
"""

from __future__ import annotations

import json
import math
import warnings
from dataclasses import replace

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import dragonwing as dw
from dragonwing import api as dwapi
from dragonwing.cli import main
from dragonwing.cli.app import build_parser, resolve
from dragonwing.config import dumps, loads
from dragonwing.errors import ParameterError
from dragonwing.params import PRESETS, Config, Plate
from dragonwing.studies.batch import evaluate
from dragonwing.studies.study import loads_study

SYM = "sympetrum_frequens"
# dwapi.modes, dwapi.static, dwapi.lift: ``dw.modes`` etc. become the old module paths
# (dragonwing.modes = dragonwing.plate.modes) once a test has imported those
SMALL = {"nx": 6, "ny": 4}


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def cli_json(capsys, *argv):
    code, out, err = run(capsys, *argv, "--json")
    assert code == 0, err
    return json.loads(out)


def quiet(func, *args, **kwargs):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", dw.ValidityWarning)
        return func(*args, **kwargs)


def study_config(base: str, key: str, value) -> Config:
    """The one case of a study with ``[base]`` text and a one-value axis over ``key``."""
    text = f'{base}\n[outputs]\nmodes = 1\n[[axis]]\nkey = "{key}"\nvalues = [{value!r}]\n'
    text = text.replace("'", '"')
    (cfg,) = loads_study(text).configs(0, 1)
    return cfg


# -- 1. a preset takes effect however the plate section is made ------------------------------


def test_plate_preset_object_takes_effect_in_the_api():
    m = quiet(dwapi.modes, dw.Plate(preset=SYM))
    assert m.frequencies[0] == pytest.approx(466.455, abs=1e-3)  # not the paper's 234.06 Hz
    assert m.config.plate.preset == SYM and m.config.plate.length == 0.0335
    assert m.config.plate == Plate.from_preset(SYM)


def test_unknown_preset_is_refused_listing_the_choices():
    with pytest.raises(ParameterError, match="plate.preset = 'bogus'.*'sympetrum_frequens'"):
        dw.Plate(preset="bogus")
    with pytest.raises(ParameterError, match="plate.preset"):
        replace(dw.Plate(), preset="bogus")


def test_preset_is_the_same_plate_on_every_path(capsys, tmp_path):
    ref = Plate.from_preset(SYM)
    toml = tmp_path / "wing.toml"
    toml.write_text(f'[plate]\npreset = "{SYM}"\n')
    assert dw.as_config(dw.Plate(preset=SYM)).plate == ref
    assert dw.as_config({"plate": {"preset": SYM}}).plate == ref
    assert dw.as_config(str(toml)).plate == ref
    assert replace(dw.Plate(), preset=SYM) == ref
    assert resolve(build_parser().parse_args(["modes", "--preset", SYM])).plate == ref
    assert study_config(f'[base.plate]\npreset = "{SYM}"', "air.added_mass", "none").plate == ref
    f1 = cli_json(capsys, "modes", "--preset", SYM)["frequencies_hz"][0]
    assert f1 == quiet(dwapi.modes, dw.Plate(preset=SYM)).frequencies[0]


def test_a_given_value_equal_to_the_default_still_overrides_the_preset():
    p = dw.Plate(preset=SYM, length=0.030)  # 0.030 is the paper's default span
    assert p.length == 0.030 and p.given == {"length": 0.030}
    assert replace(p, thickness=1e-4).length == 0.030  # a given key stays given
    assert replace(p, preset="paper").length == 0.030
    assert replace(Plate.from_preset(SYM), preset="paper") == Plate(preset="paper")  # follows


def test_a_preset_plate_round_trips_through_toml():
    cfg = dw.as_config({"plate": {"preset": SYM, "thickness": 5e-5}})
    back = loads(dumps(cfg))
    assert back == cfg and back.plate.given == {"thickness": 5e-5}
    assert replace(back.plate, width=0.01) == replace(cfg.plate, width=0.01)


# -- 2. one rule for overrides of a preset ---------------------------------------------------


def test_a_thickness_override_of_a_preset_is_one_wing_on_every_path(capsys):
    """The tip thickness scales with a given root thickness (docs/wings.md), in every path."""
    api = quiet(dwapi.modes, dw.Plate(preset=SYM, thickness=5e-5))
    assert api.config.plate.tip_thickness == pytest.approx(3.103098720453505e-05, rel=1e-15)
    cli = cli_json(capsys, "modes", "--preset", SYM, "--thickness", "5e-5")
    study = study_config(f'[base.plate]\npreset = "{SYM}"', "plate.thickness", 5e-5)
    swept = evaluate([study], ["frequencies"], 1)["frequencies"][0, 0]
    replaced = quiet(dwapi.modes, replace(Plate.from_preset(SYM), thickness=5e-5))
    f1 = api.frequencies[0]
    assert f1 == pytest.approx(174.050, abs=1e-3)  # not 159.48 Hz (the tip kept)
    assert cli["frequencies_hz"][0] == f1 == replaced.frequencies[0]
    assert swept == pytest.approx(f1, rel=1e-12)
    assert study.plate == api.config.plate


def test_a_given_tip_is_kept():
    p = dw.Plate(preset=SYM, thickness=5e-5, tip_thickness=PRESETS[SYM]["plate"]["tip_thickness"])
    assert p.tip_thickness == PRESETS[SYM]["plate"]["tip_thickness"]


# -- 3. unit mistakes -------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("keys", "needle"),
    [
        ({"length": 30.0, "width": 9.0}, "plate.length = 30.0 .* in mm\\? 30 mm = 0.03 m"),
        ({"length": 30.0}, "plate.length = 30.0"),
        ({"youngs_modulus": 7.8}, "plate.youngs_modulus = 7.8 .* in GPa\\?"),
        ({"thickness": 0.5}, "plate.thickness = 0.5 .* in mm\\?"),
        ({"density": 1.2}, "plate.density = 1.2 .* in g/cm\\^3\\?"),
    ],
)
def test_unit_mistakes_are_refused_naming_the_key(keys, needle):
    with pytest.raises(ParameterError, match=needle):
        dw.Plate(**keys)
    with pytest.raises(ParameterError, match=needle):
        dw.as_config({"plate": keys})
    assert dw.Plate(**keys, allow_implausible=True).length == keys.get("length", 0.03)


def test_unit_mistakes_are_refused_on_the_cli_and_in_a_study(capsys):
    code, out, err = run(capsys, "modes", "--length", "30")
    assert code == 2 and out == "" and err.count("\n") == 1
    assert "plate.length = 30.0" in err and "discretisation" not in err
    code, _, err = run(capsys, "modes", "--youngs-modulus", "7.8")
    assert code == 2 and "plate.youngs_modulus" in err and "GPa" in err
    with pytest.raises(ParameterError, match="plate.length"):
        study_config("", "plate.length", 30.0)
    ok = cli_json(capsys, "modes", "--length", "2", "--width", "0.5", "--allow-implausible", "1")
    assert ok["frequencies_hz"][0] > 0


# -- 4. a point force on the clamped root ----------------------------------------------------


@pytest.mark.parametrize("command", ["lift", "static", "impulse", "frf"])
def test_a_force_at_the_root_is_refused_by_every_command(capsys, command):
    code, out, err = run(capsys, command, "--distribution", "point", "--point-x", "0")
    assert code == 2 and out == "" and "distribution.point_x = 0.0" in err


@pytest.mark.parametrize("func", [dwapi.lift, dwapi.static, dw.respond, dw.frequency_response])
def test_a_force_at_the_root_is_refused_by_the_api(func):
    with pytest.raises(ParameterError, match="distribution.point_x"):
        func({"distribution": {"kind": "point", "point_x": 0.0}})


# -- 5. API messages name the API's arguments -------------------------------------------------


def test_api_messages_do_not_name_cli_flags(tmp_path):
    with pytest.raises(ParameterError) as exc:
        dwapi.modes(str(tmp_path / "missing.toml"))
    assert "--config" not in str(exc.value) and "configuration file" in str(exc.value)
    with pytest.raises(ParameterError, match="distribution.kind = 'root'") as exc:
        dw.frequency_response(per="flap")
    assert "one of 'paper'" not in str(exc.value)


# -- 6. the presets' linear range -------------------------------------------------------------


def test_presets_state_their_linear_load(capsys):
    data = cli_json(capsys, "presets")["presets"]
    for name in PRESETS:
        p_lin = data[name]["linear_pressure_pa"]
        s = quiet(dwapi.static, {"plate": {"preset": name}, "load": {"pressure": p_lin}})
        assert s.max_deflection == pytest.approx(0.5 * s.config.plate.thickness, rel=1e-9)
    assert data[SYM]["linear_pressure_pa"] < 5.0 < data["paper"]["linear_pressure_pa"]
    assert "linear p0" in run(capsys, "presets")[1]


# -- 8. the same validity warnings for the same configuration --------------------------------


def test_impulse_and_lift_give_the_same_warnings(capsys):
    argv = ("--preset", SYM, "--nx", "6", "--ny", "4")
    impulse = cli_json(capsys, "impulse", *argv)["warnings"]
    lift = cli_json(capsys, "lift", *argv)["warnings"]
    assert impulse and impulse == lift
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", dw.ValidityWarning)
        r = dw.respond({"plate": {"preset": SYM}, "discretisation": SMALL})
        assert list(r.warnings) == impulse == list(dwapi.lift(r).warnings)
        alone = dwapi.lift({"plate": {"preset": SYM}, "discretisation": SMALL})
        assert list(alone.warnings) == lift
        sol = r.solution
        assert list(dw.response_warnings(r.config, sol, r.times)) == impulse


def test_frf_gives_the_configuration_warnings(capsys):
    thick = ("--thickness", "0.005", "--nx", "4", "--ny", "3", "--points", "11")
    data = cli_json(capsys, "frf", *thick)
    assert any("not a thin" in w for w in data["warnings"])
    with pytest.warns(dw.ValidityWarning, match="not a thin"):
        dw.wing({"plate": {"thickness": 0.005}, "discretisation": SMALL})


# -- the wing model stage ---------------------------------------------------------------------


def test_wing_model_is_the_stage_of_every_result():
    w = quiet(dw.wing, dw.Plate(preset=SYM), dw.Discretisation(**SMALL))
    assert w.modes is quiet(dwapi.modes, w).modes  # built once (cached), passed down
    assert quiet(dw.respond, w).modes is w.modes
    assert quiet(dw.frequency_response, w, frequencies=[0.0, 10.0]).modes is w.modes
    assert np.array_equal(w.mass_matrix, w.system.M) and w.frequencies[0] > 0
    assert "sympetrum_frequens" in repr(w)


# -- 7. every path gives the same wing for the same keys (property) --------------------------


plate_keys = st.fixed_dictionaries(
    {},
    optional={
        "length": st.floats(0.01, 0.08),
        "width": st.floats(0.003, 0.02),
        "thickness": st.floats(5e-5, 8e-4),
        "youngs_modulus": st.floats(1e9, 2e10),
        "density": st.floats(50.0, 2000.0),
        "poisson_ratio": st.sampled_from([0.25, 0.3, 0.35]),
        "tip_width": st.floats(0.003, 0.015),
        "thickness_profile": st.sampled_from(["uniform", "linear", "exponential"]),
    },
)


def _flag(key: str, value) -> list[str]:
    return ["--" + key.replace("_", "-"), value if isinstance(value, str) else repr(value)]


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    preset=st.sampled_from([None, *PRESETS]),
    keys=plate_keys,
    axis=st.sampled_from(["thickness", "width", "youngs_modulus", "length"]),
    nx=st.integers(2, 5),
    ny=st.integers(1, 4),
    basis=st.sampled_from(["beam", "legendre"]),
)
def test_every_path_builds_the_same_wing(preset, keys, axis, nx, ny, basis):
    keys = dict(keys)
    if keys.get("thickness_profile") in ("linear", "exponential") and (
        preset is None or preset == "paper"
    ):
        keys["tip_thickness"] = 0.5 * keys.get("thickness", 5e-4)
    plate = {**({"preset": preset} if preset else {}), **keys}
    disc = {"nx": nx, "ny": ny, "basis": basis}
    try:
        api = dw.as_config(dw.Plate(**plate), dw.Discretisation(**disc))
    except ParameterError as exc:  # invalid keys are refused on every path alike
        with pytest.raises(ParameterError) as other:
            dw.as_config({"plate": plate})
        assert other.value.name == exc.name
        return
    argv = ["modes"] + [a for k, v in {**plate, **disc}.items() for a in _flag(k, v)]
    cli = resolve(build_parser().parse_args(argv))
    mapping = dw.as_config({"plate": plate, "discretisation": disc})
    # a study: the preset and every key but one in [base], that one on an axis
    value = plate.get(axis, getattr(api.plate, axis))
    base_keys = {k: v for k, v in plate.items() if k != axis}
    base = "[base.plate]\n" + "".join(f"{k} = {json.dumps(v)}\n" for k, v in base_keys.items())
    base += "[base.discretisation]\n" + "".join(f"{k} = {json.dumps(v)}\n" for k, v in disc.items())
    if axis in plate:
        study = study_config(base, f"plate.{axis}", value)
    else:  # the key is not given: vary another, unrelated one
        study = study_config(base, "air.added_mass", "none")  # read by frequencies, at its default
    ref = quiet(dw.wing, api)
    for cfg in (cli, mapping, study):
        assert cfg.plate == api.plate and cfg.discretisation == api.discretisation
        assert cfg.plate.given == api.plate.given
        w = quiet(dw.wing, cfg)
        assert np.array_equal(w.mass_matrix, ref.mass_matrix)
        assert np.array_equal(w.stiffness_matrix, ref.stiffness_matrix)
        np.testing.assert_allclose(w.frequencies, ref.frequencies, rtol=1e-12, atol=0)
    assert math.isfinite(ref.frequencies[0])


def test_the_batch_path_is_an_implementation_of_the_api():
    """A study's fast path on a preset base (t0 inside the window, where the pulse's end is
    one more sample) gives the API's numbers, and the CLI's."""
    from dragonwing.studies.batch import _fast_group

    cfgs = [
        dw.as_config(
            {
                "plate": {"preset": "paper", "thickness": h},
                "load": {"duration": 0.0041},
                "discretisation": SMALL,
            }
        )
        for h in (3e-4, 4e-4, 5e-4)
    ]
    outputs = ["frequencies", "static_tip", "max_tip", "xi", "lift_peak"]
    assert all(_fast_group(c, outputs) is not None for c in cfgs)
    fast = evaluate(cfgs, outputs, 3)
    for i, c in enumerate(cfgs):
        r = quiet(dw.respond, c)
        lift = quiet(dwapi.lift, r)
        np.testing.assert_allclose(fast["frequencies"][i], r.modes.frequencies_hz[:3], rtol=1e-12)
        assert fast["static_tip"][i] == pytest.approx(r.static_tip_deflection, rel=1e-12)
        assert fast["max_tip"][i] == pytest.approx(r.max_tip_deflection, rel=1e-11)
        assert fast["xi"][i] == pytest.approx(lift.xi, rel=1e-11)
        assert fast["lift_peak"][i] == pytest.approx(lift.lift_peak, rel=1e-11)
