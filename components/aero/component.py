"""OpenMDAO component of the total drag: aero:CD as the sum of the drag parts the model's stages give,
and aero:L_over_D.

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
