"""The compiled RK4 (components.dynamics.compiled) against the Python path it replaces: the same
equations and the same DAVE-ML calculations, so the same trajectory to round-off, the same clamps
logged, and the Python path wherever the compiled one does not apply. The model is NASA
TM-2015-218675's F-16 (configs/sim/models, SOURCES.md there), trimmed as in check case 11."""
import numpy as np
import pytest

from components.dynamics import compiled
from components.dynamics.inputs import Gust, wind_field
from components.dynamics.models import model_warnings
from components.dynamics.simulate import rk4_steps, simulate
from mdao.config import load_simulation
from mdao.studies.simulate import earth_of, run_trim, vehicle_of

from tests.conftest import ROOT


@pytest.fixture(scope="module")
def f16():
    loaded = load_simulation(ROOT / "configs" / "sim" / "f16_level.yaml")
    return loaded, run_trim(loaded)


def _fly(loaded, trimmed, schedule, compiled_path, t_end=10.0, **kw):
    vehicle = vehicle_of(loaded)
    result = simulate(vehicle, earth_of(loaded), trimmed.initial, t_end, 0.5, method="rk4", step=0.01,
                      controls=schedule, compiled=compiled_path, **kw)
    return result, model_warnings(vehicle.forces)


def test_compiled_run_is_the_python_run(f16):
    """A 1 s push of 8 deg trailing edge down (it takes the angle of attack to -11 deg, below the aero
    tables' -10 deg, so the clamps are exercised), flown 10 s: states within 1e-9 relative, every named
    output within 1e-9, and the same limit-log entries (count and farthest value)."""
    loaded, trimmed = f16
    trim = dict(trimmed.controls)

    def schedule(t):
        return {**trim, "elevatorDeflection": trim["elevatorDeflection"] + (8.0 if 1.0 < t < 2.0 else 0.0)}

    python, python_log = _fly(loaded, trimmed, schedule, False)
    fast, fast_log = _fly(loaded, trimmed, schedule, True)
    scale = np.maximum(np.abs(python.states).max(axis=0), 1.0)
    assert np.abs(fast.states - python.states).max(axis=0) / scale == pytest.approx(np.zeros(13), abs=1e-9)
    for name, values in python.outputs.items():
        assert fast.outputs[name] == pytest.approx(values, rel=1e-9, abs=1e-9), name
    assert fast_log == python_log
    assert len(python_log) == 1 and "angleOfAttack below the table range -10" in python_log[0]


def test_compiled_path_taken_only_where_it_applies(f16):
    """A wind field needs the Python path (plan returns None); the default still-air run plans the
    aerodynamics and the engine as compiled parts."""
    loaded, trimmed = f16
    vehicle = vehicle_of(loaded)
    wind = wind_field([Gust("step", "ned", 1.0, (0.0, 5.0, 0.0))])
    assert compiled.plan(vehicle, earth_of(loaded), wind, sorted(trimmed.controls)) is None
    names, parts = compiled.plan(vehicle, earth_of(loaded), None, sorted(trimmed.controls))
    assert set(parts) == {"aero", "prop"} and "elevatorDeflection" in names


def test_fixed_steps_land_on_output_times():
    """The one stepping rule of both RK4 paths: a 0.3 s step over outputs every 0.5 s
    gives steps 0.3, 0.2, then 0.3, 0.2 ..., each output time ending a step."""
    start, size, record = rk4_steps(np.array([0.0, 0.5, 1.0]), 0.3)
    assert size == pytest.approx([0.3, 0.2, 0.3, 0.2])
    assert start == pytest.approx([0.0, 0.3, 0.5, 0.8])
    assert record.tolist() == [False, True, False, True]


@pytest.mark.parametrize("method", ["rk4", "DOP853"])
def test_stop_outside_tables(f16, method):
    """With stop_outside_tables, the push that takes alpha below the aero tables' -10 deg ends the run
    there, naming the variable, instead of clamping: alpha reaches -10 deg between 1.4 and 2.2 s
    (the clamping run above crosses it there); the samples kept stay inside the tables."""
    loaded, trimmed = f16
    trim = dict(trimmed.controls)

    def schedule(t):
        return {**trim, "elevatorDeflection": trim["elevatorDeflection"] + (8.0 if 1.0 < t < 2.0 else 0.0)}

    vehicle = vehicle_of(loaded)
    result = simulate(vehicle, earth_of(loaded), trimmed.initial, 10.0, 0.1, method=method, step=0.01,
                      rtol=1e-8, atol=1e-8, controls=schedule, stop_outside_tables=True)
    assert "left a model's range" in result.message and "angleOfAttack below the table range -10" in result.message
    t_stop = float(result.message.split("t = ")[1].split(" s")[0])
    assert 1.4 < t_stop < 2.2 and result.times[-1] <= t_stop
    assert result.outputs["angleOfAttack_deg"].min() > -10.0
