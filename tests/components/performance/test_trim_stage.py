"""The trim stage in the OpenMDAO group (fidelity.trim: {method: balance}): lift = weight and Cm = 0 by a
Newton solve around the aero stage; the same trim as the performance kernel's (components.performance.trim,
a separate path: Newton/Brent on the model) and exact total derivatives through it."""
import numpy as np
import openmdao.api as om
import pytest

from components.aero.interface import Condition
from components.performance.trim import trim_for_lift
from mdao import build_group
from mdao.config import load_aircraft
from mdao.dsm import flight_state_of
from mdao.studies.aircraft import aircraft_model

from tests.conftest import CONFIGS


@pytest.fixture(scope="module")
def asw24_trimmed():
    ac = load_aircraft(CONFIGS / "asw24")
    prob = om.Problem(build_group(ac, {"trim": "balance"}), reports=False)
    prob.setup(force_alloc_complex=True)
    prob.run_model()
    return ac, prob


def test_group_trim_balances_lift_and_moment(asw24_trimmed):
    """CL = W / (q S) to 1e-10 and the aircraft's Cm (lifting surfaces and the fuselage's Multhopp
    moment) = 0 to 1e-10 at the configured 27.94 m/s and 350 kg."""
    ac, prob = asw24_trimmed
    q = prob.get_val("flight:dynamic_pressure", units="Pa")[0]
    assert prob.get_val("aero:CL")[0] == pytest.approx(350.0 * 9.80665 / (q * 10.0), rel=1e-10)
    total = prob.get_val("aero:Cm")[0] + prob.get_val("aero:Cm_body")[0]
    assert abs(total) < 1e-10 and prob.get_val("aero:Cm_body")[0] > 0  # the body destabilises


def test_group_trim_equals_the_performance_kernel(asw24_trimmed):
    """The kernel's trim_for_lift on the complete-aircraft model (mdao.studies.aircraft: the same line,
    the same body terms, the build-up's drag) finds the same alpha and elevator to 1e-7 deg."""
    ac, prob = asw24_trimmed
    model = aircraft_model(ac, flight_state_of(ac, ac.si.flight.mach), "lifting_line")
    point = trim_for_lift(model, prob.get_val("trim:CL_required")[0], "elevator", (-25.0, 25.0))
    assert point.trimmed
    assert prob.get_val("flight:alpha", units="deg")[0] == pytest.approx(point.alpha, abs=1e-7)
    assert prob.get_val("control:elevator", units="deg")[0] == pytest.approx(point.deflection, abs=1e-7)
    assert model.coefficients(Condition(alpha=point.alpha, deflections={"elevator": point.deflection}))["Cm"] == \
        pytest.approx(0.0, abs=1e-9)


def test_total_derivatives_through_the_trim(asw24_trimmed):
    """check_totals: d(CD, alpha, elevator)/d(wing twist, weight) through the Newton-solved trim against
    central differences (relative 1e-5)."""
    _, prob = asw24_trimmed
    data = prob.check_totals(["aero:CD", "flight:alpha", "control:elevator"], ["wing:twist", "mass:weight"],
                             method="fd", form="central", step=1e-5, step_calc="rel", out_stream=None)
    for key, entry in data.items():
        ref = np.abs(entry["J_fwd"]).max()
        assert np.abs(entry["J_fwd"] - entry["J_fd"]).max() <= 1e-5 * max(ref, 1e-8), key
