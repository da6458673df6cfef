"""The ``reproduce`` subcommand: the paper's tables and figures with a report."""

from __future__ import annotations

import argparse
import sys

from ..params import Config
from .flags import DISCRETISATION, LIFT, WINDOW
from .format import format_table
from .spec import Command


class EarlyRenderer:
    """The render server of ``reproduce``, forked by :func:`dragonwing.cli.app.main` as soon
    as the arguments are parsed: before the CLI imports SciPy and the model, so that the
    server imports matplotlib on the second core while this process imports and computes
    (see :mod:`dragonwing.paper._render`). :meth:`take` hands it to the command;
    :meth:`stop` stops one the command did not take (the configuration was refused)."""

    def __init__(self) -> None:
        self.renderer = None

    def start(self, args: argparse.Namespace) -> None:
        from ..paper import _render

        def say(msg: str) -> None:
            print(msg, file=sys.stderr)

        self.renderer = _render.Renderer(_render.default_workers(), say)
        self.renderer.start()

    def take(self):
        """The started renderer (None if none), no longer this object's to stop."""
        renderer, self.renderer = self.renderer, None
        return renderer

    def stop(self) -> None:
        renderer, self.renderer = self.renderer, None
        if renderer is not None:
            renderer.cancel()


def cmd_reproduce(cfg: Config, args: argparse.Namespace) -> tuple[dict, str]:
    from ..model import resolve_window
    from ..paper.report import reproduce

    # the output folder rule (dragonwing.files.check_output) is applied by reproduce,
    # before any work: an existing folder only with --overwrite
    res = reproduce(
        args.out, resolve_window(cfg), overwrite=args.overwrite, inputs=(args.config,),
        key="--out", renderer=cmd_reproduce.early.take(),
    )  # fmt: skip
    data = {
        "out_dir": str(res.out_dir),
        "files": [str(p) for p in res.files],
        "seconds": res.seconds,
        "cpu_seconds": res.cpu_seconds,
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


cmd_reproduce.early = EarlyRenderer()  # started by cli.app.main (type: ignore)


def _reproduce_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--out", default="dragonwing-results",
        help="output folder, created in an existing folder (default: %(default)s)",
    )  # fmt: skip
    p.add_argument(
        "--overwrite", action="store_true",
        help="write into an existing output folder: the files reproduce writes are "
        "replaced, every other file there is left alone",
    )  # fmt: skip


COMMANDS = (
    Command(
        "reproduce",
        cmd_reproduce,
        "regenerate the paper's Tables 1-2 and Figs. 7-15 with a report",
        # the paper's cases fix p0 and v_l, and exclude the weight and w_l
        (*DISCRETISATION, "t0", *WINDOW, *LIFT),
        _reproduce_arguments,
        # its cells set p0 and v_l; the rest is read (or refused by name: the weight, w_l);
        # [uvlm] by the report's vortex-lattice section, but for the flapping keys
        reads=(
            "*",
            "!load.pressure",
            "!initial.velocity_gradient",
            "!flapping",
            "!uvlm.cycles",
            "!uvlm.coupling_tolerance",
            "!air.inflow_angle",
        ),
    ),
)
