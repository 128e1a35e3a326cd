"""The simulation stage (`mdao trim`, `mdao simulate`, `mdao replay`): a vehicle from DAVE-ML files
flown over the flat or WGS-84 Earth, trimmed first if the file asks, every run recorded (its inputs,
initial state and trim beside its results) so that `replay` reproduces it."""
from __future__ import annotations

import json
import time
from dataclasses import asdict
from pathlib import Path

import numpy as np

from components.dynamics.daveml import read_daveml
from components.dynamics.earth import FlatEarth, RotatingEarth
from components.dynamics.inputs import ControlHistory, Gust, schedule, wind_field
from components.dynamics.models import (
    Combined, DaveAero, DaveController, DavePropulsion, mass_properties, model_warnings,
)
from components.dynamics.simulate import InitialState, Vehicle, simulate
from components.dynamics.trim import Control, trim, trim_level_rotating
from components.dynamics.units import DEG, FT, to_si

from ..config.loader import LoadedSimulation, load_simulation
from ..io.jsonout import write_atomic

RECORD_VERSION = 1


def vehicle_of(loaded: LoadedSimulation, with_control: bool = True) -> Vehicle:
    """The file's vehicle; with_control=False leaves its control law out (the plant, which trim solves)."""
    v = loaded.simulation.vehicle
    aero_file, inertia_file = (loaded.file(v.aero) if v.aero else None), (loaded.file(v.inertia) if v.inertia else None)
    if v.aircraft is not None:
        aero_file, inertia_file = aircraft_files(loaded.file(v.aircraft))
    inertia = read_daveml(inertia_file)
    values = inertia.evaluate(v.inertia_inputs)
    offset = np.zeros(3)
    for k, axis in enumerate("XYZ"):
        name = f"bodyPositionOfCmWrtMrc_{axis}"
        if name in inertia.by_name:
            key = inertia.var_id(name)
            offset[k] = to_si(values[key], inertia.variables[key].units)
    reference = -offset  # the moment reference relative to the centre of mass, body axes
    parts = []
    if aero_file is not None:
        parts.append(DaveAero(aero_file, forces=v.aero_forces, moments=v.aero_moments,
                              moment_reference=reference))
    if v.propulsion:
        parts.append(DavePropulsion(loaded.file(v.propulsion), moment_reference=reference))
    forces = Combined(*parts) if parts else None
    if v.control and with_control and forces is not None:
        forces = DaveController(loaded.file(v.control), forces)
    return Vehicle(mass_properties(inertia), forces, loaded.simulation.name)


def aircraft_files(config: Path) -> tuple[Path, Path]:
    """(aerodynamic deck, inertia model) of a configuration, both DAVE-ML, from the deck cache."""
    from ..config import load_aircraft
    from ..config.loader import ConfigError, Problem
    from ..io.daveml_deck import write_inertia
    from .deck import deck_file

    ac = load_aircraft(config)
    if ac.si.mass is None:
        raise ConfigError([Problem(str(ac.path), "mass", None, "the configuration has no mass block (mass, cg, "
                                   "inertia) to fly with")])
    aero = deck_file(ac)
    inertia = aero.with_name(aero.name.replace("_aero.dml", "_inertia.dml"))
    if not inertia.is_file():
        write_inertia(ac.name, ac.si.mass, inertia)
    return aero, inertia


def earth_of(loaded: LoadedSimulation):
    return RotatingEarth() if loaded.simulation.earth == "wgs84" else FlatEarth()


def length(loaded: LoadedSimulation) -> float:
    return FT if loaded.simulation.units == "ft" else 1.0


def initial_of(loaded: LoadedSimulation) -> InitialState:
    i, L = loaded.simulation.initial, length(loaded)
    return InitialState(i.latitude * DEG, i.longitude * DEG, i.altitude * L, tuple(np.array(i.velocity_ned) * L),
                        tuple(np.radians(i.euler)), tuple(np.radians(i.rates)))


def run_trim(loaded: LoadedSimulation, vehicle: Vehicle | None = None):
    """The trim the file asks for (mdao.config.schema.SimTrim), or None."""
    sim = loaded.simulation
    if sim.trim is None:
        return None
    t, L = sim.trim, length(loaded)
    vehicle = vehicle or vehicle_of(loaded, with_control=False)
    controls = [Control(c.name, c.lower, c.upper, c.initial) for c in t.controls]
    fixed = {k: v for k, v in sim.controls.items() if k not in {c.name for c in t.controls}}
    init = initial_of(loaded)
    if t.kind == "level" and sim.earth == "wgs84" and t.over_rotating_earth:
        return trim_level_rotating(vehicle, earth_of(loaded), controls, t.speed * L, t.altitude * L, t.heading * DEG,
                                   init.latitude, init.longitude, fixed=fixed)
    return trim(vehicle, controls, t.speed * L, t.altitude * L, heading=t.heading * DEG,
                gamma=t.flight_path * DEG if t.kind in ("climb", "glide") else 0.0, free_gamma=t.kind == "glide",
                turn_rate=t.turn_rate * DEG if t.kind in ("turn", "glide") else 0.0,
                load_factor=t.load_factor if t.kind == "pullup" else 1.0,
                latitude=init.latitude, longitude=init.longitude, fixed=fixed)


def run_simulation(loaded: LoadedSimulation, progress=None) -> dict:
    """Trim (if asked), fly, and return {result, trim, record}."""
    sim = loaded.simulation
    vehicle = vehicle_of(loaded)
    trimmed = run_trim(loaded)
    init = trimmed.initial if trimmed is not None else initial_of(loaded)
    constant = {**sim.controls, **(trimmed.controls if trimmed is not None else {})}
    history = ControlHistory(loaded.file(sim.control_history)) if sim.control_history else None
    started = time.perf_counter()
    i = sim.integrator
    L = length(loaded)
    gusts = [Gust(g.kind, g.axes, g.start, np.array(g.amplitude) * L, g.duration) for g in sim.disturbances]
    result = simulate(vehicle, earth_of(loaded), init, sim.duration, sim.output_step, method=i.method,
                      rtol=i.rtol, atol=i.atol, step=i.step, controls=schedule(constant, history),
                      wind=wind_field(gusts), progress=progress, stop_outside_tables=sim.outside_tables == "stop")
    record = {"version": RECORD_VERSION, "simulation": str(loaded.path.resolve()),
              "spec": sim.model_dump(mode="json"), "initial_state": asdict(init), "controls": constant,
              "trim": None if trimmed is None else trim_summary(trimmed),
              "seconds": time.perf_counter() - started, "message": result.message,
              "limits": model_warnings(vehicle.forces) if vehicle.forces is not None else []}
    return {"result": result, "trim": trimmed, "record": record}


def trim_summary(t) -> dict:
    vn, ve, vd = t.initial.velocity_ned if t.initial is not None else (1.0, 0.0, 0.0)
    return {"alpha_deg": float(np.degrees(t.alpha)), "beta_deg": float(np.degrees(t.beta)),
            "flight_path_deg": float(np.degrees(np.arctan2(-vd, np.hypot(vn, ve)))),
            "euler_deg": [float(np.degrees(a)) for a in t.euler], "controls": {k: float(v) for k, v in t.controls.items()},
            "residuals": {k: float(v) for k, v in t.residuals.items()}}


def write_run(run: dict, folder: Path) -> list[Path]:
    """results.csv (S-119 columns), record.json (inputs, initial state, trim: what replay reads)."""
    from ..io.timehistory import write_csv

    folder.mkdir(parents=True, exist_ok=True)
    paths = [write_csv(run["result"].outputs, folder / "results.csv")]
    record = folder / "record.json"
    write_atomic(record, json.dumps({**run["record"], "results": "results.csv"}, indent=2) + "\n")
    return paths + [record]


def replay(record_path: Path) -> tuple[dict, float]:
    """Re-run a recorded simulation and compare it with the recorded results: (run, largest relative
    difference over every column)."""
    from ..io.timehistory import read_csv

    record = json.loads(Path(record_path).read_text())
    loaded = load_simulation(record["simulation"])
    run = run_simulation(loaded)
    recorded = read_csv(Path(record_path).parent / record["results"])
    worst = 0.0
    for name, values in run["result"].outputs.items():
        old = recorded[name]
        if len(old) != len(values):
            return run, float("inf")
        worst = max(worst, float(np.max(np.abs(values - old))) / max(float(np.max(np.abs(old))), 1e-300))
    return run, worst


def run_modes(loaded: LoadedSimulation) -> dict:
    """Linearise the file's vehicle about its trim (over a flat Earth at the trim place: the rotating
    Earth's terms are too small to move the modes) and name the modes."""
    from components.dynamics.modes import linearize, modes, trim_state
    from components.dynamics.trim import trim as trim_flat

    sim = loaded.simulation
    if sim.trim is None:
        raise ValueError(f"{loaded.path}: the modes need a trim block")
    vehicle = vehicle_of(loaded, with_control=False)
    t, L = sim.trim, length(loaded)
    controls = [Control(c.name, c.lower, c.upper, c.initial) for c in t.controls]
    fixed = {k: v for k, v in sim.controls.items() if k not in {c.name for c in t.controls}}
    if t.kind not in ("level", "climb", "glide") or (t.kind == "glide" and t.turn_rate):
        raise ValueError(f"{loaded.path}: trim.kind: the modes are of straight flight (level, climb or glide), "
                         f"not '{t.kind}'{' with a turn rate' if t.kind == 'glide' else ''}")
    trimmed = trim_flat(vehicle, controls, t.speed * L, t.altitude * L, heading=t.heading * DEG, fixed=fixed,
                        gamma=t.flight_path * DEG if t.kind in ("climb", "glide") else 0.0,
                        free_gamma=t.kind == "glide")
    y0 = trim_state(t.speed * L, t.altitude * L, trimmed.alpha, trimmed.euler[1], trimmed.euler[0])
    found = modes(linearize(vehicle, FlatEarth(), y0, trimmed.controls))
    return {"simulation": sim.name, "trim": trim_summary(trimmed),
            "modes": [{"name": m.name, "eigenvalue": [m.eigenvalue.real, m.eigenvalue.imag],
                       "frequency_rad_s": m.frequency, "damping": m.damping,
                       ("time_to_half_s" if m.stable else "time_to_double_s"): m.time_constant} for m in found]}
