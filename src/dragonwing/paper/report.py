"""``dragonwing reproduce``: regenerate the paper's §5 with a report.

Writes into the output folder (default ``./dragonwing-results``)::

    report.md, report.html          side-by-side numbers, open points and decisions
    tables/table1.csv, table2.csv   p0,v_l,xi_paper,xi_model,rel_error
    tables/u0_fit.csv               the u0 study
    tables/t0_study.csv             the t0 study
    figures/fig07.png ... fig15.png, u0_fit.png, t0_study.png, table1.png, table2.png
    figures/modes.png               the plate's first six mode shapes
    figures/uvlm_lift.png           Eq. 31 against the vortex lattice (the impact)
    data/figNN.csv                  every plotted series
    data/uvlm_lift.csv              both lifts and Eq. 31's two terms on the lattice's steps
    config.toml                     the resolved configuration

Each file is written whole or not at all (temporary file, then rename); other
files in the folder are left alone. While a run writes, the folder holds a file
``INCOMPLETE`` (what it means, and when the run started); it is removed only when
every file has been written, so an interrupted run (Ctrl-C, a kill, a full disk)
leaves the folder clearly marked.
"""

from __future__ import annotations

import base64
import importlib
import itertools
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from .._version import __version__
from ..aero.lift import compute_lift
from ..config import dumps, write_atomic
from ..errors import ParameterError
from ..files import check_output, same_file
from ..model import build_modes, impulse_solution
from ..params import Config
from ..threads import blas_threads
from . import (
    PAPER_CELLS,
    T0_CLAIM_RATIO,
    _render,
    case,
    modeshapes,
    t0_study,
    table1,
    table2,
    u0_fit,
    uvlm_lift,
)

__all__ = ["FIGURES", "INCOMPLETE", "OUTPUTS", "ReproduceResult", "reproduce"]

#: Paper figure number -> module.
FIGURES = {n: f"fig{n:02d}" for n in range(7, 16)}


@dataclass(frozen=True)
class ReproduceResult:
    """What ``reproduce`` wrote and the headline numbers.

    Attributes
    ----------
    out_dir : Path
    files : tuple of Path
        Every file written.
    summary : dict
        Machine-readable headline numbers (JSON-able).
    seconds : dict
        Wall time of each stage [s].
    cpu_seconds : dict
        CPU time (user + system) [s]: of this process in each stage (the keys of
        ``seconds``), ``"this process"`` in all (the imports before the call excluded),
        and ``"render processes"``, the render server and its renderers (None where the
        platform does not tell).
    """

    out_dir: Path
    files: tuple[Path, ...]
    summary: dict
    seconds: dict
    cpu_seconds: dict = field(default_factory=dict)


#: Resolution of the report's figures [dots per inch] (see :mod:`._render`).
DPI = _render.DPI
_png = _render.png


def _md_table(headers, rows) -> str:
    out = ["| " + " | ".join(headers) + " |", "|" + "---|" * len(headers)]
    out += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return "\n".join(out)


#: Style of report.html.
_STYLE = (
    "body{font-family:sans-serif;max-width:60em;margin:2em auto;line-height:1.4}"
    "table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #aaa;"
    "padding:2px 8px;text-align:right}img{max-width:100%}code{background:#eee}"
    "figure{margin:1em 0}figcaption{font-size:0.9em;color:#444}"
)


def _to_html(markdown: str, images: dict[str, bytes]) -> str:
    """report.md as one self-contained HTML page (markdown-it-py, CommonMark with tables).

    Every image whose path is a key of ``images`` is inlined as a PNG data URI; an image
    alone in its paragraph becomes a ``<figure>`` with its alt text as the caption.
    """
    return _html_page(markdown)(images)


def _html_page(markdown: str) -> Callable[[dict[str, bytes]], str]:
    """:func:`_to_html` in two steps: the text is parsed now (while the figures are still
    rendering), the page is made by the returned function once the images exist."""
    from markdown_it import MarkdownIt
    from markdown_it.common.utils import escapeHtml

    md = MarkdownIt("commonmark", {"html": False}).enable("table")
    tokens = md.parse(markdown)
    figures = set()
    for k in range(len(tokens) - 2):
        inline = tokens[k + 1]
        if (
            tokens[k].type == "paragraph_open"
            and inline.type == "inline"
            and inline.children
            and len(inline.children) == 1
            and inline.children[0].type == "image"
        ):
            tokens[k].tag = tokens[k + 2].tag = "figure"
            figures.add(id(inline.children[0]))

    inlined: dict[str, bytes] = {}  # the images of the page being made

    def image(renderer, tokens, idx, options, env):
        token = tokens[idx]
        alt = renderer.renderInlineAsText(token.children or [], options, env)
        src = token.attrGet("src") or ""
        data = inlined.get(src)
        if data is not None:
            src = "data:image/png;base64," + base64.b64encode(data).decode()
        out = f'<img alt="{escapeHtml(alt)}" src="{escapeHtml(src)}">'
        if id(token) in figures:
            out += f"<figcaption>{escapeHtml(alt)}</figcaption>"
        return out

    md.add_render_rule("image", image)

    def page(images: dict[str, bytes]) -> str:
        inlined.clear()
        inlined.update(images)
        body = md.renderer.render(tokens, md.options, {})
        return (
            "<!DOCTYPE html>\n<html><head><meta charset='utf-8'><title>dragonwing reproduction"
            f"</title><style>{_STYLE}</style></head><body>\n" + body + "</body></html>\n"
        )

    return page


def _preflight(cfg: Config, out_dir, key: str = "out_dir") -> None:
    """Refuse, before any work or output, what the reproduction cannot do."""
    from ..aero.lift import compute_lift as _lift

    if str(out_dir).strip() == "":
        raise ParameterError(key, str(out_dir), "a folder name")
    if cfg.load.include_weight:
        raise ParameterError(
            "load.include_weight", True, "false for the reproduction (the paper's tables "
            "exclude the weight; the report shows its effect separately)"
        )  # fmt: skip
    if cfg.air.added_mass != "none":
        raise ParameterError(
            "air.added_mass", cfg.air.added_mass, "'none' for the reproduction (the paper's "
            "plate is in vacuum; docs/air.md)",
        )  # fmt: skip
    if cfg.initial.displacement_amplitude != 0.0:
        raise ParameterError(
            "initial.displacement_amplitude", cfg.initial.displacement_amplitude,
            "0 for the reproduction (the paper sets w_l = 0)",
        )  # fmt: skip
    from ..model import check_paper_load

    check_paper_load(cfg, "the reproduction")
    _lift(case(cfg, *next(iter(PAPER_CELLS))))  # the window, readings and basis work
    from ..aero.lift import check_lift
    from ..aero.uvlm.cases import impact_steps

    lifted = check_lift(cfg)  # the vortex lattice's section: its mesh and steps
    impact_steps(lifted, impulse_solution(lifted))


def _gravity_evidence(base: Config) -> dict[str, float]:
    """xi of the two cells with equal v_l / p0, without and with the plate weight."""
    out = {}
    for weight in (False, True):
        b = replace(base, load=replace(base.load, include_weight=weight))
        a = compute_lift(case(b, 1.0, 0.02)).xi
        c = compute_lift(case(b, 5.0, 0.1)).xi
        out[f"xi_1_0.02_weight_{weight}"] = a
        out[f"xi_5_0.1_weight_{weight}"] = c
    return out


def reproduce(
    out_dir: str | Path = "dragonwing-results",
    config: Config | None = None,
    progress: Callable[[str], None] | None = None,
    t0_fractions=None,
    workers: int | None = None,
    overwrite: bool = False,
    inputs=(),
    key: str = "out_dir",
    renderer: _render.Renderer | None = None,
) -> ReproduceResult:
    """Regenerate Tables 1-2, Figs. 7-15 and the u0 and t0 studies into ``out_dir``.

    Parameters
    ----------
    out_dir : str or Path
        Output folder. It is created (in an existing folder); an existing one is refused
        unless ``overwrite``.
    config : Config, optional
        Base configuration (default :class:`Config()`).
    progress : callable, optional
        Receives one line per stage (the CLI prints them on stderr).
    t0_fractions : array_like, optional
        t0 / T values of the t0 study (default 0 to 3 by 0.025).
    workers : int, optional
        Processes that render the figures while this one computes (default: one per
        core on a machine with two or more, else 0; 0 renders here, at the end). See
        :mod:`dragonwing.paper._render`.
    overwrite : bool
        Write into an existing folder (the CLI's ``--overwrite``): the files this run
        writes are replaced, every other file in the folder is left as it is.
    inputs : iterable of paths
        The run's input files (the CLI's ``--config``; ``plate.outline`` and ``pulse.file``
        are added): none
        may be one of the files the run writes (:data:`OUTPUTS`), even with ``overwrite``.
    key : str
        The name of ``out_dir`` in messages (the CLI passes ``"--out"``).
    renderer : dragonwing.paper._render.Renderer, optional
        A renderer started already (the CLI forks its render server before it imports
        the model), used instead of one with ``workers`` processes; stopped, as that
        one, when the run ends or fails.

    Raises
    ------
    ParameterError
        A configuration the reproduction cannot run, or an output folder that may not
        be written (``out_dir``: see :func:`dragonwing.files.check_output`), before any
        work or output.
    """
    cfg = Config() if config is None else config
    say = progress or (lambda msg: print(msg, file=sys.stderr))
    workers = _render.default_workers() if workers is None else max(0, int(workers))
    # the modules of the figures before the fork, so that the renderers inherit them
    for modname in FIGURES.values():
        importlib.import_module(f"{__package__}.{modname}")
    # the render server imports matplotlib while the run is checked and computed
    started = renderer is not None
    renderer = renderer if started else _render.Renderer(workers, say)
    cpu = {"this process": time.process_time(), "render processes": _children_cpu()}
    try:
        if not started:
            renderer.start()
        # one BLAS thread, as the CLI: the t0 study and the sweeps of the u0 fit take 3-4
        # times the CPU with a threaded BLAS on their small products (and the API's run
        # is the CLI's, bit for bit)
        with blas_threads():
            out = _prepare(cfg, out_dir, key, overwrite, inputs)
            result = _run(cfg, out, say, renderer, [], {}, t0_fractions, cpu)
    except BaseException:
        renderer.cancel()
        raise
    (out / INCOMPLETE).unlink()
    return result


def _prepare(cfg: Config, out_dir, key: str, overwrite: bool, inputs) -> Path:
    """Check the run and its folder, create the folder, write the marker; the folder."""
    _preflight(cfg, out_dir, key)
    out = check_output(key, out_dir, folder=True, overwrite=overwrite)
    for source in (*inputs, cfg.plate.outline, cfg.pulse.file or None):
        for rel in OUTPUTS:
            if source is not None and same_file(out / rel, source):
                raise ParameterError(
                    key, str(out), f"a folder where the run writes no input ({source} "
                    f"would be replaced by its {rel})",
                )  # fmt: skip
    try:
        out.mkdir(exist_ok=True)  # fails early, before any work, if not writable
    except OSError as exc:
        raise ParameterError(key, str(out), f"a writable folder ({exc.strerror})") from None
    write_atomic(
        out / INCOMPLETE,
        f"dragonwing {__version__} reproduce started writing here at "
        f"{time.strftime('%Y-%m-%d %H:%M:%S %Z')} and has not finished (interrupted, or "
        "still running): the files in this folder may be missing, or a mix of this run's "
        "and an earlier one's. This file is removed when a run completes.\n",
    )
    return out


#: Name of the marker file of a reproduction that has not completed.
INCOMPLETE = "INCOMPLETE"

#: Every file a run writes, relative to its folder (besides the marker INCOMPLETE, which
#: it removes); ``--overwrite`` replaces these and leaves any other file alone.
OUTPUTS = (
    "tables/table1.csv",
    "tables/table2.csv",
    "tables/u0_fit.csv",
    "tables/u0_sensitivity.csv",
    "tables/t0_study.csv",
    *(f"data/{m}.csv" for m in FIGURES.values()),
    "data/uvlm_lift.csv",
    *(f"figures/{name}.png" for name in ("table1", "table2", "modes", "u0_fit", "t0_study")),
    *(f"figures/{m}.png" for m in FIGURES.values()),
    "figures/uvlm_lift.png",
    "config.toml",
    "report.md",
    "report.html",
)


def _children_cpu() -> float | None:
    """CPU time [s] of this process's ended and waited-for children (None: unknown)."""
    try:
        import resource
    except ImportError:  # not POSIX
        return None
    ru = resource.getrusage(resource.RUSAGE_CHILDREN)
    return ru.ru_utime + ru.ru_stime


def _run(cfg, out, say, renderer, files, seconds, t0_fractions, cpu) -> ReproduceResult:
    def write(rel: str, data) -> None:
        files.append(write_atomic(out / rel, data))

    def stage(name: str):
        say(f"dragonwing reproduce: {name}")
        seconds[name] = time.perf_counter()
        cpu[name] = time.process_time()

    def done(name: str):
        seconds[name] = time.perf_counter() - seconds[name]
        cpu[name] = time.process_time() - cpu[name]

    t_start = time.perf_counter()
    stage("tables")
    t1, t2 = table1.compute(cfg), table2.compute(cfg)
    write("tables/table1.csv", t1.to_csv())
    write("tables/table2.csv", t2.to_csv())
    renderer.submit("figures/table1.png", "table1", t1)
    renderer.submit("figures/table2.png", "table2", t2)
    renderer.submit("figures/modes.png", "modeshapes", modeshapes.compute(cfg))
    done("tables")

    # the figures' data before the studies: the renderers then have work while the
    # studies compute, instead of nine figures left to render after them (the wall time)
    stage("figures 7-15")
    for modname in FIGURES.values():
        data = importlib.import_module(f"{__package__}.{modname}").compute(cfg)
        write(f"data/{modname}.csv", data.to_csv())
        renderer.submit(f"figures/{modname}.png", modname, data)
    done("figures 7-15")

    # Eq. 31 against the vortex lattice on the same response (its figure renders while
    # the studies compute)
    stage("uvlm lift")
    uvlm = uvlm_lift.compute(cfg)
    write("data/uvlm_lift.csv", uvlm.to_csv())
    renderer.submit("figures/uvlm_lift.png", "uvlm_lift", uvlm)
    done("uvlm lift")

    stage("u0 study")
    fit = u0_fit.compute(cfg)
    lines = ["form,maxima,u0_m_s,rms_rel_error,max_rel_error"]
    lines += [
        f"{r.form},{r.maxima},{_csv(r.inflow_speed)},{_csv(r.rms_rel_error)},"
        f"{_csv(r.max_rel_error)}"
        for r in fit.rows
    ]
    write("tables/u0_fit.csv", "\n".join(lines) + "\n")
    renderer.submit("figures/u0_fit.png", "u0_fit", fit)
    gravity = _gravity_evidence(cfg)
    sens = u0_fit.sensitivity(cfg)
    lines = ["variant,u0_m_s,rms_rel_error,max_rel_error"]
    lines += [
        f'"{r.label}",{r.inflow_speed:.6g},{r.rms_rel_error:.6f},{r.max_rel_error:.6f}'
        for r in sens
    ]
    write("tables/u0_sensitivity.csv", "\n".join(lines) + "\n")
    done("u0 study")

    stage("t0 study")
    study = t0_study.compute(cfg, fractions=t0_fractions)
    rows = ["t0_over_T,t0_s,max_tip_deflection_m,max_lift_N,xi"]
    rows += [
        f"{f:.6g},{f * study.period:.6g},{w:.6g},{lv:.6g},{x:.6g}"
        for f, w, lv, x in zip(
            study.fractions, study.max_tip_deflection, study.max_lift, study.xi, strict=True
        )
    ]
    write("tables/t0_study.csv", "\n".join(rows) + "\n")
    renderer.submit("figures/t0_study.png", "t0_study", study)
    done("t0 study")

    # the report's text while the figures are still rendering
    stage("report")
    modes = build_modes(cfg.plate, cfg.discretisation)
    summary = {
        "table1": [r.__dict__ | {"rel_error": r.rel_error} for r in t1.rows],
        "table2": [r.__dict__ | {"rel_error": r.rel_error} for r in t2.rows],
        "u0_fit": [
            {
                k: getattr(r, k)
                for k in ("form", "maxima", "inflow_speed", "rms_rel_error", "max_rel_error")
            }
            for r in fit.rows
        ],
        "best_fit": {
            "form": fit.best.form,
            "maxima": fit.best.maxima,
            "inflow_speed": fit.best.inflow_speed,
        },
        "gravity": gravity,
        "t0_study": study.summary(),
        "first_frequency_hz": float(modes.frequencies_hz[0]),
        "uvlm_lift": {k: v for k, v in uvlm.summary.items() if k != "air_model"}
        | {"verdict": uvlm.verdict},
    }
    md = _markdown(cfg, t1, t2, fit, gravity, study, modes, sens, uvlm)
    resolved = dumps(cfg, header="Resolved configuration of this dragonwing reproduce run.")
    html_page = _html_page(md)  # parsed while the figures render

    done("report")

    stage("rendering")
    images = renderer.results()
    for rel, png in images.items():
        write(rel, png)
    write("config.toml", resolved)
    write("report.md", md)
    write("report.html", html_page(images))
    done("rendering")
    seconds["total"] = time.perf_counter() - t_start
    cpu["this process"] = time.process_time() - cpu["this process"]
    children = _children_cpu()  # the render server has been waited for (results())
    start = cpu["render processes"]
    cpu["render processes"] = None if children is None or start is None else children - start
    say(f"dragonwing reproduce: wrote {len(files)} files to {out} in {seconds['total']:.1f} s")
    return ReproduceResult(out, tuple(files), summary, seconds, cpu)


def _csv(x: float) -> str:
    """A CSV cell: the number, or empty when it does not exist (NaN)."""
    return f"{x:.6g}" if np.isfinite(x) else ""


def _increments(values) -> str:
    """Increments of xi over the distinct v_l / p0 ratios, for the cells in PAPER_CELLS order."""
    xi = dict(zip(PAPER_CELLS, values, strict=True))
    by_ratio = sorted({vl / p0: x for (p0, vl), x in xi.items()}.items())
    return ", ".join(f"{b[1] - a[1]:.4f}" for a, b in itertools.pairwise(by_ratio))


def _response_note(modes, active, distribution: str, shown: int = 6) -> str:
    """Which of the first ``shown`` modes the configured load and initial state excite,
    from the response's active modes (``ImpulseSolution.active``) and ``modes.kinds``."""
    load = {"paper": "the load p0 x / l", "uniform": "the uniform load"}.get(
        distribution, f"the {distribution} load"
    )
    kinds = modes.kinds[:shown]
    on = {int(k) for k in active if k < len(kinds)}
    torsion = [k for k, kind in enumerate(kinds) if kind == "torsion"]
    excited = [k + 1 for k in torsion if k in on]
    quiet = [k + 1 for k, kind in enumerate(kinds) if kind == "bending" and k not in on]
    if torsion and not excited and not quiet:
        text = (
            f"Only the bending modes respond to {load} and the initial state, both uniform "
            f"across the chord: the torsion modes stay at zero."
        )
    elif excited:
        names = ", ".join(str(k) for k in excited)
        text = (
            f"The torsion modes respond too ({'mode' if len(excited) == 1 else 'modes'} "
            f"{names} of these are excited by {load} and the initial state): on this "
            f"planform bending and torsion are coupled."
        )
    else:
        text = f"All of these modes are bending modes, and {load} excites them."
    if quiet:
        text += f" Not excited: mode(s) {', '.join(str(k) for k in quiet)}."
    return text


def _fmt(x: float, digits: int = 4) -> str:
    return f"{x:.{digits}f}"


def _uvlm_markdown(cmp: uvlm_lift.UvlmLiftComparison, modes) -> list[str]:
    """The report's section on Eq. 31 against the vortex lattice (issue 17, item 3c)."""
    s = cmp.summary
    mesh = (s["chordwise_panels"], s["spanwise_panels"])
    names = ", ".join(
        f"{k + 1} ({modes.frequencies_hz[k]:.1f} Hz, {modes.kinds[k]})" for k in s["modes"]
    )
    err = s.get("mesh_error_of_peak_ratio")
    rows = [
        ("peak of L(t), Eq. 31 [N] (at t [ms])",
         f"{s['lift_peak_eq31_N']:.4g} ({1e3 * s['time_of_lift_peak_eq31_s']:.4f})"),
        ("peak of the lattice's lift [N] (at t [ms])",
         f"{s['lift_peak_N']:.4g} ({1e3 * s['time_of_lift_peak_s']:.4f})"),
        ("peak ratio UVLM / Eq. 31", f"{s['peak_ratio_uvlm_to_eq31']:.4f}"),
        ("rms of the difference / rms of Eq. 31", f"{s['rms_difference_to_eq31_rms']:.4f}"),
        ("reduced frequency of mode 1, k = omega_1 b / (2 u0)",
         f"{s['reduced_frequency_mode1']:.3f}"),
        ("modulus of Theodorsen's C(k)", f"{s['theodorsen_abs_mode1']:.3f}"),
        ("aspect ratio l / b; Helmbold's lift slope / 2 pi",
         f"{s['aspect_ratio']:.3f}; {s['helmbold_over_2pi']:.3f}"),
        ("Eq. 31's added-mass term / its circulatory term (rms)",
         f"{s['eq31_added_mass_rms_over_circulatory_rms']:.3f}"),
        (f"mesh error of the peak ratio against its limit {uvlm_lift.PEAK_RATIO_LIMIT}",
         f"{100 * err:+.1f} %" if err is not None else
         "not quoted (the mesh study is of the default configuration and mesh)"),
    ]  # fmt: skip
    study = uvlm_lift.MESH_STUDY
    (_, _, r1, _), (_, _, r2, _), (_, _, r3, _) = study[0], study[1], study[-1]
    rate = (r2 - r3) / (r1 - r2)
    limit_rate = r3 - (r2 - r3) * rate / (1.0 - rate)
    trend = [
        (f"{nc} x {ns}" + (" (this run's)" if (nc, ns) == mesh and err is not None else ""),
         f"{ratio:.3f}", f"{rms:.3f}")
        for nc, ns, ratio, rms in study
    ]  # fmt: skip
    trend.append(("limit (Richardson, first order)", f"{uvlm_lift.PEAK_RATIO_LIMIT:.3f}", "-"))
    return [
        "## The paper's lift against the vortex lattice (UVLM)",
        "",
        "Eq. 31 is quasi-steady and two-dimensional: each spanwise strip has, at once, the "
        "thin-airfoil circulation of its own velocity (no wake), plus the strip's added "
        "mass. The unsteady vortex lattice (`docs/uvlm.md`) moves its panels with the same "
        f"pulse response, read on mode(s) {names}, in the stream u0 = "
        f"{s['inflow_speed_m_s']:g} m/s: {mesh[0]} x {mesh[1]} panels (chord x span), "
        f"{s['steps']} steps of {1e3 * s['time_step_s']:.4g} ms, a {s['wake']} wake of "
        f"{s['wake_rings']} rings at the end; Eq. 31 of the same modes on the same steps "
        "beside it (the first step, the start of v_l from rest, is left out of both peaks; "
        "a peak is the largest value over the window, at the time in the table). "
        "The same numbers as `dragonwing lift --air-model uvlm --json` and `dw.uvlm_lift` "
        "for this run's configuration.",
        "",
        f"**Verdict.** {cmp.verdict}",
        "",
        _md_table(["quantity", "value"], rows),
        "",
        "C(k) is Theodorsen's function H1(k) / (H1(k) + i H0(k)) of the Hankel functions of "
        "the second kind (Theodorsen 1935, NACA Report 496), Helmbold's slope 2 pi A / (2 + "
        "sqrt(A^2 + 4)) of an unswept thin wing of aspect ratio A (Helmbold 1942); both "
        "sources unverified here (`dragonwing.aero.uvlm.analytic`).",
        "",
        "The mesh trend of the peak ratio (the impact's mesh study, `docs/uvlm.md`: the "
        "default configuration, 40 steps per period, where the steps are converged to "
        "0.2 %):",
        "",
        _md_table(["panels (chord x span)", "peak ratio UVLM / Eq. 31", "rms difference"], trend),
        "",
        f"Halving both panel sizes moves the ratio by {r1 - r2:.3f}, then by {r2 - r3:.3f}: "
        f"the differences fall by {rate:.2f}, slower than first order, so the limit "
        f"{uvlm_lift.PEAK_RATIO_LIMIT} (2 r(8 x 24) - r(4 x 12)) is uncertain by a few per "
        f"cent ({limit_rate:.2f} with the observed rate). Eq. 31's peak is "
        f"{1 / r2 - 1:.0%} above the lattice's at the default mesh and about "
        f"{1 / uvlm_lift.PEAK_RATIO_LIMIT - 1:.0%} (up to {1 / limit_rate - 1:.0%}) above "
        "it in the mesh limit. The histories: `data/uvlm_lift.csv` (the lattice's lift, "
        "Eq. 31 and its circulatory and added-mass terms [N] at t [s]).",
        "",
        "![Eq. 31 against the vortex lattice on the same response](figures/uvlm_lift.png)",
        "",
    ]


def _markdown(cfg, t1, t2, fit, gravity, study, modes, sens, uvlm) -> str:
    d, air, lift, load = cfg.discretisation, cfg.air, cfg.lift, cfg.load
    s = study.summary()
    T = study.period
    best = fit.best
    mine = fit.row(d.form, lift.maxima)
    fitted_here = np.isfinite(mine.inflow_speed) and np.isclose(
        air.inflow_speed, mine.inflow_speed, rtol=1e-3
    )
    step = load.duration >= cfg.time.end
    pulse = (
        f"t0 = {load.duration:g} s >= the window, so the load stays on throughout (a step load)"
        if step
        else f"t0 = {load.duration:g} s, released inside the 0-{cfg.time.end:g} s window"
    )
    fitted = [r for r in fit.rows if np.isfinite(r.inflow_speed)]
    by_form = {}
    for r in sorted(fitted, key=lambda r: r.rms_rel_error):
        by_form.setdefault(r.form, r)
    form_order = list(by_form.values())  # best row of each form, best form first
    velocity_rows = fitted
    disp = [r for r in fit.rows if r.maxima == "displacement"]
    disp_xi = [c[3] for r in disp for c in r.cells]
    errs = np.array([r.rel_error for r in t1.rows + t2.rows])
    rms_here = float(np.sqrt(np.mean(np.array([c.rel_error for c in t1.rows[:3]
                                               + t2.rows[1:]]) ** 2)))  # fmt: skip
    lines = [
        '# dragonwing: reproduction of "Impact Dynamics of a Dragonfly Wing"',
        "",
        f"dragonwing {__version__}. Discretisation: {d.basis} basis, {d.form} form, "
        f"{d.nx} x {d.ny} terms, {d.roots} roots. Lift: chord reading `{lift.chord}`, maxima "
        f"reading `{lift.maxima}`, static baseline `{lift.static_method}`, "
        f"u0 = {air.inflow_speed:g} m/s, Delta t = {air.averaging_time:g} s. "
        f"Pulse: {pulse}; {cfg.time.samples} samples; plate weight in the load: "
        f"{load.include_weight}. First natural frequency {modes.frequencies_hz[0]:.2f} Hz "
        f"(T = {1e3 * T:.4f} ms).",
        "",
        "Repeat this run with `dragonwing reproduce --config config.toml`.",
        "",
        "## The plate's mode shapes",
        "",
        "The first six modes of this run's plate (filled contours of phi / max|phi|, nodal "
        "lines black, the clamped root x = 0 drawn thick): "
        + ", ".join(
            f"{f:.1f} Hz ({kind})"
            for f, kind in zip(modes.frequencies_hz[:6], modes.kinds[:6], strict=False)
        )
        + ". "
        + _response_note(modes, impulse_solution(cfg).active, cfg.distribution.kind),
        "",
        "![Mode shapes of the reproduction's plate](figures/modes.png)",
        "",
        "## Tables 1 and 2: the lift ratio xi (Eq. 30)",
        "",
    ]
    for t in (t1, t2):
        lines += [f"Table {t.number}:", ""]
        lines.append(_md_table(
            ["p0 [Pa]", "v_l [1/s]", "xi paper", "xi dragonwing", "rel. error"],
            [(f"{r.pressure:g}", f"{r.velocity_gradient:g}", _fmt(r.xi_paper), _fmt(r.xi_model),
              f"{100 * r.rel_error:+.2f} %") for r in t.rows],
        ))  # fmt: skip
        lines += ["", f"![Table {t.number}: paper vs dragonwing](figures/table{t.number}.png)", ""]
    if not np.isfinite(mine.inflow_speed):
        u0_note = f"u0 = {air.inflow_speed:g} m/s; xi does not depend on u0 in this reading"
    elif fitted_here:
        u0_note = "the fitted u0 of this reading"
    else:
        u0_note = (
            f"u0 = {air.inflow_speed:g} m/s; the fitted u0 of this reading is "
            f"{mine.inflow_speed:.4g} m/s, with RMS {100 * mine.rms_rel_error:.2f} %"
        )
    at_u0 = "its fitted u0" if np.isfinite(mine.inflow_speed) else "any u0"
    lines += [
        f"Largest deviation from the paper: {100 * np.abs(errs).max():.2f} %, RMS over the five "
        f"distinct cells {100 * rms_here:.2f} % ({u0_note}). With the weight term off, xi "
        "depends on r = v_l / p0 alone; the increments of xi between the distinct ratios "
        f"r = 0.002, 0.004, 0.02, 0.04 are {_increments(PAPER_CELLS.values())} in the paper and "
        f"{_increments(c[3] for c in mine.cells)} in the model (reading `{lift.maxima}` at "
        f"{at_u0}): the shapes of the two curves differ, which one u0 cannot absorb. The "
        "paper's 4 printed decimals are not reached by any reading at its fitted u0 (smallest "
        f"RMS {100 * best.rms_rel_error:.2f} %, `{best.form}`/`{best.maxima}`), nor by any "
        "variant of the unstated settings below.",
        "",
        "Qualitatively, §5 says xi > 1, xi falls with the load at fixed v_l and rises with v_l "
        "at fixed p0. Here: "
        + (
            "xi > 1 in every cell"
            if all(r.xi_model > 1 for r in t1.rows + t2.rows)
            else "xi <= 1 in some cells"
        )
        + "; "
        + (
            "falls"
            if t1.rows[0].xi_model > t1.rows[1].xi_model > t1.rows[2].xi_model
            else "does not fall monotonically"
        )
        + " with p0; "
        + (
            "rises"
            if t2.rows[0].xi_model < t2.rows[1].xi_model < t2.rows[2].xi_model
            else "does not rise monotonically"
        )
        + " with v_l.",
        "",
        "## The u0 study",
        "",
        "The paper never gives the incoming-flow speed u0. It is fitted, one parameter, by least "
        "squares of the relative errors over the five distinct cells of Tables 1-2, for every "
        "reading of the maxima and both stiffness forms (`tables/u0_fit.csv`):",
        "",
        _md_table(
            ["form", "maxima reading", "fitted u0 [m/s]", "RMS rel. error", "max rel. error"],
            [
                (r.form, r.maxima, "not computable here", "-", "-")
                if not r.cells
                else (
                    r.form,
                    r.maxima,
                    "undetermined" if not np.isfinite(r.inflow_speed) else f"{r.inflow_speed:.4f}",
                    f"{100 * r.rms_rel_error:.2f} %",
                    f"{100 * r.max_rel_error:.2f} %",
                )
                for r in fit.rows
            ],
        ),
        "",
        *(
            f"`{r.form}` is not computable with this discretisation: {r.note}."
            for r in fit.rows
            if not r.cells and r.maxima == fit.rows[0].maxima  # one line per refused form
        ),
        "",
        f"Best: form `{best.form}`, reading `{best.maxima}`, u0 = {best.inflow_speed:.4f} m/s "
        f"(RMS {100 * best.rms_rel_error:.2f} %); the best of each form: "
        + ", ".join(f"`{r.form}` {100 * r.rms_rel_error:.2f} % (`{r.maxima}`)" for r in form_order)
        + ". The `displacement` reading (d/dt of a time-independent w_m is zero) gives xi from "
        f"{min(disp_xi):.2f} to {max(disp_xi):.2f} and cannot reach the paper's "
        f"{min(PAPER_CELLS.values()):.2f}-{max(PAPER_CELLS.values()):.2f} at any u0: the paper's "
        "ratio must contain a velocity term. The velocity readings give u0 from "
        f"{min(r.inflow_speed for r in velocity_rows):.3g} to "
        f"{max(r.inflow_speed for r in velocity_rows):.3g} m/s.",
        "",
        "![u0 fit: every reading at its fitted u0](figures/u0_fit.png)",
        "",
        "### How much the unstated settings matter",
        "",
        "The fit repeated (reading `integral`) with one setting the paper does not state "
        "changed at a time (`tables/u0_sensitivity.csv`):",
        "",
        _md_table(
            ["variant", "fitted u0 [m/s]", "RMS rel. error", "max rel. error"],
            [
                (
                    r.label,
                    f"{r.inflow_speed:.4f}",
                    f"{100 * r.rms_rel_error:.2f} %",
                    f"{100 * r.max_rel_error:.2f} %",
                )
                for r in sens
            ],
        ),
        "",
        "Across these variants the RMS misfit ranges from "
        f"{100 * min(r.rms_rel_error for r in sens):.2f} % to "
        f"{100 * max(r.rms_rel_error for r in sens):.2f} % and the fitted u0 from "
        f"{min(r.inflow_speed for r in sens):.4g} to {max(r.inflow_speed for r in sens):.4g} "
        "m/s; no variant comes near the printed 4 decimals (a misfit of order 1e-4).",
        "",
        "## Why two cells of Tables 1 and 2 agree to the 4th decimal",
        "",
        "Table 1 (p0 = 1, v_l = 0.02) gives 4.4935 and Table 2 (p0 = 5, v_l = 0.1) gives 4.4934. "
        "Both cells have v_l / p0 = 0.02. Without the weight term the model is linear and "
        "homogeneous in (p0, v_l): w(p0, v_l) = p0 w(1, v_l / p0), and w_s is proportional to "
        "p0, so xi depends on v_l / p0 alone and the two cells are equal exactly. dragonwing "
        f"gives {gravity['xi_1_0.02_weight_False']:.10f} and "
        f"{gravity['xi_5_0.1_weight_False']:.10f}. With the plate weight rho h g = "
        f"{cfg.plate.areal_density * load.gravity:.3f} Pa added to the load (Eq. 16), which "
        "does not scale with p0, they become "
        f"{gravity['xi_1_0.02_weight_True']:.4f} and {gravity['xi_5_0.1_weight_True']:.4f}. "
        "The paper's near-equality (a difference of 1 in the 4th decimal, i.e. rounding or "
        "sampling) therefore shows that its Tables were computed **without** the weight term "
        "of Eq. (16)"
        + (
            "; this run follows (`load.include_weight = false`)."
            if not load.include_weight
            else "; this run nevertheless includes it (`load.include_weight = true`)."
        ),
        "",
        "## The t0 study and the §5 claim",
        "",
        f'The paper: "When t0 >= 0.001273 s = T0/2 = {T0_CLAIM_RATIO} T ... the peak value of '
        'the lift force ... can be obtained." This implies T = 0.001273 / 0.3159 = '
        f"{1e3 * s['paper_period_s']:.4f} ms (f1 = {1 / s['paper_period_s']:.1f} Hz) and "
        f"T0 = {1e3 * s['paper_lift_period_s']:.3f} ms. The model's first period is "
        f"T = {1e3 * T:.4f} ms (f1 = {1 / T:.1f} Hz), "
        f"{100 * (T / s['paper_period_s'] - 1):+.1f} % from the paper's; 0.001273 s is "
        f"{s['claim_t0_over_model_T']:.4f} of the model's T.",
        "",
        f"- The maximum tip deflection grows with t0 up to about the time of the Phase I peak, "
        f"t0 = {s['phase_one_peak_over_T']:.3f} T ({1e3 * s['phase_one_peak_s']:.3f} ms), and "
        f"stays within 1 % of its long-pulse value for every t0 >= "
        f"{s['displacement_saturates_at_t0_over_T']:.3f} T.",
        f"- Over the first period of t0, max L(t) (Eq. 31) is largest at t0 = "
        f"{s['lift_first_peaks_at_t0_over_T']:.3f} T and xi at "
        f"{s['xi_first_peaks_at_t0_over_T']:.3f} T.",
        "- By reading of Eq. (30), xi is largest over the first period at t0 / T = "
        + ", ".join(f"{v:.3f} (`{k}`)" for k, v in s["xi_first_peaks_by_reading"].items())
        + ". It reaches a plateau for longer pulses only in "
        + (
            ", ".join(
                f"`{k}` (from t0 = {v:.3f} T)"
                for k, v in s["xi_saturates_by_reading"].items()
                if v is not None
            )
            or "no reading"
        )
        + "; otherwise it oscillates with period T in t0: the free vibration after the pulse "
        "is largest when the load is released near the maximum deflection.",
        f"- The circulatory lift (proportional to int dw/dt dx) first peaks at t = "
        f"{s['velocity_peak_over_T']:.3f} T under a long pulse.",
        "",
        'Verdict: in the model a threshold t0 beyond which the peak is "obtained" exists only '
        "for quantities built from the maximum displacement (the maximum tip deflection, and xi "
        "in the `displacement` reading, which cannot reproduce Tables 1-2); it lies at "
        f"{s['displacement_saturates_at_t0_over_T']:.3f}-{s['phase_one_peak_over_T']:.3f} T, "
        f"not {T0_CLAIM_RATIO} T. The lift and xi in the velocity readings peak near "
        "t0 = T/2 and then vary periodically with t0. In a linear model L(t) oscillates at the "
        "plate's own frequencies, so a lift period T0 = 0.632 T, as the paper's numbers imply, "
        "has no counterpart here.",
        "",
        "![t0 study](figures/t0_study.png)",
        "",
        "## Figures 7-15",
        "",
        "The peaks of L(t) in Figs. 9, 12 and 15 contain the added-mass term "
        "(pi/4) rho0 b^2 int d^2w/dt^2 dx, which the highest modes of the truncation dominate "
        "and which jumps when the load is released: the peak values of L(t) are not converged "
        "in the number of terms. xi (Eq. 30) contains no acceleration.",
        "",
    ]
    for n, modname in FIGURES.items():
        lines += [f"![Fig. {n}](figures/{modname}.png)", ""]
    lines += _uvlm_markdown(uvlm, modes)
    forms_text = "best misfit per form: " + ", ".join(
        f"`{r.form}` {100 * r.rms_rel_error:.2f} %" for r in form_order
    )
    lines += [
        "## Open points of the paper and the decisions taken",
        "",
        "- **u0** (never given): fitted to Tables 1-2, see the u0 study; this run "
        f"{air.inflow_speed:g} m/s"
        + (
            f" (the fit for this run's form and reading gives {mine.inflow_speed:.4g} m/s)."
            if np.isfinite(mine.inflow_speed) and not fitted_here
            else "."
        ),
        "- **Delta t** (never given): cancels in xi; sets L_s and L_m. This run "
        f"{air.averaging_time:g} s (the default, 2 ms, is about half the first period: the "
        "time from rest to the first maximum under a step load).",
        '- **Eq. (15)** (garbled): `form = "ritz"` (energy form with Poisson and twisting '
        'terms, symmetric) or `form = "galerkin"` (phi_i times the biharmonic of phi_j, no nu, '
        f"no twisting energy: torsion modes fall onto the bending frequencies); {forms_text}. "
        f"This run: `{d.form}`.",
        "- **Weight rho h g in Eq. (16)**: the equal cells of Tables 1-2 show the paper's "
        "tables exclude it (above). This run: "
        f"`include_weight = {str(load.include_weight).lower()}`.",
        f"- **Maxima w_m and the rate of w_m in Eq. (30)**: this run `{lift.maxima}`"
        + (
            " (the best fit)"
            if (lift.maxima, d.form) == (best.maxima, best.form)
            else f" (the best fit is `{best.maxima}` with `{best.form}`)"
        )
        + "; `pointwise`, `integral`, `combined`, `displacement` are the options.",
        f"- **Chord position of w**: `{lift.chord}`; the other option is "
        + ("`chord_average`." if lift.chord == "midchord" else "`midchord`."),
        f"- **t0 of Tables 1-2 and the window** (never given): this run {pulse}. See the "
        "sensitivity table for other choices.",
        "- **The t0 claim**: see the t0 study.",
        f"- **N_l, N_b** (never given): this run {d.nx} x {d.ny} {d.basis} terms "
        "(the default is the paper's basis, 10 x 10 beam functions).",
        f"- **Roots of Eqs. (18)-(19)**: this run `{d.roots}`; `paper` uses the printed 5-6 "
        "digit constants and the asymptotic roots.",
        f"- **Eqs. (20)-(21)**: this run projects the initial state with `{d.projection}`; for "
        "orthonormal beam functions the mass projection equals the printed diagonal form.",
        "- **v_l** has units of 1/s (initial velocity v_l x); w_l of 1/m^3.",
        "- **Eq. (25) to (26)**: an exact identity (sin theta cos theta u^2 = v u0), not a "
        "small-angle step; the full Kutta-Joukowski magnitude of Eq. (24) is larger by "
        "sqrt(1 + (v/u0)^2).",
        "- **Eq. (8) and Appendix A** (damaged): re-derived, see `docs/chang.md`; the static "
        f"baseline of this run is `{lift.static_method}`.",
        "",
    ]
    return "\n".join(lines)
