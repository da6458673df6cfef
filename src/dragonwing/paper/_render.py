"""The report's figures, rendered in worker processes while the report is computed.

Rendering (matplotlib's import, about 0.7 s, and some 0.2 s a figure at 150 dpi) costs
more than the computation of ``dragonwing reproduce``. :class:`Renderer` therefore forks,
when the computation starts, one *render server*: it imports matplotlib once and forks
the renderers from itself, so that they inherit the import instead of repeating it; the
computing process never imports matplotlib. Each figure goes to a shared queue as soon
as its data exist; a renderer keeps the PNG bytes it renders in memory and, after the end
mark, sends them to the computing process through its own pipe; the computing process
writes the files. No temporary file or folder is made: a run killed at any moment (kill
-9 included) leaves nothing behind but the output folder it was writing.

Processes (``workers = n``)::

    reproduce (computes, writes every file)
      +-- render server (imports matplotlib, forks, watches its renderers)
            +-- renderer 1 ... renderer n (render figures from the queue)

A renderer renders exactly what :func:`render` renders in the computing process (the
same module function, the same data, the same dpi), so the bytes are the same; the
tests compare the two. A figure whose renderer failed or died is rendered again in the
computing process (which raises the error, if there is one, with its traceback there).
Each renderer has a pipe of its own, so a renderer killed in the middle of a message
spoils only its own pipe (the reader sees the end of the file there, and drops the
half message), never another renderer's answers.
Ctrl-C is the computing process's to handle: the server and the renderers ignore
SIGINT, and :meth:`Renderer.cancel` stops them. Should the computing process die (kill
-9), the server and then the renderers notice within half a second and end.
"""

from __future__ import annotations

import gc
import io
import os
import queue
import signal
import struct
import sys
import zlib
from collections.abc import Callable, Hashable

__all__ = [
    "DPI",
    "PNG_COMPRESSION",
    "Renderer",
    "default_workers",
    "encode_png",
    "new_axes",
    "png",
    "render",
]

#: Resolution of the report's figures [dots per inch].
DPI = 150

#: zlib level of the PNG files: 1, not PIL's default 6. With no PNG row filter (a plot is
#: mostly runs of one colour, which zlib finds unfiltered) the files are about as small as
#: PIL's at level 1 (1.15 MB for the 14 figures; PIL 1.09 MB) and are written in a third
#: of PIL's time (PIL tries every row filter); the pixels are those of ``savefig``
#: (tests/test_reproduce_output.py).
PNG_COMPRESSION = 1

#: Seconds between the checks of a waiting process that its parent still lives.
_POLL_S = 0.5


def png(fig) -> bytes:
    """The PNG bytes of ``fig`` at :data:`DPI` (zlib level :data:`PNG_COMPRESSION`).

    The figure is drawn by ``savefig`` (raw RGBA) and written as an 8-bit RGBA PNG with
    the chunks matplotlib writes (its Software text and the resolution)."""
    import matplotlib

    raw = io.BytesIO()
    fig.savefig(raw, format="rgba", dpi=DPI)
    renderer = getattr(fig.canvas, "renderer", None)  # the one savefig drew with
    width = int(getattr(renderer, "width", 0))
    height = int(getattr(renderer, "height", 0))
    data = raw.getbuffer()
    if width * height * 4 != data.nbytes or width == 0:  # another canvas: PIL's writer
        buf = io.BytesIO()
        fig.savefig(buf, format="png", dpi=DPI, pil_kwargs={"compress_level": PNG_COMPRESSION})
        return buf.getvalue()
    return encode_png(
        data, width, height, DPI, f"Matplotlib version{matplotlib.__version__}, "
        "https://matplotlib.org/",
    )  # fmt: skip


def _chunk(kind: bytes, body: bytes) -> bytes:
    return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body))


def encode_png(rgba, width: int, height: int, dpi: float, software: str = "") -> bytes:
    """An 8-bit RGBA PNG of ``rgba`` (``height * width * 4`` bytes, rows top down), every
    row unfiltered, zlib level :data:`PNG_COMPRESSION`; ``dpi`` [1/inch] as its pHYs."""
    import numpy as np

    rows = np.frombuffer(rgba, np.uint8).reshape(height, 4 * width)
    scan = np.zeros((height, 4 * width + 1), np.uint8)  # filter byte 0 (none) per row
    scan[:, 1:] = rows
    ppm = round(dpi / 0.0254)  # pixels per metre
    parts = [
        b"\x89PNG\r\n\x1a\n",
        _chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 6, 0, 0, 0)),
    ]
    if software:
        parts.append(_chunk(b"tEXt", b"Software\x00" + software.encode("latin-1")))
    parts += [
        _chunk(b"pHYs", struct.pack(">IIB", ppm, ppm, 1)),
        _chunk(b"IDAT", zlib.compress(scan.data, PNG_COMPRESSION)),
        _chunk(b"IEND", b""),
    ]
    return b"".join(parts)


def render(modname: str, data: object) -> bytes:
    """PNG of ``dragonwing.paper.<modname>.plot(data)``; closes the figure (unless kept).

    The single-Axes figures are drawn on this process's kept Axes of their layout
    (:func:`new_axes`): emptied and drawn again, they skip the creation of the Axes and of
    their ticks (about a quarter of such a figure's time), with the pixels of a new
    figure (tests/test_reproduce_output.py)."""
    import importlib

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    _REUSE.append(True)
    try:
        ax = importlib.import_module(f"{__package__}.{modname}").plot(data)
    finally:
        _REUSE.pop()
    try:
        return png(ax.figure)
    finally:
        if not any(kept.figure is ax.figure for kept in _KEPT.values()):
            plt.close(ax.figure)


#: This process's kept Axes, by layout key (:func:`new_axes` inside :func:`render`).
_KEPT: dict[Hashable, object] = {}
_REUSE: list[bool] = []  # non-empty while render() draws: new_axes may reuse


#: Figure size [inch] of each layout of :func:`new_axes`: the report's single-Axes figures.
LAYOUTS: dict[str, tuple[float, float]] = {
    "curves": (5.0, 4.2),  # Figs. 7-15 (_figures.plot_curves)
    "table": (4.8, 3.5),  # Tables 1-2 (_tables.plot_table)
    "t0_study": (5.5, 4.2),
    "u0_fit": (6.0, 5.0),
}


def new_axes(key: str, **margins: float):
    """An empty Axes filling a figure of size ``LAYOUTS[key]`` with fixed ``margins`` (the
    keyword arguments of ``Figure.subplots_adjust``: no layout pass at drawing time).

    Outside :func:`render`, a new figure. Inside it, the Axes kept in this process under
    ``key`` (made the first time), emptied: every artist, the legend, the texts and the
    limits of the previous figure are gone, and the layout is set again. One ``key`` is
    for one plot function (whose settings, ticks, formats and grid, it sets each time).
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    figsize = LAYOUTS[key]
    ax = _KEPT.get(key) if _REUSE else None
    if ax is None:
        ax = plt.subplots(figsize=figsize)[1]
        if _REUSE:
            old = _KEPT.pop(key, None)
            if old is not None:
                plt.close(old.figure)
            _KEPT[key] = ax
    else:
        _empty(ax)
    ax.figure.subplots_adjust(**margins)
    return ax


def _empty(ax) -> None:
    """Remove what a plot function drew on ``ax``; reset the limits and the colour cycle."""
    legend = ax.get_legend()
    if legend is not None:
        legend.remove()
    for artist in [*ax.lines, *ax.collections, *ax.patches, *ax.texts, *ax.images,
                   *ax.artists, *ax.tables]:  # fmt: skip
        artist.remove()
    for text in (ax.title, ax._left_title, ax._right_title):
        text.set_text("")
    ax.set_xlabel("")
    ax.set_ylabel("")
    ax.set_prop_cycle(None)
    ax.relim()
    ax.set_autoscale_on(True)
    ax.autoscale_view()


def default_workers() -> int:
    """Renderers for this machine: one per usable core, none (render in this process)
    on a single core, where a second process would only add work."""
    try:
        cores = len(os.sched_getaffinity(0))
    except (AttributeError, OSError):
        cores = os.cpu_count() or 1
    return cores if cores >= 2 else 0


def _ignore_sigint() -> None:
    """Ctrl-C is the computing process's to handle (it stops the workers)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    if hasattr(signal, "pthread_sigmask"):
        signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGINT})


_TERMINATED: list[int] = []  # the server received SIGTERM


def _exit_on_sigterm(signum, frame) -> None:
    """The server's SIGTERM: exit through multiprocessing, which terminates the renderers.

    The SystemExit may land inside an import (matplotlib's warm-up), where a C extension
    turns it into an ImportError; :func:`_serve` then exits quietly all the same."""
    _TERMINATED.append(signum)
    raise SystemExit(1)


def _warm_up() -> None:
    """Import what every renderer needs, once, before they are forked: matplotlib and the
    report's figure modules (which import no SciPy: the server may have been forked
    before the computing process imported it, and never needs it).

    (Drawing a figure of each layout here, for the renderers to inherit its Axes, ticks
    and fonts, was measured: it cost the server more CPU than it saved the renderers.)"""
    import importlib

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot

    from ..viz import modes  # noqa: F401  (the mode-shape plot)

    for name in ("modeshapes", "t0_study", "table1", "table2", "u0_fit", "uvlm_lift"):
        importlib.import_module(f"{__package__}.{name}")
    for number in range(7, 16):
        importlib.import_module(f"{__package__}.fig{number:02d}")


def _serve(jobs, pipes, count: int, parent: int, prefix: str = "render") -> None:
    """The render server: import matplotlib, fork ``count`` renderers, watch them.

    ``pipes`` holds one writing end (a :class:`multiprocessing.connection.Connection`)
    per renderer; ``prefix`` names the renderer processes. It exits with status 0 once
    every renderer has ended normally (after the end marks on the queue), and with 1,
    terminating the others, when one dies or fails to start, or when ``parent`` (the
    computing process) is gone.
    """
    import multiprocessing

    _ignore_sigint()
    signal.signal(signal.SIGTERM, _exit_on_sigterm)
    try:
        _serve_renderers(jobs, pipes, count, parent, prefix)
    except BaseException:
        if not _TERMINATED:
            raise
        # stopped by the computing process: no traceback, whatever the signal interrupted
        for p in multiprocessing.active_children():
            p.terminate()
        os._exit(1)


def _serve_renderers(jobs, pipes, count: int, parent: int, prefix: str) -> None:
    """The body of :func:`_serve`: warm up, fork the renderers, watch them."""
    import multiprocessing
    from multiprocessing.connection import wait

    _warm_up()
    # the objects of the imports are the renderers' too: frozen, the renderers' garbage
    # collections neither traverse them (time) nor write to their pages (copy on write)
    gc.freeze()
    ctx = multiprocessing.get_context("fork")
    me = os.getpid()
    procs = [
        ctx.Process(target=_work, args=(jobs, pipes, k, me), daemon=True, name=f"{prefix}-{k}")
        for k in range(count)
    ]
    for p in procs:
        p.start()
    for conn in pipes:  # each renderer holds its own: its end of file is its reader's
        conn.close()
    waiting = {p.sentinel: p for p in procs}
    while waiting:
        for sentinel in wait(list(waiting), timeout=_POLL_S):
            p = waiting.pop(sentinel)
            p.join()
            if p.exitcode != 0:
                sys.exit(1)  # multiprocessing terminates the other (daemonic) renderers
        if os.getppid() != parent:
            sys.exit(1)


def _work(jobs, pipes, index: int, parent: int) -> None:
    """Renderer ``index``: render jobs from the queue until an end mark (None), then send
    the answers through ``pipes[index]``; return early when the server is gone.

    A job is ``(key, module name, data)``; an answer is ``(key, PNG bytes)``, or ``(key,
    None)`` when the rendering raised (the computing process then renders it itself).
    The answers are kept here until the end mark, so that a renderer never waits for the
    computing process while it still computes.
    """
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    conn = pipes[index]
    for k, other in enumerate(pipes):
        if k != index:
            other.close()
    answers: list[tuple[object, bytes | None]] = []
    while True:
        try:
            job = jobs.get(timeout=_POLL_S)
        except queue.Empty:
            if os.getppid() != parent:  # the server is gone: nobody will read the answers
                return
            continue
        if job is None:
            break
        key, modname, data = job
        try:
            answers.append((key, render(modname, data)))
        except Exception:
            answers.append((key, None))
    try:
        for answer in answers:
            conn.send(answer)
    except OSError:  # the computing process is gone (broken pipe)
        return
    finally:
        conn.close()


class Renderer:
    """Renders figures while the caller goes on computing.

    Parameters
    ----------
    workers : int
        Renderer processes. With ``workers >= 1`` and a platform that can fork, the
        render server is forked by :meth:`start` and renders each figure as soon as it
        is submitted; with ``0`` the figures are rendered in this process, by
        :meth:`results`.
    say : callable, optional
        Receives a line when figures have to be rendered here after all (a renderer
        died).
    """

    def __init__(self, workers: int, say: Callable[[str], None] | None = None) -> None:
        self.workers = max(0, int(workers))
        self.say = say or (lambda msg: None)
        self.jobs: dict[Hashable, tuple[str, object]] = {}
        self.server = None
        self._jobs = None
        self._pipes: list = []  # the reading ends, one per renderer
        #: A renderer's temporary folder: none, ever (the answers come by pipe).
        self._folder = None

    def start(self) -> None:
        """Fork the render server (if any); :meth:`cancel` stops it, also after a partial
        start."""
        import multiprocessing

        if self.workers < 1 or "fork" not in multiprocessing.get_all_start_methods():
            return
        import threading

        ctx = multiprocessing.get_context("fork")
        self._jobs = ctx.Queue()
        pipes = [ctx.Pipe(duplex=False) for _ in range(self.workers)]
        self._pipes = [reader for reader, _ in pipes]
        writers = [writer for _, writer in pipes]
        # With SIGINT blocked while the server is forked, a Ctrl-C stays pending for this
        # process (raised here when unblocked), and the server, born with it blocked,
        # ignores it before unblocking it (_ignore_sigint).
        block = hasattr(signal, "pthread_sigmask") and (
            threading.current_thread() is threading.main_thread()
        )
        if block:
            signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})
        try:
            self.server = ctx.Process(
                target=_serve,
                args=(self._jobs, writers, self.workers, os.getpid()),
                name="render-server",
            )
            gc.freeze()  # the server's collections leave this process's objects alone
            try:
                self.server.start()
            finally:
                gc.unfreeze()
        finally:
            for writer in writers:  # the renderers' ends: closed here, or no end of file
                writer.close()
            if block:
                signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGINT})

    def submit(self, key: Hashable, modname: str, data: object) -> None:
        """Render ``dragonwing.paper.<modname>.plot(data)`` (as :func:`render`) under ``key``."""
        if key in self.jobs:
            raise ValueError(f"figure {key!r} submitted twice")
        self.jobs[key] = (modname, data)
        if self.server is not None:
            self._jobs.put((key, modname, data))

    def results(self) -> dict[Hashable, bytes]:
        """{key: PNG bytes} of every submitted figure, in the order of submission."""
        got: dict[Hashable, bytes | None] = {}
        if self.server is not None:
            for _ in range(self.workers):
                self._jobs.put(None)  # one end mark per renderer, after every job
            try:
                got = self._collect()
            finally:
                self._stop()
        missing = [k for k in self.jobs if got.get(k) is None]
        if missing and self.server is not None:
            self.say(
                f"dragonwing reproduce: rendering {len(missing)} figure(s) in this process "
                f"(the render server ended with status {self.server.exitcode})"
            )
        for k in missing:
            got[k] = render(*self.jobs[k])
        return {k: got[k] for k in self.jobs}

    def _collect(self) -> dict[Hashable, bytes | None]:
        """Read the renderers' answers until every pipe has ended (its renderer has sent
        all and ended, or died: a half message at the end of a pipe is dropped)."""
        from multiprocessing.connection import wait

        got: dict[Hashable, bytes | None] = {}
        readers = list(self._pipes)
        idle = 0
        while readers:
            ready = wait(readers, timeout=_POLL_S)
            for conn in ready:
                try:
                    key, png_bytes = conn.recv()
                except (EOFError, OSError):
                    readers.remove(conn)
                    conn.close()
                    continue
                got[key] = png_bytes
            # the renderers end with the server; should a pipe stay open regardless,
            # give up on it soon after the server has ended
            idle = idle + 1 if not ready and self.server.exitcode is not None else 0
            if idle > 10:
                break
        return got

    def _stop(self) -> None:
        """Wait for the server after the end marks (it ends when its renderers have)."""
        self.server.join(timeout=10 * _POLL_S)
        self.cancel()

    def cancel(self) -> None:
        """Stop the server and its renderers, dropping what they have not rendered (after
        an error or Ctrl-C); a no-op once they have ended."""
        if self.server is None:
            return
        if self.server.exitcode is None:
            self.server.terminate()  # SIGTERM: the server terminates its renderers first
            self.server.join(timeout=10 * _POLL_S)
            if self.server.exitcode is None:
                self.server.kill()
                self.server.join()
        if self.server.exitcode != 0:
            # jobs no renderer took may be left in this process's feeder thread, blocked
            # on the pipe: do not wait for it at exit (reading them back here is unsafe: a
            # renderer killed while reading one leaves half a message in the pipe)
            self._jobs.cancel_join_thread()
        for conn in self._pipes:
            conn.close()
        self._pipes = []
