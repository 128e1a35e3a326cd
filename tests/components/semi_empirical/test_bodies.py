"""Body terms (components.semi_empirical.bodies) against their closed forms."""
from types import SimpleNamespace

import numpy as np
import pytest

from components.semi_empirical.bodies import (
    body_axis_points, datcom_cy_beta, multhopp_cm_alpha, radius_along, raymer_cn_beta)
from components.semi_empirical.drag import body_shape


def _body(**kw):
    values = dict(length=8.0, max_diameter=1.0, nose_length=2.0, tail_length=3.0, position=(0.0, 0.0, 0.0),
                  symmetric=False, role="fuselage")
    values.update(kw)
    return SimpleNamespace(**values)


def test_multhopp_in_uniform_flow_is_munks_slender_body_moment():
    """With the flow angle of the free stream (dbeta/dalpha = 1) and no wing over the body, Multhopp's
    integral pi/(2 S c) int w^2 dx is Munk's slender-body moment 2 Vol / (S c) (Munk, NACA TR 184, 1924;
    k2 - k1 = 1): within 0.1 % on 2000 segments of the cone-cylinder-cone body; a pair doubles it."""
    body = _body()
    _, volume = body_shape(body.length, body.max_diameter, body.nose_length, body.tail_length)
    n = 2000
    ones, none = np.ones(n), np.zeros(n, dtype=bool)
    assert multhopp_cm_alpha(body, ones, none, 10.0, 1.0, n) == pytest.approx(2 * volume / 10.0, rel=1e-3)
    assert multhopp_cm_alpha(_body(symmetric=True), ones, none, 10.0, 1.0, n) == pytest.approx(
        4 * volume / 10.0, rel=1e-3)
    points, dx = body_axis_points(body, n)
    assert np.all(radius_along(body, points[:, 0]) <= 0.5) and dx == pytest.approx(body.length / n)


def test_raymer_and_datcom_body_lateral_terms():
    """Raymer eq. 16.50, Cn_beta = -1.3 Vol / (S b); DATCOM 5.2.1.1, CY_beta = -2 S0 / S with S0 the
    section at x0 = 0.378 L + 0.527 x1 (here x1 = 5 m, the tail cone's start: x0 = 5.659 m, on the cone,
    radius 0.5 (8 - 5.659) / 3)."""
    body = _body()
    _, volume = body_shape(body.length, body.max_diameter, body.nose_length, body.tail_length)
    assert raymer_cn_beta(body, volume, 10.0, 10.0) == pytest.approx(-1.3 * volume / 100.0, rel=1e-12)
    r0 = 0.5 * (8.0 - (0.378 * 8.0 + 0.527 * 5.0)) / 3.0
    assert datcom_cy_beta(body, 10.0) == pytest.approx(-2 * np.pi * r0**2 / 10.0, rel=1e-12)
