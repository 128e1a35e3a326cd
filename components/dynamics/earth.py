"""Earth models for the 6-DOF equations: a flat, non-rotating Earth and the WGS-84 ellipsoid rotating
with J2 gravitation.

Frames (AIAA S-119 / NASA TM-2015-218675 conventions):
- Ei: Earth-centred inertial; it coincides with the Earth-centred Earth-fixed frame (Ee) at t = 0,
  and Ee turns about z at the WGS-84 rate.
- local NED: north, east, down at the vehicle's geodetic latitude and longitude.
Flat Earth: the inertial frame is a fixed NED frame at the origin; altitude is -z; gravity is
constant along +z. All SI: m, m/s, rad.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba.extending import register_jitable  # plain Python when called from Python; compiled inside numba code

from .rigid_body import cross

# WGS-84 (NIMA TR8350.2): semi-major axis, flattening, GM, rotation rate; J2 (unnormalised, from
# C20 = -4.84166774985e-4 x sqrt(5)).
WGS84_A = 6378137.0
WGS84_F = 1.0 / 298.257223563
WGS84_B = WGS84_A * (1.0 - WGS84_F)
WGS84_E2 = WGS84_F * (2.0 - WGS84_F)
WGS84_GM = 3.986004418e14
WGS84_J2 = 1.08262998905e-3
WGS84_OMEGA = 7.292115e-5
# U.S. Standard Atmosphere 1976: the Earth radius for geopotential altitude
R0_GEOPOTENTIAL = 6356766.0


@register_jitable
def geopotential_altitude(h_geometric: float) -> float:
    return R0_GEOPOTENTIAL * h_geometric / (R0_GEOPOTENTIAL + h_geometric)


def geodetic_to_ecef(lat: float, lon: float, h: float) -> np.ndarray:
    sl, cl = np.sin(lat), np.cos(lat)
    n = WGS84_A / np.sqrt(1.0 - WGS84_E2 * sl * sl)
    return np.array([(n + h) * cl * np.cos(lon), (n + h) * cl * np.sin(lon), (n * (1.0 - WGS84_E2) + h) * sl])


@register_jitable
def ecef_to_geodetic(r: np.ndarray) -> tuple[float, float, float]:
    """Geodetic latitude, longitude (rad) and height (m) by Newton iteration on the latitude (converged
    to 1e-15 rad within a few steps from Bowring's start)."""
    x, y, z = r
    lon = math.atan2(y, x)
    p = math.hypot(x, y)
    if p < 1e-9:
        return math.copysign(math.pi, z) / 2, lon, abs(z) - WGS84_B
    lat = math.atan2(z, p * (1.0 - WGS84_E2))
    for _ in range(10):
        sl = math.sin(lat)
        n = WGS84_A / math.sqrt(1.0 - WGS84_E2 * sl * sl)
        h = p / math.cos(lat) - n
        new = math.atan2(z, p * (1.0 - WGS84_E2 * n / (n + h)))
        if abs(new - lat) < 1e-15:
            lat = new
            break
        lat = new
    sl = math.sin(lat)
    n = WGS84_A / math.sqrt(1.0 - WGS84_E2 * sl * sl)
    return float(lat), float(lon), float(p / math.cos(lat) - n)


@register_jitable
def ned_to_ecef(lat: float, lon: float) -> np.ndarray:
    """C_en: columns are the north, east and down unit vectors in ECEF."""
    sl, cl, so, co = np.sin(lat), np.cos(lat), np.sin(lon), np.cos(lon)
    return np.array([[-sl * co, -so, -cl * co], [-sl * so, co, -cl * so], [cl, 0.0, -sl]])


@register_jitable
def gravitation_j2(r: np.ndarray) -> np.ndarray:
    """WGS-84 gravitation with the J2 term (no centrifugal part), in the frame of r (ECEF or ECI: the
    field is symmetric about z)."""
    x, y, z = r
    r2 = x * x + y * y + z * z
    rn = np.sqrt(r2)
    k = 1.5 * WGS84_J2 * (WGS84_A * WGS84_A / r2)
    zz = 5.0 * z * z / r2
    f = -WGS84_GM / (r2 * rn)
    return np.array([f * x * (1.0 + k * (1.0 - zz)), f * y * (1.0 + k * (1.0 - zz)), f * z * (1.0 + k * (3.0 - zz))])


@register_jitable
def earth_rotation(t: float) -> np.ndarray:
    """C_ie: the rotation taking Earth-fixed components to inertial ones at time t (s)."""
    a = WGS84_OMEGA * t
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


@dataclass(frozen=True)
class Place:
    """Where the vehicle is at time t: geodetic position, the local NED frame in inertial axes, the
    Earth's angular velocity in inertial axes, the Earth-fixed position."""

    latitude: float
    longitude: float
    altitude: float
    C_in: np.ndarray  # columns: N, E, D unit vectors in inertial axes
    omega_earth: np.ndarray  # rad/s, inertial axes
    r_fixed: np.ndarray  # Earth-fixed position (ECEF, or flat NED)


class RotatingEarth:
    """WGS-84 ellipsoid, rotating at WGS84_OMEGA about z, J2 gravitation."""

    omega = np.array([0.0, 0.0, WGS84_OMEGA])

    def _c_ie(self, t: float) -> np.ndarray:
        return earth_rotation(t)

    def place(self, t: float, r_i: np.ndarray) -> Place:
        c_ie = self._c_ie(t)
        r_e = c_ie.T @ r_i
        lat, lon, h = ecef_to_geodetic(r_e)
        return Place(lat, lon, h, c_ie @ ned_to_ecef(lat, lon), self.omega, r_e)

    def gravitation(self, t: float, r_i: np.ndarray) -> np.ndarray:
        return gravitation_j2(r_i)

    def initial_position(self, latitude: float, longitude: float, altitude: float) -> np.ndarray:
        return geodetic_to_ecef(latitude, longitude, altitude)  # inertial = fixed at t = 0

    def earth_fixed_velocity(self, t, r_i, v_i) -> np.ndarray:
        """Velocity relative to the Earth, in inertial axes."""
        return v_i - cross(self.omega, r_i)


class FlatEarth:
    """A flat, non-rotating Earth: inertial frame = NED at the origin; constant gravity `g` down."""

    omega = np.zeros(3)

    def __init__(self, g: float = 9.80665):
        self.g = g

    def place(self, t: float, r_i: np.ndarray) -> Place:
        return Place(0.0, 0.0, -float(r_i[2]), np.eye(3), self.omega, r_i)

    def gravitation(self, t: float, r_i: np.ndarray) -> np.ndarray:
        return np.array([0.0, 0.0, self.g])

    def initial_position(self, latitude: float, longitude: float, altitude: float) -> np.ndarray:
        return np.array([0.0, 0.0, -altitude])

    def earth_fixed_velocity(self, t, r_i, v_i) -> np.ndarray:
        return v_i
