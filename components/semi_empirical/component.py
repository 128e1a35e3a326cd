"""OpenMDAO component of the drag build-up (components.semi_empirical.buildup).

Inputs: flight:speed (m/s), flight:kinematic_viscosity (m**2/s), flight:mach, aero:CL (the wave drag's
lift), and <surface>:area (m**2) and <surface>:mac (m) of every built-up surface, from the geometry
stage, so planform design variables reach the friction and wave drag. Outputs: aero:CD_friction,
aero:CD_form, aero:CD_interference, aero:CD_wave, on the reference area; the drag-total stage adds them
to aero:CD. Partials: complex step through the kernel (exact; it is complex-step safe in every input).
"""
from __future__ import annotations

import numpy as np
import openmdao.api as om

from components.vocabulary import add_input, add_output

from .buildup import Buildup

OUTPUTS = ("CD_friction", "CD_form", "CD_interference", "CD_wave")
BODY_OUTPUTS = ("Cm_body", "Cn_body", "CY_body")


class DragBuildupComp(om.ExplicitComponent):
    def initialize(self):
        self.options.declare("buildup", types=Buildup)
        self.options.declare("areas", types=dict, desc="baseline area (m^2) of each surface the build-up reads")
        self.options.declare("macs", types=dict, desc="baseline MAC (m) of each surface the build-up reads")

    @property
    def surfaces(self) -> list[str]:
        b = self.options["buildup"]
        return sorted({s.name for s in (*b.surfaces, *b.wave_surfaces)})

    def setup(self):
        add_input(self, "flight:speed", val=100.0)
        add_input(self, "flight:kinematic_viscosity", val=1.5e-5)
        add_input(self, "flight:mach", val=0.0)
        add_input(self, "aero:CL", val=0.0)
        for name in self.surfaces:
            add_input(self, f"{name}:area", val=self.options["areas"][name])
            add_input(self, f"{name}:mac", val=self.options["macs"][name])
        for out in OUTPUTS:
            add_output(self, f"aero:{out}", val=0.0)
        self.declare_partials("*", "*", method="cs")
        # checks: relative central steps (the inputs range from a viscosity of 1e-5 to areas of 1e2)
        self.set_check_partial_options(wrt="*", method="fd", form="central", step=1e-6, step_calc="rel_avg")

    def compute(self, inputs, outputs):
        areas = {n: inputs[f"{n}:area"][0] for n in self.surfaces}
        macs = {n: inputs[f"{n}:mac"][0] for n in self.surfaces}
        y = self.options["buildup"].coefficients(inputs["flight:speed"][0], inputs["flight:kinematic_viscosity"][0],
                                                 inputs["flight:mach"][0], inputs["aero:CL"][0], areas, macs)
        for out in OUTPUTS:
            outputs[f"aero:{out}"] = y[out]


class BodyTermsComp(om.ExplicitComponent):
    """The bodies' moments and side force (components.semi_empirical.bodies) as linear terms in alpha and
    beta: aero:Cm_body = Cm_alpha alpha, aero:Cn_body = Cn_beta beta, aero:CY_body = CY_beta beta (per
    rad, the derivatives fixed when the model is built: Multhopp's integral on the configured alpha's
    upwash), and aero:Cm_aircraft = aero:Cm + aero:Cm_body, what a study trims. Analytic partials."""

    def initialize(self):
        self.options.declare("terms", desc="components.semi_empirical.model.BodyTerms")

    def setup(self):
        add_input(self, "flight:alpha", val=0.0)
        add_input(self, "flight:beta", val=0.0)
        add_input(self, "aero:Cm", val=0.0)
        for name in BODY_OUTPUTS:
            add_output(self, f"aero:{name}", val=0.0)
        add_output(self, "aero:Cm_aircraft", val=0.0)
        t = self.options["terms"]
        rad = np.pi / 180.0
        self.declare_partials("aero:Cm_body", "flight:alpha", val=t.cm_alpha * rad)
        self.declare_partials("aero:Cm_aircraft", "flight:alpha", val=t.cm_alpha * rad)
        self.declare_partials("aero:Cm_aircraft", "aero:Cm", val=1.0)
        self.declare_partials("aero:Cn_body", "flight:beta", val=t.cn_beta * rad)
        self.declare_partials("aero:CY_body", "flight:beta", val=t.cy_beta * rad)

    def compute(self, inputs, outputs):
        t = self.options["terms"]
        a, b = np.radians(inputs["flight:alpha"][0]), np.radians(inputs["flight:beta"][0])
        outputs["aero:Cm_body"] = t.cm_alpha * a
        outputs["aero:Cm_aircraft"] = inputs["aero:Cm"] + t.cm_alpha * a
        outputs["aero:Cn_body"] = t.cn_beta * b
        outputs["aero:CY_body"] = t.cy_beta * b
