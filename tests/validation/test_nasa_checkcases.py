"""The 6-DOF simulator (components.dynamics) against NASA's check cases: NASA/TM-2015-218675, Murri,
Jackson, Shelton et al., "Check-Cases for Verification of 6-Degree-of-Freedom Flight Vehicle
Simulations" (NESC), the CSVs in ../shared/reference/sim/checkcases with the DAVE-ML models beside them
(SOURCES.md there). Initial conditions are each file's first row; tolerances are issue 16's, sized from
how far the independent simulations in the files differ from each other.
"""
import csv

import numpy as np
import pytest

from components.dynamics.models import DaveAero, mass_properties
from components.dynamics.simulate import InitialState, RotatingEarth, Vehicle, simulate
from components.dynamics.units import DEG, FT

from tests.conftest import reference


def _case(folder: str, sim: str) -> dict:
    path = reference("sim", "checkcases", folder, f"{folder.split('_')[0]}_{folder.split('_')[1]}_sim_{sim}.csv")
    rows = list(csv.DictReader(path.open()))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def _initial(d: dict) -> InitialState:
    return InitialState(
        d["latitude_deg"][0] * DEG, d["longitude_deg"][0] * DEG, d["altitudeMsl_ft"][0] * FT,
        tuple(d[f"feVelocity_ft_s_{a}"][0] * FT for a in "XYZ"),
        tuple(d[f"eulerAngle_deg_{a}"][0] * DEG for a in ("Yaw", "Pitch", "Roll")),
        tuple(d[f"bodyAngularRateWrtEi_deg_s_{a}"][0] * DEG for a in ("Roll", "Pitch", "Yaw")))


def _model(name: str):
    return reference("sim", "models_daveml", f"{name}.dml")


def _largest(ours: dict, theirs: dict, names, angles=False) -> float:
    out = 0.0
    for name in names:
        diff = ours[name] - theirs[name][: len(ours[name])]
        if angles:
            diff = (diff + 180.0) % 360.0 - 180.0
        out = max(out, float(np.max(np.abs(diff))))
    return out


RATES = [f"bodyAngularRateWrtEi_deg_s_{a}" for a in ("Roll", "Pitch", "Yaw")]
EULER = [f"eulerAngle_deg_{a}" for a in ("Yaw", "Pitch", "Roll")]


def test_case_01_dropped_sphere_wgs84_j2_rotating():
    """Dragless sphere dropped from 30,000 ft over 0 N 0 E: altitude at 30 s within 0.01 ft of
    15,598.9044 ft (measured 15,598.90435; 3.5e-6 ft from sim 04 over the whole run)."""
    ref = _case("Atmos_01_DroppedSphere", "04")
    run = simulate(Vehicle(mass_properties(_model("cannonball_inertia"))), RotatingEarth(), _initial(ref), 30.0, 0.1)
    assert run.outputs["altitudeMsl_ft"][-1] == pytest.approx(15598.9044, abs=0.01)
    assert _largest(run.outputs, ref, ["altitudeMsl_ft"]) < 0.01


@pytest.mark.parametrize("sim", ["01", "04"])
def test_case_02_tumbling_brick_without_damping(sim):
    """Torque-free brick, initial inertial rates 10, 20, 30 deg/s: body rates within 1e-8 deg/s and Euler
    angles (w.r.t. the local NED of the rotating Earth) within 1e-3 deg of sims 01 and 04 over 30 s
    (measured 5e-11 / 3e-10 deg/s and 2e-9 / 6e-9 deg). Sim 02 is an outlier in Euler angles (3.7 deg)."""
    ref = _case("Atmos_02_TumblingBrickNoDamping", sim)
    run = simulate(Vehicle(mass_properties(_model("brick_inertia"))), RotatingEarth(), _initial(ref), 30.0, 0.1,
                   rtol=1e-12, atol=1e-12)
    assert _largest(run.outputs, ref, RATES) < 1e-8
    assert _largest(run.outputs, ref, EULER, angles=True) < 1e-3


def test_case_03_tumbling_brick_with_damping():
    """The brick with its DAVE-ML damping (Clp = Cmq = Cnr = -1, no drag, as the case specifies): rates
    within 0.08 deg/s and Euler angles within 0.6 deg of sim 04 (measured 0.0038 deg/s, 0.089 deg)."""
    ref = _case("Atmos_03_TumblingBrickDamping", "04")
    vehicle = Vehicle(mass_properties(_model("brick_inertia")), DaveAero(_model("brick_aero"), forces=False))
    run = simulate(vehicle, RotatingEarth(), _initial(ref), 30.0, 0.1)
    assert _largest(run.outputs, ref, RATES) < 0.08
    assert _largest(run.outputs, ref, EULER, angles=True) < 0.6


@pytest.mark.parametrize("folder, sim, tolerance, measured", [
    ("Atmos_06_DroppedSphereEllipsoidalNoWind", "01", 0.5, 0.28),
    ("Atmos_06_DroppedSphereEllipsoidalNoWind", "02", 0.5, 0.13),
    ("Atmos_09_EastwardCannonball", "01", 5.0, 4.16),
    ("Atmos_09_EastwardCannonball", "02", 5.0, 1.45)])
def test_sphere_with_drag_and_eastward_cannonball(folder, sim, tolerance, measured):
    """Case 6 (sphere, CD 0.1, dropped from 30,000 ft through the 1976 atmosphere) within 0.5 ft of
    altitude over the run; case 9 (launched east from 0 ft at 1000 ft/s east and up) within 5 ft (the
    two stored sims differ by 2.7 ft). `measured` is this code's largest difference."""
    ref = _case(folder, sim)
    vehicle = Vehicle(mass_properties(_model("cannonball_inertia")), DaveAero(_model("cannonball_aero")))
    run = simulate(vehicle, RotatingEarth(), _initial(ref), float(ref["time"][-1]), 0.1)
    assert len(run.times) == len(ref["time"])
    assert _largest(run.outputs, ref, ["altitudeMsl_ft"]) < tolerance
