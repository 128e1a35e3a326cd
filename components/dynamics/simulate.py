"""Time simulation of a rigid vehicle over an Earth model, with S-119 named outputs.

A vehicle is its mass properties and a force model: `forces(air, controls) -> (F_b, M_b)` in body
axes (N, N m about the centre of mass), from the air data of the moment (AirData below). Aerodynamic,
propulsive and gravity-free models all fit (components.dynamics.models: DAVE-ML files, linear
derivative sets; the project's own aircraft in the next stage).

Integrators: scipy's solve_ivp (DOP853 by default, tolerances given) with a ground-contact event, or
a fixed-step classical Runge-Kutta (RK4) for deterministic runs and replay. Outputs are sampled at
fixed times and named as AIAA S-119 and NASA TM-2015-218675's check-case files name them, in their
units (ft, deg, ...), so a comparison selects columns by name.
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import Callable

import numpy as np
from scipy.integrate import solve_ivp

from components.atmosphere.isa import AtmosphereError, isa

from .earth import FlatEarth, Place, RotatingEarth, geopotential_altitude
from .rigid_body import (MassProperties, air_angles, cross, dcm_from_euler, dcm_from_quaternion, derivatives, euler_from_dcm,
                         quaternion_from_dcm)
from .units import DEG, FT, LBF, SLUG


class SimulationError(ValueError):
    """A run that cannot start or continue; the message says why and when."""


@dataclass(frozen=True)
class AirData:
    """The air relative to the vehicle at one moment (no wind): SI, rad."""

    time: float
    place: Place
    velocity_b: np.ndarray  # Earth-relative (= air-relative) velocity, body axes, m/s
    speed: float
    alpha: float
    beta: float
    rates_b: np.ndarray  # body rates relative to the Earth (the air mass), rad/s
    density: float
    speed_of_sound: float
    temperature: float
    pressure: float
    alpha_dot: float = 0.0  # rad/s, for models with alpha-dot derivatives (see state_derivatives)
    euler: tuple = (0.0, 0.0, 0.0)  # yaw, pitch, roll of the body w.r.t. local NED, rad (for controllers)

    @property
    def dynamic_pressure(self) -> float:
        return 0.5 * self.density * self.speed**2

    @property
    def mach(self) -> float:
        return self.speed / self.speed_of_sound


@dataclass
class Vehicle:
    mass: MassProperties
    forces: Callable[[AirData, dict], tuple[np.ndarray, np.ndarray]] | None = None  # None: no loads
    name: str = "vehicle"


@dataclass(frozen=True)
class InitialState:
    """Geodetic latitude, longitude (rad), altitude (m); Earth-relative velocity in local NED (m/s);
    3-2-1 Euler angles of the body w.r.t. local NED (rad); body rates w.r.t. the inertial frame (rad/s)."""

    latitude: float = 0.0
    longitude: float = 0.0
    altitude: float = 0.0
    velocity_ned: tuple = (0.0, 0.0, 0.0)
    euler: tuple = (0.0, 0.0, 0.0)  # yaw, pitch, roll
    rates: tuple = (0.0, 0.0, 0.0)


@dataclass
class Result:
    times: np.ndarray
    states: np.ndarray  # (n, 13)
    outputs: dict = field(default_factory=dict)  # S-119 name -> (n,) array
    message: str = ""


def initial_vector(earth, init: InitialState) -> np.ndarray:
    r_i = earth.initial_position(init.latitude, init.longitude, init.altitude)
    place = earth.place(0.0, r_i)
    c_bn = dcm_from_euler(*init.euler)
    c_bi = c_bn @ place.C_in.T
    v_i = place.C_in @ np.asarray(init.velocity_ned, float) + cross(earth.omega, r_i)
    x = np.empty(13)
    x[0:3] = r_i
    x[3:6] = c_bi @ v_i
    x[6:10] = quaternion_from_dcm(c_bi)
    x[10:13] = init.rates
    return x


def air_data(earth, t: float, x: np.ndarray, wind=None) -> AirData:
    """The air data of state x at time t; wind(t) -> (NED, body) air-mass velocity (m/s) or None."""
    r_i, v_b, q, w = x[0:3], x[3:6], x[6:10], x[10:13]
    c_bi = dcm_from_quaternion(q)
    place = earth.place(t, r_i)
    v_rel = v_b - c_bi @ cross(earth.omega, r_i)
    if wind is not None:
        ned, body = wind(t)
        v_rel = v_rel - c_bi @ (place.C_in @ ned) - body
    speed, alpha, beta = air_angles(v_rel)
    try:
        atm = isa(geopotential_altitude(place.altitude))
    except AtmosphereError as exc:
        raise SimulationError(f"t = {t:.3f} s: {exc}") from None
    return AirData(t, place, v_rel, speed, alpha, beta, w - c_bi @ earth.omega, atm.density, atm.speed_of_sound,
                   atm.temperature, atm.pressure, 0.0, euler_from_dcm(c_bi @ place.C_in))


def _loads(vehicle: Vehicle, air: AirData, controls: dict):
    if vehicle.forces is None:
        return np.zeros(3), np.zeros(3)
    return vehicle.forces(air, controls)


def state_derivatives(vehicle: Vehicle, earth, t: float, x: np.ndarray, controls: dict, inverse=None,
                      wind=None) -> np.ndarray:
    """dx/dt of the 13-state rigid body with the vehicle's loads. A model whose loads depend on the rate
    of the angle of attack (`uses_alpha_dot`) makes the equations implicit; as those loads are linear in
    alpha-dot, two evaluations (alpha-dot 0 and 1) give the exact solution of
    alpha_dot = (u w_dot - w u_dot) / (u^2 + w^2) with the body accelerations the loads produce."""
    return derivatives_and_air(vehicle, earth, t, x, controls, inverse, wind)[0]


def derivatives_and_air(vehicle: Vehicle, earth, t: float, x: np.ndarray, controls: dict, inverse=None,
                        wind=None) -> tuple[np.ndarray, AirData]:
    """state_derivatives, and the air data with the angle-of-attack rate they imply (0 for models without
    alpha-dot terms): what an instrument or an output of the loads at x must use."""
    inverse = vehicle.mass.inverse if inverse is None else inverse
    air = air_data(earth, t, x, wind)
    g = earth.gravitation(t, x[0:3])
    force, moment = _loads(vehicle, air, controls)
    dx0 = derivatives(x, force, moment, g, vehicle.mass, inverse)
    if not getattr(vehicle.forces, "uses_alpha_dot", False):
        return dx0, air
    force, moment = _loads(vehicle, dataclasses.replace(air, alpha_dot=1.0), controls)
    dx1 = derivatives(x, force, moment, g, vehicle.mass, inverse)
    u, w = air.velocity_b[0], air.velocity_b[2]
    r0 = (u * dx0[5] - w * dx0[3]) / (u * u + w * w)
    r1 = (u * dx1[5] - w * dx1[3]) / (u * u + w * w)
    alpha_dot = r0 / (1.0 - (r1 - r0))
    return dx0 + alpha_dot * (dx1 - dx0), dataclasses.replace(air, alpha_dot=alpha_dot)


def simulate(vehicle: Vehicle, earth, init: InitialState, t_end: float, dt_out: float, method: str = "DOP853",
             rtol: float = 1e-10, atol: float = 1e-10, step: float | None = None, controls=None,
             stop_at_ground: bool = True, wind=None, progress=None, compiled: bool = True,
             stop_outside_tables: bool = False) -> Result:
    """Fly from `init` to t_end, sampling every dt_out. method: a solve_ivp method, or 'rk4' with a fixed
    `step` (default dt_out). controls(t) -> dict of control values (default none); wind(t) -> (NED, body)
    air-mass velocity, m/s (components.dynamics.inputs.wind_field; default still air); progress(t), if
    given, is called as simulated time advances (the caller draws a bar; the kernel prints nothing).
    stop_outside_tables ends the run (an event for solve_ivp; after the step for 'rk4') where a model
    first clamps a value to its table or variable range, with the message naming it, instead of
    clamping and logging. With 'rk4', a vehicle of DAVE-ML models flies compiled
    (components.dynamics.compiled: the same equations; the F-16 for 60 s at 100 Hz in 0.15 s against
    2.4 s) unless `compiled` is False or the run needs the Python path."""
    if t_end <= 0 or dt_out <= 0:
        raise SimulationError(f"t_end {t_end} and dt_out {dt_out} must be positive")
    schedule = controls or (lambda t: {})
    inverse = vehicle.mass.inverse
    x0 = initial_vector(earth, init)

    reported = [0.0]

    def rhs(t, x):
        if progress is not None and t >= reported[0] + 0.01 * t_end:
            reported[0] = t
            progress(t)
        return state_derivatives(vehicle, earth, t, x, schedule(t), inverse, wind)

    times = np.round(np.arange(0.0, t_end + 0.5 * dt_out, dt_out), 12)
    leaving = _leaving_tables(vehicle, earth, schedule, wind) if stop_outside_tables else None
    planned = None
    if method == "rk4" and compiled and leaving is None and wind is None:
        from . import compiled as fast

        control_names, control_values = fast.sample_controls(schedule, times, step or dt_out)
        planned = fast.plan(vehicle, earth, wind, control_names)
    if planned is not None:
        states, status, when = fast.fly(vehicle, earth, x0, times, step or dt_out, control_values, planned)
        if status == fast.NON_FINITE:
            raise SimulationError(f"the state became non-finite at t = {when:.3f} s")
        if status == fast.OUT_OF_ATMOSPHERE:
            raise SimulationError(f"t = {when:.3f} s: altitude outside the ISA model's range")
        message = ""
        if progress is not None:
            progress(t_end)
    elif method == "rk4":
        h = step or dt_out
        states, message = _rk4(rhs, x0, times, h, leaving)
    else:
        def ground(t, x):
            return earth.place(t, x[0:3]).altitude

        ground.terminal, ground.direction = True, -1
        events = [ground] if stop_at_ground and init.altitude > 0 else []
        if leaving is not None:
            seen = [""]

            def inside(t, x):  # a step function: solve_ivp's root finder closes in on the jump
                names = leaving(t, x)
                seen[0] = names or seen[0]  # the root may land on the inside: keep what was found outside
                return -1.0 if names else 1.0

            inside.terminal, inside.direction = True, -1
            events.append(inside)
        sol = solve_ivp(rhs, (0.0, times[-1]), x0, method=method, t_eval=times, rtol=rtol, atol=atol,
                        events=events or None)
        if sol.status < 0:
            raise SimulationError(f"integration failed at t = {sol.t[-1]:.3f} s: {sol.message}")
        message = ""
        if sol.status == 1:
            fired = next(k for k, e in enumerate(sol.t_events) if len(e))
            message = "ground contact"
            if leaving is not None and events[fired] is inside:
                t_out, x_out = float(sol.t_events[fired][0]), sol.y_events[fired][0]
                message = f"left a model's range at t = {t_out:.3f} s: {leaving(t_out, x_out) or seen[0]}"
        states = sol.y.T
        times = sol.t
    result = Result(times[: len(states)], states, message=message)
    result.outputs = outputs(vehicle, earth, result.times, result.states, schedule, wind)
    return result


def _leaving_tables(vehicle, earth, schedule, wind):
    """leaving(t, x) -> '' inside every model's ranges, else the names of the values a model would clamp
    there (the probe's own clamps are taken back out of the logs, so the run's log stays the run's)."""
    from .models import limit_logs

    logs = limit_logs(vehicle.forces) if vehicle.forces is not None else []

    def leaving(t, x):
        before = [{k: list(v) for k, v in log.entries.items()} for log in logs]
        _loads(vehicle, air_data(earth, t, x, wind), schedule(t))
        new = []
        for log, old in zip(logs, before):
            new += [f"{name} {what} {bound:g}" for (name, what), (count, _, bound) in log.entries.items()
                    if count != old.get((name, what), [0])[0]]
            log.entries = old
        return "; ".join(new)

    return leaving


def rk4_step(rhs, t: float, x: np.ndarray, dt: float) -> np.ndarray:
    """One classical Runge-Kutta step of dx/dt = rhs(t, x): the one formula of every fixed-step run in
    Python (simulate's, and the live flight's, which its recording must reproduce to the last bit)."""
    k1 = rhs(t, x)
    k2 = rhs(t + 0.5 * dt, x + 0.5 * dt * k1)
    k3 = rhs(t + 0.5 * dt, x + 0.5 * dt * k2)
    k4 = rhs(t + dt, x + dt * k3)
    return x + dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)


def _rk4(rhs, x0, times, h, leaving=None):
    """Classical fixed-step Runge-Kutta over rk4_steps; with `leaving`, the run ends after the first
    step that ends outside a model's range (the result keeps the output times before it, as
    solve_ivp's terminal events do)."""
    states = [x0]
    x = x0.copy()
    for t, dt, at_output in zip(*rk4_steps(times, h)):
        x = rk4_step(rhs, t, x, dt)
        outside = leaving(t + dt, x) if leaving is not None else ""
        if outside:
            return np.array(states), f"left a model's range at t = {t + dt:.3f} s: {outside}"
        if at_output:
            if not np.all(np.isfinite(x)):
                raise SimulationError(f"the state became non-finite at t = {t + dt:.3f} s")
            states.append(x.copy())
    return np.array(states), ""


def rk4_steps(times: np.ndarray, h: float):
    """The fixed steps (start, size) of at most h that land exactly on every output time, and which
    step ends at an output time: the one stepping rule of the Python and the compiled RK4."""
    start, size, record = [], [], []
    t = 0.0
    for t_next in times[1:]:
        while t < t_next - 1e-12:
            dt = min(h, t_next - t)
            start.append(t)
            size.append(dt)
            record.append(False)
            t += dt
        record[-1] = True
    return np.array(start), np.array(size), np.array(record)


def outputs(vehicle: Vehicle, earth, times: np.ndarray, states: np.ndarray, schedule, wind=None) -> dict:
    """The S-119 named time histories (check-case units: ft, ft/s, deg, deg/s, slug/ft^3, lbf, ...)."""
    rows = []
    alpha_dot = getattr(vehicle.forces, "uses_alpha_dot", False)
    for t, x in zip(times, states):
        air = derivatives_and_air(vehicle, earth, t, x, schedule(t), None, wind)[1] if alpha_dot else air_data(earth, t, x, wind)
        c_bi = dcm_from_quaternion(x[6:10])
        place = air.place
        c_bn = c_bi @ place.C_in
        yaw, pitch, roll = euler_from_dcm(c_bn)
        v_i = c_bi.T @ x[3:6]
        v_ned = place.C_in.T @ earth.earth_fixed_velocity(t, x[0:3], v_i)
        force, moment = _loads(vehicle, air, schedule(t))
        g = earth.gravitation(t, x[0:3])
        row = {"time": t}
        for k, axis in enumerate("XYZ"):
            row[f"eiPosition_ft_{axis}"] = x[k] / FT
            row[f"gePosition_ft_{axis}"] = place.r_fixed[k] / FT
            row[f"eiVelocity_ft_s_{axis}"] = v_i[k] / FT
            row[f"feVelocity_ft_s_{axis}"] = v_ned[k] / FT
        row.update({
            "altitudeMsl_ft": place.altitude / FT, "longitude_deg": place.longitude / DEG,
            "latitude_deg": place.latitude / DEG, "localGravity_ft_s2": float(np.sqrt(g @ g)) / FT,
            "eulerAngle_deg_Yaw": yaw / DEG, "eulerAngle_deg_Pitch": pitch / DEG, "eulerAngle_deg_Roll": roll / DEG,
            "altitudeRateWrtMsl_ft_min": -v_ned[2] / FT * 60.0, "speedOfSound_ft_s": air.speed_of_sound / FT,
            "airDensity_slug_ft3": air.density / (SLUG / FT**3), "ambientPressure_lbf_ft2": air.pressure / (LBF / FT**2),
            "ambientTemperature_dgR": air.temperature * 1.8, "mach": air.mach,
            "dynamicPressure_lbf_ft2": air.dynamic_pressure / (LBF / FT**2),
            "trueAirspeed_nmi_h": air.speed / (1852.0 / 3600.0),
            "angleOfAttack_deg": air.alpha / DEG, "angleOfSideslip_deg": air.beta / DEG,
        })
        for k, axis in enumerate(("Roll", "Pitch", "Yaw")):
            row[f"bodyAngularRateWrtEi_deg_s_{axis}"] = x[10 + k] / DEG
        for k, axis in enumerate("XYZ"):
            row[f"aero_bodyForce_lbf_{axis}"] = force[k] / LBF
        for k, axis in enumerate("LMN"):
            row[f"aero_bodyMoment_ftlbf_{axis}"] = moment[k] / (FT * LBF)
        rows.append(row)
    return {k: np.array([r[k] for r in rows]) for k in rows[0]}


__all__ = ["AirData", "FlatEarth", "InitialState", "Result", "RotatingEarth", "SimulationError", "Vehicle",
           "air_data", "derivatives_and_air", "rk4_step", "initial_vector", "outputs", "simulate"]
