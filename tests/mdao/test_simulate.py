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
