"""The power balance of the flapping wing from its histories, independent of the modal
equation's residual.

The drive holds the wing at its root and moves the frame about the stroke axis through
the body origin; the power it gives the wing is the rate Omega times the moment it
applies about that origin, found from the angular momentum balance of the whole wing:

    M_drive = d/dt int rho h r x v dA - M_air = int rho h r x a dA - sum_p r_p x F_p,

r the position of a material point from the origin (plate axes: (X, Y, w)), v = Omega x r
+ w' e_z its velocity and a = Omega' x r + Omega x (Omega x r) + 2 Omega x w' e_z + w'' e_z its
exact acceleration, F_p the air forces of the strips at their points of action r_p. The
internal forces of the plate have no resultant moment, so this is exact for the wing's
kinematics whatever equation w obeys. Over a periodic cycle the wing's kinetic and
elastic energy return, so

    <P_drive> = <P_air> + <P_damping> + <P_membrane>

with P_air = -sum_p F_p . v_p the power given to the air, ``P_damping = eta'^T diag(2 zeta
w) eta'`` the modal damping's dissipation and ``P_membrane = s(t) int n w_,x w'_,x dA`` the power
the centrifugal membrane tension takes from the bending (the rotating-blade model returns
it to the drive; with ``rotating_frame_terms = false`` the term is instead the power of the
centrifugal softening the model then drops, c(t) int rho h w w' dA, c = Omega_x^2 +
Omega_y^2). Each term is a
quadrature of the periodic solution's histories on the wing's points (the drive's moment
from the exact accelerations, not from the modal loads), so the balance checks the
d'Alembert load, the rotating-frame terms, the air load's projection on the plate and the
harmonic balance together.
"""

from __future__ import annotations

import numpy as np

from .kinematics import Kinematics
from .periodic import PeriodicState
from .wing import WingQuadrature, span_tension

__all__ = ["cycle_summary", "power_balance"]


def power_balance(
    wing: WingQuadrature,
    kin: Kinematics,
    state: PeriodicState,
    air_eval: dict | None,
    rotating_frame_terms: bool = True,
) -> dict[str, np.ndarray | float]:
    """Power histories [W] over the cycle's n_t times and their cycle means.

    Parameters
    ----------
    wing : WingQuadrature
    kin : Kinematics
    state : PeriodicState
        The periodic solution (eta, eta', eta'' (N, n_t); Omega, Omega' (n_t, 3)).
    air_eval : dict or None
        ``QuasiSteady.evaluate`` on the state (its ``strip`` and ``power``); None in vacuum.
    rotating_frame_terms : bool
        Whether the state was solved with them (module docstring).

    Returns
    -------
    dict
        ``drive``, ``inertial`` (Omega . int rho h r x a), ``air``, ``damping``,
        ``membrane`` (n_t,) [W]; ``mean_drive``, ``mean_air``, ``mean_damping``,
        ``mean_membrane``, ``gross`` (``<|P_drive|>``) [W] and ``residual``:
        ``|<P_drive> - <P_air> - <P_damping> - <P_membrane>| / <|P_drive|>`` [-].
    """
    x, y, wq = wing.rule
    phi, phi_x = wing.basis_values
    V = wing.modes.vectors
    m = wing.mass_density * wq
    X, Y = wing.position(x, y)
    U = phi @ V  # (q, N): w at the points per modal coordinate
    w, wd, wdd = U @ state.eta, U @ state.eta_dot, U @ state.eta_ddot  # (q, n)
    O, dO = state.rate, state.accel  # (n, 3)
    nt = O.shape[0]
    r = np.empty((nt, x.size, 3))
    r[..., 0], r[..., 1], r[..., 2] = X[None, :], Y[None, :], w.T
    Oq = np.broadcast_to(O[:, None, :], r.shape)
    rel = np.zeros_like(r)
    rel[..., 2] = wd.T
    acc = np.cross(np.broadcast_to(dO[:, None, :], r.shape), r)
    acc += np.cross(Oq, np.cross(Oq, r)) + 2.0 * np.cross(Oq, rel)
    acc[..., 2] += wdd.T
    # Omega . (r x a) = (Omega x r) . a
    p_inertial = np.einsum("q,nqi,nqi->n", m, np.cross(Oq, r), acc)
    p_air = np.zeros(nt)
    p_air_moment = np.zeros(nt)
    if air_eval is not None:
        s = air_eval["strip"]
        Xs, dx = s["X"][:, None], s["dx"][:, None]
        ox, oy, oz = (O[:, k][None, :] for k in range(3))
        # (Omega x r_p) . F_p for F_p = (0, Fy, Fz) at (X, y, w) and (0, 0, f_am) at mid-chord
        vy = oz * Xs - ox * s["w"]
        vz = ox * s["y"] - oy * Xs
        vzm = ox * s["y_mid"][:, None] - oy * Xs
        fam = air_eval["added_mass"]
        p_air_moment = ((s["Fy"] * vy + s["Fz"] * vz + fam * vzm) * dx).sum(0)
        if s.get("added_mass_moment") is not None:  # the strip operator's chordwise spread
            p_air_moment = p_air_moment + (ox * s["added_mass_moment"] * dx).sum(0)
        p_air = air_eval["power"]
    p_drive = p_inertial - p_air_moment
    zeta = np.asarray(state.damping_ratio, float)
    wk = wing.modes.angular_frequencies
    p_damp = np.sum(2 * (zeta * wk)[:, None] * state.eta_dot**2, axis=0)
    if rotating_frame_terms:
        r0 = float(wing.position(0.0, wing.pitch_axis_y)[0])
        n = span_tension(wing.modes.system, r0, x)
        Ux = phi_x @ V
        wx, wxd = Ux @ state.eta, Ux @ state.eta_dot
        p_membrane = state.spin * np.einsum("q,qn,qn->n", n * wq, wx, wxd)
    else:
        c = O[:, 0] ** 2 + O[:, 1] ** 2
        p_membrane = c * np.einsum("q,qn,qn->n", m, w, wd)
    gross = float(np.mean(np.abs(p_drive)))
    terms = {"drive": p_drive, "air": p_air, "damping": p_damp, "membrane": p_membrane}
    means = {k: float(v.mean()) for k, v in terms.items()}
    resid = abs(means["drive"] - means["air"] - means["damping"] - means["membrane"])
    return {
        "drive": p_drive,
        "inertial": p_inertial,
        "air": p_air,
        "damping": p_damp,
        "membrane": p_membrane,
        **{f"mean_{k}": v for k, v in means.items()},
        "gross": gross,
        "residual": resid / gross if gross > 0 else 0.0,
    }


def cycle_summary(lift, thrust, lift_rigid, thrust_rigid, p_air, p_in, energy) -> dict:
    """The loads and powers of one flapping cycle, as every air model reports them.

    Parameters
    ----------
    lift, thrust, lift_rigid, thrust_rigid : ndarray, shape (nt,)
        Over the cycle, of the elastic and of the rigid wing [N]; the rigid wing's None
        when it was not run (``flapping.rigid_reference = false``: its means None).
    p_air, p_in : ndarray, shape (nt,)
        The aerodynamic and the inertial power [W].
    energy : dict
        :meth:`~dragonwing.flight.periodic.PeriodicState.energy_terms` of the cycle [W].

    Returns
    -------
    dict
        ``mean_lift`` ... ``parametric_power`` and ``energy_balance_residual`` (relative to
        the largest term; 0 when every term is 0), in the order the CLI's table shows them.
    """
    scale = max(energy["gross"], abs(energy["damping"]), abs(energy["parametric"]))
    resid = abs(energy["load"] - energy["damping"] - energy["parametric"])
    return {
        "mean_lift": float(lift.mean()),
        "peak_lift": float(lift.max()),
        "mean_thrust": float(thrust.mean()),
        "mean_lift_rigid": None if lift_rigid is None else float(lift_rigid.mean()),
        "mean_thrust_rigid": None if thrust_rigid is None else float(thrust_rigid.mean()),
        "mean_aerodynamic_power": float(p_air.mean()),
        "peak_aerodynamic_power": float(p_air.max()),
        "peak_inertial_power": float(np.abs(p_in).max()),
        "mean_inertial_power": float(p_in.mean()),
        "deflection_load_power": energy["load"],
        "deflection_inertial_power": energy["inertial"],
        "deflection_air_power": energy["air"],
        "damping_power": energy["damping"],
        "parametric_power": energy["parametric"],
        "energy_balance_residual": float(resid / scale) if scale > 0 else 0.0,
    }
