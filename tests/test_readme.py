"""The README's quick start is what CI runs."""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_quick_start_has_two_commands_and_ci_runs_the_second():
    readme = (ROOT / "README.md").read_text()
    block = (
        re.search(r"## Quick start\n\n```\n(.*?)```", readme, re.S).group(1).strip().splitlines()
    )
    assert len(block) == 2
    assert "dragonwing reproduce" in block[0]
    ci = (ROOT / ".ci" / "run").read_text()
    install, run = block[1].split(" && ")
    assert install.replace("pip install", "python -m pip install -q") in ci
    assert run in ci


def test_benchmark_smoke_run(tmp_path):
    """The benchmark script runs end to end at a tiny size (so it cannot rot)."""
    import json
    import subprocess
    import sys

    out = tmp_path / "results.json"
    res = subprocess.run(
        [sys.executable, str(ROOT / "benchmarks" / "run.py"), "--tiny", "--repeats", "1",
         "--out", str(out)],
        capture_output=True, text=True, check=False, timeout=300,
    )  # fmt: skip
    assert res.returncode == 0, res.stderr[-2000:]
    data = json.loads(out.read_text())
    assert {"modal", "transient", "reproduce", "sweep"} <= set(data)
    assert data["transient"]["ivp_error"] <= 1e-6
    assert "goal" in res.stdout
