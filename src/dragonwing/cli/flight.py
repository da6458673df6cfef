"""Subcommand of flapping flight: ``flap`` (docs/flight.md)."""

from __future__ import annotations

import argparse

from ..params import Config
from ..params.config import flap_reads
from .flags import DAMPING, DISCRETISATION, PLATE
from .flapflags import (
    FLAP_FLAGS,
    _with_flags,
    add_flapping_arguments,
    flapping_config,
    refuse_flapping_flags,
)
from .format import format_pairs
from .spec import Command

__all__ = [
    "COMMANDS",
    "FLAP_FLAGS",
    "add_flapping_arguments",
    "flapping_config",
    "refuse_flapping_flags",
]


def _arguments(p: argparse.ArgumentParser) -> None:
    add_flapping_arguments(p)
    p.add_argument(
        "--plot", metavar="FILE", help="tip deflection and lift over a cycle; with the "
        "vortex lattice the wing and its final wake in 3-D beside them (PNG/PDF/SVG)"
    )  # fmt: skip
    p.add_argument(
        "--out", metavar="FILE.nc", help="the cycle's time series; with the vortex lattice "
        "its force, moment, power, pressure and final wake (netCDF)"
    )  # fmt: skip
    p.add_argument("--overwrite", action="store_true", help="replace existing --plot / --out files")
    p.add_argument(
        "--list", action="store_true", help="list the kinematics presets with their sources"
    )


def _plot(res, path: str, fmt: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from ..viz.output import reserved_output

    with reserved_output(path) as tmp:
        if res.uvlm is None:
            fig, (a1, a2) = plt.subplots(2, 1, figsize=(6.4, 6.0), sharex=True)
        else:  # the lattice's wing and final wake beside the histories
            from ..viz.wake import plot_wake

            fig = plt.figure(figsize=(12.0, 6.0))
            gs = fig.add_gridspec(2, 2, width_ratios=[1, 1.25])
            a1 = fig.add_subplot(gs[0, 0])
            a2 = fig.add_subplot(gs[1, 0], sharex=a1)
            plot_wake(res.uvlm, ax=fig.add_subplot(gs[:, 1], projection="3d"), frame="body",
                      title=f"wing and wake at the cycle's end "
                      f"({res.uvlm.wake_gamma.size} wake rings)")  # fmt: skip
        try:
            phase = res.times * res.summary["frequency_hz"]
            a1.plot(phase, res.tip_deflection * 1e3, label="in air")
            a1.plot(phase, res.tip_deflection_vacuum * 1e3, "--", label="vacuum")
            a1.set_ylabel("tip deflection w(l, mid-chord) [mm]")
            a1.legend()
            a2.plot(phase, res.lift * 1e3, label="flexible")
            if res.lift_rigid is not None:  # None: flapping.rigid_reference = false
                a2.plot(phase, res.lift_rigid * 1e3, "--", label="rigid")
            a2.set_ylabel("lift [mN]")
            a2.set_xlabel("t f [-]")
            a2.legend()
            if res.uvlm is None:
                fig.tight_layout()
            else:
                fig.subplots_adjust(left=0.07, right=0.97, bottom=0.09, top=0.93, wspace=0.1)
            fig.savefig(tmp, format=fmt, dpi=150)
        finally:
            plt.close(fig)


def _list_presets() -> tuple[dict, str]:
    from ..flight.presets import KINEMATICS_PRESETS

    lines = []
    for name, p in KINEMATICS_PRESETS.items():
        lines.append(f"{name}: {p['description']} ({p['reference']}; wing: --preset {p['plate']})")
        lines += [f"  {k} = {v:g}: {src}" for k, (v, src) in p["keys"].items()]
    lines.append(
        '\nUse one with [flapping] preset = "NAME" or --kinematics NAME; a flapping key '
        "given with a value other than its default overrides the preset's (docs/flight.md)."
    )
    data = {
        name: {**{k: p[k] for k in ("description", "reference", "plate")},
               "keys": {k: {"value": v, "source": src} for k, (v, src) in p["keys"].items()}}
        for name, p in KINEMATICS_PRESETS.items()
    }  # fmt: skip
    return {"kinematics_presets": data}, "\n".join(lines)


def _r(value) -> str:
    """A rigid wing's number, or why there is none (``flapping.rigid_reference = false``)."""
    return "not run (rigid_reference = false)" if value is None else f"{value:.6g}"


def cmd_flap(cfg: Config, args: argparse.Namespace) -> tuple[dict, str]:
    from ..api import flap

    if getattr(args, "list", False):
        return _list_presets()
    cfg = _with_flags(cfg, args)
    inputs = (getattr(args, "config", None), cfg.flapping.file, cfg.plate.outline)
    from .viz import check_plot_and_dataset, write_dataset

    fmt = check_plot_and_dataset(args.plot, args.out, inputs, args.overwrite, "flap")
    res = flap(cfg)
    data = dict(res.summary)
    s = data
    pairs = [
        ("frequency [Hz]", s["frequency_hz"]),
        ("kinematics preset", s["kinematics_preset"] or "none"),
        ("air model", s["air_model"] + (" (rigid wing)" if s["rigid"] else "")),
        ("first natural frequency [Hz]", s["first_natural_frequency_hz"]),
        ("harmonics / passes", f"{s['harmonics']} / {s['iterations']}"),
        ("max tip deflection [m] (air | vacuum)",
         f"{s['max_tip_deflection']:.6g} | {s['max_tip_deflection_vacuum']:.6g}"),
        ("max tip twist [deg]", s["max_tip_twist_deg"]),
        ("mean lift [N] (flexible | rigid)", f"{s['mean_lift']:.6g} | {_r(s['mean_lift_rigid'])}"),
        ("peak lift [N]", s["peak_lift"]),
        ("mean thrust [N] (flexible | rigid)",
         f"{s['mean_thrust']:.6g} | {_r(s['mean_thrust_rigid'])}"),
        ("mean aerodynamic power [W]", s["mean_aerodynamic_power"]),
        ("peak inertial power [W]", s["peak_inertial_power"]),
        ("power of the loads on the deflection [W] (inertial | air)",
         f"{s['deflection_load_power']:.6g} ({s['deflection_inertial_power']:.6g} | "
         f"{s['deflection_air_power']:.6g})"),
        ("  = damping + rotating-frame return [W]",
         f"{s['damping_power']:.6g} + {s['parametric_power']:.6g}"),
        ("energy balance residual of the cycle [-]", s["energy_balance_residual"]),
    ]  # fmt: skip
    if s["air_model"] == "uvlm":  # the marched cycles (flight/uvlm.py)
        u = s["uvlm"]
        pairs += [
            ("UVLM cycles / steps per cycle", f"{u['cycles']} / {u['steps_per_cycle']}"),
            ("mean lift per cycle [N]", " ".join(f"{v:.6g}" for v in s["cycle_mean_lift"])),
            ("coupling passes per step (mean | max)",
             f"{u['coupling_passes_mean']:.3g} | {u['coupling_passes_max']}"),
            ("coupled energy residual [-]", u["coupled_energy_residual"]),
        ]  # fmt: skip
    text = format_pairs(pairs)
    if args.plot:
        _plot(res, args.plot, fmt)
        data["plot_file"] = args.plot
        text += f"\n\nplot written to {args.plot}"
    if args.out:
        write_dataset(res, args.out, data)
        text += f"\ntime series written to {args.out}"
    return data, text


#: The ``flap`` subcommand, registered in :mod:`dragonwing.cli.app`.
COMMANDS = (
    Command(
        "flap",
        cmd_flap,
        "flapping flight: the periodic cycle of the elastic wing (lift, thrust, power)",
        (*PLATE, *DISCRETISATION, *DAMPING),
        _arguments,
        reads=lambda cfg, args: flap_reads(cfg),
    ),
)
