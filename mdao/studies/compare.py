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
    seconds: float = 0.0
    plots: list = field(default_factory=list)  # spanwise plots written by write_report


def run_compare(configs: list[LoadedAircraft], alphas: list[float], machs: list[float]) -> Comparison:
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
    cmp.seconds = time.perf_counter() - start
    return cmp


def lift_slope(system, alpha: float) -> float:
    """dCL/dalpha per radian at alpha, exact (complex step through the unit solutions)."""
    return float(system.output_vector(Condition(alpha=alpha + 1j * H)).imag[0] / H * 180 / np.pi)


def lift_slope_breakdown(ac: LoadedAircraft, cache: dict, mach: float = 0.7, alpha: float = 2.5) -> dict:
    """CL_alpha of the TBW-I built up surface by surface (Prandtl-Glauert), then the whole aircraft
    under each compressibility model."""
    groups = {"wing": ["wing"], "+ strut and jury": ["wing", "strut", "jury"],
              "+ tails": ["wing", "strut", "jury", "htail", "vtail"]}
    out = {}
    for label, names in groups.items():
        present = [n for n in names if n in ac.surfaces]
        out[f"{label} (pg)"] = lift_slope(vlm_system(ac, mach, "pg", bodies="none", surfaces=present), alpha)
    for model in ("none", "pg", "kt"):
        key = (model, round(mach, 12))
        if key not in cache or ac.config.fidelity.aero.bodies != "plates":
            cache[key] = vlm_system(ac, mach, model, bodies="plates")
        out[f"+ bodies ({model})"] = lift_slope(cache[key], alpha)
    return out
