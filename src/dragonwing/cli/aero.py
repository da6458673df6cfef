"""Subcommand of the vortex lattice: ``aero`` (a fixed wing), and the flags that
``lift --air-model uvlm`` shares with it (docs/uvlm.md)."""

from __future__ import annotations

import argparse

from ..errors import ParameterError
from ..params import Config
from ..params.config import FIXED_WING_READS
from .flags import PLATE
from .format import format_pairs
from .spec import Command

__all__ = ["COMMANDS", "UVLM_FLAGS", "cmd_lift_uvlm", "uvlm_arguments", "with_uvlm_flags"]

#: The vortex lattice's flags: dest -> (flag, type, (section, key), help).
UVLM_FLAGS: dict[str, tuple[str, type, tuple[str, str], str]] = {
    "uv_air_model": ("--air-model", str, ("air", "model"),
                     "quasi-steady (Eq. 31; lift's default) or uvlm (aero's default)"),
    "uv_u0": ("--u0", float, ("air", "inflow_speed"), "free-stream speed u0 [m/s]"),
    "uv_density": ("--air-density", float, ("air", "density"), "air density [kg/m^3]"),
    "uv_chordwise": ("--chordwise-panels", int, ("uvlm", "chordwise_panels"),
                     "vortex-lattice panels along the chord"),
    "uv_spanwise": ("--spanwise-panels", int, ("uvlm", "spanwise_panels"),
                    "vortex-lattice panels along the span"),
    "uv_time_step": ("--time-step", float, ("uvlm", "time_step"), "UVLM time step [s]"),
    "uv_steps": ("--steps-per-cycle", int, ("uvlm", "steps_per_cycle"),
                 "UVLM steps per period of the fastest mode kept (lift)"),
    "uv_modes": ("--uvlm-modes", int, ("uvlm", "modes"),
                 "lowest active modes moving the panels (lift)"),
    "uv_wake_rows": ("--wake-rows", int, ("uvlm", "wake_rows"), "most wake rings per station"),
    "uv_core": ("--core-radius", float, ("uvlm", "core_radius"),
                "vortex core radius / mean chord [-] (0: singular)"),
    "uv_wake": ("--wake", str, ("uvlm", "wake"), "free or prescribed (the stream alone)"),
    "uv_trailing": ("--trailing", str, ("uvlm", "trailing"),
                    "latest shed vortex: chord (U dt / 4 along it) or relative (to the air)"),
}  # fmt: skip


def uvlm_arguments(p: argparse.ArgumentParser, skip: tuple[str, ...] = ()) -> None:
    """Add the vortex lattice's flags (but ``skip``) to a subcommand's parser."""
    g = p.add_argument_group("vortex lattice (docs/uvlm.md)")
    for dest, (flag, kind, _, text) in UVLM_FLAGS.items():
        if dest not in skip:
            metavar = flag.lstrip("-").upper().replace("-", "_")
            g.add_argument(flag, dest=dest, type=kind, help=text, metavar=metavar)


def with_uvlm_flags(cfg: Config, args: argparse.Namespace) -> Config:
    """The configuration with the vortex lattice's flags on top."""
    updates: dict[str, dict] = {}
    for dest, (_, _, (section, key), _) in UVLM_FLAGS.items():
        value = getattr(args, dest, None)
        if value is not None:
            updates.setdefault(section, {})[key] = value
    return Config.from_dict(updates, cfg) if updates else cfg


def _aero_arguments(p: argparse.ArgumentParser) -> None:
    uvlm_arguments(p)
    g = p.add_argument_group("fixed wing")
    g.add_argument(
        "--angle-of-attack",
        dest="angle_of_attack",
        type=float,
        default=5.0,
        metavar="DEG",
        help="angle of attack [deg] (default 5)",
    )
    g.add_argument(
        "--start",
        choices=("impulsive", "steady"),
        default="impulsive",
        help="impulsive start over --chords, or the steady solution",
    )
    g.add_argument("--chords", type=float, default=10.0,
                   help="travel of the impulsive start [mean chords] (default 10)")  # fmt: skip
    o = p.add_argument_group("outputs")
    o.add_argument("--plot", metavar="FILE",
                   help="the wing and its wake in 3-D, rings coloured by circulation "
                   "(PNG/PDF/SVG)")  # fmt: skip
    o.add_argument(
        "--out",
        metavar="FILE.nc",
        help="histories, pressure, circulation and the final wake (netCDF)",
    )
    o.add_argument("--overwrite", action="store_true", help="replace existing --plot / --out")


def cmd_aero(cfg: Config, args: argparse.Namespace) -> tuple[dict, str]:
    from ..api import fixed_wing

    if args.uv_air_model is None and cfg.air.model == "quasi-steady":
        cfg = Config.from_dict({"air": {"model": "uvlm"}}, cfg)  # aero's only model
    cfg = with_uvlm_flags(cfg, args)
    for dest, flag in (("uv_steps", "--steps-per-cycle"), ("uv_modes", "--uvlm-modes")):
        if getattr(args, dest) is not None:
            raise ParameterError(
                flag, getattr(args, dest), "not on aero (a rigid fixed wing: no modes, no "
                "cycle; --time-step)"
            )  # fmt: skip
    fmt = _check_outputs(cfg, args)
    alpha = args.angle_of_attack
    res = fixed_wing(cfg, angle_of_attack=alpha, start=args.start, chords=args.chords)
    s = dict(res.summary)
    data = s | {
        "times_s": res.times.tolist(),
        "lift_N": res.lift.tolist(),
        "drag_N": res.drag.tolist(),
        "side_force_N": res.side_force.tolist(),
        "lift_coefficient_history": (res.lift / res.dynamic_pressure_area).tolist(),
        "moment_root_le_Nm": res.moment.tolist(),
    }
    pairs = [
        ("air model / start", f"uvlm / {s['start']}"),
        ("angle of attack [deg]", s["angle_of_attack_deg"]),
        ("aspect ratio l^2 / S [-]", s["aspect_ratio"]),
        ("mesh (chord x span) / wake", f"{s['chordwise_panels']} x {s['spanwise_panels']} / "
         f"{s['wake']} ({s['wake_rings']} rings)"),
        ("time step [s] / steps / travel [chords]",
         f"{s['time_step_s']:.6g} / {s['steps']} / {s['travel_chords']:.4g}"),
        ("lift coefficient C_L (planform area) [-]", s["lift_coefficient"]),
        ("  Kutta-Joukowski C_L [-]", s["lift_coefficient_kutta_joukowski"]),
        ("lift [N]", s["lift"]),
        ("drag coefficient C_D [-] / drag [N]",
         f"{s['drag_coefficient']:.6g} / {s['drag']:.6g}"),
        ("side force [N]", s["side_force"]),
        ("pitching moment C_m about the root LE (nose up) [-]",
         s["pitching_moment_coefficient_root_le"]),
    ]  # fmt: skip
    text = format_pairs(pairs)
    return data, text + _write_outputs(res, args, fmt, data)


def _check_outputs(cfg: Config, args: argparse.Namespace) -> str | None:
    """Refuse the --plot / --out paths before any work (dragonwing.files.check_output)."""

    from .viz import check_plot_and_dataset

    inputs = (getattr(args, "config", None), cfg.plate.outline)
    return check_plot_and_dataset(args.plot, args.out, inputs, args.overwrite, "aero")


def _write_outputs(res, args: argparse.Namespace, fmt: str | None, data: dict) -> str:
    text = ""
    if args.plot:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        from ..viz.output import reserved_output
        from ..viz.wake import plot_wake

        with reserved_output(args.plot) as tmp:
            ax = plot_wake(res.history)
            try:
                ax.figure.savefig(tmp, format=fmt, dpi=150)
            finally:
                plt.close(ax.figure)
        data["plot_file"] = args.plot
        text += f"\n\nplot written to {args.plot}"
    if args.out:
        from .viz import write_dataset

        write_dataset(res, args.out, data)
        text += f"\n{'' if text else chr(10)}histories and wake written to {args.out}"
    return text


def cmd_lift_uvlm(cfg: Config, args: argparse.Namespace, res=None) -> tuple[dict, str]:
    """``lift --air-model uvlm``: the impact with the vortex lattice, beside Eq. 31
    (``res``: its :class:`~dragonwing.aero.uvlm.cases.Impact`, when already run)."""
    from ..api import uvlm_lift

    res = uvlm_lift(cfg) if res is None else res
    s = dict(res.summary)
    data = s | {
        "times_s": res.times.tolist(),
        "lift_N": res.lift.tolist(),
        "lift_eq31_N": res.lift_eq31.tolist(),
    }
    pairs = [
        ("air model", "uvlm (the deforming wing) beside Eq. 31 on the same response"),
        ("mesh (chord x span) / wake", f"{s['chordwise_panels']} x {s['spanwise_panels']} / "
         f"{s['wake']} ({s['wake_rings']} rings)"),
        ("time step [s] / steps", f"{s['time_step_s']:.6g} / {s['steps']}"),
        ("modes moving the panels (0: the first)", ", ".join(str(k) for k in s["modes"])),
        ("peak lift, UVLM [N] (at [s])",
         f"{s['lift_peak_N']:.6g} ({s['time_of_lift_peak_s']:.6g})"),
        ("peak lift, Eq. 31 [N] (at [s])",
         f"{s['lift_peak_eq31_N']:.6g} ({s['time_of_lift_peak_eq31_s']:.6g})"),
        ("peak ratio UVLM / Eq. 31 [-]", s["peak_ratio_uvlm_to_eq31"]),
        ("rms difference / rms of Eq. 31 [-]", s["rms_difference_to_eq31_rms"]),
        ("impulse of the initial velocity's start [N s]", s["initial_impulse_N_s"]),
        ("reduced frequency of mode 1, omega c / 2U [-]", s["reduced_frequency_mode1"]),
        ("  |C(k)| Theodorsen [-]", s["theodorsen_abs_mode1"]),
        ("aspect ratio / Helmbold slope over 2 pi [-]",
         f"{s['aspect_ratio']:.4g} / {s['helmbold_over_2pi']:.4g}"),
    ]  # fmt: skip
    return data, format_pairs(pairs)


#: The ``aero`` subcommand, registered in :mod:`dragonwing.cli.app`.
COMMANDS = (
    Command(
        "aero",
        cmd_aero,
        "a fixed wing in the stream with the vortex lattice: C_L, lift, drag (docs/uvlm.md)",
        PLATE,
        _aero_arguments,
        # a rigid wing: no modes, no response; the lattice's impact keys are refused
        reads=FIXED_WING_READS,
    ),
)
