"""``dragonwing reproduce``: what the speed work must keep (issue 15, "Speed that slipped").

The render server leaves no temporary file or folder behind, even when the run is killed
with SIGKILL (the answers come by pipe); it is forked before the CLI imports SciPy and
the model, and neither it nor its renderers ever load them; the mode-shape figure is
drawn from the modes of the tables (one modal solution).
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from _procs import descendants as _descendants
from _procs import running as _running
from dragonwing.paper import _render

SMALL = (
    "[discretisation]\nnx = 5\nny = 3\n[time]\nsamples = 401\n"
    "[uvlm]\nchordwise_panels = 2\nspanwise_panels = 6\n"
)
HAS_PROC = Path("/proc/self/stat").exists()


@pytest.mark.skipif(not HAS_PROC, reason="needs /proc")
@pytest.mark.skipif(_render.default_workers() < 2, reason="renders in-process on one core")
def test_sigkill_of_reproduce_leaves_no_temporary_folder(tmp_path):
    """kill -9 of ``reproduce`` while its renderers run: nothing is left in the temporary
    folder (it was an empty ``dragonwing-render-*`` folder)."""
    tmp = tmp_path / "tmp"
    tmp.mkdir()
    cfg = tmp_path / "small.toml"
    cfg.write_text(SMALL)
    env = dict(os.environ, TMPDIR=str(tmp), TEMP=str(tmp), TMP=str(tmp))
    proc = subprocess.Popen(
        [sys.executable, "-m", "dragonwing.cli", "reproduce", "--config", str(cfg), "--out",
         str(tmp_path / "res")],
        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env,
    )  # fmt: skip
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and len(_descendants(proc.pid)) < 3:
        time.sleep(0.005)
    below = _descendants(proc.pid)
    assert len(below) >= 3, "the render server and two renderers"
    time.sleep(0.2)  # the renderers at work
    proc.kill()
    proc.wait()
    deadline = time.monotonic() + 5
    while time.monotonic() < deadline and any(_running(p) for p in below):
        time.sleep(0.05)
    left = [p for p in below if _running(p)]
    for p in left:  # do not leave them to the rest of the suite
        os.kill(p, signal.SIGKILL)
    assert not left
    assert sorted(p.name for p in tmp.iterdir()) == []


def _maps_scipy(pid: int) -> bool:
    """Whether process ``pid`` has SciPy's extension modules mapped (numpy's own BLAS,
    ``libscipy_openblas``, is not SciPy)."""
    try:
        return f"{os.sep}scipy{os.sep}" in Path(f"/proc/{pid}/maps").read_text()
    except OSError:
        return False


@pytest.mark.skipif(not HAS_PROC, reason="needs /proc")
@pytest.mark.skipif(_render.default_workers() < 2, reason="renders in-process on one core")
def test_the_render_processes_never_load_scipy(tmp_path):
    """The CLI forks the render server before it imports SciPy and the model, and the
    figures' data and modules need neither: the server imports matplotlib while the
    computing process imports SciPy, on the other core (it was forked after)."""
    cfg = tmp_path / "small.toml"
    cfg.write_text(SMALL)
    proc = subprocess.Popen(
        [sys.executable, "-m", "dragonwing.cli", "reproduce", "--config", str(cfg), "--out",
         str(tmp_path / "res")],
        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
    )  # fmt: skip
    seen: dict[int, bool] = {}
    deadline = time.monotonic() + 300
    while proc.poll() is None and time.monotonic() < deadline:
        for pid in _descendants(proc.pid):
            seen[pid] = seen.get(pid, False) or _maps_scipy(pid)
        time.sleep(0.01)
    if proc.poll() is None:
        proc.kill()
    assert proc.wait() == 0
    assert len(seen) == 3, "the render server and two renderers"
    assert not any(seen.values()), "a render process loaded SciPy"
    assert (tmp_path / "res" / "figures" / "modes.png").is_file()


def test_the_cli_parser_imports_no_scipy():
    """``dragonwing.cli.app`` (the parser and every command's flags) imports neither SciPy
    nor the model: reproduce forks its render server after it, before them."""
    code = (
        "import sys, dragonwing.cli.app\n"
        "print(sorted(m for m in ('scipy', 'dragonwing.model', 'dragonwing.aero') "
        "if m in sys.modules))\n"
    )
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert res.returncode == 0, res.stderr
    assert res.stdout.strip() == "[]"


def test_the_mode_shape_figure_draws_the_modes_of_the_tables(monkeypatch):
    """One modal solution: the figure's data holds the shapes of the (cached) modes the
    tables use, and drawing it solves nothing again."""
    import matplotlib.pyplot as plt
    import numpy as np

    from dragonwing import model
    from dragonwing.paper import modeshapes
    from dragonwing.params import Config, Discretisation

    cfg = Config(discretisation=Discretisation(nx=5, ny=3))
    data = modeshapes.compute(cfg)
    modes = model.build_modes(cfg.plate, cfg.discretisation)
    assert np.array_equal(data.panels.frequencies_hz, modes.frequencies_hz[:6])

    def no_solve(*args, **kwargs):
        raise AssertionError("the modes are solved again")

    monkeypatch.setattr(model, "build_modes", no_solve)
    ax = modeshapes.plot(data)
    try:
        assert len(ax.figure.axes) == 7  # six panels and the colour bar
    finally:
        plt.close(ax.figure)


def test_the_api_reproduce_runs_on_one_blas_thread(tmp_path, monkeypatch):
    """``reproduce()`` called from Python limits the BLAS as the CLI does (the t0 study
    took 3-4 times the CPU on a threaded BLAS, and the two paths are one)."""
    from threadpoolctl import threadpool_info, threadpool_limits

    from dragonwing.paper import report, t0_study
    from dragonwing.params import Config, Discretisation, TimeWindow

    seen = []
    real = t0_study.compute

    def spy(*args, **kwargs):
        seen.append({i["num_threads"] for i in threadpool_info() if i["user_api"] == "blas"})
        return real(*args, **kwargs)

    monkeypatch.setattr(t0_study, "compute", spy)
    monkeypatch.setattr(_render, "render", lambda modname, data: b"\x89PNG\r\n\x1a\n")
    cfg = Config(discretisation=Discretisation(nx=5, ny=3), time=TimeWindow(samples=401))
    with threadpool_limits(limits=2, user_api="blas"):  # a caller's threaded BLAS
        report.reproduce(
            tmp_path / "res", cfg, progress=lambda msg: None, t0_fractions=[0.5, 1.0], workers=0
        )
    assert seen == [{1}]
