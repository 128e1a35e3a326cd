"""OpenMDAO component of the nonlinear lifting line.

Inputs: flight:alpha, flight:beta (deg); flight:p_hat, q_hat, r_hat (body rates, p b/2V, q c/2V, r b/2V);
control:<control> (deg) of every control on a lifting-line surface; flight:speed (m/s) and flight:kinematic_viscosity (m**2/s),
which set the stations' Reynolds numbers; <s>:twist (deg, per section) of every lifting-line surface
(the same promoted name the geometry group takes, so one design variable drives both), and
<s>:twist_cp (deg) where the surface has a twist B-spline (components.geometry.bspline: the change
at each station, as the geometry adds it to each lattice strip); and, when the
airfoil stage is in the model, the discrete airfoil:section_polars it produces.
Outputs: aero:CL, aero:CDi (induced), aero:CDp (profile), aero:CY, aero:Cl, aero:Cm, aero:Cn; the
total aero:CD is the drag-total stage's sum of the parts.
Partials: complex step through the Newton solve for twist, alpha, beta, rates and controls (the kernel is complex-step
safe; one extra exact Newton step converges the perturbation); finite differences for the speed and
viscosity, which enter through the Reynolds-number blending of the tables. Every solve starts from
the linear lifting line, so a result never depends on the previous call. A solve that does not
converge raises AnalysisError, so a driver backs off instead of using a wrong point.
"""
from __future__ import annotations

import numpy as np
import openmdao.api as om

from components.aero.interface import Condition
from components.vocabulary import add_input, add_output

from .model import LiftingLineModel
from .solver import LiftingLine
from .stations import station_polars

LL_OUTPUTS = ("CL", "CDi", "CDp", "CY", "Cl", "Cm", "Cn")
RATES = ("flight:p_hat", "flight:q_hat", "flight:r_hat")


class LineSource:
    """The lifting line of one analysis point and the inputs it reads, shared by the point's aero and
    stability components (each sets the twist and flight state from its own inputs before solving)."""

    def __init__(self, line: LiftingLine, section_twist: dict, airfoil_stage: bool = False, twist_splines=None):
        from components.geometry.bspline import bspline_basis

        self.line, self.section_twist, self.airfoil_stage = line, section_twist, airfoil_stage
        st = line.st
        # surface -> B-spline basis at its stations (twist_splines: surface -> SplineSpec)
        self.twist_basis = {name: bspline_basis(st.eta[st.surface == st.names.index(name)], spec)
                            for name, spec in (twist_splines or {}).items() if name in st.names}
        self.reference = line.reference
        self.names = list(line.st.names)
        self._flight = None

    def declare_inputs(self, comp: om.ExplicitComponent):
        for name, twist in self.section_twist.items():
            add_input(comp, f"{name}:twist", val=np.asarray(twist, float))
        for name, basis in self.twist_basis.items():
            add_input(comp, f"{name}:twist_cp", val=np.zeros(basis.shape[1]))
        for name in ("flight:alpha", "flight:beta", *RATES):
            add_input(comp, name, val=0.0)
        for name in self.line.st.control_names:
            add_input(comp, f"control:{name}", val=0.0)
        add_input(comp, "flight:speed", val=100.0)
        add_input(comp, "flight:kinematic_viscosity", val=1.5e-5)
        if self.airfoil_stage:
            add_input(comp, "airfoil:section_polars", val=None)

    @property
    def cs_wrt(self) -> list[str]:
        return ([f"{n}:twist" for n in self.section_twist] + [f"{n}:twist_cp" for n in self.twist_basis]
                + ["flight:alpha", "flight:beta", *RATES]
                + [f"control:{c}" for c in self.line.st.control_names])

    def flow(self, inputs):
        """The onset flow of the inputs' condition (rates and controls included); complex-step safe."""
        rates = (inputs[k][0] for k in RATES)
        deflections = {c: inputs[f"control:{c}"][0] for c in self.line.st.control_names}
        return self.line.flow(inputs["flight:alpha"][0], inputs["flight:beta"][0], *rates, deflections)

    def _station_twist(self, inputs):
        st = self.line.st
        names = [f"{n}:twist" for n in self.names] + [f"{n}:twist_cp" for n in self.twist_basis]
        twist = np.zeros(st.n, dtype=np.result_type(*(inputs[n] for n in names)))
        for k, name in enumerate(self.names):
            sel = st.surface == k
            t = inputs[f"{name}:twist"]
            i, w = st.section_index[sel], st.section_weight[sel]
            twist[sel] = (1 - w) * t[i] + w * t[i + 1]
            if name in self.twist_basis:
                twist[sel] += self.twist_basis[name] @ inputs[f"{name}:twist_cp"]
        return twist

    def prepare(self, inputs, discrete_inputs) -> LiftingLine:
        """The line with this point's section polars, Reynolds numbers and twist."""
        line = self.line
        speed, nu = (float(np.real(inputs[k][0])) for k in ("flight:speed", "flight:kinematic_viscosity"))
        polars = discrete_inputs["airfoil:section_polars"] if self.airfoil_stage else None
        key = (speed, nu, id(polars))
        if key != self._flight:
            line.set_flight(speed, nu, None if polars is None else station_polars(line.st, polars))
            self._flight = key
        line.set_twist(self._station_twist(inputs))
        return line

    # the stability stage's source (components.stability.component.StabilityComp)
    def model(self, inputs, discrete_inputs=None) -> LiftingLineModel:
        return LiftingLineModel(self.prepare(inputs, discrete_inputs))

    def condition(self, inputs) -> Condition:
        return Condition(alpha=float(inputs["flight:alpha"][0]), beta=float(inputs["flight:beta"][0]),
                         **{k.split(":")[1]: float(inputs[k][0]) for k in RATES},
                         deflections={c: float(inputs[f"control:{c}"][0]) for c in self.line.st.control_names})

    def declare_slope_partials(self, comp, outputs):
        """Finite differences: the slopes are themselves complex-step derivatives of the Newton solve."""
        comp.declare_partials(list(outputs), self.cs_wrt + ["flight:speed", "flight:kinematic_viscosity"],
                              method="fd", form="central", step=1e-4)


class LiftingLineComp(om.ExplicitComponent):
    """The lifting line's coefficients; with span_loads, also each surface's station loads for a
    structural model (<s>:strip_force, N; <s>:strip_moment about <s>:strip_point, the station's
    quarter-chord point, N m; geometry axes), which need flight:dynamic_pressure."""

    def initialize(self):
        self.options.declare("source", types=LineSource)
        self.options.declare("span_loads", types=bool, default=False)

    def setup(self):
        source = self.options["source"]
        source.declare_inputs(self)
        for out in LL_OUTPUTS:
            add_output(self, f"aero:{out}", val=0.0)
        st = source.line.st
        self._stations = {name: np.flatnonzero(st.surface == k) for k, name in enumerate(st.names)}
        if self.options["span_loads"]:
            add_input(self, "flight:dynamic_pressure", val=1.0)
            for name, rows in self._stations.items():
                for kind in ("force", "moment", "point"):
                    add_output(self, f"{name}:strip_{kind}", val=np.zeros((len(rows), 3)))
        outputs = [f"aero:{out}" for out in LL_OUTPUTS]
        loads = ([f"{n}:strip_{k}" for n in self._stations for k in ("force", "moment")]
                 if self.options["span_loads"] else [])
        self.declare_partials(outputs + loads, source.cs_wrt, method="cs")
        self.declare_partials(outputs + loads, ["flight:speed", "flight:kinematic_viscosity"], method="fd",
                              form="central", step=1e-6, step_calc="rel")
        if loads:
            self.declare_partials(loads, "flight:dynamic_pressure", method="cs")
        # checks: central differences above the Newton solve's round-off (a user's plain check_partials())
        self.set_check_partial_options(wrt=source.cs_wrt, method="fd", form="central", step=1e-5)

    def compute(self, inputs, outputs, discrete_inputs=None, discrete_outputs=None):
        line = self.options["source"].prepare(inputs, discrete_inputs)
        alpha, beta = inputs["flight:alpha"][0], inputs["flight:beta"][0]
        v = self.options["source"].flow(inputs)
        G0 = line.initial_guess(v, line.u_a, line.u_n)
        G, ok, its, res = line._newton(G0, v, line.u_a, line.u_n)
        if not ok:
            raise om.AnalysisError(f"{self.pathname}: lifting line did not converge at alpha {np.real(alpha):g} deg "
                                   f"(residual {res:.2e} after {its} Newton iterations)")
        y = line.coefficient_dict(alpha, beta, G, v)
        for out in LL_OUTPUTS:
            outputs[f"aero:{out}"] = y[out]
        if self.options["span_loads"]:
            force, moment = line.station_loads(v, G)
            scale = 2.0 * inputs["flight:dynamic_pressure"][0]  # rho V^2: the solver's loads are per rho = V = 1
            for name, rows in self._stations.items():
                outputs[f"{name}:strip_force"] = scale * force[rows]
                outputs[f"{name}:strip_moment"] = scale * moment[rows]
                outputs[f"{name}:strip_point"] = np.real(line.st.cp[rows])
