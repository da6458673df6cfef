"""Inputs bounded and checked (issue 15): every file read through dragonwing.files, the load
file's header by name and its rows bounded, one line numbering, one rule for relative paths in
TOML files, deep TOML, negative numbers on the command line."""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
import pytest

import dragonwing as dw
from dragonwing.cli import main
from dragonwing.cli.flags import FLAG_MAP, FLAGS
from dragonwing.config import load
from dragonwing.dynamics import history as H
from dragonwing.errors import ParameterError
from dragonwing.files import MAX_CONFIG_BYTES, MAX_LOAD_FILE_BYTES, MAX_OUTLINE_BYTES
from dragonwing.params import Plate
from dragonwing.studies.study import load_study

SMALL = ["--nx", "4", "--ny", "3"]
SRC = str(Path(dw.__file__).resolve().parents[1])
OUTLINE = "x,y_le,y_te\n0,0,0.009\n0.015,0,0.009\n0.03,0,0.009\n"


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def one_line_error(capsys, *argv) -> str:
    code, out, err = run(capsys, *argv)
    assert code == 2 and out == "" and err.count("\n") == 1, (code, out, err)
    return err


# 1. inputs bounded before they are read ---------------------------------------------------
def test_fifo_inputs_are_refused_without_blocking(tmp_path):
    """A FIFO as --config, --outline, --load-file, a study file or a study's base.file: one
    line each, at once (before the fix every one of them blocked forever on open)."""
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    study = tmp_path / "s.toml"
    study.write_text(f'[base]\nfile = "{fifo}"\n[[axis]]\nkey = "plate.thickness"\n'
                     "values = [4e-4]\n")  # fmt: skip
    script = textwrap.dedent(f"""
        import sys
        from dragonwing.cli import main
        from dragonwing.errors import ParameterError
        from dragonwing.studies.study import load_study
        codes = [main(argv) for argv in (["modes", "--config", {str(fifo)!r}],
                                         ["modes", "--outline", {str(fifo)!r}],
                                         ["impulse", "--load-file", {str(fifo)!r}])]
        for path in ({str(fifo)!r}, {str(study)!r}):
            try:
                load_study(path)
            except ParameterError as exc:
                print(exc, file=sys.stderr)
                codes.append(2)
        print(codes)
    """)
    env = {**os.environ, "PYTHONPATH": SRC, "MPLBACKEND": "Agg"}
    proc = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                          timeout=120, env=env)  # fmt: skip
    assert proc.stdout.strip() == "[2, 2, 2, 2, 2]", proc.stderr
    lines = proc.stderr.splitlines()
    assert len(lines) == 5 and all("FIFO" in line for line in lines), lines
    for line, key in zip(lines, ("--config", "plate.outline", "pulse.file", "study file",
                                 str(fifo)), strict=True):  # fmt: skip
        assert key in line and str(fifo) in line, (key, line)


@pytest.mark.parametrize(
    "flag,key,limit",
    [
        ("--config", "--config", MAX_CONFIG_BYTES),
        ("--outline", "plate.outline", MAX_OUTLINE_BYTES),
        ("--load-file", "pulse.file", MAX_LOAD_FILE_BYTES),
    ],
)
def test_files_above_the_limit_are_refused_before_reading(capsys, tmp_path, flag, key, limit):
    big = tmp_path / "big"
    with open(big, "wb") as fh:  # sparse: no disk used
        fh.truncate(limit + 1)
    err = one_line_error(capsys, "impulse", *SMALL, flag, str(big))
    assert key in err and "at most" in err and "MiB" in err, err


def test_study_and_base_files_above_the_limit(tmp_path):
    big = tmp_path / "big.toml"
    with open(big, "wb") as fh:
        fh.truncate(MAX_CONFIG_BYTES + 1)
    with pytest.raises(ParameterError, match=r"study file.*at most 1 MiB"):
        load_study(big)
    study = tmp_path / "s.toml"
    study.write_text('[base]\nfile = "big.toml"\n[[axis]]\nkey = "plate.thickness"\n'
                     "values = [4e-4]\n")  # fmt: skip
    with pytest.raises(ParameterError, match=r"big\.toml.*at most 1 MiB"):
        load_study(study)


def test_outline_is_read_once_and_bounded(tmp_path, monkeypatch):
    """The outline's cache key and its rows come from one bounded read (they were two
    unbounded reads: the hash could be of another content than the rows)."""
    from dragonwing import files, params

    path = tmp_path / "wing.csv"
    path.write_text(OUTLINE)
    calls = []
    real = files.read_input_text

    def counting(*args, **kwargs):
        calls.append(kwargs.get("limit"))
        return real(*args, **kwargs)

    monkeypatch.setattr(files, "read_input_text", counting)
    params._OUTLINE_CACHE.clear()
    assert Plate(outline=str(path)).outline_points[-1] == (0.03, 0.0, 0.009)
    assert calls == [MAX_OUTLINE_BYTES]


# 2. a huge load file is refused at once, naming pulse.file -----------------------------
def test_load_file_rows_are_bounded(tmp_path):
    path = tmp_path / "long.csv"
    n = H.MAX_LOAD_ROWS + 1
    path.write_text("t,p\n" + "".join(f"{k},1\n" for k in range(n)))
    with pytest.raises(ParameterError, match=rf"pulse\.file.*at most {H.MAX_LOAD_ROWS} rows"):
        H.read_load_file(path)
    path.write_text("t,p\n" + "".join(f"{k},1\n" for k in range(n - 1)))
    assert H.read_load_file(path).knots.size == n - 1


def test_ten_million_row_load_file_is_refused_at_once(capsys, tmp_path):
    """Before: 44 s and 3 GB, then a message naming history.knots."""
    path = tmp_path / "huge.csv"
    path.write_bytes(b"0,1\n" * 10_000_000)  # 40 MB
    start = time.perf_counter()
    err = one_line_error(capsys, "impulse", *SMALL, "--load-file", str(path))
    assert time.perf_counter() - start < 5.0
    assert "pulse.file" in err and "history.knots" not in err and "at most" in err


def test_from_samples_names_its_series_above_the_segment_bound():
    t = np.arange(H.MAX_SEGMENTS + 2, dtype=float)
    with pytest.raises(ParameterError, match=r"^my series .*at most") as err:
        H.from_samples(t, np.ones_like(t), "my series")
    assert "history.knots" not in str(err.value)


# 3. the load file: header by name, the window, one line numbering ----------------------
def _series(tmp_path, text, name="series.csv"):
    path = tmp_path / name
    path.write_text(text)
    return path


def test_load_file_in_milliseconds_is_refused(capsys, tmp_path):
    """Rows (0, 0), (1, 5), (2, 0): a 2 ms pulse written in ms; against the 10 ms window it
    spans 200 windows. Refused on the CLI and in the API, naming pulse.file."""
    ms = _series(tmp_path, "t,p\n0,0\n1,5\n2,0\n")
    for cmd in ("impulse", "lift"):
        err = one_line_error(capsys, cmd, *SMALL, "--load-file", str(ms))
        assert "pulse.file" in err and "milliseconds" in err and "200 windows" in err
    cfg = {"discretisation": {"nx": 4, "ny": 3}, "pulse": {"shape": "file", "file": str(ms)}}
    with pytest.raises(ParameterError, match=r"pulse\.file.*milliseconds"):
        dw.respond(cfg)


def test_load_file_after_the_window_is_refused(capsys, tmp_path):
    late = _series(tmp_path, "t,p\n0.02,5\n0.03,5\n")
    err = one_line_error(capsys, "impulse", *SMALL, "--load-file", str(late))
    assert "pulse.file" in err and "zero until t = 0.02 s" in err
    # the same series is accepted by a window that sees it
    code, _, _ = run(capsys, "impulse", *SMALL, "--load-file", str(late), "--t-end", "0.04")
    assert code == 0


def test_load_file_in_seconds_still_accepted(capsys, tmp_path):
    ok = _series(tmp_path, "t,p\n0,5\n0.002,5\n")
    code, _, err = run(capsys, "impulse", *SMALL, "--load-file", str(ok))
    assert code == 0, err


def _tip(tmp_path, text, name):
    h = H.read_load_file(_series(tmp_path, text, name))
    return h.knots.tolist(), h.start.tolist(), h.stop.tolist()


def test_load_file_header_names_the_columns_in_any_order(tmp_path):
    """Before: `p,t` failed with a row message, `t [ms],p` read milliseconds as seconds."""
    ref = _tip(tmp_path, "0,5\n0.001,3\n0.002,0\n", "plain.csv")
    for header, rows in (
        ("t,p", "0,5\n0.001,3\n0.002,0\n"),
        ("p,t", "5,0\n3,0.001\n0,0.002\n"),
        ("time,pressure", "0,5\n0.001,3\n0.002,0\n"),
        ("Pressure [Pa], Time [s]", "5,0\n3,0.001\n0,0.002\n"),
        ("t_s,force_n", "0,5\n0.001,3\n0.002,0\n"),
    ):
        assert _tip(tmp_path, f"{header}\n{rows}", "h.csv") == ref, header


@pytest.mark.parametrize(
    "header,match",
    [
        ("t [ms],p", r"line 1.*'t \[ms\]'.*seconds"),
        ("time_ms,p", r"line 1.*seconds"),
        ("t,p [kPa]", r"line 1.*Pa, N"),
        ("x,y", r"line 1.*header naming two columns"),
        ("t,t", r"line 1.*header naming two columns"),
        ("t,p,q", r"line 1.*header naming two columns"),
    ],
)
def test_load_file_bad_headers_are_refused(tmp_path, header, match):
    path = _series(tmp_path, f"{header}\n0,1\n0.001,2\n")
    with pytest.raises(ParameterError, match=r"pulse\.file.*" + match):
        H.read_load_file(path)


@pytest.mark.parametrize(
    "text,line",
    [
        ("t,p\n0,1\n\n0.001,abc\n", 4),  # blank lines count
        ("t,p\n0,1\n0.002,2\n0.001,3\n", 4),  # unsorted
        ("t,p\n0,1\n0.001,2\n\n0.001,3\n", 5),  # repeated
        ("t,p\n0,1\n0.001,nan\n", 3),
        ("\n0,1\n0.001,2,3\n", 3),  # no header
        ("t,p\n-0.001,1\n0.001,2\n", 2),  # negative time
        ("t,p\r\n0,1\r\n\r\n0.001,abc\r\n", 4),  # Windows line ends
        ('"t","p"\n"0","1"\n"0.001","x"\n', 3),  # quoted cells
        ("t,p\n0,1\x0c\n0.001,abc\n", 3),  # a form feed is no line break
    ],
)
def test_load_file_messages_number_the_file_lines(tmp_path, text, line):
    path = _series(tmp_path, text)
    with pytest.raises(ParameterError, match=r"pulse\.file") as err:
        H.read_load_file(path)
    assert f"line {line}" in str(err.value) and "row" not in str(err.value).split(":")[0]


@pytest.mark.parametrize(
    "rows,line",
    [
        ("0,0,0.009\n\n0.01,0,abc\n0.03,0,0.009\n", 4),  # blank lines count
        ("0,0,0.009\n0.02,0,0.009\n\n0.01,0,0.009\n", 5),  # x decreasing
        ("0.01,0,0.009\n0.02,0,0.009\n0.03,0,0.009\n", 2),  # x not starting at 0
    ],
)
def test_outline_messages_number_the_file_lines(tmp_path, rows, line):
    path = _series(tmp_path, "x,y_le,y_te\n" + rows, "wing.csv")
    with pytest.raises(ParameterError, match=rf"plate\.outline.*line {line}\b"):
        Plate(outline=str(path))


# 4. a relative path in a TOML file is relative to that file's folder --------------------
def test_pulse_file_in_toml_is_relative_to_the_toml_folder(capsys, tmp_path, monkeypatch):
    sub = tmp_path / "case"
    sub.mkdir()
    (sub / "series.csv").write_text("t,p\n0,5\n0.002,5\n")
    (sub / "wing.csv").write_text(OUTLINE)
    cfg = sub / "c.toml"
    cfg.write_text('[pulse]\nshape = "file"\nfile = "series.csv"\n[plate]\noutline = "wing.csv"\n')
    monkeypatch.chdir(tmp_path)  # not the TOML's folder
    loaded = load(cfg)
    assert loaded.pulse.file == str(sub / "series.csv")
    assert loaded.plate.outline == str(sub / "wing.csv")
    code, _, err = run(capsys, "impulse", *SMALL, "--config", str(cfg))
    assert code == 0, err
    # a flag is relative to the working directory
    err = one_line_error(capsys, "impulse", *SMALL, "--load-file", "series.csv")
    assert "pulse.file" in err and "series.csv" in err


def test_study_base_paths_are_relative_to_the_study_folder(tmp_path, monkeypatch):
    sub = tmp_path / "study"
    sub.mkdir()
    (sub / "series.csv").write_text("t,p\n0,5\n0.002,5\n")
    (sub / "wing.csv").write_text(OUTLINE)
    path = sub / "s.toml"
    path.write_text(
        '[base.plate]\noutline = "wing.csv"\n[base.pulse]\nshape = "file"\n'
        'file = "series.csv"\n[[axis]]\nkey = "plate.thickness"\nvalues = [4e-4, 5e-4]\n'
        '[outputs]\nnames = ["max_tip"]\n'  # an output that reads the load series
    )
    monkeypatch.chdir(tmp_path)
    study = load_study(path)
    assert study.base.plate.outline == str(sub / "wing.csv")
    assert study.base.pulse.file == str(sub / "series.csv")


# 5. deep TOML: one line ------------------------------------------------------------------
@pytest.mark.parametrize(
    "text",
    ["a = " + "[" * 3000 + "]" * 3000, "a = " + "{b = " * 3000 + "1" + "}" * 3000],
)
def test_deeply_nested_toml_is_one_line(capsys, tmp_path, text):
    path = tmp_path / "deep.toml"
    path.write_text(text + "\n")
    err = one_line_error(capsys, "modes", *SMALL, "--config", str(path))
    assert "--config" in err and "deep.toml" in err and "nested" in err
    with pytest.raises(ParameterError, match=r"study file.*nested"):
        load_study(path)


# 6. negative numbers reach the range checks ----------------------------------------------
NUMERIC = sorted(dest for dest, (_, kind, _) in FLAGS.items() if kind in (int, float))


@pytest.mark.parametrize("value", ["-1e-4", "-.5", "-2E3", "-1"])
def test_negative_thickness_names_plate_thickness(capsys, value):
    err = one_line_error(capsys, "modes", *SMALL, "--thickness", value)
    assert "plate.thickness" in err and "expected one argument" not in err


@pytest.mark.parametrize("dest", NUMERIC)
def test_every_numeric_flag_takes_a_negative_number(capsys, dest):
    """`config` takes every flag: a negative value is either accepted or refused by the
    range check that names the key, never taken for a flag by argparse."""
    flag = FLAGS[dest][0]
    code, _, err = run(capsys, "config", flag, "-2E-3" if FLAGS[dest][1] is float else "-2")
    assert "expected one argument" not in err
    section, key = FLAG_MAP[dest]
    assert code == 0 or (code == 2 and f"{section}.{key}" in err), (flag, err)


def test_negative_lists_and_command_flags(capsys):
    err = one_line_error(capsys, "impulse", *SMALL, "--damping-ratios", "-1e-2,0.02")
    assert "damping.ratios" in err
    err = one_line_error(capsys, "frf", *SMALL, "--f-max", "-1e3")
    assert "--f-max" in err and "expected one argument" not in err
    # a real flag after a flag that takes a value is still a missing value
    err = one_line_error(capsys, "modes", "--thickness", "--nx", "4")
    assert "expected one argument" in err


def test_load_file_in_milliseconds_is_refused_by_a_study(tmp_path):
    """The study path (run_chunk, the sweep's unit of work) refuses what the CLI refuses."""
    from dragonwing.studies.runner import run_chunk

    _series(tmp_path, "t,p\n0,0\n1,5\n2,0\n", "ms.csv")
    path = tmp_path / "s.toml"
    path.write_text(
        '[base.discretisation]\nnx = 4\nny = 3\n[base.pulse]\nshape = "file"\nfile = "ms.csv"\n'
        '[[axis]]\nkey = "plate.thickness"\nvalues = [5e-4]\n[outputs]\n'
        'names = ["max_tip"]\n'
    )
    with pytest.raises(ParameterError, match=r"pulse\.file.*milliseconds"):
        run_chunk(load_study(path), 0)


def test_toml_integer_beyond_pythons_conversion_limit_is_one_line(capsys, tmp_path):
    """tomllib raises a bare ValueError (not a TOMLDecodeError) for an integer of more than
    4300 digits: it was a traceback."""
    path = tmp_path / "long.toml"
    path.write_text("[discretisation]\nnx = " + "9" * 5000 + "\n")
    err = one_line_error(capsys, "modes", "--config", str(path))
    assert "--config" in err and "4300 digits" in err
    with pytest.raises(ParameterError, match=r"study file.*4300 digits"):
        load_study(path)


def test_a_long_rejected_value_is_shown_short_on_one_line(capsys, tmp_path):
    """A 150 000-element list where a number is due: one line of at most a few hundred
    characters (it was a 900 kB line); an array's repr stays on one line."""
    path = tmp_path / "list.toml"
    path.write_text("[plate]\nlength = [" + ",".join(["0.01"] * 150_000) + "]\n")
    err = one_line_error(capsys, "modes", "--config", str(path))
    assert "plate.length" in err and "a real number" in err and len(err) < 1000
    exc = ParameterError("history.knots", np.arange(12.0).reshape(3, 4), "1-D")
    assert "\n" not in str(exc) and exc.value.shape == (3, 4)
