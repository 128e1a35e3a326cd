"""The fixed-step RK4 simulation compiled whole with numba, for vehicles made of DAVE-ML models.

simulate(method="rk4") takes this path by itself when it can (`plan` returns None otherwise and the
Python path runs): the force model is a DaveAero with body-axis coefficients and/or a DavePropulsion
(alone or in a Combined), there is no wind and no controller in the loop, the Earth is flat or
WGS-84 rotating, and every model input without an initial value is fed. The equations are the same
functions the Python path calls (rigid_body, earth, isa_values, air_angles, aero_loads are written
so that numba compiles them as they stand) and each DAVE-ML file's calculations are the same
generated code, on one array (daveml.array_program_source); the tests hold the two paths together.

Controls are sampled in Python before the run at every Runge-Kutta stage time (the schedule is any
callable), so the compiled loop needs no callback. Clamped look-ups are counted in the loop and
handed to each model's limit log afterwards, as the Python path logs them.
Each vehicle's code (its models' generated calculations and the loop that calls them) is written
once to a Python file in the cache folder (named by a hash of its text and of the kernel sources) and
compiled by numba with its on-disk cache: the first run of a vehicle compiles for about 15 s, every
later run, in any process, loads it in well under a second.
"""
from __future__ import annotations

import functools
import hashlib
import importlib.util
import os
import sys
import tempfile
from pathlib import Path

import numpy as np
from numba import njit

from .daveml import UngriddedTable, array_program_source
from .earth import FlatEarth, RotatingEarth
from .simulate import rk4_steps
from .models import _AERO_OUTPUTS, AIR_INPUTS, Combined, DaveAero, DavePropulsion

_LOOP = Path(__file__).with_name("_loop.py")
_PROP_INPUTS = ("altitudeMSL", "mach")
_PROP_OUTPUTS = tuple(f"thrustBodyForce_{a}" for a in "XYZ") + tuple(f"thrustBodyMoment_{a}" for a in ("Roll", "Pitch", "Yaw"))
OK, NON_FINITE, OUT_OF_ATMOSPHERE = 0, 1, 2


@njit(cache=True)
def _bisect(grid, x):
    return np.searchsorted(grid, x, side="right")


@njit(cache=True)
def _no_piece(owner):
    if len(owner) >= 0:  # always: numba needs a typed return below
        raise ValueError("a DAVE-ML piecewise has no piece that applies")
    return 0.0


class _Part:
    """One DAVE-ML model as arrays: its variable vector with initial values, where the named inputs
    and the controls go (with the SI-to-model factors), where the named outputs come from."""

    def __init__(self, signals, input_names, output_names, control_names, name: str):
        model = signals.model
        keys = list(model.variables)
        slot = {k: i for i, k in enumerate(keys)}
        self.source, self.pool, self.clamps = array_program_source(model, name)
        self.base = np.array([model.variables[k].initial if model.variables[k].initial is not None else np.nan
                              for k in keys])
        by_name = {name: (key, factor) for name, key, factor in signals.inputs}
        self.in_slot = np.array([slot[by_name[n][0]] if n in by_name else -1 for n in input_names], dtype=np.int64)
        self.in_factor = np.array([by_name[n][1] if n in by_name else 0.0 for n in input_names])
        accepted = [signals.model.accepts(c) for c in control_names]
        self.ctrl_slot = np.array([slot[model.var_id(c)] if ok else -1 for c, ok in zip(control_names, accepted)],
                                  dtype=np.int64)
        self.out_slot = np.array([slot[signals.outputs[n][0]] if n in signals.outputs else -1 for n in output_names],
                                 dtype=np.int64)
        self.out_factor = np.array([signals.outputs[n][1] if n in signals.outputs else 0.0 for n in output_names])
        self.clamp_count = np.zeros(len(self.clamps), dtype=np.int64)
        self.clamp_far = np.array([bound for _, _, bound in self.clamps], dtype=float)
        fed_slots = set(self.in_slot[self.in_slot >= 0]) | set(self.ctrl_slot[self.ctrl_slot >= 0])
        self.unfed = [model.variables[k].name for k in model._required_inputs if slot[k] not in fed_slots]

    def log(self, limit_log):
        """The run's clamps into the model's LimitLog (one entry per variable and limit)."""
        for (name, what, bound), count, far in zip(self.clamps, self.clamp_count, self.clamp_far):
            if count:
                entry = limit_log.entries.setdefault((name, what), [0, float(far), bound])
                entry[0] += int(count)
                if abs(far - bound) > abs(entry[1] - bound):
                    entry[1] = float(far)


def sample_controls(schedule, times: np.ndarray, h: float):
    """The control names the schedule ever gives and their values at every Runge-Kutta stage time
    (steps x 3 stages (start, middle, end) x names; NaN where a name is not given, so the model's
    initial value applies, as in the Python path)."""
    start, size, _ = rk4_steps(times, h)
    samples = [[schedule(t), schedule(t + 0.5 * dt), schedule(t + dt)] for t, dt in zip(start, size)]
    names = sorted({name for stages in samples for values in stages for name in values})
    return names, _stage_array(samples, names)


def stage_controls(schedule, start: np.ndarray, size: np.ndarray, names: list[str]) -> np.ndarray:
    """The controls of given steps (start, size) at their three stage times, laid out as sample_controls
    lays them out (a run flown in pieces, mdao fly, samples each piece so)."""
    return _stage_array([[schedule(t), schedule(t + 0.5 * dt), schedule(t + dt)] for t, dt in zip(start, size)],
                        names)


def _stage_array(samples: list, names: list[str]) -> np.ndarray:
    controls = np.full((len(samples), 3, len(names)), np.nan)
    for s, stages in enumerate(samples):
        for stage, values in enumerate(stages):
            for k, name in enumerate(names):
                if name in values:
                    controls[s, stage, k] = values[name]
    return controls


def plan(vehicle, earth, wind, control_names: list[str]):
    """The compiled run's parts, or None where the Python path must fly (see the module docstring)."""
    if wind is not None or not isinstance(earth, (FlatEarth, RotatingEarth)):
        return None
    forces = vehicle.forces
    parts = list(forces.parts) if isinstance(forces, Combined) else ([] if forces is None else [forces])
    aero = [p for p in parts if isinstance(p, DaveAero)]
    prop = [p for p in parts if isinstance(p, DavePropulsion)]
    if len(aero) + len(prop) != len(parts) or len(aero) > 1 or len(prop) > 1:
        return None
    if aero and (not aero[0].body_axes or aero[0].uses_alpha_dot):  # the loop feeds no alpha-dot
        return None
    names = list(control_names)
    if any(isinstance(t, UngriddedTable) for p in aero + prop for t in p.model.tables.values()):
        return None
    built = {}
    if aero:
        built["aero"] = (aero[0], _Part(aero[0].signals, AIR_INPUTS, _AERO_OUTPUTS, names, "program_aero"))
    if prop:
        built["prop"] = (prop[0], _Part(prop[0].signals, _PROP_INPUTS, _PROP_OUTPUTS, names, "program_prop"))
    if any(part.unfed for _, part in built.values()):
        return None
    return names, built


def cache_dir() -> Path:
    """$MDAO_AERO_COMPILED, else $XDG_CACHE_HOME/mdao-aero/compiled, else ~/.cache/mdao-aero/compiled."""
    if os.environ.get("MDAO_AERO_COMPILED"):
        return Path(os.environ["MDAO_AERO_COMPILED"])
    return Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache")) / "mdao-aero" / "compiled"


@functools.lru_cache(maxsize=1)
def _kernel_digest() -> str:
    """Hash of the sources the compiled loop is built from: numba's disk cache checks only the
    generated file, so a change to any of these must give that file a new name."""
    digest = hashlib.sha256()
    digest.update(_LOOP.read_bytes())
    for name in (__name__, "components.dynamics.rigid_body", "components.dynamics.earth", "components.dynamics.models",
                 "components.atmosphere.isa"):
        module = importlib.import_module(name)
        digest.update(Path(module.__file__).read_bytes())
    return digest.hexdigest()[:16]


VEHICLE_COMPILE_SECONDS = 20  # measured: the F-16 check case's first flight 18.5 s, then 1.6 s
_MODULES: dict = {}  # file name -> loaded module (one compile per vehicle per process)


def _vehicle_module(built: dict):
    """The generated module of this vehicle's programs and loop, written to the cache on first use."""
    lines = [f"# generated by {__name__} (kernel {_kernel_digest()}): a vehicle's DAVE-ML calculations and its RK4 loop",
             _LOOP.read_text(), f"from {__name__} import _bisect, _no_piece", ""]
    for kind in ("aero", "prop"):
        name = f"program_{kind}"
        if kind in built:
            lines += ["", "", "@njit(cache=True)", built[kind][1].source]
        else:
            lines += ["", "", "@njit(cache=True)", f"def {name}(v, k, clamp_count, clamp_far):", "    return 0"]
    lines += ["", "", "aero_program, prop_program = program_aero, program_prop", ""]
    text = "\n".join(lines)
    module_name = "mdao_vehicle_" + hashlib.sha256(text.encode()).hexdigest()[:20]
    if module_name in _MODULES:
        return _MODULES[module_name]
    folder = cache_dir()
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError:  # a read-only home: compile in a private temporary folder instead
        folder = Path(tempfile.mkdtemp(prefix="mdao-aero-compiled-"))
    path = folder / f"{module_name}.py"
    if not path.exists():
        from components.kernels import say

        say(f"mdao: compiling this vehicle's simulation loop into the cache, once (about {VEHICLE_COMPILE_SECONDS} s "
            "on 2 cores)")
        temporary = path.with_suffix(f".{os.getpid()}.tmp")
        temporary.write_text(text)
        os.replace(temporary, path)  # atomic: a parallel run never imports half a file
    spec = importlib.util.spec_from_file_location(module_name, path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[module_name] = module
    spec.loader.exec_module(module)
    _MODULES[module_name] = module
    return module


def fly(vehicle, earth, x0: np.ndarray, times: np.ndarray, h: float, controls: np.ndarray, planned):
    """Run the compiled RK4: planned = plan(...), controls from sample_controls. Returns (states,
    status, time of the status)."""
    start, size, record = rk4_steps(times, h)
    return fly_steps(vehicle, earth, x0, start, size, record, controls, planned)


def fly_steps(vehicle, earth, x0: np.ndarray, start: np.ndarray, size: np.ndarray, record: np.ndarray,
              controls: np.ndarray, planned):
    """The compiled RK4 over given steps (start time, size; the state kept after each step marked in
    `record`), controls (steps x 3 stages x names) as sample_controls lays them out: a run in pieces
    (mdao fly) takes the same steps as one. Returns (x0 and the kept states, status, its time)."""
    _, built = planned
    empty_i, empty_f = np.full(0, -1, dtype=np.int64), np.zeros(0)
    args = [isinstance(earth, RotatingEarth), float(getattr(earth, "g", 0.0)), vehicle.mass.mass,
            vehicle.mass.inertia, vehicle.mass.inverse]
    for kind in ("aero", "prop"):
        if kind in built:
            model, part = built[kind]
            args += [True, part.base, part.pool, part.in_slot, part.in_factor, part.ctrl_slot, part.out_slot, part.out_factor,
                     model.moment_reference]
            if kind == "aero":
                args += [model.use_forces, model.use_moments]
            args += [part.clamp_count, part.clamp_far]
        else:
            args += [False, np.zeros(1), np.zeros(1), empty_i, empty_f, empty_i, empty_i, empty_f, np.zeros(3)]
            if kind == "aero":
                args += [True, True]
            args += [np.zeros(0, dtype=np.int64), np.zeros(0)]
    states, status, when = _vehicle_module(built).fly(x0, start, size, record, controls, tuple(args))
    for model, part in built.values():
        part.log(model.warnings)
    return states, status, when
