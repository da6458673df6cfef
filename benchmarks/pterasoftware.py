"""dragonwing's vortex lattice side by side with PteraSoftware (issue 17; docs/uvlm_comparison.md).

Needs the ``compare`` extra (PteraSoftware 5.1, with numba, pyvista and mujoco), best in a
venv of its own::

    python -m venv /work/venv_ptera
    /work/venv_ptera/bin/pip install -e ".[compare]"
    /work/venv_ptera/bin/python benchmarks/pterasoftware.py [--json]

One rigid flat rectangular wing (chord c = 1 m, span ``--aspect-ratio`` c, uniform
``--chordwise`` x ``--spanwise`` panels, no symmetry plane), one time step dt = dc / U
(the stream travels one chordwise panel per step), the wake convected by the free stream
alone (dragonwing's ``wake="prescribed"``, PteraSoftware's ``prescribed_wake=True``),
never truncated. Four cases, each run by both codes in this process (``--cases``):

* ``steady``: the wing fixed at ``--alpha`` in the stream, started impulsively and run for
  ``--chords`` chords of travel; CL at the last step, beside dragonwing's steady
  (horseshoe-limit) solution and Helmbold's lift slope.
* ``flap`` (``--cases flap``): the same wing at ``--alpha`` flapping rigidly about its
  root chord, phi = phi0 sin(2 pi t / T) (phi0 = ``--flap`` deg, the span tip moving
  along the wing's normal; PteraSoftware's ``ampAngles_Gs_to_Wn_ixyz = (phi0, 0, 0)``
  about its leading-edge root, the same axis); mean, peak and amplitude of CL over the
  last cycle as for ``heave``.
* ``heave``: the same wing at ``--alpha`` heaving z = h0 sin(2 pi t / T) (h0 =
  ``--heave`` c, T = ``--steps-per-cycle`` dt) for ``--cycles`` cycles; mean and peak CL
  over the last cycle, the amplitude of CL beside Theodorsen's two-dimensional one.
* ``tilt`` (``--cases tilt``): the ``steady`` case with the wing held still at the
  flapping angle ``--tilt`` deg about its root chord (PteraSoftware's base wing
  ``angles_Gs_to_Wn_ixyz = (tilt, 0, 0)``): the geometry, reference area and force axes
  of a flapped wing without its motion; beside ``steady``, CL / CL(0) against the
  cos^2(tilt) of the normal force's lift share times the normal stream's.

dragonwing runs with its default placement of the latest shed vortex (the trailing row of
rings U dt / 4 beyond the edge along the chord) and, as ``*_relative``, with
PteraSoftware's (``simulate(..., trailing="relative")``: at (V - v_TE) dt / 4, a quarter
of the edge's travel relative to the air): the two differ where the edge moves across the
chord, and in the flapping wing's mean lift as the amplitude squared.
``dragonwing_as_pterasoftware`` is the Kutta-Joukowski force with the relative placement
and PteraSoftware's two load conventions that dragonwing's load fix changed (``ps_loads``:
the step's force at its end, dGamma/dt over the panel's area): PteraSoftware's model term
by term, a diagnostic of the differences.

PteraSoftware runs stock (its vortex core r_c^2 = (0.03 c_smc)^2 + 4 a (nu + 1e-4 |Gamma|)
age, the bound rings too) and with the core removed: the benchmark wraps its two
velocity functions ``_aerodynamics_functions.collapsed_velocities_from_ring_vortices`` and
``expanded_velocities_from_ring_vortices`` (the only ones its unsteady solver calls, each
by module attribute at call time) so that every call gets ``r_c0s = 0``, ``ages = None``
(age 0) and ``nu = 0``: r_c = 0, the singular Biot-Savart law, as dragonwing's
``core = 0``. The wrappers are undone after the run.

Both codes are given the same kinematics: PteraSoftware's surface velocity is the backward
difference of its collocation points over dt (zero at the first step), and dragonwing is
driven with the same backward difference of its grid (not the analytic derivative).
Wall times: best of ``--repeats`` after a warm-up on a tiny case (numba compiles then, its
cache is on disk); numba and BLAS on one thread each (``NUMBA_NUM_THREADS=1``,
``OPENBLAS_NUM_THREADS=1``), set before the imports: one core for each code.
"""

from __future__ import annotations

import argparse
import contextlib
import importlib.util
import json
import logging
import math
import os
import sys
import time

# run as a script, this file's folder is sys.path[0], where its own name would shadow the
# package it compares with: drop it
_HERE = os.path.dirname(os.path.abspath(__file__))
sys.path[:] = [p for p in sys.path if os.path.abspath(p or os.curdir) != _HERE]
# one thread for each code (before numpy and numba are imported)
os.environ.setdefault("NUMBA_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np  # noqa: E402

from dragonwing.aero.uvlm import biot_savart as bs  # noqa: E402
from dragonwing.aero.uvlm import simulate, steady  # noqa: E402
from dragonwing.aero.uvlm.analytic import heave_lift, helmbold, theodorsen  # noqa: E402
from dragonwing.aero.uvlm.geometry import flat_grid  # noqa: E402
from dragonwing.plate.planform import Rectangle  # noqa: E402

_HAS_NUMBA = importlib.util.find_spec("numba") is not None
RHO = 1.225  # [kg/m^3]
SPEED = 10.0  # [m/s]
CHORD = 1.0  # [m]


# ----------------------------------------------------------------------------- dragonwing
def _dw_frame(alpha_deg: float):
    a = math.radians(alpha_deg)
    v = SPEED * np.array([0.0, math.cos(a), math.sin(a)])
    e_l = np.array([0.0, -math.sin(a), math.cos(a)])
    return v, e_l


def dw_run(
    case: dict,
    core: float = 0.0,
    kutta_joukowski: bool = False,
    wake: str = "prescribed",
    trailing: str = "chord",
) -> dict:
    """dragonwing's UVLM on ``case``: the CL history (nt,) of the unsteady Bernoulli panel
    forces, or of the Kutta-Joukowski segment forces plus the unsteady term (PteraSoftware's
    load model); ``trailing``: the latest shed vortex along the chord (dragonwing's
    default) or on the edge's path relative to the air (``"relative"``, PteraSoftware's)."""
    nc, ns = case["chordwise"], case["spanwise"]
    span = case["aspect_ratio"] * CHORD
    p0 = flat_grid(Rectangle(span, CHORD), nc, ns)
    dt, nt = case["dt"], case["steps"]
    v_inf, e_l = _dw_frame(case["alpha"])
    t = np.arange(nt) * dt
    qs = 0.5 * RHO * SPEED**2 * span * CHORD
    if case.get("tilt", 0.0) != 0.0:  # held still at the angle tilt about the root chord
        f = math.radians(case["tilt"])
        pts, vel = p0.copy(), np.zeros_like(p0)
        pts[..., 0], pts[..., 2] = p0[..., 0] * math.cos(f), p0[..., 0] * math.sin(f)
    elif case.get("flap", 0.0) != 0.0:  # rigid rotation about the root chord (the y axis)
        phi = math.radians(case["flap"]) * np.sin(2.0 * math.pi * t / case["period"])
        pts = np.broadcast_to(p0, (nt, *p0.shape)).copy()
        pts[..., 0] = p0[..., 0] * np.cos(phi)[:, None, None]
        pts[..., 2] = p0[..., 0] * np.sin(phi)[:, None, None]
        vel = np.zeros_like(pts)  # PteraSoftware's kinematics: the backward difference
        vel[1:] = np.diff(pts, axis=0) / dt
    elif case["heave"] == 0.0:
        pts, vel = p0, np.zeros_like(p0)
    else:
        z = case["heave"] * CHORD * np.sin(2.0 * math.pi * t / case["period"])
        pts = np.broadcast_to(p0, (nt, *p0.shape)).copy()
        pts[..., 2] += z[:, None, None]
        vel = np.zeros_like(pts)  # PteraSoftware's kinematics: the backward difference
        vel[1:, ..., 2] = (np.diff(z) / dt)[:, None, None]
    h = simulate(pts, vel, t, v_inf, RHO, wake_rows=nt, core=core, wake=wake,
                 kutta_joukowski=kutta_joukowski, trailing=trailing)  # fmt: skip
    force = h.force_kj if kutta_joukowski else h.force
    return {"cl": force @ e_l / qs, "times": t}


def dw_steady(case: dict) -> float:
    span = case["aspect_ratio"] * CHORD
    p0 = flat_grid(Rectangle(span, CHORD), case["chordwise"], case["spanwise"])
    v_inf, e_l = _dw_frame(case["alpha"])
    h = steady(p0, v_inf, RHO, 1000.0 * span)
    return float(h.force[0] @ e_l / (0.5 * RHO * SPEED**2 * span * CHORD))


# -------------------------------------------------------------------------- PteraSoftware
def _ps():
    import pterasoftware as ps

    logging.getLogger("pterasoftware").setLevel(logging.WARNING)
    return ps


@contextlib.contextmanager
def no_core():
    """PteraSoftware with every vortex core removed (r_c0 = 0, age 0, nu = 0), undone after."""
    from pterasoftware import _aerodynamics_functions as af

    names = ("collapsed_velocities_from_ring_vortices", "expanded_velocities_from_ring_vortices")
    saved = {n: getattr(af, n) for n in names}

    def wrap(func):
        def singular(*args, **kwargs):
            kwargs["r_c0s"] = np.zeros_like(kwargs["r_c0s"])
            kwargs["ages"], kwargs["nu"] = None, 0.0
            return func(*args, **kwargs)

        return singular

    for n in names:
        setattr(af, n, wrap(saved[n]))
    try:
        yield
    finally:
        for n, f in saved.items():
            setattr(af, n, f)


@contextlib.contextmanager
def ps_loads():
    """dragonwing with PteraSoftware's two load conventions that its load fix changed
    (docs/uvlm.md, "Loads", *Not changed*): each step's force left at the step's end (no
    ``at_step_time``) and dGamma/dt over the panel's area, not the ring's; undone after.
    A diagnostic: with ``trailing="relative"`` too, the two codes solve one problem."""
    from dragonwing.aero.uvlm import solver

    saved = solver.at_step_time, solver._ring_area
    solver.at_step_time = lambda half, previous_half: np.asarray(half)
    solver._ring_area = lambda lat: lat.area
    try:
        yield
    finally:
        solver.at_step_time, solver._ring_area = saved


def _dw_as_ps(case: dict) -> dict:
    with ps_loads():
        return dw_run(case, kutta_joukowski=True, trailing="relative")


def ps_problem(case: dict):
    ps = _ps()
    nc, ns = case["chordwise"], case["spanwise"]
    span = case["aspect_ratio"] * CHORD
    sections = [
        ps.geometry.wing_cross_section.WingCrossSection(
            airfoil=ps.geometry.airfoil.Airfoil(name="naca0012"),  # a flat camber line
            num_spanwise_panels=ns, chord=CHORD, spanwise_spacing="uniform",
        ),
        ps.geometry.wing_cross_section.WingCrossSection(
            airfoil=ps.geometry.airfoil.Airfoil(name="naca0012"),
            num_spanwise_panels=None, chord=CHORD, Lp_Wcsp_Lpp=(0.0, span, 0.0),
        ),
    ]  # fmt: skip
    wing = ps.geometry.wing.Wing(
        wing_cross_sections=sections, symmetric=False, num_chordwise_panels=nc,
        chordwise_spacing="uniform", angles_Gs_to_Wn_ixyz=(case.get("tilt", 0.0), 0.0, 0.0),
    )  # fmt: skip
    airplane = ps.geometry.airplane.Airplane(wings=[wing])
    if case.get("flap", 0.0) != 0.0:
        wing_movement = ps.movements.wing_movement.WingMovement(
            base_wing=wing,
            wing_cross_section_movements=[
                ps.movements.wing_cross_section_movement.WingCrossSectionMovement(
                    base_wing_cross_section=s
                )
                for s in sections
            ],
            ampAngles_Gs_to_Wn_ixyz=(case["flap"], 0.0, 0.0),
            periodAngles_Gs_to_Wn_ixyz=(case["period"], 0.0, 0.0),
        )
    elif case["heave"] == 0.0:
        wing_movement = ps.movements.wing_movement.WingMovement(
            base_wing=wing,
            wing_cross_section_movements=[
                ps.movements.wing_cross_section_movement.WingCrossSectionMovement(
                    base_wing_cross_section=s
                )
                for s in sections
            ],
        )
    else:
        wing_movement = ps.movements.wing_movement.WingMovement(
            base_wing=wing,
            wing_cross_section_movements=[
                ps.movements.wing_cross_section_movement.WingCrossSectionMovement(
                    base_wing_cross_section=s
                )
                for s in sections
            ],
            ampLer_Gs_Cgs=(0.0, 0.0, case["heave"] * CHORD),
            periodLer_Gs_Cgs=(0.0, 0.0, case["period"]),
        )
    op = ps.operating_point.OperatingPoint(rho=RHO, vCg__E=SPEED, alpha=case["alpha"])
    movement = ps.movements.movement.Movement(
        airplane_movements=[
            ps.movements.airplane_movement.AirplaneMovement(
                base_airplane=airplane, wing_movements=[wing_movement]
            )
        ],
        operating_point_movement=ps.movements.operating_point_movement.OperatingPointMovement(
            base_operating_point=op
        ),
        delta_time=case["dt"],
        num_steps=case["steps"],
    )
    return ps.problems.UnsteadyProblem(movement=movement, only_final_results=False)


def ps_run(case: dict, prescribed_wake: bool = True) -> dict:
    ps = _ps()
    problem = ps_problem(case)
    solver = ps.unsteady_ring_vortex_lattice_method.UnsteadyRingVortexLatticeMethodSolver(
        unsteady_problem=problem
    )
    solver.run(prescribed_wake=prescribed_wake, calculate_streamlines=False,
               show_progress=False)  # fmt: skip
    coefficients = [sp.airplanes[0].forceCoefficients_W for sp in problem.steady_problems]
    cl = np.array([np.nan if c is None else -c[2] for c in coefficients])
    return {"cl": cl}  # wind axes: +z_W points down, against the lift


# ---------------------------------------------------------------------------------- cases
def make_cases(args) -> dict:
    dt = CHORD / args.chordwise / SPEED
    base = {"chordwise": args.chordwise, "spanwise": args.spanwise, "dt": dt,
            "aspect_ratio": args.aspect_ratio, "alpha": args.alpha}  # fmt: skip
    st = dict(base, heave=0.0, steps=round(args.chords * args.chordwise) + 1)
    period = args.steps_per_cycle * dt
    hv = dict(base, heave=args.heave, period=period, steps=args.cycles * args.steps_per_cycle + 1)
    fl = dict(base, heave=0.0, flap=args.flap, period=period,
              steps=args.cycles * args.steps_per_cycle + 1)  # fmt: skip
    return {"steady": st, "heave": hv, "flap": fl, "tilt": dict(st, tilt=args.tilt)}


def timed(func, repeats: int):
    """(best wall time [s], best CPU time of this process [s], the result) of ``repeats``
    calls: on a shared machine the CPU time is the steadier measure (one thread each)."""
    best, cpu, out = math.inf, math.inf, None
    for _ in range(repeats):
        t, c = time.perf_counter(), time.process_time()
        out = func()
        best = min(best, time.perf_counter() - t)
        cpu = min(cpu, time.process_time() - c)
    return best, cpu, out


def _tail(cl: np.ndarray, n: int) -> np.ndarray:
    return np.asarray(cl)[-n:]


def compare(args) -> dict:
    cases = make_cases(args)
    tiny = dict(cases["heave"], chordwise=1, spanwise=2, steps=4, dt=0.1, period=0.4)
    ps_run(tiny)  # warm-up: numba compiles (or loads its cache)
    dw_run(tiny)
    with no_core():
        ps_run(tiny)
    out = {"settings": {k: v for k, v in vars(args).items() if k != "json"},
           "dragonwing_kernel": bs.set_kernel(args.kernel),
           "load_average_before": list(os.getloadavg()), "cpus": os.cpu_count()}  # fmt: skip
    dw_run(tiny)  # the kernel chosen: compile or load it before any timing
    ar = args.aspect_ratio
    out["references"] = {
        "helmbold_cl": float(helmbold(ar) * math.radians(args.alpha)),
        "dragonwing_steady_cl": dw_steady(cases["steady"]),
    }
    runs = {
        "dragonwing": lambda c: dw_run(c),
        "dragonwing_kutta_joukowski": lambda c: dw_run(c, kutta_joukowski=True),
        "dragonwing_core_0.03c": lambda c: dw_run(c, core=0.03 * CHORD),
        "pterasoftware": lambda c: ps_run(c),
        "pterasoftware_no_core": lambda c: _ps_no_core(c),
        # PteraSoftware's placement of the latest shed vortex (docs: "A rigid flapping wing")
        "dragonwing_relative": lambda c: dw_run(c, trailing="relative"),
        "dragonwing_kutta_joukowski_relative": lambda c: dw_run(c, kutta_joukowski=True,
                                                                trailing="relative"),
        # and PteraSoftware's two load conventions (ps_loads): its model, term by term
        "dragonwing_as_pterasoftware": _dw_as_ps,
    }  # fmt: skip
    if args.free_wake:  # the wake convected by the local velocity (wake on wake: O(Nw^2))
        runs["dragonwing_free"] = lambda c: dw_run(c, wake="free")
        runs["dragonwing_kutta_joukowski_free"] = lambda c: dw_run(c, kutta_joukowski=True,
                                                                   wake="free")  # fmt: skip
        runs["pterasoftware_no_core_free"] = lambda c: _ps_no_core(c, prescribed_wake=False)
    cases = {k: v for k, v in cases.items() if k in args.cases.split(",")}
    for name, case in cases.items():
        res = {"steps": case["steps"], "panels": case["chordwise"] * case["spanwise"],
               "wake_rings_at_end": (case["steps"] - 1) * case["spanwise"]}  # fmt: skip
        for code, run in runs.items():
            wall, cpu, r = timed(lambda run=run, case=case: run(case), args.repeats)
            print(f"  {name} {code}: {cpu:.3g} s CPU, {wall:.3g} s wall", file=sys.stderr)
            cl = r["cl"]
            if name in ("steady", "tilt"):
                res[code] = {"cl": float(cl[-1]), "wall_s": wall, "cpu_s": cpu}
            else:
                last = _tail(cl, args.steps_per_cycle)
                res[code] = {"mean_cl": float(last.mean()), "peak_cl": float(last.max()),
                             "min_cl": float(last.min()), "wall_s": wall, "cpu_s": cpu}  # fmt: skip
        out[name] = res
    out["load_average_after"] = list(os.getloadavg())
    unsteady = [n for n in ("heave", "flap") if n in out]
    for name in unsteady:
        for code in runs:
            r = out[name][code]
            r["cl_amplitude"] = 0.5 * (r["peak_cl"] - r["min_cl"])
    if "heave" in out:
        k = math.pi * CHORD / (hv_period(cases) * SPEED)  # omega c / (2 U)
        # Theodorsen (heave only): |L| per unit heave amplitude, as a CL amplitude
        amp = abs(heave_lift(k, CHORD, SPEED, RHO)) * args.heave * CHORD / (0.5 * RHO * SPEED**2)
        out["references"]["reduced_frequency"] = k
        out["references"]["theodorsen_abs_C"] = float(abs(theodorsen(k)))
        out["references"]["theodorsen_2d_cl_amplitude"] = float(amp)
    pairs = [(d, p) for d in ("dragonwing", "dragonwing_kutta_joukowski", "dragonwing_relative",
                              "dragonwing_kutta_joukowski_relative")
             for p in ("pterasoftware", "pterasoftware_no_core")]  # fmt: skip
    pairs.append(("dragonwing_as_pterasoftware", "pterasoftware_no_core"))
    if args.free_wake:
        pairs += [("dragonwing_free", "pterasoftware_no_core_free"),
                  ("dragonwing_kutta_joukowski_free", "pterasoftware_no_core_free"),
                  ("dragonwing_free", "dragonwing"),
                  ("dragonwing_kutta_joukowski_free", "dragonwing_kutta_joukowski"),
                  ("pterasoftware_no_core_free", "pterasoftware_no_core")]  # fmt: skip
    ratios = {}
    for dw_name, ps_name in pairs:
        r = ratios[f"{dw_name}/{ps_name}"] = {}
        for name in ("steady", "tilt"):
            if name not in out:
                continue
            st = out[name]
            r[f"{name}_wall_time_ratio"] = st[ps_name]["wall_s"] / st[dw_name]["wall_s"]
            r[f"{name}_cpu_time_ratio"] = st[ps_name]["cpu_s"] / st[dw_name]["cpu_s"]
            r[f"{name}_cl_rel_diff"] = st[dw_name]["cl"] / st[ps_name]["cl"] - 1.0
        for name in unsteady:
            d, p = out[name][dw_name], out[name][ps_name]
            r[f"{name}_wall_time_ratio"] = p["wall_s"] / d["wall_s"]
            r[f"{name}_cpu_time_ratio"] = p["cpu_s"] / d["cpu_s"]
            r[f"{name}_mean_cl_rel_diff"] = d["mean_cl"] / p["mean_cl"] - 1.0
            r[f"{name}_peak_cl_rel_diff"] = d["peak_cl"] / p["peak_cl"] - 1.0
            r[f"{name}_cl_amplitude_rel_diff"] = d["cl_amplitude"] / p["cl_amplitude"] - 1.0
    out["ratios"] = ratios
    if "steady" in out and "tilt" in out:  # the held wing's CL over the flat one's
        out["references"]["cos2_tilt"] = math.cos(math.radians(args.tilt)) ** 2
        out["tilt_over_steady"] = {c: out["tilt"][c]["cl"] / out["steady"][c]["cl"] for c in runs}
    return out


def core_trend(args, meshes=((2, 8), (4, 16), (8, 32)), chords: float = 5.0) -> dict:
    """CL of the impulsively started wing after ``chords`` chords, by mesh (the same
    aspect ratio, square panels): PteraSoftware stock and without its core, dragonwing."""
    out = {}
    for nc, ns in meshes:
        dt = CHORD / nc / SPEED
        case = {"chordwise": nc, "spanwise": ns, "dt": dt, "aspect_ratio": args.aspect_ratio,
                "alpha": args.alpha, "heave": 0.0, "steps": round(chords * nc) + 1}  # fmt: skip
        row = {"dragonwing": float(dw_run(case)["cl"][-1])}
        row["dragonwing_kutta_joukowski"] = float(dw_run(case, kutta_joukowski=True)["cl"][-1])
        t = time.perf_counter()
        row["pterasoftware"] = float(ps_run(case)["cl"][-1])
        row["pterasoftware_wall_s"] = time.perf_counter() - t
        row["pterasoftware_no_core"] = float(_ps_no_core(case)["cl"][-1])
        row["stock_over_no_core_minus_1"] = row["pterasoftware"] / row["pterasoftware_no_core"] - 1
        out[f"{nc}x{ns}"] = row
    return out


def heave_trend(args, ars=(4, 8, 16), chordwise=(2, 4)) -> dict:
    """dragonwing only: the heaving wing's C_L amplitude over the last cycle, Bernoulli and
    Kutta-Joukowski, by aspect ratio and chordwise panels (square panels, dt = dc / U, the
    period and so k of the default case: ``--steps-per-cycle`` is per 4 chordwise panels)."""
    out = {}
    for ar in ars:
        for nc in chordwise:
            ns, spc = round(ar * nc), args.steps_per_cycle * nc // 4
            dt = CHORD / nc / SPEED
            case = {"chordwise": nc, "spanwise": ns, "dt": dt, "aspect_ratio": float(ar),
                    "alpha": args.alpha, "heave": args.heave, "period": spc * dt,
                    "steps": args.cycles * spc + 1}  # fmt: skip
            row = {}
            for name, kj in (("bernoulli", False), ("kutta_joukowski", True)):
                cl = dw_run(case, kutta_joukowski=kj)["cl"][-spc:]
                row[name] = float(0.5 * (cl.max() - cl.min()))
            out[f"AR {ar}, {nc}x{ns}"] = row
    return out


def hv_period(cases) -> float:
    return cases["heave"]["period"]


def _ps_no_core(case, prescribed_wake: bool = True):
    with no_core():
        return ps_run(case, prescribed_wake)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--chordwise", type=int, default=4)
    ap.add_argument("--spanwise", type=int, default=16)
    ap.add_argument("--aspect-ratio", type=float, default=4.0)
    ap.add_argument("--alpha", type=float, default=5.0, help="angle of attack [deg]")
    ap.add_argument("--chords", type=float, default=20.0, help="travel of the steady case")
    ap.add_argument("--heave", type=float, default=0.1, help="heave amplitude / chord")
    ap.add_argument("--flap", type=float, default=5.0, help="flapping amplitude [deg]")
    ap.add_argument("--tilt", type=float, default=15.0,
                    help="the tilt case's angle about the root chord [deg]")  # fmt: skip
    ap.add_argument("--steps-per-cycle", type=int, default=24)
    ap.add_argument("--cycles", type=int, default=3)
    ap.add_argument("--repeats", type=int, default=2, help="timed runs of each (best)")
    ap.add_argument("--json", action="store_true", help="print the results as JSON")
    ap.add_argument("--cases", default="steady,heave",
                    help="of steady, heave, flap, tilt (comma-separated)")  # fmt: skip
    ap.add_argument("--free-wake", action="store_true",
                    help="also the free wake: dragonwing's wake='free', PteraSoftware's "
                    "prescribed_wake=False (core removed)")  # fmt: skip
    ap.add_argument(
        "--kernel",
        default="numba" if _HAS_NUMBA else "numpy",
        choices=bs.KERNELS,
        help="dragonwing's Biot-Savart kernel (aero.uvlm.biot_savart.set_kernel; default "
        "numba when installed)",
    )
    ap.add_argument("--core-trend", action="store_true",
                    help="only the CL after 5 chords on 2x8, 4x16, 8x32 panels, with and "
                    "without PteraSoftware's core")  # fmt: skip
    ap.add_argument("--heave-trend", action="store_true",
                    help="only dragonwing's heave amplitude by aspect ratio (4, 8, 16) and "
                    "chordwise panels (2, 4)")  # fmt: skip
    args = ap.parse_args()
    if args.heave_trend:
        trend = heave_trend(args)
        print(json.dumps(trend, indent=2) if args.json else "\n".join(
            f"{m}: " + "  ".join(f"{k} {v:.6g}" for k, v in r.items()) for m, r in trend.items()
        ))  # fmt: skip
        return
    if args.core_trend:
        ps_run(dict(chordwise=1, spanwise=2, steps=3, dt=0.1, aspect_ratio=2.0, alpha=5.0,
                    heave=0.0))  # fmt: skip
        trend = core_trend(args)
        print(json.dumps(trend, indent=2) if args.json else "\n".join(
            f"{m}: " + "  ".join(f"{k} {v:.6g}" for k, v in r.items()) for m, r in trend.items()
        ))  # fmt: skip
        return
    out = compare(args)
    if args.json:
        print(json.dumps(out, indent=2))
        return
    print(f"settings   {out['settings']}")
    print(f"references {out['references']}")
    print(f"kernel {out['dragonwing_kernel']}, load {out['load_average_before']} -> "
          f"{out['load_average_after']} on {out['cpus']} CPUs")  # fmt: skip
    for name in ("steady", "heave", "flap", "tilt"):
        if name not in out:
            continue
        print(f"{name}: {out[name]['panels']} panels, {out[name]['steps']} steps")
        for code, r in out[name].items():
            if isinstance(r, dict):
                vals = "  ".join(f"{k} {v:.6g}" for k, v in r.items())
                print(f"  {code:24s} {vals}")
    print("PteraSoftware's wall time / dragonwing's, and dragonwing's CL / PteraSoftware's - 1:")
    for k, r in out["ratios"].items():
        print(f"  {k:45s} " + "  ".join(f"{n} {v:.4g}" for n, v in r.items()))


if __name__ == "__main__":
    main()
