"""The lifting line behind the aerodynamic-model interface (components.aero.interface)."""
from __future__ import annotations

import numpy as np

from components.aero.interface import AeroModelError, Condition, refuse_unmodelled
from components.vlm.solver import freestream

from .solver import LiftingLine


class LiftingLineModel:
    """A lifting line answering `coefficients(condition)`: alpha and beta (no rates or controls yet; a
    condition that sets them is refused). Drag parts CDi (the vortex system's force along the free
    stream) and CDp (section profile drag along the local flow). Exact under complex perturbations:
    the converged circulation takes one more complex Newton step."""

    drag_parts = ("CDi", "CDp")
    complex_step = True
    variables = ("alpha", "beta")
    controls = ()

    def __init__(self, line: LiftingLine):
        self.line = line
        self.reference = line.reference
        self.description = f"lifting line ({line.st.n} stations, {line.control_point}-chord control points)"

    def coefficients(self, condition: Condition) -> dict:
        refuse_unmodelled(self, condition)
        alpha, beta = condition.alpha, condition.beta
        base = self.line.solve(float(np.real(alpha)), float(np.real(beta)))
        if not base.converged:
            raise AeroModelError(f"{self.description}: no converged solution at alpha {np.real(alpha):g}, "
                                 f"beta {np.real(beta):g} deg (residual {base.residual:.2e})")
        G = base.gamma
        if np.iscomplexobj(alpha) or np.iscomplexobj(beta):
            line = self.line
            G, ok, _, res = line._newton(G.astype(complex), freestream(alpha, beta), line.u_a, line.u_n)
            if not ok:
                raise AeroModelError(f"{self.description}: the complex-step Newton step did not converge "
                                     f"(residual {res:.2e})")
        return self.line.coefficient_dict(alpha, beta, G)
