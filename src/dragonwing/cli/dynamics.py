"""Subcommands of the response and the lift: ``impulse``, ``lift``."""

from __future__ import annotations

import argparse

import numpy as np

from ..params import Config
from .flags import AIR, DAMPING, DISCRETISATION, DISTRIBUTION, LIFT, LOAD, PLATE, PULSE, WINDOW
from .format import format_pairs
from .spec import RESPONSE_READS, Command, lift_reads


def cmd_impulse(cfg: Config, args: argparse.Namespace) -> tuple[dict, str]:
    from ..api import respond

    r = respond(cfg)  # the API's wing and response, its warnings issued
    cfg, sol = r.config, r.solution  # resolved: a window or pulse given in periods of T1
    static_tip = r.static_tip_deflection
    data = {
        "max_tip_deflection_m": r.max_tip_deflection,
        "time_of_max_s": r.time_of_max,
        "static_tip_deflection_m": static_tip,
        "dynamic_amplification": r.max_tip_deflection / static_tip if static_tip != 0 else None,
        "period_s": r.period,
        "max_tip_velocity_m_s": float(np.max(r.tip_velocity)),
        "pulse_duration_s": cfg.load.duration,
        "window_end_s": cfg.time.end,
        "samples": cfg.time.samples,
    }
    data |= _load_keys(cfg, sol)
    file = cfg.pulse.shape == "file"
    pairs = [
        ("p0 [Pa]", cfg.load.pressure),
        ("v_l [1/s]", cfg.initial.velocity_gradient),
        ("pulse duration t0 [s]", cfg.load.duration),
    ]
    if file or cfg.distribution.kind not in ("paper", "uniform"):  # p0 is not the load
        pairs = [pair for pair in pairs if not pair[0].startswith("p0")]
    if file:  # the series sets its own end
        pairs = [pair for pair in pairs if not pair[0].startswith("pulse duration")]
    pairs += [
        ("window [s]", f"0 .. {cfg.time.end:g} ({cfg.time.samples} samples)"),
        ("first natural period T [s]", r.period),
        ("max tip deflection [m]", data["max_tip_deflection_m"]),
        ("time of max [s]", data["time_of_max_s"]),
        ("static tip deflection [m]", static_tip),
        ("max / static [-]", data["dynamic_amplification"]),
        ("max tip velocity [m/s]", data["max_tip_velocity_m_s"]),
    ]
    pairs += _load_pairs(data)
    if cfg.distribution.kind == "point":
        from ..model import point_stiffness

        k_, ei = point_stiffness(cfg)
        data |= {"point_stiffness_N_m": k_, "equivalent_EI_N_m2": ei}
        pairs += [("point stiffness F / w [N/m]", k_), ("equivalent EI F x^3/(3w) [N m^2]", ei)]
    return data, format_pairs(pairs)


def _load_keys(cfg: Config, sol) -> dict:
    """JSON keys of the load, pulse and damping (beyond the paper's)."""
    zeta = getattr(sol, "damping_ratio", None)
    return {
        "pulse_shape": cfg.pulse.shape,
        "load_end_s": float(sol.duration),
        "distribution": cfg.distribution.kind,
        "damping_ratio_min": float(zeta.min()) if zeta is not None else 0.0,
        "damping_ratio_max": float(zeta.max()) if zeta is not None else 0.0,
    }


def _load_pairs(data: dict) -> list[tuple[str, object]]:
    if (data["pulse_shape"], data["distribution"], data["damping_ratio_max"]) == (
        "rectangular", "paper", 0.0,
    ):  # fmt: skip
        return []
    zeta = f"{data['damping_ratio_min']:.4g} .. {data['damping_ratio_max']:.4g}"
    return [
        ("pulse / distribution", f"{data['pulse_shape']} / {data['distribution']}"),
        ("load ends at [s]", data["load_end_s"]),
        ("damping ratio zeta [-]", zeta),
    ]


def _lift_arguments(p: argparse.ArgumentParser) -> None:
    from .aero import uvlm_arguments

    uvlm_arguments(p, skip=("uv_u0", "uv_density"))  # lift has --u0, --air-density
    o = p.add_argument_group("outputs of --air-model uvlm")
    o.add_argument("--plot", metavar="FILE", help="the UVLM lift beside Eq. 31 over time and "
                   "the wing with its final wake in 3-D (PNG/PDF/SVG)")  # fmt: skip
    o.add_argument("--out", metavar="FILE.nc", help="the UVLM's histories, pressure, "
                   "circulation and final wake beside Eq. 31 (netCDF)")  # fmt: skip
    o.add_argument("--overwrite", action="store_true", help="replace existing --plot / --out")


def _check_lift_outputs(cfg: Config, args: argparse.Namespace) -> str | None:
    """Refuse --plot / --out before any work (dragonwing.files.check_output): only with
    the vortex lattice, the folder must exist, never an input, an existing file only with
    --overwrite. Returns the figure's format."""
    from ..errors import ParameterError

    plot, out = getattr(args, "plot", None), getattr(args, "out", None)
    if cfg.air.model != "uvlm":
        for flag, value in (("--plot", plot), ("--out", out)):
            if value is not None:
                raise ParameterError(
                    flag, value, "left out unless --air-model uvlm (the UVLM's picture and "
                    "file; the quasi-steady lift has neither)",
                )  # fmt: skip
        return None
    inputs = (getattr(args, "config", None), cfg.plate.outline, cfg.pulse.file or None)
    from .viz import check_plot_and_dataset

    return check_plot_and_dataset(plot, out, inputs, args.overwrite, "lift")


def _write_lift_outputs(res, args: argparse.Namespace, fmt: str | None, data: dict) -> str:
    """Write ``lift --air-model uvlm``'s --plot and --out, each whole or not at all."""
    text = ""
    if args.plot:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        from ..viz.output import reserved_output
        from ..viz.wake import plot_wake

        with reserved_output(args.plot) as tmp:
            fig = plt.figure(figsize=(12.0, 5.0))
            try:
                gs = fig.add_gridspec(1, 2, width_ratios=[1, 1.2])
                a = fig.add_subplot(gs[0, 0])
                t = res.times * 1e3
                a.plot(t[1:], res.lift[1:] * 1e6, label="UVLM (deforming wing, wake)")
                a.plot(t, res.lift_eq31 * 1e6, "--", label="Eq. 31 (quasi-steady)")
                a.axhline(0.0, color="0.7", lw=0.6)
                a.set_xlabel("t [ms]")
                a.set_ylabel("lift [$\\mu$N] (air force along -w)")
                a.set_title(f"peak ratio UVLM / Eq. 31 = "
                            f"{res.summary['peak_ratio_uvlm_to_eq31']:.3g}")  # fmt: skip
                a.legend(loc="upper center", bbox_to_anchor=(0.5, -0.12), ncol=2)
                plot_wake(res.history, ax=fig.add_subplot(gs[0, 1], projection="3d"))
                fig.subplots_adjust(left=0.07, right=0.97, bottom=0.2, top=0.9, wspace=0.12)
                fig.savefig(tmp, format=fmt, dpi=150)
            finally:
                plt.close(fig)
        data["plot_file"] = args.plot
        text += f"\n\nplot written to {args.plot}"
    if args.out:
        from .viz import write_dataset

        write_dataset(res, args.out, data)
        text += f"\n{'' if text else chr(10)}histories and wake written to {args.out}"
    return text


def cmd_lift(cfg: Config, args: argparse.Namespace) -> tuple[dict, str]:
    from ..api import lift
    from .aero import cmd_lift_uvlm, with_uvlm_flags

    cfg = with_uvlm_flags(cfg, args)
    fmt = _check_lift_outputs(cfg, args)
    if cfg.air.model == "uvlm":  # the vortex lattice beside Eq. 31 (docs/uvlm.md)
        if not (args.plot or args.out):
            return cmd_lift_uvlm(cfg, args)
        from ..api import uvlm_lift

        res = uvlm_lift(cfg)
        data, text = cmd_lift_uvlm(cfg, args, res)
        return data, text + _write_lift_outputs(res, args, fmt, data)
    res = lift(cfg)  # the API's wing, response and lift, its warnings issued
    cfg, r = res.config, res.result
    sol = res.solution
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
    data |= _load_keys(cfg, sol)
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
    return data, format_pairs(pairs + _load_pairs(data))


COMMANDS = (
    Command(
        "impulse",
        cmd_impulse,
        "response to the load: pulse shapes, sampled series, distributions, damping",
        DISCRETISATION + LOAD + WINDOW + PLATE + DAMPING + PULSE + DISTRIBUTION + AIR,
        reads=RESPONSE_READS,
    ),
    Command(
        "lift",
        cmd_lift,
        "quasi-steady lift L(t), L_s, L_m and the ratio xi (Eqs. 24-31)",
        DISCRETISATION + LOAD + WINDOW + LIFT + PLATE + DAMPING + PULSE + DISTRIBUTION + AIR,
        _lift_arguments,
        reads=lambda cfg, args: lift_reads(cfg),  # the Eq. 30 readings not with uvlm
    ),
)
