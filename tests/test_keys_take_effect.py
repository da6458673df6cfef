"""A key that is accepted takes effect (docs/cli.md, "Keys a command reads").

Every subcommand declares the keys it reads (``Command.reads``); for every subcommand and
every key it does not read, a value other than the default given in ``--config`` is refused
with one line naming the key and the command (exit 2), a flag it does not read is refused
whatever its value, and the complete file of ``dragonwing config`` is accepted by all.
"""

from __future__ import annotations

import argparse
import functools
import re
from dataclasses import fields

import pytest

from dragonwing.cli.app import COMMANDS, build_parser, flag_keys, main, refuse_unread
from dragonwing.config import dumps
from dragonwing.errors import ParameterError
from dragonwing.params import SECTIONS, Config, reads_key

DEFAULT = Config()

#: The arguments a subcommand needs to parse (its required ones).
REQUIRED = {"animate": ["--out", "never-written.gif"], "sweep": ["never-read.toml"]}


def _candidates(section: str, key: str, default):
    """Values to try for ``section.key``, other than ``default``."""
    if isinstance(default, bool):
        return [not default]
    if isinstance(default, int):
        return [default + 1, default * 2, max(default - 1, 0), 1, 2]
    if isinstance(default, float):
        return [default * 1.25, default * 0.8, default + 0.1, 0.5, 0.01] if default else [0.01]
    if isinstance(default, tuple):
        return [(0.01, 0.02)]
    found = []
    if isinstance(default, str) or default is None:  # the choices the check names
        try:
            Config.from_dict({section: {key: "@not-a-choice@"}})
        except ParameterError as exc:
            found = [c for c in re.findall(r"'([^']+)'", exc.allowed) if c != default]
    return found + ([0.006, 1e-3, 1e-5, 3e9] if default is None else [])


@pytest.fixture(scope="module")
def values(tmp_path_factory) -> dict[tuple[str, str], dict]:
    """(section, key) -> a valid table of its section in which the key is not at its
    default (with the companion keys it needs), for every key of every section."""
    from dragonwing.flight.presets import KINEMATICS_PRESETS

    folder = tmp_path_factory.mktemp("keys")
    outline = folder / "outline.csv"
    outline.write_text("x,y_le,y_te\n0,0,0.009\n0.015,0,0.008\n0.03,0.001,0.007\n")
    load = folder / "load.csv"
    load.write_text("t,p\n0,0\n0.001,4\n0.002,1\n0.004,0\n")
    cycle = folder / "cycle.csv"
    cycle.write_text("phase,stroke,deviation,pitch\n0,30,0,90\n0.5,-30,0,90\n")
    taper = {"thickness_profile": "linear", "tip_thickness": 2.5e-4}
    special = {
        ("plate", "outline"): {"outline": str(outline)},
        ("plate", "thickness_profile"): taper,
        ("plate", "tip_thickness"): taper,
        ("pulse", "rise_time"): {"shape": "triangle", "rise_time": 1e-3},
        ("pulse", "fall_time"): {"shape": "trapezoid", "rise_time": 1e-3, "fall_time": 1e-3},
        ("pulse", "file"): {"shape": "file", "file": str(load)},
        ("flapping", "file"): {"file": str(cycle)},
        ("flapping", "preset"): {"preset": next(iter(KINEMATICS_PRESETS))},
    }
    out = {}
    for section, cls in SECTIONS.items():
        for f in fields(cls):
            default = getattr(getattr(DEFAULT, section), f.name)
            tables = [special[section, f.name]] if (section, f.name) in special else [
                {f.name: v} for v in _candidates(section, f.name, default)
            ]  # fmt: skip
            for table in tables:
                try:
                    cfg = Config.from_dict({section: table})
                except ParameterError:
                    continue
                if getattr(getattr(cfg, section), f.name) != default:
                    out[section, f.name] = table
                    break
    return out


def _toml(value) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return '"' + value.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(value, tuple):
        return "[" + ", ".join(_toml(v) for v in value) + "]"
    return repr(value)


@functools.cache
def _parser() -> argparse.ArgumentParser:
    return build_parser()


@functools.cache
def _args(name: str, *extra: str) -> argparse.Namespace:
    """The parsed arguments (read only: shared between the tests)."""
    return _parser().parse_args([name, *REQUIRED.get(name, []), *extra])


def test_every_key_has_a_value_other_than_its_default(values):
    """The property below covers every key (a key added later included)."""
    every = {(s, f.name) for s, cls in SECTIONS.items() for f in fields(cls)}
    assert sorted(every - set(values)) == []


@pytest.mark.parametrize("name", sorted(COMMANDS))
def test_an_unread_config_key_is_refused(name, values, tmp_path, capsys):
    """For every subcommand and every key it does not read, giving that key a value other
    than its default in --config is refused, naming the key and the command; through
    ``main`` (one key per command): exit 2 and one line, before the command's work."""
    from dragonwing.config import load

    command = COMMANDS[name]
    unread = []
    for (section, key), table in values.items():
        cfg = Config.from_dict({section: table})
        args = _args(name)
        if reads_key(command.reads_of(cfg, args), section, key):
            continue
        path = tmp_path / f"{section}.{key}.toml"
        body = "\n".join(f"{k} = {_toml(v)}" for k, v in table.items())
        path.write_text(f"[{section}]\n{body}\n")
        with pytest.raises(ParameterError) as info:
            refuse_unread(command, load(path), args)
        message = str(info.value)
        assert f"dragonwing {name} does not read" in message
        assert any(message.startswith(f"{section}.{k} = ") for k in table), (message, table)
        unread.append(path)
    reads = command.reads_of(DEFAULT, _args(name))
    if reads == ("*",):
        assert unread == []
        return
    assert unread, name  # a command reading less than everything refuses some
    if name != "reproduce":  # (its render server starts before the configuration is read)
        status = main([name, *REQUIRED.get(name, []), "--config", str(unread[0])])
        err = capsys.readouterr().err.strip().splitlines()
        assert status == 2 and len(err) == 1 and f"dragonwing {name} does not" in err[0]


@pytest.mark.parametrize("name", sorted(COMMANDS))
def test_the_complete_default_file_is_accepted_by_every_command(name):
    """``dragonwing config`` writes every key at its default: a shared file that every
    command accepts (a key left at its default changes nothing, read or not)."""
    from dragonwing.config import loads

    cfg = loads(dumps(DEFAULT))
    refuse_unread(COMMANDS[name], cfg, _args(name))  # no ParameterError


#: Configurations on which a command takes another path (the lattice, the Chang series).
PATHS = (
    {},
    {"air": {"model": "uvlm"}},
    {"lift": {"static_method": "chang"}},
    {"static": {"method": "chang"}},
)


@pytest.mark.parametrize("name", sorted(COMMANDS))
def test_every_flag_of_a_command_sets_a_key_it_reads(name):
    """A flag a command accepts sets a key it reads on one of its paths: the flag can take
    effect, and the declaration of what a command reads cannot fall behind its flags."""
    sub = next(a for a in _parser()._actions if isinstance(a, argparse._SubParsersAction))
    dests = {a.dest for a in sub.choices[name]._actions}
    command = COMMANDS[name]
    argvs = [_args(name)] + ([_args(name, "--flap")] if name == "animate" else [])
    readings = [command.reads_of(Config.from_dict(p), a) for p in PATHS for a in argvs]
    keys = flag_keys()
    unread = [
        keys[d][0] for d in sorted(dests & set(keys))
        if not any(reads_key(r, *keys[d][1:]) for r in readings)
    ]  # fmt: skip
    if name == "aero":  # refused by aero itself, by name (a rigid fixed wing)
        unread = [f for f in unread if f not in ("--steps-per-cycle", "--uvlm-modes")]
    assert unread == [], (name, unread)


@pytest.mark.parametrize(
    ("argv", "named"),
    [
        (["lift", "--air-model", "uvlm", "--maxima", "integral"], "--maxima"),
        (["lift", "--air-model", "uvlm", "--dt", "0.003"], "--dt"),
        (["lift", "--air-model", "uvlm", "--static-baseline", "chang"], "--static-baseline"),
        (["static", "--method", "chang", "--nx", "4"], "--nx"),
        (["static", "--terms", "30"], "--terms"),
        (["aero", "--steps-per-cycle", "20"], "--steps-per-cycle"),
        (["flap", "--air-model", "none", "--strips", "16"], "--strips"),
    ],
)
def test_a_flag_not_read_on_this_path_is_refused(argv, named, capsys):
    """``lift --air-model uvlm`` does not use the readings of Eqs. 28-30; ``static
    --method chang`` not the Ritz terms (and ``ritz`` not the series' terms): refused by
    name whatever the value (before: exit 0 and the flag ignored)."""
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith(f"dragonwing: error: {named} = "), err


@pytest.mark.parametrize(
    ("name", "table"),
    [
        ("validate", "[plate]\nthickness = 4e-4\n"),
        ("presets", '[plate]\npreset = "sympetrum_frequens"\n'),
        ("convergence", "[discretisation]\nnx = 4\n"),
        ("convergence", '[air]\nadded_mass = "strip"\n'),
        ("modes", "[uvlm]\nchordwise_panels = 8\n"),
        ("modes", "[load]\npressure = 2.0\n"),
    ],
)
def test_the_known_ignored_config_keys_are_refused(name, table, tmp_path, capsys):
    """The cases of the brief: validate and presets ignored --config, convergence read only
    the plate, [uvlm] was ignored by the commands without the lattice (before: exit 0)."""
    path = tmp_path / "c.toml"
    path.write_text(table)
    assert main([name, "--config", str(path)]) == 2
    err = capsys.readouterr().err
    assert f"dragonwing {name} does not read" in err and err.count("\n") == 1


def _both(data, base):
    """Config.from_dict(data, base) on the fast path and on the reference (every field
    checked again by dataclasses.replace): the configuration, or the error's message."""
    from dragonwing.params import config as params_config

    out = []
    for fast in (False, True):
        params_config._SKIP_VALIDATED = fast
        try:
            cfg = Config.from_dict(data, base)
            types = {s: [type(v) for v in vars(getattr(cfg, s)).values()] for s in SECTIONS}
            out.append((cfg, repr(cfg), types))
        except ParameterError as exc:
            out.append(str(exc))
        finally:
            params_config._SKIP_VALIDATED = True
    return out


def test_from_dict_fast_path_equals_the_reference(values):
    """Config.from_dict skips the checks of values its base holds already: on every key
    (a value other than its default, on the defaults and on a preset's wing, and an
    invalid one), the configuration, its marks (types) and its errors are the reference's."""
    bases = [DEFAULT, Config.from_dict({"plate": {"preset": "anax_parthenope_julius"}})]
    bases.append(Config.from_dict({"plate": {"thickness": 4e-4}, "damping": {"ratio": 0.02}}))
    for base in bases:
        for (section, key), table in values.items():
            ref, fast = _both({section: table}, base)
            assert ref == fast, (section, key)
            default = getattr(getattr(DEFAULT, section), key)
            for bad in (-1e300, "@bad@", True, 1) if not isinstance(default, bool) else ("x",):
                ref, fast = _both({section: {key: bad}}, base)
                assert ref == fast, (section, key, bad)
        # a value equal to the base's but of another type (an int for a float) is coerced
        ref, fast = _both({"plate": {"length": 1, "thickness": base.plate.thickness}}, base)
        assert ref == fast


def test_wings_benchmark_prints_each_presets_refit(monkeypatch):
    """benchmarks/wings.py re-derives every species preset's fit (it read a "calibration"
    entry that presets no longer carry, and skipped the printout silently)."""
    import importlib.util
    from pathlib import Path

    path = Path(__file__).resolve().parents[1] / "benchmarks" / "wings.py"
    spec = importlib.util.spec_from_file_location("_wings_benchmark", path)
    wings = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(wings)
    from dragonwing.params import PRESETS

    name = "sympetrum_sanguineum"
    monkeypatch.setattr(wings, "PRESETS", {k: PRESETS[k] for k in ("paper", name)})
    out = wings.presets()
    assert "fit" not in out["paper"]
    for key, v in out[name]["fit"].items():
        assert abs(v["rel_difference"]) < 1e-12, key


@pytest.mark.parametrize(
    "output", ["frequencies", "static_tip", "max_tip", "xi", "lift_peak", "mean_lift"]
)
def test_a_study_axis_on_a_key_its_outputs_do_not_read_is_refused(output, values):
    """``dragonwing sweep``: an axis on a key none of the study's outputs reads would give
    every case the same values; refused, naming the key (before: e.g. an axis on
    load.pressure with frequencies ran, all equal). A key read is accepted."""
    from dragonwing.params.conditional import CONDITIONS
    from dragonwing.studies.study import loads_study, output_reads

    reads = output_reads(output, DEFAULT)
    # a key read only for some values of another (pulse.frequency: 'sine') is not read here
    unread = {
        c.key
        for c in CONDITIONS
        if c.applies(reads)
        and not c.reads_with(
            getattr(getattr(DEFAULT, c.controller.split(".")[0]), c.controller.split(".")[1])
        )
    }
    tried = accepted = 0
    for (section, key), table in values.items():
        if len(table) != 1 or section in ("uvlm",) or isinstance(table[key], (str, bool)):
            continue  # an axis of one plain number (uvlm keys: refused by name already)
        text = (
            f'[outputs]\nnames = ["{output}"]\n[[axis]]\nkey = "{section}.{key}"\n'
            f"values = [{_toml(table[key])}]\n"
        )
        if reads_key(reads, section, key) and f"{section}.{key}" not in unread:
            try:
                loads_study(text)
            except ParameterError as exc:
                assert exc.name != "axis key", (section, key, str(exc))
            accepted += 1
            continue
        tried += 1
        with pytest.raises(ParameterError) as info:
            loads_study(text)
        assert f"{section}.{key}" in str(info.value)
    assert tried and accepted, (tried, accepted)


@pytest.mark.parametrize(
    ("function", "sections", "key"),
    [
        ("modes", {"load": {"pressure": 2.0}}, "load.pressure"),
        ("modes", {"uvlm": {"chordwise_panels": 8}}, "uvlm.chordwise_panels"),
        ("wing", {"time": {"samples": 11}}, "time.samples"),
        ("static", {"time": {"samples": 11}}, "time.samples"),
        ("static", {"static": {"method": "chang"}, "discretisation": {"nx": 4}}, "nx"),
        ("respond", {"lift": {"maxima": "integral"}}, "lift.maxima"),
        ("frequency_response", {"load": {"pressure": 0.0}}, "load.pressure"),
        ("linear_pressure", {"load": {"pressure": 3.0}}, "load.pressure"),
        ("lift", {"uvlm": {"modes": 2}}, "uvlm.modes"),
        ("flap", {"lift": {"maxima": "integral"}}, "lift.maxima"),
        ("fixed_wing", {"discretisation": {"nx": 4}, "air": {"model": "uvlm"}}, "nx"),
        ("uvlm_lift", {"air": {"model": "uvlm", "averaging_time": 3e-3}}, "averaging_time"),
    ],
)
def test_an_api_keyword_section_key_not_read_is_refused(function, sections, key):
    """``dw.*(**sections)``: a keyword key the function does not read is refused by name
    (before: ``dw.modes(load={"pressure": 2.0})`` returned the modes, the key ignored);
    nothing is computed (the refusal comes before the wing is built)."""
    import dragonwing as dw
    from dragonwing.api import linear_pressure
    from dragonwing.params import Discretisation

    call = linear_pressure if function == "linear_pressure" else getattr(dw, function)
    with pytest.raises(ParameterError) as info:
        call(**sections)
    assert key in info.value.name and f"dw.{function} does not read" in str(info.value)
    # a section instance: its keys other than the defaults are the ones given
    with pytest.raises(ParameterError, match="discretisation.nx"):
        dw.fixed_wing(discretisation=Discretisation(nx=4), air={"model": "uvlm"})


def test_an_api_whole_config_is_not_checked():
    """A whole Config (positional) is a shared configuration: not refused (as a
    --config key at its default); its keyword sections read by the function are used."""
    import dragonwing as dw

    cfg = Config.from_dict({"load": {"pressure": 2.0}, "discretisation": {"nx": 6, "ny": 4}})
    a = dw.modes(cfg).frequencies
    b = dw.modes(cfg, plate={"thickness": 4e-4}).frequencies
    assert a[0] != b[0]
