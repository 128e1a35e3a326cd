"""The drag build-up's OpenMDAO component: the kernel's numbers, exact partials, planform variables reach it."""
import numpy as np
import openmdao.api as om
import pytest

from mdao import build_group
from mdao.config import load_aircraft
from mdao.studies.analyze import analyze

from tests.conftest import CONFIGS


@pytest.fixture(scope="module")
def tbw_problem():
    """The TBW-I group at its cruise point (VLM, Mach 0.7): every surface and body is built up."""
    ac = load_aircraft(CONFIGS / "tbw")
    prob = om.Problem(build_group(ac), reports=False)
    prob.setup(force_alloc_complex=True)
    prob.set_val("flight:alpha", 2.0, units="deg")
    prob.run_model()
    return ac, prob


def test_group_drag_parts_equal_the_cli(tbw_problem):
    """aero:CD is CDi + friction + form + interference + wave, each as `mdao analyze` reports it."""
    ac, prob = tbw_problem
    cli = analyze(ac, alpha=2.0).result.coefficients
    for key in ("CD_friction", "CD_form", "CD_interference", "CD_wave", "CD"):
        assert prob.get_val(f"aero:{key}")[0] == pytest.approx(cli[key], rel=1e-10), key
    assert cli["CD_wave"] > 0 and cli["CD_friction"] > 0.01


def test_buildup_partials_are_exact(tbw_problem):
    """check_partials: the complex-step partials against central differences (relative 1e-5)."""
    _, prob = tbw_problem
    data = prob.check_partials(includes=["*drag_buildup*"], method="fd", form="central", step=1e-6,
                               step_calc="rel", out_stream=None)
    for comp in data.values():
        for key, entry in comp.items():
            ref = np.abs(entry["J_fwd"]).max()
            if ref > 1e-12:
                assert np.abs(entry["J_fwd"] - entry["J_fd"]).max() <= 1e-5 * ref + 1e-10, key


def test_wing_chords_reach_the_friction_drag(tbw_problem):
    """A planform design variable reaches the build-up through the geometry stage's area and MAC: the
    total d(CD_friction)/d(wing:chord) equals central differences of the whole model (1e-5)."""
    _, prob = tbw_problem
    totals = prob.compute_totals(["aero:CD_friction"], ["wing:chord"])[("aero:CD_friction", "wing:chord")][0]
    chord = prob.get_val("wing:chord", units="m").copy()
    fd = np.zeros_like(chord)
    for k in range(len(chord)):
        values = []
        for sign in (1, -1):
            c = chord.copy()
            c[k] += sign * 1e-4 * chord[k]
            prob.set_val("wing:chord", c, units="m")
            prob.run_model()
            values.append(prob.get_val("aero:CD_friction")[0])
        fd[k] = (values[0] - values[1]) / (2e-4 * chord[k])
    prob.set_val("wing:chord", chord, units="m")
    prob.run_model()
    assert np.all(totals > 0)
    assert totals == pytest.approx(fd, rel=1e-5)
