"""OpenMDAO component of the nonlinear lifting line.

Inputs: flight:alpha, flight:beta (deg); <s>:twist (deg, per section) of every lifting-line surface
(the same promoted name the geometry group takes, so one design variable drives both).
Outputs: aero:CL, aero:CD (induced + profile), aero:CDi, aero:CDp, aero:CY, aero:Cl, aero:Cm, aero:Cn.
Partials: complex step through the Newton solve (the kernel is complex-step safe; one extra exact
Newton step converges the perturbation). A solve that does not converge raises AnalysisError, so a
driver backs off instead of using a wrong point.
"""
from __future__ import annotations

import numpy as np
import openmdao.api as om

from .solver import LiftingLine

LL_OUTPUTS = ("CL", "CD", "CDi", "CDp", "CY", "Cl", "Cm", "Cn")


class LiftingLineComp(om.ExplicitComponent):
    def initialize(self):
        self.options.declare("line", types=LiftingLine)
        self.options.declare("section_twist", types=dict, desc="surface name -> baseline section twists (deg)")

    def setup(self):
        line = self.options["line"]
        for name, twist in self.options["section_twist"].items():
            self.add_input(f"{name}:twist", val=np.asarray(twist, float), units="deg")
        self.add_input("flight:alpha", val=0.0, units="deg")
        self.add_input("flight:beta", val=0.0, units="deg")
        for out in LL_OUTPUTS:
            self.add_output(f"aero:{out}", val=0.0)
        self.declare_partials("*", "*", method="cs")
        self._names = list(line.st.names)
        self._guess = None

    def _station_twist(self, inputs):
        st = self.options["line"].st
        twist = np.zeros(st.n, dtype=np.result_type(*(inputs[f"{n}:twist"] for n in self._names)))
        for k, name in enumerate(self._names):
            sel = st.surface == k
            t = inputs[f"{name}:twist"]
            i, w = st.section_index[sel], st.section_weight[sel]
            twist[sel] = (1 - w) * t[i] + w * t[i + 1]
        return twist

    def compute(self, inputs, outputs):
        line = self.options["line"]
        line.set_twist(self._station_twist(inputs))
        alpha, beta = inputs["flight:alpha"][0], inputs["flight:beta"][0]
        from components.vlm.solver import freestream

        v = freestream(alpha, beta)
        guess = self._guess if self._guess is not None and not np.iscomplexobj(alpha) else None
        G0 = line.initial_guess(v, line.u_a, line.u_n) if guess is None else guess.astype(np.result_type(alpha, float))
        G, ok, its, res = line._newton(G0, v, line.u_a, line.u_n)
        if not ok:
            raise om.AnalysisError(f"{self.pathname}: lifting line did not converge at alpha {np.real(alpha):g} deg "
                                   f"(residual {res:.2e} after {its} Newton iterations)")
        if not np.iscomplexobj(G):
            self._guess = G
        y = line.output_vector(alpha, beta, G)
        for k, out in enumerate(LL_OUTPUTS):
            outputs[f"aero:{out}"] = y[k]
