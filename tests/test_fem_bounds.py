"""Ritz frequencies are upper bounds: the Legendre values lie above the extrapolated
finite-element values, within the FEM's own error."""

from __future__ import annotations

import numpy as np
import pytest

from dragonwing import Discretisation, Plate
from dragonwing.model import build_modes


@pytest.mark.fem
def test_legendre_bounded_below_by_extrapolated_fem():
    pytest.importorskip("skfem")
    from dragonwing.verification.fem import fem_convergence

    conv = fem_convergence(Plate(), "frequencies", element="argyris", levels=(1, 2, 3))
    extrapolated = conv.extrapolated
    fem_error = np.abs(conv.values[-1] - extrapolated)  # the Richardson correction
    for nx, ny in ((10, 8), (16, 12), (20, 12)):
        f = build_modes(Plate(), Discretisation(nx=nx, ny=ny, basis="legendre")).frequencies_hz
        assert np.all(f[:6] >= extrapolated - fem_error), (nx, ny)
    # and they approach it: 20 x 12 within 1e-4 of the extrapolation
    assert np.all(np.abs(f[:6] / extrapolated - 1) < 1e-4)
