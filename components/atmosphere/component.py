"""OpenMDAO component of the flight condition: ISA from altitude, or speed and density as given.

Inputs (mode 'altitude'):       flight:mach, flight:altitude (m)
Inputs (mode 'speed_density'):  flight:mach, flight:speed (m/s), flight:density (kg/m**3)
Outputs: flight:speed (m/s, altitude mode), flight:density (kg/m**3, altitude mode),
         flight:dynamic_pressure (Pa), flight:kinematic_viscosity (m**2/s)
Analytic partials: hydrostatic dp/dh = -g rho, the layer lapse rate, Sutherland's law.
"""
from __future__ import annotations

import numpy as np
import openmdao.api as om

from components.vocabulary import add_input, add_output

from .isa import G0, R_AIR, SUTHERLAND_S, _H, _LAPSE, density_altitude, isa


def _isa_with_slopes(h: float):
    atm = isa(h)
    i = int(np.clip(np.searchsorted(_H, h, side="right") - 1, 0, 3))
    lapse = _LAPSE[i]
    T, rho, a, mu = atm.temperature, atm.density, atm.speed_of_sound, atm.viscosity
    drho_dh = rho * (-G0 / (R_AIR * T) - lapse / T)
    da_dh = a * lapse / (2 * T)
    dmu_dh = mu * (1.5 / T - 1.0 / (T + SUTHERLAND_S)) * lapse
    return atm, drho_dh, da_dh, dmu_dh


class FlightConditionComp(om.ExplicitComponent):
    def initialize(self):
        self.options.declare("mode", values=("altitude", "speed_density"))

    def setup(self):
        add_input(self, "flight:mach", val=0.5)
        if self.options["mode"] == "altitude":
            add_input(self, "flight:altitude", val=0.0)
            add_output(self, "flight:speed", val=100.0)
            add_output(self, "flight:density", val=1.0)
            self.declare_partials("flight:speed", ["flight:mach", "flight:altitude"])
            self.declare_partials("flight:density", "flight:altitude")
            self.declare_partials("flight:dynamic_pressure", ["flight:mach", "flight:altitude"])
            self.declare_partials("flight:kinematic_viscosity", "flight:altitude")
        else:
            add_input(self, "flight:speed", val=100.0)
            add_input(self, "flight:density", val=1.0)
            self.declare_partials("flight:dynamic_pressure", ["flight:speed", "flight:density"])
            self.declare_partials("flight:kinematic_viscosity", "flight:density")
        add_output(self, "flight:dynamic_pressure", val=1e4)
        add_output(self, "flight:kinematic_viscosity", val=1.5e-5)

    def compute(self, inputs, outputs):
        mach = inputs["flight:mach"][0]
        if self.options["mode"] == "altitude":
            atm = isa(inputs["flight:altitude"][0])
            speed, rho = mach * atm.speed_of_sound, atm.density
            outputs["flight:speed"] = speed
            outputs["flight:density"] = rho
            outputs["flight:kinematic_viscosity"] = atm.viscosity / rho
        else:
            speed, rho = inputs["flight:speed"][0], inputs["flight:density"][0]
            atm = isa(density_altitude(rho))
            outputs["flight:kinematic_viscosity"] = atm.viscosity / rho
        outputs["flight:dynamic_pressure"] = 0.5 * rho * speed**2

    def compute_partials(self, inputs, J):
        mach = inputs["flight:mach"][0]
        if self.options["mode"] == "altitude":
            atm, drho_dh, da_dh, dmu_dh = _isa_with_slopes(inputs["flight:altitude"][0])
            rho, a, mu = atm.density, atm.speed_of_sound, atm.viscosity
            speed = mach * a
            J["flight:speed", "flight:mach"] = a
            J["flight:speed", "flight:altitude"] = mach * da_dh
            J["flight:density", "flight:altitude"] = drho_dh
            J["flight:dynamic_pressure", "flight:mach"] = rho * speed * a
            J["flight:dynamic_pressure", "flight:altitude"] = 0.5 * drho_dh * speed**2 + rho * speed * mach * da_dh
            J["flight:kinematic_viscosity", "flight:altitude"] = dmu_dh / rho - mu * drho_dh / rho**2
        else:
            speed, rho = inputs["flight:speed"][0], inputs["flight:density"][0]
            atm, drho_dh, _, dmu_dh = _isa_with_slopes(density_altitude(rho))
            J["flight:dynamic_pressure", "flight:speed"] = rho * speed
            J["flight:dynamic_pressure", "flight:density"] = 0.5 * speed**2
            # nu = mu(h(rho)) / rho with h the density altitude
            J["flight:kinematic_viscosity", "flight:density"] = (dmu_dh / drho_dh) / rho - atm.viscosity / rho**2
