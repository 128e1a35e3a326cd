"""Comparison of configurations (the `mdao compare` verb): the seed thesis's tables, computed.

Every number is computed here; the only outside numbers are the published lift-curve slopes of the
TBW-I (PUBLISHED_LIFT_SLOPE), printed beside this project's value. mdao.report.compare writes the
folder: compare.md (all tables), coefficients.csv, derivatives.csv, lift_slope.csv and spanwise plots.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from components.stability.derivatives import H
from components.vlm import Condition

from ..config.loader import LoadedAircraft
from .analyze import vlm_system
from .stability import run_stability

# TBW-I lift-curve slope at alpha 2.5 deg, Mach 0.7, per radian: Ting et al., "Aerodynamic analysis of the
# truss-braced wing aircraft using vortex-lattice superposition approach", AIAA 2014-2597, as tabulated in
# the seed thesis (Sarode, Virginia Tech), Table 4.9 (../shared/reference/aircraft/tbw1_transport.yaml).
PUBLISHED_LIFT_SLOPE = (
    ("FUN3D", 9.8225),
    ("USM3D, limiter off", 9.9807),
    ("USM3D, limiter on", 9.6230),
    ("VORLAX, full configuration", 6.0526),
    ("VORLAX, superposition (a)", 9.4097),
    ("VORLAX, superposition (b)", 9.3707),
    ("OpenVSP (VSPAERO)", 9.7420),
)
FUN3D = dict(PUBLISHED_LIFT_SLOPE)["FUN3D"]
TABLE_COEFFICIENTS = ("CL", "CD", "CS", "Cl", "Cm", "Cn")
DERIVATIVE_ALPHA = 2.5


@dataclass
class Comparison:
    configs: list[LoadedAircraft]
    alphas: list[float]
    machs: list[float]
    coefficients: dict = field(default_factory=dict)  # (config, mach, alpha) -> dict
    stability: dict = field(default_factory=dict)  # (config, mach) -> StabilityStudy at DERIVATIVE_ALPHA
    systems: dict = field(default_factory=dict)  # config -> {(compressibility, mach): VLMSystem}
    lift_slope: dict = field(default_factory=dict)  # breakdown label -> CL_alpha (TBW)
    thesis: list = field(default_factory=list)  # rows of thesis_comparison
    seconds: float = 0.0
    plots: list = field(default_factory=list)  # spanwise plots written by write_report
    modes: dict = field(default_factory=dict)  # config -> run_modes' result about its glide trim, or {"error": why}


def run_compare(configs: list[LoadedAircraft], alphas: list[float], machs: list[float], modes: bool = False) -> Comparison:
    """The comparison; with `modes`, each configuration's 6-DOF modes too (config_modes)."""
    start = time.perf_counter()
    cmp = Comparison(configs, alphas, machs)
    derivative_alpha = DERIVATIVE_ALPHA if DERIVATIVE_ALPHA in alphas else alphas[len(alphas) // 2]
    for ac in configs:
        cache = cmp.systems.setdefault(ac.name, {})
        for mach in machs:
            st = run_stability(ac, derivative_alpha, mach, systems=cache, fidelity="vlm")
            cmp.stability[(ac.name, mach)] = st
            system = cache[(ac.config.fidelity.aero.compressibility, round(mach, 12))]
            for alpha in alphas:
                r = system.solve(Condition(alpha=alpha))
                cmp.coefficients[(ac.name, mach, alpha)] = dict(r.coefficients, strips=r.strips, lattice=system.lattice)
    tbw = next((ac for ac in configs if ac.name == "tbw"), None)
    if tbw is not None:
        cmp.lift_slope = lift_slope_breakdown(tbw, cmp.systems[tbw.name])
    cmp.thesis = thesis_comparison(configs, machs)
    if modes:
        for ac in configs:
            cmp.modes[ac.name] = config_modes(ac)
    cmp.seconds = time.perf_counter() - start
    return cmp


def config_modes(ac: LoadedAircraft) -> dict:
    """The modes of a configuration's deck about a steady glide at its flight speed and altitude (`mdao modes
    CONFIG`: mdao.fly.session.aircraft_simulation, mdao.studies.simulate.run_modes), or {"error": why}."""
    from ..config.loader import ConfigError
    from ..fly.session import aircraft_simulation
    from .simulate import run_modes

    try:
        return run_modes(aircraft_simulation(ac.path))
    except (ConfigError, ValueError) as exc:  # no mass block, no pitch control, no trim: said in the report
        return {"error": str(exc).splitlines()[0]}


def lift_slope(system, alpha: float) -> float:
    """dCL/dalpha per radian at alpha, exact (complex step through the unit solutions)."""
    return float(system.output_vector(Condition(alpha=alpha + 1j * H)).imag[0] / H * 180 / np.pi)


def lift_slope_breakdown(ac: LoadedAircraft, cache: dict, mach: float = 0.7, alpha: float = 2.5) -> dict:
    """CL_alpha of the TBW-I built up surface by surface (Prandtl-Glauert, thin sections), then the whole
    aircraft under each compressibility model and each section-lift-slope option."""
    groups = {"wing": ["wing"], "+ strut": ["wing", "strut"], "+ jury": ["wing", "strut", "jury"],
              "+ tails": ["wing", "strut", "jury", "htail", "vtail"]}
    out = {}
    for label, names in groups.items():
        present = [n for n in names if n in ac.surfaces]
        out[f"{label} (pg, thin)"] = lift_slope(vlm_system(ac, mach, "pg", bodies="none", surfaces=present,
                                                           section_lift_slope="thin"), alpha)
    for model in ("none", "pg", "kt", "vspaero"):
        for sections in ("thin", "thickness", "viscous"):
            out[f"+ bodies ({model}, {sections})"] = lift_slope(
                vlm_system(ac, mach, model, bodies="plates", section_lift_slope=sections), alpha)
    return out


LONGITUDINAL = ("CL", "CD", "CFx", "CFz", "CMy", "Cm")
# VSPAERO's body axes are OpenVSP's geometry axes (x aft, y right, z up); this project's are x forward,
# y right, z down: the sign of each VSPAERO body-axis coefficient in this project's terms
VSPAERO_AXIS_SIGN = {"CFx": -1.0, "CFy": 1.0, "CFz": -1.0, "CMx": -1.0, "CMy": 1.0, "CMz": -1.0}
SLOPE_ALPHAS = (2.0, 3.0)


def _zero_by_symmetry(coefficient: str, variable: str) -> bool:
    """A left-right symmetric aircraft at zero sideslip: longitudinal coefficients do not change with the
    lateral variables, nor lateral ones with the longitudinal variables."""
    lateral_variable = variable in ("beta", "p", "r")
    return (coefficient in LONGITUDINAL) == lateral_variable


def thesis_comparison(configs: list[LoadedAircraft], machs: list[float], compressibility: str = "vspaero") -> list[dict]:
    """The project's values beside the seed thesis's VSPAERO tables (mdao.io.thesis), like for like: the
    VLM with VSPAERO's compressibility rule and thin sections, moments about the thesis's reference
    point where it is printed. Rows: config, mach, quantity, thesis, ours, difference_percent, note.

    The thesis model lifts nothing at zero incidence (its CL is CL_alpha x alpha), while these
    configurations carry twist and camber, so coefficients are compared as slopes over alpha 2-3 deg:
    CL_alpha, and the induced-drag factor dCD/d(CL^2), not CL and CD themselves."""
    import dataclasses

    from ..io.thesis import MOMENT_REFERENCE_FT, split_derivative, thesis_values

    values = thesis_values()
    rows = []
    for ac in configs:
        mine = [v for v in values if v.config == ac.name]
        if not mine:
            continue
        note_ref = ""
        if ac.name in MOMENT_REFERENCE_FT:
            x, z = MOMENT_REFERENCE_FT[ac.name]
            ft = 0.3048
            reference = ac.si.reference.model_copy(update={"cg": [x * ft, 0.0, z * ft]})
            ac = dataclasses.replace(ac, si=ac.si.model_copy(update={"reference": reference}))
        else:
            note_ref = "moments about this configuration's own reference (the thesis does not print the SBW's)"
        for mach in machs:
            system = vlm_system(ac, mach, compressibility, section_lift_slope="thin")
            table = {(v.alpha, v.quantity): v for v in mine if v.mach == mach and v.table.startswith("4.")
                     and v.table not in ("4.7", "4.8")}
            if all((a, q) in table for a in SLOPE_ALPHAS for q in ("CL", "CD")):
                ours = [system.solve(Condition(alpha=a)).coefficients for a in SLOPE_ALPHAS]
                d_alpha = np.radians(SLOPE_ALPHAS[1] - SLOPE_ALPHAS[0])
                theirs_cl = [table[(a, "CL")].value for a in SLOPE_ALPHAS]
                theirs_cd = [table[(a, "CD")].value for a in SLOPE_ALPHAS]
                rows.append(_row(ac.name, mach, "CL_alpha (Tables 4.1-4.6, 2-3 deg)", (theirs_cl[1] - theirs_cl[0]) / d_alpha,
                                 (ours[1]["CL"] - ours[0]["CL"]) / d_alpha))
                rows.append(_row(ac.name, mach, "dCD/d(CL^2) (Tables 4.1-4.6, 2-3 deg; ours CDi)",
                                 (theirs_cd[1] - theirs_cd[0]) / (theirs_cl[1] ** 2 - theirs_cl[0] ** 2),
                                 (ours[1]["CDi"] - ours[0]["CDi"]) / (ours[1]["CL"] ** 2 - ours[0]["CL"] ** 2)))
            derivatives = [v for v in mine if v.mach == mach and v.table in ("4.7", "4.8", "B.1", "B.2")]
            if not derivatives:
                continue
            st = run_stability(ac, derivatives[0].alpha, mach, compressibility=compressibility, fidelity="vlm")
            for v in derivatives:
                coefficient, variable = split_derivative(v.quantity)
                ours = st.result.derivatives[(coefficient, variable)] * VSPAERO_AXIS_SIGN.get(coefficient, 1.0)
                note = "not physical (the reference's notes)" if v.not_physical else ""
                if _zero_by_symmetry(coefficient, variable):
                    note = "zero by symmetry"
                elif coefficient.startswith("CM") and note_ref:
                    note = note or note_ref
                rows.append(_row(ac.name, mach, f"{v.quantity} (Table {v.table})", v.value, ours, note))
    return rows


def _row(config, mach, quantity, thesis, ours, note=""):
    compare = not note.startswith(("not physical", "zero by symmetry")) and abs(thesis) > 1e-12
    return {"config": config, "mach": mach, "quantity": quantity, "thesis": float(thesis), "ours": float(ours),
            "difference_percent": 100 * (ours - thesis) / abs(thesis) if compare else None, "note": note}
