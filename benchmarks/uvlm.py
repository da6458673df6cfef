"""The vortex lattice (docs/uvlm.md): its speed, kernel by kernel, and the studies behind
the defaults.

Run ``python benchmarks/uvlm.py`` (``--tiny`` for a smoke run; ``--no-write`` to leave
``benchmarks/uvlm.json`` alone). Everything in one process, one BLAS thread; each case
timed as the best of ``--repeats`` after a warm-up, as CPU time of the process
(``time.process_time``, the steadier measure on a shared machine) and wall time, and the
load average (``os.getloadavg``) before and after. The ratios are of this one run:

* ``kernel``: one Biot-Savart call (numpy, the reference, against numba) at the sizes of
  the impact (48 points x 2 300 wake segments) and of the issue's 8 x 32 wing at the end
  of three cycles at 80 steps (256 x 16 000), in ns per point-segment pair;
* ``runs``: whole runs with each kernel: the default ``dragonwing aero --start steady``
  (one solve), ``dragonwing aero`` (10 chords, prescribed and free wake), a heaving
  rigid 4 x 16 wing (73 steps, ``aero.uvlm.simulate``) and the paper's impact
  (``dw.uvlm_lift`` of a computed response);
* ``rigid_lu``: the heaving wing with its influence matrix factored every step (the old
  path) against once (a rigid motion), numpy kernel;
* ``free_wake``: the cost of the free wake (wake-on-wake, O(Nw^2)) against the prescribed
  one on the impulsive start by travel, and its effect on the lift;
* ``numba_start``: a new process importing numba and loading the compiled kernel from
  its cache, beside ``python_start`` (one importing the lattice without it): the cost
  ``biot_savart.NUMBA_MIN_PAIRS`` weighs;
* ``cli_impact``: ``dragonwing lift --air-model uvlm --json`` in a new process (the
  default kernel choice, and with ``set_kernel("numba")``), against the issue's 5 s;
* the Wagner trend over AR 4, 8, 16, 32 (CL(s) / CL_steady - phi(s) at s = 2, 4, 8).

``--limits`` runs instead the classical limits and convergence studies of docs/uvlm.md
("Checks": Helmbold, span efficiency, Wagner, Theodorsen by AR, the heave's mesh and time
step, the impulsive start by time step, the wake length, the free wake) and updates their
keys (``limits``, ``wagner_minus_phi``) of ``benchmarks/uvlm.json``, the rest kept.

``--flapping`` runs instead ``dw.flap`` with the lattice (the cases of
benchmarks/flapping_uvlm.py, elastic, the default mesh, 3 cycles) with each kernel and
``"auto"``, one run each, then the hovering ``dragonwing flap`` in a new process (the
default kernel rule, numba's start-up included), and writes
``benchmarks/uvlm_flapping.json``; with
``--no-rigid-reference`` the elastic wing alone (``flapping.rigid_reference = false``).

``--calls`` times instead one call of each kernel by its size (48 points, the default
wing's collocation points, x 20 .. 20 000 segments; ``induced_velocity`` and
``unit_velocities``; best CPU of ``--repeats`` rounds of many calls) and numba's one-off
costs in a new process (Python with the lattice, + ``import numba``, + the compiled
kernel loaded from its cache): the measurement behind ``biot_savart.NUMBA_RUN_PAIRS``;
writes ``benchmarks/uvlm_calls.json``.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import resource
import subprocess
import sys
import time
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("NUMBA_NUM_THREADS", "1")

import numpy as np

import dragonwing as dw
from dragonwing.aero.uvlm import biot_savart as bs
from dragonwing.aero.uvlm import simulate, solver, steady
from dragonwing.aero.uvlm.analytic import helmbold, wagner
from dragonwing.aero.uvlm.geometry import flat_grid
from dragonwing.plate.planform import Rectangle


def timed(func, repeats: int) -> dict:
    """Best CPU and wall time [s] of ``repeats`` calls after one warm-up call."""
    func()
    cpu, wall = math.inf, math.inf
    for _ in range(repeats):
        c, t = time.process_time(), time.perf_counter()
        func()
        cpu = min(cpu, time.process_time() - c)
        wall = min(wall, time.perf_counter() - t)
    return {"cpu_s": cpu, "wall_s": wall}


def per_kernel(func, repeats: int) -> dict:
    """``func()`` timed with the numpy and with the numba kernel, and their ratio."""
    out = {}
    for name in ("numpy", "numba"):
        bs.set_kernel(name)
        out[name] = timed(func, repeats)
    bs.set_kernel("auto")
    out["cpu_ratio"] = out["numpy"]["cpu_s"] / out["numba"]["cpu_s"]
    out["wall_ratio"] = out["numpy"]["wall_s"] / out["numba"]["wall_s"]
    return out


def kernel_calls(repeats: int, tiny: bool) -> dict:
    rng = np.random.default_rng(0)
    sizes = {"impact 48 x 2300": (48, 2300), "8x32 end 256 x 16000": (256, 16000)}
    if tiny:
        sizes = {"tiny 20 x 200": (20, 200)}
    out = {}
    for label, (n_p, n_s) in sizes.items():
        p = rng.normal(size=(n_p, 3))
        a = rng.normal(size=(n_s, 3))
        b = a + 0.1 * rng.normal(size=(n_s, 3))
        g = rng.normal(size=n_s)
        r = per_kernel(lambda p=p, a=a, b=b, g=g: bs.induced_velocity(p, a, b, g), repeats)
        for name in ("numpy", "numba"):
            r[name]["ns_per_pair_cpu"] = r[name]["cpu_s"] / (n_p * n_s) * 1e9
        out[label] = r
    return out


def heave_case(nc: int = 4, ns: int = 16, steps: int = 73):
    """A rigid AR 4 wing at 5 deg heaving h0 = 0.1 c, T = 24 dt, dt = dc / U (the case of
    benchmarks/pterasoftware.py), prescribed wake, both loads."""
    p0 = flat_grid(Rectangle(4.0, 1.0), nc, ns)
    dt = 1.0 / nc / 10.0
    t = np.arange(steps) * dt
    w = 2.0 * math.pi / (24 * dt)
    pts = np.broadcast_to(p0, (steps, *p0.shape)).copy()
    pts[..., 2] += 0.1 * np.sin(w * t)[:, None, None]
    vel = np.zeros_like(pts)
    vel[..., 2] = (0.1 * w * np.cos(w * t))[:, None, None]
    a = math.radians(5.0)
    v = 10.0 * np.array([0.0, math.cos(a), math.sin(a)])

    def run():
        return simulate(pts, vel, t, v, 1.225, wake_rows=steps, wake="prescribed")

    return run


def rigid_lu(repeats: int, tiny: bool) -> dict:
    run = heave_case(2, 6, 13) if tiny else heave_case()
    bs.set_kernel("numpy")
    once = timed(run, repeats)
    solver.RIGID_TOLERANCE = -1.0  # never reuse: the influence matrix factored every step
    try:
        every = timed(run, repeats)
    finally:
        solver.RIGID_TOLERANCE = 1e-12
    bs.set_kernel("auto")
    return {"factored_once": once, "factored_every_step": every,
            "cpu_ratio": every["cpu_s"] / once["cpu_s"]}  # fmt: skip


def free_wake(tiny: bool) -> dict:
    """The impulsive start of the default 4 x 12 wing (numba kernel), prescribed and free
    wake, by travel: CPU time, its ratio, and C_L of each."""
    bs.set_kernel("numba")
    uv = {"air": {"model": "uvlm"}}
    coarse = {"uvlm": {"chordwise_panels": 2, "spanwise_panels": 6}} if tiny else {}
    out = {}
    for chords in (2.5, 5.0) if tiny else (5.0, 10.0, 20.0):
        row = {}
        for wake in ("prescribed", "free"):
            c = time.process_time()
            fw = dw.fixed_wing(uv, coarse, {"uvlm": {"wake": wake}}, chords=chords)
            row[f"{wake}_cpu_s"] = time.process_time() - c
            row[f"{wake}_cl"] = fw.summary["lift_coefficient"]
            row["wake_rings"] = fw.summary["wake_rings"]
        row["free_over_prescribed_cpu"] = row["free_cpu_s"] / row["prescribed_cpu_s"]
        row["free_over_prescribed_cl_minus_1"] = row["free_cl"] / row["prescribed_cl"] - 1.0
        out[f"{chords:g} chords"] = row
    bs.set_kernel("auto")
    return out


def whole_runs(repeats: int, tiny: bool) -> dict:
    uv = {"air": {"model": "uvlm"}}
    coarse = {"uvlm": {"chordwise_panels": 2, "spanwise_panels": 6}} if tiny else {}
    response = dw.respond(coarse)
    heave = heave_case(2, 6, 13) if tiny else heave_case()
    runs = {
        "steady (aero --start steady)": lambda: dw.fixed_wing(uv, coarse, start="steady"),
        "impulsive, prescribed (aero)": lambda: dw.fixed_wing(uv, coarse),
        "impulsive, free (aero --wake free)": lambda: dw.fixed_wing(
            uv, coarse, {"uvlm": {"wake": "free"}}
        ),
        "heave 4x16, 73 steps": heave,
        "impact (lift --air-model uvlm)": lambda: dw.uvlm_lift(response),
    }
    return {name: per_kernel(run, repeats) for name, run in runs.items()}


def _subprocess(args: list[str], repeats: int) -> dict:
    """Best wall time [s] and best CPU time (user + system of the child) of a new process."""
    wall, cpu = math.inf, math.inf
    for _ in range(repeats):
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        t = time.perf_counter()
        subprocess.run(args, check=True, capture_output=True)
        wall = min(wall, time.perf_counter() - t)
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpu = min(cpu, after.ru_utime + after.ru_stime - before.ru_utime - before.ru_stime)
    return {"cpu_s": cpu, "wall_s": wall}


def wagner_trend(ars, nc: int = 4) -> dict:
    """CL(s) / CL_steady - phi(s) at s = 2, 4, 8 semichords (dt = dc / U) per AR."""
    a = math.radians(5.0)
    v = np.array([0.0, math.cos(a), math.sin(a)])
    e = np.array([0.0, -math.sin(a), math.cos(a)])
    s = np.array([2.0, 4.0, 8.0])
    phi = wagner(s)
    out = {}
    for ar in ars:
        p = flat_grid(Rectangle(ar, 1.0), nc, round(ar * nc / 2))
        t = np.arange(17) * 0.25
        h = simulate(p, np.zeros_like(p), t, v, 1.0, wake_rows=1000, wake="prescribed",
                     kutta_joukowski=False)  # fmt: skip
        ref = steady(p, v, 1.0, 1e3).force[0] @ e
        cl = h.force @ e
        out[str(ar)] = (cl[(s / 0.5).astype(int)] / ref - phi).tolist()
    return out


def call_sizes(repeats: int, tiny: bool) -> dict:
    """One call of each kernel by its size, CPU [s per call] and ns per pair, and the
    ratio; 48 points (the default 4 x 12 wing's collocation points) x ns segments."""
    rng = np.random.default_rng(1)
    counts = (20, 200) if tiny else (20, 60, 200, 600, 2000, 6000, 20000)
    out = {}
    for n_s in counts:
        p = rng.normal(size=(48, 3))
        a = rng.normal(size=(n_s, 3))
        b = a + 0.1 * rng.normal(size=(n_s, 3))
        g = rng.normal(size=n_s)
        n = max(1, int(2e6 // (48 * n_s)))  # calls per round: about 2e6 pairs
        row = {"pairs": 48 * n_s, "calls_per_round": n}
        calls = {
            "induced_velocity": lambda p=p, a=a, b=b, g=g: bs.induced_velocity(p, a, b, g, 0.01),
            "unit_velocities": lambda p=p, a=a, b=b: bs.unit_velocities(p, a, b, 0.01),
        }
        for label, call in calls.items():
            r = {}
            for name in ("numpy", "numba"):
                bs.set_kernel(name)
                best = timed(lambda call=call, n=n: [call() for _ in range(n)], repeats)
                r[name] = {"cpu_s_per_call": best["cpu_s"] / n,
                           "ns_per_pair_cpu": best["cpu_s"] / n / (48 * n_s) * 1e9}  # fmt: skip
            bs.set_kernel("auto")
            r["cpu_ratio"] = r["numpy"]["cpu_s_per_call"] / r["numba"]["cpu_s_per_call"]
            row[label] = r
        out[f"48 x {n_s}"] = row
    return out


def one_off(repeats: int) -> dict:
    """New processes: Python with the lattice imported, then + numba imported, then + the
    kernel compiled (loaded from its on-disk cache): best CPU and wall of each [s]."""
    py = sys.executable
    base = "from dragonwing.aero.uvlm import biot_savart as b"
    return {
        "python_lattice": _subprocess([py, "-c", base], repeats),
        "import_numba": _subprocess([py, "-c", base + "; import numba"], repeats),
        "numba_kernel_loaded": _subprocess([py, "-c", base + "; b.set_kernel('numba')"], repeats),
    }


def limits(tiny: bool) -> dict:
    """The classical limits and convergence studies of docs/uvlm.md ("Checks"), one run:
    the steady slope against Helmbold by AR and mesh, the near-field span efficiency,
    the Wagner excess, Theodorsen (heave, pitch) by AR, the heave's mesh and time-step
    trends (benchmarks/uvlm_loads.py's ``oscillate``), the impulsive start by U dt / dc
    (C_L / alpha at 2 and 6 chords, linear in time between steps), the steady wake length
    (the paper's planform, ``dw.fixed_wing``) and the free wake with a 2 % core."""
    sys.path.insert(0, str(Path(__file__).parent))
    from uvlm_loads import oscillate  # the sibling benchmark

    bs.set_kernel("auto")
    a = math.radians(5.0)
    v = np.array([0.0, math.cos(a), math.sin(a)])
    e = np.array([0.0, -math.sin(a), math.cos(a)])
    out: dict = {"load": {"load_average_before": list(os.getloadavg())}}

    def slope(ar, nc, ns):
        h = steady(flat_grid(Rectangle(ar, 1.0), nc, ns), v, 1.0, 1e3)
        return h, float(h.force[0] @ e / (0.5 * ar) / a)

    meshes = [(2, 8), (4, 16)] if tiny else [(4, 16), (8, 32), (16, 32)]
    out["steady_slope"] = {
        str(ar): {f"{nc}x{ns}": slope(ar, nc, ns)[1] for nc, ns in meshes}
        | {"helmbold": helmbold(ar)}
        for ar in (1.0, 2.0, 4.0)
    }
    out["steady_slope_4x2A"] = {
        str(ar): {"uvlm": slope(ar, 4, int(2 * ar))[1], "helmbold": helmbold(ar)}
        for ar in (8.0, 32.0)
    }
    eff = {}
    for ar, nc, ns in ((4.0, 4, 8), (4.0, 8, 16), (8.0, 4, 16), (8.0, 8, 32)):
        h, _ = slope(ar, nc, ns)
        cl, cd = h.force_kj[0] @ e / (0.5 * ar), h.force_kj[0] @ v / (0.5 * ar)
        eff[f"AR {ar:g} {nc}x{ns}"] = {
            "span_efficiency": float(cl**2 / (math.pi * ar * cd)),
            "side_over_lift": float(abs(h.force_kj[0][0]) / cl),
        }
    out["span_efficiency"] = eff
    ars = (4, 8) if tiny else (4, 8, 16, 32)
    out["wagner_minus_phi"] = wagner_trend(ars)

    def row(motion, ar, nc, ns, sub=1):
        b, kj, wall = oscillate(motion, ar, nc, ns, sub=sub)
        return {"amplitude": abs(b), "phase_deg": math.degrees(np.angle(b)),
                "kj_amplitude": abs(kj), "kj_phase_deg": math.degrees(np.angle(kj)),
                "bernoulli_over_kj_minus_1": abs(b / kj - 1), "wall_s": wall}  # fmt: skip

    out["theodorsen"] = {m: {str(ar): row(m, ar, 4, 2 * ar) for ar in ars}
                         for m in ("heave", "pitch")}  # fmt: skip
    out["heave_mesh_AR4"] = {f"{nc}x{4 * nc}": row("heave", 4, nc, 4 * nc)
                             for nc in ((2, 4) if tiny else (2, 4, 8))}  # fmt: skip
    out["heave_time_step_AR4"] = {
        f"{nc}x8 dt=dc/U/{sub}": row("heave", 4, nc, 8, sub)
        for nc, subs in ((4, (1, 2, 4)), (2, (1, 2, 4, 8)))
        for sub in (subs[:2] if tiny else subs)
    }
    start = {}
    p = flat_grid(Rectangle(4.0, 1.0), 4, 8)
    for r in (0.5, 1.0) if tiny else (0.25, 0.5, 1.0, 2.0, 3.0):
        dt = 0.25 * r
        t = np.arange(math.ceil(6.0 / dt) + 1) * dt
        h = simulate(p, np.zeros_like(p), t, v, 1.0, wake_rows=1000, wake="prescribed",
                     kutta_joukowski=False)  # fmt: skip
        cl = h.force @ e / (0.5 * 4.0) / a
        start[f"U dt / dc = {r:g}"] = {f"{c:g} chords": float(np.interp(c, t, cl))
                                       for c in (2.0, 6.0)}  # fmt: skip
    out["impulsive_by_time_step_AR4_4x8"] = start
    uv = {"air": {"model": "uvlm"}}
    out["wake_length_paper_4x12"] = {
        f"{rows // 4} chords": dw.fixed_wing(
            uv, {"uvlm": {"wake_rows": rows}}, start="steady"
        ).summary["lift_slope_per_rad"]
        for rows in (40, 100, 400, 4000)
    }
    p = flat_grid(Rectangle(4.0, 1.0), 4, 8)
    t = np.arange(13) * 0.25
    base = simulate(p, np.zeros_like(p), t, v, 1.0, wake_rows=100, wake="prescribed")
    free = simulate(p, np.zeros_like(p), t, v, 1.0, wake_rows=100, wake="free", core=0.02)
    out["free_wake_core_0.02_3_chords_cl_ratio_minus_1"] = float(
        free.force[-1] @ e / (base.force[-1] @ e) - 1.0
    )
    out["load"]["load_average_after"] = list(os.getloadavg())
    return out


def flapping(rigid_reference: bool = True) -> dict:
    """``dw.flap`` (elastic, with the rigid wing beside it unless ``rigid_reference`` is
    false) in forward flight and hovering, with the numpy and numba kernels and the
    default ``"auto"``: CPU and wall [s]."""
    import warnings

    fl = {"rigid": False, "rigid_reference": rigid_reference}
    cases = {
        "forward": {"flapping": {**fl, "forward_flight": True},
                    "air": {"inflow_speed": 2.0, "model": "uvlm"}},
        "hover": {"flapping": fl, "uvlm": {"wake": "free", "core_radius": 0.1},
                  "air": {"model": "uvlm"}},
    }  # fmt: skip
    out = {}
    for name, sec in cases.items():
        row = {}
        for kernel in ("numpy", "numba", "auto"):
            bs.set_kernel(kernel)
            c, t = time.process_time(), time.perf_counter()
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                res = dw.flap(sec)
            row[kernel] = {"cpu_s": time.process_time() - c, "wall_s": time.perf_counter() - t,
                           "mean_lift_N": res.summary["mean_lift"]}  # fmt: skip
        bs.set_kernel("auto")
        row["cpu_ratio_numpy_over_numba"] = row["numpy"]["cpu_s"] / row["numba"]["cpu_s"]
        row["mean_lift_numba_over_numpy_minus_1"] = (
            row["numba"]["mean_lift_N"] / row["numpy"]["mean_lift_N"] - 1.0
        )
        out[name] = row
    return out


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--tiny", action="store_true", help="a smoke run (coarse, not written)")
    ap.add_argument("--repeats", type=int, default=2)
    ap.add_argument("--no-write", action="store_true", help="do not write benchmarks/uvlm.json")
    ap.add_argument("--flapping", action="store_true", help="only dw.flap by kernel")
    ap.add_argument("--no-rigid-reference", action="store_true",
                    help="with --flapping: the elastic wing alone (flapping.rigid_reference "
                    "= false; writes benchmarks/uvlm_flapping_elastic.json)")  # fmt: skip
    ap.add_argument("--calls", action="store_true",
                    help="only one call of each kernel by its size, and numba's one-off "
                    "costs in a new process (benchmarks/uvlm_calls.json)")  # fmt: skip
    ap.add_argument("--limits", action="store_true",
                    help="only the classical limits and convergence studies: update their "
                    "keys (limits, wagner_minus_phi) of uvlm.json, the rest kept")  # fmt: skip
    args = ap.parse_args()
    if args.limits:
        import datetime

        c, t = time.process_time(), time.perf_counter()
        lim = limits(args.tiny)
        lim["load"] |= {"cpu_s": time.process_time() - c, "wall_s": time.perf_counter() - t,
                        "date_utc": datetime.datetime.now(datetime.UTC).isoformat("T", "minutes"),
                        "command": "python benchmarks/uvlm.py --limits"}  # fmt: skip
        print(json.dumps(lim, indent=1))
        if not (args.tiny or args.no_write):
            path = Path(__file__).with_name("uvlm.json")
            res = json.loads(path.read_text())
            res["wagner_minus_phi"] = lim.pop("wagner_minus_phi")
            res["limits"] = lim
            path.write_text(json.dumps(res, indent=2) + "\n")
        return
    if args.flapping:
        bs.set_kernel("numba")  # compile or load before any timing
        res = {"load_average_before": list(os.getloadavg()),
               "rigid_reference": not args.no_rigid_reference,
               "flapping": flapping(not args.no_rigid_reference)}  # fmt: skip
        # the hovering case as a user runs it: a new process, the default kernel rule
        hover = ["flap", "--air-model", "uvlm", "--wake", "free", "--core-radius", "0.1", "--json"]
        if args.no_rigid_reference:
            hover += ["--rigid-reference", "false"]
        main_ = "import sys; from dragonwing.cli import main; sys.exit(main(sys.argv[1:]))"
        res["hover_cli_new_process"] = _subprocess([sys.executable, "-c", main_, *hover], 1)
        res["load_average_after"] = list(os.getloadavg())
        print(json.dumps(res, indent=1))
        name = "uvlm_flapping_elastic.json" if args.no_rigid_reference else "uvlm_flapping.json"
        if not args.no_write:
            Path(__file__).with_name(name).write_text(json.dumps(res, indent=2) + "\n")
        return
    if args.calls:
        bs.set_kernel("numba")  # compile or load before any timing
        res = {"load_average_before": list(os.getloadavg()),
               "calls": call_sizes(args.repeats, args.tiny),
               "one_off": one_off(1 if args.tiny else args.repeats),
               "load_average_after": list(os.getloadavg())}  # fmt: skip
        print(json.dumps(res, indent=1))
        if not (args.tiny or args.no_write):
            Path(__file__).with_name("uvlm_calls.json").write_text(json.dumps(res, indent=2) + "\n")
        return
    rep = 1 if args.tiny else args.repeats
    res = {"load_average_before": list(os.getloadavg()), "cpus": os.cpu_count()}
    bs.set_kernel("numba")  # compile or load once, before any timing
    res["kernel"] = kernel_calls(rep, args.tiny)
    res["runs"] = whole_runs(rep, args.tiny)
    res["rigid_lu"] = rigid_lu(rep, args.tiny)
    res["free_wake"] = free_wake(args.tiny)
    py = sys.executable
    res["numba_start"] = _subprocess(
        [py, "-c", "from dragonwing.aero.uvlm import biot_savart as b; b.set_kernel('numba')"],
        rep,
    )
    res["python_start"] = _subprocess(
        [py, "-c", "from dragonwing.aero.uvlm import biot_savart"], rep
    )
    flags = ["lift", "--air-model", "uvlm", "--json"]
    if args.tiny:
        flags += ["--chordwise-panels", "2", "--spanwise-panels", "6"]
    main_ = "import sys; from dragonwing.cli import main; sys.exit(main(sys.argv[1:]))"
    res["cli_impact"] = _subprocess([py, "-c", main_, *flags], rep)
    numba_main = ("import sys; from dragonwing.aero.uvlm import biot_savart as b; "
                  "b.set_kernel('numba'); from dragonwing.cli import main; "
                  "sys.exit(main(sys.argv[1:]))")  # fmt: skip
    res["cli_impact_numba"] = _subprocess([py, "-c", numba_main, *flags], rep)
    res["wagner_minus_phi"] = wagner_trend((4, 8) if args.tiny else (4, 8, 16, 32))
    res["load_average_after"] = list(os.getloadavg())
    print(json.dumps(res, indent=1))
    if not (args.tiny or args.no_write):
        path = Path(__file__).with_name("uvlm.json")
        if path.exists():  # the --limits run's keys are kept
            old = json.loads(path.read_text())
            res |= {k: old[k] for k in ("limits", "limits_before_load_fix") if k in old}
        path.write_text(json.dumps(res, indent=2) + "\n")


if __name__ == "__main__":
    main()
