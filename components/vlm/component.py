"""OpenMDAO component of the vortex lattice.

Inputs (promoted names):
  <s>:mesh (m, (nc+1) x (ns+1) x 3)   lattice mesh of each lifting surface, from the geometry group
  <s>:incidence (deg, ns)               strip incidence of each surface
  flight:alpha, flight:beta (deg), flight:mach, flight:p_hat, flight:q_hat, flight:r_hat
  control:<name> (deg)                  each control's deflection (see solver for the sign convention)
Outputs:
  aero:CL, aero:CD, aero:CDi, aero:CY, aero:Cl, aero:Cm, aero:Cn (stability axes; CD is the VLM's
  inviscid drag, i.e. CDi, until a drag build-up adds profile drag), aero:CX, aero:CZ, aero:Cl_b,
  aero:Cm_b, aero:Cn_b (body axes)
Partials: exact for the mesh, incidences and flight condition (adjoint, see adjoint.py); central
differences for Mach. Body plates (when used) are fixed meshes built from the configuration.
"""
from __future__ import annotations

import dataclasses

import numpy as np
import openmdao.api as om

from .adjoint import chain_to_mesh, condition_sensitivities, geometry_sensitivities
from .lattice import build_lattice
from .solver import OUTPUTS, Condition, Reference, VLMSystem

FLIGHT = ("alpha", "beta", "p_hat", "q_hat", "r_hat")


class VLMComp(om.ExplicitComponent):
    def initialize(self):
        self.options.declare("meshes", types=list, desc="baseline SurfaceMesh of each geometry-driven surface")
        self.options.declare("fixed_meshes", types=list, default=[], desc="meshes that are not inputs (body plates)")
        self.options.declare("reference", types=Reference)
        self.options.declare("compressibility", default="pg", values=("none", "pg"))

    def setup(self):
        meshes = self.options["meshes"]
        self._names = [m.name for m in meshes]
        for m in meshes:
            self.add_input(f"{m.name}:mesh", val=m.points, units="m")
            self.add_input(f"{m.name}:incidence", val=m.incidence, units="deg")
        self.add_input("flight:alpha", val=0.0, units="deg")
        self.add_input("flight:beta", val=0.0, units="deg")
        self.add_input("flight:mach", val=0.0)
        for name in ("p_hat", "q_hat", "r_hat"):
            self.add_input(f"flight:{name}", val=0.0, desc="non-dimensional body rate (pb/2V, qc/2V, rb/2V)")
        baseline = build_lattice(meshes + self.options["fixed_meshes"])
        self._core = baseline.core  # vortex cores frozen at the baseline geometry
        self._controls = baseline.control_names
        for ctl in self._controls:
            self.add_input(f"control:{ctl}", val=0.0, units="deg")
        for out in OUTPUTS:
            self.add_output(f"aero:{out}", val=0.0)
        self.add_output("aero:CD", val=0.0, desc="inviscid drag coefficient (= CDi for the VLM)")
        wrt = [f"{n}:mesh" for n in self._names] + [f"{n}:incidence" for n in self._names]
        wrt += [f"flight:{k}" for k in FLIGHT] + [f"control:{c}" for c in self._controls]
        for out in OUTPUTS + ("CD",):
            self.declare_partials(f"aero:{out}", wrt)
            self.declare_partials(f"aero:{out}", "flight:mach", method="fd", form="central", step=1e-5)
        self._cache_key = None

    def _system(self, inputs):
        key = tuple(np.asarray(inputs[f"{n}:{v}"]).tobytes() for n in self._names for v in ("mesh", "incidence"))
        key += (float(inputs["flight:mach"][0]),)
        if key != self._cache_key:
            meshes = [dataclasses.replace(m, points=inputs[f"{m.name}:mesh"].copy(), incidence=inputs[f"{m.name}:incidence"].copy())
                      for m in self.options["meshes"]]
            lattice = dataclasses.replace(build_lattice(meshes + self.options["fixed_meshes"]), core=self._core)
            self._system_cached = VLMSystem(lattice, self.options["reference"], float(inputs["flight:mach"][0]),
                                            self.options["compressibility"])
            self._cache_key = key
        return self._system_cached

    def _condition(self, inputs) -> Condition:
        return Condition(**{k: float(inputs[f"flight:{k}"][0]) for k in FLIGHT},
                         deflections={c: float(inputs[f"control:{c}"][0]) for c in self._controls})

    def compute(self, inputs, outputs):
        system = self._system(inputs)
        y = system.output_vector(self._condition(inputs))
        if not np.all(np.isfinite(y)):
            raise om.AnalysisError(f"{self.pathname}: the vortex lattice returned non-finite coefficients")
        for k, out in enumerate(OUTPUTS):
            outputs[f"aero:{out}"] = y[k]
        outputs["aero:CD"] = y[OUTPUTS.index("CDi")]

    def compute_partials(self, inputs, J):
        system = self._system(inputs)
        cond = self._condition(inputs)
        g = geometry_sensitivities(system, cond)
        meshes = self.options["meshes"] + self.options["fixed_meshes"]
        nodes = np.concatenate([inputs[f"{m.name}:mesh"].reshape(-1, 3) if m.name in self._names
                                else m.points.reshape(-1, 3) for m in meshes])
        incidence = np.concatenate([inputs[f"{m.name}:incidence"] if m.name in self._names else m.incidence
                                    for m in meshes])
        d_nodes, d_inc = chain_to_mesh(system.lattice, g, nodes, incidence)
        d_cond = condition_sensitivities(system, cond)
        node_offset = strip_offset = 0
        for m in self.options["meshes"]:
            n_nodes, n_strips = m.points.shape[0] * m.points.shape[1], len(m.incidence)
            block = d_nodes[node_offset:node_offset + n_nodes]  # (nodes, 3, m)
            strips = d_inc[strip_offset:strip_offset + n_strips]
            for k, out in enumerate(OUTPUTS):
                J[f"aero:{out}", f"{m.name}:mesh"] = block[:, :, k].reshape(1, -1)
                J[f"aero:{out}", f"{m.name}:incidence"] = strips[:, k].reshape(1, -1)
            node_offset += n_nodes
            strip_offset += n_strips
        for k, out in enumerate(OUTPUTS):
            for name in FLIGHT:
                J[f"aero:{out}", f"flight:{name}"] = d_cond[name][k]
            for c in self._controls:
                J[f"aero:{out}", f"control:{c}"] = d_cond[f"control:{c}"][k]
        i = OUTPUTS.index("CDi")
        for m in self.options["meshes"]:
            J["aero:CD", f"{m.name}:mesh"] = J["aero:CDi", f"{m.name}:mesh"]
            J["aero:CD", f"{m.name}:incidence"] = J["aero:CDi", f"{m.name}:incidence"]
        for name in FLIGHT:
            J["aero:CD", f"flight:{name}"] = d_cond[name][i]
        for c in self._controls:
            J["aero:CD", f"control:{c}"] = d_cond[f"control:{c}"][i]
