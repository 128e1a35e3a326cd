"""A linear stability-derivative model behind the simulator's force interface, and the classical
longitudinal and lateral state-space matrices built directly from the same derivatives.

The model (Nelson, Flight Stability and Automatic Control, 2nd ed., ch. 3-5; stability axes at the
trim point, which the body axes are taken to be, so the trim angle of attack is 0 and the trim flight
path is level):
- CL = CL0 + CL_a a + CL_ad a_dot c/2V + CL_q q c/2V + CL_u du/V0 + CL_de de,
- CD = CD0 + CD_a a + CD_u du/V0,  Cm = Cm_a a + Cm_ad a_dot c/2V + Cm_q q c/2V + Cm_u du/V0 + Cm_de de,
- CY = CY_b b + CY_p p b/2V + CY_r r b/2V + CY_dr dr, and Cl, Cn likewise with aileron and rudder,
with lift and drag along the actual wind axes, the dynamic pressure of the actual speed (at the set's
density), and a
constant thrust CD0 q0 S along x that balances the trim drag. `classical_matrices` are the small-
perturbation equations of that same model (Nelson eqs. 4.48 and 5.38, with the alpha-dot terms and
the products of inertia kept), so the simulator's linearisation and the classical matrices must share
their eigenvalues: an outside check of the 6-DOF equations and of the linearisation.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .rigid_body import MassProperties


@dataclass(frozen=True)
class DerivativeSet:
    """Non-dimensional derivatives per rad (rates per unit p b/2V, q c/2V, r b/2V; u per du/V0), SI
    reference geometry and flight condition."""

    area: float  # m^2
    span: float  # m
    chord: float  # m
    speed: float  # trim true airspeed, m/s
    density: float  # kg/m^3
    mass: MassProperties
    CL0: float
    CD0: float
    derivatives: dict = field(default_factory=dict)  # e.g. {"CL_alpha": 4.44, "Cm_q": -9.96, ...}

    def d(self, name: str) -> float:
        return float(self.derivatives.get(name, 0.0))

    @property
    def dynamic_pressure(self) -> float:
        return 0.5 * self.density * self.speed**2


class LinearDerivativeModel:
    """forces(air, controls) of a DerivativeSet (see the module docstring). Controls: elevator,
    aileron, rudder in rad. `uses_alpha_dot`: the simulator supplies air.alpha_dot."""

    uses_alpha_dot = True

    def __init__(self, derivatives: DerivativeSet):
        self.s = derivatives
        self.thrust = derivatives.CD0 * derivatives.dynamic_pressure * derivatives.area

    def __call__(self, air, controls: dict):
        s, d = self.s, self.s.d
        V = air.speed
        alpha, beta = air.alpha, air.beta
        p, q, r = air.rates_b
        a_dot = getattr(air, "alpha_dot", 0.0)
        du = (V - s.speed) / s.speed
        de, da, dr = (controls.get(k, 0.0) for k in ("elevator", "aileron", "rudder"))
        ch, sp = s.chord / (2 * V), s.span / (2 * V)
        CL = (s.CL0 + d("CL_alpha") * alpha + d("CL_alpha_dot") * a_dot * ch + d("CL_q") * q * ch + d("CL_u") * du
              + d("CL_delta_e") * de)
        CD = s.CD0 + d("CD_alpha") * alpha + d("CD_u") * du + d("CD_delta_e") * de
        CY = d("CY_beta") * beta + d("CY_p") * p * sp + d("CY_r") * r * sp + d("CY_delta_a") * da + d("CY_delta_r") * dr
        Cl = d("Cl_beta") * beta + d("Cl_p") * p * sp + d("Cl_r") * r * sp + d("Cl_delta_a") * da + d("Cl_delta_r") * dr
        Cm = (d("Cm_alpha") * alpha + d("Cm_alpha_dot") * a_dot * ch + d("Cm_q") * q * ch + d("Cm_u") * du
              + d("Cm_delta_e") * de)
        Cn = d("Cn_beta") * beta + d("Cn_p") * p * sp + d("Cn_r") * r * sp + d("Cn_delta_a") * da + d("Cn_delta_r") * dr
        qs = 0.5 * s.density * V * V * s.area  # the set's own density: a linear model holds at its condition
        ca, sa = np.cos(alpha), np.sin(alpha)
        # lift and drag in the body x-z plane along the wind; side force along body y
        force = qs * np.array([-CD * ca + CL * sa, CY, -CD * sa - CL * ca]) + np.array([self.thrust, 0.0, 0.0])
        moment = qs * np.array([s.span * Cl, s.chord * Cm, s.span * Cn])
        return force, moment


def classical_matrices(s: DerivativeSet, g: float = 9.80665) -> tuple[np.ndarray, np.ndarray]:
    """(A_long on [du, dw, dq, dtheta], A_lat on [dv, dp, dr, dphi]) of the small-perturbation equations
    in stability axes at level trim (theta0 = 0), with alpha-dot terms and Ixz (Nelson eqs. 4.48, 5.38;
    Stevens & Lewis sec. 4.3 for the Ixz-coupled lateral form)."""
    d, m, u0 = s.d, s.mass.mass, s.speed
    Q, S, b, c = s.dynamic_pressure, s.area, s.span, s.chord
    Ixx, Iyy, Izz = s.mass.inertia[0, 0], s.mass.inertia[1, 1], s.mass.inertia[2, 2]
    Ixz = -s.mass.inertia[0, 2]
    # longitudinal dimensional derivatives (per unit u, w, q, w_dot)
    Xu = -(d("CD_u") + 2 * s.CD0) * Q * S / (m * u0)  # the thrust CD0 q0 S does not change with speed
    Xw = -(d("CD_alpha") - s.CL0) * Q * S / (m * u0)
    Zu = -(d("CL_u") + 2 * s.CL0) * Q * S / (m * u0)
    Zw = -(d("CL_alpha") + s.CD0) * Q * S / (m * u0)
    Zwd = -d("CL_alpha_dot") * c / (2 * u0) * Q * S / (m * u0)
    Zq = -d("CL_q") * c / (2 * u0) * Q * S / m
    Mu = d("Cm_u") * Q * S * c / (u0 * Iyy)
    Mw = d("Cm_alpha") * Q * S * c / (u0 * Iyy)
    Mwd = d("Cm_alpha_dot") * c / (2 * u0) * Q * S * c / (u0 * Iyy)
    Mq = d("Cm_q") * c / (2 * u0) * Q * S * c / Iyy
    k = 1.0 / (1.0 - Zwd)
    a_long = np.array([
        [Xu, Xw, 0.0, -g],
        [k * Zu, k * Zw, k * (u0 + Zq), 0.0],
        [Mu + Mwd * k * Zu, Mw + Mwd * k * Zw, Mq + Mwd * k * (u0 + Zq), 0.0],
        [0.0, 0.0, 1.0, 0.0],
    ])
    # lateral: side velocity v = u0 beta
    Yv = d("CY_beta") * Q * S / (m * u0)
    Yp = d("CY_p") * b / (2 * u0) * Q * S / m
    Yr = d("CY_r") * b / (2 * u0) * Q * S / m
    Lv = d("Cl_beta") * Q * S * b / u0
    Lp = d("Cl_p") * b / (2 * u0) * Q * S * b
    Lr = d("Cl_r") * b / (2 * u0) * Q * S * b
    Nv = d("Cn_beta") * Q * S * b / u0
    Np = d("Cn_p") * b / (2 * u0) * Q * S * b
    Nr = d("Cn_r") * b / (2 * u0) * Q * S * b
    # [Ixx -Ixz; -Ixz Izz] [p_dot; r_dot] = [L; N]
    inertia = np.array([[Ixx, -Ixz], [-Ixz, Izz]])
    moments = np.linalg.solve(inertia, np.array([[Lv, Lp, Lr], [Nv, Np, Nr]]))
    a_lat = np.array([
        [Yv, Yp, Yr - u0, g],
        [moments[0, 0], moments[0, 1], moments[0, 2], 0.0],
        [moments[1, 0], moments[1, 1], moments[1, 2], 0.0],
        [0.0, 1.0, 0.0, 0.0],
    ])
    return a_long, a_lat
