"""OpenMDAO components of the aircraft's totals: aero:CD as the sum of the drag parts the model's stages
give, and aero:L_over_D (DragTotalComp); the dimensional forces and moments and the reference
quantities a larger framework couples to (LoadsComp).

Inputs: aero:CL and each part in `parts` (e.g. aero:CDi from the vortex lattice; aero:CDi and
aero:CDp from the lifting line; later the drag build-up's parts). Outputs: aero:CD = sum of the
parts, aero:L_over_D = CL / CD (0 where CD is 0, as in zero-lift symmetric inviscid flight).
Analytic partials.
"""
from __future__ import annotations

import openmdao.api as om

from components.vocabulary import add_input, add_output


class DragTotalComp(om.ExplicitComponent):
    def initialize(self):
        self.options.declare("parts", types=tuple, desc="promoted names of the drag parts, e.g. ('aero:CDi',)")

    def setup(self):
        add_input(self, "aero:CL", val=0.0)
        for part in self.options["parts"]:
            add_input(self, part, val=0.0)
        add_output(self, "aero:CD", val=0.0)
        add_output(self, "aero:L_over_D", val=0.0)
        parts = list(self.options["parts"])
        self.declare_partials("aero:CD", parts, val=1.0)
        self.declare_partials("aero:L_over_D", ["aero:CL"] + parts)
        # checked by complex step: L/D of order 1e2 on CD of order 1e-2 curves too much for a plain step
        self.set_check_partial_options(wrt="*", method="cs")

    def compute(self, inputs, outputs):
        cd = sum(inputs[p][0] for p in self.options["parts"])
        outputs["aero:CD"] = cd
        outputs["aero:L_over_D"] = inputs["aero:CL"][0] / cd if abs(cd) > 1e-14 else 0.0

    def compute_partials(self, inputs, J):
        cd = sum(inputs[p][0] for p in self.options["parts"])
        cl = inputs["aero:CL"][0]
        zero = abs(cd) <= 1e-14
        J["aero:L_over_D", "aero:CL"] = 0.0 if zero else 1.0 / cd
        for p in self.options["parts"]:
            J["aero:L_over_D", p] = 0.0 if zero else -cl / cd**2


# (dimensional output, coefficient, reference length, body part added where the model has it)
LOADS = (("aero:lift", "aero:CL", None, None), ("aero:drag", "aero:CD", None, None),
         ("aero:side_force", "aero:CY", None, "aero:CY_body"), ("aero:roll_moment", "aero:Cl", "span", None),
         ("aero:pitch_moment", "aero:Cm", "chord", "aero:Cm_body"), ("aero:yaw_moment", "aero:Cn", "span", "aero:Cn_body"))


class LoadsComp(om.ExplicitComponent):
    """Forces (N) and moments (N m) of the coefficients: F = q S C, M = q S l C with l = b_ref (roll, yaw)
    or c_ref (pitch); stability axes, moments about the reference point (the coefficients' own axes and
    point). With the semi-empirical stage in the model its body terms are added (bodies=True). Also the
    reference area, chord and span themselves, so a coupled discipline need not know the configuration.
    Analytic partials."""

    def initialize(self):
        self.options.declare("area", types=float, desc="S_ref, m**2")
        self.options.declare("chord", types=float, desc="c_ref, m")
        self.options.declare("span", types=float, desc="b_ref, m")
        self.options.declare("bodies", types=bool, default=False, desc="add aero:CY_body, Cm_body, Cn_body")

    def _parts(self, body):
        return [body] if body and self.options["bodies"] else []

    def setup(self):
        add_input(self, "flight:dynamic_pressure", val=1.0)
        for out, coefficient, _, body in LOADS:
            for name in [coefficient] + self._parts(body):
                add_input(self, name, val=0.0)
            add_output(self, out, val=0.0)
            self.declare_partials(out, [coefficient, "flight:dynamic_pressure"] + self._parts(body))
        for kind in ("area", "chord", "span"):
            add_output(self, f"aero:reference_{kind}", val=self.options[kind])
        self.set_check_partial_options(wrt="*", method="cs")

    def _scale(self, length):
        return self.options["area"] * (1.0 if length is None else self.options[length])

    def compute(self, inputs, outputs):
        q = inputs["flight:dynamic_pressure"][0]
        for out, coefficient, length, body in LOADS:
            c = inputs[coefficient][0] + sum(inputs[p][0] for p in self._parts(body))
            outputs[out] = q * self._scale(length) * c
        for kind in ("area", "chord", "span"):
            outputs[f"aero:reference_{kind}"] = self.options[kind]

    def compute_partials(self, inputs, J):
        q = inputs["flight:dynamic_pressure"][0]
        for out, coefficient, length, body in LOADS:
            scale = self._scale(length)
            J[out, "flight:dynamic_pressure"] = scale * (inputs[coefficient][0]
                                                         + sum(inputs[p][0] for p in self._parts(body)))
            for name in [coefficient] + self._parts(body):
                J[out, name] = q * scale
