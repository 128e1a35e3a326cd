"""The simulation stage from YAML: `mdao trim`, `mdao simulate` (records its inputs beside its results)
and `mdao replay` (reproduces them), with control histories and bad input refused cleanly."""
import json

import numpy as np
import pytest

from components.dynamics.inputs import ControlHistory, InputError
from mdao.cli import main

from tests.conftest import CONFIGS


def test_trim_verb_gives_the_case_11_trim(capsys):
    """configs/sim/f16_level.yaml trims the check cases' F-16 over the rotating Earth: pitch 2.6389 deg,
    tail -3.2328 deg, throttle 13.874 % (the flat-Earth trim is the published 2.6538 / -3.2410 / 13.902;
    tests/validation/test_nasa_checkcases.py)."""
    assert main(["trim", str(CONFIGS / "sim" / "f16_level.yaml"), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["euler_deg"][1] == pytest.approx(2.6389, abs=0.001)
    assert out["controls"]["elevatorDeflection"] == pytest.approx(-3.2328, abs=0.001)
    assert max(abs(v) for v in out["residuals"].values()) < 1e-8


def test_simulate_records_and_replay_reproduces(tmp_path, capsys):
    """The elevator doublet (control history CSV, fixed-step RK4): the run writes results.csv and
    record.json; replaying the record reproduces every column to 1e-12 relative (issue 16), and a second
    run into the same folder is refused without --overwrite."""
    sim = CONFIGS / "sim" / "f16_doublet.yaml"
    out = tmp_path / "run"
    assert main(["simulate", str(sim), "--out", str(out), "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["steps"] == 401 and summary["final"]["time"] == pytest.approx(20.0)
    record = json.loads((out / "record.json").read_text())
    assert record["spec"]["control_history"] == "f16_doublet.csv" and record["trim"] is not None
    assert main(["replay", str(out / "record.json")]) == 0
    replayed = json.loads(capsys.readouterr().out)
    assert replayed["reproduced"] and replayed["largest_relative_difference"] <= 1e-12
    assert main(["simulate", str(sim), "--out", str(out)]) == 2
    assert "already holds a run" in capsys.readouterr().err
    # the doublet moves the pitch rate: first nose down (trailing edge down), then up
    import csv

    rows = list(csv.DictReader((out / "results.csv").open()))
    q = np.array([float(r["bodyAngularRateWrtEi_deg_s_Pitch"]) for r in rows])
    t = np.array([float(r["time"]) for r in rows])
    assert q[(t > 2.0) & (t < 3.0)].min() < -1.0 and q[(t > 3.0) & (t < 4.2)].max() > 1.0


def test_bad_control_history_and_simulation_files(tmp_path, capsys):
    """A history whose time does not increase names its file and line; a simulation file naming a missing model
    is one line with file, line and field, exit 2."""
    bad = tmp_path / "bad.csv"
    bad.write_text("time,elevatorDeflection\n0,0\n1,1\n1,2\n")
    with pytest.raises(InputError, match=r"bad.csv:4: time does not increase"):
        ControlHistory(bad)
    sim = tmp_path / "sim.yaml"
    sim.write_text("name: x\nvehicle: {inertia: missing.dml}\nduration: 1.0\n")
    assert main(["simulate", str(sim), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "vehicle.inertia" in err[0] and "missing.dml" in err[0] and ":2:" in err[0]


def test_updraft_gust_raises_the_angle_of_attack(tmp_path, capsys):
    """configs/sim/f16_gust.yaml: a 20 ft/s vertical 1-cosine gust over 2 s at 565.7 ft/s. Entered
    instantly it would add atan(20 / 565.7) = 2.02 deg of incidence; the aircraft plunges and pitches with
    it, so the peak gain is less (measured 1.03 deg at 1.75 s), inside the gust."""
    import csv

    assert main(["simulate", str(CONFIGS / "sim" / "f16_gust.yaml"), "--out", str(tmp_path / "g")]) == 0
    rows = list(csv.DictReader((tmp_path / "g" / "results.csv").open()))
    alpha = np.array([float(r["angleOfAttack_deg"]) for r in rows])
    t = np.array([float(r["time"]) for r in rows])
    rise = alpha.max() - alpha[0]
    assert 0.5 < rise < np.degrees(np.arctan(20 / 565.6854))
    assert 1.0 < t[alpha.argmax()] < 3.0


def test_modes_verb_on_the_f16(capsys):
    """`mdao modes` trims the check cases' F-16 (flat Earth) and names five stable modes (measured: short
    period 2.50 rad/s zeta 0.45, phugoid 0.075 rad/s zeta 0.095, Dutch roll 3.32 rad/s zeta 0.12)."""
    assert main(["modes", str(CONFIGS / "sim" / "f16_level.yaml"), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    found = {m["name"]: m for m in out["modes"]}
    assert set(found) == {"phugoid", "short period", "Dutch roll", "roll subsidence", "spiral"}
    assert found["short period"]["frequency_rad_s"] == pytest.approx(2.50, abs=0.05)
    assert found["phugoid"]["frequency_rad_s"] < 0.2


def test_csv_and_plot_outputs(tmp_path, capsys):
    """trim and modes print CSV tables; modes --plot writes the root plot."""
    assert main(["trim", str(CONFIGS / "sim" / "f16_level.yaml"), "--csv"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0] == "quantity,value" and any(line.startswith("powerLeverAngle,") for line in lines)
    plot = tmp_path / "modes.png"
    assert main(["modes", str(CONFIGS / "sim" / "f16_level.yaml"), "--csv", "--plot", str(plot)]) == 0
    rows = capsys.readouterr().out.splitlines()
    assert rows[0].startswith("mode,real,imag") and len(rows) == 6 and plot.stat().st_size > 10_000
