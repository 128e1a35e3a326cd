"""The lifting line behind the aerodynamic-model interface (components.aero.interface)."""
from __future__ import annotations

import numpy as np

from components.aero.interface import AeroModelError, Condition, refuse_unmodelled
from .solver import LiftingLine


class LiftingLineModel:
    """A lifting line answering `coefficients(condition)`: alpha, beta, body rates (the rotation's
    velocity at each station) and flap-type controls (thin-airfoil section angle shift, see
    stations.flap_effectiveness). Drag parts CDi (the vortex system's force along the free stream) and
    CDp (section profile drag along the local flow). Exact under complex perturbations: the converged
    circulation takes one more complex Newton step."""

    drag_parts = ("CDi", "CDp")
    complex_step = True
    variables = ("alpha", "beta", "p_hat", "q_hat", "r_hat")

    def __init__(self, line: LiftingLine):
        self.line = line
        self.reference = line.reference
        self.controls = tuple(line.st.control_names)
        self.description = f"lifting line ({line.st.n} stations, {line.control_point}-chord control points)"

    def solve(self, condition: Condition):
        """The LLResult of the condition's real part (raises AeroModelError if it does not converge)."""
        refuse_unmodelled(self, condition)
        c = condition
        real = {k: float(np.real(getattr(c, k))) for k in ("alpha", "beta", "p_hat", "q_hat", "r_hat")}
        base = self.line.solve(real["alpha"], real["beta"], p_hat=real["p_hat"], q_hat=real["q_hat"],
                               r_hat=real["r_hat"], deflections={k: float(np.real(v)) for k, v in c.deflections.items()})
        if not base.converged:
            raise AeroModelError(f"{self.description}: no converged solution at alpha {real['alpha']:g}, "
                                 f"beta {real['beta']:g} deg (residual {base.residual:.2e})")
        return base

    def coefficients(self, condition: Condition) -> dict:
        base = self.solve(condition)
        c, line = condition, self.line
        flow = line.flow(c.alpha, c.beta, c.p_hat, c.q_hat, c.r_hat, c.deflections)
        G = base.gamma
        if any(np.iscomplexobj(a) for a in (flow.at_force, flow.at_angle, flow.offset)):
            G, ok, _, res = line._newton(G.astype(complex), flow, line.u_a, line.u_n)
            if not ok:
                raise AeroModelError(f"{self.description}: the complex-step Newton step did not converge "
                                     f"(residual {res:.2e})")
        return line.coefficient_dict(c.alpha, c.beta, G, flow)
