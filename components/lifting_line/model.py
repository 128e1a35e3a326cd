"""The lifting line behind the aerodynamic-model interface (components.aero.interface)."""
from __future__ import annotations

import dataclasses

import numpy as np

from components.aero.interface import DEG, AeroModelError, Condition, refuse_unmodelled
from components.vlm.biot_savart import CORE_FRACTION, horseshoe_velocity
from .solver import LiftingLine


class LiftingLineModel:
    """A lifting line answering `coefficients(condition)`: alpha, beta, body rates (the rotation's
    velocity at each station) and flap-type controls (thin-airfoil section angle shift, see
    stations.flap_effectiveness). Drag parts CDi (the vortex system's force along the free stream) and
    CDp (section profile drag along the local flow). Exact under complex perturbations: the converged
    circulation takes one more complex Newton step."""

    drag_parts = ("CDi", "CDp")
    complex_step = True
    variables = ("alpha", "beta", "p_hat", "q_hat", "r_hat", "alphadot_hat")
    LAG_STEP = 0.25  # deg, central differences of the converged circulation for d(downwash)/d(alpha)

    def __init__(self, line: LiftingLine):
        self.line = line
        self.roles = dict(zip(line.st.names, line.st.roles))  # the alpha-dot lag needs the wing and the tail
        self._last = None  # (condition key, LLResult)
        # alpha (deg, rounded) -> circulation of a continuation sweep: solves at that alpha start from it,
        # so tables past stall stay on the sweep's branch (the aero deck sets it)
        self.branch: dict = {}
        self.reference = line.reference
        self.controls = tuple(line.st.control_names)
        self.description = f"lifting line ({line.st.n} stations, {line.control_point}-chord control points)"

    def solve(self, condition: Condition):
        """The LLResult of the condition's real part (raises AeroModelError if it does not converge).
        The last one is kept: the drag build-up asks for the same condition's station cl."""
        refuse_unmodelled(self, condition)
        c = condition
        real = {k: float(np.real(getattr(c, k))) for k in ("alpha", "beta", "p_hat", "q_hat", "r_hat")}
        deflections = {k: float(np.real(v)) for k, v in c.deflections.items()}
        key = (tuple(real.values()), tuple(sorted(deflections.items())), id(self.line.station_polars),
               self.line.reynolds.tobytes())
        if self._last is not None and self._last[0] == key:
            return self._last[1]
        base = self.line.solve(real["alpha"], real["beta"], guess=self.branch.get(round(real["alpha"], 9)),
                               p_hat=real["p_hat"], q_hat=real["q_hat"], r_hat=real["r_hat"], deflections=deflections)
        if not base.converged:
            raise AeroModelError(f"{self.description}: no converged solution at alpha {real['alpha']:g}, "
                                 f"beta {real['beta']:g} deg (residual {base.residual:.2e})")
        self._last = (key, base)
        return base

    def coefficients(self, condition: Condition) -> dict:
        base = self.solve(condition)
        c, line = condition, self.line
        flow = line.flow(c.alpha, c.beta, c.p_hat, c.q_hat, c.r_hat, c.deflections)
        if c.alphadot_hat != 0:
            flow = dataclasses.replace(flow, offset=flow.offset + self.downwash_lag(condition) * c.alphadot_hat)
        G = base.gamma
        if any(np.iscomplexobj(a) for a in (flow.at_force, flow.at_angle, flow.offset)):
            G, ok, _, res = line._newton(G.astype(complex), flow, line.u_a, line.u_n)
        elif c.alphadot_hat != 0:
            G, ok, _, res = line._newton(G, flow, line.u_a, line.u_n)
            if not ok:
                raise AeroModelError(f"{self.description}: the complex-step Newton step did not converge "
                                     f"(residual {res:.2e})")
        # each surface's share of CL for reports, from the same loads (not differentiated)
        return line.coefficient_dict(c.alpha, c.beta, G, flow, surface_shares=not np.iscomplexobj(G))

    def _circulation_slope(self, condition: Condition):
        """dG/dalpha per rad at the condition's real part (central differences of converged solves)."""
        h = self.LAG_STEP
        G = [self.solve(Condition(**{**condition.__dict__, "alpha": float(np.real(condition.alpha)) + s,
                                     "alphadot_hat": 0.0})).gamma for s in (-h, h)]
        return (G[1] - G[0]) / (2 * h * DEG)

    def downwash_lag(self, condition: Condition) -> np.ndarray:
        """Section angle change (deg) per unit alphadot c/2V at each station: the tail sees the downwash
        the wing shed l/V earlier (Etkin & Reid, "Dynamics of Flight", sec. 5.9), so its angle rises by
        d(eps_i)/d(alpha) alpha-dot l_i / V = d(eps_i)/d(alpha) (2 l_i / c) alphadot_hat. eps_i is the
        downwash the wing's own trailing vortices induce at tail station i (the lifting line's horseshoes,
        not a chart), l_i the x distance from the wing's mean quarter-chord point. Zero on the wing."""
        st, line = self.line.st, self.line
        wing = np.isin(st.surface, [k for k, name in enumerate(st.names) if self.roles.get(name) == "wing"])
        tail = np.isin(st.surface, [k for k, name in enumerate(st.names) if self.roles.get(name) in ("htail",)])
        out = np.zeros(st.n)
        if not np.any(wing) or not np.any(tail):
            return out
        dG = self._circulation_slope(condition)
        induced = np.einsum("ijk,j->ik", line.V[np.ix_(tail, wing)], dG[wing])  # d(velocity)/d(alpha), (n_t, 3)
        deps = -np.einsum("ik,ik->i", induced, line.u_n[tail])  # downwash positive
        x_wing = np.sum(st.cp[wing, 0] * st.area[wing]) / np.sum(st.area[wing])
        out[tail] = deps * 2.0 * (st.cp[tail, 0] - x_wing) / self.reference.chord / DEG
        return out

    def flow_angle_slope(self, points: np.ndarray, condition: Condition) -> np.ndarray:
        """d(flow angle in the x-z plane)/d(alpha) at points (m, 3): 1 in free flow, with the upwash and
        downwash of the lifting surfaces (Multhopp's dbeta/dalpha, from the model's own vortices)."""
        line = self.line
        dG = self._circulation_slope(condition)
        V = horseshoe_velocity(points, line.st.left, line.st.right, CORE_FRACTION * line.st.chord)
        d = np.einsum("ijk,j->ik", V, dG)
        a = float(np.real(condition.alpha)) * DEG
        return 1.0 + d[:, 2] * np.cos(a) - d[:, 0] * np.sin(a)
