"""A live flight (`mdao fly`): a simulation file's vehicle trimmed, then flown in real time from a pilot's
stick, pedals and throttle, each flight recorded as a simulation file that `mdao simulate` and
`mdao replay` fly again to the same states.

Cockpit axes (the page's inputs), each driving one control of the vehicle's models (a 'lever'):
- pitch: +1 stick fully back (nose-up pitching moment), -1 fully forward;
- roll: +1 stick fully right (right wing down);
- yaw: +1 right pedal (nose right);
- throttle: 0 to 1.
Which control each axis drives, and in which direction, is read from the vehicle's own model at the
trim, not from the control's name: full travel of each control is applied and the angular
acceleration I^-1 dM it gives decides. A control drives the axis about which it accelerates the body
most (pitch, roll or yaw), and of several on one axis the strongest does; the throttle is the
propulsion model's control with the largest thrust change. A simulation file's `cockpit` block names
them instead. Stick centre is the trimmed value; full stick is the end of the control's range, linear
in between on each side. The range is the file's cockpit block, else the control variable's declared
limits in its model, else the span of its table breakpoints (beyond them the model would clamp), else
the trim block's bounds; a control with none stays at its trimmed value and the page says so.

Stepping is the simulator's own fixed-step RK4 (components.dynamics.simulate) with a step of STEP on
the step sequence that `simulate(method="rk4", step=STEP)` takes for a run sampled every RECORD_STEP,
compiled where simulate compiles it. A new input takes effect at the next step boundary, ramping over
that one step, and the control history written with the flight is exactly that piecewise-linear
function: the recorded flight, flown by simulate(), takes the same steps with the same control values
and reproduces the live states bit for bit (saving checks it).
"""
from __future__ import annotations

import csv
import json
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import yaml

from components.dynamics.daveml import DaveModel
from components.dynamics.earth import FlatEarth
from components.dynamics.models import DavePropulsion, force_models
from components.dynamics.simulate import (SimulationError, air_data, derivatives_and_air, initial_vector, rk4_step,
                                          rk4_steps, state_derivatives)
from components.dynamics.units import DEG

from ..config.loader import LoadedSimulation
from ..config.schema import Simulation
from ..io.jsonout import write_atomic

STEP = 0.01  # s: RK4 step (the sailplanes' and the light aircraft's fastest mode, roll subsidence, is ~0.1 s)
RECORD_STEP = 0.05  # s: the recorded states and the page's replay frames
GRID_BLOCK = 600.0  # s of step sequence laid out at a time
MAX_CATCH_UP = 0.25  # s of flight per request at most: a stalled page slows the flight down, never jumps it
AXES = ("pitch", "roll", "yaw", "throttle")
_MOMENT_AXIS = {"roll": 0, "pitch": 1, "yaw": 2}
G0 = 9.80665
SEA_LEVEL_DENSITY = 1.225


class FlyError(ValueError):
    """A vehicle or cockpit that cannot be flown; the message names the file and the reason."""


@dataclass(frozen=True)
class Lever:
    """One cockpit axis driving one control (model units). sign +1: a positive input moves the control
    towards `upper`."""

    axis: str
    control: str
    lower: float
    upper: float
    neutral: float
    sign: int
    range_from: str  # where the range was read (page and note)

    def value(self, position: float) -> float:
        if self.axis == "auxiliary":  # set in the control's own units
            return min(max(position, self.lower), self.upper)
        if self.axis == "throttle":
            return self.lower + min(max(position, 0.0), 1.0) * (self.upper - self.lower)
        d = min(max(position, -1.0), 1.0) * self.sign
        return self.neutral + d * ((self.upper - self.neutral) if d >= 0 else (self.neutral - self.lower))

    def position(self, value: float) -> float:
        """The input that gives `value` (the throttle's starting position at the trim)."""
        if self.axis == "auxiliary":
            return value
        if self.axis == "throttle":
            return (value - self.lower) / (self.upper - self.lower)
        side = (self.upper - self.neutral) if (value - self.neutral) >= 0 else (self.neutral - self.lower)
        return self.sign * (value - self.neutral) / side if side else 0.0

    def as_dict(self) -> dict:
        return {"axis": self.axis, "control": self.control, "lower": self.lower, "upper": self.upper,
                "neutral": self.neutral, "sign": self.sign, "range_from": self.range_from}


def models_of(forces) -> list[tuple[DaveModel, object]]:
    """Every DAVE-ML model in a force model, with the object that holds it (aero, propulsion, law)."""
    return [(getattr(m, a), m) for m in force_models(forces) for a in ("model", "law")
            if isinstance(getattr(m, a, None), DaveModel)]


def control_range(forces, name: str) -> tuple[float, float, str] | None:
    """(lower, upper, where from) of a control in the vehicle's models: the variable's declared limits,
    else the span of the breakpoints of the tables it indexes; None where neither says."""
    spans = []
    for model, _ in models_of(forces):
        if not model.accepts(name):
            continue
        key = model.var_id(name)
        var = model.variables[key]
        if var.minimum is not None and var.maximum is not None:
            return float(var.minimum), float(var.maximum), f"{model.path.name}: {var.name} limits"
        for table in model.tables.values():
            for independent, points in zip(getattr(table, "independents", ()), getattr(table, "breakpoints", ())):
                if independent == key:
                    spans.append((float(points.min()), float(points.max()), model.path.name))
    if not spans:
        return None
    return (max(s[0] for s in spans), min(s[1] for s in spans),
            f"{spans[0][2]}: breakpoints of the tables of {name}")


def _propulsion_controls(forces) -> set[str]:
    return {name for model, holder in models_of(forces) if isinstance(holder, DavePropulsion)
            for name in (model.variables[k].name for k in model.inputs)}


def control_effects(vehicle, earth, x: np.ndarray, constants: dict, ranges: dict) -> dict:
    """Control name -> (angular acceleration change (p, q, r) in rad/s^2, axial acceleration change m/s^2) from
    full travel lower -> upper of each control with a range, the others at `constants`, at state x."""
    air = air_data(earth, 0.0, x)
    effects = {}
    for name, (lower, upper, _) in ranges.items():
        loads = [vehicle.forces(air, {**constants, name: v}) for v in (lower, upper)]
        d_force, d_moment = loads[1][0] - loads[0][0], loads[1][1] - loads[0][1]
        effects[name] = (vehicle.mass.inverse @ d_moment, d_force[0] / vehicle.mass.mass)
    return effects


def assign_levers(vehicle, earth, x: np.ndarray, constants: dict, candidates: list[str], chosen: dict | None = None,
                  given_ranges: dict | None = None) -> tuple[dict, list[str]]:
    """The cockpit's levers ({axis: Lever}, and {name: Lever} of axis 'auxiliary' for each control with a
    range but no axis, which the page sets on keys) and notes (see the module docstring).
    chosen: {axis: control name} from a cockpit block; given_ranges: {name: (lower, upper)} from it or from
    the trim block (the last resort)."""
    chosen = dict(chosen or {})
    given_ranges = dict(given_ranges or {})
    notes, ranges = [], {}
    for name in dict.fromkeys([*candidates, *chosen.values()]):
        found = given_ranges.get(name)
        if found is None or found[2] == "the trim block's bounds":
            found = control_range(vehicle.forces, name) or found
        if found is None:
            notes.append(f"{name}: no range in the file's cockpit block, the models or the trim block; held at "
                         f"{constants.get(name, 0.0):g}")
            continue
        ranges[name] = found
    effects = control_effects(vehicle, earth, x, constants, ranges)
    levers: dict[str, Lever] = {}

    def lever(axis, name, sign):
        lower, upper, source = ranges[name]
        neutral = min(max(constants.get(name, 0.0 if lower <= 0.0 <= upper else lower), lower), upper)
        return Lever(axis, name, lower, upper, neutral, sign, source)

    for axis, name in chosen.items():
        if name not in ranges:
            raise FlyError(f"cockpit.{axis}: control '{name}' has no range (give lower and upper)")
        angular, axial = effects[name]
        value = axial if axis == "throttle" else angular[_MOMENT_AXIS[axis]]
        levers[axis] = lever(axis, name, 1 if value >= 0 else -1)
    free = [n for n in ranges if n not in {lv.control for lv in levers.values()}]
    throttles = [n for n in free if n in _propulsion_controls(vehicle.forces)]
    if "throttle" not in levers and throttles:
        best = max(throttles, key=lambda n: abs(effects[n][1]))
        levers["throttle"] = lever("throttle", best, 1)
        free.remove(best)
    by_axis: dict[str, list[str]] = {a: [] for a in _MOMENT_AXIS}
    for name in free:
        angular = np.abs(effects[name][0])
        if angular.max() > 0.0:
            by_axis[("roll", "pitch", "yaw")[int(np.argmax(angular))]].append(name)
    for axis, names in by_axis.items():
        if axis in levers or not names:
            continue
        k = _MOMENT_AXIS[axis]
        best = max(names, key=lambda n: abs(effects[n][0][k]))
        levers[axis] = lever(axis, best, 1 if effects[best][0][k] >= 0 else -1)
    used = {lv.control for lv in levers.values()}
    for n in ranges:
        if n not in used:  # on the page's keys, set directly in its own units (a flap's settings)
            levers[n] = lever("auxiliary", n, 1)
            notes.append(f"{n}: no cockpit axis; set with keys F/V on the page (starts at {levers[n].neutral:g})")
    return levers, notes


class LiveHistory:
    """The pilot's control history: points (time, values) joined linearly and held after the last, the
    semantics of components.dynamics.inputs.ControlHistory, built as the flight goes."""

    def __init__(self, names: list[str], values: dict):
        self.names = list(names)
        self.times = [0.0]
        self.values = {n: [float(values[n])] for n in self.names}
        self._arrays = None

    def change(self, t_now: float, t_next: float, values: dict):
        """New values from the step boundary t_now, reached at t_next (the end of that step)."""
        if self.times[-1] == t_next:  # no step taken since the last change: it has not acted yet
            for n in self.names:
                self.values[n][-1] = float(values[n])
        else:
            if t_now > self.times[-1]:
                self.times.append(t_now)
                for n in self.names:
                    self.values[n].append(self.values[n][-1])
            self.times.append(t_next)
            for n in self.names:
                self.values[n].append(float(values[n]))
        self._arrays = None

    def __call__(self, t: float) -> dict:
        if self._arrays is None:
            self._arrays = np.array(self.times), {n: np.array(v) for n, v in self.values.items()}
        times, values = self._arrays
        return {n: float(np.interp(t, times, v)) for n, v in values.items()}

    def write_csv(self, path: Path, until: float):
        """The history up to `until` as the CSV that ControlHistory reads (floats written exactly)."""
        keep = [k for k, t in enumerate(self.times) if t <= until] or [0]
        with path.open("w", newline="") as fh:
            out = csv.writer(fh)
            out.writerow(["time", *self.names])
            for k in keep:
                out.writerow([repr(self.times[k]), *(repr(self.values[n][k]) for n in self.names)])


@dataclass
class Flight:
    number: int
    history: LiveHistory
    x: np.ndarray
    step: int = 0  # index of the next step
    time: float = 0.0  # s, at the last step taken
    clock: float = 0.0  # s of flight asked for so far (the steps follow it to within one step)
    states: list = field(default_factory=list)  # state at every recorded time
    frames: list = field(default_factory=list)  # the page's instruments at every recorded time
    ended: str = ""
    saved: Path | None = None


class FlightSession:
    """The vehicle of a simulation file, trimmed, with its cockpit levers, and the flight under way.
    Flights are recorded below `folder`; `cockpit` (a dict shaped as mdao.config.schema.Cockpit) replaces
    the file's cockpit block."""

    def __init__(self, loaded: LoadedSimulation, folder: Path, cockpit: dict | None = None):
        from ..studies.simulate import earth_of, initial_of, run_trim, vehicle_of

        spec = loaded.simulation
        self.source, self.folder = loaded, Path(folder)
        self.vehicle = vehicle_of(loaded)
        self.earth = earth_of(loaded)
        trimmed = run_trim(loaded)
        initial = trimmed.initial if trimmed is not None else initial_of(loaded)
        constants = {**spec.controls, **(trimmed.controls if trimmed is not None else {})}
        # the flight starts from the numbers its record will hold (angles in deg, lengths in m, parsed
        # back), so that the record flies the same flight to the last bit
        self.spec = self._flight_spec(initial, constants)
        flight_spec = Simulation.model_validate({**self.spec, "duration": 1.0})
        self.flight_file = LoadedSimulation(self.folder / "flight.yaml", flight_spec)
        self.initial = initial_of(self.flight_file)
        self.constants = dict(flight_spec.controls)
        self.trim = trimmed
        x0 = initial_vector(self.earth, self.initial)
        block = cockpit if cockpit is not None else (spec.cockpit.model_dump() if spec.cockpit is not None else {})
        chosen = {axis: block[axis]["control"] for axis in AXES if block.get(axis)}
        given = {block[axis]["control"]: (block[axis]["lower"], block[axis]["upper"], "the file's cockpit block")
                 for axis in AXES if block.get(axis) and block[axis].get("lower") is not None}
        if spec.trim is not None:
            for c in spec.trim.controls:
                given.setdefault(c.name, (c.lower, c.upper, "the trim block's bounds"))
        self.levers, self.notes = assign_levers(self.vehicle, self.earth, x0, self.constants, list(self.constants),
                                                chosen, given)
        names = sorted(self.constants)
        self.control_names = names
        self._compiled = self._plan()
        self._grid(GRID_BLOCK)
        if self._compiled is not None:  # the vehicle's loop compiled (once, into the cache) before the page waits on it
            self.flight = Flight(0, LiveHistory([], {}), x0)
            self._integrate(x0, self.step_start[:1], self.step_size[:1])
        self.flight: Flight | None = None
        self.flights_flown = 0
        self.start()

    # ------------------------------------------------------------------ set-up

    def _flight_spec(self, initial, constants: dict) -> dict:
        """The recorded flight's simulation file, less its duration and control history: the source's
        vehicle (absolute paths) and Earth, the trimmed state as its initial state, fixed RK4 steps."""
        spec = self.source.simulation
        vehicle = {k: v for k, v in spec.vehicle.model_dump().items() if v not in (None, {})}
        for key in ("aircraft", "aero", "propulsion", "inertia", "control"):
            if vehicle.get(key):
                vehicle[key] = str(self.source.file(vehicle[key]).resolve())
        return {
            "name": f"{spec.name}_flight", "units": "m", "vehicle": vehicle, "earth": spec.earth,
            "initial": {"latitude": initial.latitude / DEG, "longitude": initial.longitude / DEG,
                        "altitude": float(initial.altitude), "velocity_ned": [float(v) for v in initial.velocity_ned],
                        "euler": [float(a / DEG) for a in initial.euler], "rates": [float(r / DEG) for r in initial.rates]},
            "controls": {k: float(v) for k, v in constants.items()},
            "output_step": RECORD_STEP, "integrator": {"method": "rk4", "step": STEP}, "outside_tables": "clamp"}

    def _plan(self):
        """The compiled loop's plan where simulate() would compile this run, else None (Python steps)."""
        from components.dynamics import compiled

        return compiled.plan(self.vehicle, self.earth, None, self.control_names)

    def _grid(self, seconds: float):
        times = np.round(np.arange(0.0, seconds + 0.5 * RECORD_STEP, RECORD_STEP), 12)
        self.step_start, self.step_size, self.step_records = rk4_steps(times, STEP)
        self.step_end = self.step_start + self.step_size

    # ------------------------------------------------------------------ the flight

    def start(self) -> Flight:
        """A new flight from the trim (the previous one is kept as it was: save it first)."""
        self.flights_flown += 1
        centre = {lv.control: lv.neutral for lv in self.levers.values()}
        x0 = initial_vector(self.earth, self.initial)
        self.flight = Flight(self.flights_flown, LiveHistory(sorted(centre), centre), x0)
        self.flight.states.append(x0.copy())
        self.flight.frames.append(self.frame(0.0, x0))
        return self.flight

    def inputs_to_controls(self, inputs: dict) -> dict:
        """Cockpit inputs {axis or auxiliary control: position} to control values; an axis not given keeps
        its lever centred (the throttle and the auxiliary controls: at their trimmed values)."""
        out = {}
        for axis, lv in self.levers.items():
            position = inputs.get(axis)
            if position is None or not math.isfinite(float(position)):
                position = lv.position(lv.neutral) if lv.axis in ("throttle", "auxiliary") else 0.0
            out[lv.control] = lv.value(float(position))
        return out

    def schedule(self, t: float) -> dict:
        return {**self.constants, **self.flight.history(t)}

    def fly(self, inputs: dict, seconds: float) -> dict:
        """Set the inputs and fly `seconds` (at most MAX_CATCH_UP); returns the latest frame."""
        f = self.flight
        if f.ended:
            return f.frames[-1]
        wanted = self.inputs_to_controls(inputs)
        latest = {n: v[-1] for n, v in f.history.values.items()}  # a change not yet acted on included
        if any(wanted[n] != latest[n] for n in wanted):
            if f.step + 1 >= self.step_start.size:
                self._grid(self.step_start[-1] + GRID_BLOCK)
            f.history.change(float(self.step_start[f.step]), float(self.step_end[f.step]), wanted)
        f.clock = min(f.clock + max(seconds, 0.0), f.time + MAX_CATCH_UP)
        target = f.clock
        while self.step_end[-1] < target:
            self._grid(self.step_end[-1] + GRID_BLOCK)
        last = int(np.searchsorted(self.step_end, target + 1e-12, side="right"))
        if last > f.step:
            self._steps(f, f.step, last)
        return f.frames[-1] if f.ended else self.frame(f.time, f.x)

    def _steps(self, f: Flight, first: int, last: int):
        start, size, records = self.step_start[first:last], self.step_size[first:last], self.step_records[first:last]
        try:
            states = self._integrate(f.x, start, size)
        except SimulationError as exc:
            f.ended = str(exc)
            return
        for k in range(last - first):
            x, t = states[k], float(start[k] + size[k])
            if not np.all(np.isfinite(x)):
                f.ended = f"the state became non-finite at t = {t:.2f} s"
                return
            altitude = self.earth.place(t, x[0:3]).altitude
            if altitude < 0.0:
                frame = self.frame(t, x)
                f.ended = (f"ground contact at t = {t:.2f} s: {frame['tas']:.1f} m/s, sinking "
                           f"{-frame['vario']:.1f} m/s, {frame['pitch']:.0f} deg pitch, {frame['roll']:.0f} deg bank")
                f.frames.append({**frame, "ended": f.ended})
                return
            f.x, f.step, f.time = x, first + k + 1, t
            if records[k]:
                f.states.append(x.copy())
                f.frames.append(self.frame(t, x))

    def _integrate(self, x0: np.ndarray, start, size) -> np.ndarray:
        """The state after each of the steps (the compiled loop where simulate() takes it)."""
        if self._compiled is not None:
            from components.dynamics import compiled

            controls = compiled.stage_controls(self.schedule, start, size, self.control_names)
            states, status, when = compiled.fly_steps(self.vehicle, self.earth, x0, start, size,
                                                      np.ones(start.size, dtype=bool), controls, self._compiled)
            if status == compiled.NON_FINITE:
                raise SimulationError(f"the state became non-finite at t = {when:.2f} s")
            if status == compiled.OUT_OF_ATMOSPHERE:
                raise SimulationError(f"t = {when:.2f} s: altitude outside the ISA model's range")
            return states[1:]
        inverse = self.vehicle.mass.inverse

        def rhs(t, x):
            return state_derivatives(self.vehicle, self.earth, t, x, self.schedule(t), inverse)

        out, x = [], x0.copy()
        for t, dt in zip(start, size):
            x = rk4_step(rhs, t, x, dt)
            out.append(x)
        return np.array(out)

    def frame(self, t: float, x: np.ndarray) -> dict:
        """What the instruments show at state x: SI and deg (airspeeds m/s, altitude m, vario m/s)."""
        from components.dynamics.rigid_body import dcm_from_quaternion

        from components.dynamics.models import limit_logs

        controls = self.schedule(t)
        air = derivatives_and_air(self.vehicle, self.earth, t, x, controls)[1]  # with its alpha-dot
        logs = limit_logs(self.vehicle.forces) if self.vehicle.forces is not None else []
        before = [{key: entry[0] for key, entry in log.entries.items()} for log in logs]
        force, _ = self.vehicle.forces(air, controls) if self.vehicle.forces is not None else (np.zeros(3), None)
        # the values the models held at a table's or variable's end here: the flight is outside what they know
        clamped = sorted({f"{name} {what} {entry[2]:g}" for log, old in zip(logs, before)
                          for (name, what), entry in log.entries.items() if entry[0] != old.get((name, what), 0)})
        c_bi = dcm_from_quaternion(x[6:10])
        place = air.place
        v_ned = place.C_in.T @ self.earth.earth_fixed_velocity(t, x[0:3], c_bi.T @ x[3:6])
        yaw, pitch, roll = air.euler
        if isinstance(self.earth, FlatEarth):
            north, east = float(x[0]), float(x[1])
        else:
            north = (place.latitude - self.initial.latitude) * 6378137.0
            east = (place.longitude - self.initial.longitude) * 6378137.0 * math.cos(self.initial.latitude)
        load = -force / (self.vehicle.mass.mass * G0)  # accelerometer reading in g, body axes (z up positive)
        return {"t": t, "tas": air.speed, "eas": air.speed * math.sqrt(air.density / SEA_LEVEL_DENSITY),
                "altitude": place.altitude, "vario": float(-v_ned[2]), "alpha": air.alpha / DEG, "beta": air.beta / DEG,
                "heading": round(yaw / DEG, 9) % 360.0, "pitch": pitch / DEG, "roll": roll / DEG, "g": float(load[2]),
                "p": float(x[10] / DEG), "q": float(x[11] / DEG), "r": float(x[12] / DEG), "north": north, "east": east,
                "mach": air.mach, "controls": {key: controls[lv.control] for key, lv in self.levers.items()},
                "clamped": clamped}

    # ------------------------------------------------------------------ record and replay

    def save(self, flight: Flight | None = None) -> dict:
        """Write the flight under way into its own folder: flight.yaml (a simulation file `mdao simulate`
        flies), controls.csv (the pilot's history), frames.json (the page's replay), results.csv and
        record.json from flying the file again (what `mdao replay` checks), with the largest difference
        between that run's states and the live ones."""
        from ..config.loader import load_simulation
        from ..studies.simulate import run_simulation, write_run

        f = flight or self.flight
        samples = len(f.states) - 1
        if samples < 1:
            raise FlyError("nothing to save yet: the flight has not reached its first recorded time")
        duration = float(np.round(samples * RECORD_STEP, 12))
        folder = f.saved or next_flight_folder(self.folder)
        f.history.write_csv(folder / "controls.csv", duration)
        text = yaml.safe_dump({**self.spec, "duration": duration, "control_history": "controls.csv"}, sort_keys=False)
        header = (f"# recorded by mdao fly from {self.source.path}: flight {f.number}, {duration:g} s"
                  f"{' (' + f.ended + ')' if f.ended else ''}\n")
        write_atomic(folder / "flight.yaml", header + text)
        write_atomic(folder / "frames.json", json.dumps({"levers": {a: lv.as_dict() for a, lv in self.levers.items()},
                                                         "ended": f.ended, "frames": f.frames[:samples + 1]}))
        run = run_simulation(load_simulation(folder / "flight.yaml"))
        replayed = run["result"].states
        live = np.array(f.states[:samples + 1])
        difference = float(np.max(np.abs(replayed - live))) if replayed.shape == live.shape else float("inf")
        write_run(run, folder)
        f.saved = folder
        return {"folder": str(folder), "duration": duration, "samples": samples + 1,
                "largest_state_difference": difference}


def next_flight_folder(folder: Path) -> Path:
    """A new folder/flight-NNN, made here (mkdir is atomic: two recordings never share one, and a
    recorded flight is never written over)."""
    folder.mkdir(parents=True, exist_ok=True)
    n = 1 + len(list(folder.glob("flight-*")))
    while True:
        try:
            (folder / f"flight-{n:03d}").mkdir()
            return folder / f"flight-{n:03d}"
        except FileExistsError:
            n += 1


def recorded_flights(folder: Path) -> list[dict]:
    """The flights recorded in a folder: name, duration, how it ended."""
    out = []
    for path in sorted(folder.glob("flight-*/frames.json")) if folder.is_dir() else []:
        try:
            data = json.loads(path.read_text())
        except (OSError, ValueError):
            continue
        frames = data.get("frames") or [{"t": 0.0}]
        out.append({"name": path.parent.name, "duration": frames[-1]["t"], "ended": data.get("ended", "")})
    return out


DEFAULT_ALTITUDE = 1000.0  # m: the lowest a configuration's flight starts at (`mdao fly`), clear of the ground


def configured_altitude(ac) -> float:
    """The configuration's flight altitude, m: as given, or the ISA altitude of its given density."""
    from scipy.optimize import brentq

    from components.atmosphere.isa import H_MAX, H_MIN, isa

    f = ac.si.flight
    if f.altitude is not None:
        return float(f.altitude)
    low, high = H_MIN, min(H_MAX, 8.0e4)
    if not isa(high).density <= f.density <= isa(low).density:
        raise FlyError(f"{ac.path}: flight.density {f.density:g} kg/m^3 is outside the ISA's range")
    return float(brentq(lambda h: isa(h).density - f.density, low, high, xtol=1e-6))


def aircraft_simulation(config: Path, speed: float | None = None, altitude: float | None = None,
                        clearance: float = 0.0) -> LoadedSimulation:
    """A simulation of a configuration (aircraft.yaml or its folder) for `mdao fly` and `mdao modes`: its
    deck and mass (mdao.studies.simulate.aircraft_files), a flat Earth, trimmed in a steady glide (the
    configurations have no propulsion model) at `speed` (m/s; default the configuration's flight speed)
    and `altitude` (m; default its flight condition's: configured_altitude, raised to `clearance` for a
    flight that needs room below it) by its pitch control, which is found as the cockpit finds it
    (assign_levers, at the flight's angle of attack)."""
    from components.dynamics.simulate import InitialState

    from ..config import load_aircraft
    from ..config.loader import ConfigError, Problem
    from ..inputs import flight_state_of
    from ..studies.simulate import earth_of, vehicle_of

    config = Path(config)
    ac = load_aircraft(config)
    file = ac.path
    f = ac.si.flight
    if speed is None:
        speed = f.speed if f.speed is not None else flight_state_of(ac, f.mach).speed
    if altitude is None:
        altitude = max(configured_altitude(ac), clearance)
    names = [c.name for s in ac.config.surfaces for c in s.controls]
    if not names:
        raise ConfigError([Problem(str(file), "surfaces[].controls", None, "no control surface to fly with")])
    spec = {"name": f"{ac.name}_glide", "units": "m", "vehicle": {"aircraft": str(Path(file).resolve())}, "earth": "flat",
            "initial": {"altitude": altitude}, "controls": {n: 0.0 for n in names}, "duration": 1.0,
            "output_step": RECORD_STEP, "integrator": {"method": "rk4", "step": STEP}}
    probe = LoadedSimulation(Path(file).parent / "fly.yaml", Simulation.model_validate(spec))
    vehicle, earth = vehicle_of(probe), earth_of(probe)
    x = initial_vector(earth, InitialState(altitude=altitude, velocity_ned=(speed, 0.0, 0.0), euler=(0.0, f.alpha, 0.0)))
    levers, _ = assign_levers(vehicle, earth, x, spec["controls"], names)
    if "pitch" not in levers:
        raise ConfigError([Problem(str(file), "surfaces[].controls", None, "no control that pitches the aircraft")])
    pitch = levers["pitch"]
    spec["trim"] = {"kind": "glide", "speed": speed, "altitude": altitude, "flight_path": -3.0,
                    "controls": [{"name": pitch.control, "lower": pitch.lower, "upper": pitch.upper, "initial": 0.0}]}
    spec["controls"] = {n: 0.0 for n in names if n != pitch.control}
    return LoadedSimulation(probe.path, Simulation.model_validate(spec))
