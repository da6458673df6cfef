"""The vortex lattice's loads against Theodorsen (docs/uvlm.md, "Heaving and pitching").

Run ``python benchmarks/uvlm_loads.py [--ars 4 8 16 32] [--chordwise 2 4 8] [--sub 1 2 4]``:
a rigid rectangle of chord 1 (rho = U = 1) heaving (h0 = 0.01 c) or pitching (0.01 rad
about the quarter chord) at k = omega c / (2 U) (default 0.5236, a period of 24 steps at
dt = dc / U with 4 chordwise panels) for 3 cycles, prescribed wake, no core; the last
cycle fitted by least squares. Prints |L| / |L_Theodorsen| and the phase error [deg] of
the Bernoulli panel lift and the Kutta-Joukowski segment lift, by aspect ratio
(spanwise panels ``--span-per-chord`` x AR x chordwise / 4), chordwise panels and time
step (dt = dc / (U sub)).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np

from dragonwing.aero.uvlm import simulate
from dragonwing.aero.uvlm.analytic import heave_lift, pitch_lift
from dragonwing.aero.uvlm.geometry import flat_grid
from dragonwing.plate.planform import Rectangle


def oscillate(motion, ar, nc, ns, k=0.5236, sub=1, cycles=3, axis=0.25):
    """(Bernoulli, Kutta-Joukowski) complex lift per span over Theodorsen's, and the
    wall time [s]."""
    p0 = flat_grid(Rectangle(ar, 1.0), nc, ns)
    omega = 2.0 * k
    period = 2 * math.pi / omega
    spc = max(4, round(period * nc * sub))
    dt = period / spc
    t = np.arange(cycles * spc + 1) * dt
    amp = 0.01
    pts = np.broadcast_to(p0, (t.size, *p0.shape)).copy()
    vel = np.zeros_like(pts)
    if motion == "heave":
        pts[..., 2] = (amp * np.sin(omega * t))[:, None, None]
        vel[..., 2] = (amp * omega * np.cos(omega * t))[:, None, None]
        ref = heave_lift(k, 1.0, 1.0, 1.0)
    else:  # nose up about y = axis: z = (axis - y) sin(alpha)
        al, ald = amp * np.sin(omega * t), amp * omega * np.cos(omega * t)
        dy = p0[None, ..., 1] - axis
        pts[..., 1] = axis + dy * np.cos(al)[:, None, None]
        pts[..., 2] = -dy * np.sin(al)[:, None, None]
        vel[..., 1] = -dy * (np.sin(al) * ald)[:, None, None]
        vel[..., 2] = -dy * (np.cos(al) * ald)[:, None, None]
        ref = pitch_lift(k, 1.0, 1.0, 1.0, axis)
    t0 = time.perf_counter()
    res = simulate(pts, vel, t, [0.0, 1.0, 0.0], 1.0, wake_rows=10**5, wake="prescribed")
    wall = time.perf_counter() - t0
    last = t >= t[-1] - period + 1e-9
    m = np.stack([np.ones(last.sum()), np.cos(omega * t[last]), np.sin(omega * t[last])], 1)
    out = []
    for f in (res.force[:, 2], res.force_kj[:, 2]):
        _, bc, bs = np.linalg.lstsq(m, f[last], rcond=None)[0]
        out.append(complex(bs, bc) / amp / ar / ref)
    return out[0], out[1], wall


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--motion", choices=("heave", "pitch"), nargs="+", default=["heave", "pitch"])
    ap.add_argument("--ars", type=float, nargs="+", default=[4, 8, 16, 32])
    ap.add_argument("--chordwise", type=int, nargs="+", default=[4])
    ap.add_argument("--sub", type=int, nargs="+", default=[1])
    ap.add_argument("--span-per-chord", type=float, default=2.0,
                    help="spanwise panels per unit of AR at 4 chordwise panels / 4")  # fmt: skip
    ap.add_argument("--k", type=float, default=0.5236)
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    rows = []
    for motion in args.motion:
        for ar in args.ars:
            for nc in args.chordwise:
                for sub in args.sub:
                    ns = max(1, round(args.span_per_chord * ar * nc / 4))
                    b, kj, wall = oscillate(motion, ar, nc, ns, args.k, sub)
                    row = {"motion": motion, "aspect_ratio": ar, "mesh": f"{nc}x{ns}",
                           "sub": sub, "bernoulli_amplitude": abs(b),
                           "bernoulli_phase_deg": math.degrees(np.angle(b)),
                           "kj_amplitude": abs(kj), "kj_phase_deg": math.degrees(np.angle(kj)),
                           "wall_s": wall}  # fmt: skip
                    rows.append(row)
                    if not args.json:
                        print(f"{motion} AR {ar:g} {nc}x{ns} dt=dc/U/{sub}: Bernoulli "
                              f"{abs(b):.4f} {row['bernoulli_phase_deg']:+.2f} deg, KJ "
                              f"{abs(kj):.4f} {row['kj_phase_deg']:+.2f} deg ({wall:.1f} s)",
                              flush=True)  # fmt: skip
    if args.json:
        print(json.dumps(rows, indent=2))


if __name__ == "__main__":
    main()
