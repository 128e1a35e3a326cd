"""OpenMDAO components of the vortex lattice: the aerodynamic loads, and the stability stage's source.

VLMComp inputs (promoted names, components.vocabulary):
  <s>:mesh (m, (nc+1) x (ns+1) x 3)   lattice mesh of each lifting surface, from the geometry group
  <s>:incidence (deg, ns)               strip incidence of each surface
  flight:alpha, flight:beta (deg), flight:mach, flight:p_hat, flight:q_hat, flight:r_hat
  control:<name> (deg)                  each control's deflection (see solver for the sign convention)
Outputs: aero:CL, aero:CDi, aero:CY, aero:Cl, aero:Cm, aero:Cn (stability axes), aero:CX, aero:CZ,
aero:Cl_b, aero:Cm_b, aero:Cn_b (body axes), aero:CL_<surface> (each surface's share of CL). The
lattice is inviscid: its drag part is CDi, and the drag-total stage makes aero:CD from it.
Partials: exact for the mesh, incidences and flight condition (adjoint, see adjoint.py); central
differences for Mach. Body plates (when used) are fixed meshes built from the configuration.

The factorised lattice of the current mesh inputs is held by a `LatticeCache` that the point's aero
and stability components share, so the stability stage does not factorise the same matrix again.
"""
from __future__ import annotations

import dataclasses

import numpy as np
import openmdao.api as om

from components.vocabulary import add_input, add_output

from .adjoint import chain_to_mesh, condition_sensitivities, geometry_sensitivities
from .lattice import build_lattice
from .model import VLMModel
from .solver import OUTPUTS, Condition, Reference, VLMSystem

FLIGHT = ("alpha", "beta", "p_hat", "q_hat", "r_hat")
SLOPE_STEP = 0.01  # deg: central differences of exact sensitivities for the derivatives' partials


class LatticeCache:
    """The factorised lattice of the latest mesh, incidence and Mach inputs of one analysis point.

    compressibility: 'none' or 'pg' (the adjoint partials cover Prandtl-Glauert-Goethert; 'kt' is
    refused here, not silently replaced)."""

    def __init__(self, meshes: list, fixed_meshes: list, reference: Reference, compressibility: str = "pg",
                 trailing_legs: bool = True):
        if compressibility not in ("none", "pg"):
            raise ValueError(f"compressibility '{compressibility}' has no partials in the OpenMDAO model "
                             "(none or pg; kt runs from mdao analyze, sweep and stability)")
        self.meshes, self.fixed_meshes = meshes, fixed_meshes
        self.reference, self.compressibility, self.trailing_legs = reference, compressibility, trailing_legs
        baseline = build_lattice(meshes + fixed_meshes)
        self.controls = tuple(baseline.control_names)
        self.surfaces = tuple(baseline.surfaces)
        self.strip_surface = baseline.strip_surface
        self.names = [m.name for m in meshes]
        self._key = None

    def declare_inputs(self, comp: om.ExplicitComponent):
        for m in self.meshes:
            add_input(comp, f"{m.name}:mesh", val=m.points)
            add_input(comp, f"{m.name}:incidence", val=m.incidence)
        for name in FLIGHT:
            add_input(comp, f"flight:{name}", val=0.0)
        add_input(comp, "flight:mach", val=0.0)
        for ctl in self.controls:
            add_input(comp, f"control:{ctl}", val=0.0)

    @property
    def wrt(self) -> list[str]:
        """Inputs with exact partials (all but Mach)."""
        return ([f"{n}:mesh" for n in self.names] + [f"{n}:incidence" for n in self.names]
                + [f"flight:{k}" for k in FLIGHT] + [f"control:{c}" for c in self.controls])

    def system(self, inputs) -> VLMSystem:
        key = tuple(np.asarray(inputs[f"{n}:{v}"]).tobytes() for n in self.names for v in ("mesh", "incidence"))
        key += (float(inputs["flight:mach"][0]),)
        if key != self._key:
            meshes = [dataclasses.replace(m, points=inputs[f"{m.name}:mesh"].copy(),
                                          incidence=inputs[f"{m.name}:incidence"].copy()) for m in self.meshes]
            lattice = build_lattice(meshes + self.fixed_meshes)  # its cores follow the mesh (adjoint.py)
            self._system = VLMSystem(lattice, self.reference, float(inputs["flight:mach"][0]), self.compressibility,
                                     trailing_legs=self.trailing_legs)
            self._key = key
        return self._system

    def condition(self, inputs) -> Condition:
        return Condition(**{k: float(inputs[f"flight:{k}"][0]) for k in FLIGHT},
                         deflections={c: float(inputs[f"control:{c}"][0]) for c in self.controls})

    def nodes_and_incidence(self, inputs):
        meshes = self.meshes + self.fixed_meshes
        nodes = np.concatenate([inputs[f"{m.name}:mesh"].reshape(-1, 3) if m.name in self.names
                                else m.points.reshape(-1, 3) for m in meshes])
        incidence = np.concatenate([inputs[f"{m.name}:incidence"] if m.name in self.names else m.incidence
                                    for m in meshes])
        return nodes, incidence

    def sensitivities(self, inputs, cond: Condition) -> dict:
        """d(OUTPUTS and CL shares)/d(every exact input) at a condition: input name -> (input size, outputs)."""
        system = self.system(inputs)
        nodes, incidence = self.nodes_and_incidence(inputs)
        d_nodes, d_inc = chain_to_mesh(system.lattice, geometry_sensitivities(system, cond), nodes, incidence)
        d_cond = condition_sensitivities(system, cond)
        blocks, node_offset, strip_offset = {}, 0, 0
        for m in self.meshes:
            n_nodes, n_strips = m.points.shape[0] * m.points.shape[1], len(m.incidence)
            block = d_nodes[node_offset:node_offset + n_nodes]  # (nodes, 3, outputs)
            blocks[f"{m.name}:mesh"] = block.reshape(-1, block.shape[2])
            blocks[f"{m.name}:incidence"] = d_inc[strip_offset:strip_offset + n_strips]
            node_offset += n_nodes
            strip_offset += n_strips
        for name in FLIGHT:
            blocks[f"flight:{name}"] = d_cond[name][None, :]
        for c in self.controls:
            blocks[f"control:{c}"] = d_cond[f"control:{c}"][None, :]
        return blocks

    # the stability stage's source (components.stability.component.StabilityComp)
    def model(self, inputs, discrete_inputs=None) -> VLMModel:
        return VLMModel(self.system(inputs))

    def declare_slope_partials(self, comp, outputs):
        for out in outputs:
            comp.declare_partials(out, self.wrt)
            comp.declare_partials(out, "flight:mach", method="fd", form="central", step=1e-5)
        declare_check_steps(comp, self)

    def slope_partials(self, inputs, slopes: dict) -> dict:
        """d(slope)/d(input) for slopes {name: (variable, output)} (variable alpha or beta, per rad):
        central differences (SLOPE_STEP) of the exact sensitivities -> {name: {input: (input size,)}}."""
        cond = self.condition(inputs)
        per_rad = 180.0 / (np.pi * 2 * SLOPE_STEP)
        out = {}
        for variable in sorted({v for v, _ in slopes.values()}):
            lo, hi = (dataclasses.replace(cond, **{variable: getattr(cond, variable) + d})
                      for d in (-SLOPE_STEP, SLOPE_STEP))
            s_lo, s_hi = self.sensitivities(inputs, lo), self.sensitivities(inputs, hi)
            for name, (var, output) in slopes.items():
                if var == variable:
                    k = OUTPUTS.index(output)
                    out[name] = {wrt: (s_hi[wrt][:, k] - s_lo[wrt][:, k]) * per_rad for wrt in s_hi}
        return out


def declare_check_steps(comp: om.ExplicitComponent, cache: LatticeCache):
    """The finite-difference checks that suit the lattice's outputs (a user's plain check_partials()):
    central differences, steps well above the outputs' round-off (about 1e-13 of their size) and
    below their curvature, and directional checks on the meshes and incidences, whose thousands of
    columns would otherwise each cost two solves (the TBW-I: 621 s; directional: one direction per
    input). The default forward step of 1e-6 on an incidence in degrees gave an apparent 6 % error."""
    names = cache.names
    comp.set_check_partial_options(wrt=[f"{n}:mesh" for n in names], method="fd", form="central", step=1e-5,
                                   directional=True)
    comp.set_check_partial_options(wrt=[f"{n}:incidence" for n in names], method="fd", form="central", step=1e-4,
                                   directional=True)
    others = [f"flight:{k}" for k in FLIGHT] + [f"control:{c}" for c in cache.controls]
    comp.set_check_partial_options(wrt=others, method="fd", form="central", step=1e-5)
    # Mach's partial is itself a central difference (step 1e-5); the check takes a central one of twice the
    # step, not OpenMDAO's default forward step, whose curvature error sat at the 1e-6 tolerance
    comp.set_check_partial_options(wrt="flight:mach", method="fd", form="central", step=2e-5)


class VLMComp(om.ExplicitComponent):
    def initialize(self):
        self.options.declare("lattice", types=LatticeCache, desc="the point's factorised-lattice cache")

    def setup(self):
        cache = self.options["lattice"]
        cache.declare_inputs(self)
        self._outputs_all = OUTPUTS + tuple(f"CL_{s}" for s in cache.surfaces)
        for out in self._outputs_all:
            add_output(self, f"aero:{out}", val=0.0)
            self.declare_partials(f"aero:{out}", cache.wrt)
            self.declare_partials(f"aero:{out}", "flight:mach", method="fd", form="central", step=1e-5)
        declare_check_steps(self, cache)

    def compute(self, inputs, outputs):
        cache = self.options["lattice"]
        y = cache.system(inputs).output_vector(cache.condition(inputs))
        if not np.all(np.isfinite(y)):
            raise om.AnalysisError(f"{self.pathname}: the vortex lattice returned non-finite coefficients")
        for k, out in enumerate(self._outputs_all):
            outputs[f"aero:{out}"] = y[k]

    def compute_partials(self, inputs, J):
        cache = self.options["lattice"]
        for wrt, columns in cache.sensitivities(inputs, cache.condition(inputs)).items():  # (input size, outputs)
            for k, out in enumerate(self._outputs_all):
                J[f"aero:{out}", wrt] = columns[:, k].reshape(1, -1)


class SpanLoadsComp(om.ExplicitComponent):
    """Spanwise loads of every lifting surface, sized for coupling to a structural model (as
    OpenAeroStruct's section forces): per lattice strip, the force (N) and the moment about the strip's
    quarter-chord point (N m) of its panels and trailing legs, geometry axes (x aft, y right, z up),
    and that point (m). Summed over all strips and plates, they are the lattice's total force.

    Partials: exact (complex step through the post-solve) for the flight condition and controls,
    analytic for the dynamic pressure; central differences for the meshes and incidences (each
    column rebuilds and factorises the lattice: about 0.1 s on the TBW-I, so a study that couples the
    loads to mesh design variables pays a lattice per mesh coordinate), and for Mach.
    It shares the point's LatticeCache with VLMComp, so it adds no factorisation of its own."""

    def initialize(self):
        self.options.declare("lattice", types=LatticeCache, desc="the point's factorised-lattice cache")

    def setup(self):
        cache = self.options["lattice"]
        cache.declare_inputs(self)
        add_input(self, "flight:dynamic_pressure", val=1.0)
        self._strips = {m.name: np.flatnonzero(cache.strip_surface == cache.surfaces.index(m.name))
                        for m in cache.meshes}
        shape_inputs = [f"{n}:{v}" for n in cache.names for v in ("mesh", "incidence")]
        condition = [f"flight:{k}" for k in FLIGHT] + [f"control:{c}" for c in cache.controls]
        for name, strips in self._strips.items():
            for kind in ("force", "moment", "point"):
                add_output(self, f"{name}:strip_{kind}", val=np.zeros((len(strips), 3)))
            for kind in ("force", "moment"):
                out = f"{name}:strip_{kind}"
                self.declare_partials(out, condition + ["flight:dynamic_pressure"])
                self.declare_partials(out, shape_inputs + ["flight:mach"], method="fd", form="central", step=1e-6)
            self.declare_partials(f"{name}:strip_point", [f"{name}:mesh"], method="fd", form="central", step=1e-6)
        self.set_check_partial_options(wrt=condition, method="fd", form="central", step=1e-5)

    def _loads(self, inputs, cond=None):
        cache = self.options["lattice"]
        system = cache.system(inputs)
        force, moment = system.strip_loads(cond or cache.condition(inputs))
        return system, force, moment

    def compute(self, inputs, outputs):
        system, force, moment = self._loads(inputs)
        scale = 2.0 * inputs["flight:dynamic_pressure"][0]  # rho V^2: the solver's loads are per rho = V = 1
        if not (np.all(np.isfinite(force)) and np.all(np.isfinite(moment))):
            raise om.AnalysisError(f"{self.pathname}: the vortex lattice returned non-finite strip loads")
        for name, strips in self._strips.items():
            outputs[f"{name}:strip_force"] = scale * force[strips]
            outputs[f"{name}:strip_moment"] = scale * moment[strips]
            outputs[f"{name}:strip_point"] = system.lattice.strip_centre[strips]

    def compute_partials(self, inputs, J):
        cache = self.options["lattice"]
        cond = cache.condition(inputs)
        q = inputs["flight:dynamic_pressure"][0]
        system, force, moment = self._loads(inputs, cond)
        columns = condition_sensitivities(system, cond, lambda c: np.stack(system.strip_loads(c)))
        for name, strips in self._strips.items():
            for k, (kind, base) in enumerate((("force", force), ("moment", moment))):
                out = f"{name}:strip_{kind}"
                J[out, "flight:dynamic_pressure"] = 2.0 * base[strips].ravel()
                for key, column in columns.items():
                    wrt = key if key.startswith("control:") else f"flight:{key}"
                    J[out, wrt] = 2.0 * q * column[k][strips].ravel()
