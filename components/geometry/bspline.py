"""B-spline design parametrisations of spanwise distributions (twist, chord), as OpenAeroStruct offers.

A distribution change d(eta) = sum_k B_k(eta) c_k over the half-span fraction eta in [0, 1] (root to
tip, the same eta as control spans and attachments), with a clamped B-spline of `degree` on uniform
knots: c_0 sets the root value and c_{n-1} the tip value, and a design with every c_k = 0 is the
configuration as written. The basis is evaluated once at the stations that consume it (each vortex-
lattice strip's control station, each lifting-line station, or the sections for chord), so the change
is a constant linear map of the control points and its partials are exact.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.interpolate import BSpline


@dataclass(frozen=True)
class SplineSpec:
    """control_points >= degree + 1; degree 1 (piecewise linear) to 5, 3 = cubic."""

    control_points: int
    degree: int = 3

    def __post_init__(self):
        if not 1 <= self.degree <= 5:
            raise ValueError(f"B-spline degree {self.degree} is not between 1 and 5")
        if self.control_points < self.degree + 1:
            raise ValueError(f"a degree-{self.degree} B-spline needs at least {self.degree + 1} control points, "
                             f"not {self.control_points}")


def bspline_basis(eta: np.ndarray, spec: SplineSpec) -> np.ndarray:
    """(len(eta), control_points): the clamped uniform B-spline basis at eta (clipped to [0, 1])."""
    k, n = spec.degree, spec.control_points
    interior = np.linspace(0.0, 1.0, n - k + 1)[1:-1]
    knots = np.concatenate([np.zeros(k + 1), interior, np.ones(k + 1)])
    x = np.clip(np.real(np.asarray(eta, float)), 0.0, 1.0)
    return BSpline.design_matrix(x, knots, k).toarray()
