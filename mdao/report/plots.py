"""The project's own plots: VLM spanwise loading and dCp (like the seed thesis figures), airfoil polars,
lift sweeps, study histories. Kernels return data; only this module draws."""
from __future__ import annotations

from pathlib import Path

import matplotlib
import numpy as np
from matplotlib.collections import PolyCollection
from matplotlib.figure import Figure


def _figure(*grid, **options):
    """A figure and its axes on matplotlib's Agg canvas, without pyplot: plotting never changes the
    caller's backend or leaves figures open."""
    fig = Figure(figsize=options.pop("figsize", None))
    return fig, fig.subplots(*grid, **options)


def spanwise_plot(result, lattice, path: Path, title: str, length_unit: str = "m", scale: float = 1.0,
                  show_cdi: bool = False) -> Path:
    """cl, c*cl/cref (and induced cd) against span (y) for every lifting surface (not body plates)."""
    return spanwise_plot_cases([(result.strips, lattice, "")], path, title, length_unit, scale, show_cdi)


def spanwise_plot_cases(cases, path: Path, title: str, length_unit: str = "m", scale: float = 1.0,
                        show_cdi: bool = False) -> Path:
    """Several cases (strips, lattice, label) on one figure: colour per surface, line style per case.
    A surface's separate pieces (the two halves of a strut whose root is off the plane of symmetry) are
    drawn apart, never joined across the gap; vertical surfaces (a fin in y = 0) have no spanwise extent
    in y and are named under the plot instead of drawn."""
    keys = [("cl", "section cl"), ("ccl_cref", "c cl / c_ref")] + ([("cdi", "section cd_i")] if show_cdi else [])
    fig, axes = _figure(len(keys), 1, figsize=(9, 3.2 * len(keys)), sharex=True)
    styles = ["-", "--", ":", "-."]
    colours = matplotlib.rcParams["axes.prop_cycle"].by_key()["color"]
    vertical = set()
    for c, (st, lattice, label) in enumerate(cases):
        for k, name in enumerate(lattice.surfaces):
            if lattice.roles[k] == "body":
                continue
            sel = np.flatnonzero(st["surface"] == k)
            y = st["y"][sel] / scale
            z = st["z"][sel] / scale
            if np.ptp(y) < 0.05 * max(np.ptp(z), 1e-12):
                vertical.add(name)
                continue
            for ax, (key, _) in zip(axes, keys):
                values = st[key][sel]
                for p, piece in enumerate(spanwise_pieces(y)):
                    ax.plot(y[piece], values[piece], styles[c % len(styles)], color=colours[k % len(colours)],
                            label=f"{name} {label}".strip() if p == 0 else None, lw=1.2)
    for ax, (_, ylabel) in zip(axes, keys):
        ax.set_ylabel(ylabel)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7, ncol=2)
    axes[-1].set_xlabel(f"y ({length_unit})")
    axes[0].set_title(title, fontsize=10)
    if vertical:
        fig.text(0.01, 0.005, f"vertical surfaces, no extent in y (not drawn): {', '.join(sorted(vertical))}",
                 fontsize=7)
    fig.tight_layout(rect=(0, 0.02, 1, 1))
    fig.savefig(path, dpi=100)
    return path


def lifting_line_spanwise_plot(result, line, path: Path, title: str, length_unit: str = "m",
                               scale: float = 1.0) -> Path:
    """The lifting line's stations as the lattice's strips are drawn (spanwise_plot): section cl at each
    station's local angle and c cl / c_ref, per surface."""
    from types import SimpleNamespace

    st = line.st
    strips = {"surface": st.surface, "y": st.cp[:, 1], "z": st.cp[:, 2], "cl": result.cl,
              "ccl_cref": result.cl * st.chord / line.reference.chord}
    return spanwise_plot_cases([(strips, SimpleNamespace(surfaces=st.names, roles=st.roles), "")], path, title,
                               length_unit, scale)


def spanwise_pieces(y: np.ndarray) -> list[np.ndarray]:
    """Index runs of a surface's strips (numbered left to right) with no gap: a jump in y wider than three
    typical strips separates two pieces (the halves of a strut whose root is off the plane of symmetry)."""
    step = np.abs(np.diff(y))
    breaks = np.flatnonzero(step > 3.0 * max(np.median(step), 1e-12)) + 1 if len(step) else []
    return np.split(np.arange(len(y)), breaks)


def delta_cp_plot(result, lattice, path: Path, title: str, length_unit: str = "m", scale: float = 1.0) -> Path:
    """Top view of every panel coloured by its loading dCp (panels drawn from their bound/control geometry)."""
    fig, ax = _figure(figsize=(10, 7))
    a, b, cp = lattice.a / scale, lattice.b / scale, lattice.cp / scale
    # Panel outline in x-y: bound segment ends, pushed fore/aft by half the bound-to-control distance x 2.
    dx = (cp[:, 0] - 0.5 * (a[:, 0] + b[:, 0])) * 2.0
    quads = np.stack([
        np.column_stack([a[:, 0] - 0.5 * dx, a[:, 1]]),
        np.column_stack([b[:, 0] - 0.5 * dx, b[:, 1]]),
        np.column_stack([b[:, 0] + 1.5 * dx, b[:, 1]]),
        np.column_stack([a[:, 0] + 1.5 * dx, a[:, 1]]),
    ], axis=1)
    horizontal = np.abs(lattice.normal[:, 2]) > 0.3
    dcp = result.delta_cp
    lim = np.percentile(np.abs(dcp[horizontal]), 98) if np.any(horizontal) else 1.0
    coll = PolyCollection(quads[horizontal][:, :, ::-1], array=dcp[horizontal], cmap="viridis",
                          edgecolors="none", clim=(min(0.0, dcp[horizontal].min()), lim))
    ax.add_collection(coll)
    ax.autoscale()
    ax.set_aspect("equal")
    ax.invert_yaxis()
    ax.set_xlabel(f"y ({length_unit})")
    ax.set_ylabel(f"x ({length_unit}), aft down")
    fig.colorbar(coll, ax=ax, label="dCp")
    ax.set_title(title)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    return path


def polar_plot(rows: list[dict], path: str, title: str) -> None:
    alpha = [r["alpha_deg"] for r in rows]
    viscous = bool(rows) and "cd" in rows[0]
    fig, axes = _figure(1, 3 if viscous else 2, figsize=(13 if viscous else 9, 3.8))
    ax1, ax2 = axes[0], axes[1]
    ax1.plot(alpha, [r["cl"] for r in rows], "o-")
    ax1.set_xlabel("alpha [deg]")
    ax1.set_ylabel("cl")
    ax2.plot(alpha, [r["cm"] for r in rows], "s-", color="C1")
    ax2.set_xlabel("alpha [deg]")
    ax2.set_ylabel("cm (c/4)")
    if viscous:  # the drag polar, with its pressure part
        axes[2].plot([r["cd"] for r in rows], [r["cl"] for r in rows], "o-", color="C2", label="cd")
        axes[2].plot([r["cdp"] for r in rows], [r["cl"] for r in rows], "--", color="C2", alpha=0.6, label="cd pressure")
        axes[2].set_xlabel("cd")
        axes[2].set_ylabel("cl")
        axes[2].legend(loc="lower right")
    for ax in axes:
        ax.grid(True, alpha=0.3)
    fig.suptitle(title)
    fig.tight_layout()
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=120)


def sweep_plot(out: dict, path) -> None:
    """Four panels of an alpha sweep: CL-alpha, the drag polar, Cm-alpha (about the reference point) and
    L/D against CL; points that did not converge are marked, never joined into the curves."""
    points = out["points"]
    good = [p for p in points if p["converged"]]
    bad = [p for p in points if not p["converged"]]
    fig, ((ax_cl, ax_cd), (ax_cm, ax_ld)) = _figure(2, 2, figsize=(11, 8))
    a = [p["alpha"] for p in good]
    ax_cl.plot(a, [p["CL"] for p in good], ".-")
    ax_cd.plot([p["CD"] for p in good], [p["CL"] for p in good], ".-")
    ax_cm.plot(a, [p["Cm"] for p in good], ".-")
    lift = [p for p in good if p["CD"] > 0]
    ax_ld.plot([p["CL"] for p in lift], [p["CL"] / p["CD"] for p in lift], ".-")
    if bad:
        ax_cl.plot([p["alpha"] for p in bad], [p["CL"] for p in bad], "rx", label="not converged")
        ax_cl.legend(fontsize=8)
    labels = ((ax_cl, "alpha (deg)", "CL"), (ax_cd, "CD", "CL"), (ax_cm, "alpha (deg)", "Cm (reference point)"),
              (ax_ld, "CL", "L/D"))
    for ax, x, y in labels:
        ax.set(xlabel=x, ylabel=y)
        ax.grid(alpha=0.3)
    fig.suptitle(f"{out['aircraft']}: {out['fidelity']}, Mach {out['mach']:g}")
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def _label(name: str, entry: dict, index: int | None = None) -> str:
    short = name.split(".", 2)[-1] if name.startswith("points.") else name
    if name.startswith("points."):
        short = f"{short} @{name.split('.')[1]}"
    units = entry.get("units")
    return f"{short}{'' if index is None else f'[{index}]'}" + (f" ({units})" if units else "")


def history_plot(table: dict, path: Path) -> Path:
    """A study's history (mdao.studies.run.study_table). Optimisation: the objective, each constraint
    against its bound, and each design variable as a fraction of its bounds, against the driver case.
    DOE: the objective of every case (infeasible cases hollow)."""
    variables = table["variables"]
    cases = np.arange(1, len(table["cases"]) + 1)
    feasible = np.asarray(table["feasible"], bool)
    objective = [(n, e) for n, e in variables.items() if e["kind"] == "objective"]
    constraints = [(n, e) for n, e in variables.items() if e["kind"] == "constraint"]
    design = [(n, e) for n, e in variables.items() if e["kind"] == "design variable"]
    panels = 1 if table["driver"] == "doe" else 1 + bool(constraints) + bool(design)
    fig, axes = _figure(panels, 1, figsize=(11, 2.8 * panels + 0.6), sharex=True, squeeze=False)
    axes = axes[:, 0]
    for name, entry in objective:
        values = entry["values"][:, 0]
        axes[0].plot(cases, values, "-", color="0.6", lw=0.8)
        axes[0].plot(cases[feasible], values[feasible], "o", ms=4, color="C0", label="feasible")
        axes[0].plot(cases[~feasible], values[~feasible], "o", ms=4, mfc="none", color="C3", label="infeasible")
        axes[0].set_ylabel(_label(name, entry))
        axes[0].set_title(f"objective: {_label(name, entry)}", fontsize=10)
        axes[0].legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    k = 1
    if table["driver"] != "doe" and constraints:
        ax = axes[k]
        k += 1
        for c, (name, entry) in enumerate(constraints):
            equals, lower, upper = entry["bounds"] or (None, None, None)
            for i in range(entry["values"].shape[1]):
                ax.plot(cases, entry["values"][:, i], ".-", color=f"C{c}", label=_label(name, entry, None if
                        entry["values"].shape[1] == 1 else i))
            for bound, style in ((equals, "-"), (lower, "--"), (upper, "--")):
                if bound is not None:
                    for b in np.atleast_1d(bound):
                        ax.axhline(float(b), color=f"C{c}", ls=style, lw=0.8, alpha=0.6)
        ax.set_ylabel("constraint value")
        ax.set_title("constraints (lines: their bounds)", fontsize=10)
        ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    if table["driver"] != "doe" and design:
        ax = axes[k]
        c = 0
        for name, entry in design:
            lower, upper = entry["bounds"]
            values = entry["values"]
            lo = np.broadcast_to(np.asarray(lower if lower is not None else values.min(0), float), values.shape[1:])
            hi = np.broadcast_to(np.asarray(upper if upper is not None else values.max(0), float), values.shape[1:])
            span = np.where(hi > lo, hi - lo, 1.0)
            for i in range(values.shape[1]):
                ax.plot(cases, (values[:, i] - lo[i]) / span[i], ".-", lw=1, ms=3, color=f"C{c % 10}",
                        label=_label(name, entry, None if values.shape[1] == 1 else i))
                c += 1
        ax.set_ylim(-0.05, 1.05)
        ax.set_ylabel("fraction of its bounds")
        ax.set_title("design variables (0: lower bound, 1: upper bound)", fontsize=10)
        ax.legend(fontsize=6, ncol=1 + len(ax.lines) // 16, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    axes[-1].set_xlabel("driver case")
    for ax in axes:
        ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    return path


def doe_scatter_plot(table: dict, path: Path) -> Path:
    """A DOE's objective against each design variable (one panel per scalar component), feasible cases
    filled, infeasible hollow, the best feasible case starred."""
    variables = table["variables"]
    feasible = np.asarray(table["feasible"], bool)
    (obj_name, obj), = [(n, e) for n, e in variables.items() if e["kind"] == "objective"]
    y = obj["values"][:, 0]
    columns = [(n, e, i) for n, e in variables.items() if e["kind"] == "design variable"
               for i in range(e["values"].shape[1])]
    ncol = min(3, len(columns))
    nrow = int(np.ceil(len(columns) / ncol))
    fig, axes = _figure(nrow, ncol, figsize=(4.2 * ncol, 3.4 * nrow), squeeze=False, sharey=True)
    best = np.flatnonzero(feasible)[np.argmin(y[feasible])] if feasible.any() else None
    for ax, (name, entry, i) in zip(axes.ravel(), columns):
        x = entry["values"][:, i]
        ax.plot(x[feasible], y[feasible], "o", color="C0", label="feasible")
        ax.plot(x[~feasible], y[~feasible], "o", mfc="none", color="C3", label="infeasible")
        if best is not None:
            ax.plot(x[best], y[best], "*", ms=14, color="C1", label="best")
        ax.set_xlabel(_label(name, entry, None if entry["values"].shape[1] == 1 else i))
        ax.grid(alpha=0.3)
    for ax in axes[:, 0]:
        ax.set_ylabel(_label(obj_name, obj))
    for ax in axes.ravel()[len(columns):]:
        ax.set_visible(False)
    axes.ravel()[0].legend(fontsize=8)
    fig.suptitle(f"{len(y)} cases: {_label(obj_name, obj)} against each design variable", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    return path


def time_history_plot(columns: dict, path, title: str) -> Path:
    """Altitude, true airspeed, angles of attack and sideslip, Euler angles and body rates against time
    (S-119 columns of a simulation)."""
    t = columns["time"]
    panels = [
        ("altitude (ft)", [("altitudeMsl_ft", "altitude")]),
        ("true airspeed (kt)", [("trueAirspeed_nmi_h", "TAS")]),
        ("alpha, beta (deg)", [("angleOfAttack_deg", "alpha"), ("angleOfSideslip_deg", "beta")]),
        ("Euler angles (deg)", [("eulerAngle_deg_Roll", "roll"), ("eulerAngle_deg_Pitch", "pitch"),
                                ("eulerAngle_deg_Yaw", "yaw")]),
        ("body rates (deg/s)", [("bodyAngularRateWrtEi_deg_s_Roll", "p"), ("bodyAngularRateWrtEi_deg_s_Pitch", "q"),
                                ("bodyAngularRateWrtEi_deg_s_Yaw", "r")]),
    ]
    fig, axes = _figure(len(panels), 1, figsize=(9, 2.1 * len(panels)), sharex=True)
    for ax, (label, series) in zip(axes, panels):
        for key, name in series:
            if key in columns:
                ax.plot(t, columns[key], lw=1.2, label=name)
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
        if len(series) > 1:
            ax.legend(loc="best", fontsize=8)
    axes[-1].set_xlabel("time (s)")
    fig.suptitle(title)
    fig.tight_layout()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    return path


def modes_plot(modes: list[dict], path: Path, title: str) -> Path:
    """The modes' roots in the complex plane, each named, with lines of constant damping ratio."""
    fig, ax = _figure(figsize=(7, 5))
    for m in modes:
        re, im = m["eigenvalue"]
        ax.plot([re, re], [im, -im], "x", ms=8, mew=2, label=f"{m['name']} ({m['frequency_rad_s']:.3g} rad/s, "
                f"zeta {m['damping']:.2f})")
    lim = max(max(abs(m["eigenvalue"][0]), abs(m["eigenvalue"][1])) for m in modes) * 1.15
    for zeta in (0.1, 0.3, 0.5, 0.7):
        angle = np.arccos(zeta)
        ax.plot([0, -lim * np.cos(angle)], [0, lim * np.sin(angle)], ":", color="0.7", lw=0.8)
        ax.text(-lim * np.cos(angle) * 0.95, lim * np.sin(angle) * 0.95, f"{zeta}", color="0.5", fontsize=7)
    ax.axhline(0, color="0.5", lw=0.6)
    ax.axvline(0, color="0.5", lw=0.6)
    ax.set_xlabel("real (1/s)")
    ax.set_ylabel("imaginary (rad/s)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="lower left")
    ax.set_title(title)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    return path


def performance_plot(out: dict, path, reference_polar: list | None = None) -> Path:
    """Four panels: trimmed CL-alpha with the fixed-deflection family, trimmed drag polar split into its
    parts, speed polar (sink against speed, with an optional reference [(km/h, m/s), ...]) and L/D
    against speed. Untrimmed points are left out of the trimmed curves."""
    fig, ((ax_cl, ax_cd), (ax_sink, ax_ld)) = _figure(2, 2, figsize=(12, 9))
    trimmed = [r for r in out["trimmed_polar"] if r["trimmed"]]
    for d, rows in out["fixed_deflections"].items():
        ok = [r for r in rows if "CL" in r]
        ax_cl.plot([r["alpha"] for r in ok], [r["CL"] for r in ok], lw=0.8, ls="--",
                   label=f"{out['control']} {float(d):+g} deg")
    ax_cl.plot([r["alpha"] for r in trimmed], [r["CL"] for r in trimmed], "k-o", ms=3, label="trimmed")
    ax_cl.set(xlabel="alpha (deg)", ylabel="CL", title="lift: trimmed and at fixed deflections")
    ax_cl.legend(fontsize=8)
    CL = np.array([r["CL"] for r in trimmed])
    bottom = np.zeros(len(trimmed))
    for key in ("CDi", "CDp", "CD_friction", "CD_form", "CD_interference", "CD_wave"):
        part = np.array([r.get(key, 0.0) for r in trimmed])
        if np.any(part > 0):
            ax_cd.fill_betweenx(CL, bottom, bottom + part, alpha=0.5, label=key.replace("CD_", "CD "))
            bottom = bottom + part
    ax_cd.plot([r["CD"] for r in trimmed], CL, "k-", lw=1.2, label="CD trimmed")
    ax_cd.set(xlabel="CD", ylabel="CL", title="trimmed drag polar by part")
    ax_cd.legend(fontsize=8, loc="lower right")
    glide = [g for g in out["speed_polar"] if g["trimmed"]]
    v = [g["speed_kmh"] for g in glide]
    ax_sink.plot(v, [g["sink"] for g in glide], "b-", label="computed")
    if reference_polar:
        ax_sink.plot(*zip(*reference_polar), "rs", ms=5, label="reference")
    o = out["optima"]
    if "min_sink" in o:
        ax_sink.plot(o["min_sink"]["speed_kmh"], o["min_sink"]["sink"], "go", label="minimum sink")
        ax_sink.plot(o["best_glide"]["speed_kmh"], o["best_glide"]["sink"], "mo", label="best glide")
    ax_sink.invert_yaxis()
    ax_sink.set(xlabel="true airspeed (km/h)", ylabel="sink rate (m/s)",
                title=f"speed polar, {out['mass']:g} kg, rho {out['density']:.3f} kg/m^3")
    ax_sink.legend(fontsize=8)
    ax_ld.plot(v, [g["glide_ratio"] for g in glide], "b-")
    ax_ld.set(xlabel="true airspeed (km/h)", ylabel="L/D", title="glide ratio")
    for ax in (ax_cl, ax_cd, ax_sink, ax_ld):
        ax.grid(True, alpha=0.3)
    fig.suptitle(f"{out['aircraft']}: {out['model']}", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    return Path(path)


def geometry_plot(ac, path, length_unit: str = "m", scale: float = 1.0) -> Path:
    """Three views of a configuration (top x-y, rear y-z, side x-z; geometry axes, x aft, z up): every
    lifting surface's lattice mesh (outline and chordwise strips) and every body's outline, so struts,
    juries and fins under or behind a wing are seen."""
    from components.geometry.aircraft import aircraft_distributions, aircraft_meshes
    from components.semi_empirical.bodies import radius_along

    meshes = aircraft_meshes(ac.surfaces, distributions=aircraft_distributions(ac.surfaces))
    fig, axes = _figure(1, 3, figsize=(15, 5))
    views = ((0, 1, "x", "y", "top (from above, nose left)"), (1, 2, "y", "z", "from behind (y right)"),
             (0, 2, "x", "z", "side (from the left, nose left)"))
    colours = matplotlib.rcParams["axes.prop_cycle"].by_key()["color"]
    for k, mesh in enumerate(meshes):
        p = mesh.points / scale  # (chordwise + 1, spanwise + 1, 3)
        outline = np.concatenate([p[0], p[1:, -1], p[-1, ::-1], p[::-1, 0]])
        for ax, (i, j, *_rest) in zip(axes, views):
            ax.plot(outline[:, i], outline[:, j], "-", color=colours[k % len(colours)], lw=1.0,
                    label=mesh.name if ax is axes[0] else None)
            for s in range(p.shape[1]):
                ax.plot(p[:, s, i], p[:, s, j], "-", color=colours[k % len(colours)], lw=0.3, alpha=0.5)
    for body in ac.si.bodies:
        x = body.position[0] + np.linspace(0.0, body.length, 200)
        r = radius_along(body, x)
        for sign in ((1, -1) if body.symmetric else (1,)):
            y0, z0 = sign * body.position[1], body.position[2]
            for ax, (i, j, *_rest) in zip(axes, views):
                if (i, j) == (1, 2):  # front: the largest cross-section
                    t = np.linspace(0, 2 * np.pi, 60)
                    ax.plot((y0 + r.max() * np.cos(t)) / scale, (z0 + r.max() * np.sin(t)) / scale, "k-", lw=0.8)
                else:
                    centre = y0 if j == 1 else z0
                    ax.plot(x / scale, (centre + r) / scale, "k-", x / scale, (centre - r) / scale, "k-", lw=0.8)
    for ax, (_, _, a, b, name) in zip(axes, views):
        ax.set(xlabel=f"{a} ({length_unit})", ylabel=f"{b} ({length_unit})", title=name)
        ax.set_aspect("equal", adjustable="datalim")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7, loc="best")
    fig.suptitle(f"{ac.name}: geometry (lattice meshes and bodies)", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    return Path(path)
