"""The impact's vortex lattice as the reproduction report runs it (issue 17, item 3c):
pinned numbers, and a cost without numba-sized calls (the report's budget)."""

from __future__ import annotations

import pytest

from dragonwing.aero.uvlm import biot_savart
from dragonwing.paper import uvlm_lift
from dragonwing.paper.uvlm_lift import MESH_STUDY, PEAK_RATIO_LIMIT

#: The default impact's peak ratio (4 x 12 panels, 40 steps per period), before the
#: report's speed-ups (they change no bit of it: the Kutta-Joukowski forces left out, the
#: small-array arithmetic; main at 93a3bee gives the same).
PEAK_RATIO = 0.8503388349070811


@pytest.fixture(scope="module")
def default():
    """The report's computation on the default configuration, with the size of every
    Biot-Savart call it makes (point-segment pairs)."""
    pairs: list[int] = []
    use = biot_savart._use_numba
    biot_savart._use_numba = lambda n: pairs.append(n) or use(n)
    try:
        return uvlm_lift.compute(), pairs
    finally:
        biot_savart._use_numba = use


def test_the_default_impact_is_pinned(default):
    res, _ = default
    s = res.summary
    assert s["peak_ratio_uvlm_to_eq31"] == pytest.approx(PEAK_RATIO, rel=1e-9)
    # the loose tier: the mesh study of docs/uvlm.md (its 4 x 12 row, 3 decimals)
    (_, _, ratio, rms) = next(r for r in MESH_STUDY if r[:2] == (4, 12))
    assert s["peak_ratio_uvlm_to_eq31"] == pytest.approx(ratio, abs=1e-3)
    assert s["rms_difference_to_eq31_rms"] == pytest.approx(rms, abs=1e-3)
    assert s["mesh_error_of_peak_ratio"] == pytest.approx(PEAK_RATIO / PEAK_RATIO_LIMIT - 1)
    assert res.verdict.startswith("Eq. 31's peak lift is 18% above the vortex lattice's")
    assert "mode(s) 1;" in res.verdict and "10% above its mesh limit 0.776" in res.verdict


def test_the_report_makes_no_call_large_enough_for_numba(default):
    """The regression of the report's cost: the impact computed the Kutta-Joukowski force
    of every bound segment beside the Bernoulli lift (reported nowhere), whose calls (112
    segment midpoints by the whole wake, 2.6e5 pairs) made ``auto`` import and load
    numba (about 1 s of CPU in a new process) and were half of the run's time."""
    _, pairs = default
    assert pairs and max(pairs) < biot_savart.NUMBA_MIN_PAIRS, max(pairs)
    # a step: the influence matrix of the deformed grid (94 steps) and the wake's velocity
    # at the collocation points (the 93 after the first): nothing else
    assert len(pairs) == 94 + 93


def test_the_verdict_follows_the_numbers():
    """The report runs on any configuration (``--u0``, ``[uvlm]``): at u0 = 40 m/s (k =
    0.17) the wake cuts the circulatory lift to 0.78 and the added mass is the smaller
    term; the verdict says so (it said "halves" and "dominated by its added-mass term"
    whatever the numbers), and quotes no mesh error off the study's case."""
    import dragonwing as dw

    cfg = dw.as_config({"discretisation": {"nx": 5, "ny": 3}, "air": {"inflow_speed": 40.0},
                        "uvlm": {"chordwise_panels": 2, "spanwise_panels": 6}})  # fmt: skip
    res = uvlm_lift.compute(cfg)
    s = res.summary
    assert s["eq31_added_mass_rms_over_circulatory_rms"] < 1 and "halves" not in res.verdict
    assert f"to |C(k)| = {s['theodorsen_abs_mode1']:.2f} of its quasi" in res.verdict
    assert "the smaller one" in res.verdict and "dominated" not in res.verdict
    assert "mesh_error_of_peak_ratio" not in s and "Mesh error" not in res.verdict
