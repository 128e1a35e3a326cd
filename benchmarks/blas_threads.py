"""BLAS threads (issue 24): an LU factorisation and 20 solves at several sizes with one and two OpenBLAS
threads, quiet and with one other busy process on the machine, and the TBW-I derivative set (1324
panels) as the project runs it (components.blas caps BLAS at one thread below 2000 unknowns) against
two threads. Minimum and maximum of 5 runs, ms. Run on demand: .venv/bin/python benchmarks/blas_threads.py
"""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
from scipy.linalg import lu_factor, lu_solve
from threadpoolctl import ThreadpoolController

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
from timing import run_times  # noqa: E402  (benchmarks/timing.py)


def _times(work, threads, repeats=5):
    with ThreadpoolController().limit(limits=threads, user_api="blas"):
        out = run_times(work, repeats)
    return 1e3 * min(out), 1e3 * max(out)


def main():
    from components import blas
    from components.stability import stability_derivatives
    from components.vlm import Condition
    from mdao.config import load_aircraft
    from mdao.studies.analyze import vlm_system

    rng = np.random.default_rng(0)
    cases = []
    for n in (200, 400, 800, 1600):
        A = rng.standard_normal((n, n)) + n * np.eye(n)
        b = rng.standard_normal((n, 20))
        cases.append((f"LU + 20 solves, n {n}", lambda A=A, b=b: lu_solve(lu_factor(A), b)))
    ac = load_aircraft(ROOT / "configs" / "tbw")
    system = vlm_system(ac, 0.7, "pg")

    def derivatives():
        stability_derivatives(lambda m: system, Condition(alpha=2.5), 0.7)

    print(f"{'work':<28}{'1 thread quiet':>16}{'2 threads quiet':>17}{'1 thread loaded':>17}{'2 threads loaded':>18}")
    busy = None
    rows = {}
    cap = blas.SINGLE_THREAD_BELOW
    for state in ("quiet", "loaded"):
        if state == "loaded":
            busy = subprocess.Popen([sys.executable, "-c", "while True: pass"])
        try:
            for name, work in cases:
                rows.setdefault(name, []).extend([_times(work, 1), _times(work, 2)])
            # the derivative set with the project's own cap, against the same with the cap lifted
            rows.setdefault("TBW-I derivative set", []).append(_times(derivatives, 1, 3))
            blas.SINGLE_THREAD_BELOW = 0
            try:
                rows["TBW-I derivative set"].append(_times(derivatives, 2, 3))
            finally:
                blas.SINGLE_THREAD_BELOW = cap
        finally:
            if busy is not None:
                busy.kill()
    for name, values in rows.items():
        print(f"{name:<28}" + "".join(f"{f'{lo:.1f}-{hi:.1f}':>{w}}" for (lo, hi), w in zip(values, (16, 17, 17, 18))))
    print("(the project's kernels run with one thread below 2000 unknowns: the first and third columns)")


if __name__ == "__main__":
    main()
