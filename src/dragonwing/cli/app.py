"""The ``dragonwing`` command line: the parser, the registry of subcommands, ``main``.

Every subcommand reads an optional TOML configuration (``--config``), applies
the flags on top, validates the result and prints a readable table, or one
JSON object with ``--json``. Invalid input exits with status 2 and one line on
stderr that names the parameter. Validity warnings (:class:`dragonwing.ValidityWarning`)
are printed as ``dragonwing: warning: ...`` lines on stderr and listed under ``"warnings"``
in the JSON. Ctrl-C exits with status 130 and one line.

The BLAS threads of the whole command are limited by :func:`dragonwing.threads.blas_threads`
(one thread unless ``DRAGONWING_BLAS_THREADS`` says otherwise): dragonwing's matrices are
small, and a multi-threaded BLAS is slower on them.
"""

from __future__ import annotations

import argparse
import json
import re
import sys
import warnings
from collections.abc import Sequence
from typing import Any, NoReturn

from .._version import __version__
from ..config import load
from ..errors import ParameterError, ValidityWarning
from ..params import Config
from ..params.conditional import check_conditional
from ..threads import blas_threads
from . import aero, dynamics, flight, frf, paper, plate, sweep, validate, viz, wings
from . import fit as fit_command
from .flags import FLAG_MAP, FLAGS
from .format import jsonable
from .spec import Command, check_reads

__all__ = ["COMMANDS", "build_parser", "flag_keys", "main", "refuse_unread", "resolve"]

#: Every subcommand, in the order of ``dragonwing --help``.
COMMANDS: dict[str, Command] = {
    c.name: c
    for module in (plate, dynamics, frf, flight, aero, paper, wings, validate, viz, sweep)
    for c in module.COMMANDS
}
COMMANDS.update((c.name, c) for c in fit_command.COMMANDS)  # dragonwing fit (docs/fit.md)


#: A number: sign, digits with an optional point (or a point and digits), an optional
#: exponent; or inf / nan (which the range checks then refuse by name).
_NUMBER = r"(?:(?:\d[\d_]*(?:\.[\d_]*)?|\.\d[\d_]*)(?:[eE][+-]?\d+)?|inf(?:inity)?|nan)"
#: An argument that is a negative number, or a comma-separated list of numbers that starts
#: with one (``--damping-ratios -0.1,0.2``): a value, not a flag.
NEGATIVE_NUMBER = re.compile(rf"^-{_NUMBER}(?:\s*,\s*[+-]?{_NUMBER})*\s*,?$", re.IGNORECASE)


class _Parser(argparse.ArgumentParser):
    """argparse with one-line errors, and negative numbers taken as values.

    argparse takes an argument that starts with ``-`` for a flag unless it matches its
    ``_negative_number_matcher``, which knows ``-1`` and ``-.5`` but not ``-1e-4`` or
    ``-2E3``: ``--thickness -1e-4`` then fails with "expected one argument" instead of
    reaching the range check that names ``plate.thickness``. No dragonwing flag looks like
    a number, so every negative number (with an exponent, inf, nan, a list) is a value.
    """

    def __init__(self, *args, **kwargs) -> None:
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = NEGATIVE_NUMBER

    def error(self, message: str) -> NoReturn:
        self.exit(2, f"dragonwing: error: {message}\n")


def resolve(args: argparse.Namespace) -> Config:
    """The configuration: defaults, then ``--config``, then the flags."""
    cfg = load(args.config) if getattr(args, "config", None) is not None else Config()
    updates: dict[str, dict[str, Any]] = {}
    for dest, (section, key) in FLAG_MAP.items():
        value = getattr(args, dest, None)
        if value is not None:
            updates.setdefault(section, {})[key] = value
    if "file" in updates.get("pulse", {}) and "shape" not in updates["pulse"]:
        updates["pulse"]["shape"] = "file"  # --load-file implies --pulse file
    return Config.from_dict(updates, cfg) if updates else cfg


def flag_keys() -> dict[str, tuple[str, str, str]]:
    """Every configuration flag: dest -> (option, section, key), from
    :data:`~dragonwing.cli.flags.FLAG_MAP` and the flag tables of the vortex lattice and of
    flapping."""
    from .aero import UVLM_FLAGS
    from .flapflags import FLAP_FLAGS

    keys = {dest: (FLAGS[dest][0], *FLAG_MAP[dest]) for dest in FLAG_MAP}
    for table in (UVLM_FLAGS, FLAP_FLAGS):
        keys.update((dest, (spec[0], *spec[2])) for dest, spec in table.items())
    return keys


def refuse_unread(command: Command, cfg: Config, args: argparse.Namespace) -> None:
    """Refuse a flag or a ``--config`` key that ``command`` does not read (docs/cli.md,
    "Keys a command reads"): checked on the configuration with every flag applied; then a
    key read only for some values of another that this configuration makes unread
    (:data:`dragonwing.params.conditional.CONDITIONS`; not for ``config``, which reads
    nothing, and ``sweep``, whose study checks its cases)."""
    keys = flag_keys()
    updates: dict[str, dict[str, Any]] = {}
    for dest, (_, section, key) in keys.items():
        if dest not in FLAG_MAP and getattr(args, dest, None) is not None:
            updates.setdefault(section, {})[key] = getattr(args, dest)
    full = Config.from_dict(updates, cfg) if updates else cfg
    check_reads(command, full, args, keys)
    reads = command.reads_of(full, args)
    if reads != ("*",):
        check_conditional(full, reads, f"dragonwing {command.name}")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="dragonwing",
        description="Impact dynamics of flexible insect wings: a cantilever Kirchhoff plate, its "
        "pulse response and quasi-steady lift (Impact Dynamics of a Dragonfly Wing).",
    )
    parser.add_argument("--version", action="version", version=f"dragonwing {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    for name, command in COMMANDS.items():
        p = sub.add_parser(name, help=command.help, description=command.help)
        g = p.add_argument_group("configuration")
        g.add_argument("--config", metavar="FILE", help="TOML configuration file")
        g.add_argument("--json", action="store_true", help="print one JSON object")
        for dest in FLAGS if command.flags == ("*",) else command.flags:
            flag, kind, text = FLAGS[dest]
            kw = {"type": kind} if kind is not None else {}
            g.add_argument(flag, dest=dest, help=text, **kw)
        if command.arguments is not None:
            command.arguments(p)
    return parser


#: The flags naming a file to read or write: an empty one is refused, not taken as unset
#: (``--plot ''`` drew nothing, ``--csv ''`` was reported as a missing ``--out``).
PATH_FLAGS = ("config", "plot", "out", "csv")


def _refuse_empty_paths(args: argparse.Namespace) -> None:
    for dest in PATH_FLAGS:
        if getattr(args, dest, None) == "":
            raise ParameterError(f"--{dest}", "", "a file path (not empty)")


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # usage errors (one line, status 2), --help, --version
        return exc.code if isinstance(exc.code, int) else 0
    func = COMMANDS[args.command].run
    early = getattr(func, "early", None)  # work started before the model's imports

    try:
        if early is not None:  # (reproduce: its render server, see cli.paper)
            early.start(args)
        with warnings.catch_warnings(record=True) as caught, blas_threads():
            warnings.simplefilter("always", ValidityWarning)
            _refuse_empty_paths(args)
            cfg = resolve(args)
            refuse_unread(COMMANDS[args.command], cfg, args)
            data, text = func(cfg, args)
    except ParameterError as exc:
        print(f"dragonwing: error: {exc}", file=sys.stderr)
        return 2
    except OSError as exc:  # an output path that cannot be written
        where = exc.filename if exc.filename is not None else ""
        print(f"dragonwing: error: cannot write {where}: {exc.strerror or exc}", file=sys.stderr)
        return 2
    finally:
        if early is not None:
            early.stop()  # what the command did not take (it failed before) is stopped
    notes: list[str] = []
    for w in caught:
        if issubclass(w.category, ValidityWarning):
            if str(w.message) not in notes:
                notes.append(str(w.message))
        else:  # not ours: pass it on as Python would have shown it
            warnings.showwarning(w.message, w.category, w.filename, w.lineno)
    for note in notes:
        print(f"dragonwing: warning: {note}", file=sys.stderr)
    if isinstance(data, dict):
        data["warnings"] = notes
    if args.json:
        print(json.dumps(jsonable(data), indent=2, allow_nan=False))
    else:
        print(text)
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
