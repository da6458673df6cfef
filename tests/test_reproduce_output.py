"""``dragonwing reproduce``: its output folder rule and the figures rendered in workers.

The folder: a second run on an existing folder is refused (exit 2, one line) unless
``--overwrite``, which replaces only the files reproduce writes. The render server
(:mod:`dragonwing.paper._render`): the bytes rendered in worker processes are those
rendered in this process; a renderer that dies or fails costs nothing but time; no
process outlives the run.
"""

from __future__ import annotations

import importlib
import io
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from _procs import descendants as _descendants
from _procs import running as _running
from dragonwing.cli import main
from dragonwing.errors import ParameterError
from dragonwing.paper import _render, modeshapes, t0_study, table1, table2, u0_fit, uvlm_lift
from dragonwing.paper._figures import Curve, FigureData
from dragonwing.paper.report import FIGURES, INCOMPLETE, OUTPUTS, reproduce
from dragonwing.params import Config, Discretisation, TimeWindow, Uvlm

#: A small run (its vortex lattice 2 x 6 panels: [uvlm] takes effect in the report).
SMALL = (
    "[discretisation]\nnx = 5\nny = 3\n[time]\nsamples = 401\n"
    "[uvlm]\nchordwise_panels = 2\nspanwise_panels = 6\n"
)
HAS_PROC = Path("/proc/self/stat").exists()


def _small() -> Config:
    return Config(
        discretisation=Discretisation(nx=5, ny=3),
        time=TimeWindow(samples=401),
        uvlm=Uvlm(chordwise_panels=2, spanwise_panels=6),
    )


def _snapshot(folder: Path) -> dict[str, tuple[bytes, int]]:
    """Every file below ``folder``: (bytes, mtime in ns)."""
    return {
        p.relative_to(folder).as_posix(): (p.read_bytes(), p.stat().st_mtime_ns)
        for p in folder.rglob("*")
        if p.is_file()
    }


def _run(capsys, *argv):
    code = main(list(argv))
    captured = capsys.readouterr()
    return code, captured.out, captured.err


# ---------------------------------------------------------------------------------------
# the output folder


@pytest.fixture(scope="module")
def done(tmp_path_factory):
    """A completed small run, with its configuration: (folder, config path)."""
    base = tmp_path_factory.mktemp("rep")
    cfg = base / "small.toml"
    cfg.write_text(SMALL)
    out = base / "res"
    assert main(["reproduce", "--config", str(cfg), "--out", str(out)]) == 0
    return out, cfg


def test_a_run_writes_exactly_its_outputs(done):
    out, _ = done
    assert set(_snapshot(out)) == set(OUTPUTS)  # the marker is gone, nothing else


def test_the_report_has_the_lattice_section_with_the_numbers_of_lift_and_the_api(done, capsys):
    """One number, two paths (issue 17, item 3c): the report's section on Eq. 31 against
    the vortex lattice, its figure and data file carry the numbers of ``dragonwing lift
    --air-model uvlm --json`` and ``dw.uvlm_lift`` for the run's configuration (the
    file's [uvlm] mesh included: 2 x 6 panels, where no mesh error is quoted)."""
    import dragonwing as dw
    from dragonwing.config import load

    out, cfg = done
    capsys.readouterr()
    assert main(["lift", "--air-model", "uvlm", "--json", "--config", str(cfg)]) == 0
    cli = json.loads(capsys.readouterr().out)
    api = dw.uvlm_lift(load(cfg))
    cmp = uvlm_lift.compute(load(cfg))
    for key, value in api.summary.items():
        assert cli[key] == value == cmp.summary[key], key
    assert cli["lift_N"] == api.lift.tolist() == cmp.lift_uvlm.tolist()
    assert cli["lift_eq31_N"] == cmp.lift_eq31.tolist()
    md = (out / "report.md").read_text()
    assert md.index("## Figures 7-15") < md.index("## The paper's lift against the vortex")
    assert f"**Verdict.** {cmp.verdict}" in md and "above the vortex lattice's" in md
    assert f"| peak ratio UVLM / Eq. 31 | {cli['peak_ratio_uvlm_to_eq31']:.4f} |" in md
    assert f"| {cli['rms_difference_to_eq31_rms']:.4f} |" in md
    assert "2 x 6 panels" in md and "not quoted" in md and "(this run's)" not in md
    assert "![Eq. 31 against the vortex lattice" in md
    html = (out / "report.html").read_text()
    assert '<img alt="Eq. 31 against the vortex lattice' in html and "Mesh error" not in html
    rows = (out / "data" / "uvlm_lift.csv").read_text().splitlines()
    assert rows[0] == "t_s,lift_uvlm_N,lift_eq31_N,lift_eq31_circulatory_N,lift_eq31_added_mass_N"
    got = np.array([[float(v) for v in r.split(",")] for r in rows[1:]])
    assert [f"{v:.9g}" for v in got[:, 1]] == [f"{v:.9g}" for v in cli["lift_N"]]
    assert [f"{v:.9g}" for v in got[:, 2]] == [f"{v:.9g}" for v in cli["lift_eq31_N"]]
    np.testing.assert_allclose(got[:, 3] + got[:, 4], got[:, 2], rtol=1e-7, atol=1e-15)
    assert (out / "figures" / "uvlm_lift.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_the_lattice_keys_are_checked_before_any_output(tmp_path, capsys):
    """[uvlm] is the report's (its flapping keys are refused by name) and is checked with
    the rest, before any work: a step beyond the wake's limit exits 2, nothing written."""
    for body, name in (("cycles = 2", "uvlm.cycles"), ("time_step = 1.0", "uvlm.time_step")):
        cfg = tmp_path / "bad.toml"
        cfg.write_text(f"[uvlm]\n{body}\n")
        out = tmp_path / "res"
        code, stdout, err = _run(capsys, "reproduce", "--config", str(cfg), "--out", str(out))
        assert code == 2 and stdout == "" and err.count("\n") == 1 and name in err, err
        assert not out.exists()


def test_a_second_run_on_the_folder_is_refused(done, capsys):
    out, cfg = done
    capsys.readouterr()
    before = _snapshot(out)
    code, stdout, err = _run(capsys, "reproduce", "--config", str(cfg), "--out", str(out))
    assert code == 2 and stdout == ""
    assert err.count("\n") == 1 and "--out" in err and "--overwrite" in err, err
    assert "Traceback" not in err
    assert _snapshot(out) == before  # nothing written, not even the marker


def test_overwrite_replaces_only_the_runs_files(tmp_path, capsys):
    """With --overwrite a user's files in the folder (top level and in the run's own
    subfolders) keep their bytes and times; a stale marker of an interrupted run goes."""
    cfg = tmp_path / "small.toml"
    cfg.write_text(SMALL)
    out = tmp_path / "res"
    (out / "tables").mkdir(parents=True)
    (out / "notes.txt").write_text("my notes")
    (out / "tables" / "mine.csv").write_text("a,b\n1,2\n")
    (out / INCOMPLETE).write_text("left by an interrupted run")
    user = {k: v for k, v in _snapshot(out).items() if k != INCOMPLETE}
    code, _, err = _run(capsys, "reproduce", "--config", str(cfg), "--out", str(out))
    assert code == 2 and "--overwrite" in err
    code, _, err = _run(capsys, "reproduce", "--config", str(cfg), "--out", str(out), "--overwrite")
    assert code == 0, err
    after = _snapshot(out)
    assert {k: after[k] for k in user} == user
    assert set(after) == set(OUTPUTS) | set(user)


def test_the_folder_is_created_only_in_an_existing_folder(tmp_path, capsys):
    out = tmp_path / "missing" / "res"
    code, _, err = _run(capsys, "reproduce", "--out", str(out))
    assert code == 2 and err.count("\n") == 1 and "--out" in err and "existing folder" in err
    assert not (tmp_path / "missing").exists()


def test_an_input_is_never_one_of_the_outputs(done, tmp_path, capsys):
    """--config FOLDER/config.toml with --out FOLDER --overwrite would replace the input."""
    out, _ = done
    before = _snapshot(out)
    code, _, err = _run(
        capsys, "reproduce", "--config", str(out / "config.toml"), "--out", str(out),
        "--overwrite",
    )  # fmt: skip
    assert code == 2 and err.count("\n") == 1 and "config.toml" in err, err
    assert _snapshot(out) == before


def test_the_api_applies_the_same_rule(tmp_path):
    (tmp_path / "keep.txt").write_text("x")
    with pytest.raises(ParameterError, match="out_dir") as info:
        reproduce(tmp_path, _small(), progress=lambda m: None, t0_fractions=[1.0], workers=0)
    assert "overwrite" in str(info.value)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["keep.txt"]
    with pytest.raises(ParameterError, match="out_dir"):
        reproduce("", _small(), progress=lambda m: None, workers=0)


# ---------------------------------------------------------------------------------------
# the figures rendered in workers


@pytest.fixture(scope="module")
def jobs() -> dict[str, tuple[str, object]]:
    """Every figure of a small run: {name: (module, data)}."""
    cfg = _small()
    out = {
        "table1": ("table1", table1.compute(cfg)),
        "table2": ("table2", table2.compute(cfg)),
        "modes": ("modeshapes", modeshapes.compute(cfg)),
        "u0_fit": ("u0_fit", u0_fit.compute(cfg)),
        "t0_study": ("t0_study", t0_study.compute(cfg, fractions=[0.5, 1.0])),
        "uvlm_lift": ("uvlm_lift", uvlm_lift.compute(cfg)),
    }
    for modname in FIGURES.values():
        out[modname] = (
            modname,
            importlib.import_module(f"dragonwing.paper.{modname}").compute(cfg),
        )
    return out


@pytest.fixture(scope="module")
def here(jobs) -> dict[str, bytes]:
    """The same figures rendered in this process (the reference)."""
    return {name: _render.render(*job) for name, job in jobs.items()}


def _rendered(jobs, workers: int) -> tuple[dict[str, bytes], _render.Renderer]:
    r = _render.Renderer(workers)
    r.start()
    folder = r._folder
    try:
        for name, (modname, data) in jobs.items():
            r.submit(name, modname, data)
        got = r.results()
        assert folder is None or not Path(folder).exists()  # its temporary files are gone
        return got, r
    except BaseException:
        r.cancel()
        raise


@pytest.mark.skipif(sys.platform == "win32", reason="needs fork")
@pytest.mark.parametrize("workers", [1, 2])
def test_workers_render_the_same_bytes_as_this_process(jobs, here, workers):
    got, r = _rendered(jobs, workers)
    assert r.server is not None and r.server.exitcode == 0
    assert list(got) == list(jobs)  # in the order of submission
    for name in jobs:
        assert got[name] == here[name], name
        assert got[name].startswith(b"\x89PNG\r\n\x1a\n")


def test_png_pixels_are_those_of_the_default_compression(jobs, here):
    """The faster zlib level changes the bytes of the PNG files, not their pixels."""
    import matplotlib.pyplot as plt
    from PIL import Image

    for name, (modname, data) in jobs.items():
        ax = importlib.import_module(f"dragonwing.paper.{modname}").plot(data)
        buf = io.BytesIO()
        ax.figure.savefig(buf, format="png", dpi=_render.DPI)  # PIL's default level
        plt.close(ax.figure)
        default = np.asarray(Image.open(io.BytesIO(buf.getvalue())))
        fast = np.asarray(Image.open(io.BytesIO(here[name])))
        assert fast.shape == default.shape and np.array_equal(fast, default), name


def test_kept_axes_draw_the_pixels_of_a_new_figure_in_any_order(jobs, here):
    """render() draws the single-Axes figures on one kept Axes per layout (issue 15:
    reproduce under 3 s): no figure is left open per render, and each figure's bytes do
    not depend on what was drawn on that Axes before (here: the reverse order)."""
    import matplotlib.pyplot as plt

    before = set(plt.get_fignums())
    for name in reversed(list(jobs)):
        assert _render.render(*jobs[name]) == here[name], name
    kept = {key: ax.figure for key, ax in _render._KEPT.items()}
    assert set(kept) == set(_render.LAYOUTS)  # one per layout, each reused
    assert set(plt.get_fignums()) - before <= {f.number for f in kept.values()}
    # outside render(), a plot function still makes a new figure of its own
    ax = importlib.import_module("dragonwing.paper.fig08").plot(jobs["fig08"][1])
    assert ax.figure not in kept.values()
    plt.close(ax.figure)


def test_png_writer_round_trips_and_states_the_resolution():
    from PIL import Image

    rng = np.random.default_rng(3)
    rgba = rng.integers(0, 256, (7, 5, 4), dtype=np.uint8)
    data = _render.encode_png(rgba.tobytes(), 5, 7, 150, "Matplotlib version0")
    with Image.open(io.BytesIO(data)) as im:
        assert im.mode == "RGBA" and im.size == (5, 7)
        assert np.array_equal(np.asarray(im), rgba)
        assert im.info["Software"] == "Matplotlib version0"
        assert im.info["dpi"] == pytest.approx((150, 150), abs=0.05)


def test_no_workers_render_here(jobs, here):
    got, r = _rendered(jobs, 0)
    assert r.server is None and got == here


@pytest.mark.skipif(sys.platform == "win32", reason="needs fork")
def test_a_killed_renderer_costs_only_time(jobs, here, monkeypatch):
    """A renderer killed (the OOM killer, kill -9) mid-run: the server ends, and this
    process renders what is missing; the bytes are the same."""
    parent = os.getpid()
    real = _render.render

    def dying(modname, data):
        if os.getpid() != parent and modname == "fig08":
            os.kill(os.getpid(), signal.SIGKILL)
        return real(modname, data)

    monkeypatch.setattr(_render, "render", dying)
    notes = []
    r = _render.Renderer(2, notes.append)
    r.start()
    for name, (modname, data) in jobs.items():
        r.submit(name, modname, data)
    got = r.results()
    assert r.server.exitcode == 1 and notes and "rendering" in notes[0]
    assert got == here


@pytest.mark.skipif(sys.platform == "win32", reason="needs fork")
def test_an_error_in_a_renderer_is_raised_here(jobs, monkeypatch):
    def failing(modname, data):
        raise ValueError(f"cannot draw {modname}")

    monkeypatch.setattr(_render, "render", failing)
    r = _render.Renderer(2)
    r.start()
    r.submit("t", *jobs["table1"])
    with pytest.raises(ValueError, match="cannot draw table1"):
        r.results()
    assert r.server.exitcode == 0  # the server and its renderers ended normally


@pytest.mark.skipif(not HAS_PROC, reason="needs /proc")
def test_cancel_stops_the_server_and_its_renderers(jobs):
    r = _render.Renderer(2)
    r.start()
    r.submit("modes", *jobs["modes"])
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and len(_descendants(r.server.pid)) < 2:
        time.sleep(0.01)
    below = _descendants(r.server.pid) | {r.server.pid}
    assert len(below) == 3
    r.cancel()
    deadline = time.monotonic() + 5
    while time.monotonic() < deadline and any(_running(p) for p in below):
        time.sleep(0.02)
    assert not [p for p in below if _running(p)]


@pytest.mark.skipif(not HAS_PROC, reason="needs /proc")
@pytest.mark.skipif(_render.default_workers() < 2, reason="renders in-process on one core")
def test_sigkill_of_reproduce_leaves_no_render_process(tmp_path):
    cfg = tmp_path / "small.toml"
    cfg.write_text(SMALL)
    proc = subprocess.Popen(
        [sys.executable, "-m", "dragonwing.cli", "reproduce", "--config", str(cfg), "--out",
         str(tmp_path / "res")],
        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
    )  # fmt: skip
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and len(_descendants(proc.pid)) < 3:
        time.sleep(0.005)
    below = _descendants(proc.pid)
    assert len(below) >= 3, "the render server and two renderers"
    proc.kill()
    proc.wait()
    deadline = time.monotonic() + 5
    while time.monotonic() < deadline and any(_running(p) for p in below):
        time.sleep(0.05)
    left = [p for p in below if _running(p)]
    for p in left:  # do not leave them to the rest of the suite
        os.kill(p, signal.SIGKILL)
    assert not left


# ---------------------------------------------------------------------------------------
# the data CSVs


def _csv_reference(data) -> str:
    """FigureData.to_csv as it was (numpy scalars formatted one by one)."""
    lines = ["curve,x,y\n"]
    for c in data.curves:
        for xv, yv in zip(c.x, c.y, strict=True):
            lines.append(f"{c.label},{xv:.9g},{yv:.9g}\n")
    return "".join(lines)


def test_data_csv_bytes_are_those_of_the_reference_formatting(jobs):
    for modname in FIGURES.values():
        data = jobs[modname][1]
        assert data.to_csv() == _csv_reference(data), modname
    odd = np.array([np.inf, -np.inf, np.nan, 0.0, -0.0, 5e-324, 1.7976931348623157e308,
                    123456789.5, 1 / 3, -2.5e-7, 1e16, 0.1 + 0.2])  # fmt: skip
    data = FigureData(7, "t", "x", "y", (Curve('p0 = 5 %, a "b"', odd, odd[::-1]),))
    assert data.to_csv() == _csv_reference(data)


# ---------------------------------------------------------------------------------------
# what the computing process imports


@pytest.mark.skipif(_render.default_workers() < 2, reason="renders in-process on one core")
def test_the_computing_process_imports_neither_matplotlib_nor_the_hull(tmp_path):
    """The figures are drawn in the render processes (matplotlib is theirs alone), and the
    exact sweep of the u0 fit stays below the size where it needs scipy.spatial's hull."""
    cfg = tmp_path / "small.toml"
    cfg.write_text(SMALL)
    code = (
        "import sys\n"
        "from dragonwing.cli import main\n"
        f"assert main(['reproduce', '--config', {str(cfg)!r}, '--out', "
        f"{str(tmp_path / 'res')!r}]) == 0\n"
        "print(sorted(m for m in ('matplotlib', 'scipy.spatial') if m in sys.modules))\n"
    )
    res = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=False, timeout=600
    )
    assert res.returncode == 0, res.stderr[-2000:]
    assert res.stdout.strip().splitlines()[-1] == "[]"


def test_render_server_stopped_during_its_imports_exits_quietly(tmp_path):
    """SIGTERM while the render server imports matplotlib (as when Ctrl-C stops a
    ``reproduce`` that has just started): a C extension turns the SystemExit into an
    ImportError; the server must still exit with status 1 and no traceback (seen in CI)."""
    import subprocess
    import sys
    import textwrap

    script = textwrap.dedent(
        """
        import multiprocessing, os, signal, time
        from dragonwing.paper import _render

        def warm_up():
            try:
                os.kill(os.getpid(), signal.SIGTERM)
                time.sleep(10)
            except SystemExit as exc:
                raise ImportError("initialization failed") from exc

        _render._warm_up = warm_up
        ctx = multiprocessing.get_context("fork")
        p = ctx.Process(target=_render._serve, args=(None, None, 1, os.getpid(), "."))
        p.start()
        p.join(20)
        print(p.exitcode)
        """
    )
    done = subprocess.run(
        [sys.executable, "-c", script], capture_output=True, text=True, timeout=60, cwd=tmp_path
    )
    assert done.stdout.strip() == "1", (done.stdout, done.stderr)
    assert "Traceback" not in done.stderr, done.stderr
