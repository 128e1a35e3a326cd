"""Alpha sweeps (the `mdao sweep` verb): lift curves to stall and past it, with continuation. CD holds the
drag build-up's parts (fidelity.drag), as `mdao analyze` and the group's aero:CD do; untrimmed."""
from __future__ import annotations

import numpy as np

from components.vlm import Condition

from ..config.loader import LoadedAircraft
from .analyze import buildup_adder, lifting_line_of, vlm_system
from ..inputs import flight_state_of


def run_sweep(ac: LoadedAircraft, start: float, stop: float, step: float, fidelity: str | None = None,
              mach: float | None = None, compressibility: str | None = None, analyses: list | None = None) -> dict:
    """The lift curve over alpha; `analyses`, when given, receives each lattice point as an Analysis
    (for the VSPAERO polar)."""
    if step <= 0 or stop < start:
        raise ValueError("sweep needs START <= STOP and STEP > 0")
    alphas = np.arange(start, stop + 0.5 * step, step)
    fidelity = fidelity or ac.config.fidelity.aero.method
    mach = ac.si.flight.mach if mach is None else mach
    rows = []
    if fidelity == "lifting_line":
        from components.lifting_line import stall_summary

        state = flight_state_of(ac, mach, 0.0, 0.0)
        line, skipped = lifting_line_of(ac, state)
        results = line.sweep(alphas)
        add_buildup = buildup_adder(ac, "lifting_line")
        for r in results:
            add_buildup(r.coefficients, state)
            rows.append(dict(alpha=r.alpha, CL=r.coefficients["CL"], CD=r.coefficients["CD"], CDi=r.coefficients["CDi"],
                             Cm=r.coefficients["Cm"], converged=r.converged, method=r.method,
                             stations_past_clmax=int(r.stalled.sum()), continued_from=r.continued_from))
        summary = stall_summary(results, line)
        summary.update(not_modelled=skipped, control_point=line.control_point)
    else:
        system = vlm_system(ac, mach, compressibility or ac.config.fidelity.aero.compressibility)
        state = flight_state_of(ac, mach, 0.0, 0.0)
        add_buildup = buildup_adder(ac, "vlm")
        for a in alphas:
            result = system.solve(Condition(alpha=float(a)))
            c = result.coefficients
            add_buildup(c, state)
            if analyses is not None:
                from .analyze import Analysis

                analyses.append(Analysis(ac, system, result, "vlm", state))
            rows.append(dict(alpha=float(a), CL=c["CL"], CD=c["CD"], CDi=c["CDi"], Cm=c["Cm"], converged=True,
                             method="linear (one factorisation)", stations_past_clmax=0, continued_from=None))
        summary = {"note": "the VLM is linear: no stall"}
    return {"aircraft": ac.name, "fidelity": fidelity, "mach": mach, "points": rows, "summary": summary}


def sweep_text(out: dict) -> str:
    lines = [f"{out['aircraft']}: alpha sweep, {out['fidelity']}, Mach {out['mach']:g}",
             f"  {'alpha':>7} {'CL':>9} {'CD':>9} {'CDi':>9} {'Cm':>9}  {'past cl_max':>11}  method"]
    for p in out["points"]:
        flag = "" if p["converged"] else "  NOT CONVERGED"
        lines.append(f"  {p['alpha']:7.2f} {p['CL']:9.5f} {p['CD']:9.5f} {p['CDi']:9.5f} {p['Cm']:9.5f}  "
                     f"{p['stations_past_clmax']:>11}  {p['method']}{flag}")
    s = out["summary"]
    if "CL_max" in s:
        first = "none" if s["alpha_first_station_stall"] is None else f"{s['alpha_first_station_stall']:.2f} deg"
        lines.append(f"  CL_max {s['CL_max']:.4f} at {s['alpha_CL_max']:g} deg; first station reaches cl_max at {first}")
    return "\n".join(lines)
