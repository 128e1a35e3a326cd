"""What the stages read from a configuration, without building a model: the reference, the flight state
at a Mach number, the centre of gravity and the meshes' section lift slopes. Apart from mdao.dsm, which
builds the OpenMDAO group, so that an analysis from the command line does not import OpenMDAO."""
from __future__ import annotations

import numpy as np

from .config.loader import LoadedAircraft


def x_cg_of(ac: LoadedAircraft) -> float:
    return float((ac.si.mass.cg if ac.si.mass is not None else ac.si.reference.cg)[0])


def with_section_lift_slopes(ac: LoadedAircraft, meshes: list, mach: float, variant: str, refinement: int = 1) -> list:
    """The lifting surfaces' meshes with their section lift-slope factors (fidelity.aero.section_lift_slope,
    components.airfoil.lift_slope); plates and the thin variant unchanged."""
    if variant == "thin":
        return meshes
    from components.airfoil.lift_slope import surface_lift_slope_factors
    from components.geometry.aircraft import aircraft_distributions, refined
    from components.geometry.surface import with_lift_slope

    surfaces = refined({m.name: ac.surfaces[m.name] for m in meshes if m.name in ac.surfaces}, refinement)
    dist = aircraft_distributions(surfaces)
    state = flight_state_of(ac, mach)
    memo, out = {}, []
    for m in meshes:
        if m.name in surfaces:
            try:
                factors = surface_lift_slope_factors(surfaces[m.name], mach, variant, state.speed,
                                                     state.kinematic_viscosity, memo)
            except ValueError as exc:
                raise ValueError(f"surface '{m.name}': {exc}") from None
            m = with_lift_slope(m, surfaces[m.name], dist[m.name], factors)
        out.append(m)
    return out


def reference_of(ac: LoadedAircraft):
    """Reference area, chord, span and moment point of a configuration (SI, geometry axes)."""
    from components.vlm import Reference

    r = ac.si.reference
    return Reference(r.area, r.chord, r.span, np.array(r.cg, dtype=float))


def flight_state_of(ac: LoadedAircraft, mach: float, alpha: float | None = None, beta: float | None = None,
                    altitude: float | None = None):
    """Flight state at Mach `mach`: ISA at the given or configured altitude, else the configured density
    with the configured speed of sound (speed scaled by mach / configured mach)."""
    from components.atmosphere import flight_state

    f = ac.si.flight
    alpha = f.alpha if alpha is None else alpha
    beta = f.beta if beta is None else beta
    if altitude is not None or f.altitude is not None:
        return flight_state(mach, alpha, beta, altitude=altitude if altitude is not None else f.altitude)
    sound = f.speed / f.mach if f.mach > 0 else None
    speed = f.speed if sound is None else mach * sound
    return flight_state(mach, alpha, beta, speed=speed, density=f.density)
