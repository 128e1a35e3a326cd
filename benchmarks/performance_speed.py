"""Performance-stage speed (issue 17): a 30-point trimmed polar and a 40-speed glide polar of the ASW-24
(configs/asw24: lifting line, 82 stations, section tables loaded once), minimum of 3 runs.
Run on demand: .venv/bin/python benchmarks/performance_speed.py    Target: both together under 2 s.
"""
from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
from components.performance.trim import speed_polar, trim_at_alpha  # noqa: E402
from mdao.config import load_aircraft  # noqa: E402
from mdao.studies.performance import G0, pitch_control, speed_models  # noqa: E402
from timing import run_times  # noqa: E402  (benchmarks/timing.py)


def main():
    ac = load_aircraft(ROOT / "configs" / "asw24" / "aircraft.yaml")
    control, area = pitch_control(ac), ac.si.reference.area
    _, model_at = speed_models(ac, "lifting_line")

    rows = []
    for name, work in (
        ("trimmed polar, 30 alphas", lambda: [trim_at_alpha(model_at(ac.si.flight.speed), a, control, (-25, 25))
                                              for a in np.linspace(-4, 14, 30)]),
        ("speed polar, 40 speeds", lambda: speed_polar(model_at, np.linspace(75, 200, 40) / 3.6, 350 * G0, 1.225,
                                                        area, control, (-25, 25)))):
        rows.append((name, min(run_times(work, warm_up=False))))
    total = sum(t for _, t in rows)
    print(f"{'work':<28}{'time s':>8}")
    for name, t in rows:
        print(f"{name:<28}{t:8.3f}")
    print(f"{'together (target < 2 s)':<28}{total:8.3f}")


if __name__ == "__main__":
    main()
