"""The `mdao` command.

Verbs: check, schema, dsm, run, results, report, analyze, sweep, performance, deck, export, stability, compare,
polar, trim, simulate, modes, replay. Every error prints one line on
stderr (a configuration file prints one line per problem found) and exits with status 2.
"""
from __future__ import annotations

import argparse
import contextlib
import json
import math
import os
import re
import sys
from pathlib import Path

from .config import ConfigError, load_aircraft
from .io.jsonout import dumps, write_atomic

EXIT_ERROR = 2


class CliError(Exception):
    """A user-facing error: printed as one line, exit status 2."""


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, status 2 (argparse would print the usage block first)
        raise CliError(f"{self.prog}: {message}")


def _number(low: float, high: float, kind=float, what: str = ""):
    """An argparse type: a finite number in [low, high], else a one-line error naming the argument
    (argparse adds its name) and the range."""
    def parse(text: str):
        try:
            value = kind(text)
        except (ValueError, OverflowError):
            raise argparse.ArgumentTypeError(f"'{text}' is not a{'n integer' if kind is int else ' number'}") from None
        if kind is float and not math.isfinite(value):
            raise argparse.ArgumentTypeError(f"'{text}' is not a finite number")
        if not low <= value <= high:
            raise argparse.ArgumentTypeError(f"{value:g} is outside [{low:g}, {high:g}]{' ' + what if what else ''}")
        return value
    return parse


ALPHA = _number(-180.0, 180.0, what="deg")
BETA = _number(-90.0, 90.0, what="deg")
MACH = _number(0.0, 0.95, what="(the lattice's Prandtl-Glauert and the lifting line's polars are subsonic)")
SECTION_MACH = _number(0.0, 0.85, what="(Karman-Tsien on a section: past 0.85 the flow is transonic)")
REYNOLDS = _number(1e4, 1e9, what="(the boundary-layer closures' range)")
ALTITUDE = _number(-1e6, 1e6)  # in the file's length unit: the ISA range is checked once the unit is known


def altitude_m(ac, altitude, verb: str) -> float | None:
    """--altitude in metres, within the ISA model's range, else a one-line error naming the argument."""
    from components.atmosphere.isa import H_MAX, H_MIN

    if altitude is None:
        return None
    metres = altitude * length_factor_of(ac)
    if not H_MIN <= metres <= H_MAX:
        unit = ac.config.units.length
        raise CliError(f"mdao {verb}: --altitude {altitude:g} {unit} is outside the ISA model's range "
                       f"{H_MIN / length_factor_of(ac):g} .. {H_MAX / length_factor_of(ac):g} {unit}")
    return metres


MAX_SWEEP_POINTS = 2000


def _load(config: str):
    return load_aircraft(config)


# ----------------------------------------------------------------------------- check


def cmd_check(args) -> int:
    from components.geometry.surface import planform_properties

    failed = False
    for config in args.configs:
        try:
            ac = _load(config)
        except ConfigError as exc:
            failed = True
            for problem in exc.problems:
                print(problem, file=sys.stderr)
            continue
        print(check_report(ac, planform_properties))
        if args.plot:
            from .config.loader import length_factor
            from .report.plots import geometry_plot

            folder = Path(args.plot)
            folder.mkdir(parents=True, exist_ok=True)
            path = geometry_plot(ac, folder / f"{ac.name}_geometry.png", ac.config.units.length, length_factor(ac.config),
                                 panels=args.panels)
            print(f"  plot: {path}")
    return EXIT_ERROR if failed else 0


def check_report(ac, planform_properties) -> str:
    """Derived planform quantities of every surface, in the file's own units."""
    from .config.loader import length_factor

    L = length_factor(ac.config)
    u = ac.config.units.length
    lines = [f"{ac.path}: {ac.name}: OK (lengths in {u}, masses in {ac.config.units.mass}, angles in deg)"]
    head = (f"  {'surface':<11}{'role':<7}{'span':>9}{'proj.span':>10}{'area':>10}{'AR':>7}{'MAC':>8}{'taper':>7}"
            f"{'sweep c/4':>10}{'dihedral':>9}")
    lines.append(head)
    for name, s in ac.surfaces.items():
        p = planform_properties(s.le, s.chord, s.symmetric)
        lines.append(
            f"  {name:<11}{s.role:<7}{p.span / L:9.3f}{p.projected_span / L:10.3f}{p.area / L**2:10.3f}"
            f"{p.aspect_ratio:7.2f}{p.mac / L:8.4f}{p.taper:7.3f}{p.sweep_c4[0]:10.2f}{p.dihedral[0]:9.2f}"
        )
    for b in ac.config.bodies:
        twin = " (pair)" if b.symmetric else ""
        lines.append(f"  body {b.name:<10}{b.role:<9} length {b.length:g}, max diameter {b.max_diameter:g}{twin}")
    r = ac.config.reference
    lines.append(f"  reference: area {r.area:g}, chord {r.chord:g}, span {r.span:g}, point {r.cg}")
    return "\n".join(lines)


# ----------------------------------------------------------------------------- schema


def cmd_compile(args) -> int:
    from components.kernels import FAMILIES, compile_all

    unknown = sorted(set(args.families) - set(FAMILIES))
    if unknown:
        raise CliError(f"mdao compile: unknown kernel family {', '.join(unknown)} (known: {', '.join(FAMILIES)})")
    compile_all(args.families or tuple(FAMILIES))
    return 0


def cmd_schema(args) -> int:
    from .config.schema import Aircraft, Simulation, Study

    model = Study if args.study else Simulation if args.simulation else Aircraft
    schema = model.model_json_schema()
    schema["$schema"] = "https://json-schema.org/draft/2020-12/schema"
    text = json.dumps(schema, indent=2)
    if args.out:
        write_atomic(args.out, text + "\n")
    else:
        print(text)
    return 0


# ----------------------------------------------------------------------------- dsm


def cmd_dsm(args) -> int:
    import openmdao.api as om

    from .dsm import matrix_of, matrix_text

    ac = _load(args.config)
    override = {"aero": args.fidelity} if args.fidelity else None
    try:
        matrix, prob = matrix_of(ac, override)
    except ValueError as exc:
        raise CliError(f"mdao dsm: {ac.path}: {exc}") from None
    print(matrix_text(matrix))
    out = Path(args.out) if args.out else Path("results") / ac.name / "n2.html"
    out.parent.mkdir(parents=True, exist_ok=True)
    prob.final_setup()
    om.n2(prob, outfile=str(out), show_browser=False, title=f"{ac.name}: design structure matrix")
    print(f"\nN2 page written to {out} (the same model)")
    return 0


# ----------------------------------------------------------------------------- analyses


def cmd_analyze(args) -> int:
    from .config.loader import length_factor
    from .studies.analyze import analyze, summary

    ac = _load(args.config)
    an = analyze(ac, alpha=args.alpha, beta=args.beta, mach=args.mach, fidelity=args.fidelity,
                 compressibility=args.compressibility)
    out = summary(an)
    if args.plot:
        import numpy as np

        from .report.plots import (
            delta_cp_plot,
            geometry_plot,
            lifting_line_spanwise_plot,
            lifting_line_stall_plot,
            spanwise_plot,
            trefftz_plot,
        )

        folder = Path(args.plot)
        folder.mkdir(parents=True, exist_ok=True)
        L, unit = length_factor(ac.config), ac.config.units.length
        ref = ac.si.reference
        e = out["CL"] ** 2 / (np.pi * ref.span**2 / ref.area * out["CDi"]) if out["CDi"] > 0 else float("nan")
        title = (f"{ac.name}: alpha {out['alpha']:g} deg, Mach {out['mach']:g}, {out['fidelity']} ({out['compressibility']})"
                 f"\nCL {out['CL']:.4f}   CDi {out['CDi']:.5f} ({'Trefftz plane' if an.fidelity == 'vlm' else 'vortex force'})   e {e:.3f}")
        tag = f"{ac.name}_a{out['alpha']:g}_m{out['mach']:g}"
        if an.fidelity == "lifting_line":  # stations: no chordwise loading to draw
            plots = [lifting_line_spanwise_plot(an.result, an.system, folder / f"{tag}_spanwise.png", title, unit, L),
                     lifting_line_stall_plot(an.result, an.system, folder / f"{tag}_stall.png", title, unit, L)]
        else:
            lattice = an.system.lattice
            plots = [spanwise_plot(an.result, lattice, folder / f"{tag}_spanwise.png", title, unit, L),
                     trefftz_plot(an.result, an.system, folder / f"{tag}_trefftz.png", title, unit, L),
                     delta_cp_plot(an.result, lattice, folder / f"{tag}_dcp.png", title, unit, L)]
            from .io.vspaero import write_vspaero

            out["vspaero_files"] = [str(p) for p in write_vspaero(an, folder, tag)]
        plots.append(geometry_plot(ac, folder / f"{ac.name}_geometry.png", unit, L))
        out["plots"] = [str(p) for p in plots]
        write_atomic(folder / f"{tag}.json", dumps(out, "analysis", indent=2) + "\n")
    text = dumps(out, "analysis")  # refuses a non-finite result before anything is printed
    print(text if args.json else analysis_text(out))
    return 0


def analysis_text(out: dict) -> str:
    size = f"{out['panels']} panels" if "panels" in out else f"{out['stations']} stations"
    lines = [(f"{out['aircraft']}: {out['fidelity']} ({out['compressibility']}), alpha {out['alpha']:g} deg, "
             f"beta {out['beta']:g} deg, Mach {out['mach']:g}, {size}")]
    lines.append("  " + "  ".join(f"{k} {out[k]: .5f}" for k in ("CL", "CD", "CDi", "CY", "Cl", "Cm", "Cn")))
    parts = [k for k in ("CDp", "CD_friction", "CD_form", "CD_interference", "CD_wave") if k in out]
    if parts:
        lines.append("  drag parts: " + ", ".join(f"{k} {out[k]:.5f}" for k in ["CDi", *parts]))
    lines.append("  share of CL: " + ", ".join(f"{k} {v:.4f}" for k, v in out["surface_CL"].items()))
    if out["fidelity"] == "lifting_line":
        lines.append(f"  {out['stations']} stations, {out['method']}, converged {out['converged']} in "
                     f"{out['iterations']} iterations; {out['stations_past_clmax']} stations past cl_max")
        if out["not_modelled"]:
            lines.append(f"  not modelled by the lifting line: {', '.join(out['not_modelled'])}")
    if "warning" in out:
        lines.append(f"  warning: {out['warning']}")
    for p in out.get("plots", []):
        lines.append(f"  plot: {p}")
    return "\n".join(lines)


def cmd_stability(args) -> int:
    from .io.stab import stab_text, write_stability
    from .report.plots import geometry_plot
    from .studies.stability import run_stability, summary

    ac = _load(args.config)
    altitude = altitude_m(ac, args.altitude, "stability")
    systems = {}  # the study's factorised lattices: the base case's VSPAERO files reuse its own
    st = run_stability(ac, args.alpha, args.mach, beta=args.beta, compressibility=args.compressibility,
                       altitude=altitude, fidelity=args.fidelity, systems=systems)
    out = Path(args.out) if args.out else Path("results") / ac.name
    paths = write_stability(st, out)
    if st.fidelity == "vlm":
        from components.vlm import Condition

        from .io.vspaero import write_vspaero
        from .studies.analyze import lattice_analysis

        system = systems[(st.result.compressibility, round(st.result.mach, 12))]
        base = lattice_analysis(ac, system, Condition(alpha=args.alpha, beta=args.beta), st.flight)
        paths += write_vspaero(base, out, paths[0].stem)
    paths.append(geometry_plot(ac, out / f"{ac.name}_geometry.png", ac.config.units.length, length_factor_of(ac)))
    if args.json:
        print(dumps(summary(st), "stability derivatives"))
    else:
        print(stab_text(st))
        print("written: " + ", ".join(str(p) for p in paths))
    return 0


def length_factor_of(ac) -> float:
    from .config.loader import length_factor

    return length_factor(ac.config)


def cmd_compare(args) -> int:
    from .report.compare import markdown, write_report
    from .studies.compare import run_compare

    configs = [_load(c) for c in args.configs]
    names = [ac.name for ac in configs]
    if len(set(names)) != len(names):
        raise CliError(f"mdao compare: configuration names must differ (got {', '.join(names)})")
    machs = args.mach
    if machs is None:
        from .io.thesis import thesis_values

        with_thesis = {v.config for v in thesis_values()}
        # the thesis's two Mach numbers for its transports; each configuration's own otherwise
        machs = [0.7, 0.8] if all(ac.name in with_thesis for ac in configs) else sorted(
            {float(ac.si.flight.mach) for ac in configs})
    cmp = run_compare(configs, args.alpha, machs, modes=args.modes)
    folder = Path(args.out)
    paths = write_report(cmp, folder)
    paths += write_compare_page(configs, folder, args)
    print(markdown(cmp))
    print(f"written: {', '.join(str(p) for p in paths)}")
    return 0


def write_compare_page(configs, folder: Path, args) -> list[Path]:
    """Each configuration's design structure matrix and N2 page beside the comparison, then the
    folder's report page."""
    import openmdao.api as om

    from .dsm import matrix_of, matrix_text
    from .report.page import write_manifest, write_page

    written = []
    for ac in configs:
        matrix, prob = matrix_of(ac)
        written.append(folder / f"dsm_{ac.name}.txt")
        write_atomic(written[-1], matrix_text(matrix) + "\n")
        prob.final_setup()
        written.append(folder / f"n2_{ac.name}.html")
        om.n2(prob, outfile=str(written[-1]), show_browser=False, title=f"{ac.name}: design structure matrix")
    names = ", ".join(ac.name for ac in configs)
    command = (f"mdao compare {' '.join(str(ac.path.parent) for ac in configs)} --alpha {' '.join(f'{a:g}' for a in args.alpha)}"
               + (f" --mach {' '.join(f'{m:g}' for m in args.mach)}" if args.mach else "") + f" --out {folder}")
    write_manifest(folder, f"Comparison: {names}", "Coefficients, stability derivatives and lift slopes of each "
                   "configuration, set beside the seed thesis's tables where it has values.", command)
    return written + [write_page(folder)]


def cmd_report(args) -> int:
    from .report.page import write_page

    folder = Path(args.folder)
    if not folder.is_dir():
        raise CliError(f"mdao report: {folder}: no such folder")
    print(f"written: {write_page(folder, args.title)}")
    return 0


def cmd_polar(args) -> int:
    from components.airfoil.polar import (
        alpha_range,
        inviscid_polar,
        panel_airfoil,
        section,
    )

    if not args.inviscid and args.re is None:
        raise CliError("mdao polar: give --re R for a viscous polar, or --inviscid for the panel solution")
    if args.inviscid and args.surface:
        raise CliError("mdao polar: --surface draws the boundary layer of a viscous polar: give --re R, not --inviscid")
    try:
        alphas = alpha_range(*args.alpha)
        shape = section(args.airfoil, Path.cwd())
        panel = panel_airfoil(shape, args.panels)
    except ValueError as exc:
        raise CliError(f"mdao polar: {args.airfoil}: {exc}") from None
    if args.inviscid:
        try:
            rows = inviscid_polar(panel, alphas, args.mach)
        except ValueError as exc:
            raise CliError(f"mdao polar: {args.airfoil}: {exc}") from None
        return _print_inviscid_polar(args, shape, panel, rows)
    return _viscous_polar(args, shape, panel, alphas)


def _polar_to_file_formats(args, meta, rows, title, csv_comment=None) -> bool:
    """--plot, --json or --csv of a polar's rows (one dict per angle); False when none was asked."""
    import csv
    import io

    from .report.plots import polar_plot

    if args.plot:
        polar_plot(rows, args.plot, title)
        print(f"written: {args.plot}")
    elif args.json:
        print(json.dumps({**meta, "points": rows}, indent=2))
    elif args.csv:
        buf = io.StringIO()
        if csv_comment:
            buf.write(f"# {csv_comment}\n")
        writer = csv.DictWriter(buf, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
        print(buf.getvalue(), end="")
    else:
        return False
    return True


def _print_inviscid_polar(args, shape, panel, rows) -> int:
    meta = {"airfoil": shape.name, "model": "inviscid linear-vorticity panel method",
            "mach": args.mach, "compressibility": "karman-tsien" if args.mach else "none",
            "panels": panel.n - 1, "trailing_edge_gap": panel.te_gap}
    if not _polar_to_file_formats(args, meta, rows, f"{shape.name} inviscid, M {args.mach}"):
        print(f"{shape.name}: {meta['model']}, {meta['panels']} panels, M {args.mach}")
        print(f"{'alpha':>7} {'cl':>8} {'cm':>8} {'cp_min':>8}")
        for r in rows:
            print(f"{r['alpha_deg']:7.2f} {r['cl']:8.4f} {r['cm']:8.4f} {r['cp_min']:8.3f}")
    return 0


def _viscous_polar(args, shape, panel, alphas) -> int:
    import io
    import math

    from .report.plots import polar_plot
    from components.airfoil.polar import viscous_polar, viscous_rows
    from components.airfoil.tables import cached_polar

    from .io.polar_csv import write_table_csv
    from .report.progress import polar_progress

    xtr = tuple(args.xtr) if args.xtr else (1.0, 1.0)
    requested = alphas
    if args.deep_stall:
        from components.airfoil.deep_stall import SOLVE_RANGE

        if args.surface:
            raise CliError("mdao polar: --surface draws the boundary layer, which deep stall has not: leave out one")
        # the coupled solution on every degree of its range (and at the angles asked within it), the
        # separated models from its ends: the stall is found whatever step was asked
        inside = [float(a) for a in alphas if SOLVE_RANGE[0] <= a <= SOLVE_RANGE[1]]
        whole_degrees = range(int(SOLVE_RANGE[0]), int(SOLVE_RANGE[1]) + 1)
        alphas = sorted({float(a) for a in whole_degrees} | set(inside))
    try:
        if args.surface:  # the distributions are not cached: solve, then draw each converged point
            points = viscous_polar(panel, args.re, alphas, args.ncrit, xtr, args.mach, polar_progress(), args.post_stall)
            rows, from_cache = [{**r, "re": float(args.re), "mach": float(args.mach)} for r in viscous_rows(points)], False
        else:
            rows, from_cache = cached_polar(panel, args.re, alphas, args.ncrit, xtr, args.mach,
                                            cache_dir=False if args.no_cache else None,
                                            progress=polar_progress(), post_stall=args.post_stall,
                                            warn=lambda message: print(f"mdao polar: {message}", file=sys.stderr))
    except ValueError as exc:
        raise CliError(f"mdao polar: {args.airfoil}: {exc}") from None
    if args.surface:
        from .report.plots import airfoil_surface_plot

        folder = Path(args.surface)
        folder.mkdir(parents=True, exist_ok=True)
        for point in points:
            if point.surface is not None:
                stem = re.sub(r"[^\w.+-]+", "", shape.name.lower())
                path = airfoil_surface_plot(point, folder / f"{stem}_re{args.re:g}_a{point.alpha_deg:g}_surface.png",
                                            f"{shape.name} Re {args.re:.3g} M {args.mach} n_crit {args.ncrit}")
                print(f"written: {path}", file=sys.stderr)
    meta = {"airfoil": shape.name,
            "model": "linear-vorticity panel method coupled with an integral boundary layer (Newton)",
            "re": args.re, "mach": args.mach, "ncrit": args.ncrit, "xtr": list(xtr),
            "panels": panel.n - 1, "trailing_edge_gap": panel.te_gap, "post_stall": args.post_stall,
            "from_cache": from_cache}
    if args.deep_stall:
        return _deep_stall_polar(args, shape, meta, rows, requested)
    failed = [r for r in rows if not r["converged"]]
    if args.plot:
        polar_plot([r for r in rows if r["converged"]], args.plot,
                   f"{shape.name} Re {args.re:.3g} M {args.mach} n_crit {args.ncrit}")
        print(f"written: {args.plot}")
    elif args.json:
        clean = [{k: (None if isinstance(v, float) and not math.isfinite(v) else v) for k, v in r.items()}
                 for r in rows]
        print(json.dumps({**meta, "points": clean}, indent=2))
    elif args.csv:
        buf = io.StringIO()
        write_table_csv(rows, buf, {k: meta[k] for k in ("airfoil", "re", "mach", "ncrit", "xtr")})
        print(buf.getvalue(), end="")
    else:
        print(f"{shape.name}: Re {args.re:.4g}, M {args.mach}, n_crit {args.ncrit}, xtr {xtr[0]:g}/{xtr[1]:g}, "
              f"{meta['panels']} panels{' (cached)' if from_cache else ''}")
        print(f"{'alpha':>7} {'cl':>8} {'cd':>9} {'cdp':>9} {'cm':>8} {'xtr_up':>7} {'xtr_lo':>7}  converged")
        for r in rows:
            print(f"{r['alpha_deg']:7.2f} {r['cl']:8.4f} {r['cd']:9.5f} {r['cdp']:9.5f} {r['cm']:8.4f} "
                  f"{r['xtr_upper']:7.3f} {r['xtr_lower']:7.3f}  {'yes' if r['converged'] else 'NO'}")
    for r in failed:
        print(f"mdao polar: alpha {r['alpha_deg']:g}: {r['message']}", file=sys.stderr)
    return 0


def _deep_stall_polar(args, shape, meta, rows, requested) -> int:
    """The computed points continued to -180..180 deg by the separated-flow models, each point labelled."""
    from components.airfoil.deep_stall import full_polar

    try:
        polar = full_polar([r["alpha_deg"] for r in rows], [r["cl"] for r in rows], [r["cd"] for r in rows],
                           [r["cm"] for r in rows], [r["converged"] for r in rows], requested)
    except ValueError as exc:
        raise CliError(f"mdao polar: {args.airfoil}: {exc}") from None
    out = [{"alpha_deg": float(a), "cl": float(cl), "cd": float(cd), "cm": float(cm), "model": str(model)}
           for a, cl, cd, cm, model in zip(polar["alpha"], polar["cl"], polar["cd"], polar["cm"], polar["model"])]
    meta = {**meta, "deep_stall": "components.airfoil.deep_stall: Viterna-Corrigan to 90 deg, the flat plate beyond, "
            "CD_max 2.0", "computed": len(rows), "not_converged": [r["alpha_deg"] for r in rows if not r["converged"]]}
    title = f"{shape.name} Re {args.re:.3g} M {args.mach} n_crit {args.ncrit}, deep stall"
    comment = f"{shape.name}, Re {args.re:g}, M {args.mach:g}, n_crit {args.ncrit:g}; {meta['deep_stall']}"
    if not _polar_to_file_formats(args, meta, out, title, comment):
        print(f"{shape.name}: Re {args.re:.4g}, M {args.mach}, n_crit {args.ncrit}, {meta['panels']} panels; "
              f"past the converged angles: {meta['deep_stall']}")
        print(f"{'alpha':>7} {'cl':>8} {'cd':>9} {'cm':>8}  model")
        for r in out:
            print(f"{r['alpha_deg']:7.2f} {r['cl']:8.4f} {r['cd']:9.5f} {r['cm']:8.4f}  {r['model']}")
    return 0


def cmd_sweep(args) -> int:
    from .report.plots import sweep_plot
    from .studies.sweep import run_sweep, sweep_text

    start, stop, step = args.alpha
    if not (start <= stop and step > 0):
        raise CliError(f"mdao sweep: --alpha {start:g} {stop:g} {step:g}: needs START <= STOP and STEP > 0")
    if (stop - start) / step > MAX_SWEEP_POINTS:
        raise CliError(f"mdao sweep: --alpha {start:g} {stop:g} {step:g}: {int((stop - start) / step) + 1} angles, "
                       f"over the {MAX_SWEEP_POINTS} a sweep may have (a larger STEP)")
    ac = _load(args.config)
    analyses = [] if args.polar else None
    out = run_sweep(ac, *args.alpha, fidelity=args.fidelity, mach=args.mach, compressibility=args.compressibility,
                    analyses=analyses)
    if args.polar:
        from .io.vspaero import polar_row, polar_text, reference_reynolds

        if out["fidelity"] != "vlm":
            raise CliError(f"mdao sweep: {args.config}: --polar writes VSPAERO's polar of the lattice; this sweep is "
                           f"{out['fidelity']} (--fidelity vlm)")
        reynolds = reference_reynolds(analyses[0].flight, analyses[0].system.reference)
        target = Path(args.polar)
        target.parent.mkdir(parents=True, exist_ok=True)
        write_atomic(target, polar_text(ac, [polar_row(a, reynolds) for a in analyses]))
    if args.plot:
        Path(args.plot).parent.mkdir(parents=True, exist_ok=True)
        sweep_plot(out, args.plot)
    text = dumps(out, "sweep")
    print(text if args.json else sweep_text(out))
    return 0


def cmd_performance(args) -> int:
    from .studies.performance import PerformanceError, performance_text, run_performance, summary

    import numpy as np

    ac = _load(args.config)
    if args.mass is not None and not (np.isfinite(args.mass) and args.mass > 0):
        raise CliError(f"mdao performance: --mass {args.mass:g}: a mass must be a positive number of kg")
    speeds = None
    if args.speeds:
        start, stop, n = args.speeds
        if not (np.isfinite(stop) and 0 < start < stop) or not n == int(n) or n < 3 or n > 400:
            raise CliError("mdao performance: --speeds START STOP N needs 0 < START < STOP (km/h) and 3 <= N <= 400")
        speeds = np.linspace(start, stop, int(n)) / 3.6
    try:
        study = run_performance(ac, mass=args.mass, altitude=altitude_m(ac, args.altitude, "performance"),
                                speeds=speeds, method=args.fidelity)
    except PerformanceError as err:
        raise CliError(f"mdao performance: {err}") from err
    out = summary(study)
    if args.csv:
        from .io.performance_csv import write_performance_csv

        for path in write_performance_csv(out, Path(args.csv)):
            print(f"wrote {path}", file=sys.stderr)
    if args.plot:
        from .report.plots import performance_plot

        Path(args.plot).parent.mkdir(parents=True, exist_ok=True)
        performance_plot(out, args.plot)
        print(f"wrote {args.plot}", file=sys.stderr)
    text = dumps(out, "performance")
    print(text if args.json else performance_text(out))
    return 0


def cmd_deck(args) -> int:
    import shutil

    from .studies.simulate import aircraft_files

    ac = _load(args.config)
    aero, inertia = aircraft_files(ac.path)
    out = Path(args.out or Path("results") / ac.name)
    out.mkdir(parents=True, exist_ok=True)
    written = []
    for source, name in ((aero, f"{ac.name}_aero.dml"), (inertia, f"{ac.name}_inertia.dml")):
        target = out / name
        if target.exists() and not args.overwrite:
            raise CliError(f"mdao deck: {target} exists; pass --overwrite to replace it")
        shutil.copyfile(source, target)
        written.append(str(target))
    print(json.dumps({"aircraft": ac.name, "written": written, "cached": str(aero)}) if args.json
          else "\n".join(f"wrote {w}" for w in written))
    return 0


def cmd_export(args) -> int:
    ac = _load(args.config)
    if args.avl:
        from .io.avl_geometry import write_avl

        out = Path(args.out or Path("results") / ac.name / "avl")
        try:
            path, notes = write_avl(ac, out, overwrite=args.overwrite)
        except FileExistsError as exc:
            raise CliError(f"mdao export: {exc}") from None
        for line in notes:
            print(f"note: {line}", file=sys.stderr)
        print(f"wrote {path}")
        return 0
    from .io.jsbsim import write_jsbsim
    from .studies.deck import build_deck

    if ac.si.mass is None:
        raise CliError(f"mdao export: {ac.path}: mass: the configuration has no mass block to export")
    out = Path(args.out or Path("results") / ac.name / "jsbsim")
    target = out / ac.name / f"{ac.name}.xml"
    if target.exists() and not args.overwrite:
        raise CliError(f"mdao export: {target} exists; pass --overwrite to replace it")
    path = write_jsbsim(build_deck(ac), ac, out)
    print(f"wrote {path} (JSBSim: set the aircraft path to {out} and load '{ac.name}')")
    return 0


def _safe_name_arg(text: str) -> str:
    from .config.schema import _safe_name

    try:
        return _safe_name(text)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def cmd_import(args) -> int:
    from .io.avl_geometry import AvlFormatError, avl_to_config, read_avl, write_import
    from .io.vsp3 import Vsp3FormatError

    source = Path(args.file)
    kind = source.suffix.lower()
    if kind not in (".avl", ".vsp3"):
        raise CliError(f"mdao import: {source}: not an .avl or .vsp3 file (the two formats read)")
    try:
        if kind == ".avl":
            converted = avl_to_config(read_avl(source), args.units, name=args.name)
        else:
            from .io.vsp3 import read_vsp3, vsp3_to_config

            converted = vsp3_to_config(read_vsp3(source), args.units or "ft", name=args.name)
    except (AvlFormatError, Vsp3FormatError) as exc:
        raise CliError(f"mdao import: {exc}") from None
    folder = Path(args.out or source.stem)
    try:
        target = write_import(converted, folder, overwrite=args.overwrite)
    except FileExistsError as exc:
        raise CliError(f"mdao import: {exc}") from None
    for line in converted.notes:
        print(f"note: {line}", file=sys.stderr)
    load_aircraft(target)  # the written file must be one this project reads: a ConfigError names what is not
    print(f"wrote {target} ({len(converted.files)} airfoil files; {len(converted.notes)} notes above, on stderr)")
    return 0


def cmd_trim(args) -> int:
    from .config import load_simulation
    from .studies.simulate import run_trim, trim_summary

    loaded = load_simulation(args.simulation)
    if loaded.simulation.trim is None:
        raise CliError(f"mdao trim: {loaded.path}: the file has no trim block")
    out = {"simulation": loaded.simulation.name, **trim_summary(run_trim(loaded))}
    if args.json:
        print(json.dumps(out))
    elif args.csv:
        print("quantity,value")
        print(f"alpha_deg,{out['alpha_deg']!r}\nbeta_deg,{out['beta_deg']!r}")
        for k, v in zip(("yaw_deg", "pitch_deg", "roll_deg"), out["euler_deg"]):
            print(f"{k},{v!r}")
        for k, v in {**out["controls"], **{f"residual_{n}": r for n, r in out["residuals"].items()}}.items():
            print(f"{k},{v!r}")
    else:
        print(f"{out['simulation']}: trimmed, alpha {out['alpha_deg']:.4f} deg, pitch {out['euler_deg'][1]:.4f} deg")
        for name, value in out["controls"].items():
            print(f"  {name:<24}{value:12.5f}")
        print("  residuals: " + ", ".join(f"{k} {v:.2e}" for k, v in out["residuals"].items()))
    return 0


def cmd_simulate(args) -> int:
    from .config import load_simulation
    from .report.plots import time_history_plot
    from .studies.simulate import run_simulation, write_run

    from .report.progress import time_progress

    loaded = load_simulation(args.simulation)
    run = run_simulation(loaded, time_progress(loaded.simulation.duration))
    folder = Path(args.out) if args.out else Path("results") / loaded.simulation.name
    if folder.exists() and (folder / "record.json").exists() and not args.overwrite:
        raise CliError(f"mdao simulate: {folder} already holds a run (record.json); use --overwrite or --out")
    paths = write_run(run, folder)
    result = run["result"]
    if args.plot:
        paths.append(time_history_plot(result.outputs, folder / "time_history.png", loaded.simulation.name))
    last = {k: float(v[-1]) for k, v in result.outputs.items()}
    summary = {"simulation": loaded.simulation.name, "steps": len(result.times), "end_time": last["time"],
               "message": result.message, "seconds": run["record"]["seconds"], "final": last,
               "trim": run["record"]["trim"], "written": [str(p) for p in paths]}
    if args.json:
        print(json.dumps(summary))
    elif args.csv:
        print((folder / "results.csv").read_text(), end="")
    else:
        print(f"{summary['simulation']}: {summary['steps']} samples to t = {last['time']:g} s in "
              f"{summary['seconds']:.2f} s{' (' + result.message + ')' if result.message else ''}")
        print(f"  final: altitude {last['altitudeMsl_ft']:.2f} ft, TAS {last['trueAirspeed_nmi_h']:.2f} kt, pitch "
              f"{last['eulerAngle_deg_Pitch']:.3f} deg, heading {last['eulerAngle_deg_Yaw']:.3f} deg")
        print("  written: " + ", ".join(summary["written"]))
    for message in run["record"]["limits"]:
        print(f"mdao simulate: warning: {message}", file=sys.stderr)
    return 0


def cmd_modes(args) -> int:
    from .studies.simulate import run_modes

    try:
        out = run_modes(fly_target(args.target, None, None))
    except ValueError as exc:
        raise CliError(f"mdao modes: {exc}") from None
    if args.plot:
        from .report.plots import modes_plot

        out["plot"] = str(modes_plot(out["modes"], Path(args.plot), out["simulation"]))
    if args.json:
        print(json.dumps(out))
        return 0
    if args.csv:
        print("mode,real,imag,frequency_rad_s,damping,time_s")
        for m in out["modes"]:
            t = m.get("time_to_half_s", m.get("time_to_double_s"))
            print(f"{m['name']},{m['eigenvalue'][0]!r},{m['eigenvalue'][1]!r},{m['frequency_rad_s']!r},{m['damping']!r},{t!r}")
        return 0
    print(f"{out['simulation']}: modes about the trim (alpha {out['trim']['alpha_deg']:.3f} deg)")
    print(f"  {'mode':<16}{'eigenvalue':>24}{'freq rad/s':>12}{'damping':>10}{'t half/dbl s':>14}")
    for m in out["modes"]:
        t = m.get("time_to_half_s", m.get("time_to_double_s"))
        lam = f"{m['eigenvalue'][0]:.4f} {m['eigenvalue'][1]:+.4f}j"
        print(f"  {m['name']:<16}{lam:>24}{m['frequency_rad_s']:12.4f}{m['damping']:10.4f}{t:14.3f}")
    return 0


def cmd_replay(args) -> int:
    from .studies.simulate import replay

    try:
        run, worst = replay(Path(args.record))
    except (OSError, KeyError, json.JSONDecodeError) as exc:
        raise CliError(f"mdao replay: {args.record}: not a simulation record ({exc})") from None
    print(json.dumps({"record": args.record, "samples": len(run["result"].times), "largest_relative_difference": worst,
                      "reproduced": worst <= 1e-12}))
    return 0 if worst <= 1e-12 else EXIT_ERROR


def _is_simulation(target: str) -> bool:
    """A simulation file, not a configuration (aircraft.yaml or its folder)."""
    path = Path(target)
    return path.is_file() and path.suffix in (".yaml", ".yml") and path.name != "aircraft.yaml"


def fly_target(target: str, speed: float | None, altitude: float | None, clearance: float = 0.0):
    """The simulation `mdao fly` flies: a simulation file as written, or a configuration (aircraft.yaml or
    its folder) trimmed in a glide (mdao.fly.session.aircraft_simulation)."""
    from .config import load_simulation
    from .fly.session import aircraft_simulation

    path = Path(target)
    if _is_simulation(target):
        if speed is not None or altitude is not None:
            raise CliError(f"mdao fly: {path}: --speed and --altitude are for a configuration; a simulation file "
                           "sets its own trim")
        return load_simulation(path)
    return aircraft_simulation(path, speed, altitude, clearance)


def cmd_fly(args) -> int:
    from .fly.server import Cockpit, serve
    from .fly.session import DEFAULT_ALTITUDE, FlightSession

    loaded = fly_target(args.target, args.speed, args.altitude, clearance=DEFAULT_ALTITUDE)
    folder = Path(args.out) if args.out else Path("results") / "fly" / loaded.simulation.name
    cockpit = Cockpit(FlightSession(loaded, folder))
    try:
        server = serve(cockpit, args.host, args.port)
    except OSError as exc:
        raise CliError(f"mdao fly: cannot listen on {args.host}:{args.port}: {exc.strerror}") from None
    host, port = server.server_address[:2]
    url = f"http://{host}:{port}/"
    for axis, lever in cockpit.session.levers.items():
        print(f"  {axis:<9}{lever.control} {lever.lower:g} to {lever.upper:g} (centre {lever.neutral:.3f}; "
              f"range: {lever.range_from})")
    for note in cockpit.session.notes:
        print(f"  note: {note}")
    print(f"mdao fly: {loaded.simulation.name} at {url} (flights recorded in {folder}; Ctrl-C stops)", flush=True)
    if args.open:
        import webbrowser

        webbrowser.open(url)

    def stop(signum, frame):  # SIGTERM ends it as Ctrl-C does: the flight under way is recorded first
        raise KeyboardInterrupt

    import signal

    previous = signal.signal(signal.SIGTERM, stop)
    try:
        server.serve_forever(poll_interval=0.2)
    except KeyboardInterrupt:
        pass
    finally:
        signal.signal(signal.SIGTERM, previous)
        server.server_close()
        cockpit.close()
        for saved in cockpit.saved:
            print(f"mdao fly: recorded {saved['folder']} ({saved['duration']:g} s; replayed to a largest state "
                  f"difference of {saved['largest_state_difference']:.1e})")
        for message in cockpit.errors:
            print(f"mdao fly: {message}", file=sys.stderr)
    return 0


def cmd_run(args) -> int:
    from .config import load_study
    from .studies.run import StudyError, run_study

    loaded = load_study(args.study)
    try:
        summary = run_study(loaded, Path(args.out) if args.out else None, resume=args.resume, overwrite=args.overwrite)
    except StudyError as exc:
        raise CliError(f"mdao run: {loaded.path}: {exc}") from None
    if "rank" not in summary:  # under MPI only rank 0 reports
        print(json.dumps(summary, indent=2))
    return 0


def cmd_results(args) -> int:
    from .studies.run import case_files, results_text, study_plots, study_table, summarise

    folder = Path(args.folder)
    manifest = folder / "report.json"  # names the study's own databases where `mdao run` wrote the folder
    stem = json.loads(manifest.read_text()).get("case_stem") if manifest.is_file() else None
    files = case_files(folder, stem)
    if not files:
        raise CliError(f"mdao results: no case database (*.sql) in {folder}")
    summary, table = summarise(files), study_table(files)
    try:
        summary.update(study_plots(table, folder))
    except OSError as exc:  # a read-only results folder: the table still prints
        summary["plots_not_written"] = f"{folder}: {exc.strerror}"
    if args.json:
        print(json.dumps(summary, indent=2))
    else:
        text = results_text(summary, table)
        plots = [summary[k] for k in ("history_plot", "scatter_plot") if k in summary]
        print(text + "".join(f"plot: {p}\n" for p in plots), end="")
    return 0


# ----------------------------------------------------------------------------- parser


def _json_or_csv(parser, csv_help: str = "print a CSV table"):
    fmt = parser.add_mutually_exclusive_group()
    fmt.add_argument("--json", action="store_true")
    fmt.add_argument("--csv", action="store_true", help=csv_help)


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="mdao", description="Multi-fidelity aircraft aerodynamics and flight dynamics on OpenMDAO.")
    parser.add_argument("--version", action="version", version="mdao 0.1.0")
    parser.add_argument("--memory-limit", type=_number(0.1, 1e5), metavar="GB",
                        help="the most memory a solve may need (default 8 GB; checked before the work starts)")
    parser.add_argument("--allow-outside-files", action="store_true",
                        help="read airfoil and polar files outside the configuration's folder tree")
    sub = parser.add_subparsers(dest="verb", required=True, parser_class=_Parser)

    p = sub.add_parser("check", help="validate aircraft configs and print derived planform quantities")
    p.add_argument("configs", nargs="+", metavar="CONFIG", help="aircraft.yaml or its folder")
    p.add_argument("--plot", metavar="DIR", help="write each configuration's geometry PNG there (three views and 3-D)")
    p.add_argument("--panels", action="store_true", help="draw every lattice panel on the geometry plot")
    p.set_defaults(func=cmd_check)

    p = sub.add_parser("schema", help="print the JSON Schema of aircraft (or study) YAML")
    p.add_argument("--study", action="store_true", help="the study schema instead of the aircraft schema")
    p.add_argument("--simulation", action="store_true", help="the simulation-file schema (mdao simulate)")
    p.add_argument("--out", help="write to this file instead of stdout")
    p.set_defaults(func=cmd_schema)

    p = sub.add_parser("dsm", help="print the design structure matrix and write the N2 page")
    p.add_argument("config")
    p.add_argument("--fidelity", choices=["vlm", "lifting_line"], help="override fidelity.aero.method")
    p.add_argument("--out", help="N2 HTML file (default results/<name>/n2.html)")
    p.set_defaults(func=cmd_dsm)

    p = sub.add_parser("run", help="run a study YAML (optimisation, DOE)")
    p.add_argument("study")
    p.add_argument("--out", help="results folder (default: the study's results/<name>)")
    again = p.add_mutually_exclusive_group()
    again.add_argument("--resume", action="store_true", help="continue a DOE: run only the cases not in the database")
    again.add_argument("--overwrite", action="store_true", help="delete the folder's case databases and start again")
    p.set_defaults(func=cmd_run)

    p = sub.add_parser("trim", help="trim a simulation file's vehicle (DAVE-ML models)")
    p.add_argument("simulation")
    _json_or_csv(p)
    p.set_defaults(func=cmd_trim)

    p = sub.add_parser("simulate", help="fly a simulation file: 6-DOF over the flat or WGS-84 Earth")
    p.add_argument("simulation")
    p.add_argument("--out", help="results folder (default results/<name>)")
    p.add_argument("--overwrite", action="store_true", help="replace a run already in the folder")
    _json_or_csv(p, "print the S-119 time history")
    p.add_argument("--plot", action="store_true", help="also time_history.png")
    p.set_defaults(func=cmd_simulate)

    p = sub.add_parser("modes", help="linearise a simulation file's (or a configuration's) trimmed vehicle and name its modes")
    p.add_argument("target", metavar="SIM_OR_CONFIG", help="simulation YAML, or aircraft.yaml or its folder (its deck "
                   "and mass, trimmed in a glide at its flight speed and altitude)")
    _json_or_csv(p)
    p.add_argument("--plot", metavar="FILE", help="the roots in the complex plane, PNG")
    p.set_defaults(func=cmd_modes)

    p = sub.add_parser("replay", help="re-run a recorded simulation and check it reproduces its results")
    p.add_argument("record", help="record.json of a run")
    p.set_defaults(func=cmd_replay)

    p = sub.add_parser("fly", help="fly a configuration or simulation file in real time from a local web page")
    p.add_argument("target", help="simulation YAML, or aircraft.yaml or its folder (trimmed in a glide)")
    p.add_argument("--speed", type=_number(1.0, 1e4), metavar="M_S", help="a configuration's trim speed (default: its flight speed)")
    p.add_argument("--altitude", type=_number(0.0, 8e4), metavar="M", help="a configuration's start altitude (default: its "
                   "flight condition's, at least 1000 m)")
    p.add_argument("--host", default="127.0.0.1", help="address to serve on (default 127.0.0.1: this machine only)")
    p.add_argument("--port", type=_number(0, 65535, int), default=8765, help="port (default 8765; 0: any free port)")
    p.add_argument("--out", metavar="DIR", help="where flights are recorded (default results/fly/NAME)")
    p.add_argument("--open", action="store_true", help="open the page in the default browser")
    p.set_defaults(func=cmd_fly)

    p = sub.add_parser("report", help="write a results folder's report page (index.html): tables, plots, DSM, links")
    p.add_argument("folder")
    p.add_argument("--title", help="page title (default: the folder's report.json, else its name)")
    p.set_defaults(func=cmd_report)

    p = sub.add_parser("results", help="summarise a study's case database and plot its history")
    p.add_argument("folder")
    p.add_argument("--json", action="store_true", help="the summary as JSON (default: a table with units)")
    p.set_defaults(func=cmd_results)

    p = sub.add_parser("analyze", help="aerodynamic analysis at one condition")
    p.add_argument("config")
    p.add_argument("--alpha", type=ALPHA, default=None, help="deg (default: the config's flight.alpha)")
    p.add_argument("--beta", type=BETA, default=None, help="deg")
    p.add_argument("--mach", type=MACH, default=None)
    p.add_argument("--fidelity", choices=["vlm", "lifting_line"])
    p.add_argument("--compressibility", choices=["none", "pg", "kt", "vspaero"])
    p.add_argument("--json", action="store_true")
    p.add_argument("--plot", metavar="DIR", help="write there the loading plots (spanwise, Trefftz, dCp; lifting line: "
                   "spanwise and stall), the geometry and the JSON")
    p.set_defaults(func=cmd_analyze)

    p = sub.add_parser("sweep", help="alpha sweep with continuation (lift curve, stall, CL_max)")
    p.add_argument("config")
    p.add_argument("--alpha", type=ALPHA, nargs=3, required=True, metavar=("START", "STOP", "STEP"))
    p.add_argument("--mach", type=MACH)
    p.add_argument("--fidelity", choices=["vlm", "lifting_line"])
    p.add_argument("--compressibility", choices=["none", "pg", "kt", "vspaero"])
    p.add_argument("--json", action="store_true")
    p.add_argument("--plot", metavar="FILE", help="PNG: CL-alpha, drag polar, Cm-alpha and L/D-CL, stall marked")
    p.add_argument("--polar", metavar="FILE", help="the lattice's sweep as a VSPAERO .polar file")
    p.set_defaults(func=cmd_sweep)

    p = sub.add_parser("performance", help="trimmed polars, speed polar, best glide, minimum sink, stall speed")
    p.add_argument("config")
    p.add_argument("--mass", type=_number(1e-3, 1e7, what="kg"), help="kg (default: mass.mass)")
    p.add_argument("--altitude", type=ALTITUDE, help="ISA altitude in the config's length unit (default: config)")
    p.add_argument("--speeds", type=_number(0.0, 5000.0), nargs=3, metavar=("START", "STOP", "N"), help="km/h, true airspeed")
    p.add_argument("--fidelity", choices=["vlm", "lifting_line"], help="override fidelity.aero.method")
    p.add_argument("--json", action="store_true")
    p.add_argument("--csv", metavar="DIR", help="write trimmed_polar.csv and speed_polar.csv there")
    p.add_argument("--plot", metavar="FILE", help="PNG: trimmed lift curve, drag polar, speed polar, L/D")
    p.set_defaults(func=cmd_performance)

    p = sub.add_parser("deck", help="DAVE-ML aerodynamic deck and inertia model of a configuration, for simulators")
    p.add_argument("config")
    p.add_argument("--out", help="folder (default results/<name>)")
    p.add_argument("--overwrite", action="store_true")
    p.add_argument("--json", action="store_true")
    p.set_defaults(func=cmd_deck)

    p = sub.add_parser("export", help="a configuration for another tool: --jsbsim (its deck and mass as a JSBSim "
                       "aircraft) or --avl (its geometry as an AVL file)")
    p.add_argument("config")
    kind = p.add_mutually_exclusive_group(required=True)
    kind.add_argument("--jsbsim", action="store_true", help="JSBSim aircraft XML")
    kind.add_argument("--avl", action="store_true", help="AVL geometry (.avl) with its airfoil and body files")
    p.add_argument("--out", help="folder (default results/<name>/jsbsim or results/<name>/avl)")
    p.add_argument("--overwrite", action="store_true")
    p.set_defaults(func=cmd_export)

    p = sub.add_parser("import", help="an AVL (.avl) or OpenVSP (.vsp3) model as an aircraft.yaml, with notes on "
                       "everything approximated or not carried")
    p.add_argument("file", help="FILE.avl or FILE.vsp3")
    p.add_argument("--units", choices=("m", "ft", "in"),
                   help=".avl: the length unit of its numbers (AVL has none; in is written as ft). Default: the unit "
                   "an exported file records, else m")
    p.add_argument("--out", help="folder for aircraft.yaml and airfoils/ (default: the file's stem, here)")
    p.add_argument("--name", type=_safe_name_arg, help="the configuration's name (default: the file's title or stem)")
    p.add_argument("--overwrite", action="store_true")
    p.set_defaults(func=cmd_import)

    p = sub.add_parser("stability", help="stability derivatives at one condition")
    p.add_argument("config")
    p.add_argument("--alpha", type=ALPHA, required=True, help="deg")
    p.add_argument("--mach", type=MACH, required=True)
    p.add_argument("--beta", type=BETA, default=0.0, help="deg")
    p.add_argument("--altitude", type=ALTITUDE, help="ISA altitude in the config's length unit (default: config)")
    p.add_argument("--compressibility", choices=["none", "pg", "kt", "vspaero"])
    p.add_argument("--fidelity", choices=["vlm", "lifting_line"], help="override fidelity.aero.method")
    p.add_argument("--out", help="folder for the .stab (VSPAERO), .st (AVL), .csv and .json files (default results/<name>)")
    p.add_argument("--json", action="store_true")
    p.set_defaults(func=cmd_stability)

    p = sub.add_parser("compare", help="compare configurations over alphas and Mach numbers")
    p.add_argument("configs", nargs="+", metavar="CONFIG")
    p.add_argument("--alpha", type=ALPHA, nargs="+", default=[2.0, 2.5, 3.0], help="deg")
    p.add_argument("--mach", type=MACH, nargs="+",
                   help="default: 0.7 0.8 (the thesis's) for its transports, else each configuration's own Mach")
    p.add_argument("--out", default="results/compare", help="report folder")
    p.add_argument("--modes", action="store_true", help="each configuration's 6-DOF modes too (its deck about a glide trim)")
    p.set_defaults(func=cmd_compare)

    p = sub.add_parser("polar", help="airfoil polar")
    p.add_argument("airfoil", help="NACA designation (naca2412) or coordinate file")
    p.add_argument("--inviscid", action="store_true", help="panel solution only (no boundary layer)")
    p.add_argument("--re", type=REYNOLDS, help="chord Reynolds number (viscous polars), 1e4 to 1e9")
    p.add_argument("--mach", type=SECTION_MACH, default=0.0, help="Karman-Tsien compressibility, 0 <= M <= 0.85")
    p.add_argument("--panels", type=_number(20, 2000, int), default=160)
    p.add_argument("--alpha", type=ALPHA, nargs=3, required=True, metavar=("START", "STOP", "STEP"))
    p.add_argument("--ncrit", type=_number(0.1, 20.0), default=11.0, help="e^n transition exponent (default 11)")
    p.add_argument("--xtr", type=_number(0.0, 1.0), nargs=2, metavar=("UPPER", "LOWER"),
                   help="forced transition x/c per side (1 = free)")
    p.add_argument("--no-cache", action="store_true", help="neither read nor write the polar cache")
    p.add_argument("--post-stall", action="store_true",
                   help="add the trailing-edge vortex of the dead-air region to separated points")
    p.add_argument("--deep-stall", action="store_true",
                   help="continue the polar to any angle in -180..180 deg: Viterna-Corrigan past the converged "
                        "angles, the flat plate past 90 deg; each point names its model")
    p.add_argument("--surface", metavar="DIR", help="viscous: write each angle's Cp(x) (viscous and inviscid, "
                   "transition and separation marked), delta* and cf plot there")
    fmt = p.add_mutually_exclusive_group()
    fmt.add_argument("--json", action="store_true")
    fmt.add_argument("--csv", action="store_true")
    fmt.add_argument("--plot", metavar="FILE")
    p.set_defaults(func=cmd_polar)

    p = sub.add_parser("compile", help="compile the numba kernels into the cache now (make does it after installing)")
    p.add_argument("families", nargs="*", metavar="FAMILY", help="airfoil and/or vlm (default both)")
    p.set_defaults(func=cmd_compile)
    return parser


def main(argv=None) -> int:
    args = None
    try:
        args = build_parser().parse_args(argv)
        settings = {"MDAO_MEMORY_LIMIT_GB": None if args.memory_limit is None else f"{args.memory_limit:g}",
                    "MDAO_ALLOW_OUTSIDE_FILES": "1" if args.allow_outside_files else None}
        with _environment({k: v for k, v in settings.items() if v is not None}), _one_line_warnings(args):
            return args.func(args)
    except SystemExit as exc:  # --help / --version
        return int(exc.code or 0)
    except ConfigError as exc:
        for problem in exc.problems:
            print(problem, file=sys.stderr)
        return EXIT_ERROR
    except CliError as exc:
        print(str(exc), file=sys.stderr)
        return EXIT_ERROR
    except BrokenPipeError:  # `mdao schema | head`: the reader has all it wanted; not an error
        return closed_pipe_exit()
    except (ValueError, OSError) as exc:  # a stage refused its input, or a file could not be written
        if os.environ.get("MDAO_DEBUG"):
            raise
        print(f"{_context(args)}: {_first_line(exc)}", file=sys.stderr)
        return EXIT_ERROR
    except KeyboardInterrupt:
        print("mdao: interrupted", file=sys.stderr)
        return EXIT_ERROR
    except Exception as exc:  # anything else is still one line, never a traceback (MDAO_DEBUG=1 shows it)
        if os.environ.get("MDAO_DEBUG"):
            raise
        text = str(exc).strip().splitlines()
        print(f"mdao: {type(exc).__name__}: {text[0] if text else ''}", file=sys.stderr)
        return EXIT_ERROR


@contextlib.contextmanager
def _environment(values: dict):
    """The command's own settings, set for its run and restored after (not the caller's process's)."""
    before = {k: os.environ.get(k) for k in values}
    os.environ.update(values)
    try:
        yield
    finally:
        for k, v in before.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v


@contextlib.contextmanager
def _one_line_warnings(args):
    """Warnings as the command's one-line messages: each other warning as it comes, `mdao <verb>: <file>:
    warning: ...`; numpy's numerical RuntimeWarnings gathered into one line at the end, with where they
    came from (the results are checked finite before they are written; the line says a stage met
    overflow or an invalid value on the way), instead of numpy's multi-line source echo."""
    import warnings

    numerical: dict[str, int] = {}

    def show(message, category, filename, lineno, file=None, line=None):
        where = f"{Path(filename).name}:{lineno}"
        if issubclass(category, RuntimeWarning):
            key = f"{message} ({where})"
            numerical[key] = numerical.get(key, 0) + 1
        else:
            print(f"{_context(args)}: warning: {message}", file=sys.stderr)

    with warnings.catch_warnings():
        warnings.showwarning = show
        try:
            yield
        finally:
            if numerical:
                seen = "; ".join(f"{k}{f' x{n}' if n > 1 else ''}" for k, n in list(numerical.items())[:3])
                print(f"{_context(args)}: numerical warning: {seen}", file=sys.stderr)


def _first_line(exc: BaseException) -> str:
    text = str(exc).strip().splitlines()
    return text[0] if text else type(exc).__name__


def _context(args) -> str:
    """`mdao <verb>: <its file>`: where a stage's refusal came from, for its one-line message; read from
    the parsed arguments (argparse has already told the verb and its file from the options)."""
    if args is None:
        return "mdao"
    files = [getattr(args, k, None) for k in ("config", "configs", "study", "simulation", "record", "folder", "airfoil", "file")]
    target = next((f[0] if isinstance(f, list) else f for f in files if f), None)
    return f"mdao {args.verb}: {target}" if target else f"mdao {args.verb}"


EXIT_CLOSED_PIPE = 141  # 128 + SIGPIPE, as `yes | head` ends under `set -o pipefail`


def closed_pipe_exit() -> int:
    """Quiet end on a closed standard output: the rest of the output goes nowhere, so the interpreter's
    final flush cannot raise a second BrokenPipeError at exit (Python's signal documentation)."""
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, sys.stdout.fileno())
    return EXIT_CLOSED_PIPE


if __name__ == "__main__":
    sys.exit(main())
