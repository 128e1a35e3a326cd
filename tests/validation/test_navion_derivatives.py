"""Stability derivatives of the Navion against the published set (Nelson, Flight Stability and Automatic
Control, App. B, data of Teper 1969; ../shared/reference/aircraft/navion.yaml, status published).

Model: tests/data/navion.yaml (SUAVE geometry [S42]), VLM with the fuselage as cruciform plates and
AVL's trailing-leg forces, at the published trim CL 0.41, sea level, 176 ft/s, cg at 0.295 MAC.
Measured here (ours vs Nelson): CL_a +11.4 %, Cm_a +14.3 %, CY_b -16.7 %, Cl_p +5.6 %, Cl_r +17.0 %,
Cn_r +20.4 %, Cn_b -1 %, Cl_b +42 %. The derivatives a lifting-surface model owns are held to the
tolerances below. Reported, not asserted:
- Cl_b: the trailing-leg forces add -0.031 (-0.074 without them, -0.105 with); Nelson's value holds
  the low-wing fuselage interference that weakens the dihedral effect, which flat plates do not model
  (the semi-empirical stage's term).
- Cn_p (needs profile drag) and Nelson's CL_q (a strip estimate).
Cn_r has 25 %: the vertical tail meets the fuselage plate, and the lateral derivatives still move by
about 5 % between this mesh and twice it (test below); the 0.4 % match quoted before came from a
junction that did not converge (C_Y_b -0.47, -0.19, -0.81 and Cn_b +0.04, -0.07, +0.21 for meshes x1,
x2, x3 before the junction rule of components/vlm/biot_savart.py).
"""
import numpy as np
import pytest
from scipy.optimize import brentq

from components.stability import stability_derivatives
from components.vlm import Condition
from mdao.config import load_aircraft
from mdao.studies.analyze import vlm_system

from tests.conftest import ROOT

NELSON = {"CLa": 4.44, "Cma": -0.683, "CYb": -0.564, "Clb": -0.074, "Clp": -0.410, "Cnr": -0.125, "Clr": 0.107,
          "Cnb": 0.071}
TOLERANCE = {"CLa": 0.15, "Cma": 0.20, "CYb": 0.25, "Clp": 0.10, "Cnr": 0.25, "Clr": 0.25, "Cnb": 0.25}


def _trimmed_derivatives(refinement: int = 1) -> dict:
    ac = load_aircraft(ROOT / "tests" / "data" / "navion.yaml")
    system = vlm_system(ac, 0.158, "pg", refinement=refinement)
    alpha = brentq(lambda a: system.solve(Condition(alpha=a)).coefficients["CL"] - 0.41, -5.0, 10.0)
    result = stability_derivatives(lambda m: vlm_system(ac, m, "pg", refinement=refinement), Condition(alpha=alpha),
                                   0.158, ac.si.mass.cg[0])
    return result.as_dict()


@pytest.fixture(scope="module")
def navion():
    return _trimmed_derivatives()


@pytest.mark.parametrize("name", sorted(TOLERANCE))
def test_navion_derivative(navion, name):
    assert navion[name] == pytest.approx(NELSON[name], rel=TOLERANCE[name])


def test_navion_is_statically_stable(navion):
    assert navion["Cma"] < 0 and navion["Cnb"] > 0 and navion["Clb"] < 0
    assert 0.0 < navion["static_margin"] < 0.4
    assert np.isfinite(navion["Xnp"])


def test_navion_lateral_derivatives_hold_with_the_mesh(navion):
    """The tail-fuselage junctions converge: with every panel count doubled, C_Y_b and Cn_r move by
    under 10 % and Cn_b by under 15 % (measured 3 %, 5 %, 9 %)."""
    fine = _trimmed_derivatives(refinement=2)
    assert fine["CYb"] == pytest.approx(navion["CYb"], rel=0.10)
    assert fine["Cnr"] == pytest.approx(navion["Cnr"], rel=0.10)
    assert fine["Cnb"] == pytest.approx(navion["Cnb"], rel=0.15)
