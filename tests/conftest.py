"""Shared fixtures: the paper's plate and configurations."""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # small matrices: see dragonwing.cli

import matplotlib
import pytest

matplotlib.use("Agg")

from dragonwing import Config, Plate


@pytest.fixture
def plate() -> Plate:
    """The paper's plate (§5): l = 0.030 m, b = 0.009 m, h = 5e-4 m, E = 7.8 GPa, nu = 0.3."""
    return Plate()


@pytest.fixture
def config() -> Config:
    return Config()
