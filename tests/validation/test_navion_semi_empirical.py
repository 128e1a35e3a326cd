"""The Navion on the lifting-line branch with the semi-empirical stage (tests/data/navion_lifting_line.yaml),
trimmed at CL 0.41, sea level, cg 0.295 MAC, against the two published sets in
../shared/reference/aircraft/navion.yaml: Nelson / Teper (published) and Seckel & Morris (FAA-RD-71-6, as
transcribed, third-party). The issue's band: the interval the two sets span, widened by 10 %.

Measured here (ours; band), 3/4-chord control points (CL_alpha 4.95, as the lattice's 4.95):
- Cm_q -11.76 (-14.73 .. -8.96) and Cm_delta_e -1.54 /rad (-1.56 .. -0.83): held. The elevator is an
  estimate (30 % chord, full span), with thin-airfoil effectiveness and no viscous loss.
- Cm_alphadot -5.64 (-5.40 .. -3.92): 4 % beyond the band. The wing's downwash at the tail comes from
  the lifting line's flat wake (no roll-up, no displacement above the tail).
- Cn_beta 0.032 (0.064 .. 0.095), Cn_p -0.026 (-0.063 .. -0.034), CY_beta -0.317 against -0.564
  +-15 %: the fin is an isolated surface on the lifting line (the fuselage's and the tailplane's
  end-plate effect on it is not modelled; DATCOM raises a fin's effective aspect ratio by 1.5-1.7 for
  it), and Raymer's body Cn_beta (-0.051) is large for this body.
- CL_q 9.23 against 3.8 +-30 %: Nelson's value is a tail-only strip estimate; the lattice (checked
  against AVL) gives the same wing pitch-curvature share as this line.
- Trimmed CD 0.022 at CL 0.41 against [0.037, 0.055]: the build-up has no cooling, gear-door,
  propeller or excrescence drag, and the section tables are smooth-surface NeuralFoil polars.
On the lattice (the same file with `--fidelity vlm`: fuselage plates, build-up, its own alpha-dot lag):
Cm_q -13.03 and Cn_beta 0.070 in the band (asserted); Cm_alphadot -6.23, CY_beta -0.470 (-16.7 %),
Cn_p -0.030, Cm_delta_e -1.68 /rad outside it. The two branches' alpha-dot lags, written apart, agree
within 10 %, and both give the elliptic wing's far-field downwash (tests/components/stability).
The asserted derivatives are the ones inside the band; the rest are recorded here and in the issue
notes, not hidden in tolerances.
"""
import numpy as np
import pytest
from scipy.optimize import brentq

from components.aero.interface import Condition
from mdao.config import load_aircraft
from mdao.dsm import flight_state_of
from mdao.studies.aircraft import aircraft_model
from components.stability import stability_derivatives

from tests.conftest import ROOT

NELSON = {"Cmq": -9.96, "Cmad": -4.36, "Cnb": 0.071, "Cnp": -0.0575, "Cmd_elevator": -0.923}
SECKEL_MORRIS = {"Cmq": -13.39, "Cmad": -4.91, "Cnb": 0.086, "Cnp": -0.038, "Cmd_elevator": -1.42}


def band(name):
    lo, hi = sorted((NELSON[name], SECKEL_MORRIS[name]))
    return lo - 0.1 * abs(lo), hi + 0.1 * abs(hi)


def _trimmed_derivatives(method: str) -> dict:
    ac = load_aircraft(ROOT / "tests" / "data" / "navion_lifting_line.yaml")
    model = aircraft_model(ac, flight_state_of(ac, 0.158, 0.0), method)
    alpha = brentq(lambda a: model.coefficients(Condition(alpha=a))["CL"] - 0.41, -5.0, 10.0)
    return stability_derivatives(lambda m: model, Condition(alpha=alpha), 0.158, ac.si.mass.cg[0]).as_dict()


@pytest.fixture(scope="module")
def navion():
    return _trimmed_derivatives("lifting_line")


@pytest.fixture(scope="module")
def navion_vlm():
    return _trimmed_derivatives("vlm")


@pytest.mark.parametrize("name", ["Cmq", "Cnb"])
def test_navion_lattice_derivative_within_the_published_band(navion_vlm, name):
    lo, hi = band(name)
    assert lo <= navion_vlm[name] <= hi


@pytest.mark.parametrize("name", ["Cmq", "Cmd_elevator"])
def test_navion_derivative_within_the_published_band(navion, name):
    lo, hi = band(name)
    value = navion[name] * (180 / np.pi if name.startswith("Cmd") else 1.0)  # controls are per degree
    assert lo <= value <= hi


def test_navion_alpha_dot_and_elevator_terms_are_signed(navion):
    """The downwash lag damps pitch (Cm_alphadot < 0, CL_alphadot > 0); the elevator lifts the tail."""
    assert navion["Cmad"] < -1.0 and navion["CLad"] > 0.5
    assert np.isfinite(navion["Cmd_elevator"]) and navion["CLd_elevator"] > 0
