"""OpenMDAO component of the vortex lattice.

Inputs (promoted names):
  <s>:mesh (m, (nc+1) x (ns+1) x 3)   lattice mesh of each lifting surface, from the geometry group
  <s>:incidence (deg, ns)               strip incidence of each surface
  flight:alpha, flight:beta (deg), flight:mach, flight:p_hat, flight:q_hat, flight:r_hat
  control:<name> (deg)                  each control's deflection (see solver for the sign convention)
Outputs:
  aero:CL, aero:CD, aero:CDi, aero:CY, aero:Cl, aero:Cm, aero:Cn (stability axes; CD is the VLM's
  inviscid drag, i.e. CDi, until a drag build-up adds profile drag), aero:CX, aero:CZ, aero:Cl_b,
  aero:Cm_b, aero:Cn_b (body axes), aero:CL_<surface> (each surface's share of CL), aero:L_over_D;
  with option x_cg: stab:CLa, stab:Cma (per rad), stab:Xnp (m), stab:static_margin.
Partials: exact for the mesh, incidences and flight condition (adjoint, see adjoint.py); central
differences for Mach; the stability outputs' partials are central differences in alpha of the exact
sensitivities. Body plates (when used) are fixed meshes built from the configuration.
"""
from __future__ import annotations

import dataclasses

import numpy as np
import openmdao.api as om

from .adjoint import chain_to_mesh, condition_sensitivities, geometry_sensitivities
from .lattice import build_lattice
from .solver import OUTPUTS, Condition, Reference, VLMSystem

FLIGHT = ("alpha", "beta", "p_hat", "q_hat", "r_hat")
STAB = ("CLa", "Cma", "Xnp", "static_margin")
STAB_STEP = 0.01  # deg: central differences of exact sensitivities in alpha (the model is smooth in alpha)


class VLMComp(om.ExplicitComponent):
    def initialize(self):
        self.options.declare("meshes", types=list, desc="baseline SurfaceMesh of each geometry-driven surface")
        self.options.declare("fixed_meshes", types=list, default=[], desc="meshes that are not inputs (body plates)")
        self.options.declare("reference", types=Reference)
        self.options.declare("compressibility", default="pg", values=("none", "pg"))
        self.options.declare("x_cg", default=None, types=(float, type(None)),
                             desc="cg x (m): adds stab:CLa, stab:Cma, stab:Xnp, stab:static_margin")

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
        self._outputs_all = OUTPUTS + tuple(f"CL_{s}" for s in baseline.surfaces)
        for out in self._outputs_all:
            self.add_output(f"aero:{out}", val=0.0, desc="" if out in OUTPUTS else "this surface's share of CL")
        self.add_output("aero:CD", val=0.0, desc="inviscid drag coefficient (= CDi for the VLM)")
        self.add_output("aero:L_over_D", val=0.0, desc="CL / CD (inviscid: CL / CDi)")
        wrt = [f"{n}:mesh" for n in self._names] + [f"{n}:incidence" for n in self._names]
        wrt += [f"flight:{k}" for k in FLIGHT] + [f"control:{c}" for c in self._controls]
        for out in self._outputs_all + ("CD", "L_over_D"):
            self.declare_partials(f"aero:{out}", wrt)
            self.declare_partials(f"aero:{out}", "flight:mach", method="fd", form="central", step=1e-5)
        if self.options["x_cg"] is not None:
            self.add_output("stab:CLa", val=5.0, desc="dCL/dalpha, per rad")
            self.add_output("stab:Cma", val=-1.0, desc="dCm/dalpha, per rad")
            self.add_output("stab:Xnp", val=0.0, units="m", desc="neutral point x, geometry axes")
            self.add_output("stab:static_margin", val=0.1, desc="(x_np - x_cg) / c_ref")
            for out in STAB:
                self.declare_partials(f"stab:{out}", wrt)
                self.declare_partials(f"stab:{out}", "flight:mach", method="fd", form="central", step=1e-5)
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
        for k, out in enumerate(self._outputs_all):
            outputs[f"aero:{out}"] = y[k]
        outputs["aero:CD"] = y[OUTPUTS.index("CDi")]
        cd = y[OUTPUTS.index("CDi")]
        # L/D is undefined with no drag (zero lift, symmetric flight): reported as 0 there.
        outputs["aero:L_over_D"] = y[0] / cd if abs(cd) > 1e-14 else 0.0
        if self.options["x_cg"] is not None:
            cla, cma = self._slopes(system, self._condition(inputs))
            values = self._stability(cla, cma)
            for out in STAB:
                outputs[f"stab:{out}"] = values[out]

    def _slopes(self, system, cond):
        """(CL_alpha, Cm_alpha) per rad, exact (complex step through the unit solutions)."""
        column = condition_sensitivities(system, cond)["alpha"] * (180.0 / np.pi)
        return column[0], column[OUTPUTS.index("Cm")]

    def _stability(self, cla, cma):
        ref = self.options["reference"]
        x_np = ref.point[0] - cma / cla * ref.chord
        return {"CLa": cla, "Cma": cma, "Xnp": x_np, "static_margin": (x_np - self.options["x_cg"]) / ref.chord}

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
        y = system.output_vector(cond)
        i_cl, i_cd = 0, OUTPUTS.index("CDi")
        cl, cd = y[i_cl], y[i_cd]

        def ratio(d_cl, d_cd):  # d(CL/CD) from d(CL) and d(CD); 0 where L/D is reported as 0
            return (d_cl * cd - cl * d_cd) / cd**2 if abs(cd) > 1e-14 else 0.0 * d_cl

        wrt_blocks = {}
        for m in self.options["meshes"]:
            n_nodes, n_strips = m.points.shape[0] * m.points.shape[1], len(m.incidence)
            block = d_nodes[node_offset:node_offset + n_nodes]  # (nodes, 3, outputs)
            strips = d_inc[strip_offset:strip_offset + n_strips]
            wrt_blocks[f"{m.name}:mesh"] = block.reshape(-1, block.shape[2])
            wrt_blocks[f"{m.name}:incidence"] = strips
            node_offset += n_nodes
            strip_offset += n_strips
        for name in FLIGHT:
            wrt_blocks[f"flight:{name}"] = d_cond[name][None, :]
        for c in self._controls:
            wrt_blocks[f"control:{c}"] = d_cond[f"control:{c}"][None, :]
        for wrt, columns in wrt_blocks.items():  # columns: (input size, outputs)
            for k, out in enumerate(self._outputs_all):
                J[f"aero:{out}", wrt] = columns[:, k].reshape(1, -1)
            J["aero:CD", wrt] = columns[:, i_cd].reshape(1, -1)
            J["aero:L_over_D", wrt] = ratio(columns[:, i_cl], columns[:, i_cd]).reshape(1, -1)
        if self.options["x_cg"] is not None:
            self._stability_partials(inputs, system, cond, nodes, incidence, J)

    def _stability_partials(self, inputs, system, cond, nodes, incidence, J):
        """Partials of the stability outputs: their alpha-slopes' sensitivities by central differences in
        alpha (step STAB_STEP deg) of the exact adjoint / complex-step sensitivities."""
        h = STAB_STEP
        i_cm = OUTPUTS.index("Cm")
        per_rad = 180.0 / (np.pi * 2 * h)
        lo, hi = (Condition(**{**cond.__dict__, "alpha": cond.alpha + d}) for d in (-h, h))
        mesh_lo = chain_to_mesh(system.lattice, geometry_sensitivities(system, lo), nodes, incidence)
        mesh_hi = chain_to_mesh(system.lattice, geometry_sensitivities(system, hi), nodes, incidence)
        d_slope = {}  # wrt -> (d CL_alpha, d Cm_alpha), each (input size,)
        node_offset = strip_offset = 0
        for m in self.options["meshes"]:
            n_nodes, n_strips = m.points.shape[0] * m.points.shape[1], len(m.incidence)
            dn = (mesh_hi[0][node_offset:node_offset + n_nodes] - mesh_lo[0][node_offset:node_offset + n_nodes]) * per_rad
            di = (mesh_hi[1][strip_offset:strip_offset + n_strips] - mesh_lo[1][strip_offset:strip_offset + n_strips]) * per_rad
            d_slope[f"{m.name}:mesh"] = (dn[:, :, 0].ravel(), dn[:, :, i_cm].ravel())
            d_slope[f"{m.name}:incidence"] = (di[:, 0], di[:, i_cm])
            node_offset += n_nodes
            strip_offset += n_strips
        cond_lo, cond_hi = condition_sensitivities(system, lo), condition_sensitivities(system, hi)
        for name in list(FLIGHT) + [f"control:{c}" for c in self._controls]:
            key = name if name.startswith("control:") else name
            d = (cond_hi[key] - cond_lo[key]) * per_rad
            d_slope[name if name.startswith("control:") else f"flight:{name}"] = (np.array([d[0]]), np.array([d[i_cm]]))
        cla, cma = self._slopes(system, cond)
        c = self.options["reference"].chord
        for wrt, (dcla, dcma) in d_slope.items():
            dxnp = -c * (dcma * cla - cma * dcla) / cla**2
            J["stab:CLa", wrt] = dcla.reshape(1, -1)
            J["stab:Cma", wrt] = dcma.reshape(1, -1)
            J["stab:Xnp", wrt] = dxnp.reshape(1, -1)
            J["stab:static_margin", wrt] = (dxnp / c).reshape(1, -1)
