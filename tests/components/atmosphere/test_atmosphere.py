"""ISA against the U.S. Standard Atmosphere 1976 tables (NOAA-S/T 76-1562, Table I, geopotential
altitude): sea level 288.15 K, 101325 Pa, 1.2250 kg/m^3, a 340.29 m/s, mu 1.7894e-5 Pa s;
11 km 216.65 K, 22632 Pa, 0.36392 kg/m^3; 20 km 5474.9 Pa, 0.088035 kg/m^3."""
import numpy as np
import openmdao.api as om
import pytest
from openmdao.utils.assert_utils import assert_check_partials

from components.atmosphere import AtmosphereError, flight_state, isa
from components.atmosphere.component import FlightConditionComp


@pytest.mark.parametrize("h, T, p, rho", [(0.0, 288.15, 101325.0, 1.2250), (11000.0, 216.65, 22632.0, 0.36392),
                                          (20000.0, 216.65, 5474.9, 0.088035)])
def test_isa_table(h, T, p, rho):
    atm = isa(h)
    assert atm.temperature == pytest.approx(T, abs=0.01)
    assert atm.pressure == pytest.approx(p, rel=1e-4)
    assert atm.density == pytest.approx(rho, rel=1e-4)


def test_sea_level_sound_speed_and_viscosity():
    atm = isa(0.0)
    assert atm.speed_of_sound == pytest.approx(340.29, abs=0.01)
    assert atm.viscosity == pytest.approx(1.7894e-5, rel=1e-4)


def test_out_of_range_altitude_is_refused():
    with pytest.raises(AtmosphereError):
        isa(60000.0)


def test_speed_and_density_condition():
    """Seed VSPAERO condition: V 787.73 ft/s, rho 0.0006 slug/ft^3 -> q = 186.2 lbf/ft^2
    (tbw1_transport.yaml, aero_checks.cruise_CL_estimate note)."""
    fs = flight_state(0.7, speed=787.73 * 0.3048, density=0.0006 * 515.3788)
    assert fs.dynamic_pressure / 47.880259 == pytest.approx(186.2, rel=1e-3)


@pytest.mark.parametrize("mode, values", [("altitude", {"flight:altitude": 9000.0}),
                                          ("altitude", {"flight:altitude": 14000.0}),
                                          ("speed_density", {"flight:speed": 240.0, "flight:density": 0.31})])
def test_flight_component_partials(mode, values):
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("flight", FlightConditionComp(mode=mode), promotes=["*"])
    prob.setup()
    prob.set_val("flight:mach", 0.7)
    for name, value in values.items():
        prob.set_val(name, value)
    prob.run_model()
    assert_check_partials(prob.check_partials(out_stream=None, form="central", step=1e-3), atol=1e-6, rtol=1e-6)


def test_density_altitude_inverts_each_layers_density_law():
    """The closed-form inverse returns the altitude whose ISA density it is, in every layer and at the
    layer bases, to 1e-9 m (the forward model is checked against the 1976 standard above); outside the
    range it is refused."""
    from components.atmosphere.isa import AtmosphereError, density_altitude

    for h in np.concatenate([np.linspace(-610.0, 47000.0, 97), [0.0, 11000.0, 20000.0, 32000.0]]):
        assert abs(density_altitude(isa(h).density) - h) < 1e-9
    for rho in (1.4, 1e-4, float("nan")):
        with pytest.raises(AtmosphereError):
            density_altitude(rho)
