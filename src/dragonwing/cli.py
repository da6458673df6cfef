"""The ``dragonwing`` command line.

Every subcommand reads an optional TOML configuration (``--config``), applies
the flags on top, validates the result and prints a readable table, or one
JSON object with ``--json``. Invalid input exits with status 2 and one line on
stderr that names the parameter.
"""

from __future__ import annotations

import os

# dragonwing's matrices are small (N <= a few thousand): multi-threaded BLAS only adds
# synchronisation cost there, and on a loaded 2-core machine it is 10-100x slower.
# Set before numpy is first imported; an explicit user setting wins.
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse  # noqa: E402
import json  # noqa: E402
import sys  # noqa: E402
from collections.abc import Callable, Sequence  # noqa: E402
from typing import Any, NoReturn  # noqa: E402

import numpy as np  # noqa: E402

from . import __version__  # noqa: E402
from .config import dumps, load  # noqa: E402
from .errors import ParameterError  # noqa: E402
from .lift import MAXIMA  # noqa: E402
from .params import Config  # noqa: E402

__all__ = ["main"]

#: flag dest -> (section, key)
FLAG_MAP: dict[str, tuple[str, str]] = {
    "nx": ("discretisation", "nx"),
    "ny": ("discretisation", "ny"),
    "basis": ("discretisation", "basis"),
    "form": ("discretisation", "form"),
    "roots": ("discretisation", "roots"),
    "projection": ("discretisation", "projection"),
    "p0": ("load", "pressure"),
    "t0": ("load", "duration"),
    "weight": ("load", "include_weight"),
    "vl": ("initial", "velocity_gradient"),
    "wl": ("initial", "displacement_amplitude"),
    "t_end": ("time", "end"),
    "samples": ("time", "samples"),
    "u0": ("air", "inflow_speed"),
    "dt": ("air", "averaging_time"),
    "chord": ("lift", "chord"),
    "maxima": ("lift", "maxima"),
    "static_baseline": ("lift", "static_method"),
    "method": ("static", "method"),
    "terms": ("static", "series_terms"),
}


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> NoReturn:
        self.exit(2, f"dragonwing: error: {message}\n")


def _bool(text: str) -> bool:
    if text.lower() in ("true", "1", "yes", "on"):
        return True
    if text.lower() in ("false", "0", "no", "off"):
        return False
    raise argparse.ArgumentTypeError(f"invalid boolean value: {text!r} (true or false)")


def resolve(args: argparse.Namespace) -> Config:
    """The configuration: defaults, then ``--config``, then the flags."""
    cfg = load(args.config) if getattr(args, "config", None) else Config()
    updates: dict[str, dict[str, Any]] = {}
    for dest, (section, key) in FLAG_MAP.items():
        value = getattr(args, dest, None)
        if value is not None:
            updates.setdefault(section, {})[key] = value
    return Config.from_dict(updates, cfg) if updates else cfg


def format_table(headers: Sequence[str], rows: Sequence[Sequence[Any]]) -> str:
    """Plain fixed-width table."""

    def cell(v: Any) -> str:
        if isinstance(v, float):
            return f"{v:.6g}"
        return str(v)

    text = [[cell(v) for v in row] for row in rows]
    widths = [
        max(len(h), *(len(r[i]) for r in text)) if text else len(h) for i, h in enumerate(headers)
    ]
    line = "  ".join(h.rjust(w) for h, w in zip(headers, widths, strict=True))
    out = [line, "  ".join("-" * w for w in widths)]
    out += ["  ".join(c.rjust(w) for c, w in zip(r, widths, strict=True)) for r in text]
    return "\n".join(out)


def format_pairs(pairs: Sequence[tuple[str, Any]]) -> str:
    width = max(len(k) for k, _ in pairs)
    return "\n".join(
        f"{k.ljust(width)}  {v:.6g}" if isinstance(v, float) else f"{k.ljust(width)}  {v}"
        for k, v in pairs
    )


def _jsonable(obj: Any) -> Any:
    if isinstance(obj, dict):
        return {k: _jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return _jsonable(obj.tolist())
    if isinstance(obj, np.generic):
        return obj.item()
    if isinstance(obj, float) and not np.isfinite(obj):
        return None
    return obj


# --------------------------------------------------------------------------- commands


def cmd_config(cfg: Config, args: argparse.Namespace) -> tuple[dict, str]:
    text = dumps(cfg, header="dragonwing configuration (SI units). Every key is optional.")
    return {"config": cfg.to_dict()}, text


def cmd_modes(cfg: Config, args: argparse.Namespace) -> tuple[dict, str]:
    from .model import build_modes

    modes = build_modes(cfg.plate, cfg.discretisation)
    if not 1 <= args.count <= modes.angular_frequencies.size:
        raise ParameterError(
            "--count", args.count, f"an integer from 1 to {modes.angular_frequencies.size}"
        )
    n = args.count
    data = {
        "frequencies_hz": modes.frequencies_hz[:n],
        "lambda": modes.lambdas[:n],
        "mode_kind": list(modes.kinds[:n]),
        "period_s": modes.periods_s[:n],
        "basis": cfg.discretisation.basis,
        "form": cfg.discretisation.form,
        "nx": cfg.discretisation.nx,
        "ny": cfg.discretisation.ny,
    }
    rows = [
        (k + 1, float(modes.frequencies_hz[k]), float(modes.lambdas[k]), modes.kinds[k])
        for k in range(n)
    ]
    d = cfg.discretisation
    head = f"{d.basis} basis, {d.form} form, {d.nx} x {d.ny} terms"
    return data, head + "\n" + format_table(["mode", "frequency [Hz]", "lambda [-]", "kind"], rows)


def _static(cfg: Config):
    from .model import static_solution

    if cfg.static.method == "chang":
        from .static_chang import solve_chang

        if cfg.load.include_weight:
            raise ParameterError(
                "static.method", "chang", "'ritz' when load.include_weight is true (the series "
                "is for q = q0 x / l only)"
            )  # fmt: skip
        return solve_chang(cfg.plate, cfg.load.pressure, cfg.static.series_terms)
    return static_solution(cfg)


def cmd_static(cfg: Config, args: argparse.Namespace) -> tuple[dict, str]:
    sol = _static(cfg)
    data = {
        "method": cfg.static.method,
        "tip_deflection_m": sol.tip_deflection,
        "span_integral_m2": sol.span_integral,
        "pressure_pa": cfg.load.pressure,
        "include_weight": cfg.load.include_weight,
    }
    if cfg.static.method == "ritz":
        data |= {"basis": cfg.discretisation.basis, "form": cfg.discretisation.form}
        data |= {"nx": cfg.discretisation.nx, "ny": cfg.discretisation.ny}
    else:
        data["series_terms"] = cfg.static.series_terms
    pairs = [
        ("method", data["method"]),
        ("p0 [Pa]", cfg.load.pressure),
        ("tip deflection w(l, b/2) [m]", data["tip_deflection_m"]),
        ("span integral of w(x, b/2) [m^2]", data["span_integral_m2"]),
    ]
    return data, format_pairs(pairs)


def cmd_impulse(cfg: Config, args: argparse.Namespace) -> tuple[dict, str]:
    from .model import build_modes, check_sampling, impulse_solution, static_solution

    check_sampling(cfg)
    sol = impulse_solution(cfg)
    p = cfg.plate
    t = np.linspace(0.0, cfg.time.end, cfg.time.samples)
    r = sol.response(p.length, p.width / 2, t)
    w = r.displacement[:, 0]
    k = int(np.argmax(w))
    static_tip = static_solution(cfg).tip_deflection
    period = float(build_modes(p, cfg.discretisation).periods_s[0])
    data = {
        "max_tip_deflection_m": float(w[k]),
        "time_of_max_s": float(t[k]),
        "static_tip_deflection_m": static_tip,
        "dynamic_amplification": float(w[k] / static_tip) if static_tip != 0 else None,
        "period_s": period,
        "max_tip_velocity_m_s": float(np.max(r.velocity[:, 0])),
        "pulse_duration_s": cfg.load.duration,
        "window_end_s": cfg.time.end,
        "samples": cfg.time.samples,
    }
    pairs = [
        ("p0 [Pa]", cfg.load.pressure),
        ("v_l [1/s]", cfg.initial.velocity_gradient),
        ("pulse duration t0 [s]", cfg.load.duration),
        ("window [s]", f"0 .. {cfg.time.end:g} ({cfg.time.samples} samples)"),
        ("first natural period T [s]", period),
        ("max tip deflection [m]", data["max_tip_deflection_m"]),
        ("time of max [s]", data["time_of_max_s"]),
        ("static tip deflection [m]", static_tip),
        ("max / static [-]", data["dynamic_amplification"]),
        ("max tip velocity [m/s]", data["max_tip_velocity_m_s"]),
    ]
    return data, format_pairs(pairs)


def cmd_lift(cfg: Config, args: argparse.Namespace) -> tuple[dict, str]:
    from .lift import compute_lift

    r = compute_lift(cfg)
    k = int(np.argmax(r.lift))
    data = {
        "xi": r.xi,
        "lift_static_N": r.lift_static,
        "lift_max_N": r.lift_max,
        "lift_peak_N": float(r.lift[k]),
        "time_of_lift_peak_s": float(r.times[k]),
        "u0_m_s": r.inflow_speed,
        "dt_s": r.averaging_time,
        "chord": r.chord,
        "maxima": r.maxima,
        "static_method": r.static_method,
        "int_wm_m2": r.int_wm,
        "int_vm_m2_s": r.int_vm,
        "int_ws_m2": r.int_ws,
        "pressure_pa": cfg.load.pressure,
        "velocity_gradient_1_s": cfg.initial.velocity_gradient,
    }
    pairs = [
        ("p0 [Pa] / v_l [1/s]", f"{cfg.load.pressure:g} / {cfg.initial.velocity_gradient:g}"),
        ("u0 [m/s] / Delta t [s]", f"{r.inflow_speed:g} / {r.averaging_time:g}"),
        ("readings", f"chord={r.chord}, maxima={r.maxima}, static={r.static_method}"),
        ("static lift L_s (Eq. 28) [N]", r.lift_static),
        ("maximum lift L_m (Eq. 29) [N]", r.lift_max),
        ("lift ratio xi (Eq. 30) [-]", r.xi),
        ("peak of L(t) (Eq. 31) [N]", data["lift_peak_N"]),
        ("time of peak L(t) [s]", data["time_of_lift_peak_s"]),
    ]
    return data, format_pairs(pairs)


def cmd_reproduce(cfg: Config, args: argparse.Namespace) -> tuple[dict, str]:
    from .paper.report import reproduce

    res = reproduce(args.out, cfg)
    data = {
        "out_dir": str(res.out_dir),
        "files": [str(p) for p in res.files],
        "seconds": res.seconds,
        **res.summary,
    }
    rows = [
        (f"Table {n}", f"{r['pressure']:g}", f"{r['velocity_gradient']:g}",
         f"{r['xi_paper']:.4f}", f"{r['xi_model']:.4f}", f"{100 * r['rel_error']:+.2f} %")
        for n, key in ((1, "table1"), (2, "table2")) for r in res.summary[key]
    ]  # fmt: skip
    text = format_table(["table", "p0 [Pa]", "v_l [1/s]", "xi paper", "xi model", "error"], rows)
    text += f"\n\nwrote {len(res.files)} files to {res.out_dir} (report.md, report.html)"
    return data, text


def cmd_convergence(cfg: Config, args: argparse.Namespace) -> tuple[dict, str]:
    from . import convergence

    reference = None
    if args.fem:
        try:
            reference = convergence.fem_reference(cfg.plate)
        except ImportError:
            raise ParameterError(
                "--fem", True, "used with the 'fem' extra installed (pip install '.[fem]')"
            ) from None
    study = convergence.compute(cfg.plate, reference=reference)
    rows = study.rows()
    against = "reference" if reference is not None else "best"
    table = []
    for r in rows:
        errs = [r[k] for k in r if k.startswith("err_")]
        if reference is not None:
            errs = [r.get("ref_" + k[4:], None) for k in r if k.startswith("err_")]
        finite = [abs(e) for e in errs if e is not None and np.isfinite(e)]
        table.append((
            r["basis"], r["form"], f"{r['nx']} x {r['ny']}",
            *(f"{r[f'f{k}_hz']:.3f}" if r[f"f{k}_hz"] is not None else "-" for k in range(1, 7)),
            f"{r['tip_m']:.6e}" if r["tip_m"] is not None else "-",
            f"{max(finite):.1e}" if finite else "-",
        ))  # fmt: skip
    headers = ["basis", "form", "terms", *(f"f{k} [Hz]" for k in range(1, 7)), "tip [m]"]
    text = format_table([*headers, f"max rel err vs {against}"], table)
    if args.plot:
        import matplotlib

        matplotlib.use("Agg")
        import io

        from .config import write_atomic

        ax = convergence.plot(study, against=against)
        buf = io.BytesIO()
        ax.figure.savefig(buf, format="png", dpi=110, bbox_inches="tight")
        write_atomic(args.plot, buf.getvalue())
        text += f"\n\nfigure written to {args.plot}"
    data = {"rows": rows, "against": against, "reference": reference}
    return data, text


COMMANDS: dict[str, tuple[Callable[[Config, argparse.Namespace], tuple[dict, str]], str]] = {
    "config": (cmd_config, "print the complete configuration as TOML (defaults, file and flags)"),
    "modes": (cmd_modes, "natural frequencies, lambda and mode kinds"),
    "static": (cmd_static, "static deflection under q = p0 x / l"),
    "impulse": (cmd_impulse, "response to the rectangular pulse (Phase I and II)"),
    "lift": (cmd_lift, "quasi-steady lift L(t), L_s, L_m and the ratio xi (Eqs. 24-31)"),
    "convergence": (
        cmd_convergence,
        "frequencies and static tip against the term count, per basis",
    ),
    "reproduce": (cmd_reproduce, "regenerate the paper's Tables 1-2 and Figs. 7-15 with a report"),
}


#: Flags of each group; a subcommand takes only the groups it uses.
_DISCRETISATION = ("nx", "ny", "basis", "form", "roots", "projection")
_LOAD = ("p0", "t0", "weight", "vl", "wl")
_WINDOW = ("t_end", "samples")
_FLAGS: dict[str, tuple[str, type | None, str]] = {
    "nx": ("--nx", int, "N_l, terms along the span"),
    "ny": ("--ny", int, "N_b, terms along the chord"),
    "basis": ("--basis", None, "trial functions: beam, legendre"),
    "form": ("--form", None, "stiffness form: ritz, galerkin"),
    "roots": ("--roots", None, "beam roots: exact, paper"),
    "projection": ("--projection", None, "initial-condition projection: mass, diagonal"),
    "p0": ("--p0", float, "load amplitude p0 [Pa]"),
    "t0": ("--t0", float, "pulse duration t0 [s]"),
    "weight": ("--weight", _bool, "add rho h g to the load (true/false)"),
    "vl": ("--vl", float, "initial velocity gradient v_l [1/s]"),
    "wl": ("--wl", float, "initial displacement amplitude w_l [1/m^3]"),
    "t_end": ("--t-end", float, "end of the observed window [s]"),
    "samples": ("--samples", int, "number of sample times in the window"),
    "u0": ("--u0", float, "incoming-flow speed u0 [m/s]"),
    "dt": ("--dt", float, "Delta t of Eqs. 28-29 [s]"),
    "chord": ("--chord", None, "chord reading: midchord, chord_average"),
    "maxima": ("--maxima", None, "maxima of Eq. 30: " + ", ".join(MAXIMA)),
    "static_baseline": ("--static-baseline", None, "static baseline of xi: ritz, chang"),
    "method": ("--method", None, "static method: ritz, chang"),
    "terms": ("--terms", int, "terms of each Chang series"),
}
_LIFT = ("u0", "dt", "chord", "maxima", "static_baseline", "terms")
#: subcommand -> the flags it takes (beyond --config and --json)
_COMMAND_FLAGS: dict[str, tuple[str, ...]] = {
    "config": tuple(_FLAGS),
    "modes": _DISCRETISATION,
    "static": (*_DISCRETISATION, "p0", "weight", "method", "terms"),
    "impulse": _DISCRETISATION + _LOAD + _WINDOW,
    "lift": _DISCRETISATION + _LOAD + _WINDOW + _LIFT,
    "convergence": (),  # the plate comes from --config; the bases and term counts are fixed
    # the paper's cases fix p0 and v_l, and exclude the weight and w_l
    "reproduce": (*_DISCRETISATION, "t0", *_WINDOW, *_LIFT),
}


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="dragonwing",
        description="Impact dynamics of flexible insect wings: a cantilever Kirchhoff plate, its "
        "pulse response and quasi-steady lift (Impact Dynamics of a Dragonfly Wing).",
    )
    parser.add_argument("--version", action="version", version=f"dragonwing {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    for name, (_, help_) in COMMANDS.items():
        p = sub.add_parser(name, help=help_, description=help_)
        g = p.add_argument_group("configuration")
        g.add_argument("--config", metavar="FILE", help="TOML configuration file")
        g.add_argument("--json", action="store_true", help="print one JSON object")
        for dest in _COMMAND_FLAGS[name]:
            flag, kind, text = _FLAGS[dest]
            kw = {"type": kind} if kind is not None else {}
            g.add_argument(flag, dest=dest, help=text, **kw)
        if name == "modes":
            p.add_argument("--count", type=int, default=6, help="number of modes to print")
        if name == "convergence":
            p.add_argument("--plot", metavar="FILE", help="write the convergence figure (PNG)")
            p.add_argument("--fem", action="store_true", help="errors against scikit-fem Argyris")
        if name == "reproduce":
            p.add_argument("--out", default="dragonwing-results", help="output folder")
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # usage errors (one line, status 2), --help, --version
        return exc.code if isinstance(exc.code, int) else 0
    func = COMMANDS[args.command][0]
    try:
        cfg = resolve(args)
        data, text = func(cfg, args)
    except ParameterError as exc:
        print(f"dragonwing: error: {exc}", file=sys.stderr)
        return 2
    except OSError as exc:  # an output path that cannot be written
        where = exc.filename if exc.filename is not None else ""
        print(f"dragonwing: error: cannot write {where}: {exc.strerror or exc}", file=sys.stderr)
        return 2
    if args.json:
        print(json.dumps(_jsonable(data), indent=2, allow_nan=False))
    else:
        print(text)
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
