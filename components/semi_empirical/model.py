"""The complete aircraft behind the aerodynamic-model interface: a lifting-surface model (the lattice or
the lifting line) plus the semi-empirical terms it lacks.

Added to the base model's coefficients (components.aero.interface names):
- parasite drag of the parts the base does not hold (components.semi_empirical.drag): `CD_friction`,
  `CD_form`, `CD_interference`; the lifting line's surfaces carry their own section drag (CDp), so
  only bodies and the VLM-only surfaces (struts, juries) are built up there; the lattice gets every
  surface and body.
- wave drag `CD_wave` (Korn-Mason-Lock, components.semi_empirical.buildup), the wing at the CL.
- body pitch, yaw and side force (components.semi_empirical.bodies) when the base has no bodies.
The added drag acts along the free stream (CX, CZ follow); its moments about the reference are not
modelled (the parts' drag lines are taken through the reference point).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from components.aero.interface import DEG, Condition

ADDED_DRAG = ("CD_friction", "CD_form", "CD_interference", "CD_wave")


@dataclass
class BodyTerms:
    """Linear body derivatives per rad: Cm_alpha (Multhopp), Cn_beta (Raymer), CY_beta (DATCOM)."""

    cm_alpha: float = 0.0
    cn_beta: float = 0.0
    cy_beta: float = 0.0
    sources: list = field(default_factory=list)


class AircraftModel:
    """base + parts' parasite drag + wave drag + body terms, one AeroModel."""

    def __init__(self, base, parts: list, reference_area: float, mach: float, bodies: BodyTerms | None = None,
                 buildup=None, areas: dict | None = None, macs: dict | None = None):
        self.base, self.parts, self.mach = base, list(parts), mach
        self.bodies, self.buildup, self.areas, self.macs = bodies, buildup, areas or {}, macs or {}
        wave = buildup is not None and buildup.wave
        self.reference = base.reference
        self.variables, self.controls = base.variables, base.controls
        self.complex_step = base.complex_step
        self.mach_dependent = False
        self.drag_parts = tuple(base.drag_parts) + ADDED_DRAG
        extra = ", build-up" + (", Korn wave drag" if wave else "") + (
            ", body terms" if bodies is not None else "")
        self.description = base.description + extra
        self.friction = sum(p.friction for p in self.parts)
        self.form = sum(p.form for p in self.parts)
        self.interference = sum(p.interference for p in self.parts)

    def coefficients(self, condition: Condition) -> dict:
        y = dict(self.base.coefficients(condition))
        y["CD_friction"], y["CD_form"], y["CD_interference"] = self.friction, self.form, self.interference
        y["CD_wave"] = (self.buildup.wave_drag(y["CL"], self.mach, self.areas) if self.buildup is not None
                        else 0.0)
        added = self.friction + self.form + self.interference + y["CD_wave"]
        a, b = condition.alpha * DEG, condition.beta * DEG
        y["CD"] = y["CD"] + added
        y["CX"] = y["CX"] - added * np.cos(a) * np.cos(b)
        y["CZ"] = y["CZ"] - added * np.sin(a) * np.cos(b)
        if self.bodies is not None:
            t = self.bodies
            dm, dn, dy = t.cm_alpha * a, t.cn_beta * b, t.cy_beta * b
            y["Cm"], y["Cm_b"] = y["Cm"] + dm, y["Cm_b"] + dm
            # The body's yawing moment is about its own axis, near the body x axis: in stability axes
            # it splits into roll and yaw by alpha.
            y["Cn"], y["Cn_b"] = y["Cn"] + dn, y["Cn_b"] + dn * np.cos(a)
            y["Cl_b"] = y["Cl_b"] + dn * np.sin(a)
            y["CY"] = y["CY"] + dy
        return y

    def at_flight(self, speed: float, kinematic_viscosity: float) -> "AircraftModel":
        """The same model with the build-up's parts at another speed's Reynolds numbers (the base model and
        its Mach number as they are: a lifting line's Reynolds numbers are set on the line itself)."""
        parts = [] if self.buildup is None else self.buildup.parts(speed, kinematic_viscosity, self.mach, self.areas,
                                                                   self.macs)
        return AircraftModel(self.base, parts, self.reference.area, self.mach, self.bodies, self.buildup, self.areas,
                             self.macs)

    def breakdown(self, condition: Condition) -> dict:
        """Drag by kind and by part at a condition (coefficients on the reference area)."""
        y = self.coefficients(condition)
        kinds = {k: float(np.real(y[k])) for k in (*self.base.drag_parts, *ADDED_DRAG)}
        parts = {p.name: {"friction": p.friction, "form": p.form, "interference": p.interference,
                          "wetted_area": p.wetted_area, "reynolds": p.reynolds, "source": p.source}
                 for p in self.parts}
        return {"kinds": kinds, "parts": parts, "CD": float(np.real(y["CD"]))}
