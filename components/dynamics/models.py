"""Force models for the simulator: DAVE-ML aerodynamic (and inertia) files behind the one interface
`forces(air, controls) -> (F_b, M_b)` (components.dynamics.simulate).

DaveAero reads the AIAA S-119 standard names a DAVE-ML model declares:
- inputs trueAirspeed, angleOfAttack, angleOfSideslip, bodyAngularRate_Roll/Pitch/Yaw (any that the
  model has, converted to its declared units), and controls by their own names (in the model's units);
- outputs referenceWingArea/Span/Chord; body force coefficients aeroBodyForceCoefficient_X/Y/Z or,
  where the model gives wind-axis ones, totalCoefficientOfLift/Drag with aeroBodyForceCoefficient_Y;
  moment coefficients aeroBodyMomentCoefficient_Roll/Pitch/Yaw.
F = q S C_F; L = q S b C_l, M = q S c C_m, N = q S b C_n, about the model's moment reference; a
`moment_reference` offset (body axes, m, from the centre of mass to the reference) transfers them.
"""
from __future__ import annotations

import numpy as np
from numba.extending import register_jitable

from components.atmosphere.isa import isa_values

from .daveml import DaveMLError, DaveModel, LimitLog, read_daveml
from .rigid_body import MassProperties, cross
from .units import factor, to_si

ALPHA_RATE = "angleOfAttackRate"  # rad/s; fed where a model declares it (the project's decks do)
AIR_INPUTS = ("trueAirspeed", "angleOfAttack", "angleOfSideslip", "bodyAngularRate_Roll", "bodyAngularRate_Pitch",
              "bodyAngularRate_Yaw")


def mass_properties(model: DaveModel | str) -> MassProperties:
    """Mass and inertia (about the centre of mass, body axes) from an S-119 inertia file."""
    model = read_daveml(model) if not isinstance(model, DaveModel) else model
    values = model.evaluate()

    def si(name, default=None):
        try:
            key = model.var_id(name)
        except ValueError:
            if default is None:
                raise
            return default
        return to_si(values[key], model.variables[key].units)

    return MassProperties.from_moments(
        si("totalMass"), si("bodyMomentOfInertia_Roll"), si("bodyMomentOfInertia_Pitch"), si("bodyMomentOfInertia_Yaw"),
        si("bodyProductOfInertia_ZX", 0.0), si("bodyProductOfInertia_XY", 0.0), si("bodyProductOfInertia_YZ", 0.0))


class _Signals:
    """A DAVE-ML model's S-119 named signals resolved once: varIDs and SI factors of the inputs it reads
    and the outputs asked for, and which control names it accepts (the simulation asks at every step)."""

    def __init__(self, model: DaveModel, inputs, outputs):
        self.model = model
        found = {name: model.find(name) for name in (*inputs, *outputs)}
        self.inputs = [(name, found[name], 1.0 / factor(model.variables[found[name]].units))
                       for name in inputs if found[name] is not None]
        self.outputs = {name: (found[name], factor(model.variables[found[name]].units))
                        for name in outputs if found[name] is not None}
        self._accepted: dict[str, bool] = {}

    def controls(self, controls: dict) -> dict:
        accepted = self._accepted
        out = {}
        for name, value in controls.items():
            ok = accepted.get(name)
            if ok is None:
                ok = accepted[name] = self.model.accepts(name)
            if ok:
                out[name] = value
        return out

    def values(self, si_inputs: dict, controls: dict, warnings) -> dict:
        """Every variable (varID -> model units) for SI inputs (by S-119 name) and controls (model units)."""
        given = self.controls(controls)
        for name, key, to_model in self.inputs:
            given[key] = si_inputs[name] * to_model
        return self.model.evaluate(given, warnings)

    def evaluate(self, si_inputs: dict, controls: dict, warnings) -> dict:
        """The outputs asked for, SI, by name (an output the model does not declare is absent)."""
        values = self.values(si_inputs, controls, warnings)
        return {name: values[key] * to_si for name, (key, to_si) in self.outputs.items()}


_AERO_OUTPUTS = ("referenceWingArea", "referenceWingSpan", "referenceWingChord", "aeroBodyForceCoefficient_X",
                 "aeroBodyForceCoefficient_Y", "aeroBodyForceCoefficient_Z", "totalCoefficientOfLift",
                 "totalCoefficientOfDrag", "aeroBodyMomentCoefficient_Roll", "aeroBodyMomentCoefficient_Pitch",
                 "aeroBodyMomentCoefficient_Yaw")


class DaveAero:
    """Aerodynamic loads from a DAVE-ML model (see the module docstring). forces / moments switch either
    part off (a check case that keeps a model's damping but not its drag)."""

    def __init__(self, model: DaveModel | str, forces: bool = True, moments: bool = True,
                 moment_reference=(0.0, 0.0, 0.0)):
        self.model = read_daveml(model) if not isinstance(model, DaveModel) else model
        self.use_forces, self.use_moments = forces, moments
        self.moment_reference = np.asarray(moment_reference, float)
        self.signals = _Signals(self.model, AIR_INPUTS + (ALPHA_RATE,), _AERO_OUTPUTS)
        # a model with an angle-of-attack-rate input makes the equations implicit (state_derivatives solves them)
        self.uses_alpha_dot = any(name == ALPHA_RATE for name, _, _ in self.signals.inputs)
        if "referenceWingArea" not in self.signals.outputs:
            raise DaveMLError(f"{self.model.path.name}: no referenceWingArea, which the loads are scaled by")
        self.body_axes = "aeroBodyForceCoefficient_X" in self.signals.outputs
        self.warnings = LimitLog()

    def __call__(self, air, controls: dict):
        rates = air.rates_b
        out = self.signals.evaluate(
            {"trueAirspeed": air.speed, "angleOfAttack": air.alpha, "angleOfSideslip": air.beta,
             "bodyAngularRate_Roll": rates[0], "bodyAngularRate_Pitch": rates[1], "bodyAngularRate_Yaw": rates[2],
             ALPHA_RATE: air.alpha_dot},
            controls, self.warnings)
        coefficients = np.array([out.get(name, 0.0) for name in _AERO_OUTPUTS])
        if not self.body_axes:  # wind-axis lift and drag into body axes
            cl, cd = coefficients[6], coefficients[7]
            v_hat = air.velocity_b / air.speed if air.speed > 0 else np.array([1.0, 0.0, 0.0])
            lift_dir = np.array([np.sin(air.alpha), 0.0, -np.cos(air.alpha)])
            coefficients[3:6] = coefficients[3:6] * np.array([0.0, 1.0, 0.0]) - cd * v_hat + cl * lift_dir
        return aero_loads(air.dynamic_pressure, coefficients, self.moment_reference, self.use_forces, self.use_moments)


# the compiled loop calls the atmosphere by this name (components.dynamics._loop)
isa_values = register_jitable(isa_values)


@register_jitable
def aero_loads(dynamic_pressure: float, coefficients: np.ndarray, moment_reference: np.ndarray, use_forces: bool,
               use_moments: bool):
    """Body force (N) and moment about the centre of mass (N m) from the SI values of _AERO_OUTPUTS
    (area, span, chord, body force coefficients X Y Z, CL, CD, moment coefficients roll pitch yaw)."""
    q_area = dynamic_pressure * coefficients[0]
    force = q_area * coefficients[3:6] if use_forces else np.zeros(3)
    moment = np.zeros(3)
    if use_moments:
        moment = q_area * np.array([coefficients[1] * coefficients[8], coefficients[2] * coefficients[9],
                                    coefficients[1] * coefficients[10]]) + cross(moment_reference, force)
    return force, moment


class DavePropulsion:
    """Engine loads from an S-119 propulsion model: inputs altitudeMSL, mach and the model's own control
    inputs (e.g. powerLeverAngle, from the controls); outputs thrustBodyForce_X/Y/Z and
    thrustBodyMoment_Roll/Pitch/Yaw about the model's reference, transferred by `moment_reference`."""

    def __init__(self, model: DaveModel | str, moment_reference=(0.0, 0.0, 0.0)):
        self.model = read_daveml(model) if not isinstance(model, DaveModel) else model
        self.moment_reference = np.asarray(moment_reference, float)
        self.signals = _Signals(self.model, ("altitudeMSL", "mach"),
                                [f"thrustBodyForce_{a}" for a in "XYZ"]
                                + [f"thrustBodyMoment_{a}" for a in ("Roll", "Pitch", "Yaw")])
        self.warnings = LimitLog()

    def __call__(self, air, controls: dict):
        out = self.signals.evaluate({"altitudeMSL": air.place.altitude, "mach": air.mach}, controls, self.warnings)
        force = np.array([out.get(f"thrustBodyForce_{a}", 0.0) for a in "XYZ"])
        moment = np.array([out.get(f"thrustBodyMoment_{a}", 0.0) for a in ("Roll", "Pitch", "Yaw")])
        return force, moment + cross(self.moment_reference, force)


class Combined:
    """The sum of several force models (aerodynamics and propulsion)."""

    def __init__(self, *parts):
        self.parts = parts
        self.uses_alpha_dot = any(getattr(p, "uses_alpha_dot", False) for p in parts)

    @property
    def warnings(self) -> list[str]:
        return [m for p in self.parts for m in model_warnings(p)]

    def __call__(self, air, controls: dict):
        force, moment = np.zeros(3), np.zeros(3)
        for part in self.parts:
            f, m = part(air, controls)
            force, moment = force + f, moment + m
        return force, moment


def f16(aero_path, prop_path, inertia_path, cg_percent_mac: float = 25.0):
    """The NASA check cases' F-16 (TM-2015-218675): mass properties from its inertia file with the CG
    at `cg_percent_mac`, aerodynamics and thrust about the 35 % MAC moment reference transferred to the CG
    (the F-16 data's instruction: bodyPositionOfCmWrtMrc from the inertia file)."""
    from .simulate import Vehicle

    inertia = read_daveml(inertia_path)
    values = inertia.evaluate({"vrsPositionOfCM": cg_percent_mac})
    offset = np.array([to_si(values[inertia.var_id(f"bodyPositionOfCmWrtMrc_{a}")], "ft") for a in "XYZ"])
    # bodyPositionOfCmWrtMrc: the CM relative to the MRC (x forward); the MRC relative to the CM is its negative
    mass = mass_properties(inertia)
    forces = Combined(DaveAero(aero_path, moment_reference=-offset), DavePropulsion(prop_path, moment_reference=-offset))
    return Vehicle(mass, forces, "F-16 (NASA TM-2015-218675)")


SEA_LEVEL_DENSITY = 1.225  # kg/m^3, for the equivalent airspeed
_CONTROLLER_STATES = ("altitudeMsl", "equivalentAirspeed", "angleOfAttack", "angleOfSideslip", "eulerAngle_Roll",
                      "eulerAngle_Pitch", "eulerAngle_Yaw", "bodyAngularRate_Roll", "bodyAngularRate_Pitch",
                      "bodyAngularRate_Yaw")


class DaveController:
    """A DAVE-ML control law in the loop (e.g. the check cases' F16_control.dml: stability augmentation
    and autopilot): each evaluation feeds it the vehicle's state by S-119 names (altitudeMsl,
    equivalentAirspeed, angleOfAttack, angleOfSideslip, eulerAngle_Roll/Pitch/Yaw, bodyAngularRate_*)
    and the commands among the controls, and passes its outputs (surface deflections, throttle) on to
    the plant's force model with the other controls."""

    def __init__(self, law: DaveModel | str, plant):
        self.law = read_daveml(law) if not isinstance(law, DaveModel) else law
        self.plant = plant
        self.uses_alpha_dot = getattr(plant, "uses_alpha_dot", False)
        self.signals = _Signals(self.law, _CONTROLLER_STATES, ())
        self.command_names = [(k, self.law.variables[k].name) for k in self.law.outputs]
        self.warnings = LimitLog()

    def commands(self, air, controls: dict) -> dict:
        """The law's outputs (its units) by name, for this state and these commands."""
        yaw, pitch, roll = air.euler
        states = {"altitudeMsl": air.place.altitude,
                  "equivalentAirspeed": air.speed * np.sqrt(air.density / SEA_LEVEL_DENSITY),
                  "angleOfAttack": air.alpha, "angleOfSideslip": air.beta, "eulerAngle_Roll": roll,
                  "eulerAngle_Pitch": pitch, "eulerAngle_Yaw": yaw % (2 * np.pi),
                  "bodyAngularRate_Roll": air.rates_b[0], "bodyAngularRate_Pitch": air.rates_b[1],
                  "bodyAngularRate_Yaw": air.rates_b[2]}
        values = self.signals.values(states, controls, self.warnings)
        return {name: values[key] for key, name in self.command_names}

    def __call__(self, air, controls: dict):
        return self.plant(air, {**controls, **self.commands(air, controls)})


def model_warnings(model) -> list[str]:
    """Every clamped range a force model (or a combination, or a controlled plant) met in a run."""
    log = getattr(model, "warnings", None)
    if isinstance(log, LimitLog):
        own = [f"{getattr(getattr(model, 'model', None) or getattr(model, 'law', None), 'path', '?').name}: {m}"
               for m in log.messages()]
    elif isinstance(log, list):
        own = list(log)
    else:
        own = []
    return own + (model_warnings(model.plant) if hasattr(model, "plant") else [])


def force_models(model) -> list:
    """A force model and everything inside it (parts of a combination, the plant under a controller)."""
    if model is None:
        return []
    found = [model]
    for inner in list(getattr(model, "parts", ())) + ([model.plant] if hasattr(model, "plant") else []):
        found += force_models(inner)
    return found


def limit_logs(model) -> list[LimitLog]:
    """The limit logs of a force model and of everything inside it."""
    return [m.warnings for m in force_models(model) if isinstance(getattr(m, "warnings", None), LimitLog)]
