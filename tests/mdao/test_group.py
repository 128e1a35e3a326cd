"""The plug-in group as a larger framework sees it (issue 19): a plain check_partials() passes, and the
dimensional loads and reference quantities it couples to."""
import numpy as np
import openmdao.api as om
import pytest
from openmdao.utils.assert_utils import assert_check_partials

from mdao.config import load_aircraft
from mdao.dsm import build_group, reference_of

from tests.conftest import CONFIGS


@pytest.mark.parametrize("config", ["tbw", "asw24"])
def test_plain_check_partials_passes(config):
    """A user's check_partials() with no options passes at OpenMDAO's default tolerances (1e-6): each
    component declares the finite-difference check that suits its outputs (central steps above their
    round-off, directional checks on the lattice's meshes). The TBW-I took 621 s and reported the
    L/D and the build-up's viscosity partials wrong with the defaults; now about 5 s (not asserted:
    speed is measured in benchmarks)."""
    prob = om.Problem(build_group(load_aircraft(CONFIGS / config)), reports=False)
    prob.setup()
    prob.run_model()
    data = prob.check_partials(out_stream=None, compact_print=True)
    assert data
    assert_check_partials(data)


def test_dimensional_loads_and_reference_quantities():
    """aero:lift = q S CL, aero:pitch_moment = q S c Cm (with the bodies' Cm_body when the semi-empirical
    stage is in the model), aero:roll_moment = q S b Cl; the reference quantities are the
    configuration's (SI); partials by complex step."""
    for config in ("tbw", "p92j"):
        ac = load_aircraft(CONFIGS / config)
        prob = om.Problem(build_group(ac), reports=False)
        prob.setup(force_alloc_complex=True)
        prob.set_val("flight:beta", 3.0)
        prob.run_model()
        ref = reference_of(ac)
        q = prob.get_val("flight:dynamic_pressure")[0]
        assert prob.get_val("aero:reference_area", units="m**2")[0] == pytest.approx(ref.area)
        assert prob.get_val("aero:reference_span", units="m")[0] == pytest.approx(ref.span)
        assert prob.get_val("aero:lift", units="N")[0] == pytest.approx(q * ref.area * prob.get_val("aero:CL")[0])
        cm = prob.get_val("aero:Cm")[0]
        outputs = {m["prom_name"] for m in prob.model.get_io_metadata(iotypes="output").values()}
        if "aero:Cm_body" in outputs:
            cm += prob.get_val("aero:Cm_body")[0]
        assert prob.get_val("aero:pitch_moment")[0] == pytest.approx(q * ref.area * ref.chord * cm)
        assert prob.get_val("aero:roll_moment")[0] == pytest.approx(q * ref.area * ref.span * prob.get_val("aero:Cl")[0])
        assert abs(prob.get_val("aero:roll_moment")[0]) > 0  # sideslip rolls it: the test sees a number
        data = prob.check_partials(out_stream=None, includes=["loads"], method="cs")
        assert_check_partials(data, atol=1e-8, rtol=1e-10)
        assert np.isfinite(prob.get_val("aero:drag")[0])


def test_plugin_group_takes_splines():
    """AircraftGroup(splines=...) adds <surface>:twist_cp; a uniform change of 1 deg equals adding
    1 deg to every section's twist (the B-spline basis is a partition of unity)."""
    from mdao.plugin import AircraftGroup

    values = []
    for splines, inputs in (({"wing": {"twist": 5}}, {"ac.wing:twist_cp": np.ones(5)}),
                            (None, {"ac.wing:twist": load_aircraft(CONFIGS / "asw24").surfaces["wing"].twist + 1.0})):
        prob = om.Problem(reports=False)
        prob.model.add_subsystem("ac", AircraftGroup(config=str(CONFIGS / "asw24"), splines=splines))
        prob.setup()
        for k, v in inputs.items():
            prob.set_val(k, v)
        prob.run_model()
        values.append(prob.get_val("ac.aero:CL")[0])
    assert values[0] == pytest.approx(values[1], rel=1e-9)
