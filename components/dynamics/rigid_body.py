"""Rigid-body 6-DOF equations in inertial position, body-axis velocity and an attitude quaternion.

State x (13): r_i (m, inertial position), v_b (m/s, inertial velocity in body axes), q (body
attitude w.r.t. the inertial frame, scalar first), w_b (rad/s, body angular rate w.r.t. the inertial
frame, body axes). Body axes: x forward, y right, z down.

    dr_i/dt = C_ib v_b
    dv_b/dt = F_b / m + C_bi g_i - w_b x v_b
    dq/dt   = 1/2 q * (0, w_b)
    dw_b/dt = I^-1 (M_b - w_b x I w_b)

Nothing here divides by the speed, so a vehicle at rest (four of NASA's check cases start so) is a
regular state; V, alpha and beta are derived outputs. The quaternion is normalised wherever it is
turned into a rotation, so its slow drift in the integration does not enter the results.
Reference: Stevens, Lewis & Johnson, Aircraft Control and Simulation, 3rd ed., sec. 1.8 (quaternion
kinematics) and 2.5 (flat-Earth and rotating-Earth equations).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba.extending import register_jitable  # plain Python when called from Python; compiled inside numba code


@dataclass(frozen=True)
class MassProperties:
    mass: float  # kg
    inertia: np.ndarray  # (3, 3) kg m^2 about the centre of mass, body axes (Ixz etc. with their signs)

    @classmethod
    def from_moments(cls, mass, ixx, iyy, izz, ixz=0.0, ixy=0.0, iyz=0.0):
        """Products of inertia as positive integrals (Ixz = int x z dm): the tensor has -Ixz off the diagonal."""
        inertia = np.array([[ixx, -ixy, -ixz], [-ixy, iyy, -iyz], [-ixz, -iyz, izz]], dtype=float)
        return cls(float(mass), inertia)

    @property
    def inverse(self) -> np.ndarray:
        return np.linalg.inv(self.inertia)


@register_jitable
def cross(a, b) -> np.ndarray:
    """The cross product a x b of two 3-vectors, written out: numpy's general np.cross costs ~20 us a call, which a
    simulation step pays several times."""
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])


@register_jitable
def air_angles(v_rel: np.ndarray) -> tuple[float, float, float]:
    """Airspeed (m/s), angle of attack and sideslip (rad) of the air-relative velocity in body axes;
    zero angles at rest."""
    speed = math.sqrt(v_rel[0] * v_rel[0] + v_rel[1] * v_rel[1] + v_rel[2] * v_rel[2])
    if speed == 0.0:
        return 0.0, 0.0, 0.0
    return speed, math.atan2(v_rel[2], v_rel[0]), math.asin(min(max(v_rel[1] / speed, -1.0), 1.0))


@register_jitable
def dcm_from_quaternion(q: np.ndarray) -> np.ndarray:
    """C_bi (inertial -> body components) of a scalar-first quaternion (normalised here)."""
    q0, q1, q2, q3 = q / np.sqrt(q @ q)
    return np.array([
        [q0 * q0 + q1 * q1 - q2 * q2 - q3 * q3, 2 * (q1 * q2 + q0 * q3), 2 * (q1 * q3 - q0 * q2)],
        [2 * (q1 * q2 - q0 * q3), q0 * q0 - q1 * q1 + q2 * q2 - q3 * q3, 2 * (q2 * q3 + q0 * q1)],
        [2 * (q1 * q3 + q0 * q2), 2 * (q2 * q3 - q0 * q1), q0 * q0 - q1 * q1 - q2 * q2 + q3 * q3],
    ])


def quaternion_from_dcm(c: np.ndarray) -> np.ndarray:
    """Scalar-first quaternion of C_bi (Shepperd's method: the largest component first, for accuracy)."""
    tr = np.trace(c)
    k = int(np.argmax([tr, c[0, 0], c[1, 1], c[2, 2]]))
    if k == 0:
        s = 2.0 * np.sqrt(1.0 + tr)
        q = [0.25 * s, (c[1, 2] - c[2, 1]) / s, (c[2, 0] - c[0, 2]) / s, (c[0, 1] - c[1, 0]) / s]
    elif k == 1:
        s = 2.0 * np.sqrt(1.0 + 2 * c[0, 0] - tr)
        q = [(c[1, 2] - c[2, 1]) / s, 0.25 * s, (c[0, 1] + c[1, 0]) / s, (c[0, 2] + c[2, 0]) / s]
    elif k == 2:
        s = 2.0 * np.sqrt(1.0 + 2 * c[1, 1] - tr)
        q = [(c[2, 0] - c[0, 2]) / s, (c[0, 1] + c[1, 0]) / s, 0.25 * s, (c[1, 2] + c[2, 1]) / s]
    else:
        s = 2.0 * np.sqrt(1.0 + 2 * c[2, 2] - tr)
        q = [(c[0, 1] - c[1, 0]) / s, (c[0, 2] + c[2, 0]) / s, (c[1, 2] + c[2, 1]) / s, 0.25 * s]
    q = np.array(q)
    return q if q[0] >= 0 else -q


def dcm_from_euler(yaw: float, pitch: float, roll: float) -> np.ndarray:
    """C_bn of 3-2-1 Euler angles (rad): yaw about down, pitch about the new y, roll about x."""
    cy, sy, cp, sp, cr, sr = np.cos(yaw), np.sin(yaw), np.cos(pitch), np.sin(pitch), np.cos(roll), np.sin(roll)
    return np.array([
        [cp * cy, cp * sy, -sp],
        [sr * sp * cy - cr * sy, sr * sp * sy + cr * cy, sr * cp],
        [cr * sp * cy + sr * sy, cr * sp * sy - sr * cy, cr * cp],
    ])


def euler_from_dcm(c: np.ndarray) -> tuple[float, float, float]:
    """(yaw, pitch, roll) rad of C_bn; pitch from atan2 of the full row, so it stays accurate near 90 deg."""
    yaw = np.arctan2(c[0, 1], c[0, 0])
    pitch = np.arctan2(-c[0, 2], np.hypot(c[1, 2], c[2, 2]))
    roll = np.arctan2(c[1, 2], c[2, 2])
    return float(yaw), float(pitch), float(roll)


@register_jitable
def quaternion_rate(q: np.ndarray, w: np.ndarray) -> np.ndarray:
    p, qq, r = w
    return 0.5 * np.array([
        -p * q[1] - qq * q[2] - r * q[3],
        p * q[0] + r * q[2] - qq * q[3],
        qq * q[0] - r * q[1] + p * q[3],
        r * q[0] + qq * q[1] - p * q[2],
    ])


def derivatives(x: np.ndarray, force_b: np.ndarray, moment_b: np.ndarray, gravitation_i: np.ndarray,
                mass: MassProperties, inertia_inverse: np.ndarray) -> np.ndarray:
    """dx/dt of the 13-state rigid body (see the module docstring); force and moment in body axes, the
    moment about the centre of mass."""
    return body_derivatives(x, force_b, moment_b, gravitation_i, mass.mass, mass.inertia, inertia_inverse)


@register_jitable
def body_derivatives(x: np.ndarray, force_b: np.ndarray, moment_b: np.ndarray, gravitation_i: np.ndarray,
                     mass: float, inertia: np.ndarray, inertia_inverse: np.ndarray) -> np.ndarray:
    """derivatives() on plain arrays (mass kg, inertia kg m^2): numba compiles it as it stands."""
    v_b, q, w = x[3:6], x[6:10], x[10:13]
    c_bi = dcm_from_quaternion(q)
    out = np.empty(13)
    out[0:3] = c_bi.T @ v_b
    out[3:6] = force_b / mass + c_bi @ gravitation_i - cross(w, v_b)
    out[6:10] = quaternion_rate(q, w)
    out[10:13] = inertia_inverse @ (moment_b - cross(w, inertia @ w))
    return out
