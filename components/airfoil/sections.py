"""The airfoil stage for the lifting line: section polars of every lifting surface at a flight state.

Method `table`: the sections' configured polar files (they do not depend on the flight state).
Method `viscous_panel`: sections without tables get polars computed by this package's viscous panel
code, at Reynolds numbers bracketing each section's own at this flight state (x0.6 and x1.6), Mach by
Karman-Tsien, optionally with the trailing-edge vortex past stall; disk-cached
(`tables.section_tables`), so each (shape, Re, Mach, model) is computed once. A polar set is
recomputed only when a section's Reynolds number moves to another tenth of a decade.
"""
from __future__ import annotations

import numpy as np

from components.geometry.airfoils import Airfoil
from components.lifting_line.stations import LiftingLineError, section_polars

from .tables import section_tables

METHODS = ("table", "viscous_panel")


def viscous_panel_source(speed: float, kinematic_viscosity: float, mach: float, post_stall: bool = False,
                         progress=None):
    """polar_source(surface, section index) -> ((PolarTable, Re), ...) from the viscous panel code."""
    memo = {}

    def source(surf, index):
        shape = surf.airfoils[index] if surf.airfoils else None
        if not isinstance(shape, Airfoil):
            raise LiftingLineError(f"surface '{surf.name}' section {index}: fidelity.airfoil.method viscous_panel "
                                   "needs an airfoil shape (NACA designation or coordinate file)")
        reynolds = speed * float(surf.chord[index]) / kinematic_viscosity
        # one table set per shape and tenth of a Re decade, so neighbouring sections share it
        key = (shape.name, shape.x.tobytes(), shape.y.tobytes(), round(float(np.log10(reynolds)), 1))
        if key not in memo:
            try:
                memo[key] = section_tables(shape, 10.0 ** key[-1], mach=mach, progress=progress,
                                           post_stall=post_stall)
            except ValueError as exc:
                raise LiftingLineError(f"surface '{surf.name}' section {index}: {exc}") from None
        return memo[key]

    return source


def airfoil_stage(surfaces: dict, method: str, speed: float, kinematic_viscosity: float, mach: float,
                  post_stall: bool = False, progress=None) -> dict[str, list]:
    """{surface: [SectionPolar per section]} for the lifting-line surfaces (SI flight state)."""
    if method not in METHODS:
        raise LiftingLineError(f"airfoil method '{method}' is not one of {', '.join(METHODS)}")
    source = None
    if method == "viscous_panel":
        source = viscous_panel_source(speed, kinematic_viscosity, mach, post_stall, progress)
    return section_polars(surfaces, source)


def reynolds_key(surfaces: dict, speed: float, kinematic_viscosity: float) -> tuple:
    """What the viscous polars depend on in the flight state: each section's Re to a tenth of a decade."""
    return tuple(round(float(np.log10(max(speed * c / kinematic_viscosity, 1.0))), 1)
                 for s in surfaces.values() for c in np.atleast_1d(s.chord))
