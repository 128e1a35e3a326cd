"""Deck and flight speed (issue 18): building the ASW-24's full deck cold (lifting line, alpha x beta and
control grids, rate derivatives) and flying configs/asw24/glide.yaml (60 s) from the cached deck.
Run on demand: .venv/bin/python benchmarks/deck_speed.py
Targets: deck under 30 s cold; the 60 s flight at least 100 times faster than real time.
"""
from __future__ import annotations

import os
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))


def main():
    with tempfile.TemporaryDirectory() as cache:
        os.environ["MDAO_AERO_CACHE"] = cache
        from mdao.config import load_simulation
        from mdao.studies.simulate import aircraft_files, run_simulation

        t = time.perf_counter()
        aircraft_files(ROOT / "configs" / "asw24" / "aircraft.yaml")
        build = time.perf_counter() - t
        loaded = load_simulation(ROOT / "configs" / "asw24" / "glide.yaml")
        best = float("inf")
        for _ in range(3):
            t = time.perf_counter()
            run_simulation(loaded)
            best = min(best, time.perf_counter() - t)
    duration = loaded.simulation.duration
    print(f"{'work':<44}{'time s':>8}{'target':>10}")
    print(f"{'ASW-24 deck, cold':<44}{build:8.2f}{'< 30':>10}")
    print(f"{f'glide.yaml, {duration:g} s flown (trim included)':<44}{best:8.3f}{f'< {duration / 100:g}':>10}")
    print(f"{'faster than real time':<44}{duration / best:8.0f}{'>= 100':>10}")


if __name__ == "__main__":
    main()
