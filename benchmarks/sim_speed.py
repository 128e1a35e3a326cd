"""Simulator speed (issue 16): the check cases' F-16, trimmed as in case 11, flown for 60 s of simulated
time with the fixed-step RK4 at 100 Hz, wall time printed (target 0.2 s on the 2-core machine). With
JSBSim installed (PyPI `jsbsim`, the `bench` extra), its c172x flown for 60 s at 120 Hz is timed beside it.

    .venv/bin/pip install -e '.[bench]' && .venv/bin/python benchmarks/sim_speed.py
"""
from __future__ import annotations

import contextlib
import os
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
from components.dynamics.compiled import cache_dir  # noqa: E402
from components.dynamics.simulate import simulate  # noqa: E402
from mdao.config import load_simulation  # noqa: E402
from mdao.studies.simulate import earth_of, run_trim, vehicle_of  # noqa: E402


def ours(compiled: bool = True) -> float:
    loaded = load_simulation(ROOT / "configs" / "sim" / "f16_level.yaml")
    vehicle = vehicle_of(loaded)
    trimmed = run_trim(loaded)
    start = time.perf_counter()
    controls = dict(trimmed.controls)
    simulate(vehicle, earth_of(loaded), trimmed.initial, 60.0, 1.0, method="rk4", step=0.01,
             controls=lambda t: controls, compiled=compiled)
    return time.perf_counter() - start


@contextlib.contextmanager
def _quiet_stdout():
    sys.stdout.flush()
    saved = os.dup(1)
    with open(os.devnull, "w") as null:
        os.dup2(null.fileno(), 1)
        try:
            yield
        finally:
            os.dup2(saved, 1)
            os.close(saved)


def jsbsim_c172() -> float | None:
    try:
        import jsbsim
    except ImportError:
        return None
    # the c172x's own output directive writes JSBout172B.csv into the working folder: a temporary one
    with tempfile.TemporaryDirectory() as folder, contextlib.chdir(folder):
        with _quiet_stdout():  # JSBSim's C++ banner goes to file descriptor 1, past sys.stdout
            fdm = jsbsim.FGFDMExec(None)
            fdm.set_debug_level(0)
            fdm.load_model("c172x")
        fdm.disable_output()
        fdm.set_dt(1.0 / 120.0)
        fdm["ic/h-sl-ft"] = 5000.0
        fdm["ic/vc-kts"] = 100.0
        fdm.run_ic()
        start = time.perf_counter()
        for _ in range(60 * 120):
            fdm.run()
        return time.perf_counter() - start


if __name__ == "__main__":
    rows = [("compiled, first run in this process", ours()), ("compiled, again", ours()),
            ("Python path (compiled=False)", ours(compiled=False))]
    print(f"{'simulator: 60 s of flight':<58}{'wall s':>10}{'us per RHS':>12}")
    for label, wall in rows:
        print(f"{'F-16 RK4 100 Hz, ' + label:<58}{wall:>10.3f}{wall / 24000 * 1e6:>12.1f}")
    print("(target 0.2 s; the first run includes loading, or on a new vehicle compiling, its code: "
          f"cache {cache_dir()})")
    js = jsbsim_c172()
    print(f"{'JSBSim c172x 60 s at 120 Hz':<58}{js:>10.3f}" if js is not None else "JSBSim not installed (pip install jsbsim)")
