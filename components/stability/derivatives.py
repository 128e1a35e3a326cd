"""Stability and control derivatives of a vortex-lattice model.

Sign conventions (AVL's):
- alpha, beta in radians for the derivatives (inputs in degrees); beta positive = wind from the right.
- rates non-dimensional: p_hat = p b/2V, q_hat = q c/2V, r_hat = r b/2V, body axes (x fwd, y right, z down),
  about the reference point.
- controls: per degree of deflection, positive = trailing edge down on the right-hand side (mirrored
  side x sign_dup).
- Mach: per unit Mach at fixed alpha, beta and rates (the lattice is re-factorised at M -/+ dM).
- u: per unit u/V at fixed altitude, C_u = M dC/dM (the dynamic-pressure change does not alter the
  coefficients of a linear model).
Coefficients: stability axes CL, CD, CS (wind-axis side force), CY, Cl, Cm, Cn (roll and yaw about the
stability x and z axes); body axes (x fwd, z down) CFx, CFy, CFz, CMx, CMy, CMz.
Derivatives with respect to alpha, beta, rates and controls are exact (complex step through the
post-solve of the unit solutions: the factorised matrix does not depend on them); Mach and u use
central differences with dM = 1e-3, so the truncation error is ~1e-7 relative.
Neutral point (AVL): x_np = x_ref - (Cm_alpha / CL_alpha) c_ref; static margin (x_np - x_cg) / c_ref.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from components.vlm.solver import DEG, OUTPUTS, Condition, VLMSystem

COEFFICIENTS = ("CL", "CD", "CS", "CY", "Cl", "Cm", "Cn", "CFx", "CFy", "CFz", "CMx", "CMy", "CMz")
VARIABLES = ("alpha", "beta", "p", "q", "r", "mach", "u")
SUFFIX = {"alpha": "a", "beta": "b", "p": "p", "q": "q", "r": "r", "mach": "M", "u": "u"}
UNITS = {"alpha": "per rad", "beta": "per rad", "p": "per pb/2V", "q": "per qc/2V", "r": "per rb/2V",
         "mach": "per Mach", "u": "per u/V"}
MACH_STEP = 1e-3
H = 1e-30


def coefficient_vector(system: VLMSystem, cond: Condition) -> np.ndarray:
    """COEFFICIENTS of a condition (complex-step safe)."""
    y = dict(zip(OUTPUTS, system.output_vector(cond)))
    a, b = cond.alpha * DEG, cond.beta * DEG
    cs = -y["CX"] * np.cos(a) * np.sin(b) + y["CY"] * np.cos(b) - y["CZ"] * np.sin(a) * np.sin(b)
    return np.array([y["CL"], y["CDi"], cs, y["CY"], y["Cl"], y["Cm"], y["Cn"],
                     y["CX"], y["CY"], y["CZ"], y["Cl_b"], y["Cm_b"], y["Cn_b"]])


@dataclass
class StabilityResult:
    condition: Condition
    mach: float
    compressibility: str
    base: dict  # coefficient -> value
    derivatives: dict  # (coefficient, variable) -> value; variable in VARIABLES or "d:<control>"
    x_np: float  # geometry x of the neutral point, m
    static_margin: float | None
    reference: object
    controls: tuple = field(default_factory=tuple)

    def name(self, coefficient: str, variable: str) -> str:
        """AVL-style name: CLa, Cnb, CLM, CLu; controls CLd_<control>."""
        suffix = f"d_{variable[2:]}" if variable.startswith("d:") else SUFFIX[variable]
        return f"{coefficient}{suffix}"

    def as_dict(self) -> dict:
        out = {k: float(v) for k, v in self.base.items()}
        out.update({self.name(c, v): float(val) for (c, v), val in self.derivatives.items()})
        out["Xnp"] = float(self.x_np)
        if self.static_margin is not None:
            out["static_margin"] = float(self.static_margin)
        return out

    def variables(self) -> list[str]:
        return list(VARIABLES) + [f"d:{c}" for c in self.controls]


def stability_derivatives(system_at: Callable[[float], VLMSystem], cond: Condition, mach: float,
                          x_cg: float | None = None) -> StabilityResult:
    """All derivatives at one condition; `system_at(M)` returns the factorised lattice at Mach M."""
    system = system_at(mach)
    base = coefficient_vector(system, cond)
    derivs = {}

    def complex_step(**changes):
        return coefficient_vector(system, Condition(**{**cond.__dict__, **changes})).imag / H

    per_rad = 1.0 / DEG
    columns = {
        "alpha": complex_step(alpha=cond.alpha + 1j * H) * per_rad,
        "beta": complex_step(beta=cond.beta + 1j * H) * per_rad,
        "p": complex_step(p_hat=cond.p_hat + 1j * H),
        "q": complex_step(q_hat=cond.q_hat + 1j * H),
        "r": complex_step(r_hat=cond.r_hat + 1j * H),
    }
    lo, hi = max(0.0, mach - MACH_STEP), mach + MACH_STEP
    columns["mach"] = (coefficient_vector(system_at(hi), cond) - coefficient_vector(system_at(lo), cond)) / (hi - lo)
    columns["u"] = mach * columns["mach"]
    controls = system.lattice.control_names
    for ctl in controls:
        deflections = dict(cond.deflections)
        deflections[ctl] = deflections.get(ctl, 0.0) + 1j * H
        columns[f"d:{ctl}"] = complex_step(deflections=deflections)
    for variable, column in columns.items():
        for k, coefficient in enumerate(COEFFICIENTS):
            derivs[(coefficient, variable)] = float(np.real(column[k]))
    ref = system.reference
    cla, cma = derivs[("CL", "alpha")], derivs[("Cm", "alpha")]
    x_np = ref.point[0] - cma / cla * ref.chord
    margin = None if x_cg is None else (x_np - x_cg) / ref.chord
    return StabilityResult(cond, mach, system.compressibility, dict(zip(COEFFICIENTS, np.real(base))), derivs,
                           x_np, margin, ref, controls)
