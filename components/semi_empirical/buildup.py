"""The drag build-up of one aircraft as a reusable kernel: what is fixed by the configuration (parts,
thicknesses, sweeps, exposed fractions, laminar runs, interference factors) is set once; the flight
state, the surfaces' areas and chords and the lift are its arguments, so the CLI and the OpenMDAO
component evaluate the same function (complex-step safe in every argument). Methods:
components.semi_empirical.drag."""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .drag import body_drag, korn_wave_drag, surface_drag


@dataclass(frozen=True)
class SurfaceSpec:
    """A surface's fixed drag data: role, exposed fraction of its planform (outside the bodies), mean
    t/c, sweep (rad) of the maximum-thickness and mid-chord lines, laminar run, configured Q (or None)."""

    name: str
    role: str
    exposed_fraction: float
    thickness: float
    sweep_max_thickness: float
    sweep_mid_chord: float
    laminar_fraction: float = 0.0
    interference: float | None = None


@dataclass(frozen=True)
class Buildup:
    reference_area: float
    bodies: tuple = ()  # (Body, laminar fraction, Q or None)
    surfaces: tuple[SurfaceSpec, ...] = ()  # built up for friction, form and interference
    wave_surfaces: tuple[SurfaceSpec, ...] = ()  # every lifting surface, for the wave drag
    wave: bool = True
    kappa_a: float = 0.87
    wing: tuple[str, ...] = field(default_factory=tuple)  # surfaces whose wave drag is taken at the aircraft CL

    def parts(self, speed, kinematic_viscosity, mach, areas: dict, macs: dict) -> list:
        """DragPart of every body and surface; areas (m^2, both halves) and macs (m) by surface name."""
        out = [body_drag(b, self.reference_area, speed, kinematic_viscosity, mach, lam, q) for b, lam, q in self.bodies]
        for s in self.surfaces:
            out.append(surface_drag(s.name, s.role, areas[s.name] * s.exposed_fraction, macs[s.name], s.thickness,
                                    s.sweep_max_thickness, self.reference_area, speed, kinematic_viscosity, mach,
                                    s.laminar_fraction, s.interference))
        return out

    def wave_drag(self, lift_coefficient, mach, areas: dict):
        """Korn-Mason-Lock wave drag on the reference area: each surface on its exposed area, the wing(s)
        at the aircraft's lift coefficient, the others at zero lift."""
        if not self.wave:
            return 0.0
        total = 0.0
        for s in self.wave_surfaces:
            cl = lift_coefficient if s.name in self.wing else 0.0
            cd, _ = korn_wave_drag(cl, s.thickness, s.sweep_mid_chord, mach, self.kappa_a)
            total = total + cd * areas[s.name] * s.exposed_fraction / self.reference_area
        return total

    def coefficients(self, speed, kinematic_viscosity, mach, lift_coefficient, areas, macs) -> dict:
        """CD_friction, CD_form, CD_interference, CD_wave."""
        parts = self.parts(speed, kinematic_viscosity, mach, areas, macs)
        return {"CD_friction": sum(p.friction for p in parts), "CD_form": sum(p.form for p in parts),
                "CD_interference": sum(p.interference for p in parts),
                "CD_wave": self.wave_drag(lift_coefficient, mach, areas)}


def exposed_fraction(chord: np.ndarray, width: np.ndarray, inside: np.ndarray) -> float:
    """Share of a surface's strip area outside the bodies."""
    area = chord * width
    return float(np.sum(area[~inside]) / np.sum(area))
