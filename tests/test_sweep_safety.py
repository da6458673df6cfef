"""The sweep's files and processes (issue 15): one lock per output, chunks of one study,
no file destroyed that the user did not name, the format by the extension, one-line
errors for a killed worker, a full disk and a study too large to count."""

from __future__ import annotations

import errno
import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from dragonwing.cli import main
from dragonwing.errors import ParameterError
from dragonwing.studies import runner
from dragonwing.studies.runner import run_study, usable_cores
from dragonwing.studies.study import load_study, loads_study

#: A study slow enough to be caught running (chunks of one case of ~20 ms).
SLOW = """
[study]
chunk = 1
[base.discretisation]
nx = 5
ny = 4
[base.time]
samples = 4001
[base.lift]
maxima = "pointwise"
[design]
kind = "montecarlo"
n = {n}
seed = {seed}
[design.variables.h]
key = "plate.thickness"
distribution = "uniform"
low = 3e-4
high = 6e-4
[outputs]
names = ["frequencies", "xi"]
modes = 3
"""

#: A small, quick study.
QUICK = """
[study]
chunk = 2
[base.discretisation]
nx = 3
ny = 2
[[axis]]
key = "plate.thickness"
linspace = [4e-4, 6e-4, 5]
"""


def _cmd(study: Path, out: Path, *extra: str) -> list[str]:
    return [sys.executable, "-m", "dragonwing.cli", "sweep", str(study), "--out", str(out),
            "--quiet", *extra]  # fmt: skip


def _chunks(out: Path) -> int:
    return len(list(out.with_name(out.name + ".parts").glob("chunk-*.npz")))


def _wait_for_chunks(proc: subprocess.Popen, out: Path, n: int) -> None:
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and _chunks(out) < n and proc.poll() is None:
        time.sleep(0.005)
    assert proc.poll() is None and _chunks(out) >= n, "the run ended before it was caught"


def _cli(capsys, *args: str) -> tuple[int, str, str]:
    code = main(["sweep", *args])
    captured = capsys.readouterr()
    return code, captured.out, captured.err


# --- 1. two sweeps on one --out ---------------------------------------------------------


def test_two_sweeps_on_one_out_cannot_mix_their_results(tmp_path):
    """The issue's repro: study 1 runs, study 2 (another seed) and study 1 again on the same
    --out are refused with one line naming the holder; after a kill, --resume of study 2
    refuses study 1's parts, and --overwrite gives study 2's own values."""
    one, two = tmp_path / "one.toml", tmp_path / "two.toml"
    one.write_text(SLOW.format(n=400, seed=1))  # long enough to be caught running (8 s)
    two.write_text(SLOW.format(n=6, seed=2))
    out = tmp_path / "mix.nc"
    first = subprocess.Popen(_cmd(one, out), stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    try:
        _wait_for_chunks(first, out, 1)
        for study in (two, one):  # another study; the same study twice
            res = subprocess.run(_cmd(study, out), capture_output=True, text=True, timeout=120)
            assert res.returncode == 2, res.stderr
            assert res.stderr.count("\n") == 1, res.stderr
            assert f"process {first.pid} holds" in res.stderr and str(out) in res.stderr
            assert first.poll() is None  # the first run goes on undisturbed
    finally:
        first.kill()
        first.communicate()
    assert _chunks(out) >= 1 and not out.exists()
    res = subprocess.run(_cmd(two, out, "--resume"), capture_output=True, text=True, timeout=120)
    assert res.returncode == 2 and "--resume" in res.stderr and "same study" in res.stderr
    res = subprocess.run(_cmd(two, out, "--overwrite", "--json"), capture_output=True,
                         text=True, timeout=120)  # fmt: skip
    assert res.returncode == 0, res.stderr
    assert json.loads(res.stdout)["computed"] == 6
    own = run_study(load_study(two))
    with xr.open_dataset(out) as back:
        np.testing.assert_array_equal(back["xi"].values, own["xi"].values)
        np.testing.assert_array_equal(back["h"].values, own["h"].values)
    assert not (tmp_path / ".mix.nc.lock").exists()  # the lock file goes with its run


def test_a_chunk_of_another_study_is_never_reused(tmp_path):
    """Each chunk carries its study's digest: a foreign chunk in the parts folder (as two
    runs on one output left them) is recomputed on --resume, not used."""
    a, b = loads_study(SLOW.format(n=6, seed=1)), loads_study(SLOW.format(n=6, seed=2))
    stop = lambda k: (_ for _ in ()).throw(KeyboardInterrupt)  # noqa: E731
    for study, name in ((a, "a.nc"), (b, "b.nc")):
        with pytest.raises(KeyboardInterrupt):
            run_study(study, tmp_path / name, on_chunk=stop)
    parts_a, parts_b = tmp_path / "a.nc.parts", tmp_path / "b.nc.parts"
    assert (parts_a / "chunk-000000.npz").exists() and (parts_b / "chunk-000000.npz").exists()
    shutil.copy(parts_b / "chunk-000000.npz", parts_a / "chunk-000000.npz")  # b's values
    report = {}
    ds = run_study(a, tmp_path / "a.nc", resume=True, report=report)
    assert report["reused"] == 0 and report["computed"] == 6
    ref = run_study(a)
    np.testing.assert_array_equal(ds["xi"].values, ref["xi"].values)


def test_a_stale_lock_of_a_dead_process_is_no_refusal(tmp_path):
    dead = subprocess.Popen([sys.executable, "-c", "pass"])
    dead.wait()
    lock = tmp_path / ".q.nc.lock"
    lock.write_text(f"{dead.pid}\n")
    run_study(loads_study(QUICK), tmp_path / "q.nc")
    assert (tmp_path / "q.nc").is_file() and not lock.exists()


def test_the_lock_is_held_for_the_whole_run(tmp_path):
    """In process: while a run stores its chunks, another run on its output is refused."""
    study = loads_study(QUICK)
    out = tmp_path / "held.nc"
    seen = []

    def second(k):
        with pytest.raises(ParameterError, match=f"process {os.getpid()} holds"):
            run_study(study, out, overwrite=True)
        seen.append(k)

    run_study(study, out, on_chunk=second)
    assert seen == [0, 1, 2] and out.is_file()


# --- 2. never destroy a file the user did not name as this study's output ----------------


def test_existing_files_are_never_replaced_without_overwrite(tmp_path, capsys):
    study = tmp_path / "s.toml"
    study.write_text(QUICK)
    notes, user_nc, table = tmp_path / "notes.txt", tmp_path / "user.nc", tmp_path / "t.csv"
    notes.write_text("my notes\n")
    user_nc.write_bytes(b"not a study result")
    table.write_text("a,b\n1,2\n")
    for args in (["--out", str(notes)], ["--out", str(notes), "--resume"],
                 ["--out", str(study)], ["--out", str(study), "--overwrite"],
                 ["--out", str(user_nc)], ["--out", str(user_nc), "--resume"],
                 ["--csv", str(table)], ["--csv", str(study), "--overwrite"]):  # fmt: skip
        code, out, err = _cli(capsys, str(study), "--quiet", *args)
        assert code == 2 and err.count("\n") == 1 and out == "", (args, err)
    assert notes.read_text() == "my notes\n" and study.read_text() == QUICK
    assert user_nc.read_bytes() == b"not a study result" and table.read_text() == "a,b\n1,2\n"
    code, _, err = _cli(capsys, str(study), "--quiet", "--csv", str(table), "--overwrite")
    assert code == 0, err
    assert table.read_text().startswith("plate.thickness,frequencies_1")
    assert not list(tmp_path.glob(".*"))  # no temporaries, no lock files left


def test_an_output_equal_to_an_input_is_refused_even_with_overwrite(tmp_path, capsys):
    """The load file (and the base file, --config) the study names is an input."""
    (tmp_path / "load.csv").write_text("t,p\n0,0\n0.001,5\n0.002,0\n")
    (tmp_path / "wing.nc").write_text("[plate]\nthickness = 4e-4\n")  # a TOML, oddly named
    text = QUICK + '[base]\nfile = "wing.nc"\n[base.pulse]\nshape = "file"\nfile = "load.csv"\n'
    text += '[outputs]\nnames = ["max_tip"]\n'  # an output that reads the load file
    study = tmp_path / "s.toml"
    study.write_text(text)
    cwd = os.getcwd()
    os.chdir(tmp_path)  # pulse.file is relative to where the run starts
    try:
        (tmp_path / "cfg.csv").write_text("[plate]\ndensity = 1000.0\n")  # --config, oddly named
        for args, name in ((["--csv", "load.csv"], "load.csv"),
                           (["--out", str(tmp_path / "wing.nc")], "wing.nc"),
                           (["--config", "cfg.csv", "--csv", "cfg.csv"], "cfg.csv")):  # fmt: skip
            code, _, err = _cli(capsys, str(study), "--quiet", "--overwrite", *args)
            assert code == 2 and "another path than the input" in err and name in err, err
    finally:
        os.chdir(cwd)
    assert (tmp_path / "load.csv").read_text().startswith("t,p")
    assert (tmp_path / "wing.nc").read_text().startswith("[plate]")
    assert (tmp_path / "cfg.csv").read_text().startswith("[plate]")


@pytest.mark.parametrize(
    "manifest",
    [
        json.dumps({"digest": "x"}),  # any parseable manifest.json is not dragonwing's
        json.dumps({"format": runner.PARTS_FORMAT, "digest": "x"}),  # ours, with a user file
    ],
)
def test_a_parts_folder_with_foreign_files_is_left_alone(tmp_path, capsys, manifest):
    study = tmp_path / "s.toml"
    study.write_text(QUICK)
    parts = tmp_path / "x.nc.parts"
    parts.mkdir()
    (parts / "manifest.json").write_text(manifest)
    (parts / "thesis.tex").write_text("three years")
    for extra in ((), ("--overwrite",), ("--resume",)):
        code, _, err = _cli(capsys, str(study), "--quiet", "--out", str(tmp_path / "x.nc"), *extra)
        assert code == 2 and err.count("\n") == 1 and "left alone" in err, err
    assert (parts / "thesis.tex").read_text() == "three years"
    assert (parts / "manifest.json").read_text() == manifest


def test_overwrite_removes_only_dragonwings_own_parts(tmp_path):
    """An unfinished run's parts are kept without --overwrite (--resume or --overwrite),
    and --overwrite removes them (the folder is dragonwing's: only its files)."""
    study = loads_study(QUICK)
    out = tmp_path / "p.nc"
    with pytest.raises(KeyboardInterrupt):
        run_study(study, out, on_chunk=lambda k: (_ for _ in ()).throw(KeyboardInterrupt))
    manifest = json.loads((tmp_path / "p.nc.parts" / "manifest.json").read_text())
    assert manifest["format"] == runner.PARTS_FORMAT and manifest["digest"] == study.digest
    with pytest.raises(ParameterError, match="--resume continues it"):
        run_study(study, out)
    run_study(study, out, overwrite=True)
    assert out.is_file() and not (tmp_path / "p.nc.parts").exists()


# --- 3./4. the format by the extension; no output; the folder must exist ----------------


def test_format_follows_the_extension_and_no_output_is_refused_first(tmp_path, capsys,
                                                                     monkeypatch):  # fmt: skip
    study = tmp_path / "s.toml"
    study.write_text(QUICK)

    def never(*args, **kwargs):
        raise AssertionError("a case was computed")

    monkeypatch.setattr(runner, "evaluate", never)
    for args, words in (([], "--out FILE.nc and/or --csv FILE.csv"),
                        (["--out", str(tmp_path / "x.csv")], "ending in .nc"),
                        (["--out", str(tmp_path / "x.h5")], "ending in .nc"),
                        (["--csv", str(tmp_path / "x.nc")], "ending in .csv")):  # fmt: skip
        code, _, err = _cli(capsys, str(study), "--quiet", *args)
        assert code == 2 and err.count("\n") == 1 and words in err, err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s.toml"]


def test_missing_output_folders_get_the_one_rule(tmp_path, capsys):
    study = tmp_path / "s.toml"
    study.write_text(QUICK)
    for flag, name in (("--out", "x.nc"), ("--csv", "x.csv")):
        path = tmp_path / "nodir" / name
        code, _, err = _cli(capsys, str(study), "--quiet", flag, str(path))
        assert code == 2 and err == (
            f"dragonwing: error: {flag} = {str(path)!r} is not allowed: must be a path in an "
            f"existing folder ({tmp_path / 'nodir'} does not exist)\n"
        )
    assert not (tmp_path / "nodir").exists()


# --- 5. --jobs beyond the cores --------------------------------------------------------


def test_jobs_beyond_the_usable_cores_are_capped_with_one_warning(tmp_path, capsys):
    study = tmp_path / "s.toml"
    study.write_text(QUICK)
    code, out, err = _cli(capsys, str(study), "--quiet", "--json", "--jobs", "1024",
                          "--csv", str(tmp_path / "j.csv"))  # fmt: skip
    assert code == 0
    cores = usable_cores()
    assert err == (
        f"dragonwing: warning: --jobs 1024 is more than the {cores} usable cores "
        f"(os.sched_getaffinity): running at most {cores} worker processes\n"
    )
    data = json.loads(out)
    assert 1 <= data["jobs"] <= cores and data["warnings"]


def test_jobs_with_a_remote_scheduler_is_refused_not_ignored(tmp_path, capsys):
    study = tmp_path / "s.toml"
    study.write_text(QUICK)
    code, _, err = _cli(capsys, str(study), "--quiet", "--csv", str(tmp_path / "d.csv"),
                        "--dask", "tcp://127.0.0.1:9", "--jobs", "4")  # fmt: skip
    assert code == 2 and "--jobs" in err and "remote" in err, err


# --- 6. a study too large to make ------------------------------------------------------


def test_cases_are_counted_before_any_array_is_made(tmp_path, capsys, monkeypatch):
    real = np.linspace

    def bounded(start, stop, num=50, *args, **kwargs):
        if num > 10**6:  # what would be a MemoryError (8 GB) on a real run
            raise MemoryError(f"linspace of {num}")
        return real(start, stop, num, *args, **kwargs)

    monkeypatch.setattr(np, "linspace", bounded)
    study = tmp_path / "big.toml"
    study.write_text(QUICK.replace("linspace = [4e-4, 6e-4, 5]",
                                   "linspace = [1e-4, 1e-3, 1000000000]"))  # fmt: skip
    for extra in ((), ("--yes",)):
        code, _, err = _cli(capsys, str(study), "--quiet", "--out", str(tmp_path / "b.nc"), *extra)
        assert code == 2 and err.count("\n") == 1, err
        assert "axis[0].linspace (plate.thickness) = 1000000000" in err
        assert ("study.max_cases = 100000" if not extra else "even with --yes") in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["big.toml"]  # nothing written
    design = SLOW.format(n=10**9, seed=1)
    with pytest.raises(ParameterError, match="design.n"):
        loads_study(design, yes=True)


def test_the_study_file_is_bounded_before_it_is_read(tmp_path):
    big = tmp_path / "big.toml"
    big.write_bytes(b"#" * (2 << 20))
    with pytest.raises(ParameterError, match=r"study file.*at most 1 MiB"):
        load_study(big)


# --- 7. a killed worker ----------------------------------------------------------------


def _children(pid: int) -> list[int]:
    out = []
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        if int(fields[1]) == pid:
            out.append(int(stat.parent.name))
    return out


@pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="needs /proc")
def test_a_killed_worker_is_one_line_and_resume_continues(tmp_path):
    study = tmp_path / "w.toml"
    study.write_text(SLOW.format(n=40, seed=3))
    out = tmp_path / "w.nc"
    proc = subprocess.Popen(_cmd(study, out, "--jobs", "2"), stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)  # fmt: skip
    try:
        _wait_for_chunks(proc, out, 1)
        workers = [w for c in _children(proc.pid) for w in _children(c)]  # below the forkserver
        assert workers
        os.kill(workers[0], signal.SIGKILL)  # as the OOM killer would
        stdout, stderr = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.communicate()
    assert proc.returncode == 1 and stdout == ""
    assert stderr.count("\n") == 1, stderr
    assert "worker process died" in stderr and "--resume" in stderr, stderr
    saved = _chunks(out)
    assert f"{saved} of 40 chunks are saved" in stderr and saved >= 1
    res = subprocess.run(_cmd(study, out, "--resume", "--json"), capture_output=True,
                         text=True, timeout=120)  # fmt: skip
    assert res.returncode == 0, res.stderr
    assert json.loads(res.stdout)["reused"] == saved
    with xr.open_dataset(out) as back:
        np.testing.assert_array_equal(back["xi"].values, run_study(load_study(study))["xi"].values)


# --- 8. a full disk --------------------------------------------------------------------


def _enospc(*args, **kwargs):
    raise OSError(errno.ENOSPC, "No space left on device")


@pytest.mark.parametrize("where", ["chunk", "netcdf", "csv"])
def test_every_write_error_names_the_path(tmp_path, capsys, monkeypatch, where):
    study = tmp_path / "s.toml"
    study.write_text(QUICK)
    out, csv = tmp_path / "full.nc", tmp_path / "full.csv"
    if where == "chunk":
        monkeypatch.setattr(np, "savez", _enospc)
        args, path = ["--out", str(out)], tmp_path / "full.nc.parts" / "chunk-000000.npz"
    elif where == "netcdf":
        monkeypatch.setattr(xr.Dataset, "to_netcdf", _enospc)
        args, path = ["--out", str(out)], out
    else:
        monkeypatch.setattr(runner, "_finish", _enospc)
        args, path = ["--csv", str(csv)], csv
    code, _, err = _cli(capsys, str(study), "--quiet", *args)
    assert code == 2
    assert err == f"dragonwing: error: cannot write {path}: No space left on device\n"
    assert not out.exists() and not csv.exists()
    assert not [p for p in tmp_path.iterdir() if p.name.endswith(".tmp")]


# --- 9. the same class of defect elsewhere in studies/ ---------------------------------


def test_an_outline_in_a_study_is_relative_to_the_study_file(tmp_path, monkeypatch):
    """As base.file (and plate.outline in a configuration file): not the working folder,
    which would read another file, or none, depending on where the sweep starts."""
    (tmp_path / "w.csv").write_text("x,y_le,y_te\n0,0,0.009\n0.012,0,0.009\n0.03,0,0.009\n")
    text = ('[base.plate]\noutline = "w.csv"\n[base.discretisation]\nnx = 3\nny = 2\n'
            '[[axis]]\nkey = "plate.thickness"\nvalues = [4e-4]\n')  # fmt: skip
    (tmp_path / "s.toml").write_text(text)
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)
    study = load_study(tmp_path / "s.toml")
    assert Path(study.base.plate.outline).resolve() == (tmp_path / "w.csv").resolve()
    assert str(tmp_path / "w.csv") in study.inputs


def test_axes_table_with_another_name_is_refused(tmp_path):
    text = '[axes.E]\nname = "F"\nkey = "plate.youngs_modulus"\nvalues = [5e9]\n'
    with pytest.raises(ParameterError, match=r"axes.E.name"):
        loads_study(text)
    assert loads_study(text.replace('"F"', '"E"')).dims == ("E",)


def test_outputs_modes_is_refused_where_it_would_take_no_effect():
    text = ('[base.discretisation]\nnx = 2\nny = 2\n[[axis]]\nkey = "plate.thickness"\n'
            'values = [4e-4]\n[outputs]\nnames = ["static_tip"]\n')  # fmt: skip
    with pytest.raises(ParameterError, match="outputs.modes"):
        loads_study(text + "modes = 3\n")
    assert loads_study(text).outputs == ("static_tip",)  # 2 x 2 terms: no 6 modes needed
