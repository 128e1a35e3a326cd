"""VSPAERO's `.polar` (one row per condition) and `.lod` (spanwise loads) files, written from this
project's vortex lattice, and readers that parse them as OpenVSP does.

The layouts are those of OpenVSP 3.50.5's VSPAERO (vspaero.C writes the polar, VSP_SOLVER::
CalculateSpanWiseLoading the loads) and its reader (VSPAEROMgr::ReadPolarFile and ReadLoadFile, which
find the tables by their column counts, 48 and 62, and split tokens on blanks, ':', ',' and tabs):
- `.polar`: two title lines, the header `Beta Mach AoA Re/1e6 CLo CLi CLtot ...` and a row per condition.
  VSPAERO's parts are: `o` the viscous (profile) forces, `i` the surface integration, `w` the wake.
  Here `i` is the lattice's Kutta-Joukowski load on its bound vortices and trailing legs (its near
  field: CDi is the near-field induced drag), `w` the Trefftz plane (CDiw this project's CDi; CLiw and
  CSiw the Kutta-Joukowski load of each strip's circulation on its trailing-edge segment in the free
  stream), `o` the drag build-up (CDo = CD - CDi; CLo = CSo = 0 and no viscous moment). CF and CM
  in VSPAERO's geometry axes (x aft, y right, z up), moments about the reference point.
  StallFactor is 1: the lattice has no stall model (VSPAERO's value without its own).
- `.lod`: the case header of the `.stab` file, then one table per lifting surface ("vortex sheet", a
  symmetric surface's both halves), a row per strip: Xavg Yavg Zavg the strip's trailing-edge
  midpoint (VSPAERO's point), dSpan its y-z width, SoverB the fraction of the sheet's span up to its
  outer edge, Chord, dArea, V/Vref (1: no rotation rates in an analysis), the strip's coefficients on
  its own area (Cl, Cd, Cs in wind axes; Cx, Cy, Cz geometry axes; Cmx, Cmy, Cmz on area x chord,
  about the strip's quarter-chord point at its control station), inviscid only (the `o` columns 0:
  the build-up is not spread over strips), StallFact 1 and the rotor columns 0, as VSPAERO writes
  them for a surface that is not a rotor.
Numbers carry 10 decimals (VSPAERO writes 5 in the loads, 12 in the polar) so that files round-trip.
"""
from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np

from .jsonout import write_atomic
from .stab import _units, case_header

POLAR_COLUMNS = ("Beta Mach AoA Re/1e6 CLo CLi CLtot CDo CDi CDtot CSo CSi CStot L/D E CMox CMoy CMoz CMix CMiy CMiz "
                 "CMxtot CMytot CMztot CFox CFoy CFoz CFix CFiy CFiz CFxtot CFytot CFztot CLwtot CDwtot CSwtot CLiw "
                 "CDiw CSiw CFwxtot CFwytot CFwztot CFiwx CFiwy CFiwz LoDw Ew StallFactor").split()
LOAD_COLUMNS = ("Iter VortexSheet TrailVort Xavg Yavg Zavg dSpan SoverB Chord dArea V/Vref Cl Cd Cs Clo Cdo Cso Cli "
                "Cdi Csi Cx Cy Cz Cxo Cyo Czo Cxi Cyi Czi Cmx Cmy Cmz Cmxo Cmyo Cmzo Cmxi Cmyi Cmzi StallFact IsARotor "
                "Diameter roverR RPM Thrust Thrusto Thrusti Power Powero Poweri Moment Momento Momenti J CT CQ CP ETAP "
                "CT_h CQ_h CP_h FOM Angle").split()
_SEPARATORS = re.compile(r"[ :,\t\n]+")
NUMBER = "{:18.10f}"


def _wind_axes(alpha_deg: float, beta_deg: float):
    """Unit drag, side and lift directions in geometry axes (x aft, y right, z up), VSPAERO's
    CL = -CFx sin(a) + CFz cos(a), CD = (CFx cos(a) + CFz sin(a)) cos(b) - CFy sin(b), CS = ... sin(b) + CFy cos(b)."""
    from components.vlm.solver import freestream

    a, b = math.radians(alpha_deg), math.radians(beta_deg)
    drag = freestream(alpha_deg, beta_deg)  # along the free stream
    side = np.array([math.cos(a) * math.sin(b), math.cos(b), math.sin(a) * math.sin(b)])
    lift = np.array([-math.sin(a), 0.0, math.cos(a)])
    return drag, side, lift


def reference_reynolds(flight, reference) -> float:
    """VSPAERO's ReCref: the free stream's Reynolds number on the reference chord (SI in)."""
    return flight.speed * reference.chord / flight.kinematic_viscosity


def polar_row(an, reynolds: float) -> dict:
    """One `.polar` row of a lattice analysis (mdao.studies.analyze.Analysis) at the configuration's
    reference Reynolds number."""
    system, r, lat = an.system, an.result, an.system.lattice
    ref = system.reference
    c = r.coefficients
    cond = r.condition
    drag, side, lift = _wind_axes(cond.alpha, cond.beta)
    # surface integration: geometry-axis forces and moments from the body-axis ones (x forward, z down)
    cf_i = np.array([-c["CX"], c["CY"], -c["CZ"]])
    cm_i = np.array([-c["Cl"], c["Cm"], -c["Cn"]])
    # Trefftz plane: each strip's circulation on its trailing-edge segment, in the free stream
    gamma_strip = np.bincount(lat.strip, r.gamma, len(lat.strip_rep))
    te = lat.trailing_edge_nodes[lat.strip_rep]
    segment = lat.nodes[te[:, 1]] - lat.nodes[te[:, 0]]
    # rho V x Gamma dl, the free stream along the drag direction (rho = 1, V = 1: q = 1/2)
    f_wake = (np.cross(drag, segment) * gamma_strip[:, None]).sum(axis=0) / (0.5 * ref.area)
    cf_w = f_wake + c["CDi"] * drag
    cd_o = c["CD"] - c["CDi"]
    cdi_near = float(cf_i @ drag)
    cl_i, cs_i = float(cf_i @ lift), float(cf_i @ side)
    cl_w, cs_w = float(cf_w @ lift), float(cf_w @ side)
    ar = ref.span**2 / ref.area
    row = dict(Beta=cond.beta, Mach=r.mach, AoA=cond.alpha, **{"Re/1e6": reynolds / 1e6},
               CLo=0.0, CLi=cl_i, CLtot=cl_i, CDo=cd_o, CDi=cdi_near, CDtot=cd_o + cdi_near, CSo=0.0, CSi=cs_i,
               CStot=cs_i)
    row["L/D"] = cl_i / row["CDtot"] if row["CDtot"] else float("nan")
    row["E"] = cl_i**2 / (math.pi * ar * cdi_near) if cdi_near > 0 else float("nan")
    for k, axis in enumerate("xyz"):
        row[f"CMo{axis}"] = 0.0
        row[f"CMi{axis}"] = float(cm_i[k])
        row[f"CM{axis}tot"] = float(cm_i[k])
        row[f"CFo{axis}"] = 0.0
        row[f"CFi{axis}"] = float(cf_i[k])
        row[f"CF{axis}tot"] = float(cf_i[k])
    row.update(CLwtot=cl_w, CDwtot=cd_o + c["CDi"], CSwtot=cs_w, CLiw=cl_w, CDiw=c["CDi"], CSiw=cs_w)
    for k, axis in enumerate("xyz"):
        row[f"CFw{axis}tot"] = float(cf_w[k] + cd_o * drag[k])
        row[f"CFiw{axis}"] = float(cf_w[k])
    row["LoDw"] = cl_w / row["CDwtot"] if row["CDwtot"] else float("nan")
    row["Ew"] = cl_w**2 / (math.pi * ar * c["CDi"]) if c["CDi"] > 0 else float("nan")
    row["StallFactor"] = 1.0
    return row


def polar_text(ac, rows: list[dict]) -> str:
    """The `.polar` file of rows (polar_row), VSPAERO's title lines and header."""
    title = " " * 68 + "Surface Integration Forces and Moments -->" + " " * 100 + "Wake Induced Forces -->"
    parts = " " * 68 + "Surf-" * 10 + "Wake-" * 10
    lines = [title, parts, " ".join(f"{c:>18}" for c in POLAR_COLUMNS)]
    for row in rows:
        lines.append(" ".join(NUMBER.format(row[c]) for c in POLAR_COLUMNS))
    return "\n".join(lines) + "\n"


def read_polar(text: str) -> list[dict]:
    """The rows of a `.polar` text as OpenVSP reads them: the 48-token line whose first token is Beta,
    then every following 48-token line (column -> float)."""
    rows, columns = [], None
    for line in text.splitlines():
        tokens = [t for t in _SEPARATORS.split(line) if t]
        if len(tokens) != len(POLAR_COLUMNS):
            if columns is not None and rows:
                break
            continue
        if tokens[0] == "Beta":
            columns = tokens
            continue
        if columns is not None:
            rows.append({c: float(t) for c, t in zip(columns, tokens)})
    if columns is None:
        raise ValueError("no VSPAERO polar header (a 48-column line starting with Beta)")
    return rows


def lod_text(an) -> str:
    """The `.lod` file of a lattice analysis: the case header, then a table per surface."""
    system, r, lat = an.system, an.result, an.system.lattice
    ac, ref, cond = an.aircraft, system.reference, r.condition
    L = _units(ac)[0]
    drag, side, lift = _wind_axes(cond.alpha, cond.beta)
    force, moment = system.strip_loads(cond)  # rho = 1, V = 1: q = 1/2
    te = lat.trailing_edge_nodes[lat.strip_rep]
    te_mid = 0.5 * (lat.nodes[te[:, 0]] + lat.nodes[te[:, 1]])
    width, chord = lat.strip_width, lat.strip_chord
    area = width * chord
    lines = [f"# mdao analyze: {ac.name} ({ac.path}), vlm ({r.compressibility}); Lunit = {ac.config.units.length}; "
             "VSPAERO's geometry axes (x aft, y right, z up); strip moments about each strip's quarter-chord point", ""]
    lines += case_header(ac, ref, r.mach, cond.alpha, cond.beta, an.flight.density, an.flight.speed)
    lines += ["", ""]
    for k, name in enumerate(lat.surfaces):
        if lat.roles[k] == "body":
            continue
        strips = np.flatnonzero(lat.strip_surface == k)
        if not len(strips):
            continue
        total = float(np.sum(width[strips]))
        lines.append(f"# vortex sheet {k + 1}: {name}")
        lines.append(" ".join(f"{c:>18}" for c in LOAD_COLUMNS))
        s = 0.0
        for i, j in enumerate(strips, start=1):
            s += width[j]
            cf = force[j] / (0.5 * area[j])
            cm = moment[j] / (0.5 * area[j] * chord[j])
            values = [0, k + 1, i, *(te_mid[j] / L), width[j] / L, s / total, chord[j] / L, area[j] / L**2, 1.0,
                      cf @ lift, cf @ drag, cf @ side, 0.0, 0.0, 0.0, cf @ lift, cf @ drag, cf @ side,
                      *cf, 0.0, 0.0, 0.0, *cf, *cm, 0.0, 0.0, 0.0, *cm, 1.0, 0] + [0.0] * 22
            lines.append(" ".join(f"{int(v):>18d}" if idx in (0, 1, 2, 39) else NUMBER.format(float(v))
                                  for idx, v in enumerate(values)))
        lines += ["", "", "", ""]
    return "\n".join(lines) + "\n"


def read_lod(text: str) -> tuple[dict, list[list[dict]]]:
    """(case header name -> value, tables) of a `.lod` text, as OpenVSP reads it: the header after the
    asterisk line; each 62-token line that does not start with a digit begins a table, whose rows are
    the following 62-token lines."""
    from .stab import read_stab

    header = read_stab(text).header
    tables, columns = [], None
    for line in text.splitlines():
        tokens = [t for t in _SEPARATORS.split(line) if t]
        if len(tokens) != len(LOAD_COLUMNS):
            continue
        if not tokens[0][0].isdigit() and not tokens[0].startswith("-"):
            columns = tokens
            tables.append([])
            continue
        if columns is not None:
            tables[-1].append({c: float(t) for c, t in zip(columns, tokens)})
    if not tables:
        raise ValueError("no VSPAERO load table (a 62-column header line)")
    return header, tables


def write_vspaero(an, folder: Path, stem: str) -> list[Path]:
    """`<stem>.polar` and `<stem>.lod` of one lattice analysis, written whole."""
    from .jsonout import NonFiniteResult

    row = polar_row(an, reference_reynolds(an.flight, an.system.reference))
    bad = [k for k, v in row.items() if not math.isfinite(v) and k not in ("L/D", "E", "LoDw", "Ew")]
    if bad:
        raise NonFiniteResult(f"the polar row is not finite in {', '.join(bad)}")
    folder.mkdir(parents=True, exist_ok=True)
    paths = [folder / f"{stem}.polar", folder / f"{stem}.lod"]
    write_atomic(paths[0], polar_text(an.aircraft, [row]))
    write_atomic(paths[1], lod_text(an))
    return paths
