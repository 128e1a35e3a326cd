"""The plug-in API: an aircraft's OpenMDAO group for use inside another framework.

    from mdao import build_group
    group = build_group("configs/tbw", fidelity={"aero": "vlm"})

Promoted names and units are stable: `<surface>:span` (m), `<surface>:chord` (m), `<surface>:twist`
(deg), `<surface>:delta_sweep`, `<surface>:delta_dihedral` (deg), `<member>:attach_eta`; with
`splines={"wing": {"twist": 8, "chord": 4}}` also `<surface>:twist_cp` (deg) and `<surface>:chord_cp`
(m), B-spline control points of changes to the twist and chords (components/geometry/bspline.py;
all zero is the configuration as written; the lifting line takes twist_cp too);
`flight:mach`, `flight:alpha`, `flight:beta` (deg), `flight:p_hat`, `flight:q_hat`, `flight:r_hat`,
`control:<name>` (deg); outputs `aero:CL`, `aero:CD`, `aero:CDi`, `aero:CY`, `aero:Cl`, `aero:Cm`,
`aero:Cn` (stability axes), `aero:CX`, `aero:CZ`, `aero:Cl_b`, `aero:Cm_b`, `aero:Cn_b` (body axes, VLM),
`<surface>:mesh`, `<surface>:area`, `<surface>:aspect_ratio`, `<surface>:mac`, and the flight
condition's `flight:speed`, `flight:density`, `flight:dynamic_pressure`, `flight:kinematic_viscosity`;
dimensional loads `aero:lift`, `aero:drag`, `aero:side_force` (N), `aero:roll_moment`,
`aero:pitch_moment`, `aero:yaw_moment` (N m, stability axes, about the reference point) and the
reference quantities `aero:reference_area` (m**2), `aero:reference_chord`, `aero:reference_span` (m);
with fidelity={"loads": "spanwise"} each surface's `<surface>:strip_force` (N),
`<surface>:strip_moment` (N m) and `<surface>:strip_point` (m).
Every component declares the finite-difference check that suits it, so a plain `check_partials()`
passes (about 5 s on the TBW-I).
"""
from __future__ import annotations

from pathlib import Path

import openmdao.api as om

from .config import LoadedAircraft, load_aircraft
from .dsm import build_group as _build_from_loaded
from .dsm import populate_group, with_splines


def build_group(config: str | Path | LoadedAircraft, fidelity: dict | None = None,
                splines: dict | None = None) -> om.Group:
    """The design-structure-matrix group of an aircraft YAML (or folder, or loaded aircraft).
    fidelity: per-discipline overrides, {"aero": "lifting_line"} or {"aero": {"method": "vlm", ...}}.
    splines: B-spline design inputs, {surface: {"twist" | "chord": control points, or
    {"control_points": n, "degree": k}}} (degree 3 by default)."""
    ac = config if isinstance(config, LoadedAircraft) else load_aircraft(config)
    return _build_from_loaded(with_splines(ac, spline_specs(splines or {})), fidelity)


def spline_specs(raw: dict) -> dict:
    """{surface: {kind: n or {"control_points": n, "degree": k}}} -> {surface: {kind: SplineSpec}}."""
    from components.geometry.bspline import SplineSpec

    def spec(value):
        return SplineSpec(value) if isinstance(value, int) else SplineSpec(**value)

    return {surface: {kind: spec(v) for kind, v in kinds.items()} for surface, kinds in raw.items()}


class AircraftGroup(om.Group):
    """OpenMDAO plugin group: option `config` (aircraft YAML or folder), optional `fidelity` overrides."""

    def initialize(self):
        self.options.declare("config", types=(str, Path), desc="aircraft YAML or its folder")
        self.options.declare("fidelity", default=None, types=(dict, type(None)), desc="e.g. {'aero': 'lifting_line'}")
        self.options.declare("splines", default=None, types=(dict, type(None)), desc="e.g. {'wing': {'twist': 8}}")

    def setup(self):
        ac = with_splines(load_aircraft(self.options["config"]), spline_specs(self.options["splines"] or {}))
        populate_group(self, ac, self.options["fidelity"])
