"""The modes of a configuration (`mdao modes CONFIG`, `mdao compare --modes`): its deck linearised about a
steady glide at its flight condition (mdao.fly.session.aircraft_simulation; the configurations carry no
propulsion model). Checked against Lanchester's phugoid, the classical analytic approximation for any
aircraft (e.g. Etkin & Reid, Dynamics of Flight, 3rd ed., sec. 6.5: omega_p = sqrt(2) g / V, damping
ratio 1 / (sqrt(2) L/D)), which neglects compressibility and the pitching motion."""
import json

import numpy as np
import pytest

from mdao.cli import main
from mdao.config import load_aircraft
from mdao.fly.session import configured_altitude
from tests.conftest import CONFIGS

G0 = 9.80665


def test_tbw_modes_in_the_comparison_report(tmp_path, capsys):
    """`mdao compare configs/tbw --modes`: the report lists the TBW-I's five modes beside its derivatives,
    equal to `mdao modes configs/tbw`. The trim is at the configured density's ISA altitude (0.0006
    slug/ft^3 = 0.3092 kg/m^3: 12.03 km) and speed (787.73 ft/s). Measured: glide -3.48 deg (L/D 16.4), phugoid 0.0546 rad/s
    against Lanchester's 0.0578 (-5.5 %), damping 0.060 against 0.043; short period 2.2 rad/s, Dutch roll
    1.0 rad/s with damping 0.10, a stable spiral."""
    ac = load_aircraft(CONFIGS / "tbw")
    assert configured_altitude(ac) == pytest.approx(12.03e3, abs=10.0)  # ISA 1976: 0.3108 kg/m^3 at 12 km
    assert main(["compare", str(CONFIGS / "tbw"), "--alpha", "2.5", "--mach", "0.7", "--modes",
                 "--out", str(tmp_path)]) == 0
    capsys.readouterr()
    report = (tmp_path / "compare.md").read_text()
    assert "## Modes" in report and "| tbw | short period |" in report
    rows = (tmp_path / "modes.csv").read_text().splitlines()
    assert len(rows) == 6 and rows[0].startswith("config,mode,real,imag")
    assert main(["modes", str(CONFIGS / "tbw"), "--json"]) == 0
    alone = json.loads(capsys.readouterr().out)
    found = {m["name"]: m for m in alone["modes"]}
    table = {r.split(",")[1]: float(r.split(",")[2]) for r in rows[1:]}
    assert all(table[name] == pytest.approx(found[name]["eigenvalue"][0], rel=1e-9) for name in table)
    speed = ac.si.flight.speed
    lift_to_drag = 1.0 / np.tan(-np.radians(alone["trim"]["flight_path_deg"]))
    phugoid = found["phugoid"]
    assert phugoid["frequency_rad_s"] == pytest.approx(np.sqrt(2) * G0 / speed, rel=0.10)
    assert 0.5 < phugoid["damping"] * np.sqrt(2) * lift_to_drag < 1.5
    assert found["short period"]["damping"] > 0.2 and found["Dutch roll"]["damping"] > 0.0
    assert found["spiral"]["eigenvalue"][0] < 0.0


def test_tbw_holds_level_flight_for_60_s_hands_off():
    """configs/tbw/level.yaml: the TBW-I's deck with a thrust along the body axis through the centre of mass
    (configs/tbw/thrust.dml), trimmed level by elevator and throttle at its configured condition, flown 60 s
    hands-off (DOP853, 1e-10): the altitude stays within 1 ft of the trim's (measured: 0.00 ft). The thrust
    the trim finds balances the drag the glide trim implies: T / W within 2 % of tan(-gamma_glide) (the two
    trims' lift coefficients differ by the thrust's share, T sin(alpha) / W, under 0.1 %)."""
    from mdao.config import load_simulation
    from mdao.studies.simulate import run_simulation

    run = run_simulation(load_simulation(CONFIGS / "tbw" / "level.yaml"))
    altitude = np.asarray(run["result"].outputs["altitudeMsl_ft"])
    assert run["result"].outputs["time"][-1] == pytest.approx(60.0)
    assert np.max(np.abs(altitude - altitude[0])) < 1.0
    thrust_lbf = run["trim"].controls["throttle"] * 44400.0  # thrust.dml: throttle x 2 x 22,200 lbf
    from mdao.fly.session import aircraft_simulation
    from mdao.studies.simulate import run_trim

    glide = run_trim(aircraft_simulation(CONFIGS / "tbw"))
    vn, _, vd = glide.initial.velocity_ned
    weight_lbf = load_aircraft(CONFIGS / "tbw").config.mass.mass * 32.174  # slug -> lbf
    assert thrust_lbf / weight_lbf == pytest.approx(vd / vn, rel=0.02)


def test_compare_modes_says_why_a_configuration_has_none(tmp_path, capsys):
    """A configuration the modes cannot be had for (here the ASW-24 without its mass block, as an imported
    OpenVSP model comes) is a row saying why in the report, and the comparison still completes."""
    text = (CONFIGS / "asw24" / "aircraft.yaml").read_text().replace("../airfoils", str(CONFIGS / "airfoils"))
    start, end = text.index("\nmass:"), text.index("\nflight:")
    (tmp_path / "massless").mkdir()
    (tmp_path / "massless" / "aircraft.yaml").write_text(text[:start] + text[end:])
    assert main(["compare", str(tmp_path / "massless"), "--alpha", "2", "--modes", "--out", str(tmp_path / "out")]) == 0
    capsys.readouterr()
    report = (tmp_path / "out" / "compare.md").read_text()
    assert "the configuration has no mass block" in report
