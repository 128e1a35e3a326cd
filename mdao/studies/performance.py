"""Trimmed polars and glide performance of a configuration (the `mdao performance` verb).

The complete aircraft model (mdao.studies.aircraft) is trimmed with the pitch control (the first
control on a horizontal tail or canard) about the configured centre of mass:
- the trimmed lift curve and drag polar over alpha, with each drag part, and the untrimmed families of
  curves at fixed deflections;
- the speed polar at the configuration's mass and altitude (ISA; sea level if none is configured):
  sink rate, L/D, best glide and minimum sink; the stall speed from the trimmed CL_max.
Speeds are true airspeeds. The lattice is kept at the configured Mach number over the speed polar
(low-speed aircraft); the lifting line's Reynolds numbers follow each speed, and so does the build-up.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from components.aero.interface import Condition
from components.performance.trim import (
    TrimError, polar_optima, speed_polar, trim_at_alpha)
from components.semi_empirical.model import AircraftModel

from ..config.loader import LoadedAircraft
from .aircraft import aircraft_model

G0 = 9.80665
KMH = 1 / 3.6
DEFAULT_LIMITS = (-25.0, 25.0)  # deg: the pitch control's travel where the configuration gives none


class PerformanceError(ValueError):
    """A configuration the performance stage cannot take (no pitch control)."""


def pitch_control(ac: LoadedAircraft) -> str:
    for surf in ac.surfaces.values():
        if surf.role in ("htail", "canard") and surf.controls:
            return surf.controls[0].name
    raise PerformanceError(f"{ac.path}: surfaces: no control on a horizontal tail or canard to trim with")


def _state(ac: LoadedAircraft, speed: float, altitude: float | None):
    """Flight state at a true airspeed: ISA at the given or configured altitude, else the configured
    density (sea level when the configuration gives speed and density)."""
    from components.atmosphere import flight_state, isa

    f = ac.si.flight
    alt = altitude if altitude is not None else f.altitude
    density = isa(alt).density if alt is not None else f.density
    sound = isa(alt if alt is not None else 0.0).speed_of_sound
    return flight_state(speed / sound, speed=speed, density=density)


@dataclass
class PerformanceStudy:
    aircraft: LoadedAircraft
    control: str
    mass: float
    density: float
    trimmed: list
    families: dict
    glide: list
    optima: dict
    stall: dict
    model: str
    parts: list  # DragPart of each built-up part at the configured speed
    reynolds: dict  # lifting line: surface -> (lowest, highest station Re over the study, its tables' Re)


def run_performance(ac: LoadedAircraft, mass: float | None = None, altitude: float | None = None,
                    alphas=None, speeds=None, fixed_deflections=(-10.0, -5.0, 0.0, 5.0),
                    limits=DEFAULT_LIMITS, method: str | None = None) -> PerformanceStudy:
    """The performance stage (see the module docstring). speeds m/s; alphas deg."""
    control = pitch_control(ac)
    mass = mass if mass is not None else ac.si.mass.mass
    method = method or ac.config.fidelity.aero.method
    f = ac.si.flight
    state0 = _state(ac, f.speed, altitude)
    full, at_speed = speed_models(ac, method, altitude)
    area = ac.si.reference.area
    reynolds = {}  # surface -> [lowest, highest station Re over the study, the tables' Re values]

    def model_at(speed: float) -> AircraftModel:
        model = at_speed(speed)
        if method == "lifting_line":
            line = full.base.line
            for k, name in enumerate(line.st.names):
                sel = np.flatnonzero(line.st.surface == k)
                re = line.reynolds[sel]
                tables = sorted({p.reynolds for i in sel for polar in line.station_polars[i][:2]
                                 for p in getattr(polar, "polars", ())})
                entry = reynolds.setdefault(name, [np.inf, 0.0, tables])
                entry[0], entry[1] = min(entry[0], float(re.min())), max(entry[1], float(re.max()))
        return model

    if alphas is None:  # the lattice is linear (no stall): its polar stops where transports fly
        alphas = np.linspace(-4.0, 20.0 if method == "lifting_line" else 10.0, 30)
    alphas = np.asarray(alphas, float)
    model = model_at(f.speed)
    trimmed = [trim_at_alpha(model, float(a), control, limits) for a in alphas]
    families = {}
    for d in fixed_deflections:
        rows = []
        for a in alphas:
            try:
                y = model.coefficients(Condition(alpha=float(a), deflections={control: d}))
                rows.append({"alpha": float(a), "CL": float(y["CL"]), "CD": float(y["CD"]), "Cm": float(y["Cm"])})
            except ValueError as err:
                rows.append({"alpha": float(a), "error": str(err)})
        families[float(d)] = rows
    ok = [p for p in trimmed if p.trimmed]
    density = state0.density
    weight = mass * G0
    stall = {}
    if ok:
        k = int(np.argmax([p.coefficients["CL"] for p in ok]))
        cl_max = ok[k].coefficients["CL"]
        after = [p for p in trimmed if p.alpha > ok[k].alpha]
        if not after:
            limited_by = "the alpha range"
        elif after[0].trimmed:
            limited_by = "stall"
        elif "authority" in after[0].reason:
            limited_by = f"the pitch control's authority ({after[0].reason})"
        else:
            limited_by = f"stall: no solution past it ({after[0].reason})"
        stall = {"CL_max_trimmed": cl_max, "alpha": ok[k].alpha, "deflection": ok[k].deflection,
                 "limited_by": limited_by,
                 "speed": float(np.sqrt(2 * weight / (density * area * cl_max)))}
    if speeds is None:
        v_low = stall.get("speed", 0.6 * f.speed) * 1.05
        speeds = np.linspace(v_low, max(3.2 * v_low, 2.0 * f.speed), 40)
    glide = speed_polar(model_at, speeds, weight, density, area, control, limits)
    try:
        optima = polar_optima(model_at, glide, weight, density, area, control, limits)
    except TrimError as err:
        optima = {"error": str(err)}
    return PerformanceStudy(ac, control, mass, density, trimmed, families, glide, optima, stall, full.description,
                            model.parts, reynolds)


def speed_models(ac: LoadedAircraft, method: str | None = None, altitude: float | None = None):
    """(the complete model at the configured speed, model_at(speed)): model_at gives the same model at a
    true airspeed (m/s), the lifting line's Reynolds numbers and the build-up's parts at that speed, the
    Mach number kept (see the module docstring). The build-up and the body terms are prepared once."""
    method = method or ac.config.fidelity.aero.method
    full = aircraft_model(ac, _with_mach(ac, _state(ac, ac.si.flight.speed, altitude)), method)

    def model_at(speed: float) -> AircraftModel:
        st = _state(ac, speed, altitude)
        if method == "lifting_line":
            full.base.line.set_flight(speed, st.kinematic_viscosity)
        return full.at_flight(speed, st.kinematic_viscosity)

    return full, model_at


def _with_mach(ac: LoadedAircraft, state):
    """The state with the configured Mach number kept for the lattice (see the module docstring)."""
    import dataclasses

    return dataclasses.replace(state, mach=ac.si.flight.mach)


def summary(st: PerformanceStudy) -> dict:
    trimmed = []
    for p in st.trimmed:
        row = {"alpha": p.alpha, "trimmed": p.trimmed, "deflection": p.deflection}
        if p.trimmed:
            y = p.coefficients
            row.update({k: y[k] for k in ("CL", "CD", "Cm", "CDi", "CD_friction", "CD_form", "CD_interference",
                                           "CD_wave") if k in y})
            if "CDp" in y:
                row["CDp"] = y["CDp"]
            row["lift_share"] = {k[3:]: v for k, v in y.items() if k.startswith("CL_")}
            row["L_over_D"] = y["CL"] / y["CD"]
        else:
            row["reason"] = p.reason
        trimmed.append(row)
    glide = [{"speed_kmh": g.speed / KMH, "sink": g.sink, "glide_ratio": g.glide_ratio, "trimmed": g.trim.trimmed,
              "alpha": g.trim.alpha, "deflection": g.trim.deflection,
              "CL": g.trim.coefficients.get("CL"), "CD": g.trim.coefficients.get("CD"),
              **({} if g.trim.trimmed else {"reason": g.trim.reason})} for g in st.glide]
    optima = {k: ({**v, "speed_kmh": v["speed"] / KMH} if isinstance(v, dict) else v) for k, v in st.optima.items()}
    stall = dict(st.stall)
    if "speed" in stall:
        stall["speed_kmh"] = stall["speed"] / KMH
        stall["speed_kt"] = stall["speed"] / 0.514444
    return {"aircraft": st.aircraft.name, "model": st.model, "control": st.control, "mass": st.mass,
            "density": st.density, "trimmed_polar": trimmed, "fixed_deflections": st.families,
            "speed_polar": glide, "optima": optima, "stall": stall,
            "section_reynolds": {name: {"lowest": lo, "highest": hi, "tables": tables,
                                        "outside_tables": bool(tables) and (lo < min(tables) or hi > max(tables))}
                                 for name, (lo, hi, tables) in st.reynolds.items()},
            "parts": [{"name": p.name, "kind": p.kind, "friction": p.friction, "form": p.form,
                       "interference": p.interference, "wetted_area": p.wetted_area, "reynolds": p.reynolds,
                       "source": p.source} for p in st.parts]}


def performance_text(out: dict) -> str:
    lines = [f"{out['aircraft']}: {out['model']}", f"trim with {out['control']}, mass {out['mass']:g} kg, "
             f"density {out['density']:.4f} kg/m^3", "",
             "parasite drag build-up at the configured speed (coefficients on the reference area):",
             f"  {'part':<14}{'S_wet m^2':>10}{'Re':>10}{'friction':>10}{'form':>9}{'interf.':>9}  method"]
    for p in out["parts"]:
        lines.append(f"  {p['name']:<14}{p['wetted_area']:10.2f}{p['reynolds']:10.2e}{p['friction']:10.5f}"
                     f"{p['form']:9.5f}{p['interference']:9.5f}  {p['source']}")
    lines += ["", f"{'alpha':>7} {out['control'][:10]:>10} {'CL':>8} {'CD':>9} {'L/D':>7}  drag parts"]
    for r in out["trimmed_polar"]:
        if not r["trimmed"]:
            lines.append(f"{r['alpha']:7.2f}  untrimmed: {r['reason']}")
            continue
        parts = " ".join(f"{k.replace('CD_', '')} {r[k]:.5f}" for k in ("CDi", "CDp", "CD_friction", "CD_form",
                                                                        "CD_interference", "CD_wave") if k in r)
        lines.append(f"{r['alpha']:7.2f} {r['deflection']:10.3f} {r['CL']:8.4f} {r['CD']:9.5f} {r['L_over_D']:7.2f}  {parts}")
    lines += ["", f"{'V km/h':>8} {'sink m/s':>9} {'L/D':>7} {'alpha':>7} {'defl':>7}"]
    for g in out["speed_polar"]:
        if g["trimmed"]:
            lines.append(f"{g['speed_kmh']:8.1f} {g['sink']:9.3f} {g['glide_ratio']:7.2f} {g['alpha']:7.2f} "
                         f"{g['deflection']:7.2f}")
        else:
            lines.append(f"{g['speed_kmh']:8.1f}  untrimmed: {g['reason']}")
    o = out["optima"]
    if "best_glide" in o:
        b, m = o["best_glide"], o["min_sink"]
        lines += ["", f"best glide: L/D {b['glide_ratio']:.2f} at {b['speed_kmh']:.1f} km/h",
                  f"minimum sink: {m['sink']:.3f} m/s at {m['speed_kmh']:.1f} km/h"]
    elif "error" in o:
        lines += ["", f"optima: {o['error']}"]
    s = out["stall"]
    if s:
        lines.append(f"stall (trimmed CL_max {s['CL_max_trimmed']:.3f} at alpha {s['alpha']:.1f} deg): "
                     f"{s['speed_kmh']:.1f} km/h, {s['speed_kt']:.1f} kt"
                     + f"; CL_max set by {s['limited_by']}")
    for name, r in out["section_reynolds"].items():
        if r["outside_tables"]:
            lines.append(f"warning: {name}: sections at Re {r['lowest']:.2e}-{r['highest']:.2e}, outside their polar "
                         f"tables' Re {', '.join(f'{t:.2e}' for t in r['tables'])}: the nearest table is used")
    return "\n".join(lines)
