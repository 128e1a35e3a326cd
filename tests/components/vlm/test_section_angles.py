"""Section incidence and camber are streamwise angles (AVL's ENCALC), and the incidence between two
sections is the ruled surface's (AVL's MAKESURF)."""
import numpy as np
import pytest

from components.geometry.surface import ruled_incidence
from mdao.config import load_aircraft
from mdao.studies.analyze import analyze

WING = """\
name: swept
units: {{length: m, mass: kg}}
reference: {{area: 20.0, chord: 1.6, span: 12.0, cg: [3.0, 0.0, 0.0]}}
surfaces:
  - name: wing
    role: wing
    symmetric: true
    sections:
      - {{le: [0.0, 0.0, 0.0], chord: 2.0, twist: {twist}, airfoil: naca0012}}
      - {{le: [4.2, 6.0, 0.0], chord: 1.2, twist: {twist}, airfoil: naca0012}}
    panels: {{chordwise: 8, spanwise: 24, spacing: cosine}}
flight: {{mach: 0.0, speed: 50.0, density: 1.225}}
"""


def _cl(tmp_path, twist, alpha):
    path = tmp_path / f"w{twist}.yaml"
    path.write_text(WING.format(twist=twist))
    return analyze(load_aircraft(path), alpha=alpha).result.coefficients["CL"]


def test_uniform_incidence_is_the_same_as_angle_of_attack_on_a_swept_wing(tmp_path):
    """A 35 deg swept flat wing set at 3 deg incidence in a level stream lifts as the same wing at 3 deg
    angle of attack (to second order in the angle: within 0.2 %). Rotating the normal about the swept bound
    vortex instead gave the section 3 cos(35 deg) = 2.46 deg: measured, CL 0.1763 against 0.2059 (14 % less)."""
    assert np.degrees(np.arctan(4.2 / 6.0)) == pytest.approx(35.0, abs=0.01)
    by_incidence = _cl(tmp_path, 3.0, 0.0)
    by_alpha = _cl(tmp_path, 0.0, 3.0)
    assert by_incidence == pytest.approx(by_alpha, rel=2e-3)


def test_ruled_incidence_between_sections():
    """The chord vector interpolated linearly: equal chords or equal twists give the linear angle; a 2:1
    chord ratio with 0 and 10 deg gives atan(c2 sin 10 / (2 c2 + c2 cos 10)) at mid-segment (not 5 deg)."""
    seg, u = np.array([0, 0]), np.array([0.5, 0.25])
    assert ruled_incidence(np.array([2.0, 6.0]), np.array([1.0, 1.0]), seg, u) == pytest.approx([4.0, 3.0], abs=0.02)
    assert ruled_incidence(np.array([4.0, 4.0]), np.array([2.0, 1.0]), seg, u) == pytest.approx([4.0, 4.0], abs=1e-12)
    mid = ruled_incidence(np.array([0.0, 10.0]), np.array([2.0, 1.0]), np.array([0]), np.array([0.5]))[0]
    s, c = np.sin(np.radians(10)), np.cos(np.radians(10))
    assert mid == pytest.approx(np.degrees(np.arctan(0.5 * s / (0.5 * 2 + 0.5 * c))), abs=1e-12)
    assert mid < 5.0
