"""Subcommands that draw the wing: ``animate``, ``explore``; and the figure of ``modes --plot``.

Every picture command (``modes --plot``, ``frf --plot``, ``convergence --plot``, ``animate
--out``, ``explore --out``) checks its output with :func:`check_picture_output` before any
work: the folder must exist, an existing file is refused unless ``--overwrite``, and the
output may not be one of the run's input files (:func:`dragonwing.files.check_output`).
The file is then written whole or not at all (:func:`dragonwing.viz.output.reserved_output`).
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

from ..errors import ParameterError
from ..files import check_output
from ..params import Config
from ..params.config import flap_reads
from ..viz.output import reserved_output
from .flags import DAMPING, DISCRETISATION, DISTRIBUTION, LIFT, LOAD, PLATE, PULSE, WINDOW
from .format import format_pairs
from .spec import Command, lift_reads

__all__ = [
    "COMMANDS",
    "FIGURE_FORMATS",
    "add_overwrite_argument",
    "check_figure_path",
    "check_picture_output",
    "write_figure",
    "write_mode_plot",
]

#: Figure formats of ``--plot`` by extension.
FIGURE_FORMATS = {".png": "png", ".pdf": "pdf", ".svg": "svg"}


def check_figure_path(path: str, flag: str = "--plot") -> str:
    """The matplotlib format of a figure path, by extension; refuses the others."""
    suffix = Path(path).suffix.lower()
    if suffix not in FIGURE_FORMATS:
        raise ParameterError(flag, path, "a file ending in .png, .pdf or .svg")
    return FIGURE_FORMATS[suffix]


def add_overwrite_argument(p: argparse.ArgumentParser) -> None:
    """The ``--overwrite`` flag of a command that writes a named output file."""
    p.add_argument("--overwrite", action="store_true", help="replace an existing output file")


def check_picture_output(flag: str, path: str, cfg: Config, args: argparse.Namespace) -> str:
    """Check an output path before any work (:func:`dragonwing.files.check_output`).

    The folder must exist, an existing file is refused unless ``--overwrite``, and the path
    may not be the ``--config`` file, the outline or the load file of ``cfg``.
    """
    inputs = (getattr(args, "config", None), cfg.plate.outline, cfg.pulse.file or None)
    check_output(flag, path, overwrite=bool(getattr(args, "overwrite", False)), inputs=inputs)
    return path


def check_plot_and_dataset(
    plot: str | None, out: str | None, inputs: tuple, overwrite: bool, command: str
) -> str | None:
    """Check ``--plot FILE`` and ``--out FILE.nc`` before any work: the figure's format
    from its extension, :func:`dragonwing.files.check_output` for both (neither may be one
    of ``inputs``, nor ``--out`` the plot), xarray installed for ``--out``. Returns the
    plot's format (None without ``--plot``)."""
    fmt = None
    if plot:
        fmt = check_figure_path(plot)
        check_output("--plot", plot, overwrite=overwrite, inputs=inputs)
    if out:
        if not out.endswith(".nc"):
            raise ParameterError("--out", out, "a file ending in .nc (netCDF)")
        check_output("--out", out, overwrite=overwrite, inputs=(*inputs, plot))
        from ..errors import require

        require("xarray", "study", f"{command} --out")
    return fmt


def write_dataset(result, path: str, data: dict) -> None:
    """Write ``result.to_xarray()`` to the netCDF file ``path`` (``--out``, checked by
    :func:`check_plot_and_dataset`) and record it as ``data["out_file"]``."""
    from ..studies.runner import write_netcdf

    write_netcdf(result.to_xarray(), path)
    data["out_file"] = path


def write_figure(fig, path: str, dpi: int = 110, flag: str = "--plot", **savefig) -> None:
    """Save a matplotlib figure to ``path`` in the format of its extension, whole or not
    at all, and close the figure."""
    import matplotlib.pyplot as plt

    fmt = check_figure_path(path, flag)
    try:
        with reserved_output(path) as tmp:
            fig.savefig(tmp, format=fmt, dpi=dpi, **savefig)
    finally:
        plt.close(fig)


def write_mode_plot(modes, count: int, path: str) -> str:
    """Draw the first ``count`` mode shapes into ``path`` (PNG/PDF/SVG); a line for the output.

    The caller checks the path first (:func:`check_picture_output`), before the modes
    are solved.
    """
    fmt = check_figure_path(path)
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from ..viz import plot_mode_shapes

    with reserved_output(path) as tmp:  # an unwritable path fails before the drawing
        axes = plot_mode_shapes(modes, count)
        fig = axes[0].figure
        try:
            fig.savefig(tmp, format=fmt, dpi=150)
        finally:
            plt.close(fig)
    return f"mode shapes written to {path}"


def _animate_flap(cfg: Config, args: argparse.Namespace) -> tuple[dict, str]:
    """``animate --flap``: the flapping, deforming wing in 3-D over one periodic cycle."""
    from ..viz.animate import check_animation_path, playback_fps
    from ..viz.flapping import flap_frames, write_flap_animation
    from .flapflags import flapping_config

    cfg = flapping_config(cfg, args)
    check_animation_path(args.out)
    inputs = (getattr(args, "config", None), cfg.plate.outline, cfg.flapping.file)
    check_output("--out", args.out, overwrite=bool(args.overwrite), inputs=inputs)
    fps = 12.0 if args.fps is None else args.fps
    frames_n = 48 if args.frames is None else args.frames
    if args.frames is None and cfg.air.model == "uvlm":  # a frame per march step at most
        frames_n = min(frames_n, cfg.uvlm.steps_per_cycle)
    start = time.perf_counter()
    with reserved_output(args.out) as tmp:  # an unwritable --out fails now, not after the work
        frames = flap_frames(cfg, frames_n)
        write_flap_animation(frames, tmp, fps)
    data = {
        "out": str(args.out),
        "frames": int(frames.times.size),
        "fps": fps,
        "playback_fps": playback_fps(args.out, fps),
        "exaggeration": frames.exaggeration,
        "max_abs_deflection_m": float(abs(frames.deflection).max()),
        "seconds": time.perf_counter() - start,
        "warnings": list(frames.warnings),
        "wake_frames": len(frames.wakes),
    }
    pairs = [
        ("written", str(args.out)),
        (
            "frames over one cycle / fps (as played)",
            f"{data['frames']} / {data['playback_fps']:.4g}",
        ),
        ("deflection drawn x", f"{frames.exaggeration:g}"),
        ("frames with the lattice's wake", data["wake_frames"]),
        ("max |w| on the drawn frames [m]", data["max_abs_deflection_m"]),
        ("time taken [s]", f"{data['seconds']:.1f}"),
    ]
    return data, format_pairs(pairs)


def cmd_animate(cfg: Config, args: argparse.Namespace) -> tuple[dict, str]:
    from ..model import build_modes
    from ..viz.animate import animation_frames, check_animation_path, playback_fps, write_animation

    if getattr(args, "flap_cycle", False):
        return _animate_flap(cfg, args)
    from .flapflags import refuse_flapping_flags

    refuse_flapping_flags(args)
    args.frames = 200 if args.frames is None else args.frames
    args.fps = 25.0 if args.fps is None else args.fps
    check_animation_path(args.out)
    check_picture_output("--out", args.out, cfg, args)
    start = time.perf_counter()
    with reserved_output(args.out) as tmp:  # an unwritable --out fails now, not after the work
        frames = animation_frames(cfg, args.frames)
        system = build_modes(cfg.plate, cfg.discretisation).system
        write_animation(frames, system, tmp, args.fps, progress=not args.json)
    seconds = time.perf_counter() - start
    data = {
        "out": str(args.out),
        "frames": int(frames.times.size),
        "fps": args.fps,
        "playback_fps": playback_fps(args.out, args.fps),  # GIF: whole centiseconds a frame
        "exaggeration": frames.exaggeration,
        "window_end_s": frames.window_end,
        "max_abs_deflection_m": float(abs(frames.deflection).max()),
        "seconds": seconds,
    }
    pairs = [
        ("written", str(args.out)),
        ("frames / fps (as played)", f"{data['frames']} / {data['playback_fps']:.4g}"),
        ("window [s]", f"0 .. {frames.window_end:g}"),
        ("surface exaggeration [-]", f"{frames.exaggeration:g}"),
        ("max |w| on the drawn frames [m]", data["max_abs_deflection_m"]),
        ("time taken [s]", f"{seconds:.1f}"),
    ]
    return data, format_pairs(pairs)


def cmd_explore(cfg: Config, args: argparse.Namespace) -> tuple[dict, str]:
    from ..viz.explorer import check_explorer_path, write_explorer

    check_explorer_path(args.out)
    check_picture_output("--out", args.out, cfg, args)
    with reserved_output(args.out) as tmp:  # an unwritable --out fails now, not after the work
        write_explorer(cfg, tmp)
    path = Path(args.out)
    data = {"out": str(path), "bytes": path.stat().st_size}
    return data, format_pairs([("written", str(path)), ("size [bytes]", data["bytes"])])


def _animate_arguments(p: argparse.ArgumentParser) -> None:
    from .flapflags import add_flapping_arguments

    p.add_argument("--out", required=True, metavar="FILE", help="output FILE.gif or FILE.mp4")
    p.add_argument("--frames", type=int, default=None,
                   help="number of frames (default 200; --flap: 48 over one cycle)")  # fmt: skip
    p.add_argument("--fps", type=float, default=None,
                   help="frames per second (default 25; --flap: 12)")  # fmt: skip
    p.add_argument("--flap", action="store_true", dest="flap_cycle",
                   help="the flapping, deforming wing in 3-D over one periodic cycle of "
                        "`dragonwing flap` (its flapping flags apply)")  # fmt: skip
    add_flapping_arguments(p)
    add_overwrite_argument(p)


def _explore_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--out", default="explorer.html", metavar="FILE", help="output HTML page")
    add_overwrite_argument(p)


#: The subcommands of this group (``animate``, ``explore``).
COMMANDS = (
    Command(
        "animate",
        cmd_animate,
        "animation of the deforming wing with the tip deflection and L(t) (GIF or MP4)",
        DISCRETISATION + LOAD + WINDOW + LIFT + PLATE + DAMPING + PULSE + DISTRIBUTION,
        _animate_arguments,
        reads=lambda cfg, args: flap_reads(cfg) if args.flap_cycle else lift_reads(cfg, uvlm=False),
    ),
    Command(
        "explore",
        cmd_explore,
        "one self-contained HTML page: sliders, tip deflection and L(t) computed in the browser",
        DISCRETISATION + LOAD + WINDOW + LIFT + PLATE + DAMPING + DISTRIBUTION,
        _explore_arguments,
        reads=lambda cfg, args: (*lift_reads(cfg, uvlm=False), "!pulse", "pulse.shape"),
    ),
)
