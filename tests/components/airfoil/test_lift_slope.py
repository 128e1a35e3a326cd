"""Section lift-slope factors (components.airfoil.lift_slope): the thickness effect a thin lattice lacks,
applied as AVL's CLAF."""
import numpy as np
import pytest

from components.airfoil.lift_slope import lift_slope_factor, section_lift_slope, thin_slope
from components.geometry.airfoils import naca


@pytest.mark.parametrize("designation", ["naca0006", "naca0009", "naca0012", "naca0018"])
def test_incompressible_factor_matches_avl_thickness_rule(designation):
    """AVL's user guide (avl_doc.txt, keyword CLAF; quoted in issue 15) gives dcl/dalpha = 2 pi (1 + 0.77 t/c) as the thickness
    effect on a section's inviscid lift slope. Measured here: 1.049, 1.075, 1.101, 1.152 against 1.046,
    1.069, 1.092, 1.139; held to 1.5 %."""
    thickness = int(designation[-2:]) / 100
    assert lift_slope_factor(naca(designation), 0.0) == pytest.approx(1 + 0.77 * thickness, rel=0.015)


def test_karman_tsien_raises_the_factor_with_mach():
    """At M 0.7 the Karman-Tsien rule makes a thick section's slope grow faster than 2 pi / beta (issue
    15 measured 1.19 for the TBW's 12 % wing section, 1.16 for the NACA 0009 tail); the factor grows
    with thickness and with Mach, and is 1 for the thin variant."""
    k0, k7 = (lift_slope_factor(naca("naca0012"), m) for m in (0.0, 0.7))
    assert 1.15 < k7 < 1.30 and k7 > k0
    assert lift_slope_factor(naca("naca0009"), 0.7) == pytest.approx(1.16, abs=0.03)
    assert lift_slope_factor(naca("naca0018"), 0.7) > lift_slope_factor(naca("naca0012"), 0.7)
    assert lift_slope_factor(naca("naca0012"), 0.7, "thin") == 1.0
    assert thin_slope(0.6) == pytest.approx(2 * np.pi / 0.8)


def test_the_boundary_layer_lowers_the_slope(tmp_path, monkeypatch):
    """The viscous variant (free transition, n_crit 9) is below the inviscid one: issue 15 quotes 6.1-6.2
    against 6.8 /rad for a 12 % section at Re 1.5e7; here NACA 0012 at M 0.3, Re 1.5e7: 6.50 against 7.35."""
    monkeypatch.setenv("MDAO_AERO_CACHE", str(tmp_path))
    inviscid = section_lift_slope(naca("naca0012"), 0.3, "thickness")
    viscous = section_lift_slope(naca("naca0012"), 0.3, "viscous", reynolds=1.5e7)
    assert 0.85 * inviscid < viscous < 0.97 * inviscid
    with pytest.raises(ValueError, match="Reynolds"):
        section_lift_slope(naca("naca0012"), 0.3, "viscous")
