"""Body moments and side force for models whose lattice has no bodies (plain numpy, SI).

- Pitch: Multhopp's integration of Munk's slender-body moment (Multhopp, "Aerodynamics of the
  fuselage", NACA TM 1036, 1942; as in Perkins & Hage, "Airplane Performance, Stability and Control",
  eq. 5-29): dCm/dalpha = pi / (2 S c) * integral of w(x)^2 dbeta/dalpha dx, w the body's width, per
  rad, a couple (independent of the moment reference). dbeta/dalpha is the local flow angle per unit
  alpha along the body axis: 1 in free flow; here it is taken from the lifting surfaces' own vortex
  system (the upwash ahead of the wing, the downwash behind it) instead of Multhopp's charts. The part
  of the body under the wing root chord is left out, as Multhopp does (its load is the wing's
  carry-over, which a lifting line spanning the body already holds).
- Yaw: Raymer eq. 16.50 (after DATCOM), Cn_beta = -1.3 Vol / (S b) (D / W), per rad; round bodies D = W.
- Side force: DATCOM sec. 5.2.1.1 slender-body form, CY_beta = -2 K_i S_0 / S, S_0 the cross-section
  where the flow stops being potential (x_0 = 0.378 L + 0.527 x_1, x_1 where the area falls fastest);
  the wing-height interference factor K_i is taken as 1 (mid wing): the chart is not reproduced here.
"""
from __future__ import annotations

import numpy as np


def radius_along(body, x: np.ndarray) -> np.ndarray:
    """Radius (m) of the body at geometry-axis x: cones over nose and tail, the cylinder between."""
    s = x - body.position[0]
    r = body.max_diameter / 2.0
    nose, tail, length = body.nose_length, body.tail_length, body.length
    out = np.full_like(s, r, dtype=float)
    out = np.where(s < nose, r * s / max(nose, 1e-12), out)
    out = np.where(s > length - tail, r * (length - s) / max(tail, 1e-12), out)
    return np.where((s < 0) | (s > length), 0.0, out)


def body_axis_points(body, n: int = 60) -> tuple[np.ndarray, np.ndarray]:
    """(points (n, 3) at the centres of n equal segments along the body axis, segment length)."""
    dx = body.length / n
    x = body.position[0] + (np.arange(n) + 0.5) * dx
    return np.column_stack([x, np.full(n, body.position[1]), np.full(n, body.position[2])]), dx


def multhopp_cm_alpha(body, flow_angle_slope: np.ndarray, covered: np.ndarray, area: float, chord: float,
                      n: int = 60) -> float:
    """dCm/dalpha per rad of one body (see module docstring); flow_angle_slope and covered (bool) at
    body_axis_points(body, n)."""
    points, dx = body_axis_points(body, n)
    width = 2.0 * radius_along(body, points[:, 0])
    integrand = np.where(covered, 0.0, width**2 * flow_angle_slope)
    factor = 2 if body.symmetric else 1
    return factor * float(np.pi / (2.0 * area * chord) * np.sum(integrand) * dx)


def raymer_cn_beta(body, volume: float, area: float, span: float) -> float:
    """Raymer eq. 16.50, per rad."""
    return -(2 if body.symmetric else 1) * 1.3 * volume / (area * span)


def datcom_cy_beta(body, area: float) -> float:
    """DATCOM 5.2.1.1 with K_i = 1, per rad. On these bodies the area falls fastest where the tail cone
    starts, so x_1 = L - tail_length."""
    x1 = body.length - body.tail_length
    x0 = 0.378 * body.length + 0.527 * x1
    r0 = float(radius_along(body, np.array([body.position[0] + x0]))[0])
    return -(2 if body.symmetric else 1) * 2.0 * np.pi * r0 * r0 / area
