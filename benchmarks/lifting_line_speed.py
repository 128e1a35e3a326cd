"""Lifting-line speed (issue 6): one solve with 100 stations, and a 40-point alpha sweep past stall.

Rectangular AR 8 wing on the NACA 4415 table (configs/airfoils/polars, extended past stall), 50
strips per half. Run on demand: .venv/bin/python benchmarks/lifting_line_speed.py
Targets: one alpha <= 3 ms; 40-point sweep <= 0.2 s (MachUpX: 6.5 ms per solve with 96 stations).
"""
from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
from components.geometry.airfoils import read_polar_table  # noqa: E402
from components.geometry.surface import SurfaceGeometry  # noqa: E402
from components.lifting_line import LiftingLine, SectionPolar, build_stations, extended_polar  # noqa: E402
from components.vlm.solver import Reference  # noqa: E402


def main():
    table = read_polar_table(ROOT / "configs" / "airfoils" / "polars" / "naca4415_re3e6.csv")
    polar = SectionPolar([extended_polar(table, 3e6, 8.0)])
    wing = SurfaceGeometry("wing", "wing", True, np.array([[0.0, 0.0, 0.0], [0.0, 4.0, 0.0]]), np.ones(2), np.zeros(2),
                           (), 1, 50, "cosine")
    stations, _ = build_stations({"wing": wing}, polar_override=polar)
    line = LiftingLine(stations, Reference(8.0, 1.0, 8.0, np.zeros(3)), 1.5e-5, 45.0)
    best, iterations = np.inf, 0
    for _ in range(20):
        t = time.perf_counter()
        r = line.solve(5.0)
        best, iterations = min(best, time.perf_counter() - t), r.iterations
    alphas = np.linspace(-10, 30, 40)
    t = time.perf_counter()
    sweep = line.sweep(alphas)
    sweep_time = time.perf_counter() - t
    print(f"{'case':<28}{'time':>12}  notes")
    print(f"{'one alpha, 100 stations':<28}{best * 1e3:>9.2f} ms  {iterations} Newton iterations, CL {r.coefficients['CL']:.4f}")
    print(f"{'40-point sweep -10..30 deg':<28}{sweep_time:>10.3f} s  converged {sum(s.converged for s in sweep)}/40, "
          f"CL_max {max(s.coefficients['CL'] for s in sweep):.4f}")


if __name__ == "__main__":
    main()
