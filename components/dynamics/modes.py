"""Linearisation of the 6-DOF equations about a trim point, and the classical modes.

The state is the 12 of the Euler-angle form, y = (u, v, w, p, q, r, phi, theta, psi, x_N, y_E, z_D)
(body velocity and rates relative to a flat, non-rotating Earth; 3-2-1 Euler angles), mapped to the
simulator's quaternion state; A = dy_dot/dy by central differences of the full nonlinear right-hand
side (components.dynamics.simulate.state_derivatives), so every term of the equations and of the force
model is in it. Modes are identified by their eigenvectors: longitudinal (u, w, q, theta) or lateral
(v, p, r, phi) by the larger norm of those parts; the short period is the faster longitudinal pair and
the phugoid the slower; the Dutch roll the lateral pair; the roll subsidence the faster real lateral
root and the spiral the slower.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .rigid_body import dcm_from_euler, euler_from_dcm, quaternion_from_dcm
from .simulate import state_derivatives

STATES = ("u", "v", "w", "p", "q", "r", "phi", "theta", "psi", "x_N", "y_E", "z_D")
LONGITUDINAL = (0, 2, 4, 7)
LATERAL = (1, 3, 5, 6)


def to_quaternion_state(y: np.ndarray) -> np.ndarray:
    x = np.empty(13)
    x[0:3] = y[9:12]
    x[3:6] = y[0:3]
    x[6:10] = quaternion_from_dcm(dcm_from_euler(y[8], y[7], y[6]))
    x[10:13] = y[3:6]
    return x


def euler_rates(y: np.ndarray, dx: np.ndarray) -> np.ndarray:
    """dy/dt from the quaternion state's derivative dx at y."""
    phi, theta = y[6], y[7]
    p, q, r = y[3:6]
    out = np.empty(12)
    out[0:3] = dx[3:6]
    out[3:6] = dx[10:13]
    out[6] = p + (q * np.sin(phi) + r * np.cos(phi)) * np.tan(theta)
    out[7] = q * np.cos(phi) - r * np.sin(phi)
    out[8] = (q * np.sin(phi) + r * np.cos(phi)) / np.cos(theta)
    out[9:12] = dx[0:3]
    return out


def linearize(vehicle, earth, y0: np.ndarray, controls: dict, step: float = 1e-6) -> np.ndarray:
    """A (12 x 12) about the state y0 (SI, rad), central differences with steps scaled to each state."""
    def f(y):
        return euler_rates(y, state_derivatives(vehicle, earth, 0.0, to_quaternion_state(y), controls))

    scale = np.maximum(np.abs(y0), 1.0)
    a = np.empty((12, 12))
    for j in range(12):
        h = step * scale[j]
        up, down = y0.copy(), y0.copy()
        up[j] += h
        down[j] -= h
        a[:, j] = (f(up) - f(down)) / (2 * h)
    return a


def trim_state(speed: float, altitude: float, alpha: float = 0.0, theta: float | None = None,
               heading: float = 0.0) -> np.ndarray:
    """Y of wings-level flight at `speed` with angle of attack alpha (theta = alpha: level)."""
    theta = alpha if theta is None else theta
    y = np.zeros(12)
    y[0], y[2] = speed * np.cos(alpha), speed * np.sin(alpha)
    y[7], y[8] = theta, heading
    y[11] = -altitude
    return y


@dataclass(frozen=True)
class Mode:
    name: str
    eigenvalue: complex
    frequency: float  # natural frequency, rad/s
    damping: float  # damping ratio (real roots: 1 for a stable one, -1 unstable)
    time_constant: float  # time to half (stable) or double (unstable) amplitude, s

    @property
    def stable(self) -> bool:
        return self.eigenvalue.real < 0


def _mode(name, lam) -> Mode:
    wn = abs(lam)
    zeta = -lam.real / wn if wn > 0 else 0.0
    t = np.log(2) / abs(lam.real) if lam.real != 0 else np.inf
    return Mode(name, complex(lam), float(wn), float(zeta), float(t))


def modes(a: np.ndarray, tolerance: float = 1e-9) -> list[Mode]:
    """The classical modes of a 12-state A (see the module docstring); roots at zero (heading, position)
    are left out."""
    values, vectors = np.linalg.eig(a[:9, :9])  # positions do not feed back
    scale = np.max(np.abs(values))
    longitudinal, lateral = [], []
    for lam, vec in zip(values, vectors.T):
        if abs(lam) <= tolerance * scale:
            continue
        if lam.imag < 0:
            continue
        v = np.abs(vec) / np.max(np.abs(vec))
        (longitudinal if np.linalg.norm(v[list(LONGITUDINAL)]) >= np.linalg.norm(v[list(LATERAL)]) else lateral).append(lam)
    out = []
    pairs = sorted([lam for lam in longitudinal if lam.imag > 0], key=abs)
    if len(pairs) == 2:
        out += [_mode("phugoid", pairs[0]), _mode("short period", pairs[1])]
    else:
        out += [_mode(f"longitudinal {k + 1}", lam) for k, lam in enumerate(sorted(longitudinal, key=abs))]
    complex_lat = [lam for lam in lateral if lam.imag > 0]
    real_lat = sorted([lam for lam in lateral if lam.imag == 0], key=abs)
    out += [_mode("Dutch roll", lam) for lam in complex_lat]
    if len(real_lat) == 2:
        out += [_mode("spiral", real_lat[0]), _mode("roll subsidence", real_lat[1])]
    else:
        out += [_mode(f"lateral {k + 1}", lam) for k, lam in enumerate(real_lat)]
    return out


def nonzero_eigenvalues(a: np.ndarray, tolerance: float = 1e-9) -> np.ndarray:
    values = np.linalg.eigvals(a)
    scale = np.max(np.abs(values))
    return np.sort_complex(values[np.abs(values) > tolerance * scale])


__all__ = ["Mode", "STATES", "euler_from_dcm", "linearize", "modes", "nonzero_eigenvalues", "trim_state"]
