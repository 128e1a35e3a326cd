"""OpenMDAO trim stage: alpha and the pitch control that make lift equal the weight and Cm zero.

Two balances (OpenMDAO's BalanceComp, analytic partials): flight:alpha (deg) drives aero:CL to
mass:weight / (flight:dynamic_pressure S_ref), control:<pitch> (deg) drives aero:Cm to zero (about the
reference point, the configured cg). They close a loop through the aerodynamic stage, so the group that
holds them needs a Newton solver (mdao.dsm sets it). Level flight: thrust and the flight-path angle are
not in the balance (CL = W / qS).
"""
from __future__ import annotations

import openmdao.api as om

from components.vocabulary import add_input, add_output


class RequiredLiftComp(om.ExplicitComponent):
    """trim:CL_required = mass:weight / (flight:dynamic_pressure S_ref)."""

    def initialize(self):
        self.options.declare("area", types=float, desc="reference area, m^2")
        self.options.declare("weight", types=float, desc="default weight, N")

    def setup(self):
        add_input(self, "mass:weight", val=self.options["weight"])
        add_input(self, "flight:dynamic_pressure", val=1000.0)
        add_output(self, "trim:CL_required", val=0.5)
        self.declare_partials("trim:CL_required", ["mass:weight", "flight:dynamic_pressure"])

    def compute(self, inputs, outputs):
        outputs["trim:CL_required"] = inputs["mass:weight"] / (inputs["flight:dynamic_pressure"] * self.options["area"])

    def compute_partials(self, inputs, partials):
        w, q, s = inputs["mass:weight"][0], inputs["flight:dynamic_pressure"][0], self.options["area"]
        partials["trim:CL_required", "mass:weight"] = 1.0 / (q * s)
        partials["trim:CL_required", "flight:dynamic_pressure"] = -w / (q * q * s)


class MomentTotalComp(om.ExplicitComponent):
    """trim:Cm = aero:Cm (+ aero:Cm_body where the bodies' moment is a stage of its own)."""

    def initialize(self):
        self.options.declare("bodies", types=bool, default=False)

    def setup(self):
        names = ["aero:Cm"] + (["aero:Cm_body"] if self.options["bodies"] else [])
        for name in names:
            add_input(self, name, val=0.0)
        add_output(self, "trim:Cm", val=0.0)
        self.declare_partials("trim:Cm", names, val=1.0)

    def compute(self, inputs, outputs):
        outputs["trim:Cm"] = sum(inputs[k] for k in inputs)


def trim_group(control: str, area: float, weight: float, alpha0: float = 2.0, delta0: float = 0.0,
               bodies: bool = False) -> om.Group:
    """The trim stage: required lift, the aircraft's moment and the two balances (alpha0, delta0: their
    starting values, deg; bodies: add the bodies' moment stage's aero:Cm_body)."""
    group = om.Group()
    group.add_subsystem("lift", RequiredLiftComp(area=float(area), weight=float(weight)), promotes=["*"])
    group.add_subsystem("moment", MomentTotalComp(bodies=bodies), promotes=["*"])
    balance = om.BalanceComp()
    balance.add_balance("flight:alpha", units="deg", val=alpha0, lhs_name="aero:CL", rhs_name="trim:CL_required",
                        lower=-20.0, upper=30.0, desc="angle of attack for lift = weight")
    balance.add_balance(f"control:{control}", units="deg", val=delta0, lhs_name="trim:Cm", rhs_val=0.0,
                        rhs_name="trim:Cm_target", lower=-30.0, upper=30.0, desc="pitch control for Cm = 0")
    group.add_subsystem("balance", balance, promotes=["*"])
    return group


__all__ = ["MomentTotalComp", "RequiredLiftComp", "trim_group"]
