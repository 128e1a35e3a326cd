"""The `.stab` stability file (laid out like VSPAERO's), its CSV table and the JSON summary."""
from __future__ import annotations

import csv
import io
import json
from pathlib import Path

from components.stability import COEFFICIENTS
from components.stability.derivatives import UNITS

from ..config.loader import length_factor


def stab_text(st) -> str:
    """A `.stab` file laid out like VSPAERO's: reference and condition block, base and derivative table,
    then the perturbation cases, then neutral point and static margin."""
    ac, r, ref = st.aircraft, st.result, st.result.reference
    L = length_factor(ac.config)
    u = ac.config.units.length
    bar = "*" * 120
    lines = [bar, f"mdao stability: {ac.name} ({ac.path}), fidelity {st.fidelity} ({r.compressibility}), "
                  f"{st.panels} panels", bar, "", "# Name                   Value      Units"]
    rows = [("Sref_", ref.area / L**2, f"{u}^2"), ("Cref_", ref.chord / L, u), ("Bref_", ref.span / L, u),
            ("Xcg_", ref.point[0] / L, u), ("Ycg_", ref.point[1] / L, u), ("Zcg_", ref.point[2] / L, u),
            ("Mach_", r.mach, "no_unit"), ("AoA_", r.condition.alpha, "deg"), ("Beta_", r.condition.beta, "deg"),
            ("Rho_", st.flight.density, "kg/m^3"), ("Vinf_", st.flight.speed, "m/s"),
            ("ReCref_", st.flight.reynolds(ref.chord), "no_unit"),
            ("Roll__Rate", 0.0, "rad/s"), ("Pitch_Rate", 0.0, "rad/s"), ("Yaw___Rate", 0.0, "rad/s")]
    lines += [f"{name:<22}{value:>14.6g}   {unit}" for name, value, unit in rows]
    lines += ["", bar, ""]
    variables = r.variables()
    header = f"{'Coef':<8}{'Total':>13}" + "".join(f"{v.replace('d:', ''):>13}" for v in variables)
    units = f"{'':<8}{'-':>13}" + "".join(f"{_unit(v):>13}" for v in variables)
    lines += [header, units]
    for c in COEFFICIENTS:
        lines.append(f"{c:<8}{r.base[c]:>13.7f}" + "".join(f"{r.derivatives[(c, v)]:>13.7f}" for v in variables))
    lines += ["", bar, "", "Perturbation cases (first-order, from the derivatives above):",
              f"{'Case':<12}{'Delta':>10}  {'Units':<10}" + "".join(f"{c:>12}" for c in COEFFICIENTS)]
    deltas = {"alpha": (1.0, "deg"), "beta": (1.0, "deg"), "p": (0.01, "pb/2V"), "q": (0.01, "qc/2V"),
              "r": (0.01, "rb/2V"), "mach": (0.01, "Mach"), "u": (0.01, "u/V")}
    lines.append(f"{'Base_Aero':<12}{0.0:>10.4f}  {'-':<10}" + "".join(f"{r.base[c]:>12.6f}" for c in COEFFICIENTS))
    for v in variables:
        delta, unit = deltas.get(v, (1.0, "deg"))
        scale = delta * (3.141592653589793 / 180 if v in ("alpha", "beta") else 1.0)
        lines.append(f"{v.replace('d:', ''):<12}{delta:>10.4f}  {unit:<10}"
                     + "".join(f"{r.base[c] + r.derivatives[(c, v)] * scale:>12.6f}" for c in COEFFICIENTS))
    lines += ["", bar, ""]
    margin = "n/a" if r.static_margin is None else f"{r.static_margin:.6f}"
    lines += [f"SM  {margin}", f"X_np {r.x_np / L:.6f} {u}", ""]
    return "\n".join(lines)



def _unit(variable: str) -> str:
    return "per deg" if variable.startswith("d:") else UNITS[variable].replace(" ", "_")


def stab_csv(st) -> str:
    r = st.result
    buf = io.StringIO()
    writer = csv.writer(buf)
    variables = r.variables()
    writer.writerow(["coefficient", "total"] + [v.replace("d:", "d_") for v in variables])
    for c in COEFFICIENTS:
        writer.writerow([c, f"{r.base[c]:.10g}"] + [f"{r.derivatives[(c, v)]:.10g}" for v in variables])
    return buf.getvalue()


def write_stability(st, folder: Path) -> list[Path]:
    from ..studies.stability import summary

    folder.mkdir(parents=True, exist_ok=True)
    r = st.result
    stem = f"{st.aircraft.name}_a{r.condition.alpha:g}_m{r.mach:g}_{st.fidelity}_{r.compressibility}"
    paths = [folder / f"{stem}.stab", folder / f"{stem}.csv", folder / f"{stem}.json"]
    paths[0].write_text(stab_text(st))
    paths[1].write_text(stab_csv(st))
    paths[2].write_text(json.dumps(summary(st), indent=2) + "\n")
    return paths
