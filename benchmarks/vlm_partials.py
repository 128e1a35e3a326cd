"""VLM partials against the solve (issue 19): one solve, and the exact partials of every output with
respect to every mesh node, strip incidence and flight input (adjoint + compiled Biot-Savart
gradients), for 400, 1300 and 1600 panels; then the shipped TBW-I optimisation to convergence.

    .venv/bin/python benchmarks/vlm_partials.py [--no-study]

Targets (issue 19): the partials cost at most 3 solves; configs/tbw/optimize.yaml converges (SLSQP
success) in under 60 s. Minimum of 7 repeats; the first call of each size is a warm-up (compiles).
"""
from __future__ import annotations

import argparse
import json
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
from components.geometry.surface import SurfaceGeometry, surface_mesh  # noqa: E402
from components.vlm import Condition, Reference, VLMSystem, build_lattice  # noqa: E402
from components.vlm.adjoint import chain_to_mesh, condition_sensitivities, geometry_sensitivities  # noqa: E402
from timing import run_times  # noqa: E402  (benchmarks/timing.py)

LAYOUTS = {400: (8, 25), 1300: (13, 50), 1600: (16, 50)}  # chordwise, strips per half (AR 6 wing)


def one_case(panels: int):
    nc, ns = LAYOUTS[panels]
    wing = SurfaceGeometry("wing", "wing", True, np.array([[0.0, 0.0, 0.0], [0.3, 3.0, 0.2]]), np.array([1.2, 0.6]),
                           np.array([2.0, -1.0]), (), nc, ns, "cosine")
    mesh = surface_mesh(wing)
    cond = Condition(alpha=4.0, beta=2.0)
    holder = {}

    def solve():
        holder["system"] = VLMSystem(build_lattice([mesh]), Reference(6.0, 1.0, 6.0, np.zeros(3)), 0.5, "pg")
        holder["y"] = holder["system"].output_vector(cond)

    def partials():
        system = holder["system"]
        chain_to_mesh(system.lattice, geometry_sensitivities(system, cond), mesh.points.reshape(-1, 3), mesh.incidence)
        condition_sensitivities(system, cond)

    t_solve = min(run_times(solve, repeats=7))
    t_partials = min(run_times(partials, repeats=7))
    return holder["system"].lattice.n_panels, t_solve, t_partials


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--no-study", action="store_true", help="skip the TBW optimisation")
    args = parser.parse_args(argv)
    print(f"{'panels':>7} {'solve s':>9} {'partials s':>11} {'ratio':>6}")
    for panels in LAYOUTS:
        n, solve, partials = one_case(panels)
        print(f"{n:>7} {solve:>9.3f} {partials:>11.3f} {partials / solve:>6.2f}")
    if not args.no_study:
        out = Path("/tmp") / "mdao_bench_tbw_optimize"
        start = time.perf_counter()
        run = subprocess.run([sys.executable, "-m", "mdao.cli", "run", str(ROOT / "configs" / "tbw" / "optimize.yaml"),
                              "--out", str(out), "--overwrite"], capture_output=True, text=True, cwd=ROOT)
        wall = time.perf_counter() - start
        summary = json.loads(run.stdout) if run.returncode == 0 else {}
        print(f"\nconfigs/tbw/optimize.yaml: success {summary.get('success')}, {summary.get('cases')} evaluations, "
              f"driver {summary.get('seconds', float('nan')):.1f} s, process {wall:.1f} s, "
              f"CDi {summary.get('best', {}).get('objective', float('nan')):.6f}")
        if run.returncode != 0:
            print(run.stderr[-2000:])


if __name__ == "__main__":
    main()
