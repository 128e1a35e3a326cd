"""Section lift-slope factors for the vortex lattice: the thickness (and boundary-layer) effect on a
section's lift slope that a thin lattice lacks, as AVL's CLAF.

kappa = cl_alpha(section at the normal Mach number M_n = M cos(sweep)) / (2 pi / beta_n),
beta_n = sqrt(1 - M_n^2): the section's own slope over the thin-airfoil Prandtl-Glauert one the lattice
already gives. The lattice applies kappa by placing each panel's control point at 1/4 + kappa/2 of its
chord (components.vlm.lattice.panel_geometry), as AVL does with CLAF.

- thickness: inviscid, the linear-vorticity panel method with the Karman-Tsien rule at M_n, slope by
  central differences over -1..+1 deg (the section's own zero-lift angle need not be 0: the slope is
  taken about alpha 0, where the lattice's cruise conditions lie). On a 12 % section at M_n 0.7 it is
  about 1.19; AVL's incompressible rule of thumb is 1 + 0.77 t/c.
- viscous: the same with the integral boundary layer at the section's Reynolds number (free
  transition, n_crit 9), over -2..+2 deg; the boundary layer lowers the inviscid slope (about 6.2 for
  6.8 /rad on a 12 % section at Re 1.5e7), so this variant sits between thin and thickness.
The inviscid slope is memoised per (section coordinates, M_n) in the process; the viscous polars are
disk-cached (components.airfoil.tables).
"""
from __future__ import annotations

import functools

import numpy as np

from .polar import inviscid_polar, panel_airfoil

VARIANTS = ("thin", "thickness", "viscous")
INVISCID_STEP = 1.0  # deg, central differences about 0
VISCOUS_ANGLES = (-2.0, 2.0)
VISCOUS_NCRIT = 9.0


def thin_slope(mach_normal: float) -> float:
    """Thin-airfoil Prandtl-Glauert lift slope 2 pi / beta, per rad."""
    return 2 * np.pi / np.sqrt(1.0 - mach_normal**2)


def section_lift_slope(shape, mach_normal: float, variant: str = "thickness", reynolds: float | None = None) -> float:
    """cl_alpha per rad of a section (Airfoil) about alpha 0 at the normal Mach number."""
    if variant not in ("thickness", "viscous"):
        raise ValueError(f"section lift slope variant '{variant}' is not thickness or viscous")
    if not 0.0 <= mach_normal < 1.0:
        raise ValueError(f"normal Mach number {mach_normal:g} outside [0, 1)")
    if variant == "thickness":
        return _inviscid_slope(shape.x.tobytes(), shape.y.tobytes(), shape.name, float(mach_normal))
    panel = panel_airfoil(shape)
    if reynolds is None or not reynolds > 0:
        raise ValueError("the viscous section lift slope needs the section's Reynolds number")
    from .tables import cached_polar

    rows, _ = cached_polar(panel, reynolds, list(VISCOUS_ANGLES), VISCOUS_NCRIT, (1.0, 1.0), mach_normal)
    if not all(r["converged"] for r in rows):
        failed = [r["alpha_deg"] for r in rows if not r["converged"]]
        raise ValueError(f"section '{shape.name}': the viscous polar did not converge at alpha {failed} deg "
                         f"(Re {reynolds:.3g}, M {mach_normal:.3f}); use the thickness variant")
    return (rows[1]["cl"] - rows[0]["cl"]) / np.radians(VISCOUS_ANGLES[1] - VISCOUS_ANGLES[0])


@functools.lru_cache(maxsize=256)
def _inviscid_slope(x_bytes: bytes, y_bytes: bytes, name: str, mach_normal: float) -> float:
    """The inviscid slope of a section given by its coordinates (a pure function, so memoised: every
    lattice built for the same sections and Mach reuses it)."""
    from components.geometry.airfoils import Airfoil

    shape = Airfoil(name=name, x=np.frombuffer(x_bytes), y=np.frombuffer(y_bytes))
    rows = inviscid_polar(panel_airfoil(shape), [-INVISCID_STEP, INVISCID_STEP], mach_normal)
    return (rows[1]["cl"] - rows[0]["cl"]) / np.radians(2 * INVISCID_STEP)


def lift_slope_factor(shape, mach_normal: float, variant: str = "thickness", reynolds: float | None = None) -> float:
    """Kappa = cl_alpha / (2 pi / beta_n); 1 for the thin variant or a section without a shape."""
    if variant == "thin" or shape is None:
        return 1.0
    return section_lift_slope(shape, mach_normal, variant, reynolds) / thin_slope(mach_normal)


def surface_lift_slope_factors(surf, mach: float, variant: str, speed: float | None = None,
                               kinematic_viscosity: float | None = None, memo: dict | None = None) -> np.ndarray:
    """(n_segments, 2) factors of a surface: for each segment, at its inner and outer section, at that
    segment's normal Mach number M cos(quarter-chord sweep). Sections without an airfoil shape (a polar
    table, a body plate) keep 1. `memo` shares computed sections between surfaces."""
    from components.geometry.airfoils import Airfoil
    from components.geometry.surface import planform_properties

    memo = {} if memo is None else memo
    sweep = np.radians(planform_properties(surf.le, surf.chord, surf.symmetric).sweep_c4)
    out = np.ones((surf.n_sections - 1, 2))
    if variant == "thin":
        return out
    for seg in range(surf.n_sections - 1):
        mach_normal = mach * np.cos(sweep[seg])
        for side, index in enumerate((seg, seg + 1)):
            shape = surf.airfoils[index] if surf.airfoils else None
            if not isinstance(shape, Airfoil):
                continue
            reynolds = None
            if variant == "viscous":
                reynolds = speed * float(surf.chord[index]) / kinematic_viscosity
            key = (shape.name, shape.x.tobytes(), shape.y.tobytes(), round(float(mach_normal), 6),
                   None if reynolds is None else float(f"{reynolds:.3g}"))
            if key not in memo:
                memo[key] = lift_slope_factor(shape, mach_normal, variant, reynolds)
            out[seg, side] = memo[key]
    return out
