"""One aerodynamic analysis of a configuration at one flight condition (the `mdao analyze` verb)."""
from __future__ import annotations

from dataclasses import dataclass


from components.atmosphere import flight_state
from components.geometry.aircraft import aircraft_meshes
from components.vlm import Condition, VLMResult, VLMSystem, build_lattice
from components.vlm.solver import MACH_WARN

from ..config.loader import LoadedAircraft
from ..inputs import reference_of, with_section_lift_slopes


@dataclass
class Analysis:
    aircraft: LoadedAircraft
    system: VLMSystem
    result: VLMResult
    fidelity: str
    flight: object  # FlightState
    skipped: list = None  # surfaces the lifting line leaves out (struts, juries, bodies)


def vlm_system(ac: LoadedAircraft, mach: float, compressibility: str, bodies: str | None = None,
               surfaces: list[str] | None = None, refinement: int = 1, trailing_legs: bool | None = None,
               section_lift_slope: str | None = None) -> VLMSystem:
    """The factorised lattice of a configuration (optionally a subset of its surfaces, a refined mesh,
    trailing-leg forces or section lift slopes other than fidelity.aero's)."""
    chosen = {k: v for k, v in ac.surfaces.items() if surfaces is None or k in surfaces}
    aero = ac.config.fidelity.aero
    meshes = aircraft_meshes(chosen, ac.si.bodies, bodies or aero.bodies, refinement=refinement)
    meshes = with_section_lift_slopes(ac, meshes, mach, section_lift_slope or aero.section_lift_slope, refinement)
    legs = aero.trailing_legs if trailing_legs is None else trailing_legs
    return VLMSystem(build_lattice(meshes), reference_of(ac), mach, compressibility, trailing_legs=legs)


def lifting_line_of(ac: LoadedAircraft, state):
    """The lifting line of a configuration's wing and tail surfaces at a flight state, with the section
    polars of its airfoil stage (fidelity.airfoil)."""
    from components.airfoil.sections import viscous_panel_source

    from ..report.progress import polar_progress
    from components.lifting_line import LiftingLine, build_stations

    fidelity = ac.config.fidelity
    source = None
    if fidelity.airfoil.method == "viscous_panel":
        source = viscous_panel_source(state.speed, state.kinematic_viscosity, state.mach, fidelity.airfoil.post_stall,
                                      progress=polar_progress())
    stations, skipped = build_stations(ac.surfaces, polar_source=source)
    return LiftingLine(stations, reference_of(ac), state.kinematic_viscosity, state.speed,
                       fidelity.aero.control_point), skipped


BUILDUP_PARTS = ("CD_friction", "CD_form", "CD_interference", "CD_wave")


def analyze(ac: LoadedAircraft, alpha: float | None = None, beta: float | None = None, mach: float | None = None,
            fidelity: str | None = None, compressibility: str | None = None, deflections=None) -> Analysis:
    f = ac.si.flight
    alpha = f.alpha if alpha is None else alpha
    beta = f.beta if beta is None else beta
    mach = f.mach if mach is None else mach
    fidelity = fidelity or ac.config.fidelity.aero.method
    compressibility = compressibility or ac.config.fidelity.aero.compressibility
    state = flight_state(mach, alpha, beta, altitude=f.altitude,
                         speed=None if f.altitude is not None else f.speed,
                         density=None if f.altitude is not None else f.density)
    if fidelity == "lifting_line":
        line, skipped = lifting_line_of(ac, state)
        result = line.solve(alpha, beta, deflections=deflections)
        add_buildup(ac, result.coefficients, state, fidelity)
        return Analysis(ac, line, result, "lifting_line", state, skipped)
    return lattice_analysis(ac, vlm_system(ac, mach, compressibility),
                            Condition(alpha=alpha, beta=beta, deflections=deflections or {}), state)


def lattice_analysis(ac: LoadedAircraft, system: VLMSystem, cond: Condition, state) -> Analysis:
    """One condition on an already factorised lattice, with the drag build-up at `state`."""
    result = system.solve(cond)
    add_buildup(ac, result.coefficients, state, "vlm")
    return Analysis(ac, system, result, "vlm", state)


def buildup_adder(ac: LoadedAircraft, method: str):
    """add(coefficients, state): the drag build-up's parts (fidelity.drag) added to a solve's coefficients
    and to its CD, as the group's drag-total stage sums them (the lifting-surface forces and moments are
    unchanged); the build-up is prepared once, for every solve a study adds it to."""
    from .aircraft import buildup_of, covered_surfaces, surface_planforms

    built = buildup_of(ac, covered_surfaces(ac, method))
    areas, macs = surface_planforms(ac)

    def add(coefficients: dict, state) -> None:
        if built is None:
            return
        parts = built.coefficients(state.speed, state.kinematic_viscosity, state.mach, coefficients["CL"], areas, macs)
        coefficients.update(parts)
        coefficients["CD"] = coefficients["CD"] + sum(parts.values())

    return add


def add_buildup(ac: LoadedAircraft, coefficients: dict, state, method: str) -> None:
    """buildup_adder for one solve."""
    buildup_adder(ac, method)(coefficients, state)


def summary(an: Analysis) -> dict:
    """The JSON object of `mdao analyze --json`."""
    if an.fidelity == "lifting_line":
        return lifting_line_summary(an)
    r, ac = an.result, an.aircraft
    out = {k: r.coefficients[k] for k in ("CL", "CD", "CDi", "CY", "Cl", "Cm", "Cn")}
    out.update({k: r.coefficients[k] for k in BUILDUP_PARTS if k in r.coefficients})
    out.update(
        aircraft=ac.name, fidelity=an.fidelity, compressibility=r.compressibility, mach=r.mach,
        alpha=r.condition.alpha, beta=r.condition.beta,
        dynamic_pressure_Pa=an.flight.dynamic_pressure, reynolds_per_ref_chord=an.flight.reynolds(ac.si.reference.chord),
        body_axes={k: r.coefficients[k] for k in ("CX", "CY", "CZ", "Cl_b", "Cm_b", "Cn_b")},
        CS=r.coefficients["CS"], CD_nearfield=r.coefficients["CD_nearfield"],
        surface_CL=r.surface_CL, panels=an.system.lattice.n_panels,
    )
    if r.mach > MACH_WARN:
        out["warning"] = f"Mach {r.mach:g} > {MACH_WARN}: linearised compressibility is outside its usual range"
    return out


def lifting_line_summary(an: Analysis) -> dict:
    r, ac = an.result, an.aircraft
    line = an.system
    out = {k: r.coefficients[k] for k in ("CL", "CD", "CDi", "CY", "Cl", "Cm", "Cn")}
    out.update({k: r.coefficients[k] for k in BUILDUP_PARTS if k in r.coefficients})
    out.update(
        aircraft=ac.name, fidelity="lifting_line", compressibility="none", mach=an.flight.mach,
        alpha=r.alpha, beta=r.beta, CDp=r.coefficients["CDp"], converged=r.converged, iterations=r.iterations,
        residual=r.residual, method=r.method, stations=line.st.n, surface_CL=r.surface_CL,
        stations_past_clmax=int(r.stalled.sum()), reynolds_outside_tables=r.reynolds_clipped,
        not_modelled=an.skipped or [],
        spanwise={"surface": [line.st.names[k] for k in line.st.surface], "y": line.st.cp[:, 1].tolist(),
                  "cl": r.cl.tolist(), "local_alpha_deg": r.local_alpha.tolist(), "past_clmax": r.stalled.tolist()},
        dynamic_pressure_Pa=an.flight.dynamic_pressure, reynolds_per_ref_chord=an.flight.reynolds(ac.si.reference.chord),
    )
    return out
