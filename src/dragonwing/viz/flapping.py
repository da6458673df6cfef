"""The flapping, deforming wing in 3-D over one periodic cycle (``dragonwing animate --flap``).

Each frame draws, in the body frame (X forward, Y to the tip, Z up; docs/flight.md), the
wing at time t_k = k T / frames of the periodic cycle of ``dragonwing flap``: the deformed
plate as a surface coloured by its true deflection w [mm] (drawn exaggerated by a factor f
stated in the frame, relative to the rigid wing), the rigid wing's outline (dashed), the
path of the tip's leading edge over the cycle and the body axes; beside it the tip
deflection w(l, mid-chord, t) in air and in the vacuum and the lift of the flexible and the
rigid wing over the cycle, with the frame's time marked. The positions are the library's
own (:meth:`dragonwing.flight.kinematics.Kinematics.points` of the plate points with the
deflection), the deflection the periodic state's band-limited series evaluated at the
frame times. Written whole or not at all, as ``dragonwing animate`` (GIF or MP4).

With the vortex lattice (``[air] model = "uvlm"``) each frame is a step of the march's
last cycle (frame k at step ``round(k n_c / frames)``, at most one frame per step: n_c =
``uvlm.steps_per_cycle``) and draws that step's wake, its rings coloured by their
circulation on one scale for the whole animation: the rings shed over the one cycle
before the frame (the near wake; the older sheets would shrink the wing to a speck in
forward flight); the march keeps the lattice at those steps only (``dw.flap(...,
wake_frames=frames)``). The wing is then drawn at its true
deflection (x 1), where the wake leaves its trailing edge.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import ParameterError
from ..params import Config, integer
from .animate import DPI, SIZE, _nice_factor, check_animation_path, check_fps, encode_frames
from .output import reserved_output
from .planform import outline, planform_grid

__all__ = ["FlapFrames", "flap_frames", "write_flap_animation"]


@dataclass(frozen=True)
class FlapFrames:
    """Everything the frames show, in SI units.

    Attributes
    ----------
    times : ndarray, shape (nf,)
        Frame times over one period [s].
    surface : ndarray, shape (nf, ny, nx, 3)
        Body-frame positions of the deformed wing's grid, deflection exaggerated [m].
    deflection : ndarray, shape (nf, ny, nx)
        True deflection w relative to the rigid wing [m].
    rigid_outline : ndarray, shape (nf, m, 3)
        Body-frame outline of the rigid wing [m].
    tip_path : ndarray, shape (n, 3)
        The rigid tip's leading-edge point over the cycle [m].
    cycle_phase, tip, tip_vacuum, lift, lift_rigid : ndarray, shape (n_t,)
        The cycle's histories (t f [-], [m], [m], [N], [N]); ``lift_rigid`` None when
        the rigid wing was not run beside the elastic one.
    exaggeration : float
        f: the drawn deflection is f w.
    label : str
    warnings : tuple of str
    wakes : tuple of (ndarray, ndarray)
        With the vortex lattice, per frame the corners (m + 1, ns + 1, 3) [m] in the body
        frame and circulations (m, ns) [m^2/s] of the wake rings shed over the cycle
        before it (m at most ``uvlm.steps_per_cycle``); empty otherwise.
    """

    times: np.ndarray
    surface: np.ndarray
    deflection: np.ndarray
    rigid_outline: np.ndarray
    tip_path: np.ndarray
    cycle_phase: np.ndarray
    tip: np.ndarray
    tip_vacuum: np.ndarray
    lift: np.ndarray
    lift_rigid: np.ndarray | None
    exaggeration: float
    frequency: float
    label: str
    warnings: tuple[str, ...] = ()
    wakes: tuple = ()


def _interpolate(series: np.ndarray, period: float, times: np.ndarray, harmonics: int):
    """The band-limited periodic series sampled over one period (..., n_t) at ``times``."""
    n = series.shape[-1]
    C = np.fft.rfft(series, axis=-1)[..., : harmonics + 1] / n
    C[..., 1:] *= 2.0
    k = np.arange(C.shape[-1])
    return np.real(C @ np.exp(2j * np.pi / period * np.multiply.outer(k, times)))


def flap_frames(config: Config, frames: int = 48, grid: tuple[int, int] = (21, 9)) -> FlapFrames:
    """The data of every frame of the configured flapping cycle.

    Parameters
    ----------
    config : Config
        As ``dragonwing flap`` (``[flapping]``, ``[air]``, the plate).
    frames : int
        Frames over one period, 2 to 2000.
    grid : (int, int)
        Span and chord stations of the surface.
    """
    from ..api import flap
    from ..flight.run import build_kinematics
    from ..model import build_modes

    frames = integer(2, 2000)("--frames", frames)
    lattice = config.air.model == "uvlm"
    if lattice:  # the march keeps the lattice at the frames' steps only
        from ..flight.lattice import wake_steps

        try:
            wake_steps(frames, config.uvlm.steps_per_cycle)
        except ParameterError as exc:
            raise ParameterError("--frames", frames, exc.allowed) from None
        res = flap(config, wake_frames=frames)
    else:
        res = flap(config)
    cfg = res.config  # the kinematics preset resolved
    modes = build_modes(cfg.plate, cfg.discretisation)
    system = modes.system
    kin = build_kinematics(cfg, system)
    H = cfg.flapping.harmonics
    T = kin.period
    X, Y = planform_grid(system, *grid)
    U = system.basis.values(X.ravel(), Y.ravel()) @ modes.vectors  # (q, N)
    wakes = ()
    if lattice:
        shots = res.uvlm.snapshots
        t = np.array([sn.time for sn in shots])
        u = res.summary["uvlm"]
        start = (u["cycles"] - 1) * u["steps_per_cycle"]  # the last cycle's first step
        j = [sn.step - start for sn in shots]
        eta = res.state.eta[:, j]  # the march's own steps
        n = u["steps_per_cycle"]  # the rings shed over the cycle before the frame
        wakes = tuple((sn.wake_points[: n + 1], sn.wake_gamma[:n]) for sn in shots)
    else:
        t = np.arange(frames) * (T / frames)
        eta = _interpolate(res.state.eta, T, t, H)  # (N, nf)
    w = (U @ eta).T.reshape(frames, *X.shape)
    peak = float(np.abs(w).max())
    span = cfg.plate.length
    f = 1.0 if peak == 0 or lattice else max(1.0, _nice_factor(0.15 * span / peak))
    pts = np.stack([kin.points(tk, X.ravel(), Y.ravel(), f * w[k].ravel())[0]
                    for k, tk in enumerate(t)])  # fmt: skip
    ex, ey = outline(system, 41)
    rig = kin.points(t, ex, ey)
    tt = np.linspace(0.0, T, 97)
    le_tip = (span, float(system.planform.leading_edge(span)))
    tip_path = kin.points(tt, *le_tip)[:, 0]
    s = res.summary
    label = (
        f"{s['frequency_hz']:g} Hz, stroke {s['kinematics']['stroke_amplitude']:g} deg, "
        f"stroke plane {s['kinematics']['stroke_plane_angle']:g} deg, air {s['air_model']}"
        + (f", preset {s['kinematics_preset']}" if s["kinematics_preset"] else "")
    )
    return FlapFrames(
        t, pts.reshape(frames, *X.shape, 3), w, rig, tip_path, res.times * s["frequency_hz"],
        res.tip_deflection, res.tip_deflection_vacuum, res.lift, res.lift_rigid, f,
        s["frequency_hz"], label, tuple(res.warnings), wakes,
    )  # fmt: skip


class _FlapDrawing:
    """The figure and its artists; :meth:`frame` draws frame k and returns its RGB pixels."""

    def __init__(self, data: FlapFrames) -> None:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        from matplotlib.colors import Normalize

        self.plt, self.data = plt, data
        fig = plt.figure(figsize=(SIZE[0] / DPI, SIZE[1] / DPI), dpi=DPI)
        self.fig = fig
        gs = fig.add_gridspec(2, 2, width_ratios=[1.35, 1], left=0.01, right=0.97, bottom=0.11,
                              top=0.88, hspace=0.5, wspace=0.22)  # fmt: skip
        ax3 = fig.add_subplot(gs[:, 0], projection="3d")
        allp = np.concatenate([data.surface.reshape(-1, 3), data.rigid_outline.reshape(-1, 3),
                               data.tip_path, np.zeros((1, 3)),
                               *(wp.reshape(-1, 3) for wp, _ in data.wakes)])  # fmt: skip
        lo, hi = allp.min(0), allp.max(0)
        centre, half = 0.5 * (lo + hi), 0.5 * (hi - lo).max() * 1.05
        for setlim, c in zip((ax3.set_xlim, ax3.set_ylim, ax3.set_zlim), centre, strict=True):
            setlim(c - half, c + half)
        ax3.set_box_aspect((1, 1, 1))
        ax3.set_xlabel("X forward [m]", fontsize=7)
        ax3.set_ylabel("Y span [m]", fontsize=7)
        ax3.set_zlabel("Z up [m]", fontsize=7)
        ax3.tick_params(labelsize=6)
        ax3.view_init(elev=22, azim=-60)
        ax3.plot(*data.tip_path.T, color="0.6", lw=0.8, label="tip path (leading edge)")
        L = 0.25 * half
        for v, c in zip(np.eye(3), ("tab:red", "tab:green", "tab:blue"), strict=True):
            ax3.quiver(0, 0, 0, *(L * v), color=c, lw=1, arrow_length_ratio=0.2)
        wmax = max(float(np.abs(data.deflection).max()), 1e-300)
        self.norm = Normalize(-wmax * 1e3, wmax * 1e3)
        self.cmap = plt.get_cmap("coolwarm")
        self.ax3, self.surface, self.wake = ax3, None, None
        if data.wakes:
            from matplotlib.colors import TwoSlopeNorm

            top = max((float(np.abs(g).max()) for _, g in data.wakes if g.size), default=0.0)
            top = top or 1.0
            self.wake_norm = TwoSlopeNorm(vmin=-top, vcenter=0.0, vmax=top)
            self.wake_cmap = plt.get_cmap("PuOr")
            sw = plt.cm.ScalarMappable(norm=self.wake_norm, cmap=self.wake_cmap)
            cw = fig.colorbar(sw, ax=ax3, shrink=0.5, pad=0.02, location="left")
            cw.set_label("wake ring circulation [m$^2$/s]", fontsize=7)
            cw.ax.tick_params(labelsize=6)
        (self.rigid,) = ax3.plot([], [], [], "k--", lw=0.8, label="rigid wing")
        ax3.legend(loc="upper left", fontsize=6)
        sm = plt.cm.ScalarMappable(norm=self.norm, cmap=self.cmap)
        cb = fig.colorbar(sm, ax=ax3, shrink=0.5, pad=0.08)
        cb.set_label("w [mm] (true)", fontsize=7)
        cb.ax.tick_params(labelsize=6)
        ax_tip, ax_lift = fig.add_subplot(gs[0, 1]), fig.add_subplot(gs[1, 1])
        ph = data.cycle_phase
        ax_tip.plot(ph, 1e3 * data.tip, label="in air")
        ax_tip.plot(ph, 1e3 * data.tip_vacuum, "--", label="vacuum")
        ax_tip.set_ylabel("tip w [mm]", fontsize=7)
        ax_lift.plot(ph, 1e3 * data.lift, label="flexible")
        if data.lift_rigid is not None:  # None: flapping.rigid_reference = false
            ax_lift.plot(ph, 1e3 * data.lift_rigid, "--", label="rigid")
        ax_lift.set_ylabel("lift [mN]", fontsize=7)
        ax_lift.set_xlabel("t f [-]", fontsize=7)
        self.marks = []
        for ax in (ax_tip, ax_lift):
            ax.tick_params(labelsize=6)
            ax.legend(fontsize=6)
            ax.set_xlim(0, 1)
            self.marks.append(ax.axvline(0.0, color="k", lw=0.8))
        fig.suptitle(data.label, fontsize=8)
        self.title = fig.text(0.02, 0.02, "", fontsize=7)

    def frame(self, k: int) -> np.ndarray:
        d = self.data
        if self.surface is not None:
            self.surface.remove()
        S = d.surface[k]
        colours = self.cmap(self.norm(1e3 * d.deflection[k]))
        self.surface = self.ax3.plot_surface(
            S[..., 0], S[..., 1], S[..., 2], facecolors=colours, linewidth=0, shade=False
        )
        if d.wakes:
            from mpl_toolkits.mplot3d.art3d import Poly3DCollection

            from .wake import _quads

            if self.wake is not None:
                self.wake.remove()
                self.wake = None
            wp, g = d.wakes[k]
            if g.size:
                self.wake = Poly3DCollection(
                    _quads(wp), facecolors=self.wake_cmap(self.wake_norm(g.ravel())),
                    edgecolors=(0, 0, 0, 0.1), linewidths=0.2, alpha=0.8,
                )  # fmt: skip
                self.ax3.add_collection3d(self.wake)
        r = d.rigid_outline[k]
        self.rigid.set_data_3d(r[:, 0], r[:, 1], r[:, 2])
        phase = d.times[k] * d.frequency
        for m in self.marks:
            m.set_xdata([phase, phase])
        text = f"t f = {phase:.3f}   deflection drawn x {d.exaggeration:g}"
        if d.wakes:
            text += "   wake: the rings shed over the last cycle"
        self.title.set_text(text)
        self.fig.canvas.draw()
        return np.asarray(self.fig.canvas.buffer_rgba())[..., :3].copy()

    def close(self) -> None:
        self.plt.close(self.fig)


def write_flap_animation(data: FlapFrames, path, fps: float = 12.0) -> Path:
    """Write the cycle's frames to ``path`` (.gif or .mp4), whole or not at all; the
    animation loops (the cycle is periodic)."""
    check_animation_path(path)
    check_fps(fps)
    drawing = _FlapDrawing(data)
    try:
        with reserved_output(path) as tmp:
            encode_frames((drawing.frame(k) for k in range(data.times.size)), tmp, path, fps)
    finally:
        drawing.close()
    return Path(path)
