"""Typed schema of the aircraft and study YAML files.

The keys here are a contract that other stages and outside checks rely on: extend, never rename.
Lengths, masses and derived units are in the file's own `units` (m|ft, kg|slug); angles are in
degrees everywhere. Geometry axes: x aft, y right (starboard), z up, as in AVL and OpenVSP.

Field-level rules (types, signs, enumerations, unknown keys) live here; rules that need more than one
field (folding sections, strut ends meeting another surface, airfoil files) live in
`mdao.config.checks`, so that a file reports every problem at once.
"""
from __future__ import annotations

import re
from pathlib import Path
from typing import Annotated, Literal, Optional

from pydantic import AfterValidator, BaseModel, ConfigDict, Field, field_validator, model_validator

PositiveFloat = Annotated[float, Field(gt=0, allow_inf_nan=False)]
NonNegativeFloat = Annotated[float, Field(ge=0, allow_inf_nan=False)]
FiniteFloat = Annotated[float, Field(allow_inf_nan=False)]
Vector3 = Annotated[list[FiniteFloat], Field(min_length=3, max_length=3)]
# Physical ranges, in the file's units (m or ft, kg or slug): wide enough for any aircraft, narrow enough
# that a product or a square of them stays finite (a leading edge at 1e300 gave a span of inf and AR nan).
LENGTH_MAX = 1e5
Length = Annotated[float, Field(gt=0, le=LENGTH_MAX, allow_inf_nan=False)]
NonNegativeLength = Annotated[float, Field(ge=0, le=LENGTH_MAX, allow_inf_nan=False)]
Area = Annotated[float, Field(gt=0, le=LENGTH_MAX**2, allow_inf_nan=False)]
Point = Annotated[list[Annotated[float, Field(ge=-LENGTH_MAX, le=LENGTH_MAX, allow_inf_nan=False)]],
                  Field(min_length=3, max_length=3)]
MassValue = Annotated[float, Field(gt=0, le=1e9, allow_inf_nan=False)]
MomentOfInertia = Annotated[float, Field(gt=0, le=1e15, allow_inf_nan=False)]
SAFE_NAME = re.compile(r"[A-Za-z0-9][A-Za-z0-9_.+-]{0,63}")


def _safe_name(value: str) -> str:
    """A name that becomes part of file names (results/<name>, <name>.stab) and variable names
    (<surface>:twist): no path separators, no '..', nothing a shell or a path would read otherwise."""
    if not SAFE_NAME.fullmatch(value) or ".." in value:
        raise ValueError(f"'{value[:40]}' is not a usable name: 1 to 64 letters, digits, '_', '.', '+' or '-', "
                         "starting with a letter or digit (it becomes part of file and variable names)")
    return value


def _relative_folder(value: str) -> str:
    """A folder given relative to the study file, and staying below it: no absolute path, no '..'."""
    parts = Path(value).parts
    if Path(value).is_absolute() or ".." in parts or not parts:
        raise ValueError(f"'{value[:60]}' must be a folder relative to the study file, without '..'")
    return value


def _plain_file(value: str) -> str:
    """A file name with no folder part (it is placed in the results folder)."""
    if Path(value).name != value or value in ("", ".", "..") or not SAFE_NAME.fullmatch(value):
        raise ValueError(f"'{value[:60]}' must be a plain file name (letters, digits, '_', '.', '-'), no folder")
    return value


SafeName = Annotated[str, AfterValidator(_safe_name)]


class StrictModel(BaseModel):
    """Unknown keys are rejected. Numbers given as strings (`chordwise: '4'`) are coerced, as pydantic's
    lax mode does; anything else of the wrong type is refused."""

    model_config = ConfigDict(extra="forbid", strict=False, validate_default=True)


class Units(StrictModel):
    length: Literal["m", "ft"] = Field(description="Unit of every length in the file.")
    mass: Literal["kg", "slug"] = Field(description="Unit of every mass in the file.")


class Reference(StrictModel):
    area: Area = Field(description="Reference area S_ref, length^2.")
    chord: Length = Field(description="Reference chord c_ref (pitching moment, q), length.")
    span: Length = Field(description="Reference span b_ref (rolling/yawing moment, p, r), length.")
    cg: Point = Field(description="Moment reference point [x, y, z], geometry axes, length.")


class Section(StrictModel):
    le: Point = Field(description="Leading-edge point [x, y, z], geometry axes, length.")
    chord: Length = Field(description="Section chord, length.")
    twist: Annotated[float, Field(ge=-90, le=90, allow_inf_nan=False)] = Field(
        0.0, description="Incidence about the spanwise axis, deg, positive nose up.")
    airfoil: str = Field(
        "naca0012",
        description="NACA 4/5-digit designation (naca2412, naca23015), or a Selig/Lednicer coordinate "
        "file, or a polar-table CSV (alpha, cl[, cd, cm]); paths relative to the YAML file.",
    )
    polars: list["PolarRef"] = Field(
        default_factory=list,
        description="Section polar tables at one or more Reynolds numbers, for the lifting line.",
    )

    @model_validator(mode="after")
    def _distinct_reynolds(self):
        # the lifting line interpolates between tables in log Re: two tables at one Re divide by zero
        values = [p.re for p in self.polars]
        if len(set(values)) != len(values):
            raise ValueError(f"polars: two tables at one Reynolds number ({', '.join(f'{v:g}' for v in values)}); "
                             "each table needs its own Re")
        return self


class PolarRef(StrictModel):
    file: str = Field(min_length=1, description="Polar table CSV (columns alpha deg, cl, cd[, cm]), relative to the YAML file.")
    re: Annotated[float, Field(ge=1e3, le=1e10, allow_inf_nan=False)] = Field(description="Reynolds number of the table.")


class Panels(StrictModel):
    chordwise: int = Field(ge=1, description="Chordwise vortex panels (uniform in x/c).")
    spanwise: int = Field(ge=1, description="Spanwise strips on one half, over all segments.")
    spacing: Literal["cosine", "uniform"] = Field("cosine", description="Spanwise strip distribution.")


class Control(StrictModel):
    name: SafeName
    eta: Annotated[list[Annotated[float, Field(ge=0, le=1)]], Field(min_length=2, max_length=2)] = Field(
        description="[start, end] spanwise extent as fractions of the surface's (semi)span."
    )
    hinge: Annotated[float, Field(gt=0, lt=1)] = Field(description="Hinge line position x/c.")
    gain: Annotated[float, Field(ge=-10, le=10, allow_inf_nan=False)] = Field(
        1.0, description="Deflection per unit control variable, deg/deg (AVL gain).")
    sign_dup: Literal[-1, 1] = Field(
        1, description="Sign of the mirrored half's deflection (AVL SgnDup): -1 for ailerons, +1 for elevators."
    )

    @model_validator(mode="after")
    def _eta_ordered(self):
        if self.eta[1] <= self.eta[0]:
            raise ValueError(f"eta end {self.eta[1]} must be greater than eta start {self.eta[0]}")
        return self


FREE = "none"  # an attachment's surface, or a surface's whole attach list: the end(s) meet nothing


class Attachment(StrictModel):
    """An end of a strut or jury that lies on another surface and follows it when it changes; or, with
    `surface: none`, an end declared free (it need not meet anything, as AVL layouts leave gaps)."""

    end: Literal["root", "tip"] = Field(description="Which end of this member.")
    surface: str = Field(min_length=1, description="Name of the host surface, or none: this end is free.")
    eta: Optional[Annotated[float, Field(ge=0, le=1)]] = Field(
        None, description="Host station: fraction of the host's semispan length (y-z arclength of its leading "
        "edge); required with a host."
    )
    xc: Annotated[float, Field(ge=0, le=1)] = Field(
        0.0, description="Host chord fraction at which this member's leading edge meets the host."
    )

    @model_validator(mode="after")
    def _station_with_a_host(self):
        if self.surface != FREE and self.eta is None:
            raise ValueError(f"eta: the station on '{self.surface}' is required (or surface: {FREE} for a free end)")
        return self


class Surface(StrictModel):
    name: SafeName
    role: Literal["wing", "htail", "vtail", "canard", "strut", "jury", "fin", "plate"] = Field(
        description="plate: a flat lifting sheet standing in for a body or fairing (AVL's fuselage sheets); it lifts "
        "in the lattice, but has no section drag, no lifting-line stations and no wave drag.")
    symmetric: bool = Field(description="true: sections describe the right half (y >= 0), mirrored about y = 0.")
    sections: list[Section] = Field(min_length=2, description="Root to tip.")
    panels: Panels
    controls: list[Control] = Field(default_factory=list)
    component: Optional[SafeName] = Field(
        None, description="Surfaces naming one component are one lifting system to the lattice: each sees the "
        "others' vortices with its own core, without the junction rule's wider core across surfaces (AVL's "
        "COMPONENT; for a wing meeting a fuselage sheet end to end). Unset: the surface is its own component.")
    attach: list[Attachment] = Field(
        default_factory=list,
        description="Strut/jury ends that lie on another surface; the member follows its host. An item with "
        "`surface: none` declares that end free (it need meet nothing); `attach: none` frees both ends.",
    )

    @field_validator("attach", mode="before")
    @classmethod
    def _both_ends_free(cls, value):
        if value == FREE:
            return [{"end": "root", "surface": FREE}, {"end": "tip", "surface": FREE}]
        if value is None:
            raise ValueError(f"give a list of attachments, or {FREE} (both ends free)")
        return value

    @property
    def hosted(self) -> list[Attachment]:
        """The attachments that have a host (free ends left out)."""
        return [a for a in self.attach if a.surface != FREE]

    @property
    def free_ends(self) -> set[str]:
        """The ends declared free."""
        return {a.end for a in self.attach if a.surface == FREE}


class Body(StrictModel):
    name: SafeName
    role: Literal["fuselage", "pod", "nacelle"]
    length: Length
    max_diameter: Length
    nose_length: NonNegativeLength
    tail_length: NonNegativeLength
    position: Point = Field(description="Nose point [x, y, z], geometry axes, length.")
    symmetric: bool = Field(False, description="true: a mirrored twin at -y.")

    @model_validator(mode="after")
    def _nose_tail_fit(self):
        if self.length > 1000 * self.max_diameter:  # the slender-body terms divide by the diameter
            raise ValueError(f"length {self.length:g} is over 1000 times max_diameter {self.max_diameter:g}: "
                             "no fuselage, pod or nacelle is that slender")
        if self.nose_length + self.tail_length > self.length:
            raise ValueError(
                f"nose_length + tail_length = {self.nose_length + self.tail_length:g} exceeds length {self.length:g}"
            )
        return self


class Inertia(StrictModel):
    Ixx: MomentOfInertia
    Iyy: MomentOfInertia
    Izz: MomentOfInertia
    Ixz: FiniteFloat = 0.0

    @model_validator(mode="after")
    def _triangle(self):
        # Principal-axis triangle inequalities hold for any real mass distribution (body axes: Iyy is principal).
        if self.Ixx + self.Izz < self.Iyy or self.Ixx + self.Iyy < self.Izz or self.Iyy + self.Izz < self.Ixx:
            raise ValueError("moments of inertia violate the triangle inequality (Ixx + Iyy >= Izz etc.)")
        if self.Ixz**2 >= self.Ixx * self.Izz:
            raise ValueError("Ixz^2 >= Ixx*Izz: the inertia tensor is not positive definite")
        return self


class Mass(StrictModel):
    mass: MassValue
    cg: Point
    inertia: Inertia = Field(description="Body-axis inertia about the cg, mass*length^2.")


class Flight(StrictModel):
    mach: Annotated[float, Field(ge=0, lt=1, allow_inf_nan=False)] = 0.0
    altitude: Optional[FiniteFloat] = Field(None, description="Geopotential altitude (ISA 1976), length.")
    speed: Optional[Annotated[float, Field(gt=0, le=1e4, allow_inf_nan=False)]] = Field(None, description="True airspeed, length/s.")
    density: Optional[Annotated[float, Field(gt=0, le=100, allow_inf_nan=False)]] = Field(None, description="Air density, mass/length^3.")
    alpha: Annotated[float, Field(ge=-180, le=180, allow_inf_nan=False)] = Field(0.0, description="Angle of attack, deg.")
    beta: Annotated[float, Field(ge=-90, le=90, allow_inf_nan=False)] = Field(
        0.0, description="Sideslip angle, deg, positive wind from the right.")

    @model_validator(mode="after")
    def _one_way_to_the_air(self):
        has_alt = self.altitude is not None
        has_sd = self.speed is not None or self.density is not None
        if has_alt and has_sd:
            raise ValueError("give either altitude, or speed and density, not both")
        if not has_alt and not (self.speed is not None and self.density is not None):
            raise ValueError("give altitude, or both speed and density")
        if has_alt and self.mach == 0:
            raise ValueError("with altitude, mach must be > 0 to define the speed")
        return self


class AeroFidelity(StrictModel):
    """The aerodynamic model of the lifting surfaces and its options."""

    method: Literal["vlm", "lifting_line"] = Field(
        "vlm", description="vlm (vortex lattice) | lifting_line (nonlinear lifting line on section polars).")
    compressibility: Literal["none", "pg", "kt", "vspaero"] = Field(
        "pg", description="VLM: none | pg (Prandtl-Glauert-Goethert) | kt (Karman-Tsien on each face's loading) | "
        "vspaero (VSPAERO 6's VLM-mode rule: surface vortices at KTFact M, the wake at M).")
    bodies: Literal["none", "plates"] = Field(
        "plates", description="VLM: bodies as none, or cruciform flat lifting plates (as VSPAERO / the GT AVL model).")
    control_point: Literal["quarter", "three_quarter"] = Field(
        "quarter", description="Lifting line: classical (quarter) or Weissinger-type 3/4-chord control points.")
    section_lift_slope: Literal["thin", "thickness", "viscous"] = Field(
        "thin", description="VLM: each section's lift slope as a factor on the thin lattice's (AVL's CLAF): thin "
        "(2 pi), thickness (the panel code's inviscid slope with Karman-Tsien at M cos sweep), viscous (with the "
        "boundary layer at the section's Reynolds number).")
    trailing_legs: bool = Field(
        True, description="VLM: Kutta-Joukowski forces on the trailing legs between the bound vortex and the "
        "trailing edge, as AVL computes by default (they give the dihedral effect of sideslip on flat wings).")


class AirfoilFidelity(StrictModel):
    """Where the lifting line's section polars come from."""

    method: Literal["table", "viscous_panel"] = Field(
        "table", description="table (the sections' configured polar files) | viscous_panel (computed by the "
        "viscous panel code for sections without tables, cached on disk; the seed's TBVOR lineage).")
    post_stall: bool = Field(
        False, description="With viscous_panel: add the trailing-edge vortex post-stall model to the computed "
        "polars (mdao polar --post-stall); it lowers cl_max towards measured values and over-corrects "
        "lower-surface separation at negative incidence.")


class TrimFidelity(StrictModel):
    """Whether the OpenMDAO model trims itself at each point."""

    method: Literal["none", "balance"] = Field(
        "none", description="none | balance (flight:alpha and the pitch control become outputs: lift = weight, "
        "Cm = 0, by a Newton solve around the aerodynamic stage).")


class StabilityFidelity(StrictModel):
    """Whether the OpenMDAO model carries the stability stage (stab:* outputs)."""

    method: Literal["none", "derivatives"] = Field(
        "none", description="none | derivatives (stab:CLa, Cma, CYb, Clb, Cnb, Xnp, static_margin in the group; "
        "a study that names a stab:* variable switches it on).")


class LoadsFidelity(StrictModel):
    """The dimensional loads a larger framework couples to."""

    method: Literal["totals", "spanwise"] = Field(
        "totals", description="totals (aero:lift, drag, side force and moments in N and N m, the reference "
        "quantities) | spanwise (also each surface's strip or station forces and moments, <surface>:strip_force "
        "and strip_moment about strip_point; on the lattice their mesh partials are central differences, a "
        "lattice per mesh coordinate).")


class DragFidelity(StrictModel):
    """The drag build-up of the parts the aerodynamic model does not hold (components.semi_empirical.drag)."""

    method: Literal["none", "buildup"] = Field(
        "buildup", description="none | buildup (Raymer's component build-up: friction, form factor and "
        "interference of bodies and of surfaces without section polars).")
    laminar_fraction: dict[str, Annotated[float, Field(ge=0.0, le=1.0)]] = Field(
        default_factory=dict, description="Laminar run as a fraction of length (bodies) or chord (surfaces), by "
        "part name; parts not named are fully turbulent.")
    interference: dict[str, Annotated[float, Field(ge=1.0, le=3.0)]] = Field(
        default_factory=dict, description="Interference factor Q by part name (default Raymer 12.5.5 by role).")
    profile: Literal["buildup", "section_polars"] = Field(
        "buildup", description="VLM: the lifting surfaces' profile drag from the build-up, or from their section "
        "polars at each strip's cl and Reynolds number (AVL's CDp; needs polar tables or fidelity.airfoil "
        "viscous_panel). The lifting line always uses its section polars.")
    wave: Literal["none", "korn"] = Field(
        "korn", description="none | korn (Korn's equation with simple sweep and Lock's fourth-power law, per strip).")
    korn_kappa: float = Field(
        0.87, ge=0.7, le=1.0, description="Korn's technology factor: 0.87 conventional, 0.95 supercritical sections "
        "(Mason, Configuration Aerodynamics, ch. 7).")


class SemiEmpiricalFidelity(StrictModel):
    """Terms no lifting-surface solve gives: body moments, the tail's dynamic pressure."""

    method: Literal["none", "standard"] = Field(
        "standard", description="none | standard (Multhopp body pitch on the model's own upwash, Raymer body "
        "yaw, DATCOM body side force, where the lattice has no body plates; the lifting line's alpha-dot "
        "lag is always on).")
    tail_dynamic_pressure_ratio: float = Field(
        1.0, gt=0.0, le=1.2, description="q at the horizontal tail over the free stream's (lifting line): 1 for "
        "a T-tail out of the wake; SUAVE and Nelson use 0.9 for a conventional tail.")


# fidelity keys of the flat block before fidelity became per discipline -> where they went
_MOVED_FIDELITY_KEYS = {
    "compressibility": "fidelity.aero.compressibility",
    "bodies": "fidelity.aero.bodies",
    "control_point": "fidelity.aero.control_point",
    "airfoil_post_stall": "fidelity.airfoil.post_stall",
    "stability_outputs": "fidelity.stability: {method: derivatives}",
}


class Fidelity(StrictModel):
    """Fidelity per discipline, each a block with its `method` and that method's options."""

    aero: AeroFidelity = Field(default_factory=AeroFidelity)
    airfoil: AirfoilFidelity = Field(default_factory=AirfoilFidelity)
    stability: StabilityFidelity = Field(default_factory=StabilityFidelity)
    trim: TrimFidelity = Field(default_factory=TrimFidelity)
    drag: DragFidelity = Field(default_factory=DragFidelity)
    semi_empirical: SemiEmpiricalFidelity = Field(default_factory=SemiEmpiricalFidelity)
    loads: LoadsFidelity = Field(default_factory=LoadsFidelity)

    @model_validator(mode="before")
    @classmethod
    def _old_flat_keys(cls, data):
        """The flat block of earlier versions (`fidelity: {aero: vlm, compressibility: pg}`) is refused with
        the new place of each key, rather than with a generic type error."""
        if not isinstance(data, dict):
            return data
        moved = [f"'{k}' is now {where}" for k, where in _MOVED_FIDELITY_KEYS.items() if k in data]
        for key in ("aero", "airfoil", "stability"):
            if isinstance(data.get(key), str):
                value = "viscous_panel" if data[key] == "tbvor" else data[key]
                moved.append(f"'{key}: {data[key]}' is now a block: {key}: {{method: {value}}}")
        if moved:
            raise ValueError("fidelity is chosen per discipline: " + "; ".join(moved))
        return data


class Aircraft(StrictModel):
    name: SafeName
    units: Units
    reference: Reference
    surfaces: list[Surface] = Field(min_length=1)
    bodies: list[Body] = Field(default_factory=list)
    mass: Optional[Mass] = None
    flight: Flight
    fidelity: Fidelity = Field(default_factory=Fidelity)


# ----------------------------------------------------------------------------- studies


class AnalysisPoint(StrictModel):
    name: SafeName
    mach: Optional[Annotated[float, Field(ge=0)]] = None
    alpha: Optional[FiniteFloat] = Field(None, description="Angle of attack, deg (with CL: the starting guess).")
    CL: Optional[FiniteFloat] = Field(
        None, description="Fixed lift coefficient: the point solves alpha for it at every evaluation (a balance "
        "with a Newton solver), so a DOE or an optimisation compares designs at equal lift.")
    beta: Optional[FiniteFloat] = None
    altitude: Optional[FiniteFloat] = None


class BSplineDesign(StrictModel):
    control_points: int = Field(ge=2, le=64, description="Number of B-spline control points over the half span.")
    degree: int = Field(3, ge=1, le=5, description="Polynomial degree (3: cubic; 1: piecewise linear).")

    @model_validator(mode="after")
    def _enough_points(self):
        if self.control_points < self.degree + 1:
            raise ValueError(f"a degree-{self.degree} B-spline needs at least {self.degree + 1} control points")
        return self


SPLINE_SUFFIXES = (":twist_cp", ":chord_cp")


class DesignVariable(StrictModel):
    name: str = Field(min_length=1, description="Promoted input, e.g. wing:twist, strut:attach_eta, flight:alpha, "
                      "or wing:twist_cp / wing:chord_cp with `bspline`.")
    lower: FiniteFloat
    upper: FiniteFloat
    units: Optional[str] = Field(None, description="Units of lower/upper (OpenMDAO names: deg, ft, m).")
    point: Optional[str] = Field(None, description="Analysis point owning a flight input (flight:alpha).")
    ref: Optional[PositiveFloat] = Field(None, description="Scaling: the driver sees value/ref.")
    indices: Optional[list[int]] = None
    bspline: Optional[BSplineDesign] = Field(
        None, description="For <surface>:twist_cp and <surface>:chord_cp: the B-spline whose control points are "
        "the design variable, a twist change (deg) added to every strip, or a chord change (length) added to "
        "every section, over the half span from root to tip; lower and upper bound each control point's change.")

    @model_validator(mode="after")
    def _bounds(self):
        if self.upper <= self.lower:
            raise ValueError(f"upper {self.upper} must be greater than lower {self.lower}")
        spline_name = self.name.endswith(SPLINE_SUFFIXES)
        if spline_name and self.bspline is None:
            raise ValueError(f"'{self.name}' is a B-spline's control points: give bspline: {{control_points: N}}")
        if self.bspline is not None and not spline_name:
            raise ValueError(f"bspline applies to <surface>:twist_cp or <surface>:chord_cp, not '{self.name}'")
        return self


class Constraint(StrictModel):
    name: str = Field(min_length=1)
    equals: Optional[FiniteFloat] = None
    lower: Optional[FiniteFloat] = None
    upper: Optional[FiniteFloat] = None
    point: Optional[str] = None

    @model_validator(mode="after")
    def _one_kind(self):
        if self.equals is None and self.lower is None and self.upper is None:
            raise ValueError("give equals, lower or upper")
        if self.equals is not None and (self.lower is not None or self.upper is not None):
            raise ValueError("equals excludes lower/upper")
        return self


class Objective(StrictModel):
    name: str = Field(min_length=1, description="e.g. aero:CD, aero:CDi, aero:L_over_D (with maximize: true).")
    point: Optional[str] = None
    ref: Optional[PositiveFloat] = None
    maximize: bool = False


class Driver(StrictModel):
    type: Literal["optimize", "doe"] = "optimize"
    optimizer: Literal["SLSQP", "COBYLA", "L-BFGS-B"] = "SLSQP"
    maxiter: int = Field(100, ge=1)
    tol: PositiveFloat = 1e-6
    doe: Literal["lhs", "full_factorial"] = "lhs"
    samples: int = Field(10, ge=1, description="LHS samples, or levels per variable for full factorial.")


class Recorder(StrictModel):
    file: Annotated[str, AfterValidator(_plain_file)] = "cases.sql"
    record_derivatives: bool = False
    record: list[str] = Field(default_factory=list, description="Further outputs to record in every driver "
                              "case, at every point that has them, e.g. [aero:L_over_D, aero:CD].")


class Study(StrictModel):
    name: SafeName
    aircraft: str = Field(description="Aircraft YAML, relative to the study file.")
    fidelity: Optional[Fidelity] = None
    points: list[AnalysisPoint] = Field(min_length=1)
    design_variables: list[DesignVariable] = Field(default_factory=list)
    constraints: list[Constraint] = Field(default_factory=list)
    objective: Optional[Objective] = None
    driver: Driver = Field(default_factory=Driver)
    recorder: Recorder = Field(default_factory=Recorder)
    results: Annotated[str, AfterValidator(_relative_folder)] = Field(
        "results", description="Results folder, relative to the study file, below it.")


# ----------------------------------------------------------------------------- simulations


class SimVehicle(StrictModel):
    """A vehicle from DAVE-ML files (paths relative to the simulation file)."""

    aircraft: Optional[str] = Field(
        None, description="A configuration (aircraft.yaml or its folder): its aerodynamic deck (mdao deck, built from "
        "its own stages and cached) and its mass block are the vehicle's aero and inertia models.")
    aero: Optional[str] = Field(None, description="DAVE-ML aerodynamic model (S-119 names); none: no aerodynamic loads.")
    propulsion: Optional[str] = Field(None, description="DAVE-ML propulsion model (thrustBodyForce_*, thrustBodyMoment_*).")
    inertia: Optional[str] = Field(
        None, description="DAVE-ML inertia model (totalMass, bodyMomentOfInertia_*, bodyProductOfInertia_*); "
        "required unless `aircraft` is given.")
    control: Optional[str] = Field(None, description="DAVE-ML control law in the loop (e.g. stability augmentation and "
                                   "autopilot): its commands come from the controls, its outputs drive the models.")
    inertia_inputs: dict[str, FiniteFloat] = Field(
        default_factory=dict, description="Inputs of the inertia model, e.g. {vrsPositionOfCM: 25} (its units); its "
        "bodyPositionOfCmWrtMrc_* outputs, if any, move the loads from the moment reference to the centre of mass.")
    aero_forces: bool = Field(True, description="Apply the aerodynamic model's forces (false: its moments only).")
    aero_moments: bool = Field(True, description="Apply the aerodynamic model's moments.")

    @model_validator(mode="after")
    def _one_source(self):
        if self.aircraft is not None and (self.aero is not None or self.inertia is not None):
            raise ValueError("give either aircraft (its deck and mass) or aero and inertia files, not both")
        if self.aircraft is None and self.inertia is None:
            raise ValueError("an inertia model is required (or an aircraft configuration)")
        return self


class SimInitial(StrictModel):
    """The initial state: geodetic position, Earth-relative velocity in local NED, attitude w.r.t. NED, and
    body rates w.r.t. the inertial frame; lengths in the file's length unit, angles in deg."""

    latitude: FiniteFloat = 0.0
    longitude: FiniteFloat = 0.0
    altitude: FiniteFloat = 0.0
    velocity_ned: Vector3 = Field(default_factory=lambda: [0.0, 0.0, 0.0])
    euler: Vector3 = Field(default_factory=lambda: [0.0, 0.0, 0.0], description="Yaw, pitch, roll (3-2-1), deg.")
    rates: Vector3 = Field(default_factory=lambda: [0.0, 0.0, 0.0], description="Body rates p, q, r, deg/s.")


class SimControl(StrictModel):
    name: str = Field(min_length=1, description="A control input of the vehicle's models, in their units.")
    lower: FiniteFloat
    upper: FiniteFloat
    initial: FiniteFloat = 0.0

    @model_validator(mode="after")
    def _bounds(self):
        if self.upper <= self.lower:
            raise ValueError(f"upper {self.upper} must be greater than lower {self.lower}")
        return self


class SimTrim(StrictModel):
    """Trim before the run; the trimmed attitude, rates and controls replace the initial ones."""

    kind: Literal["level", "climb", "glide", "turn", "pullup"] = "level"
    speed: PositiveFloat = Field(description="True airspeed, length/s.")
    altitude: FiniteFloat
    heading: FiniteFloat = 0.0
    flight_path: FiniteFloat = Field(0.0, description="Climb (+) or glide (-) angle, deg (kind climb; kind glide: "
                                     "the flight-path angle is found, this is its first guess).")
    turn_rate: FiniteFloat = Field(0.0, description="deg/s (kind turn; kind glide: a gliding turn, bank found).")
    load_factor: FiniteFloat = Field(1.0, description="Pull-up load factor (kind pullup).")
    controls: list[SimControl] = Field(min_length=1)
    over_rotating_earth: bool = Field(
        True, description="Kind level with the WGS-84 Earth: trim for level flight over the rotating Earth.")


class SimIntegrator(StrictModel):
    method: Literal["DOP853", "RK45", "rk4"] = "DOP853"
    step: Optional[PositiveFloat] = Field(None, description="rk4 step, s (default: output_step).")
    rtol: PositiveFloat = 1e-9
    atol: PositiveFloat = 1e-9


class SimGust(StrictModel):
    """An imposed air-mass velocity: a step, or a 1-cosine gust over `duration`."""

    kind: Literal["step", "one_minus_cosine"]
    axes: Literal["ned", "body"] = "ned"
    start: NonNegativeFloat = 0.0
    duration: NonNegativeFloat = 0.0
    amplitude: Vector3 = Field(description="Air-mass velocity at the peak, length/s, in `axes`.")


class CockpitLever(StrictModel):
    """The control a cockpit axis of `mdao fly` drives, and its travel where the models do not give it."""

    control: str = Field(min_length=1, description="A control of the vehicle's models (model units).")
    lower: Optional[FiniteFloat] = Field(None, description="Full travel one way; with upper, instead of the "
                                         "models' limits or table breakpoints.")
    upper: Optional[FiniteFloat] = None

    @model_validator(mode="after")
    def _bounds(self):
        if (self.lower is None) != (self.upper is None):
            raise ValueError("give both lower and upper, or neither")
        if self.lower is not None and self.upper <= self.lower:
            raise ValueError(f"upper {self.upper} must be greater than lower {self.lower}")
        return self


class Cockpit(StrictModel):
    """Which control each cockpit axis of `mdao fly` drives; an axis not given is found from the vehicle's
    model (the control that accelerates the body most about it)."""

    pitch: Optional[CockpitLever] = None
    roll: Optional[CockpitLever] = None
    yaw: Optional[CockpitLever] = None
    throttle: Optional[CockpitLever] = None


class Simulation(StrictModel):
    name: SafeName
    units: Literal["m", "ft"] = Field("m", description="Length unit of the file.")
    vehicle: SimVehicle
    earth: Literal["wgs84", "flat"] = "wgs84"
    initial: SimInitial = Field(default_factory=SimInitial)
    trim: Optional[SimTrim] = None
    controls: dict[str, FiniteFloat] = Field(default_factory=dict, description="Constant control values (model units).")
    control_history: Optional[str] = Field(
        None, description="CSV with a time column (s) and any control columns, interpolated linearly; overrides "
        "the constant value of each control it has.")
    disturbances: list[SimGust] = Field(default_factory=list)
    duration: PositiveFloat = Field(description="s")
    output_step: PositiveFloat = Field(0.1, description="s")
    integrator: SimIntegrator = Field(default_factory=SimIntegrator)
    outside_tables: Literal["clamp", "stop"] = Field(
        "clamp", description="A state beyond a model's table or variable range: clamp the value (as the DAVE-ML "
        "file declares, logged once per variable and limit), or end the run there, naming it.")
    cockpit: Optional[Cockpit] = Field(None, description="mdao fly: the control each cockpit axis drives.")
