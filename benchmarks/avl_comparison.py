"""The project against AVL 3.40 (OptVL, the `bench` extra) on the same .avl files: CL, Cm, CL_alpha and
Cm_alpha at alpha 2 deg, Mach 0, printed as a table, and the values recorded in
tests/data/avl/optvl_reference.yaml recomputed (the default tests compare against those). Run on demand:

    .venv/bin/pip install -e '.[bench]' && .venv/bin/python benchmarks/avl_comparison.py

Each AVL run is its own process: OptVL loads one AVL library per process.
"""
from __future__ import annotations

import json
import subprocess
import sys
import tempfile
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
from mdao.config import load_aircraft  # noqa: E402
from mdao.io.avl_geometry import avl_to_config, read_avl, write_import  # noqa: E402
from mdao.studies.stability import run_stability  # noqa: E402

SHARED = ROOT.parent / "shared" / "reference"
CASES = {"b737": (SHARED / "avl" / "b737.avl", "ft"),
         "gt_tbw": (SHARED / "aircraft" / "data" / "sarojini2022_gt_asdl" / "TBW" / "AVL" / "Tbw.avl", "in"),
         "plate_and_wing": (ROOT / "tests" / "data" / "avl" / "plate_and_wing.avl", "m")}
AVL_RUN = """
import json, sys
from optvl import OVLSolver
s = OVLSolver(geo_file=sys.argv[1], debug=False)
s.set_variable('alpha', 2.0); s.set_parameter('Mach', 0.0); s.execute_run()
t, d = s.get_total_forces(), s.get_stab_derivs()
print(json.dumps(dict(CL=float(t['CL']), Cm=float(t['Cm']), CLa=float(d['dCL/dalpha']), Cma=float(d['dCm/dalpha']))))
"""


def avl(path: Path) -> dict:
    with tempfile.TemporaryDirectory() as work:  # the script's folder is on sys.path: not /tmp itself
        script = Path(work) / "run_avl.py"
        script.write_text(AVL_RUN)
        out = subprocess.run([sys.executable, str(script), path.name], cwd=path.parent, capture_output=True,
                             text=True, stdin=subprocess.DEVNULL, timeout=300, check=True).stdout
    return json.loads(out.strip().splitlines()[-1])


def ours(path: Path, units: str) -> dict:
    with tempfile.TemporaryDirectory() as work:
        ac = load_aircraft(write_import(avl_to_config(read_avl(path), units), Path(work)))
        st = run_stability(ac, 2.0, 0.0)
    d = st.result.derivatives
    return dict(CL=st.result.base["CL"], Cm=st.result.base["Cm"], CLa=d[("CL", "alpha")], Cma=d[("Cm", "alpha")])


def main() -> None:
    recorded = yaml.safe_load((ROOT / "tests" / "data" / "avl" / "optvl_reference.yaml").read_text())
    print(f"{'case':<16}{'':<4}{'CL':>10}{'Cm':>10}{'CL_a':>10}{'Cm_a':>10}")
    for name, (path, units) in CASES.items():
        a, o = avl(path), ours(path, units)
        for label, values in (("AVL", a), ("here", o)):
            print(f"{name if label == 'AVL' else '':<16}{label:<4}" + "".join(f"{values[k]:10.4f}" for k in ("CL", "Cm", "CLa", "Cma")))
        print(f"{'':<16}{'%':<4}" + "".join(f"{100 * (o[k] / a[k] - 1):10.2f}" for k in ("CL", "Cm", "CLa", "Cma")))
        drift = max(abs(a[k] / recorded[name][k] - 1) for k in a)
        print(f"{'':<16}recorded values reproduced to {drift:.1e}")


if __name__ == "__main__":
    main()
