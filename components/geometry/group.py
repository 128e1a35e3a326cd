"""OpenMDAO wrapper of the geometry kernel: planform design variables in, sections, meshes and
derived planform quantities out, for every surface of one aircraft.

Promoted inputs, per surface `<s>` (units convertible by OpenMDAO):
  <s>:span (m)           total span along the surface in the y-z plane (free surfaces only)
  <s>:chord (m, n_sec)   section chords, root to tip
  <s>:twist (deg, n_sec) section incidence, nose up
  <s>:delta_sweep (deg)  leading-edge shear added to the baseline (free surfaces only)
  <s>:delta_dihedral (deg) dihedral added to the baseline (free surfaces only)
  <s>:attach_eta (n_attach) host stations of a strut/jury's attached ends, in the order of `attach:`
  <s>:twist_cp (deg, n_cp) B-spline control points of a twist change added to every strip's incidence
  <s>:chord_cp (m, n_cp)   B-spline control points of a chord change added to every section's chord
                           (both only for surfaces given a spline in the `splines` option; bspline.py)
Promoted outputs, per surface:
  <s>:sections_le (m, n_sec x 3), <s>:mesh (m, (nc+1) x (ns+1) x 3, full span), <s>:incidence (deg, ns),
  <s>:area (m**2), <s>:aspect_ratio, <s>:mac (m), <s>:projected_span (m)
A strut or jury whose ends are attached has no span/sweep/dihedral inputs: it follows its hosts.

Partials by complex step through the complex-safe kernel: exact to round-off. The strip layout is
frozen at the baseline (nodes at fixed fractions of each segment) so the mesh is smooth in the inputs.
"""
from __future__ import annotations

import numpy as np
import openmdao.api as om

from components.vocabulary import add_input, add_output

from .aircraft import aircraft_distributions
from .bspline import bspline_basis
from .surface import (
    SurfaceGeometry, apply_design, follow_hosts, follow_stations, planform_properties, resolve_order, spanwise_coordinate,
    surface_mesh,
)


def is_follower(surf: SurfaceGeometry) -> bool:
    return bool(surf.attach)


class GeometryComp(om.ExplicitComponent):
    """All lifting surfaces of one aircraft, so members can follow hosts inside one evaluation."""

    def initialize(self):
        self.options.declare("surfaces", types=dict, desc="name -> SurfaceGeometry (SI baseline)")
        self.options.declare("splines", types=dict, default={},
                             desc="name -> {'twist' | 'chord': bspline.SplineSpec}: B-spline design inputs")

    def setup(self):
        self._base: dict[str, SurfaceGeometry] = self.options["surfaces"]
        self._order = resolve_order(self._base)
        self._dist = aircraft_distributions(self._base)  # strip edges where members attach, as the VLM uses
        self._twist_basis, self._chord_basis = {}, {}
        for name, specs in self.options["splines"].items():
            surf = self._base[name]
            if "twist" in specs:  # at each strip's baseline control station, both halves
                eta = self._dist[name].cp_t
                self._twist_basis[name] = bspline_basis(np.concatenate([eta[::-1], eta]) if surf.symmetric else eta,
                                                        specs["twist"])
            if "chord" in specs:
                s = spanwise_coordinate(surf.le)
                self._chord_basis[name] = bspline_basis(s / s[-1], specs["chord"])
        for name, surf in self._base.items():
            n_sec = surf.n_sections
            props = planform_properties(surf.le, surf.chord, surf.symmetric)
            add_input(self, f"{name}:chord", val=surf.chord)
            add_input(self, f"{name}:twist", val=surf.twist)
            for kind, basis in (("twist", self._twist_basis), ("chord", self._chord_basis)):
                if name in basis:
                    add_input(self, f"{name}:{kind}_cp", val=np.zeros(basis[name].shape[1]))
            if is_follower(surf):
                add_input(self, f"{name}:attach_eta", val=np.array([a.eta for a in surf.attach]))
            else:
                add_input(self, f"{name}:span", val=props.span)
                add_input(self, f"{name}:delta_sweep", val=0.0)
                add_input(self, f"{name}:delta_dihedral", val=0.0)
            mesh = surface_mesh(surf, self._dist[name])
            add_output(self, f"{name}:sections_le", val=surf.le, shape=(n_sec, 3))
            add_output(self, f"{name}:mesh", val=mesh.points)
            add_output(self, f"{name}:incidence", val=mesh.incidence)
            add_output(self, f"{name}:area", val=props.area)
            add_output(self, f"{name}:aspect_ratio", val=props.aspect_ratio)
            add_output(self, f"{name}:mac", val=props.mac)
            add_output(self, f"{name}:projected_span", val=props.projected_span)
        for name in self._base:
            shape_inputs = [f"{host}:{var}" for host in self._hosts_of(name) for var in self._shape_inputs(host)]
            shape_inputs += [f"{m}:attach_eta" for m, ms in self._base.items()
                             if any(a.host == name for a in ms.attach) and f"{m}:attach_eta" not in shape_inputs]
            for out in ("sections_le", "mesh", "area", "aspect_ratio", "mac", "projected_span"):
                self.declare_partials(f"{name}:{out}", shape_inputs, method="cs")
            # Strip stations follow the current arclength and attachment stations, so incidence does too.
            twist_inputs = [f"{name}:twist"] + ([f"{name}:twist_cp"] if name in self._twist_basis else [])
            self.declare_partials(f"{name}:incidence", twist_inputs + shape_inputs, method="cs")
        # checks against central differences (the partials themselves are complex steps)
        self.set_check_partial_options(wrt="*", method="fd", form="central", step=1e-6)

    def _shape_inputs(self, name: str) -> list[str]:
        chord = ["chord", "chord_cp"] if name in self._chord_basis else ["chord"]
        if is_follower(self._base[name]):
            return chord + ["attach_eta"]
        return chord + ["span", "delta_sweep", "delta_dihedral"]

    def _hosts_of(self, name: str) -> list[str]:
        """The surface itself and every surface it hangs from, directly or through another member."""
        found, stack = [], [name]
        while stack:
            current = stack.pop()
            if current not in found:
                found.append(current)
                stack.extend(a.host for a in self._base[current].attach)
        return found

    def surfaces_from_inputs(self, inputs) -> dict[str, SurfaceGeometry]:
        """The aircraft's surfaces with the current design applied, hosts before members."""
        out: dict[str, SurfaceGeometry] = {}
        for name in self._order:
            base = self._base[name]
            chord, twist = inputs[f"{name}:chord"], inputs[f"{name}:twist"]
            if name in self._chord_basis:
                chord = chord + self._chord_basis[name] @ inputs[f"{name}:chord_cp"]
            if is_follower(base):
                designed = apply_design(base, chord=chord, twist=twist)
                out[name] = follow_hosts(designed, base, out, etas=inputs[f"{name}:attach_eta"])
            else:
                out[name] = apply_design(base, span=inputs[f"{name}:span"][0], chord=chord, twist=twist,
                                         delta_sweep=inputs[f"{name}:delta_sweep"][0],
                                         delta_dihedral=inputs[f"{name}:delta_dihedral"][0])
        return out

    def _stations(self, inputs) -> dict[str, tuple[list, list]]:
        """Host -> (baseline, current) attachment stations, in the order aircraft_distributions used."""
        out = {name: ([], []) for name in self._base}
        for name, surf in self._base.items():
            for k, spec in enumerate(surf.attach):
                if spec.host in out:
                    out[spec.host][0].append(spec.eta)
                    out[spec.host][1].append(inputs[f"{name}:attach_eta"][k])
        return out

    def compute(self, inputs, outputs):
        stations = self._stations(inputs)
        for name, surf in self.surfaces_from_inputs(inputs).items():
            props = planform_properties(surf.le, surf.chord, surf.symmetric)
            base_st, now_st = stations[name]
            mesh = surface_mesh(surf, follow_stations(surf, self._dist[name], base_st, now_st))
            outputs[f"{name}:sections_le"] = surf.le
            outputs[f"{name}:mesh"] = mesh.points
            twist_change = self._twist_basis[name] @ inputs[f"{name}:twist_cp"] if name in self._twist_basis else 0.0
            outputs[f"{name}:incidence"] = mesh.incidence + twist_change
            outputs[f"{name}:area"] = props.area
            outputs[f"{name}:aspect_ratio"] = props.aspect_ratio
            outputs[f"{name}:mac"] = props.mac
            outputs[f"{name}:projected_span"] = props.projected_span
