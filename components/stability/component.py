"""OpenMDAO component of the stability stage: the static derivatives of any aerodynamic model.

Outputs (components.vocabulary): stab:CLa, stab:Cma, stab:CYb, stab:Clb, stab:Cnb (per rad,
stability axes, AVL's signs), stab:Xnp (m, geometry axes) and stab:static_margin ((x_np - x_cg)/c).

The component takes a *source* (option `source`) that declares the inputs, builds the model at them,
and provides the partials: `components.vlm.component.LatticeCache` (exact sensitivities of the slopes
by central differences of the adjoint ones) or `components.lifting_line.component.LineSource` (finite
differences over its few inputs). Values come from `components.stability.derivatives` through the
model interface, so the group and `mdao stability` give the same numbers.
"""
from __future__ import annotations

import openmdao.api as om

from components.aero.interface import neutral_point
from components.vocabulary import add_output

from .derivatives import static_derivatives

# stab output -> (condition variable, coefficient) whose derivative it is (per rad)
SLOPES = {"stab:CLa": ("alpha", "CL"), "stab:Cma": ("alpha", "Cm"), "stab:CYb": ("beta", "CY"),
          "stab:Clb": ("beta", "Cl"), "stab:Cnb": ("beta", "Cn")}
OUTPUTS = tuple(SLOPES) + ("stab:Xnp", "stab:static_margin")


class StabilityComp(om.ExplicitComponent):
    def initialize(self):
        self.options.declare("source", desc="declares inputs, builds the model, gives the partials")
        self.options.declare("x_cg", types=float, desc="centre of gravity x, m, geometry axes")
        self.options.declare("body_terms", default=None,
                             desc="components.semi_empirical.model.BodyTerms added to the lifting surfaces' derivatives")

    def _values(self, inputs, discrete_inputs) -> dict:
        """The static derivatives of the source's model, with the bodies' constant terms where given."""
        source = self.options["source"]
        values = static_derivatives(source.model(inputs, discrete_inputs), source.condition(inputs),
                                    self.options["x_cg"])
        terms = self.options["body_terms"]
        if terms is not None:
            values["Cma"] += terms.cm_alpha
            values["Cnb"] += terms.cn_beta
            values["CYb"] += terms.cy_beta
            values["Xnp"] = float(neutral_point(source.reference, values["CLa"], values["Cma"]))
            values["static_margin"] = (values["Xnp"] - self.options["x_cg"]) / source.reference.chord
        return values

    def setup(self):
        source = self.options["source"]
        source.declare_inputs(self)
        for out in OUTPUTS:
            add_output(self, out, val=0.0)
        source.declare_slope_partials(self, OUTPUTS)

    def compute(self, inputs, outputs, discrete_inputs=None, discrete_outputs=None):
        try:
            values = self._values(inputs, discrete_inputs)
        except ValueError as exc:
            raise om.AnalysisError(f"{self.pathname}: {exc}") from None
        for out in OUTPUTS:
            outputs[out] = values[out.split(":", 1)[1]]

    def compute_partials(self, inputs, J, discrete_inputs=None):
        source = self.options["source"]
        if not hasattr(source, "slope_partials"):
            return  # the source declared finite-difference partials
        values = self._values(inputs, discrete_inputs)
        d = source.slope_partials(inputs, {k: v for k, v in SLOPES.items()})
        cla, cma = values["CLa"], values["Cma"]
        c = source.reference.chord
        for out in SLOPES:
            for wrt, column in d[out].items():
                J[out, wrt] = column.reshape(1, -1)
        for wrt in d["stab:CLa"]:
            dcla, dcma = d["stab:CLa"][wrt], d["stab:Cma"][wrt]
            dxnp = -c * (dcma * cla - cma * dcla) / cla**2
            J["stab:Xnp", wrt] = dxnp.reshape(1, -1)
            J["stab:static_margin", wrt] = (dxnp / c).reshape(1, -1)
