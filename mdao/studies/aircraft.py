"""The complete aircraft model of a configuration at a flight state: its lifting-surface model
(fidelity.aero) with the drag build-up (fidelity.drag) and the semi-empirical terms
(fidelity.semi_empirical), as one components.semi_empirical.AircraftModel."""
from __future__ import annotations

import numpy as np

from components.aero.interface import Condition
from components.geometry.airfoils import Airfoil
from components.geometry.surface import lifting_line_stations
from components.semi_empirical.bodies import (
    body_axis_points, datcom_cy_beta, multhopp_cm_alpha, radius_along, raymer_cn_beta)
from components.geometry.surface import planform_properties
from components.semi_empirical.buildup import Buildup, SurfaceSpec, exposed_fraction
from components.semi_empirical.drag import body_shape
from components.semi_empirical.model import AircraftModel, BodyTerms

from ..config.loader import LoadedAircraft
from ..inputs import reference_of

LIFTING_LINE_ROLES = ("wing", "htail", "vtail", "canard", "fin")
DEFAULT_THICKNESS = 0.12  # t/c of a section given as a polar table without coordinates


def _station_thickness(surf, st) -> np.ndarray:
    """t/c of each station, interpolated between its sections' airfoils."""
    tc = np.array([a.thickness if isinstance(a, Airfoil) else DEFAULT_THICKNESS for a in surf.airfoils]
                  if surf.airfoils else [DEFAULT_THICKNESS] * surf.n_sections)
    return (1 - st.section_weight) * tc[st.section_index] + st.section_weight * tc[np.minimum(st.section_index + 1, len(tc) - 1)]


def _inside_bodies(points: np.ndarray, bodies) -> np.ndarray:
    """Points inside any body (the strips a fuselage covers are not wetted)."""
    inside = np.zeros(len(points), dtype=bool)
    for body in bodies:
        for sign in ((1, -1) if body.symmetric else (1,)):
            y0 = sign * body.position[1]
            r = radius_along(body, points[:, 0])
            inside |= np.hypot(points[:, 1] - y0, points[:, 2] - body.position[2]) < r
    return inside


def _area_weighted(values: np.ndarray, st, mask: np.ndarray) -> float:
    w = st.chord * st.width * mask
    return float(np.sum(values * w) / np.sum(w))


def buildup_of(ac: LoadedAircraft, covered: set[str]) -> Buildup | None:
    """The configuration's drag build-up (fidelity.drag): friction, form and interference of its bodies
    and of the surfaces not in `covered` (those whose section polars give their own drag), wave drag of
    every surface; None when fidelity.drag is none."""
    drag = ac.config.fidelity.drag
    if drag.method == "none":
        return None
    bodies = tuple((b, drag.laminar_fraction.get(b.name, 0.0), drag.interference.get(b.name)) for b in ac.si.bodies)
    specs = []
    for name, surf in ac.surfaces.items():
        if surf.role == "plate":  # a sheet standing in for a body: its drag is the body's, not a wing section's
            continue
        st = lifting_line_stations(surf)
        outside = ~_inside_bodies(st.quarter_chord, ac.si.bodies)
        if not np.any(outside):
            continue
        tc = _station_thickness(surf, st)
        d = st.right_edge - st.left_edge
        dyz = np.hypot(d[:, 1], d[:, 2])
        # the c/4 line's sweep moved to x/c 0.3 (maximum thickness) and 0.5 (mid-chord) by the strip's taper
        dc = np.gradient(st.chord) if len(st.chord) > 1 else np.zeros(1)
        sweep = {f: np.arctan2(np.abs(d[:, 0] + (f - 0.25) * dc), dyz) for f in (0.3, 0.5)}
        specs.append(SurfaceSpec(name, surf.role, exposed_fraction(st.chord, st.width, ~outside),
                                 _area_weighted(tc, st, outside), _area_weighted(sweep[0.3], st, outside),
                                 _area_weighted(sweep[0.5], st, outside), drag.laminar_fraction.get(name, 0.0),
                                 drag.interference.get(name)))
    dragging = tuple(s for s in specs if s.name not in covered)
    wings = tuple(n for n, s in ac.surfaces.items() if s.role == "wing")
    return Buildup(ac.si.reference.area, bodies, dragging, tuple(specs), drag.wave == "korn", drag.korn_kappa, wings)


def surface_planforms(ac: LoadedAircraft) -> tuple[dict, dict]:
    """Areas (m^2, both halves) and MACs (m) of the surfaces, as the geometry stage gives them."""
    props = {n: planform_properties(s.le, s.chord, s.symmetric) for n, s in ac.surfaces.items()}
    return {n: p.area for n, p in props.items()}, {n: p.mac for n, p in props.items()}


def body_terms(ac: LoadedAircraft, base, condition: Condition) -> BodyTerms | None:
    """Body moments and side force, where the base model has no bodies of its own."""
    if ac.config.fidelity.semi_empirical.method == "none" or not ac.si.bodies:
        return None
    ref = reference_of(ac)
    wing_roots = [s for s in ac.surfaces.values() if s.role == "wing"]
    terms = BodyTerms()
    for body in ac.si.bodies:
        points, _ = body_axis_points(body)
        covered = np.zeros(len(points), dtype=bool)
        for wing in wing_roots:
            covered |= (points[:, 0] >= wing.le[0, 0]) & (points[:, 0] <= wing.le[0, 0] + wing.chord[0])
        if hasattr(base, "flow_angle_slope"):
            slope, how = base.flow_angle_slope(points, condition), "the lifting line's own upwash"
        else:
            slope, how = np.ones(len(points)), "free-stream flow angle (no upwash from this model)"
        _, volume = body_shape(body.length, body.max_diameter, body.nose_length, body.tail_length)
        terms.cm_alpha += multhopp_cm_alpha(body, slope, covered, ref.area, ref.chord)
        terms.cn_beta += raymer_cn_beta(body, volume, ref.area, ref.span)
        terms.cy_beta += datcom_cy_beta(body, ref.area)
        terms.sources.append(f"{body.name}: Multhopp Cm_alpha on {how}; Raymer 16.50 Cn_beta; DATCOM 5.2.1.1 CY_beta")
    return terms


def aircraft_model(ac: LoadedAircraft, state, method: str | None = None, compressibility: str | None = None,
                   condition: Condition | None = None, base=None) -> AircraftModel:
    """The complete model at a flight state (components.atmosphere FlightState); `condition` is where
    the body upwash is sampled (default the configured alpha)."""
    from .analyze import lifting_line_of, vlm_system

    fidelity = ac.config.fidelity
    method = method or fidelity.aero.method
    condition = condition or Condition(alpha=ac.si.flight.alpha)
    if base is None:
        if method == "lifting_line":
            from components.lifting_line.model import LiftingLineModel

            line = lifting_line_of(ac, state)[0]
            line.dynamic_pressure_ratio = np.where(
                np.isin(line.st.surface, [k for k, r in enumerate(line.st.roles) if r == "htail"]),
                fidelity.semi_empirical.tail_dynamic_pressure_ratio, 1.0)
            base = LiftingLineModel(line)
        else:
            from components.vlm.model import VLMModel

            system = vlm_system(ac, state.mach, compressibility or fidelity.aero.compressibility)
            profile = strip_profile_of(ac, system, state) if fidelity.drag.profile == "section_polars" else None
            base = VLMModel(system, profile)
    bodies = body_terms(ac, base, condition) if method == "lifting_line" or fidelity.aero.bodies == "none" else None
    areas, macs = surface_planforms(ac)
    built = buildup_of(ac, covered_surfaces(ac, method))
    parts = [] if built is None else built.parts(state.speed, state.kinematic_viscosity, state.mach, areas, macs)
    return AircraftModel(base, parts, ac.si.reference.area, state.mach, bodies, built, areas, macs)


def covered_surfaces(ac: LoadedAircraft, method: str) -> set[str]:
    """Surfaces whose profile drag the aero model gives itself, from their section polars: the lifting
    line's, and the lattice's with fidelity.drag.profile section_polars."""
    own = method == "lifting_line" or ac.config.fidelity.drag.profile == "section_polars"
    return {n for n, s in ac.surfaces.items() if s.role in LIFTING_LINE_ROLES} if own else set()


def strip_profile_of(ac: LoadedAircraft, system, state):
    """The lattice's strip profile drag (components.vlm.profile) from the lifting line's section polars of
    the same surfaces (tables, or the airfoil stage's with fidelity.airfoil viscous_panel)."""
    from components.airfoil.sections import viscous_panel_source
    from components.lifting_line import build_stations
    from components.vlm.profile import ProfileDragError, StripProfile

    fidelity = ac.config.fidelity
    source = None
    if fidelity.airfoil.method == "viscous_panel":
        source = viscous_panel_source(state.speed, state.kinematic_viscosity, state.mach, fidelity.airfoil.post_stall)
    stations, _ = build_stations(ac.surfaces, polar_source=source)
    lat = system.lattice
    names = [n for n in lat.surfaces if n in stations.names]
    order = np.concatenate([np.flatnonzero(stations.surface == stations.names.index(n)) for n in names])
    strips = np.flatnonzero(np.isin(lat.strip_surface, [lat.surfaces.index(n) for n in names]))
    if len(strips) != len(order) or not np.allclose(lat.strip_centre[strips, 1], stations.cp[order, 1], atol=1e-6):
        raise ProfileDragError("the lattice's strips and the section stations do not line up (refined mesh?)")
    polars = [stations.polars[i] for i in order]
    reynolds = state.speed * stations.chord[order] / state.kinematic_viscosity
    return StripProfile(lat, system.reference, polars, reynolds, names)
