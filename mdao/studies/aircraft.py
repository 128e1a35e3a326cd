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
from components.semi_empirical.drag import body_drag, body_shape, surface_drag
from components.semi_empirical.model import AircraftModel, BodyTerms, WaveStrips

from ..config.loader import LoadedAircraft
from ..dsm import reference_of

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


def surface_strips(ac: LoadedAircraft):
    """Per surface: (stations, thickness, c/4 sweep in rad, exposed mask)."""
    out = {}
    for name, surf in ac.surfaces.items():
        st = lifting_line_stations(surf)
        d = st.right_edge - st.left_edge
        sweep = np.arctan2(np.abs(d[:, 0]), np.hypot(d[:, 1], d[:, 2]))
        out[name] = (st, _station_thickness(surf, st), sweep, ~_inside_bodies(st.quarter_chord, ac.si.bodies))
    return out


def drag_parts(ac: LoadedAircraft, state, covered: set[str]) -> list:
    """Build-up of the bodies and of the surfaces not in `covered` (those with their own section drag)."""
    drag = ac.config.fidelity.drag
    if drag.method == "none":
        return []
    area = ac.si.reference.area
    speed, nu, mach = state.speed, state.kinematic_viscosity, state.mach
    parts = [body_drag(b, area, speed, nu, mach, drag.laminar_fraction.get(b.name, 0.0),
                       drag.interference.get(b.name)) for b in ac.si.bodies]
    for name, (st, tc, sweep, exposed) in surface_strips(ac).items():
        if name in covered or not np.any(exposed):
            continue
        parts.append(surface_drag(name, ac.surfaces[name].role, st.chord, st.width, tc, sweep, exposed, area, speed,
                                  nu, mach, drag.laminar_fraction.get(name, 0.0), drag.interference.get(name)))
    return parts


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


def wave_strips(ac: LoadedAircraft, base, method: str) -> WaveStrips | None:
    """Korn's wave drag on each lifting strip of the base (the lattice's strips, the line's stations)."""
    drag = ac.config.fidelity.drag
    if drag.method == "none" or drag.wave == "none":
        return None
    strips = surface_strips(ac)
    if method == "lifting_line":
        st = base.line.st
        tc = np.zeros(st.n)
        sweep = np.zeros(st.n)
        for k, name in enumerate(st.names):
            tc[st.surface == k] = strips[name][1]
            sweep[st.surface == k] = strips[name][2]

        def cl(condition):
            return base.solve(condition).cl
        return WaveStrips(tc, sweep, st.area, cl, drag.korn_kappa)
    lat = base.system.lattice
    mean = {name: (float(np.sum(t * s.chord * s.width) / np.sum(s.chord * s.width)),
                   float(np.sum(w * s.chord * s.width) / np.sum(s.chord * s.width)))
            for name, (s, t, w, _) in strips.items()}
    names = lat.surfaces
    lifting = np.array([names[k] in mean for k in lat.strip_surface])
    tc = np.array([mean[names[k]][0] if names[k] in mean else 0.0 for k in lat.strip_surface])
    sweep = np.array([mean[names[k]][1] if names[k] in mean else 0.0 for k in lat.strip_surface])
    area = np.where(lifting, lat.strip_chord * lat.strip_width, 0.0)

    def cl(condition):
        return np.nan_to_num(base.system.solve(condition).strips["cl"])
    return WaveStrips(tc, sweep, area, cl, drag.korn_kappa)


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

            base = VLMModel(vlm_system(ac, state.mach, compressibility or fidelity.aero.compressibility))
    if method == "lifting_line":
        covered = {n for n, s in ac.surfaces.items() if s.role in LIFTING_LINE_ROLES}
        bodies = body_terms(ac, base, condition)
    else:
        covered = set()
        bodies = body_terms(ac, base, condition) if fidelity.aero.bodies == "none" else None
    return AircraftModel(base, drag_parts(ac, state, covered), ac.si.reference.area, state.mach, bodies,
                         wave_strips(ac, base, method))
