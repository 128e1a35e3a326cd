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




def _f16():
    from components.dynamics.models import f16

    return f16(_model("F16_aero"), _model("F16_prop"), _model("F16_inertia"), cg_percent_mac=25.0)


def test_case_11_f16_trim_matches_the_published_trim():
    """The F-16 data's trim (its README, quoted in SOURCES.md): 10,013 ft, 565.685 ft/s, wings level,
    CG at 25 % MAC with the forces and moments transferred from the 35 % MAC reference: pitch 2.6538 deg,
    horizontal tail -3.2410 deg, throttle 13.9019 %. Flat-Earth trim (standard gravity) here: 2.6542,
    -3.2412, 13.9013 (issue 16: within 0.02 deg, 0.02 deg, 0.05 points)."""
    from components.dynamics.trim import Control, trim

    result = trim(_f16(), [Control("elevatorDeflection", -25.0, 25.0, -3.0), Control("powerLeverAngle", 0.0, 100.0, 15.0)],
                  565.6854 * FT, 10013.0 * FT, heading=45.0 * DEG,
                  fixed={"aileronDeflection": 0.0, "rudderDeflection": 0.0})
    assert np.degrees(result.euler[1]) == pytest.approx(2.6538, abs=0.02)
    assert result.controls["elevatorDeflection"] == pytest.approx(-3.2410, abs=0.02)
    assert result.controls["powerLeverAngle"] == pytest.approx(13.9019, abs=0.05)
    assert max(abs(v) for v in result.residuals.values()) < 1e-8


def test_case_11_f16_holds_its_trim_over_the_rotating_earth_for_180_s():
    """Trimmed for level flight over the rotating WGS-84 Earth (pitch 2.63894 deg against sim 04's
    2.63873), then flown open loop for 180 s: within 45 ft of altitude, 0.08 deg of pitch and 1.2 deg of
    heading of sim 04 (issue 16; measured 0.15 ft, 0.0004 deg, 0.003 deg). A flat-Earth trim flown there
    climbs 53 ft in the same time, as sim 02 does (45 ft)."""
    from components.dynamics.trim import Control, trim_level_rotating

    ref = _case("Atmos_11_TrimCheckSubsonicF16", "04")
    earth = RotatingEarth()
    vehicle = _f16()
    result = trim_level_rotating(vehicle, earth, [Control("elevatorDeflection", -25.0, 25.0, -3.0),
                                                  Control("powerLeverAngle", 0.0, 100.0, 15.0)],
                                 565.6854 * FT, 10013.0 * FT, 45.0 * DEG, ref["latitude_deg"][0] * DEG,
                                 ref["longitude_deg"][0] * DEG, fixed={"aileronDeflection": 0.0, "rudderDeflection": 0.0})
    assert np.degrees(result.euler[1]) == pytest.approx(ref["eulerAngle_deg_Pitch"][0], abs=0.005)
    run = simulate(vehicle, earth, result.initial, 180.0, 0.5, rtol=1e-8, atol=1e-8, controls=lambda t: result.controls)
    assert len(run.times) == 361
    assert _largest(run.outputs, ref, ["altitudeMsl_ft"]) < 45.0
    assert _largest(run.outputs, ref, ["eulerAngle_deg_Pitch"], angles=True) < 0.08
    assert _largest(run.outputs, ref, ["eulerAngle_deg_Yaw"], angles=True) < 1.2


AUTOPILOT = dict(sasOn=1.0, apOn=1.0, keasCmd=287.8809, altCmd=10013.0, latOffset=0.0, baseChiCmd=45.0,
                 throttle=0.0, longStk=0.0, latStk=0.0, pedal=0.0)


@pytest.mark.parametrize("folder, command, at, value, band", [
    ("Atmos_13p1_SubsonicAltitudeChangeF16", ("altCmd", 5.0, 10113.0), 20.0, "altitudeMsl_ft", (10112.0, 10113.0, 2.0)),
    ("Atmos_13p3_SubsonicHeadingChangeF16", ("baseChiCmd", 15.0, 60.0), 30.0, "eulerAngle_deg_Yaw", (59.92, 59.94, 0.5))])
def test_case_13_f16_autopilot(folder, command, at, value, band):
    """Stretch cases 13.1 (+100 ft altitude command at 5 s) and 13.3 (+15 deg heading command at 15 s):
    the F-16 with its DAVE-ML stability augmentation and autopilot (F16_control.dml) in the loop, from
    sim 04's initial state. Issue 16: altitude at 20 s within 2 ft of the 10,112-10,113 ft band (measured
    10,112.85); heading at 30 s within 0.5 deg of the 59.92-59.94 deg band (measured 59.919)."""
    from components.dynamics.models import DaveController

    ref = _case(folder, "04")
    plant = _f16()
    vehicle = Vehicle(plant.mass, DaveController(_model("F16_control"), plant.forces))
    name, start, new = command

    def controls(t):
        return {**AUTOPILOT, name: new} if t >= start else dict(AUTOPILOT)

    run = simulate(vehicle, RotatingEarth(), _initial(ref), at, float(ref["time"][1] - ref["time"][0]), rtol=1e-8,
                   atol=1e-8, controls=controls)
    low, high, tolerance = band
    assert low - tolerance <= run.outputs[value][-1] <= high + tolerance
