"""How configs/p92j/three_stalls.csv was made: a scripted pilot flies the P-92J through three consecutive
power-off stalls in the live flight of `mdao fly` (mdao.fly.session), and the flight's recorded control
history is the scenario's input. The seed's own flight-test stabilator history is not public; this one
follows the same procedure by rule, not by fitting anything to a result:

- from the 90 km/h glide trim (configs/p92j/stall.yaml), decelerate at 1 kt/s on the quasi-static trim
  stabilator of each speed (the 6-DOF glide trim at 20-31 m/s), with pitch-rate damping
  (0.5 deg of stabilator per deg/s);
- below the lowest speed that trims (20 m/s), keep pulling at 1.5 deg/s until the load factor breaks
  (0.1 g below its peak in the pull), the angle of attack passes 22 deg, or the stabilator reaches its stop;
- recover: 3 deg of push from the 90 km/h trim for 1.5 s, then hold that trim's pitch attitude
  (1 deg of stabilator per deg of pitch, with the same rate damping) for at least 15 s, until the speed is
  back within 0.5 m/s of 25 m/s;
- three times.

Run from the checkout: .venv/bin/python configs/p92j/three_stalls_pilot.py (writes three_stalls.csv here).
"""
from __future__ import annotations

import sys
import tempfile
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parents[1]))

from mdao.config import load_simulation  # noqa: E402
from mdao.config.loader import LoadedSimulation  # noqa: E402
from mdao.fly.session import RECORD_STEP, FlightSession  # noqa: E402
from mdao.studies.simulate import run_trim  # noqa: E402

KNOT = 1852.0 / 3600.0  # m/s
GLIDE_SPEED = 25.0  # m/s: the trim of stall.yaml
DAMPING = 0.5  # deg of stabilator per deg/s of pitch rate
PULL_RATE = 1.5  # deg/s below the lowest trimmable speed
STALLS = 3


def trim_schedule(loaded: LoadedSimulation) -> tuple[np.ndarray, np.ndarray]:
    """(speeds, stabilator) of the steady glide trims that exist between 19 and 31 m/s."""
    speeds, deflections = [], []
    for speed in np.arange(19.0, 31.1, 1.0):
        sim = loaded.simulation
        trim = sim.trim.model_copy(update={"speed": float(speed)})
        try:
            result = run_trim(LoadedSimulation(loaded.path, sim.model_copy(update={"trim": trim})))
        except ValueError:  # beyond the trimmed CL_max: no steady glide
            continue
        speeds.append(speed)
        deflections.append(result.controls["stabilator"])
    return np.array(speeds), np.array(deflections)


def fly(folder: Path) -> tuple[dict, list[dict]]:
    loaded = load_simulation(HERE / "stall.yaml")
    speeds, deflections = trim_schedule(loaded)
    session = FlightSession(loaded, folder)
    lever = session.levers["pitch"]
    frame = session.flight.frames[-1]
    theta_trim = frame["pitch"]
    phase, start, stalls, peak, pulling = "settle", 0.0, 0, 0.0, None
    breaks = []
    while True:
        t, v, q = frame["t"], frame["tas"], frame["q"]
        if phase == "settle":
            delta = lever.neutral
            if t >= 3.0:
                phase, start, v0, peak, pulling = "decelerate", t, v, 0.0, None
        elif phase == "decelerate":
            target = v0 - KNOT * (t - start)
            if target > speeds[0]:
                delta = float(np.interp(target, speeds, deflections)) + DAMPING * q
            else:
                pulling = t if pulling is None else pulling
                delta = deflections[0] - PULL_RATE * (t - pulling) + DAMPING * q
                peak = max(peak, frame["g"])
            if pulling is not None and (frame["g"] < peak - 0.1 or frame["alpha"] > 22.0 or delta < lever.lower):
                phase, start, stalls = "recover", t, stalls + 1
                breaks.append(frame)
        elif phase == "recover":
            delta = float(np.interp(GLIDE_SPEED, speeds, deflections)) + 3.0
            if t - start > 1.5:
                phase, start = "return", t
        else:
            delta = float(np.interp(GLIDE_SPEED, speeds, deflections)) + (frame["pitch"] - theta_trim) + DAMPING * q
            if t - start > 15.0 and abs(v - GLIDE_SPEED) < 0.5:
                if stalls >= STALLS:
                    break
                phase, start, v0, peak, pulling = "decelerate", t, v, 0.0, None
        frame = session.fly({"pitch": lever.position(min(max(delta, lever.lower), lever.upper))}, RECORD_STEP)
        if frame.get("ended") or t > 300.0:
            raise RuntimeError(f"the scripted flight did not finish: {frame.get('ended') or 'over 300 s'}")
    return session.save(), breaks


def main():
    with tempfile.TemporaryDirectory() as folder:
        saved, breaks = fly(Path(folder))
        rows = [r.split(",") for r in (Path(saved["folder"]) / "controls.csv").read_text().splitlines()]
    # the columns the pilot moved (the others stay at the file's constant controls)
    moved = [0] + [k for k in range(1, len(rows[0])) if len({r[k] for r in rows[1:]}) > 1]
    lines = ["# P-92J: three consecutive power-off stalls by the stabilator, from the 90 km/h glide trim at 1000 m",
             "# (ISA). Made by configs/p92j/three_stalls_pilot.py (a scripted pilot in the live flight of `mdao fly`:",
             "# the procedure is in its docstring); controls in deg, joined linearly as recorded.",
             *(",".join(r[k] for k in moved) for r in rows)]
    (HERE / "three_stalls.csv").write_text("\n".join(lines) + "\n")
    print(f"wrote {HERE / 'three_stalls.csv'}: {saved['duration']:g} s, stalls at "
          + ", ".join(f"{b['t']:.2f} s ({b['tas']:.2f} m/s, alpha {b['alpha']:.1f} deg, {b['g']:.2f} g)" for b in breaks))


if __name__ == "__main__":
    main()
