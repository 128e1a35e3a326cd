"""Drag build-up kernels against their textbook forms and values."""
import numpy as np
import pytest

from components.semi_empirical.drag import (
    KORN_MCRIT_OFFSET, body_form_factor, body_shape, friction_laminar, friction_turbulent, korn_wave_drag,
    skin_friction)


def test_flat_plate_friction_values():
    """Blasius 1.328/sqrt(Re): 1.328e-3 at Re 1e6. Raymer eq. 12.27 at Re 1e7, M 0: 0.455 / 7^2.58 =
    3.015e-3 (Schlichting's Prandtl-Schlichting value 2.99e-3 is within 1 %)."""
    assert friction_laminar(1e6) == pytest.approx(1.328e-3, rel=1e-12)
    assert friction_turbulent(1e7) == pytest.approx(0.455 / 7**2.58, rel=1e-12)
    assert friction_turbulent(1e7) == pytest.approx(2.99e-3, rel=0.01)
    # compressibility lowers it: (1 + 0.144 M^2)^-0.65
    assert friction_turbulent(1e7, 0.8) / friction_turbulent(1e7) == pytest.approx(1.092 ** -0.65, rel=1e-3)


def test_transition_follows_schlichting_1700_over_re():
    """Transition at Re_x 5e5 lowers the turbulent mean friction by about A/Re with Schlichting's
    A = 1700 (Boundary-Layer Theory, eq. 21.16, for his own turbulent law; Raymer's law gives a
    slightly different A): within 10 % at Re 1e7."""
    re = 1e7
    drop = friction_turbulent(re) - skin_friction(re, 0.0, 5e5 / re)
    assert drop * re == pytest.approx(1700.0, rel=0.10)
    assert skin_friction(re, 0.0, 1.0) == pytest.approx(friction_laminar(re), rel=1e-12)
    with pytest.raises(ValueError, match="Reynolds"):
        skin_friction(0.5)


def test_body_shape_and_form_factor():
    """A cylinder with cone ends: area pi r s + 2 pi r l; Raymer eq. 12.31 at fineness 6: 1 + 60/216 + 6/400."""
    wetted, volume = body_shape(10.0, 2.0, 3.0, 3.0)
    assert wetted == pytest.approx(2 * np.pi * np.hypot(3.0, 1.0) + 2 * np.pi * 4.0, rel=1e-12)
    assert volume == pytest.approx(np.pi * (1.0 + 4.0 + 1.0), rel=1e-12)
    assert body_form_factor(6.0, "fuselage") == pytest.approx(1 + 60 / 216 + 6 / 400, rel=1e-12)
    assert body_form_factor(4.0, "nacelle") == pytest.approx(1 + 0.35 / 4, rel=1e-12)


def test_korn_drag_rise_is_0_1_per_mach_at_the_drag_divergence_mach():
    """The definition behind Lock's law: dcd/dM = 0.1 at M_dd, zero wave drag below M_crit; Korn's M_dd
    of a 12 % supercritical section (kappa 0.95) at cl 0.5, unswept: 0.95 - 0.12 - 0.05 = 0.78."""
    cd, m_dd = korn_wave_drag(0.5, 0.12, 0.0, 0.5, 0.95)
    assert m_dd == pytest.approx(0.78, abs=1e-12) and cd == 0.0
    h = 1e-6
    slope = (korn_wave_drag(0.5, 0.12, 0.0, m_dd + h, 0.95)[0] - korn_wave_drag(0.5, 0.12, 0.0, m_dd - h, 0.95)[0]) / (2 * h)
    assert slope == pytest.approx(0.1, rel=1e-5)
    assert korn_wave_drag(0.5, 0.12, 0.0, m_dd - KORN_MCRIT_OFFSET, 0.95)[0] == 0.0
    # sweep raises M_dd (simple sweep theory)
    assert korn_wave_drag(0.5, 0.12, np.radians(25), 0.5, 0.95)[1] > m_dd
