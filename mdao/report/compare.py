"""The comparison report of `mdao compare`: markdown tables (laid out as the seed thesis's), CSV files
and spanwise plots, from a Comparison (mdao.studies.compare)."""
from __future__ import annotations

import csv
import io
from pathlib import Path

from components.stability.derivatives import SUFFIX, UNITS

from ..studies.compare import FUN3D, PUBLISHED_LIFT_SLOPE, TABLE_COEFFICIENTS, Comparison
from ..io.jsonout import write_atomic



def _table(header: list[str], rows: list[list]) -> str:
    def fmt(v):
        return f"{v:.5f}" if isinstance(v, float) else str(v)

    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(fmt(v) for v in row) + " |" for row in rows]
    return "\n".join(lines)


def markdown(cmp: Comparison) -> str:
    names = [ac.name for ac in cmp.configs]
    fid = {ac.name: f"vlm ({ac.config.fidelity.aero.compressibility}, bodies {ac.config.fidelity.aero.bodies})" for ac in cmp.configs}
    out = [f"# Configuration comparison: {', '.join(names)}", "",
           "Fidelity: " + "; ".join(f"{n}: {fid[n]}" for n in names) + ".",
           "Reference areas and points: each configuration's own (`reference:` of its aircraft.yaml).",
           f"Computed in {cmp.seconds:.1f} s.", ""]
    thesis = bool(cmp.thesis)

    def ref(tables: str) -> str:  # the thesis's table numbers, where the thesis has these configurations
        return f" (thesis {tables})" if thesis else ""

    if thesis:
        out += ["The tables below are this project's values with each configuration's lattice options; the section",
                "'Against the thesis' sets them beside the thesis's VSPAERO Tables 4.1-4.8, B.1 and B.2, like for",
                "like (VSPAERO's compressibility rule, thin sections, the thesis's moment reference), and the TBW-I",
                "lift-curve slope beside Table 4.9's CFD.", ""]
    else:
        out += ["The tables below are this project's vortex-lattice values with each configuration's lattice options",
                "(the comparison runs the lattice for every configuration); the seed thesis has none of these",
                "configurations.", ""]
    out.append(f"## Coefficients{ref('Tables 4.1-4.6')}\n")
    for mach in cmp.machs:
        for n in names:
            rows = [[a] + [cmp.coefficients[(n, mach, a)][c] for c in TABLE_COEFFICIENTS]
                    for a in cmp.alphas]
            out += [f"### {n}, Mach {mach:g}", "", _table(["alpha (deg)"] + list(TABLE_COEFFICIENTS), rows), ""]
    any_st = next(iter(cmp.stability.values()))
    alpha_d = any_st.result.condition.alpha
    variables = ["alpha", "beta", "p", "q", "r", "mach", "u"]
    for coefficient, title in (("CL", f"CL derivatives{ref('Table 4.7')}"), ("CD", f"CD derivatives{ref('Table 4.8')}")):
        rows = []
        for n in names:
            for mach in cmp.machs:
                r = cmp.stability[(n, mach)].result
                rows.append([n, mach] + [r.derivatives[(coefficient, v)] for v in variables])
        header = ["config", "Mach"] + [f"{coefficient}{SUFFIX[v]} ({UNITS[v]})" for v in variables]
        out += [f"## {title}, alpha {alpha_d:g} deg", "", _table(header, rows), ""]
    for group, title in ((("CFx", "CFy", "CFz"), f"Force derivatives, body axes{ref('Table B.1')}"),
                         (("CMx", "CMy", "CMz"), f"Moment derivatives, body axes{ref('Table B.2')}")):
        rows = []
        for n in names:
            for mach in cmp.machs:
                r = cmp.stability[(n, mach)].result
                for c in group:
                    rows.append([n, mach, c] + [r.derivatives[(c, v)] for v in variables])
        header = ["config", "Mach", "coef"] + [f"{SUFFIX[v]} ({UNITS[v]})" for v in variables]
        out += [f"## {title}, alpha {alpha_d:g} deg", "", _table(header, rows), ""]
    rows = []
    for n in names:
        for mach in cmp.machs:
            st = cmp.stability[(n, mach)]
            sm = st.result.static_margin
            rows.append([n, mach, st.result.x_np / _length(st.aircraft), "n/a" if sm is None else sm])
    out += ["## Neutral point and static margin", "", _table(["config", "Mach", "x_np (config length unit)", "static margin"], rows), ""]
    if cmp.modes:
        out += modes_section(cmp.modes)
    if cmp.lift_slope:
        out += ["## TBW-I lift-curve slope, alpha 2.5 deg, Mach 0.7 (thesis Table 4.9)", ""]
        aero = _tbw(cmp).config.fidelity.aero
        ours = cmp.lift_slope[f"+ bodies ({aero.compressibility}, {aero.section_lift_slope})"]
        rows = [[label, value, 100 * (ours - value) / value] for label, value in PUBLISHED_LIFT_SLOPE]
        rows.append([f"this project, {fid['tbw']}", ours, 0.0])
        out += [_table(["method", "CL_alpha (1/rad)", "this project vs it (%)"], rows), "",
                "Published values: Ting et al., AIAA 2014-2597, as quoted by the seed thesis. Reference area "
                f"{_tbw(cmp).config.reference.area:g} {_tbw(cmp).config.units.length}^2.", "",
                "Breakdown of this project's value:", "",
                _table(["model", "CL_alpha (1/rad)", "vs FUN3D (%)"],
                       [[k, v, 100 * (v - FUN3D) / FUN3D] for k, v in cmp.lift_slope.items()]), ""]
        out += ["The CFD reference area is not printed in the thesis: the CFD and VORLAX values are quoted from",
                "Ting et al. (AIAA 2014-2597), whose geometry is Boeing's SUGAR TBW; this project's value uses the",
                "thesis's 1588.79 ft^2. Differences from the thesis's OpenVSP value come from the geometry (derived",
                "here from the seed figures and the Georgia Tech layout, not the thesis's own .vsp3) and the body",
                "model (cruciform plates of the estimated fuselage and gear-pod bodies); `vspaero` reproduces",
                "VSPAERO 6's VLM-mode compressibility rule. 'thickness' and 'viscous' apply each section's own lift",
                "slope (the panel code, inviscid or with its boundary layer; components/airfoil/lift_slope.py).", ""]
    if cmp.thesis:
        out += thesis_section(cmp.thesis)
    if cmp.plots:
        out += ["## Spanwise loading and geometry plots", ""] + [f"![{p.stem}]({p.name})" for p in cmp.plots] + [""]
    return "\n".join(out)


def modes_section(modes: dict) -> list[str]:
    """Each configuration's 6-DOF modes (mdao.studies.compare.config_modes)."""
    out = ["## Modes", "",
           "The 6-DOF equations linearised on each configuration's deck (`mdao deck`: its own stages at its own",
           "fidelity, with the drag build-up and the body terms), about a steady glide at its flight speed and",
           "altitude (the configurations carry no propulsion model, so the glide stands in for level flight);",
           "`mdao modes CONFIG` gives the same.", ""]
    trims, rows = [], []
    for name, found in modes.items():
        if "error" in found:
            trims.append([name, "n/a", "n/a", "n/a", found["error"]])
            continue
        t = found["trim"]
        trims.append([name, t["alpha_deg"], t["flight_path_deg"],
                      ", ".join(f"{k} {v:.3f}" for k, v in t["controls"].items()), ""])
        for m in found["modes"]:
            time_s = m.get("time_to_half_s", m.get("time_to_double_s"))
            rows.append([name, m["name"], f"{m['eigenvalue'][0]:.4f} {m['eigenvalue'][1]:+.4f}j", m["frequency_rad_s"],
                         m["damping"], ("half " if "time_to_half_s" in m else "double ") + f"{time_s:.3g}"])
    out += [_table(["config", "alpha (deg)", "glide angle (deg)", "trimmed controls (deg)", "note"], trims), "",
            _table(["config", "mode", "eigenvalue (1/s)", "frequency (rad/s)", "damping", "time to half/double (s)"], rows), ""]
    return out


def modes_csv(modes: dict) -> str:
    lines = ["config,mode,real,imag,frequency_rad_s,damping,time_to_half_s,time_to_double_s"]
    for name, found in modes.items():
        for m in found.get("modes", []):
            lines.append(f"{name},{m['name']},{m['eigenvalue'][0]!r},{m['eigenvalue'][1]!r},{m['frequency_rad_s']!r},"
                         f"{m['damping']!r},{m.get('time_to_half_s', '')},{m.get('time_to_double_s', '')}")
    return "\n".join(lines) + "\n"


def thesis_section(rows: list[dict]) -> list[str]:
    """Markdown lines: every comparable thesis value beside this project's, with the difference."""
    out = ["## Against the thesis (VSPAERO, Tables 4.1-4.8, B.1, B.2)", "",
           "Like for like: this project's vortex lattice with VSPAERO 6's VLM-mode compressibility rule",
           "(`vspaero`), thin sections, and moments about the thesis's reference point (TBW-I X 5.107 ft,",
           "Z -4.284 ft; TBW-II X 5.093, Z -4.270; the SBW's is not printed, so its moments are about its own",
           "reference). The thesis model lifts nothing at zero incidence, so coefficients are compared as",
           "slopes over alpha 2-3 deg. VSPAERO's body axes are OpenVSP's (x aft, z up): its CFx, CFz, CMx, CMz",
           "are set beside minus this project's body-axis values. 'zero by symmetry': a longitudinal",
           "coefficient against a lateral variable or the reverse, which a symmetric aircraft at zero sideslip",
           "does not have; 'not physical': values the reference's own notes call so. Drag derivatives scale",
           "with CL, which differs between the two models at the same alpha (the zero-lift offset), and the",
           "rate derivatives depend on the rotation point (here the thesis's moment reference, near the nose)",
           "and on a normalisation VSPAERO's tables do not print, so their differences are large.", ""]
    table = [[r["config"], r["mach"], r["quantity"], r["thesis"], r["ours"],
              "" if r["difference_percent"] is None else f"{r['difference_percent']:+.1f}", r["note"]] for r in rows]
    out += [_table(["config", "Mach", "quantity", "thesis", "this project", "difference (%)", "note"], table), ""]
    return out


def thesis_csv(rows: list[dict]) -> str:
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=["config", "mach", "quantity", "thesis", "ours", "difference_percent", "note"])
    w.writeheader()
    w.writerows(rows)
    return buf.getvalue()


def _length(ac) -> float:
    from ..config.loader import length_factor

    return length_factor(ac.config)


def _tbw(cmp):
    return next(ac for ac in cmp.configs if ac.name == "tbw")


def coefficients_csv(cmp: Comparison) -> str:
    buf = io.StringIO()
    w = csv.writer(buf)
    w.writerow(["config", "mach", "alpha_deg"] + list(TABLE_COEFFICIENTS) + ["CDi", "CY"])
    for (n, mach, a), c in cmp.coefficients.items():
        w.writerow([n, mach, a] + [f"{c[k]:.8g}" for k in TABLE_COEFFICIENTS] + [f"{c['CDi']:.8g}", f"{c['CY']:.8g}"])
    return buf.getvalue()


def derivatives_csv(cmp: Comparison) -> str:
    buf = io.StringIO()
    w = csv.writer(buf)
    w.writerow(["config", "mach", "alpha_deg", "name", "coefficient", "variable", "units", "value"])
    for (n, mach), st in cmp.stability.items():
        r = st.result
        for (c, v), val in r.derivatives.items():
            unit = "per deg" if v.startswith("d:") else UNITS[v]
            w.writerow([n, mach, r.condition.alpha, r.name(c, v), c, v, unit, f"{val:.10g}"])
    return buf.getvalue()


def lift_slope_csv(cmp: Comparison) -> str:
    buf = io.StringIO()
    w = csv.writer(buf)
    w.writerow(["source", "CL_alpha_per_rad"])
    for label, value in PUBLISHED_LIFT_SLOPE:
        w.writerow([label, value])
    for label, value in cmp.lift_slope.items():
        w.writerow([f"this project: {label}", f"{value:.6f}"])
    return buf.getvalue()


def write_report(cmp: Comparison, folder: Path) -> list[Path]:
    from ..report.plots import geometry_plot, spanwise_plot_cases

    folder.mkdir(parents=True, exist_ok=True)
    cmp.plots.clear()
    for ac in cmp.configs:
        cases = []
        for mach in cmp.machs:
            alpha = cmp.stability[(ac.name, mach)].result.condition.alpha
            entry = cmp.coefficients[(ac.name, mach, alpha)]
            cases.append((entry["strips"], entry["lattice"], f"M {mach:g}"))
        path = folder / f"{ac.name}_a{alpha:g}_spanwise.png"
        spanwise_plot_cases(cases, path, f"{ac.name}: alpha {alpha:g} deg, Mach " + ", ".join(f"{m:g}" for m in cmp.machs),
                            ac.config.units.length, _length(ac), show_cdi=True)
        cmp.plots.append(path)
        cmp.plots.append(geometry_plot(ac, folder / f"{ac.name}_geometry.png", ac.config.units.length, _length(ac)))
    files = {"compare.md": markdown(cmp), "coefficients.csv": coefficients_csv(cmp),
             "derivatives.csv": derivatives_csv(cmp)}
    if cmp.thesis:
        files["thesis_comparison.csv"] = thesis_csv(cmp.thesis)
    if cmp.lift_slope:
        files["lift_slope.csv"] = lift_slope_csv(cmp)
    if cmp.modes:
        files["modes.csv"] = modes_csv(cmp.modes)
    paths = []
    for name, text in files.items():
        write_atomic(folder / name, text)
        paths.append(folder / name)
    return paths + cmp.plots

