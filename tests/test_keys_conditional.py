"""Keys read only for some values of another key (issue 15's last hole): every entry of
:data:`dragonwing.params.conditional.CONDITIONS` is refused, with a value other than its
default, where its controlling key makes it unread: on the CLI, in the API's keyword
sections and in a study's base and axes; and a study's base is checked against its
outputs. Each refusal comes before any work (small meshes for the old code's runs)."""

from __future__ import annotations

import json
from dataclasses import fields

import pytest

import dragonwing as dw
from dragonwing.cli.app import COMMANDS, build_parser, main, refuse_unread, resolve
from dragonwing.config import dumps
from dragonwing.errors import ParameterError
from dragonwing.params import SECTIONS, Config
from dragonwing.params.air import ADDED_MASS_CHOICES, AIR_MODEL_CHOICES
from dragonwing.params.conditional import (
    CONDITIONS,
    CONTROLLERS,
    Condition,
    conditions_table,
    unread_conditional,
)
from dragonwing.params.config import (
    FIXED_WING_READS,
    FRF_READS,
    MODAL_READS,
    RESPONSE_READS,
    flap_reads,
    lift_reads,
    static_reads,
)
from dragonwing.params.load import DISTRIBUTION_CHOICES, PULSE_CHOICES
from dragonwing.params.plate import THICKNESS_PROFILES
from dragonwing.params.solver import BASIS_CHOICES
from dragonwing.studies.study import loads_study, output_reads

SMALL = {"discretisation": {"nx": 4, "ny": 4}, "time": {"samples": 201}}

#: A value other than the default of each dependent key (a new entry falls back on
#: :func:`_other`, and fails loudly if that is not a valid value: add it here).
NONDEFAULT = {
    "pulse.frequency": 100.0, "pulse.phase": 0.5, "pulse.rise_time": 1e-3,
    "pulse.fall_time": 1e-3, "load.pressure": 10.0, "distribution.force": 2e-4,
    "load.duration": 2e-3, "load.duration_periods": 0.5, "distribution.point_x": 0.5,
    "distribution.point_y": 0.25, "distribution.heave_acceleration": 1.0,
    "distribution.flap_acceleration": 1.0, "load.gravity": 9.7, "load.include_weight": True,
    "time.end": 0.02, "discretisation.roots": "paper", "plate.tip_thickness": 3e-4,
    "plate.tip_width": 5e-3, "plate.tip_offset": 1e-3, "air.density": 1.2,
    "air.added_mass": "strip", "air.rotational_rate": "local", "air.inflow_speed": 2.0,
    "air.inflow_angle": 5.0, "flapping.stroke_amplitude": 50.0, "flapping.stroke_phase": 10.0,
    "flapping.deviation_amplitude": 5.0, "flapping.deviation_phase": 10.0,
    "flapping.pitch_mean": 80.0, "flapping.pitch_amplitude": 40.0,
    "flapping.pitch_phase": -80.0, "flapping.file_harmonics": 6,
    "flapping.rotating_frame_terms": False, "flapping.tolerance": 1e-9,
    "uvlm.coupling_tolerance": 1e-7, "damping.ratio": 0.02, "damping.ratios": (0.01,) * 16,
    "damping.rayleigh_alpha": 1.0, "damping.rayleigh_beta": 1e-6, "uvlm.steps_per_cycle": 20,
}  # fmt: skip
#: The choices of the controlling keys that take a few values.
CHOICES = {
    "pulse.shape": PULSE_CHOICES, "distribution.kind": DISTRIBUTION_CHOICES,
    "discretisation.basis": BASIS_CHOICES, "air.model": AIR_MODEL_CHOICES,
    "air.added_mass": ADDED_MASS_CHOICES, "plate.thickness_profile": THICKNESS_PROFILES,
}  # fmt: skip


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    """A load series, an outline and a kinematics cycle (read by the old code's runs)."""
    import numpy as np

    d = tmp_path_factory.mktemp("conditional")
    (d / "load.csv").write_text("t,p\n0,0\n0.002,5\n0.004,0\n")
    (d / "outline.csv").write_text("x,y_le,y_te\n0,0,0.009\n0.015,0,0.008\n0.03,0.001,0.006\n")
    s = np.arange(40) / 40
    rows = ["phase,stroke,deviation,pitch"] + [
        f"{p},{20 * np.sin(2 * np.pi * p)},0,{90 + 45 * np.sin(2 * np.pi * p - np.pi / 2)}"
        for p in s
    ]
    (d / "cycle.csv").write_text("\n".join(rows) + "\n")
    return {"pulse.file": str(d / "load.csv"), "plate.outline": str(d / "outline.csv"),
            "flapping.file": str(d / "cycle.csv")}  # fmt: skip


def _default(key: str):
    section, name = key.split(".")
    return getattr(getattr(Config(), section), name)


def _other(key: str, files):
    """A valid value of ``key`` other than its default."""
    if key in NONDEFAULT:
        return NONDEFAULT[key]
    if key in files:
        return files[key]
    d = _default(key)
    if isinstance(d, bool):
        return not d
    if key in CHOICES:
        return next(v for v in CHOICES[key] if v != d)
    if isinstance(d, int):
        return d + 1
    if isinstance(d, float):
        return d * 1.1 if d else 0.1
    if d is None and key == "uvlm.time_step":
        return 1e-4
    raise AssertionError(f"no value other than the default for {key}: add it to NONDEFAULT")


def _controller_value(c: Condition, files, read: bool):
    """A value of the controlling key with which ``c.key`` is read (``read``) or not."""
    d = _default(c.controller)
    candidates = [d, *CHOICES.get(c.controller, ()), *c.values]
    if isinstance(d, bool):
        candidates += [not d]
    if c.controller in files:
        candidates.append(files[c.controller])
    if c.controller in ("load.duration_periods", "time.end_periods"):
        candidates.append(1.0)
    if c.controller == "uvlm.time_step":
        candidates.append(1e-4)
    for v in candidates:
        if c.reads_with(v) == read:
            return v
    raise AssertionError(f"no value of {c.controller} that {'reads' if read else 'skips'} {c.key}")


#: What each value of a controlling key needs beside it to be a valid configuration.
NEEDS = {("pulse.shape", "sine"): {"pulse.frequency": 50.0}}


def _sections(c: Condition, files, read: bool = False) -> dict:
    """{section: {key: value}}: the dependent key off its default, the controlling key at a
    value with which it is (``read``) or is not read."""
    control = _controller_value(c, files, read)
    keys = {c.controller: control, c.key: _other(c.key, files)}
    keys.update(NEEDS.get((c.controller, control), {}))
    if c.controller == "pulse.shape" and control == "file":
        keys["pulse.file"] = files["pulse.file"]
    if c.key.startswith("uvlm.") or c.controller.startswith("uvlm."):
        keys.setdefault("air.model", "uvlm")  # the lattice's keys: with its air model
    out: dict[str, dict] = {}
    for key, value in keys.items():
        if value == _default(key) and not isinstance(value, bool):
            continue  # left out (None is no TOML value)
        section, name = key.split(".")
        out.setdefault(section, {})[name] = value
    return out


def _ids(c: Condition) -> str:
    return f"{c.key}-{c.controller}"


#: The commands and the API functions that may show a dependency, in the order tried (a
#: dependency is shown by the first that reads both keys), with what they read.
PATHS = (
    ("impulse", "respond", lambda cfg: RESPONSE_READS),
    ("lift", "lift", lambda cfg: lift_reads(cfg, uvlm=False)),
    ("modes", "modes", lambda cfg: MODAL_READS),
    ("static", "static", static_reads),
    ("frf", "frequency_response", lambda cfg: FRF_READS),
    ("flap", "flap", flap_reads),
    ("lift", "uvlm_lift", lift_reads),
    ("aero", "fixed_wing", lambda cfg: FIXED_WING_READS),
)


def _path(c: Condition, cfg: Config):
    for command, function, reads in PATHS:
        if c.applies(reads(cfg)):
            return command, function, reads(cfg)
    raise AssertionError(f"no command reads both {c.key} and {c.controller}")


def _small(sections: dict, reads) -> dict:
    """``sections`` with a small mesh and few samples where the command reads them (the
    old code computed the case)."""
    from dragonwing.params import reads_key

    out = {k: dict(v) for k, v in sections.items()}
    for section, values in SMALL.items():
        for key, value in values.items():
            if reads_key(reads, section, key) and key not in out.get(section, {}):
                out.setdefault(section, {})[key] = value
    return out


def _reads_cfg(c: Condition, sections: dict) -> Config:
    """The configuration without the dependent key (which a section may refuse itself)."""
    section, name = c.key.split(".")
    rest = {
        k: {n: v for n, v in t.items() if (k, n) != (section, name)} for k, t in sections.items()
    }
    return Config.from_dict(rest)


def _named(exc, c: Condition) -> None:
    text = str(exc)
    for key in (c.key, c.controller):
        assert key.split(".")[1] in text, (key, text)


# -- the registry ----------------------------------------------------------------------------


def test_the_registry_names_real_keys_and_controllers():
    for c in CONDITIONS:
        for key in (c.key, c.controller, *((c.unless,) if c.unless else ())):
            section, name = key.split(".")
            assert name in {f.name for f in fields(SECTIONS[section])}, key
        assert c.controller in CONTROLLERS and c.why
        if c.controller in CHOICES:
            assert set(c.values) <= set(CHOICES[c.controller]), c
    assert len({(c.key, c.controller) for c in CONDITIONS}) == len(CONDITIONS)


def test_the_docs_table_is_the_registry():
    """docs/cli.md's table is :func:`conditions_table`, so the two cannot drift."""
    from pathlib import Path

    text = (Path(__file__).resolve().parents[1] / "docs" / "cli.md").read_text()
    assert conditions_table() in text


@pytest.mark.parametrize("c", CONDITIONS, ids=_ids)
def test_a_condition_met_is_no_refusal(c, files):
    cfg = Config.from_dict(_sections(c, files, read=True))
    _, _, reads = _path(c, cfg)
    assert c not in [u[0] for u in unread_conditional(cfg, reads)]


# -- CLI, API, study: one refusal per dependency ---------------------------------------------


@pytest.mark.parametrize("c", CONDITIONS, ids=_ids)
def test_cli_refuses_a_key_its_controller_makes_unread(c, files, tmp_path, capsys):
    """``dragonwing CMD --config F``: exit 2, one line naming both keys (before: exit 0, the
    key ignored, unless a section or the solver refused it by another rule)."""
    sections = _sections(c, files)
    command, _, reads = _path(c, _reads_cfg(c, sections))
    path = tmp_path / "c.toml"
    path.write_text(_toml(_small(sections, reads), prefix=""))
    capsys.readouterr()
    code = main([command, "--config", str(path)])
    err = capsys.readouterr().err.strip()
    assert code == 2, (command, err)
    assert err.count("\n") == 0 and err.startswith("dragonwing: error: ")
    _named(err, c)


@pytest.mark.parametrize("c", CONDITIONS, ids=_ids)
def test_api_refuses_a_keyword_key_its_controller_makes_unread(c, files):
    sections = _sections(c, files)
    _, function, reads = _path(c, _reads_cfg(c, sections))
    with pytest.raises(ParameterError) as info:
        getattr(dw, function)(**_small(sections, reads))
    _named(info.value, c)


def _toml(sections: dict, prefix: str = "base.") -> str:
    """TOML tables ``[PREFIXsection]`` of ``sections`` (JSON's scalars and lists are TOML's)."""
    lines = []
    for section, values in sections.items():
        lines.append(f"[{prefix}{section}]")
        lines += [f"{k} = {json.dumps(v)}" for k, v in values.items()]
    return "\n".join(lines) + "\n"


def _output(c: Condition, cfg: Config) -> str | None:
    from dragonwing.studies.batch import OUTPUTS

    names = ("max_tip", "xi", "frequencies", "static_tip", "mean_lift")
    for o in names[-1:] if cfg.air.model == "uvlm" else names:  # a study's lattice: flap's
        if o in OUTPUTS and c.applies(output_reads(o, cfg)):
            return o
    return None


@pytest.mark.parametrize("c", CONDITIONS, ids=_ids)
def test_study_base_refuses_a_key_its_controller_makes_unread(c, files):
    """``dragonwing sweep``: a base key its cases do not read is refused before any case
    (before: the study ran, the key ignored)."""
    sections = _sections(c, files)
    output = _output(c, _reads_cfg(c, sections))
    assert output is not None, c
    text = _toml(sections) + f'[outputs]\nnames = ["{output}"]\n'
    text += '[[axis]]\nkey = "plate.thickness"\nvalues = [4e-4, 5e-4]\n'
    with pytest.raises(ParameterError) as info:
        loads_study(text)
    _named(info.value, c)


#: The dependencies whose key can be an axis (a list-valued key cannot).
SCALAR = [c for c in CONDITIONS if not isinstance(NONDEFAULT.get(c.key), tuple)]


@pytest.mark.parametrize("c", SCALAR, ids=_ids)
def test_study_axis_no_case_reads_is_refused_and_a_controller_axis_makes_it_read(c, files):
    """An axis over the dependent key is refused when the controlling key makes it unread
    in every case, naming the controlling key (before: every case the same)."""
    off = _sections(c, files)
    output = _output(c, _reads_cfg(c, off))
    section, name = c.key.split(".")
    value = off[section].pop(name)
    off = {k: v for k, v in off.items() if v}
    text = _toml(off) + f'[outputs]\nnames = ["{output}"]\n'
    text += f'[[axis]]\nkey = "{c.key}"\nvalues = {json.dumps([value])}\n'
    with pytest.raises(ParameterError) as info:
        loads_study(text)
    assert info.value.name == "axis key" and c.controller in str(info.value)


@pytest.mark.parametrize(
    ("key", "controller", "values", "base"),
    [
        ("pulse.frequency", "pulse.shape", ["rectangular", "sine"], ""),
        ("distribution.force", "distribution.kind", ["paper", "point"], ""),
        ("time.end", "time.end_periods", [0.0, 2.0], ""),
        ("discretisation.roots", "discretisation.basis", ["legendre", "beam"], ""),
    ],
)
def test_an_axis_over_the_controller_makes_the_key_read(key, controller, values, base):
    """Cases whose controlling key reads the key: the study is accepted, the base value
    and an axis over the key alike."""
    c = next(c for c in CONDITIONS if (c.key, c.controller) == (key, controller))
    section, name = key.split(".")
    value = NONDEFAULT[key]
    grid = f'[[axis]]\nkey = "{controller}"\nvalues = {json.dumps(values)}\n'
    out = _output(c, Config()) or "max_tip"
    text = f'[outputs]\nnames = ["{out}"]\n' + grid
    loads_study(f"[base.{section}]\n{name} = {json.dumps(value)}\n" + text)
    loads_study(text + f'[[axis]]\nkey = "{key}"\nvalues = {json.dumps([value])}\n')


# -- the defaults file, the sweep's base, the CLI sweep --------------------------------------


@pytest.fixture(scope="module")
def defaults_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("defaults") / "defaults.toml"
    path.write_text(dumps(Config()))
    return str(path)


@pytest.mark.parametrize("name", [n for n in COMMANDS if n not in ("sweep",)])
def test_the_defaults_file_is_accepted_by_every_command(name, defaults_file):
    argv = [name, "--config", defaults_file]
    if name == "fit":
        argv += ["--frequencies", "x.csv", "--fit", "plate.thickness"]
    if name in ("animate", "explore"):
        argv += ["--out", "x.gif" if name == "animate" else "x.html"]
    args = build_parser().parse_args(argv)
    cfg = resolve(args)
    refuse_unread(COMMANDS[name], cfg, args)  # no refusal


def test_the_defaults_file_is_accepted_as_a_study_base(defaults_file):
    from dragonwing.config import load

    for output in ("frequencies", "static_tip", "max_tip", "xi", "mean_lift"):
        text = f'[outputs]\nnames = ["{output}"]\n[[axis]]\nkey = "plate.thickness"\n'
        loads_study(text + "values = [4e-4]\n", base=load(defaults_file))


@pytest.mark.parametrize(
    ("base", "output", "key"),
    [
        ("[base.load]\npressure = 10.0\n", "frequencies", "load.pressure"),
        ("[base.time]\nsamples = 11\n", "static_tip", "time.samples"),
        ("[base.static]\nmethod = 'chang'\n", "max_tip", "static.method"),
        ("[base.static]\nseries_terms = 80\n", "static_tip", "static.series_terms"),
        ("[base.lift]\nmaxima = 'pointwise'\n", "max_tip", "lift.maxima"),
        ("[base.flapping]\nharmonics = 8\n", "xi", "flapping.harmonics"),
        ("[base.uvlm]\nchordwise_panels = 8\n", "mean_lift", "uvlm.chordwise_panels"),
    ],
)
def test_a_study_base_key_no_output_reads_is_refused_like_a_flag(base, output, key):
    """Item 2: the base is checked against the outputs, with the CLI's message form (before:
    accepted and ignored)."""
    text = base.replace("'", '"') + f'[outputs]\nnames = ["{output}"]\n'
    text += '[[axis]]\nkey = "plate.thickness"\nvalues = [4e-4, 5e-4]\n'
    with pytest.raises(ParameterError) as info:
        loads_study(text)
    assert info.value.name == key
    assert "its default" in str(info.value) and "do not read it" in str(info.value)


def test_a_study_base_key_an_output_reads_is_accepted():
    text = '[base.load]\npressure = 10.0\n[outputs]\nnames = ["frequencies", "max_tip"]\n'
    loads_study(text + '[[axis]]\nkey = "plate.thickness"\nvalues = [4e-4]\n')
    # the Chang terms are read by the cases of a static.method axis that use Chang's series
    text = '[base.static]\nseries_terms = 80\n[outputs]\nnames = ["static_tip"]\n'
    loads_study(text + '[[axis]]\nkey = "static.method"\nvalues = ["ritz", "chang"]\n')


def test_the_cli_sweep_refuses_the_base_before_computing(tmp_path, capsys):
    study = tmp_path / "s.toml"
    study.write_text(
        '[base.pulse]\nfrequency = 100.0\n[outputs]\nnames = ["max_tip"]\n'
        '[[axis]]\nkey = "plate.thickness"\nvalues = [4e-4, 5e-4]\n'
    )
    out = tmp_path / "out.nc"
    assert main(["sweep", str(study), "--out", str(out), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert "pulse.frequency = 100.0" in err and "pulse.shape = 'sine'" in err
    assert not out.exists() and list(tmp_path.iterdir()) == [study]


def test_the_cli_sweep_refuses_its_config_against_the_outputs(tmp_path, capsys):
    """``--config`` is the study's base: checked the same way."""
    cfg = tmp_path / "c.toml"
    cfg.write_text("[air]\ndensity = 1.2\n")
    study = tmp_path / "s.toml"
    study.write_text('[[axis]]\nkey = "plate.thickness"\nvalues = [4e-4, 5e-4]\n')
    code = main(["sweep", str(study), "--config", str(cfg), "--out", str(tmp_path / "o.nc")])
    err = capsys.readouterr().err
    assert code == 2 and "air.density = 1.2" in err and "air.added_mass = 'strip'" in err


def test_a_random_design_over_a_controlling_key_is_checked_on_its_draws():
    """A design variable over ``load.duration_periods`` (never 0 in its draws): the base's
    ``load.duration`` and an axis-like variable over it are read by no case."""
    design = (
        '[outputs]\nnames = ["max_tip"]\n[design]\nkind = "lhs"\nn = 8\n'
        '[design.variables.p]\nkey = "load.duration_periods"\ndistribution = "uniform"\n'
        "low = 0.1\nhigh = 1.0\n"
    )
    with pytest.raises(ParameterError, match="load.duration = 0.002 .*duration_periods = 0.0"):
        loads_study("[base.load]\nduration = 0.002\n" + design)
    variable = '[design.variables.t]\nkey = "load.duration"\ndistribution = "uniform"\n'
    with pytest.raises(ParameterError, match="axis key = 'load.duration'"):
        loads_study(design + variable + "low = 0.001\nhigh = 0.002\n")
    loads_study(design)  # the controlling key alone: read
