"""The vortex lattice behind the aerodynamic-model interface (components.aero.interface)."""
from __future__ import annotations

from components.aero.interface import Condition, total_drag

from .solver import OUTPUTS, VLMSystem


class VLMModel:
    """A factorised lattice at one Mach number answering `coefficients(condition)`.

    Inviscid: its only drag part is CDi (Trefftz plane), so CD = CDi until a drag build-up adds the
    profile and body parts. Exact under complex perturbations of the condition (the unit solutions
    do not depend on it), so the stability stage differentiates it by complex step."""

    drag_parts = ("CDi",)
    complex_step = True
    mach_dependent = True  # the lattice is re-factorised at each Mach number
    variables = ("alpha", "beta", "p_hat", "q_hat", "r_hat")

    def __init__(self, system: VLMSystem):
        self.system = system
        self.reference = system.reference
        self.controls = tuple(system.lattice.control_names)
        self.description = (f"vortex lattice ({system.compressibility}, Mach {system.mach:g}, "
                            f"{system.lattice.n_panels} panels)")

    def coefficients(self, condition: Condition) -> dict:
        y = dict(zip(OUTPUTS, self.system.output_vector(condition)))
        y["CD"] = total_drag(y, self.drag_parts)
        return y
