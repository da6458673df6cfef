"""The flapping lattice's outputs kept beside the cycle (``FlapResult.uvlm``): its
histories, pressure and final wake (:class:`FlapLattice`, exported by
``FlapResult.to_xarray``) and the wake at the animation's steps (:class:`WakeSnapshot`,
``dw.flap(..., wake_frames=n)``; docs/uvlm.md, "Pictures and files"); the march's
time step (:func:`steps_per_cycle`) and the size of its run (:func:`run_pairs`)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import ParameterError
from ..params import integer

__all__ = [
    "MAX_WAKE_FRAMES",
    "FlapLattice",
    "WakeSnapshot",
    "run_pairs",
    "steps_per_cycle",
    "wake_steps",
]

#: Most wake snapshots one run keeps (``wake_frames``: the animation's frames).
MAX_WAKE_FRAMES = 2000


@dataclass(frozen=True, repr=False)
class WakeSnapshot:
    """The lattice at one step of a run (kept for the frames of ``animate --flap``).

    Attributes
    ----------
    step : int
        The step's index in the run.
    time : float
        Its time from the start of the last cycle [s] (``FlapResult.times``' origin).
    points : ndarray, shape (nc + 1, ns + 1, 3)
        The surface grid in body axes [m].
    wake_points : ndarray, shape (m + 1, ns + 1, 3)
        The wake's corners [m] (first row: the trailing edge's rings).
    wake_gamma : ndarray, shape (m, ns)
        The wake rings' circulations [m^2/s].
    """

    step: int
    time: float
    points: np.ndarray
    wake_points: np.ndarray
    wake_gamma: np.ndarray


@dataclass(frozen=True, repr=False)
class FlapLattice:
    """The vortex lattice's own outputs of the last cycle of ``dragonwing flap`` (body axes:
    X forward, Y to the tip, Z up; SI units), ``FlapResult.uvlm``.

    Attributes
    ----------
    times : ndarray, shape (n_c,)
        From the last cycle's start [s] (``FlapResult.times``).
    force, force_kj : ndarray, shape (n_c, 3)
        The Bernoulli panel forces' sum and the Kutta-Joukowski segment forces [N] of the
        elastic wing (the rigid one with ``flapping.rigid``).
    moment : ndarray, shape (n_c, 3)
        The air's moment about the body origin (the stroke pivot) [N m].
    power : ndarray, shape (n_c,)
        Power of the air on the wing at the collocation points [W] (the wing gives the
        air its negative; ``FlapResult.aerodynamic_power`` is taken at the panels' centres).
    pressure : ndarray, shape (n_c, nc, ns)
        Pressure jump along the panels' normals [Pa].
    points : ndarray, shape (nc + 1, ns + 1, 3)
        The surface grid at the last step [m].
    wake_points : ndarray, shape (m + 1, ns + 1, 3)
        The final wake's corners [m]; ``wake_gamma`` (m, ns) its rings' circulations
        [m^2/s].
    snapshots : tuple of WakeSnapshot
        The lattice at the steps asked for (``dw.flap(..., wake_frames=n)``), times from
        the last cycle's start.
    """

    times: np.ndarray
    force: np.ndarray
    force_kj: np.ndarray
    moment: np.ndarray
    power: np.ndarray
    pressure: np.ndarray
    points: np.ndarray
    wake_points: np.ndarray
    wake_gamma: np.ndarray
    snapshots: tuple = ()

    def data_vars(self) -> dict:
        """The xarray variables (``FlapResult.to_xarray``): name -> (dims, values, attrs)."""
        return {
            "force": (("time", "xyz"), self.force,
                      {"units": "N", "long_name": "Bernoulli force, body axes"}),
            "force_kj": (("time", "xyz"), self.force_kj,
                         {"units": "N", "long_name": "Kutta-Joukowski force, body axes"}),
            "moment": (("time", "xyz"), self.moment,
                       {"units": "N m", "long_name": "air moment about the body origin"}),
            "power": ("time", self.power,
                      {"units": "W", "long_name": "power of the air on the wing"}),
            "pressure": (("time", "chordwise", "spanwise"), self.pressure,
                         {"units": "Pa", "long_name": "pressure jump along +n"}),
            "grid": (("chord_station", "span_station", "xyz"), self.points,
                     {"units": "m", "long_name": "surface grid at the last step"}),
            "wake_corners": (("wake_row", "wake_station", "xyz"), self.wake_points,
                             {"units": "m", "long_name": "final wake corners (row 0: the "
                              "trailing edge's rings)"}),
            "wake_gamma": (("wake_ring", "spanwise"), self.wake_gamma,
                           {"units": "m^2/s", "long_name": "final wake ring circulations"}),
        }  # fmt: skip


def wake_steps(frames, steps_per_cycle: int) -> list[int]:
    """The steps of one cycle (0 .. n_c - 1 from its start) of ``frames`` evenly spaced
    frames, ``round(k n_c / frames)``; at most one frame per step."""
    frames = integer(1, MAX_WAKE_FRAMES)("wake_frames", frames)
    if frames > steps_per_cycle:
        raise ParameterError(
            "wake_frames", frames, f"at most uvlm.steps_per_cycle = {steps_per_cycle} (a "
            "frame per step of the march: the lattice has no state between steps)",
        )  # fmt: skip
    return [round(k * steps_per_cycle / frames) % steps_per_cycle for k in range(frames)]


def steps_per_cycle(config, period: float) -> tuple[int, float, tuple]:
    """(steps per flapping cycle, dt [s], (the key that set them, its value)):
    ``uvlm.time_step`` when set (a whole fraction of the period 1/f), else
    ``uvlm.steps_per_cycle``."""
    u = config.uvlm
    if u.time_step is None:
        n = int(u.steps_per_cycle)
        return n, period / n, ("uvlm.steps_per_cycle", n)
    n = round(period / u.time_step)
    if n < 4 or abs(n * u.time_step - period) > 1e-9 * period:
        raise ParameterError(
            "uvlm.time_step", u.time_step, f"a whole fraction 1/(f n), n >= 4, of the "
            f"flapping period {period:.6g} s (or unset: uvlm.steps_per_cycle)",
        )  # fmt: skip
    return n, period / n, ("uvlm.time_step", u.time_step)


def run_pairs(nc: int, ns: int, steps: int, wake_rows: int, wake: str, elastic: bool) -> float:
    """Point-segment pairs of the Biot-Savart calls of a march of ``steps`` steps on an
    nc x ns lattice (one coupling pass a step: a lower bound for the elastic wing), the
    estimate by which the march chooses its kernel
    (:func:`~dragonwing.aero.uvlm.biot_savart.run_kernel`).

    Per step k, with m = min(k, wake_rows) wake rows and S(r) = (r + 1) ns + r (ns + 1)
    the distinct segments of r rows of rings: the wake at the collocation points, nc ns
    S(m); the Kutta-Joukowski force at the bound segments' midpoints, S(nc) (S(nc) +
    S(m)); a deforming wing's influence matrix, nc ns S(nc); a free wake's convection,
    (m + 1)(ns + 1)(S(nc) + S(m)). Tested against the count of a march."""
    m = np.minimum(np.arange(int(steps), dtype=float), float(wake_rows))
    seg_w = np.where(m > 0, (m + 1) * ns + m * (ns + 1), 0.0)
    seg_b = (nc + 1) * ns + nc * (ns + 1)
    per = nc * ns * seg_w + seg_b * (seg_b + seg_w)
    if elastic:
        per = per + nc * ns * seg_b
    if wake == "free":
        per = per + (m + 1) * (ns + 1) * (seg_b + seg_w)
    return float(per.sum())
