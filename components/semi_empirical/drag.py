"""Parasite and wave drag of the aircraft's parts: the component build-up (plain numpy, SI).

Each part's parasite drag is CD = Cf FF Q S_wet / S_ref (Raymer, "Aircraft Design: A Conceptual
Approach", 6th ed., sec. 12.5), split here into friction (Cf S_wet / S_ref), form (FF - 1 of it) and
interference (Q - 1 of the rest):
- Cf: flat-plate mean friction at the part's length Reynolds number. Turbulent: Raymer eq. 12.27,
  0.455 / (log10 Re)^2.58 / (1 + 0.144 M^2)^0.65; laminar: Blasius, 1.328 / sqrt(Re); a laminar run to
  x_tr = f L is taken as Prandtl-Schlichting's composite plate (Schlichting, "Boundary-Layer Theory",
  ch. 21): Cf = Cf_t(Re) - f (Cf_t(f Re) - Cf_l(f Re)).
- FF, bodies: Raymer eq. 12.31 (fuselage, pod) 1 + 60/f^3 + f/400 and eq. 12.32 (nacelle) 1 + 0.35/f, f
  the fineness ratio L/d. Surfaces: eq. 12.30, [1 + 0.6/(x/c)_m (t/c) + 100 (t/c)^4]
  [1.34 M^0.18 cos(sweep_m)^0.28], (x/c)_m = 0.3 (the maximum-thickness station of the sections used here).
- Q: the interference factor the configuration states, defaulting to Raymer sec. 12.5.5's values.
- S_wet of a surface: Raymer eq. 7.11, S_exposed (1.977 + 0.52 t/c); of a body, the surface of its
  shape (cones over nose and tail, cylinder between: the shape the lattice's plates use).
Wave drag: Korn's equation extended with simple sweep theory (Mason, "Configuration Aerodynamics",
Virginia Tech, ch. 7; Malone & Mason, J. Aircraft 32(2), 1995): M_dd = kappa_A / cos L - (t/c) / cos^2 L
- cl / (10 cos^3 L), M_crit = M_dd - (0.1/80)^(1/3), cd_wave = 20 (M - M_crit)^4 above M_crit (Lock),
applied as Mason does in conceptual design: to each lifting surface with its mean t/c and mid-chord
sweep, the wing at the aircraft's CL, the other surfaces at zero lift, on their exposed areas.
kappa_A: 0.87 for conventional sections, 0.95 for supercritical ones (Mason).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

X_MAX_THICKNESS = 0.3  # (x/c)_m of Raymer eq. 12.30
KORN_MCRIT_OFFSET = (0.1 / 80.0) ** (1.0 / 3.0)  # M_dd - M_crit of Lock's fourth-power law


def friction_turbulent(reynolds, mach=0.0):
    """Mean turbulent flat-plate friction (Raymer eq. 12.27)."""
    return 0.455 / np.log10(reynolds) ** 2.58 / (1.0 + 0.144 * mach**2) ** 0.65


def friction_laminar(reynolds):
    """Mean laminar flat-plate friction (Blasius)."""
    return 1.328 / np.sqrt(reynolds)


def skin_friction(reynolds, mach=0.0, laminar_fraction=0.0):
    """Mean friction of a plate with laminar flow over its first `laminar_fraction` of length."""
    if np.any(np.real(reynolds) <= 1.0):
        raise ValueError(f"skin friction: Reynolds number {np.min(np.real(reynolds)):g} is not a flow past an "
                         "aircraft part")
    cf = friction_turbulent(reynolds, mach)
    f = float(np.clip(laminar_fraction, 0.0, 1.0))
    if f > 0:
        re_tr = f * reynolds
        cf = cf - f * (friction_turbulent(re_tr, mach) - friction_laminar(re_tr))
    return cf


def body_form_factor(fineness: float, role: str) -> float:
    """Raymer eq. 12.31 (fuselage, pod) or 12.32 (nacelle)."""
    if role == "nacelle":
        return 1.0 + 0.35 / fineness
    return 1.0 + 60.0 / fineness**3 + fineness / 400.0


def body_shape(length: float, diameter: float, nose: float, tail: float) -> tuple[float, float]:
    """(wetted area m^2, volume m^3) of a body of radius d/2, cones over nose and tail."""
    r = diameter / 2.0
    mid = length - nose - tail
    wetted = np.pi * r * (np.hypot(nose, r) + np.hypot(tail, r)) + 2.0 * np.pi * r * mid
    volume = np.pi * r * r * (nose / 3.0 + mid + tail / 3.0)
    return float(wetted), float(volume)


def korn_wave_drag(cl, thickness, sweep, mach, kappa_a):
    """Wave drag coefficient (on the section's or surface's own area) and M_dd (Korn-Mason-Lock, above);
    sweep of the mid-chord line, rad. Complex-step safe."""
    cos = np.cos(sweep)
    lift = np.where(np.real(cl) < 0, -cl, cl)  # |cl|, complex-step safe
    m_dd = kappa_a / cos - thickness / cos**2 - lift / (10.0 * cos**3)
    excess = mach - (m_dd - KORN_MCRIT_OFFSET)
    excess = np.where(np.real(excess) > 0, excess, 0.0)
    return 20.0 * excess**4, m_dd


@dataclass(frozen=True)
class DragPart:
    """One part's parasite drag, coefficients on the reference area."""

    name: str
    kind: str  # body | surface
    wetted_area: float  # m^2
    reynolds: float  # on the part's length or mean chord
    friction: float  # Cf S_wet / S_ref
    form: float  # (FF - 1) Cf S_wet / S_ref
    interference: float  # (Q - 1) FF Cf S_wet / S_ref
    source: str

    @property
    def total(self) -> float:
        return self.friction + self.form + self.interference


# Interference factors Q (Raymer sec. 12.5.5), by role; a configuration may state its own per part.
DEFAULT_INTERFERENCE = {
    "fuselage": (1.0, "Raymer 12.5.5: fuselage, 1.0"),
    "pod": (1.3, "Raymer 12.5.5: nacelle or store within one diameter of the wing or fuselage, 1.3"),
    "nacelle": (1.3, "Raymer 12.5.5: nacelle within one diameter of the wing or fuselage, 1.3"),
    "wing": (1.0, "Raymer 12.5.5: high or mid wing, or well-filleted low wing, 1.0"),
    "htail": (1.04, "Raymer 12.5.5: conventional tail, 1.04-1.05"),
    "vtail": (1.04, "Raymer 12.5.5: conventional tail, 1.04-1.05"),
    "fin": (1.04, "Raymer 12.5.5: conventional tail, 1.04-1.05"),
    "canard": (1.04, "Raymer 12.5.5: as a tail, 1.04"),
    "strut": (1.1, "estimate: Raymer gives no strut value; 1.1, between a filleted and an unfilleted junction"),
    "jury": (1.1, "estimate: as a strut"),
}


def body_drag(body, reference_area, speed, kinematic_viscosity, mach, laminar_fraction=0.0,
              interference: float | None = None) -> DragPart:
    """Parasite drag of one body (the config's Body, SI); a symmetric body counts twice."""
    wetted, _ = body_shape(body.length, body.max_diameter, body.nose_length, body.tail_length)
    wetted *= 2 if body.symmetric else 1
    re = speed * body.length / kinematic_viscosity
    cf = skin_friction(re, mach, laminar_fraction)
    ff = body_form_factor(body.length / body.max_diameter, body.role)
    q, why = (interference, "configured") if interference is not None else DEFAULT_INTERFERENCE[body.role]
    base = cf * wetted / reference_area
    return DragPart(body.name, "body", wetted, re, base, (ff - 1) * base, (q - 1) * ff * base,
                    f"Cf {np.real(cf):.5f} (laminar fraction {laminar_fraction:g}), FF {ff:.3f} (Raymer eq. "
                    f"{'12.32' if body.role == 'nacelle' else '12.31'}), Q {q:g} ({why})")


def surface_drag(name, role, exposed_area, mac, thickness, sweep, reference_area, speed, kinematic_viscosity,
                 mach, laminar_fraction=0.0, interference: float | None = None) -> DragPart:
    """Parasite drag of one surface (Raymer's component form): exposed planform area (m^2, both halves),
    its mean aerodynamic chord (m, the friction's length), mean t/c and sweep of the maximum-thickness
    line (rad). Complex-step safe in the area, chord, speed, viscosity and Mach."""
    wetted = exposed_area * (1.977 + 0.52 * thickness)
    re = speed * mac / kinematic_viscosity
    cf = skin_friction(re, mach, laminar_fraction)
    # Eq. 12.30's Mach factor falls below 1 under M ~ 0.2, where it was not fitted: held at >= 1 there.
    mach_factor = 1.34 * (mach if np.real(mach) > 1e-12 else 1e-12) ** 0.18 * np.cos(sweep) ** 0.28
    mach_factor = mach_factor if np.real(mach_factor) > 1.0 else 1.0
    ff = (1.0 + 0.6 / X_MAX_THICKNESS * thickness + 100.0 * thickness**4) * mach_factor
    q, why = (interference, "configured") if interference is not None else DEFAULT_INTERFERENCE[role]
    friction = cf * wetted / reference_area
    form = (ff - 1) * friction
    return DragPart(name, "surface", wetted, re, friction, form, (q - 1) * (friction + form),
                    f"Cf {np.real(cf):.5f} on the MAC (laminar fraction {laminar_fraction:g}), FF {np.real(ff):.3f} "
                    f"(Raymer eq. 12.30), Q {q:g} ({why})")
