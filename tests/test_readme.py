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
