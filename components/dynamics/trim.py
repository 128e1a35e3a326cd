"""Trim: the controls and attitude that hold a steady flight condition, by scipy least squares.

Conditions (Stevens, Lewis & Johnson, Aircraft Control and Simulation, 3rd ed., sec. 3.6):
- straight flight at flight-path angle gamma (level, climb or glide): wings level;
- steady coordinated turn at turn rate psi_dot (sideslip 0, bank free);
- symmetric pull-up at load factor n (pitch rate (n - 1) g / V, wings level).
Unknowns are the angle of attack, sideslip or bank, and the controls named (each within its limits);
the pitch attitude follows from the flight-path constraint, so no unknown can sit on the Euler
singularity. The residuals are the six body-axis accelerations (linear in m/s^2, angular in rad/s^2
scaled by the vehicle's size) of the rigid body over a local flat frame at the trim place, with that
place's gravitation. A trim whose residuals stay above the tolerance fails with every residual named.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import least_squares

from .earth import FlatEarth
from .rigid_body import cross, dcm_from_euler, derivatives
from .simulate import InitialState, SimulationError, Vehicle, air_data

RESIDUALS = ("u_dot", "v_dot", "w_dot", "p_dot", "q_dot", "r_dot")


class TrimError(SimulationError):
    """No trim within the controls' limits; the message lists the residuals."""


@dataclass(frozen=True)
class Control:
    name: str
    lower: float
    upper: float
    initial: float = 0.0


@dataclass
class Trim:
    alpha: float  # rad
    beta: float
    euler: tuple  # yaw, pitch, roll (rad)
    rates: np.ndarray  # body rates w.r.t. the local frame, rad/s
    controls: dict
    residuals: dict  # name -> value (m/s^2, rad/s^2)
    speed: float
    altitude: float
    cost: float
    initial: InitialState = field(default=None)


def _pitch(alpha, beta, phi, gamma):
    """Pitch attitude for flight-path angle gamma (Stevens & Lewis eq. 3.6-4)."""
    a = np.cos(alpha) * np.cos(beta)
    b = np.sin(phi) * np.sin(beta) + np.cos(phi) * np.sin(alpha) * np.cos(beta)
    return np.arctan2(a * b + np.sin(gamma) * np.sqrt(max(a * a - np.sin(gamma) ** 2 + b * b, 0.0)),
                      a * a - np.sin(gamma) ** 2)


def trim(vehicle: Vehicle, controls: list[Control], speed: float, altitude: float, heading: float = 0.0,
         gamma: float = 0.0, turn_rate: float = 0.0, load_factor: float = 1.0, latitude: float = 0.0,
         longitude: float = 0.0, gravity: float | None = None, fixed: dict | None = None,
         tolerance: float = 1e-8, free_gamma: bool = False) -> Trim:
    """Trim at true airspeed `speed` (m/s) and `altitude` (m). gravity: the local gravitation magnitude
    (default: standard 9.80665). fixed: control values held (model units). free_gamma: the flight-path
    angle is an unknown too (a glider's steady glide: no thrust to hold a given angle); `gamma` starts it."""
    if speed <= 0:
        raise TrimError(f"trim needs a positive airspeed (got {speed})")
    if turn_rate and load_factor != 1.0:
        raise TrimError("give a turn rate or a pull-up load factor, not both")
    g = 9.80665 if gravity is None else gravity
    earth = FlatEarth(g)
    fixed = dict(fixed or {})
    inverse = vehicle.mass.inverse
    size = max(np.sqrt(np.trace(vehicle.mass.inertia) / vehicle.mass.mass), 1e-3)
    turning = turn_rate != 0.0
    pull_rate = (load_factor - 1.0) * g / speed

    n_controls = len(controls)

    def unpack(z):
        alpha, third = z[0], z[1]
        beta, phi = (0.0, third) if turning else (third, 0.0)
        values = {c.name: v for c, v in zip(controls, z[2:2 + n_controls])}
        return alpha, beta, phi, values

    def path_angle(z):
        return z[2 + n_controls] if free_gamma else gamma

    def state(z):
        alpha, beta, phi, values = unpack(z)
        theta = _pitch(alpha, beta, phi, path_angle(z))
        c_bn = dcm_from_euler(heading, theta, phi)
        v_b = speed * np.array([np.cos(alpha) * np.cos(beta), np.sin(beta), np.sin(alpha) * np.cos(beta)])
        rates = turn_rate * np.array([-np.sin(theta), np.sin(phi) * np.cos(theta), np.cos(phi) * np.cos(theta)])
        rates = rates + np.array([0.0, pull_rate, 0.0])
        from .rigid_body import quaternion_from_dcm

        x = np.concatenate([[0.0, 0.0, -altitude], v_b, quaternion_from_dcm(c_bn), rates])
        return x, theta, phi, rates, {**fixed, **values}

    def residual(z):
        x, theta, phi, rates, ctl = state(z)
        air = air_data(earth, 0.0, x)
        force, moment = vehicle.forces(air, ctl)
        dx = derivatives(x, force, moment, earth.gravitation(0.0, x[0:3]), vehicle.mass, inverse)
        # in a turn or pull-up the body rates are steady, but the velocity turns with them: the
        # steady condition is dv_b/dt = 0 in body axes and dw/dt = 0
        return np.concatenate([dx[3:6], dx[10:13] * size])

    lower = [np.radians(-20.0), np.radians(-60.0 if turning else -20.0)] + [c.lower for c in controls]
    upper = [np.radians(45.0), np.radians(60.0 if turning else 20.0)] + [c.upper for c in controls]
    z0 = np.array([np.radians(2.0), 0.0] + [c.initial for c in controls])
    if free_gamma:
        lower, upper = lower + [np.radians(-45.0)], upper + [np.radians(45.0)]
        z0 = np.append(z0, gamma)
    sol = least_squares(residual, z0, bounds=(lower, upper), xtol=1e-14, ftol=1e-14, gtol=1e-14, max_nfev=2000)
    r = residual(sol.x)
    names = dict(zip(RESIDUALS, np.concatenate([r[:3], r[3:] / size])))
    alpha, beta, phi, values = unpack(sol.x)
    x, theta, phi, rates, ctl = state(sol.x)
    if not np.all(np.abs(r) < tolerance * max(1.0, g)):
        detail = ", ".join(f"{k} {v:.3g}" for k, v in names.items())
        limits = [c.name for c, v in zip(controls, sol.x[2:2 + n_controls])
                  if np.isclose(v, c.lower) or np.isclose(v, c.upper)]
        at_limit = f"; at a limit: {', '.join(limits)}" if limits else ""
        raise TrimError(f"no trim at {speed:.2f} m/s, {altitude:.1f} m: residuals {detail}{at_limit}")
    c_bn = dcm_from_euler(heading, theta, phi)
    v_ned = c_bn.T @ x[3:6]
    init = InitialState(latitude, longitude, altitude, tuple(v_ned), (heading, theta, phi), tuple(rates))
    return Trim(alpha, beta, (heading, theta, phi), rates, ctl, names, speed, altitude, float(sol.cost), init)


def trim_level_rotating(vehicle: Vehicle, earth, controls: list[Control], speed: float, altitude: float,
                        heading: float, latitude: float, longitude: float, fixed: dict | None = None,
                        tolerance: float = 1e-8) -> Trim:
    """Wings-level, constant-altitude flight relative to the rotating WGS-84 Earth: the pitch attitude
    and controls for which the Earth-relative acceleration, in the local NED frame, has no along-track
    or vertical part and the body does not pitch relative to NED. The body starts turning with the NED
    frame (Earth rate plus transport rate), as a steady flight over the turning Earth must; the small
    lateral Coriolis acceleration is left to the run (a wings-level aircraft cannot hold it)."""
    from .earth import WGS84_A, WGS84_E2
    from .rigid_body import dcm_from_quaternion, quaternion_from_dcm

    fixed = dict(fixed or {})
    inverse = vehicle.mass.inverse
    r_i = earth.initial_position(latitude, longitude, altitude)
    place = earth.place(0.0, r_i)
    sl = np.sin(latitude)
    n_radius = WGS84_A / np.sqrt(1 - WGS84_E2 * sl * sl)
    m_radius = n_radius * (1 - WGS84_E2) / (1 - WGS84_E2 * sl * sl)
    v_ned = speed * np.array([np.cos(heading), np.sin(heading), 0.0])
    omega_n = (place.C_in.T @ earth.omega
               + np.array([v_ned[1] / (n_radius + altitude), -v_ned[0] / (m_radius + altitude),
                           -v_ned[1] * np.tan(latitude) / (n_radius + altitude)]))
    size = max(np.sqrt(np.trace(vehicle.mass.inertia) / vehicle.mass.mass), 1e-3)

    def state(z):
        theta, values = z[0], {c.name: v for c, v in zip(controls, z[1:])}
        c_bn = dcm_from_euler(heading, theta, 0.0)
        c_bi = c_bn @ place.C_in.T
        v_i = place.C_in @ v_ned + cross(earth.omega, r_i)
        x = np.concatenate([r_i, c_bi @ v_i, quaternion_from_dcm(c_bi), c_bn @ omega_n])
        return x, {**fixed, **values}

    def residual(z):
        x, ctl = state(z)
        air = air_data(earth, 0.0, x)
        force, moment = vehicle.forces(air, ctl)
        dx = derivatives(x, force, moment, earth.gravitation(0.0, r_i), vehicle.mass, inverse)
        c_ib = dcm_from_quaternion(x[6:10]).T
        a_i = c_ib @ (dx[3:6] + cross(x[10:13], x[3:6]))
        v_i = c_ib @ x[3:6]
        a_ned = place.C_in.T @ (a_i - cross(earth.omega, v_i)) - cross(omega_n, v_ned)
        along = a_ned[:2] @ (v_ned[:2] / speed)
        return np.array([along, a_ned[2], dx[11] * size])

    z0 = np.array([np.radians(2.0)] + [c.initial for c in controls])
    lower = [np.radians(-20.0)] + [c.lower for c in controls]
    upper = [np.radians(45.0)] + [c.upper for c in controls]
    sol = least_squares(residual, z0, bounds=(lower, upper), xtol=1e-14, ftol=1e-14, gtol=1e-14, max_nfev=2000)
    r = residual(sol.x)
    names = {"along_track": r[0], "vertical": r[1], "q_dot": r[2] / size}
    if not np.all(np.abs(r) < tolerance * 10.0):
        raise TrimError("no level trim over the rotating Earth: residuals "
                        + ", ".join(f"{k} {v:.3g}" for k, v in names.items()))
    x, ctl = state(sol.x)
    theta = float(sol.x[0])
    init = InitialState(latitude, longitude, altitude, tuple(v_ned), (heading, theta, 0.0), tuple(x[10:13]))
    return Trim(theta, 0.0, (heading, theta, 0.0), x[10:13], ctl, names, speed, altitude, float(sol.cost), init)
