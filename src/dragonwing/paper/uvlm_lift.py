"""How far off is the paper's lift? Eq. 31 against the vortex lattice on the same response.

The paper's lift (Eq. 31) is quasi-steady and two-dimensional: each spanwise strip has the
thin-airfoil circulation of its own flapping velocity, at once (no wake), plus the strip's
added mass. :func:`compute` moves the panels of the unsteady vortex lattice
(:mod:`dragonwing.aero.uvlm`, docs/uvlm.md) with the same modal deflection (the pulse
response of ``dw.respond``, its lowest ``uvlm.modes`` modes) and compares the two lifts on
the same steps. Three effects separate them, each measured by the result:

* the finite aspect ratio (l / b = 3.3): the steady lift slope of the wing is
  Helmbold's fraction of 2 pi (``helmbold_over_2pi``);
* the wake: the first mode flaps at a reduced frequency k = omega_1 b / (2 u0) of about
  4, where Theodorsen's ``|C(k)|`` is about 0.5: the circulatory lift is halved in 2-D;
* the added mass, which at that k is the larger term of Eq. 31 (b omega_1 / (4 u0) = 2
  times the circulatory one for mode 1) and which the lattice carries in its dGamma/dt.

Mesh error at the default mesh (4 x 12 panels, 40 steps per period; docs/uvlm.md, the
impact's mesh study): the steps are converged (0.4 % to 80 per period), the panels are not:
the peak ratio UVLM / Eq. 31 is 0.900, 0.850, 0.813 at 2 x 6, 4 x 12, 8 x 24 panels
(issue 17's load fix: the trailing-edge segment and the rings' own areas in dGamma/dt;
before it 1.029, 0.903, 0.835), Richardson's first-order limit :data:`PEAK_RATIO_LIMIT` =
0.776; the default's ratio is 10 % above it. The differences fall by 0.74, slower than
first order, so the limit is uncertain by a few per cent (0.71 with that rate).
``dragonwing reproduce`` puts it in its report (the section "The paper's lift against the
vortex lattice", ``figures/uvlm_lift.png``, ``data/uvlm_lift.csv``). This module's level
imports numpy alone: the report's render processes import it for :func:`plot`, and never
SciPy.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..params import Config

__all__ = ["MESH_STUDY", "PEAK_RATIO_LIMIT", "UvlmLiftComparison", "compute", "plot"]

#: The peak ratio UVLM / Eq. 31 of the paper's impact (mode 1) in the mesh limit:
#: Richardson's extrapolation 2 r(8 x 24) - r(4 x 12) of docs/uvlm.md's mesh study
#: (2 x 0.8133 - 0.8503).
PEAK_RATIO_LIMIT = 0.776
#: The mesh of that study's default row, the only one the limit is quoted against.
DEFAULT_MESH = (4, 12)
#: The impact's mesh study (docs/uvlm.md, "The paper's impact"; measured with ``dragonwing
#: lift --air-model uvlm --chordwise-panels NC --spanwise-panels NS --json`` on the
#: default configuration, 40 steps per period, after issue 17's load fix): (chordwise,
#: spanwise panels, peak ratio UVLM / Eq. 31, rms difference / rms of Eq. 31).
MESH_STUDY = (
    (2, 6, 0.900, 0.179),
    (4, 12, 0.850, 0.233),
    (4, 24, 0.829, 0.247),
    (8, 12, 0.833, 0.257),
    (8, 24, 0.813, 0.271),
)


@dataclass(frozen=True)
class UvlmLiftComparison:
    """The two lifts of the impact on the same steps (paper's sign, [N] at [s]).

    Attributes
    ----------
    times : ndarray, shape (nt,)
    lift_uvlm, lift_eq31 : ndarray, shape (nt,)
        The vortex lattice's and Eq. 31's.
    lift_eq31_circulatory, lift_eq31_added_mass : ndarray, shape (nt,)
        Eq. 31's two terms.
    summary : dict
        The numbers (``peak_ratio_uvlm_to_eq31``, ``rms_difference_to_eq31_rms``, the
        reduced frequency, ``|C(k)|``, Helmbold's factor, the mesh, ...).
    verdict : str
        By how much Eq. 31 is off, and why, in two sentences with the numbers.
    """

    times: np.ndarray
    lift_uvlm: np.ndarray
    lift_eq31: np.ndarray
    lift_eq31_circulatory: np.ndarray
    lift_eq31_added_mass: np.ndarray
    summary: dict = field(default_factory=dict)
    verdict: str = ""

    def to_csv(self) -> str:
        """CSV ``t_s,lift_uvlm_N,lift_eq31_N,lift_eq31_circulatory_N,lift_eq31_added_mass_N``,
        one row a step (9 significant digits, as the report's other data files)."""
        cols = (self.times, self.lift_uvlm, self.lift_eq31, self.lift_eq31_circulatory,
                self.lift_eq31_added_mass)  # fmt: skip
        rows = zip(*(np.asarray(c).tolist() for c in cols), strict=True)
        head = "t_s,lift_uvlm_N,lift_eq31_N,lift_eq31_circulatory_N,lift_eq31_added_mass_N\n"
        return head + "".join(",".join(f"{v:.9g}" for v in r) + "\n" for r in rows)


def _paper_case(cfg: Config) -> bool:
    """Whether ``cfg`` is the case of the mesh study (docs/uvlm.md): the default
    configuration in every key the impact reads, up to the window's resolution."""
    from ..aero.lift import check_lift

    ref = check_lift(Config())
    keys = ("plate", "load", "initial", "discretisation", "time", "damping", "pulse",
            "distribution", "uvlm")  # fmt: skip
    air = ("density", "inflow_speed", "added_mass")
    lift = ("chord", "span_points")
    return (
        all(getattr(cfg, k) == getattr(ref, k) for k in keys)
        and all(getattr(cfg.air, k) == getattr(ref.air, k) for k in air)
        and all(getattr(cfg.lift, k) == getattr(ref.lift, k) for k in lift)
    )


def compute(config: Config | None = None) -> UvlmLiftComparison:
    """The paper's impact (default: the paper's plate, pulse and u0; ``[uvlm]`` as given).

    The numbers of ``dw.uvlm_lift`` and ``dragonwing lift --air-model uvlm`` for the same
    configuration (the same functions: :func:`dragonwing.model.impulse_solution`, then
    :func:`dragonwing.aero.uvlm.cases.impact`), without the API's imports (the
    reproduction's process has the model loaded, not the API). Raises
    :class:`~dragonwing.errors.ParameterError` for what the lift or the lattice refuses.
    """
    from ..aero.lift import check_lift, lift_history
    from ..aero.uvlm.cases import _Modes, impact
    from ..model import impulse_solution
    from ..threads import blas_threads

    cfg = check_lift(config if config is not None else Config())
    with blas_threads():
        sol = impulse_solution(cfg)
        res = impact(cfg, sol)
    s = dict(res.summary)
    k = np.asarray(s["modes"])
    air = cfg.air
    _, _, sv, sa = lift_history(
        _Modes(sol, k), res.times, air.inflow_speed, air.density, cfg.lift.chord,
        cfg.lift.span_points,
    )  # fmt: skip
    b = cfg.plate.width
    circ = np.pi * air.density * b * air.inflow_speed * sv
    added = 0.25 * np.pi * air.density * b * b * sa
    ratio = s["peak_ratio_uvlm_to_eq31"]
    s["eq31_added_mass_rms_over_circulatory_rms"] = float(
        np.sqrt(np.mean(added**2)) / np.sqrt(np.mean(circ**2))
    )
    s["eq31_peak_over_uvlm_peak"] = 1.0 / ratio if ratio else None
    off = (1.0 / ratio - 1.0) if ratio else float("nan")
    verdict = (
        f"Eq. 31's peak lift is {abs(off):.0%} {'above' if off > 0 else 'below'} the vortex "
        f"lattice's on the same response (mode(s) {', '.join(str(m + 1) for m in s['modes'])}; "
        f"the histories differ by "
        f"{s['rms_difference_to_eq31_rms']:.0%} rms). Why: at the first mode's reduced "
        f"frequency k = {s['reduced_frequency_mode1']:.2g} the wake cuts the circulatory "
        f"lift to |C(k)| = {s['theodorsen_abs_mode1']:.2f} of its quasi-steady value and the "
        f"aspect ratio {s['aspect_ratio']:.2g} lowers it further (Helmbold: "
        f"{s['helmbold_over_2pi']:.2f} of 2 pi), "
    )
    am = s["eq31_added_mass_rms_over_circulatory_rms"]
    verdict += (  # the added mass: the larger term of Eq. 31 at the paper's k = 4
        f"but Eq. 31 is dominated by its added-mass term ({am:.1f} times the circulatory "
        "one, rms), which the finite span cuts less."
        if am > 1
        else f"and Eq. 31's added-mass term is the smaller one ({am:.2g} times the "
        "circulatory one, rms)."
    )
    mesh = (s["chordwise_panels"], s["spanwise_panels"])
    if mesh == DEFAULT_MESH and s["modes"] == [0] and ratio and _paper_case(cfg):
        s["mesh_error_of_peak_ratio"] = ratio / PEAK_RATIO_LIMIT - 1.0
        verdict += (
            f" Mesh error: this {mesh[0]} x {mesh[1]} ratio is "
            f"{s['mesh_error_of_peak_ratio']:.0%} above its mesh limit {PEAK_RATIO_LIMIT} "
            f"(Eq. 31 {1 / PEAK_RATIO_LIMIT - 1:.0%} above the converged lattice)."
        )
    return UvlmLiftComparison(res.times, res.lift, res.lift_eq31, circ, added, s, verdict)


def plot(result: UvlmLiftComparison, ax=None):
    """Both lifts and Eq. 31's two terms against time [ms]; returns the Axes."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    if ax is None:
        fig, ax = plt.subplots(figsize=(6.0, 4.0))
        fig.subplots_adjust(left=0.13, right=0.97, bottom=0.28, top=0.92)
    t = 1e3 * result.times
    ax.plot(t, 1e6 * result.lift_uvlm, label="UVLM (deforming wing, wake)")
    ax.plot(t, 1e6 * result.lift_eq31, "--", label="Eq. 31 (quasi-steady strips)")
    ax.plot(t, 1e6 * result.lift_eq31_added_mass, ":", lw=1, label="  its added-mass term")
    ax.plot(t, 1e6 * result.lift_eq31_circulatory, ":", lw=1, label="  its circulatory term")
    s = result.summary
    ax.set_xlabel("t [ms]")
    ax.set_ylabel("lift [uN]")
    ax.set_title(
        f"the impact: UVLM / Eq. 31 peak = {s['peak_ratio_uvlm_to_eq31']:.3f} "
        f"({s['chordwise_panels']} x {s['spanwise_panels']} panels)",
        fontsize=9,
    )
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=2, frameon=False)
    return ax
