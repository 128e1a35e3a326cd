"""The plug-in API: an aircraft's OpenMDAO group for use inside another framework.

    from mdao import build_group
    group = build_group("configs/tbw", fidelity={"aero": "vlm"})

Promoted names and units are stable: `<surface>:span` (m), `<surface>:chord` (m), `<surface>:twist`
(deg), `<surface>:delta_sweep`, `<surface>:delta_dihedral` (deg), `<member>:attach_eta`;
`flight:mach`, `flight:alpha`, `flight:beta` (deg), `flight:p_hat`, `flight:q_hat`, `flight:r_hat`,
`control:<name>` (deg); outputs `aero:CL`, `aero:CD`, `aero:CDi`, `aero:CY`, `aero:Cl`, `aero:Cm`,
`aero:Cn` (stability axes), `aero:CX`, `aero:CZ`, `aero:Cl_b`, `aero:Cm_b`, `aero:Cn_b` (body axes, VLM),
`<surface>:mesh`, `<surface>:area`, `<surface>:aspect_ratio`, `<surface>:mac`, and the flight
condition's `flight:speed`, `flight:density`, `flight:dynamic_pressure`, `flight:kinematic_viscosity`.
"""
from __future__ import annotations

from pathlib import Path

import openmdao.api as om

from .config import LoadedAircraft, load_aircraft
from .dsm import build_group as _build_from_loaded
from .dsm import populate_group


def build_group(config: str | Path | LoadedAircraft, fidelity: dict | None = None) -> om.Group:
    """The design-structure-matrix group of an aircraft YAML (or folder, or loaded aircraft).
    fidelity: per-discipline overrides, {"aero": "lifting_line"} or {"aero": {"method": "vlm", ...}}."""
    ac = config if isinstance(config, LoadedAircraft) else load_aircraft(config)
    return _build_from_loaded(ac, fidelity)


class AircraftGroup(om.Group):
    """OpenMDAO plugin group: option `config` (aircraft YAML or folder), optional `fidelity` overrides."""

    def initialize(self):
        self.options.declare("config", types=(str, Path), desc="aircraft YAML or its folder")
        self.options.declare("fidelity", default=None, types=(dict, type(None)), desc="e.g. {'aero': 'lifting_line'}")

    def setup(self):
        populate_group(self, load_aircraft(self.options["config"]), self.options["fidelity"])
