"""The design structure matrix: which disciplines run, at which fidelity, in what order, and the
OpenMDAO group they make for a configuration.

Each discipline has one builder per method (its `fidelity.<discipline>.method`); a discipline
whose method is not built yet is *absent*: it is listed as such and adds nothing to the group (no
placeholder returns numbers). Stages that run outside the OpenMDAO group (the time simulation) and
coupled blocks with their own solver (the trim loop) have their place in the same table.

The matrix that `mdao dsm` prints is *derived from the built OpenMDAO model*: rows are the group's
disciplines, and a coupling is an output of one discipline that is connected to an input of another,
read from the model after setup. The N2 page is drawn by OpenMDAO from the same model, so the two
cannot disagree. Each discipline also declares what it consumes and produces (`Discipline.declares`,
in vocabulary names); a test checks, for every configuration, that the declared couplings are
exactly the model's.

Builders live here, in the workflow layer: they translate the validated configuration into the
plain options of each discipline's OpenMDAO wrapper, so no discipline ever sees the configuration.
"""
from __future__ import annotations

import dataclasses
from collections import defaultdict
from dataclasses import dataclass, field
from typing import Callable, Optional

import openmdao.api as om

from .config.loader import LoadedAircraft
from .inputs import flight_state_of, reference_of, with_section_lift_slopes, x_cg_of  # noqa: F401 (re-exported)
from .config.schema import Fidelity


@dataclass(frozen=True)
class Method:
    """One fidelity of a discipline: a builder (PointContext -> OpenMDAO system), or None if not built."""

    builder: Optional[Callable[["PointContext"], om.System]]
    status: str  # what it is, or which issue builds it


@dataclass(frozen=True)
class Discipline:
    name: str
    purpose: str
    methods: dict[str, Method]
    # (ctx) -> (inputs consumed, outputs produced) in vocabulary names: the declared couplings
    declares: Callable[["PointContext"], tuple[set, set]]
    fidelity_key: Optional[str] = None  # block of `fidelity:` that chooses the method
    applies: Callable[["PointContext"], bool] = lambda ctx: True
    placement: str = "group"  # group | outside (runs after the group, e.g. time simulation)
    block: Optional[str] = None  # coupled block it belongs to (solved together with a solver)


@dataclass
class PointContext:
    """What the builders of one analysis point need: the aircraft, the fidelity, the point's Mach, and
    objects shared between the point's components (the lattice cache, the lifting line)."""

    aircraft: LoadedAircraft
    fidelity: Fidelity
    mach: float
    shared: dict = field(default_factory=dict)

    @property
    def aero(self) -> str:
        return self.fidelity.aero.method

    @property
    def surfaces(self) -> dict:
        return self.aircraft.surfaces

    def lifting_line_surfaces(self) -> list[str]:
        from components.lifting_line.stations import LIFTING_ROLES

        return [n for n, s in self.surfaces.items() if s.role in LIFTING_ROLES]

    def controls(self) -> list[str]:
        return sorted({c.name for s in self.surfaces.values() for c in s.controls})


# ----------------------------------------------------------------------------- builders


def _build_flight(ctx: PointContext) -> om.System:
    from components.atmosphere.component import FlightConditionComp

    return FlightConditionComp(mode="altitude" if ctx.aircraft.si.flight.altitude is not None else "speed_density")


def _build_geometry(ctx: PointContext) -> om.System:
    from components.geometry.group import GeometryComp

    return GeometryComp(surfaces=ctx.surfaces, splines=ctx.aircraft.splines)


def _build_airfoil(ctx: PointContext) -> om.System:
    from components.airfoil.component import AirfoilStageComp

    airfoil = ctx.fidelity.airfoil
    names = ctx.lifting_line_surfaces()
    return AirfoilStageComp(surfaces={n: ctx.surfaces[n] for n in names}, method=airfoil.method,
                            post_stall=airfoil.post_stall)


def lattice_cache(ctx: PointContext):
    """The point's factorised-lattice cache (shared by its aero and stability components)."""
    if "lattice" not in ctx.shared:
        from components.geometry.aircraft import aircraft_distributions, aircraft_meshes
        from components.vlm.component import LatticeCache

        ac, aero = ctx.aircraft, ctx.fidelity.aero
        meshes = aircraft_meshes(ac.surfaces, distributions=aircraft_distributions(ac.surfaces))
        # section lift slopes at the point's Mach, frozen in the partials (they follow no design variable)
        meshes = with_section_lift_slopes(ac, meshes, ctx.mach, aero.section_lift_slope)
        plates = aircraft_meshes({}, ac.si.bodies, aero.bodies)
        ctx.shared["lattice"] = LatticeCache(meshes, plates, reference_of(ac), aero.compressibility, aero.trailing_legs)
    return ctx.shared["lattice"]


def line_source(ctx: PointContext):
    """The point's lifting line and the inputs it reads (shared by its aero and stability components)."""
    if "line" not in ctx.shared:
        from components.lifting_line import LiftingLine, build_stations
        from components.lifting_line.component import LineSource
        from components.lifting_line.polars import LinearPolar

        ac = ctx.aircraft
        # Only the stations' geometry is taken here: the component replaces these stand-in polars with
        # the airfoil stage's (airfoil:section_polars) before every solve, so they never give a number.
        stations, _ = build_stations(ac.surfaces, polar_override=LinearPolar())
        f = flight_state_of(ac, ctx.mach)
        line = LiftingLine(stations, reference_of(ac), f.kinematic_viscosity, f.speed, ctx.fidelity.aero.control_point)
        twists = {name: ac.surfaces[name].twist for name in line.st.names}
        splines = {name: specs["twist"] for name, specs in ac.splines.items() if "twist" in specs}
        ctx.shared["line"] = LineSource(line, twists, airfoil_stage=True, twist_splines=splines)
    return ctx.shared["line"]


def _build_vlm(ctx: PointContext) -> om.System:
    from components.vlm.component import VLMComp

    return VLMComp(lattice=lattice_cache(ctx))


def _build_lifting_line(ctx: PointContext) -> om.System:
    from components.lifting_line.component import LiftingLineComp

    return LiftingLineComp(source=line_source(ctx), span_loads=ctx.fidelity.loads.method == "spanwise")


def drag_parts(ctx: PointContext) -> tuple[str, ...]:
    """The drag parts the point's built stages produce, summed into aero:CD."""
    parts = ("aero:CDi",) if ctx.aero == "vlm" else ("aero:CDi", "aero:CDp")
    if buildup_of_point(ctx) is not None:
        from components.semi_empirical.component import OUTPUTS

        parts += tuple(f"aero:{k}" for k in OUTPUTS)
    return parts


def buildup_of_point(ctx: PointContext):
    """The point's drag build-up kernel (fidelity.drag), or None."""
    if "buildup" not in ctx.shared:
        from .studies.aircraft import buildup_of, covered_surfaces

        ctx.shared["buildup"] = (buildup_of(ctx.aircraft, covered_surfaces(ctx.aircraft, ctx.aero))
                                 if ctx.fidelity.drag.method == "buildup" else None)
    return ctx.shared["buildup"]


def _build_buildup(ctx: PointContext) -> om.System:
    from components.semi_empirical.component import DragBuildupComp

    from .studies.aircraft import surface_planforms

    areas, macs = surface_planforms(ctx.aircraft)
    return DragBuildupComp(buildup=buildup_of_point(ctx), areas=areas, macs=macs)


def _build_drag_total(ctx: PointContext) -> om.System:
    from components.aero.component import DragTotalComp

    return DragTotalComp(parts=drag_parts(ctx))


def _build_loads(ctx: PointContext) -> om.System:
    from components.aero.component import LoadsComp

    ref = reference_of(ctx.aircraft)
    totals = LoadsComp(area=float(ref.area), chord=float(ref.chord), span=float(ref.span),
                       bodies=body_terms_of_point(ctx) is not None)
    if ctx.fidelity.loads.method == "totals" or ctx.aero != "vlm":
        return totals  # the lifting line gives its station loads itself (LiftingLineComp span_loads)
    from components.vlm.component import SpanLoadsComp

    group = om.Group()
    group.add_subsystem("totals", totals, promotes=["*"])
    group.add_subsystem("span", SpanLoadsComp(lattice=lattice_cache(ctx)), promotes=["*"])
    return group


def _build_stability(ctx: PointContext) -> om.System:
    from components.stability.component import StabilityComp

    source = lattice_cache(ctx) if ctx.aero == "vlm" else line_source(ctx)
    return StabilityComp(source=source, x_cg=x_cg_of(ctx.aircraft), body_terms=body_terms_of_point(ctx))


# ----------------------------------------------------------------------------- declared couplings


def _flight_io(ctx):
    altitude = ctx.aircraft.si.flight.altitude is not None
    inputs = {"flight:mach"} | ({"flight:altitude"} if altitude else {"flight:speed", "flight:density"})
    outputs = {"flight:dynamic_pressure", "flight:kinematic_viscosity"}
    return inputs, outputs | ({"flight:speed", "flight:density"} if altitude else set())


def _geometry_io(ctx):
    outputs = set()
    for s in ctx.surfaces:
        outputs |= {f"{s}:{v}" for v in ("mesh", "incidence", "sections_le", "area", "aspect_ratio", "mac",
                                         "projected_span")}
    return set(), outputs  # its inputs are design variables (no discipline produces them)


def _airfoil_io(ctx):
    return {"flight:speed", "flight:kinematic_viscosity", "flight:mach"}, {"airfoil:section_polars"}


def _aero_inputs(ctx) -> set:
    if ctx.aero == "vlm":
        names = {f"{s}:{v}" for s in ctx.surfaces for v in ("mesh", "incidence")}
        names |= {f"flight:{k}" for k in ("alpha", "beta", "mach", "p_hat", "q_hat", "r_hat")}
        return names | {f"control:{c}" for c in ctx.controls()}
    names = {f"{s}:twist" for s in ctx.lifting_line_surfaces()}
    names |= {f"control:{c.name}" for s in ctx.lifting_line_surfaces() for c in ctx.surfaces[s].controls}
    return names | {"flight:alpha", "flight:beta", "flight:speed", "flight:kinematic_viscosity",
                    "airfoil:section_polars", "flight:p_hat", "flight:q_hat", "flight:r_hat"}


def _aero_io(ctx):
    outputs = {f"aero:{k}" for k in ("CL", "CDi", "CY", "Cl", "Cm", "Cn")}
    if ctx.aero == "vlm":
        outputs |= {f"aero:{k}" for k in ("CX", "CZ", "Cl_b", "Cm_b", "Cn_b")}
        outputs |= {f"aero:CL_{s}" for s in lattice_cache(ctx).surfaces}
    else:
        outputs.add("aero:CDp")
        if ctx.fidelity.loads.method == "spanwise":  # the station loads, from the line itself
            outputs |= {f"{n}:strip_{k}" for n in line_source(ctx).names for k in ("force", "moment", "point")}
            return _aero_inputs(ctx) | {"flight:dynamic_pressure"}, outputs
    return _aero_inputs(ctx), outputs


def _buildup_io(ctx):
    from components.semi_empirical.component import OUTPUTS

    b = buildup_of_point(ctx)
    names = sorted({s.name for s in (*b.surfaces, *b.wave_surfaces)})
    inputs = {"flight:speed", "flight:kinematic_viscosity", "flight:mach", "aero:CL"}
    inputs |= {f"{n}:{v}" for n in names for v in ("area", "mac")}
    return inputs, {f"aero:{k}" for k in OUTPUTS}


def _drag_io(ctx):
    return {"aero:CL"} | set(drag_parts(ctx)), {"aero:CD", "aero:L_over_D"}


def _loads_io(ctx):
    from components.aero.component import LOADS

    inputs = {"flight:dynamic_pressure"} | {c for _, c, _, _ in LOADS}
    if body_terms_of_point(ctx) is not None:
        inputs |= {b for *_, b in LOADS if b}
    outputs = {o for o, *_ in LOADS} | {f"aero:reference_{k}" for k in ("area", "chord", "span")}
    if ctx.fidelity.loads.method == "spanwise" and ctx.aero == "vlm":  # SpanLoadsComp reads what the lattice reads
        inputs |= _aero_inputs(ctx)
        outputs |= {f"{n}:strip_{k}" for n in lattice_cache(ctx).names for k in ("force", "moment", "point")}
    return inputs, outputs


def _stability_io(ctx):
    from components.stability.component import OUTPUTS

    return _aero_inputs(ctx), set(OUTPUTS)


def body_terms_of_point(ctx: PointContext):
    """The point's body terms (fidelity.semi_empirical), or None where the aero model holds its bodies."""
    if "body_terms" not in ctx.shared:
        terms = None
        ac = ctx.aircraft
        if (ctx.fidelity.semi_empirical.method == "standard" and ac.si.bodies
                and (ctx.aero == "lifting_line" or ctx.fidelity.aero.bodies == "none")):
            from components.aero.interface import Condition

            from .studies.aircraft import body_terms

            base = None
            if ctx.aero == "lifting_line":
                from components.lifting_line.model import LiftingLineModel
                from components.lifting_line.solver import LiftingLineError

                from .studies.analyze import lifting_line_of

                try:
                    line = lifting_line_of(with_fidelity(ac, ctx.fidelity), flight_state_of(ac, ctx.mach))[0]
                except LiftingLineError:
                    # sections whose polars only the airfoil stage computes, at run time: the body's
                    # upwash from the point's own line, on its 2 pi stand-in sections (attached flow)
                    line = line_source(ctx).line
                base = LiftingLineModel(line)
            terms = body_terms(with_fidelity(ac, ctx.fidelity), base, Condition(alpha=ac.si.flight.alpha))
        ctx.shared["body_terms"] = terms
    return ctx.shared["body_terms"]


def _build_body_terms(ctx: PointContext) -> om.System:
    from components.semi_empirical.component import BodyTermsComp

    return BodyTermsComp(terms=body_terms_of_point(ctx))


def _body_io(ctx):
    from components.semi_empirical.component import BODY_OUTPUTS

    return {"flight:alpha", "flight:beta", "aero:Cm"}, {f"aero:{k}" for k in BODY_OUTPUTS} | {"aero:Cm_aircraft"}


def _trim_io(ctx):
    from .studies.performance import pitch_control

    inputs = {"aero:CL", "aero:Cm", "flight:dynamic_pressure", "mass:weight", "trim:Cm_target"}
    if body_terms_of_point(ctx) is not None:
        inputs.add("aero:Cm_body")
    return (inputs,
            {"flight:alpha", f"control:{pitch_control(ctx.aircraft)}", "trim:CL_required", "trim:Cm"})


def _build_trim(ctx: PointContext) -> om.System:
    from components.performance.component import trim_group

    from .studies.performance import G0, pitch_control

    ac = ctx.aircraft
    if ac.si.mass is None:
        raise ValueError(f"{ac.path}: mass: fidelity.trim balance needs the configuration's mass")
    return trim_group(pitch_control(ac), ac.si.reference.area, ac.si.mass.mass * G0, ac.si.flight.alpha,
                      bodies=body_terms_of_point(ctx) is not None)


def _nothing(ctx):
    return set(), set()


DISCIPLINES: tuple[Discipline, ...] = (
    Discipline("flight", "flight condition: ISA atmosphere, speed, dynamic pressure, viscosity",
               {"isa": Method(_build_flight, "ISA 1976, analytic partials")}, _flight_io),
    Discipline("geometry", "planform design variables -> sections, lattice meshes, derived planform; members "
               "follow hosts", {"sections": Method(_build_geometry, "complex-step partials through the kernel")},
               _geometry_io),
    Discipline("airfoil", "section polars over alpha and Re for the lifting line, extended past stall",
               {"table": Method(_build_airfoil, "the sections' configured polar tables"),
                "viscous_panel": Method(_build_airfoil, "viscous panel code (mdao polar), disk-cached tables at "
                                                        "the point's Reynolds numbers; optional post-stall vortex")},
               _airfoil_io, fidelity_key="airfoil", applies=lambda ctx: ctx.aero == "lifting_line"),
    Discipline("aero", "lifting-surface forces and moments",
               {"vlm": Method(_build_vlm, "vortex lattice, Prandtl-Glauert-Goethert, adjoint partials"),
                "lifting_line": Method(_build_lifting_line, "nonlinear lifting line (NLWING), complex-step partials")},
               _aero_io, fidelity_key="aero"),
    Discipline("drag_buildup", "parasite drag of bodies and of surfaces without section polars, and wave drag",
               {"none": Method(None, "not in the model: CD is the lifting surfaces' own drag"),
                "buildup": Method(_build_buildup, "Raymer friction (Prandtl-Schlichting transition), form factors, "
                                                  "interference; Korn-Mason-Lock wave drag; complex-step partials")},
               _buildup_io, fidelity_key="drag"),
    Discipline("semi_empirical", "body pitch (Multhopp), yaw (Raymer) and side force (DATCOM) where the aero model "
               "has no bodies",
               {"none": Method(None, "off"),
                "standard": Method(_build_body_terms, "linear in alpha and beta, derivatives from the model's own "
                                                      "upwash at the configured alpha; analytic partials. The trim "
                                                      "balances aero:Cm + aero:Cm_body; the stability stage adds "
                                                      "them to its stab:*")},
               _body_io, fidelity_key="semi_empirical", applies=lambda ctx: body_terms_of_point(ctx) is not None),
    Discipline("drag", "total drag: the sum of the drag parts the built stages give, and L/D",
               {"sum": Method(_build_drag_total, "analytic partials")}, _drag_io),
    Discipline("loads", "dimensional forces and moments, the reference quantities and each surface's spanwise "
               "loads, for a larger framework",
               {"totals": Method(_build_loads, "q S C and q S l C, analytic partials"),
                "spanwise": Method(_build_loads, "the totals, and each surface's strip forces and moments (lattice: "
                                                 "mesh partials by central differences; lifting line: its stations, "
                                                 "from the aero stage)")}, _loads_io,
               fidelity_key="loads"),
    Discipline("stability", "static stability derivatives, neutral point, static margin",
               {"none": Method(None, "not in the model (fidelity.stability.method derivatives adds it; "
                                     "`mdao stability` gives the full derivative set)"),
                "derivatives": Method(_build_stability, "CLa, Cma, CYb, Clb, Cnb, Xnp, static margin of the "
                                                        "aero model; partials from its exact sensitivities")},
               _stability_io, fidelity_key="stability"),
    Discipline("trim", "alpha and pitch control for lift = weight and Cm = 0 (a coupled block with its solver)",
               {"none": Method(None, "not in the model (flight:alpha and the controls are inputs; a study may trim "
                                     "with constraints, or fidelity.trim.method balance adds it)"),
                "balance": Method(_build_trim, "two balances around the aero stage, Newton solve of the group, "
                                               "analytic partials")}, _trim_io, fidelity_key="trim", block="trim"),
    Discipline("simulation", "6-DOF time simulation of the trimmed aircraft",
               {"six_dof": Method(None, "mdao simulate flies DAVE-ML vehicles, this configuration among them: a "
                                        "simulation file's `vehicle: {aircraft: aircraft.yaml}` builds its deck "
                                        "(mdao deck) from these stages")}, _nothing,
               placement="outside"),
)

AIRCRAFT_LEVEL = ("geometry",)  # shared by every analysis point of a study


@dataclass(frozen=True)
class Row:
    discipline: Discipline
    choice: str
    method: Method

    @property
    def built(self) -> bool:
        return self.method.builder is not None

    @property
    def name(self) -> str:
        return self.discipline.name


def fidelity_of(ac: LoadedAircraft, override: Optional[dict] = None) -> Fidelity:
    """The configuration's fidelity with overrides: {"aero": "lifting_line"} (a method) or
    {"aero": {"method": "vlm", "compressibility": "none"}} (block fields); None values are ignored."""
    fid = ac.config.fidelity
    for key, value in (override or {}).items():
        if value is None:
            continue
        if key not in Fidelity.model_fields:
            raise ValueError(f"fidelity override '{key}' is not one of {', '.join(Fidelity.model_fields)}")
        block = getattr(fid, key)
        changes = {"method": value} if isinstance(value, str) else dict(value)
        fid = fid.model_copy(update={key: block.model_validate({**block.model_dump(), **changes})})
    return fid


def context_of(ac: LoadedAircraft, override: Optional[dict] = None, mach: Optional[float] = None) -> PointContext:
    return PointContext(ac, fidelity_of(ac, override), ac.si.flight.mach if mach is None else mach)


def rows_for(ctx: PointContext) -> list[Row]:
    """The disciplines that apply to this configuration, in execution order, with their chosen method."""
    rows = []
    for d in DISCIPLINES:
        if not d.applies(ctx):
            continue
        choice = getattr(ctx.fidelity, d.fidelity_key).method if d.fidelity_key else next(iter(d.methods))
        rows.append(Row(d, choice, d.methods[choice]))
    return rows


def _add(group: om.Group, row: Row, ctx: PointContext):
    group.add_subsystem(row.name, row.method.builder(ctx), promotes=["*"])


def populate_group(group: om.Group, ac: LoadedAircraft, fidelity: Optional[dict] = None) -> om.Group:
    """Add the configuration's built disciplines to `group` (call from a Group's setup): one analysis
    point at the configuration's flight condition, every variable promoted."""
    ctx = context_of(ac, fidelity)
    rows = [r for r in rows_for(ctx) if r.built and r.discipline.placement == "group"]
    _add_rows(group, rows, ctx)
    set_flight_defaults(group, ac, ctx.mach, trimmed=any(r.discipline.block == "trim" for r in rows))
    return group


BLOCK_SUFFIX = "_block"
TRIM_LOOP = ("aero", "semi_empirical", "trim")  # the disciplines the trim block solves together


def _add_rows(group: om.Group, rows: list[Row], ctx: PointContext) -> None:
    """Add the rows in order; with the trim built, the aero stage and the trim balances go into one
    subgroup `trim_block` with its own Newton solver (the loop alpha, control -> CL, Cm -> alpha, control;
    the airfoil stage's discrete polars stay outside it, as Newton requires)."""
    trimmed = any(r.discipline.block == "trim" for r in rows)
    block = None
    for row in rows:
        if trimmed and row.name in TRIM_LOOP:
            if block is None:
                block = group.add_subsystem("trim" + BLOCK_SUFFIX, om.Group(), promotes=["*"])
                newton = om.NewtonSolver(solve_subsystems=False, maxiter=30, atol=1e-10, rtol=1e-12, iprint=-1,
                                         err_on_non_converge=True)
                newton.linesearch = om.ArmijoGoldsteinLS(maxiter=5, iprint=-1)
                block.nonlinear_solver = newton
                block.linear_solver = om.DirectSolver()
            _add(block, row, ctx)
        else:
            _add(group, row, ctx)


def build_group(ac: LoadedAircraft, fidelity: Optional[dict] = None) -> om.Group:
    """The OpenMDAO group of a configuration: every built discipline, promoted names, in DSM order."""
    return populate_group(om.Group(), ac, fidelity)


def point_group(ac: LoadedAircraft, fidelity: Optional[dict], mach: float) -> om.Group:
    """The disciplines of one analysis point (all but the aircraft-level geometry), for multipoint studies."""
    ctx = context_of(ac, fidelity, mach)
    group = om.Group()
    rows = [r for r in rows_for(ctx) if r.built and r.discipline.placement == "group" and r.name not in AIRCRAFT_LEVEL]
    _add_rows(group, rows, ctx)
    set_flight_defaults(group, ac, mach, trimmed=any(r.discipline.block == "trim" for r in rows))
    return group


def set_flight_defaults(group: om.Group, ac: LoadedAircraft, mach: float, trimmed: bool = False):
    """The flight condition of the YAML as the group's input defaults (SI); a trimmed group finds alpha."""
    f = ac.si.flight
    group.set_input_defaults("flight:mach", mach)
    if not trimmed:
        group.set_input_defaults("flight:alpha", f.alpha, units="deg")
    group.set_input_defaults("flight:beta", f.beta, units="deg")
    if f.altitude is not None:
        group.set_input_defaults("flight:altitude", f.altitude, units="m")
    else:
        group.set_input_defaults("flight:speed", f.speed, units="m/s")
        group.set_input_defaults("flight:density", f.density, units="kg/m**3")


# ----------------------------------------------------------------------------- the matrix, from the model


@dataclass
class Matrix:
    """The design structure matrix of a built model."""

    aircraft: LoadedAircraft
    rows: list[Row]  # every applicable discipline, built or not
    couplings: dict  # (producer, consumer) -> sorted promoted names
    free_inputs: dict  # discipline -> promoted inputs no discipline produces (design variables, flight state)

    @property
    def in_group(self) -> list[Row]:
        return [r for r in self.rows if r.built and r.discipline.placement == "group"]


def model_couplings(prob: om.Problem) -> tuple[dict, dict]:
    """From a set-up problem: (producer, consumer) -> promoted names connected between two top-level
    subsystems, and subsystem -> its promoted inputs fed by no subsystem (auto-IVC)."""
    model = prob.model

    def discipline(abs_name: str) -> str:  # a coupled block's members are rows of their own
        parts = abs_name.split(".")
        return parts[1] if parts[0].endswith(BLOCK_SUFFIX) else parts[0]

    producer_of, consumers = {}, defaultdict(set)
    for abs_name, m in model.get_io_metadata(iotypes="output", return_rel_names=False).items():
        producer_of[m["prom_name"]] = discipline(abs_name)
    for abs_name, m in model.get_io_metadata(iotypes="input", return_rel_names=False).items():
        consumers[m["prom_name"]].add(discipline(abs_name))
    couplings, free = defaultdict(set), defaultdict(set)
    for name, users in consumers.items():
        for user in users:
            src = producer_of.get(name)
            if src is None or src.startswith("_auto_ivc"):
                free[user].add(name)
            elif src != user:
                couplings[(src, user)].add(name)
    return ({k: sorted(v) for k, v in couplings.items()}, {k: sorted(v) for k, v in free.items()})


def declared_couplings(ctx: PointContext, rows: list[Row]) -> dict:
    """(producer, consumer) -> names, from the disciplines' declarations, for the built group rows."""
    io = {r.name: r.discipline.declares(ctx) for r in rows}
    out = {}
    for a in rows:
        for b in rows:
            if a is not b:
                shared = io[a.name][1] & io[b.name][0]
                if shared:
                    out[(a.name, b.name)] = sorted(shared)
    return out


def matrix_of(ac: LoadedAircraft, override: Optional[dict] = None, comm=None) -> tuple[Matrix, om.Problem]:
    """Build and set up the configuration's model, and read its matrix from it (comm: the problem's MPI
    communicator, e.g. COMM_SELF when one rank alone builds it)."""
    prob = om.Problem(build_group(ac, override), reports=False, comm=comm)
    prob.setup()
    couplings, free = model_couplings(prob)
    return Matrix(ac, rows_for(context_of(ac, override)), couplings, free), prob


def matrix_text(matrix: Matrix) -> str:
    """The DSM as text: disciplines on the diagonal, x where the row's outputs feed the column."""
    ac, group = matrix.aircraft, matrix.in_group
    index = {r.name: i for i, r in enumerate(group)}
    width = max(len(r.name) for r in group) + 4
    lines = [f"Design structure matrix: {ac.name} ({ac.path}), read from the OpenMDAO model",
             "row feeds column; x = coupled", "", " " * width + "".join(f"{i + 1:>4}" for i in range(len(group)))]
    for i, r in enumerate(group):
        cells = "".join(f"{('#' if i == j else ('x' if (r.name, c.name) in matrix.couplings else '.')):>4}"
                        for j, c in enumerate(group))
        lines.append(f"{i + 1:>2} {r.name:<{width - 3}}{cells}")
    lines.append("")
    for r in matrix.rows:
        where = f"{index[r.name] + 1:>2}" if r.name in index else " -"
        if not r.built:
            state = "ABSENT"
        elif r.discipline.placement == "outside":
            state = "outside the group"
        else:
            state = "built"
        block = f", coupled block '{r.discipline.block}'" if r.discipline.block else ""
        lines.append(f"{where} {r.name}: {r.choice} [{state}{block}] - {r.method.status}")
        lines.append(f"   {r.discipline.purpose}")
    lines += ["", "couplings (from the model's connections):"]
    for (a, b), names in sorted(matrix.couplings.items(), key=lambda kv: (index[kv[0][0]], index[kv[0][1]])):
        lines.append(f"  {a} -> {b}: {', '.join(names)}")
    lines += ["", "inputs no discipline produces (design variables and flight state):"]
    for r in group:
        names = matrix.free_inputs.get(r.name, [])
        if names:
            shown = ", ".join(names[:8]) + (f", ... ({len(names)} in all)" if len(names) > 8 else "")
            lines.append(f"  {r.name}: {shown}")
    return "\n".join(lines)


def with_fidelity(ac: LoadedAircraft, fidelity: Fidelity) -> LoadedAircraft:
    """The same aircraft with another fidelity block."""
    return dataclasses.replace(ac, config=ac.config.model_copy(update={"fidelity": fidelity}))


def with_splines(ac: LoadedAircraft, splines: dict) -> LoadedAircraft:
    """The same aircraft with B-spline design inputs: {surface: {"twist" | "chord": SplineSpec}}
    (components.geometry.bspline). The group then takes <surface>:twist_cp and <surface>:chord_cp,
    changes added to the configuration's twist and chords (all zero: the configuration as written)."""
    for name, specs in splines.items():
        if name not in ac.surfaces:
            raise ValueError(f"B-spline on '{name}': no such surface ({', '.join(ac.surfaces)})")
        unknown = set(specs) - {"twist", "chord"}
        if unknown:
            raise ValueError(f"B-spline on '{name}': {', '.join(sorted(unknown))} is not twist or chord")
    return dataclasses.replace(ac, splines={**ac.splines, **splines})
