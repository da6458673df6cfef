"""The flapping flags (``dragonwing flap``, ``dragonwing animate --flap``): docs/flight.md."""

from __future__ import annotations

import argparse

from ..errors import ParameterError
from ..params import Config
from .flags import _bool

__all__ = ["FLAP_FLAGS", "add_flapping_arguments", "flapping_config", "refuse_flapping_flags"]

#: flap's own flags: dest -> (flag, type, (section, key), help).
FLAP_FLAGS: dict[str, tuple[str, type, tuple[str, str], str]] = {
    "fl_frequency": ("--frequency", float, ("flapping", "frequency"), "flapping frequency [Hz]"),
    "fl_stroke_amplitude": ("--stroke-amplitude", float, ("flapping", "stroke_amplitude"),
                            "stroke amplitude [deg]"),
    "fl_stroke_phase": ("--stroke-phase", float, ("flapping", "stroke_phase"), "[deg]"),
    "fl_deviation_amplitude": ("--deviation-amplitude", float,
                               ("flapping", "deviation_amplitude"), "at 2 f [deg]"),
    "fl_deviation_phase": ("--deviation-phase", float, ("flapping", "deviation_phase"), "[deg]"),
    "fl_pitch_mean": ("--pitch-mean", float, ("flapping", "pitch_mean"), "[deg] (90: face-on)"),
    "fl_pitch_amplitude": ("--pitch-amplitude", float, ("flapping", "pitch_amplitude"), "[deg]"),
    "fl_pitch_phase": ("--pitch-phase", float, ("flapping", "pitch_phase"), "[deg]"),
    "fl_pitch_axis": ("--pitch-axis", float, ("flapping", "pitch_axis"),
                      "pitch axis, fraction of the local chord from the leading edge"),
    "fl_stroke_plane_angle": ("--stroke-plane-angle", float,
                              ("flapping", "stroke_plane_angle"), "[deg] (0: horizontal)"),
    "fl_root_offset": ("--root-offset", float, ("flapping", "root_offset"),
                       "stroke axis to wing root [m]"),
    "fl_rigid": ("--rigid", _bool, ("flapping", "rigid"), "rigid wing (true/false)"),
    "fl_rigid_reference": ("--rigid-reference", _bool, ("flapping", "rigid_reference"),
                           "also the rigid wing beside the elastic one (true/false)"),
    "fl_rotating": ("--rotating-frame-terms", _bool, ("flapping", "rotating_frame_terms"),
                    "centrifugal softening and spin stiffening (true/false)"),
    "fl_forward": ("--forward-flight", _bool, ("flapping", "forward_flight"),
                   "free stream of --u0 at --inflow-angle (true/false)"),
    "fl_harmonics": ("--harmonics", int, ("flapping", "harmonics"), "harmonics of the solution"),
    "fl_file": ("--kinematics-file", str, ("flapping", "file"),
                "CSV of one cycle: t or phase, stroke, deviation, pitch [deg]"),
    "fl_file_harmonics": ("--file-harmonics", int, ("flapping", "file_harmonics"),
                          "harmonics fitted to the kinematics file"),
    "fl_strips": ("--strips", int, ("flapping", "strips"), "blade-element strips"),
    "fl_preset": ("--kinematics", str, ("flapping", "preset"),
                  "kinematics preset (--list shows them); other flapping flags override it"),
    "fl_air_model": ("--air-model", str, ("air", "model"), "none, quasi-steady, uvlm"),
    "fl_inflow_angle": ("--inflow-angle", float, ("air", "inflow_angle"),
                        "body angle of attack [deg] (forward flight)"),
    "fl_air_density": ("--air-density", float, ("air", "density"), "air density [kg/m^3]"),
    "fl_added_mass": ("--added-mass", str, ("air", "added_mass"),
                      "added mass: none (the air model's own), strip (docs/air.md)"),
    "fl_rotational_rate": ("--rotational-rate", str, ("air", "rotational_rate"),
                           "pitch rate of the rotational force: rigid, local (docs/flight.md)"),
    "fl_u0": ("--u0", float, ("air", "inflow_speed"), "free-stream speed [m/s] (forward flight)"),
    # the vortex lattice on the flapping wing (--air-model uvlm; docs/uvlm.md)
    "fl_uv_chordwise": ("--chordwise-panels", int, ("uvlm", "chordwise_panels"),
                        "UVLM panels along the chord"),
    "fl_uv_spanwise": ("--spanwise-panels", int, ("uvlm", "spanwise_panels"),
                       "UVLM panels along the span"),
    "fl_uv_steps": ("--steps-per-cycle", int, ("uvlm", "steps_per_cycle"),
                    "UVLM steps per flapping cycle"),
    "fl_uv_time_step": ("--time-step", float, ("uvlm", "time_step"),
                        "UVLM time step [s] (a whole fraction of the period)"),
    "fl_uv_cycles": ("--cycles", int, ("uvlm", "cycles"), "UVLM cycles (the last reported)"),
    "fl_uv_tolerance": ("--coupling-tolerance", float, ("uvlm", "coupling_tolerance"),
                        "UVLM coupling: relative change of eta ending a step"),
    "fl_uv_wake": ("--wake", str, ("uvlm", "wake"), "UVLM wake: free or prescribed"),
    "fl_uv_trailing": ("--trailing", str, ("uvlm", "trailing"),
                       "UVLM latest shed vortex: chord (U dt / 4) or relative (to the air)"),
    "fl_uv_wake_rows": ("--wake-rows", int, ("uvlm", "wake_rows"), "most UVLM wake rings per row"),
    "fl_uv_core": ("--core-radius", float, ("uvlm", "core_radius"),
                   "UVLM vortex core radius / mean chord [-]"),
}  # fmt: skip


def add_flapping_arguments(p: argparse.ArgumentParser) -> None:
    """The flapping flags (:data:`FLAP_FLAGS`), for ``flap`` and ``animate --flap``."""
    g = p.add_argument_group("flapping")
    for dest, (flag, kind, _, text) in FLAP_FLAGS.items():
        if flag in p._option_string_actions:  # the command has it already (animate: --u0)
            continue
        metavar = flag.lstrip("-").upper().replace("-", "_")
        g.add_argument(flag, dest=dest, type=kind, help=text, metavar=metavar)


def refuse_flapping_flags(args: argparse.Namespace) -> None:
    """``animate`` without ``--flap``: a flapping flag would take no effect, refused."""
    for dest, (flag, *_rest) in FLAP_FLAGS.items():
        if getattr(args, dest, None) is not None:
            raise ParameterError(flag, getattr(args, dest), "used with --flap only")


def _with_flags(cfg: Config, args: argparse.Namespace) -> Config:
    updates: dict[str, dict] = {}
    for dest, (_, _, (section, key), _) in FLAP_FLAGS.items():
        value = getattr(args, dest, None)
        if value is not None:
            updates.setdefault(section, {})[key] = value
    return Config.from_dict(updates, cfg) if updates else cfg


def flapping_config(cfg: Config, args: argparse.Namespace) -> Config:
    """The configuration with the flapping flags applied."""
    return _with_flags(cfg, args)
