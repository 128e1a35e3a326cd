"""The live flight behind `mdao fly` (mdao.fly.session): levers found from the vehicle's own model, the
trim held hands-off, the aircraft answering the stick as physics says, and every flight recorded as a
simulation file that `mdao simulate` flies again to the same states, bit for bit."""
import csv

import numpy as np
import pytest

from components.dynamics.units import DEG
from mdao.cli import main
from mdao.config import load_simulation
from mdao.fly.session import MAX_CATCH_UP, FlightSession, Lever, aircraft_simulation
from mdao.studies.simulate import run_trim
from tests.conftest import CONFIGS

G0 = 9.80665


@pytest.fixture(scope="module")
def asw24(tmp_path_factory):
    return FlightSession(load_simulation(CONFIGS / "asw24" / "glide.yaml"), tmp_path_factory.mktemp("asw24"))


def energy_height(frames) -> np.ndarray:
    """Total energy per unit weight, m: no engine, so drag can only take it away."""
    return np.array([f["altitude"] + f["tas"] ** 2 / (2 * G0) for f in frames])


def test_levers_are_found_from_the_model(asw24):
    """ASW-24 (configs/asw24/glide.yaml, controls named elevator, aileron, rudder in its deck): each
    axis takes the control that accelerates the glider most about it, the direction from the sign of
    that acceleration (stick back: nose-up), full travel at the deck's table ends (+-20 deg), the stick's
    centre at the 6-DOF trim's elevator."""
    levers = asw24.levers
    assert {a: lv.control for a, lv in levers.items()} == {"pitch": "elevator", "roll": "aileron", "yaw": "rudder"}
    assert all((lv.lower, lv.upper) == (-20.0, 20.0) and "breakpoints" in lv.range_from for lv in levers.values())
    trimmed = run_trim(load_simulation(CONFIGS / "asw24" / "glide.yaml"))
    assert levers["pitch"].neutral == pytest.approx(trimmed.controls["elevator"], abs=1e-9)
    # trailing edge up (negative) pitches the nose up; the right aileron down (positive) rolls left
    assert levers["pitch"].sign == -1 and levers["roll"].sign == -1 and levers["yaw"].sign == 1
    pitch = levers["pitch"]
    assert pitch.value(1.0) == -20.0 and pitch.value(-1.0) == 20.0 and pitch.value(0.0) == pitch.neutral
    assert pitch.value(0.5) == pytest.approx(0.5 * (pitch.neutral - 20.0))


def test_levers_of_a_powered_vehicle_and_a_stabilator(tmp_path):
    """The F-16 of NASA check case 11 (configs/sim/f16_fly.yaml): the throttle is its propulsion model's
    power lever, the aileron and rudder travel the file's cockpit block (21.5 and 30 deg, from the check
    cases' own control law); with +LWD aileron and +TEL rudder, stick right and right pedal are negative.
    The P92-J (configs/p92j/stall.yaml) pitches with its stabilator, not its flap, which is held."""
    f16 = FlightSession(load_simulation(CONFIGS / "sim" / "f16_fly.yaml"), tmp_path / "f16")
    assert {a: (lv.control, lv.sign) for a, lv in f16.levers.items()} == {
        "pitch": ("elevatorDeflection", -1), "roll": ("aileronDeflection", -1), "yaw": ("rudderDeflection", -1),
        "throttle": ("powerLeverAngle", 1)}
    assert (f16.levers["roll"].lower, f16.levers["roll"].upper) == (-21.5, 21.5)
    assert (f16.levers["yaw"].lower, f16.levers["yaw"].upper) == (-30.0, 30.0)
    throttle = f16.levers["throttle"]
    assert throttle.value(throttle.position(throttle.neutral)) == pytest.approx(throttle.neutral)
    p92j = FlightSession(load_simulation(CONFIGS / "p92j" / "stall.yaml"), tmp_path / "p92j")
    assert p92j.levers["pitch"].control == "stabilator"
    flap = p92j.levers["flap"]  # no axis: set on the page's keys, in degrees, within its tables' range
    assert flap.axis == "auxiliary" and flap.neutral == 0.0 and any(note.startswith("flap:") for note in p92j.notes)
    for _ in range(8):
        frame = p92j.fly({"flap": 15.0}, 0.1)
    assert frame["controls"]["flap"] == 15.0 and p92j.fly({"flap": 99.0}, 0.1)["controls"]["flap"] == flap.upper
    assert p92j.save()["largest_state_difference"] == 0.0


def test_hands_off_holds_the_trimmed_glide(asw24):
    """Requests at uneven intervals (as a page makes them) fly the time asked, to within one step, and
    hands off the glider stays in its trimmed glide: sink V sin(gamma) of the 6-DOF trim within 0.005 m/s,
    pitch within 0.02 deg, after 20 s."""
    asw24.start()
    vn, ve, vd = asw24.initial.velocity_ned
    asked = 0.0
    rng = np.random.default_rng(1)
    while asked < 20.0:
        dt = float(rng.uniform(0.013, 0.05))
        frame = asw24.fly({}, dt)
        asked += dt
    assert abs(frame["t"] - asked) <= 0.0100001
    assert frame["vario"] == pytest.approx(-vd, abs=0.005)
    assert frame["pitch"] == pytest.approx(asw24.initial.euler[1] / DEG, abs=0.02)
    assert frame["g"] == pytest.approx(np.cos(np.arctan2(-vd, np.hypot(vn, ve))), abs=0.002)  # n = cos(gamma)


def test_the_glider_answers_the_stick_as_physics_says(asw24):
    """Stick half back for 2 s: the nose rises (pitch rate above 2 deg/s, pitch up by more than 3 deg)
    and the load factor passes 1.1 g; stick half right then banks it right. Without an engine the total
    energy h + V^2/2g can only fall (drag): it never rises by more than 1 mm between frames."""
    asw24.start()
    level = asw24.fly({}, 0.05)
    for _ in range(40):
        asw24.fly({"pitch": 0.5}, 0.05)
    pulled = asw24.flight.frames
    assert max(f["q"] for f in pulled) > 2.0
    assert pulled[-1]["pitch"] > level["pitch"] + 3.0
    assert max(f["g"] for f in pulled) > 1.1
    for _ in range(40):
        asw24.fly({"roll": 0.5}, 0.05)
    assert asw24.flight.frames[-1]["roll"] > 5.0
    assert np.max(np.diff(energy_height(asw24.flight.frames))) < 1e-3


def test_a_flight_is_recorded_and_flies_again_bit_for_bit(asw24, capsys):
    """A flight with inputs changed at uneven times, one changed and changed back within a step, is saved
    as flight.yaml + controls.csv; `mdao simulate`'s run of that file (saving does it) takes the same
    steps with the same controls and gives the live states exactly, and `mdao replay` reproduces it."""
    asw24.start()
    script = [({"pitch": 0.3}, 0.5), ({"pitch": 0.3, "yaw": 0.4}, 0.004), ({"pitch": 0.0}, 0.003),
              ({"roll": -0.6}, 0.7), ({"roll": 0.2, "yaw": -0.2}, 1.1), ({}, 0.6)]
    for inputs, seconds in script:
        for _ in range(max(1, round(seconds / 0.033))):
            asw24.fly(inputs, min(seconds, 0.033))
    saved = asw24.save()
    assert saved["largest_state_difference"] == 0.0
    folder = asw24.flight.saved
    with (folder / "controls.csv").open() as fh:
        times = [float(r[0]) for r in list(csv.reader(fh))[1:]]
    assert np.all(np.diff(times) > 0)
    flight = load_simulation(folder / "flight.yaml").simulation
    assert flight.integrator.method == "rk4" and flight.duration == saved["duration"]
    capsys.readouterr()
    assert main(["replay", str(folder / "record.json")]) == 0
    assert '"reproduced": true' in capsys.readouterr().out
    again = asw24.save()  # a second save of the same flight goes to the same folder
    assert again["folder"] == saved["folder"]


def test_a_configuration_flies_without_a_simulation_file(tmp_path):
    """`mdao fly configs/asw24`: a flat-Earth glide trim at the configuration's flight speed (27.94 m/s)
    and 1000 m, by the control found to pitch it (the elevator); a page that asks for more than
    MAX_CATCH_UP at once gets that much, and hands off it glides steadily down."""
    loaded = aircraft_simulation(CONFIGS / "asw24", altitude=1000.0)
    trim = loaded.simulation.trim
    assert trim.kind == "glide" and trim.speed == pytest.approx(27.94) and trim.controls[0].name == "elevator"
    session = FlightSession(loaded, tmp_path)
    assert session.fly({}, 1.0)["t"] == pytest.approx(MAX_CATCH_UP)
    for _ in range(3):
        frame = session.fly({}, MAX_CATCH_UP)
    assert frame["t"] == pytest.approx(1.0)
    assert frame["vario"] < 0 and frame["altitude"] == pytest.approx(1000.0 + frame["vario"], abs=0.01)


def test_lever_positions_clip():
    lever = Lever("roll", "aileron", -10.0, 20.0, 5.0, 1, "test")
    assert lever.value(2.0) == 20.0 and lever.value(-3.0) == -10.0 and lever.value(-0.5) == -2.5


def test_fly_refuses_bad_targets_with_status_2(tmp_path, capsys):
    """A missing file, trim options given to a simulation file, and a port already taken each end with
    one line naming the file or the argument, and status 2, before any page is served."""
    assert main(["fly", str(tmp_path / "nowhere.yaml")]) == 2
    assert "nowhere.yaml" in capsys.readouterr().err
    assert main(["fly", str(CONFIGS / "asw24" / "glide.yaml"), "--speed", "30"]) == 2
    assert "--speed and --altitude are for a configuration" in capsys.readouterr().err
    import socket

    with socket.socket() as taken:
        taken.bind(("127.0.0.1", 0))
        taken.listen()
        port = taken.getsockname()[1]
        assert main(["fly", str(CONFIGS / "asw24" / "glide.yaml"), "--port", str(port), "--out", str(tmp_path)]) == 2
    assert f"cannot listen on 127.0.0.1:{port}" in capsys.readouterr().err


def test_a_state_outside_the_deck_is_reported(asw24):
    """At 40 deg of sideslip the ASW-24's deck (sideslip tables to 20 deg) holds its table ends: the
    frame names what was held, so the page can say the flight has left what the model knows."""
    asw24.start()
    x = asw24.flight.x.copy()
    speed, beta, alpha = float(np.linalg.norm(x[3:6])), np.radians(40.0), np.radians(4.0)
    x[3:6] = speed * np.array([np.cos(alpha) * np.cos(beta), np.sin(beta), np.sin(alpha) * np.cos(beta)])
    frame = asw24.frame(0.0, x)
    assert frame["beta"] == pytest.approx(40.0)
    assert frame["clamped"] == ["angleOfSideslip above the table range 20"]
    assert asw24.frame(0.0, asw24.flight.x)["clamped"] == []


def test_fly_and_modes_refuse_a_configuration_without_mass(tmp_path, capsys):
    """The ASW-24 with its mass block taken out: `mdao fly` and `mdao modes` name the file and the field."""
    text = (CONFIGS / "asw24" / "aircraft.yaml").read_text().replace("../airfoils", str(CONFIGS / "airfoils"))
    start, end = text.index("\nmass:"), text.index("\nflight:")
    (tmp_path / "aircraft.yaml").write_text(text[:start] + text[end:])
    for verb in ("fly", "modes"):
        assert main([verb, str(tmp_path / "aircraft.yaml")]) == 2
        assert "aircraft.yaml: mass: the configuration has no mass block" in capsys.readouterr().err
