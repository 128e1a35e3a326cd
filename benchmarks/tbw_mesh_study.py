"""TBW-I junction mesh study (issue 15): CL_alpha and each surface's share of it, and the spanwise
c cl / c_ref slopes of the wing and the strut near their junction, for the configuration's mesh and
every surface's and plate's panels times 2 (and 3, 4 with --factors). Alpha 2.5 deg, Mach 0.7,
Prandtl-Glauert, thin sections. Run on demand (x4 takes about 3 minutes):

    .venv/bin/python benchmarks/tbw_mesh_study.py [--factors 1 2 3] [--plot results/tbw/mesh_study.png]

The test tests/components/vlm/test_vlm.py::test_tbw_junction_mesh_convergence asserts x1 against x2.
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from components.stability.derivatives import H  # noqa: E402
from components.vlm import Condition  # noqa: E402
from mdao.config import load_aircraft  # noqa: E402
from mdao.config.loader import length_factor  # noqa: E402
from mdao.studies.analyze import vlm_system  # noqa: E402

ALPHA, MACH = 2.5, 0.7


def study(factor: int, ac) -> dict:
    start = time.perf_counter()
    system = vlm_system(ac, MACH, "pg", refinement=factor, section_lift_slope="thin")
    y = system.output_vector(Condition(alpha=ALPHA + 1j * H)).imag / H * 180 / np.pi
    shares = {name[3:]: y[k] for k, name in enumerate(system.output_names) if name.startswith("CL_")}
    lo, hi = (system.solve(Condition(alpha=ALPHA + d)) for d in (-0.5, 0.5))
    strips = {}
    for name in ("wing", "strut"):
        k = system.lattice.surfaces.index(name)
        sel = (lo.strips["surface"] == k) & (lo.strips["y"] > 0)
        slope = (hi.strips["ccl_cref"][sel] - lo.strips["ccl_cref"][sel]) / np.radians(1.0)
        order = np.argsort(lo.strips["y"][sel])
        strips[name] = (lo.strips["y"][sel][order] / length_factor(ac.config), slope[order])
    return {"factor": factor, "panels": system.lattice.n_panels, "CLa": y[0], "shares": shares, "strips": strips,
            "seconds": time.perf_counter() - start}


def plot(results: list[dict], path: Path, junction_y: float):
    from matplotlib.figure import Figure

    fig = Figure(figsize=(10, 4.2))
    ax = fig.subplots(1, 2)
    for r in results:
        for i, name in enumerate(("wing", "strut")):
            y, slope = r["strips"][name]
            ax[i].plot(y, slope, "o-", ms=2.5, lw=1, label=f"x{r['factor']} ({r['panels']} panels)")
    for i, name in enumerate(("wing", "strut")):
        ax[i].axvline(junction_y, color="0.6", ls="--", lw=0.8)
        ax[i].set_xlabel("y (ft)")
        ax[i].set_ylabel("d(c cl / c_ref) / d alpha (1/rad)")
        ax[i].set_title(f"{name}, strut junction dashed")
        ax[i].grid(alpha=0.3)
        ax[i].legend(fontsize=8)
    fig.suptitle(f"TBW-I mesh study: alpha {ALPHA} deg, Mach {MACH}, Prandtl-Glauert")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=120)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--factors", type=int, nargs="+", default=[1, 2])
    parser.add_argument("--plot", type=Path, default=Path("results/tbw/mesh_study.png"))
    args = parser.parse_args(argv)
    ac = load_aircraft(Path(__file__).resolve().parents[1] / "configs" / "tbw")
    results = [study(f, ac) for f in args.factors]
    names = list(results[0]["shares"])
    print(f"{'mesh':<6}{'panels':>8}{'CL_alpha':>10}" + "".join(f"{n:>12}" for n in names) + f"{'time':>8}")
    for r in results:
        print(f"x{r['factor']:<5}{r['panels']:>8}{r['CLa']:>10.4f}" + "".join(f"{r['shares'][n]:>12.4f}" for n in names)
              + f"{r['seconds']:>7.1f}s")
    base = results[0]
    for r in results[1:]:
        worst = max(abs(r["shares"][n] - base["shares"][n]) for n in names) / base["CLa"]
        print(f"x{r['factor']} vs x1: CL_alpha {100 * (r['CLa'] / base['CLa'] - 1):+.2f} %, largest share change "
              f"{100 * worst:.2f} % of the total (targets 0.5 % and 2 %)")
    junction_y = float(ac.config.surfaces[1].sections[-1].le[1])
    plot(results, args.plot, junction_y)
    print(f"plot: {args.plot}")


if __name__ == "__main__":
    main()
