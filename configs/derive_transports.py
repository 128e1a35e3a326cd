"""Derive the four SUGAR-class transport configurations (cantilever, sbw, tbw, tbw2) from their sources.

Run `python configs/derive_transports.py` to print the derivation, `--write` to (re)write the four
aircraft.yaml files (refuses to overwrite a file that differs unless `--force` is given).

Sources (keys as in ../shared/reference/aircraft/SOURCES.md):
  [S0] the seed thesis (Sarode, Virginia Tech): wing span 169.62 ft, AR 18.11, area 1588.79 ft^2, root
       chord 11.16 ft, taper 0.354; TBW-II wing span 189.62 ft, area 1776.125 ft^2; strut span 104.85 ft,
       area 448.09 ft^2, chord 4.27 ft (TBW-II 116.93 ft, 499.64 ft^2); jury span 27 ft, area 72.23 ft^2
       (TBW-II 31.53 ft, 82.40 ft^2); VSPAERO Cref 9.5615 ft, Mach 0.70, V 787.73 ft/s, rho 0.0006 slug/ft^3.
  [S1] Georgia Tech ASDL OpenVSP/AVL TBW model (Sarojini et al. 2022), data/sarojini2022_gt_asdl: layout
       (root position, c/4 sweeps, dihedral, twist, strut root, jury station, tails, fuselage, gear pods).
  [S3] UCSD TTBW thesis code: mass, cg, inertia.

Derivation (no number here is fitted to an aerodynamic result):
  wing    The seed's root chord, taper and area admit one two-panel planform: constant chord 11.16 ft to
          s1, then linear to the tip chord 0.354 x 11.16 ft. s1 follows from the area. Spans are measured
          along the wing in the y-z plane, as OpenVSP does; with the GT dihedral (-1.5 deg) the projected
          semispan is cos(1.5 deg) of that. Sections sit at the GT model's y stations (root, 42.63, 49.26,
          59.76, 81.01, tip) with GT twist, GT airfoils and GT c/4 sweeps (11.51 deg inboard of the 49.26 ft
          kink, 14.06 deg outboard). TBW-II: every spanwise offset x 189.62/169.62, chords unchanged [S0 ratios].
  strut   Root at the GT gear-pod tip (55.573, 12.641, -4.200) ft [S1]. The tip lies on the wing at the GT
          chord fraction (x/c 0.23 [S1]) and at the wing station where the member's length in the y-z plane
          equals the seed's half span (52.425 ft; TBW-II 58.465 ft). Chord = seed area / seed span.
  jury    Lower end at the strut's mid-length (GT: jury at 0.50 of the strut's lateral length, x/c 0.52 of
          the strut [S1]); upper end on the wing at the GT x/c (0.44 [S1]), at the station where the member
          length equals the seed's half span (13.5 ft; TBW-II 15.765 ft). The wing-strut gap is at most
          10.8 ft inboard of the strut tip, so a jury of the seed's length cannot be vertical: it leans
          outboard. Chord = seed area / seed span (2.675 ft; the seed's quoted 2.61 ft is 2.4 % off that).
  tails   GT T-tail and fin sections as given [S1] (AVL inches / 12).
  bodies  GT fuselage (124.75 ft, ellipse 12.39 x 13.875 ft -> equal-area circle 13.11 ft, constant
          section x/L 0.17-0.684) [S1]; gear pods: estimate, one body of revolution per side enclosing the
          GT gear-pod strut root.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np
from scipy.optimize import brentq

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from components.geometry.surface import point_on_surface  # noqa: E402

HERE = Path(__file__).resolve().parent

DIHEDRAL = 1.5  # deg, anhedral of the GT wing [S1 tbw.vsp3]
ROOT_LE = np.array([47.231, 0.0, 6.938])  # ft [S1 Tbw.avl / tbw.vsp3 XForm]
GT_Y = np.array([0.0, 42.631, 49.263, 59.762, 81.012])  # ft, GT section stations before the tip [S1 Tbw.avl]
GT_TWIST = np.array([2.000, 1.000, 0.844, 0.726, 0.214, 0.000])  # deg [S1 Tbw.avl Ainc]
KINK_Y = 49.263  # ft, sweep change [S1]
SWEEP_C4_IN, SWEEP_C4_OUT = 11.5119, 14.0576  # deg [S1 tbw.vsp3]
STRUT_ROOT = np.array([55.573, 12.641, -4.200])  # ft [S1 Tbw.avl, gear-pod tip]
STRUT_XC_ON_WING = 0.23  # [S1]: strut tip LE x 59.474 ft vs wing LE 57.27 ft, chord 9.55 ft at y 47.86 ft
JURY_ETA_ON_STRUT, JURY_XC_ON_STRUT, JURY_XC_ON_WING = 0.50, 0.52, 0.44  # [S1] jury at y 30.25 ft


def seed_wing(span: float, area: float, root_chord: float, taper: float, y_scale: float):
    """Sections (s, chord) of the two-panel seed planform; s is the y-z arclength from the root."""
    half = span / 2
    tip = taper * root_chord
    s1 = (area / 2 - (root_chord + tip) / 2 * half) / (root_chord - (root_chord + tip) / 2)
    cos_d = np.cos(np.radians(DIHEDRAL))
    s_sections = np.concatenate([GT_Y * y_scale / cos_d, [half]])
    s_sections[1] = s1  # the GT chord break (42.63 ft) and the seed's s1 agree within 0.03 ft
    chord = np.where(s_sections <= s1, root_chord, root_chord + (tip - root_chord) * (s_sections - s1) / (half - s1))
    return s_sections, chord, s1


def wing_le(s, chord, y_scale: float):
    cos_d, sin_d = np.cos(np.radians(DIHEDRAL)), np.sin(np.radians(DIHEDRAL))
    s_kink = KINK_Y * y_scale / cos_d
    x_c4_root = ROOT_LE[0] + 0.25 * chord[0]
    x_c4 = x_c4_root + np.tan(np.radians(SWEEP_C4_IN)) * np.minimum(s, s_kink) \
        + np.tan(np.radians(SWEEP_C4_OUT)) * np.maximum(s - s_kink, 0.0)
    return np.column_stack([x_c4 - 0.25 * chord, s * cos_d, ROOT_LE[2] - s * sin_d])


def solve_station(host_le, host_chord, xc, start, length):
    """Host eta, outboard of `start`, at which the point (eta, xc) is `length` from `start` in the y-z plane."""
    def gap(eta):
        p = point_on_surface(host_le, host_chord, eta, xc)
        return np.hypot(p[1] - start[1], p[2] - start[2]) - length
    eta = brentq(gap, max(start[1], 0.0) / host_le[-1, 1], 1.0, xtol=1e-12)
    return eta, point_on_surface(host_le, host_chord, eta, xc)


CASES = {
    "cantilever": dict(title="Cantilever transport: the SBW wing without strut [S0 'otherwise as SBW']",
                       stretch=False, strut=False, jury=False),
    "sbw": dict(title="Strut-braced wing (SBW): the TBW-I without jury [S0]", stretch=False, strut=True, jury=False),
    "tbw": dict(title="Truss-braced wing TBW-I: wing, strut and one jury per side [S0, S1]", stretch=False, strut=True, jury=True),
    "tbw2": dict(title="Truss-braced wing TBW-II: the TBW-I stretched in span at unchanged chords [S0]",
                 stretch=True, strut=True, jury=True),
}


def f(v, n=4):
    return f"{v:.{n}f}".rstrip("0").rstrip(".") if abs(v) > 1e-12 else "0.0"


def vec(v):
    return "[" + ", ".join(f(x) for x in v) + "]"


def derive(case: str) -> tuple[str, dict]:
    c = CASES[case]
    span, area = (189.62, 1776.125) if c["stretch"] else (169.62, 1588.79)
    span_src = "[S0] TBW-II wing" if c["stretch"] else "[S0] wing"
    y_scale = 189.62 / 169.62 if c["stretch"] else 1.0
    s, chord, s1 = seed_wing(span, area, 11.16, 0.354, y_scale)
    le = wing_le(s, chord, y_scale)
    facts = {"s1": s1, "wing_le": le, "wing_chord": chord}
    L = []
    w = L.append
    w(f"# {c['title']}")
    w("# Generated by configs/derive_transports.py, whose docstring gives the whole derivation; every number")
    w("# carries its source: [S0] seed thesis (Sarode, VT), [S1] GT ASDL OpenVSP/AVL TBW model, [S3] UCSD TTBW")
    w("# mass model (keys of ../shared/reference/aircraft/SOURCES.md), 'derived:' arithmetic on those, 'estimate:'.")
    w(f"name: {case}")
    w("units: {length: ft, mass: slug}")
    w("reference:")
    w(f"  area: {f(area, 3)}        # {span_src} area")
    w("  chord: 9.5615        # [S0] VSPAERO Cref (the derived planform's MAC is reported by `mdao check`)")
    w(f"  span: {f(span, 2)}          # {span_src} span")
    w("  cg: [58.595, 0.0, 5.715]  # [S3] full-aircraft cg (34.4 % of the GT MAC)")
    w("surfaces:")
    w("  - name: wing")
    w("    role: wing")
    w("    symmetric: true")
    w("    sections:   # x from GT root LE and c/4 sweeps, y/z from the -1.5 deg dihedral, chords from the seed planform")
    labels = ["root", "seed chord break (derived from seed area)", "GT sweep kink", "GT aileron start",
              "GT aileron end", "tip"]
    for k in range(len(s)):
        w(f"      - {{le: {vec(le[k])}, chord: {f(chord[k])}, twist: {f(GT_TWIST[k], 3)}, "
          f"airfoil: ../airfoils/gt_tbw/wing_section_{k}.dat}}  # {labels[k]}; twist [S1]")
    w("    panels: {chordwise: 8, spanwise: 40, spacing: cosine}  # estimate: mesh study in the VLM tests")
    eta_a0 = s[3] / s[-1]
    eta_a1 = s[4] / s[-1]
    w(f"    controls:\n      - {{name: aileron, eta: [{f(eta_a0)}, {f(eta_a1)}], hinge: 0.75, gain: 1.0, sign_dup: -1}}"
      "  # [S1] aileron y 59.76-81.01 ft, hinge 0.75c (0.70c outboard)")
    strut_le = None
    if c["strut"]:
        length = (116.93 if c["stretch"] else 104.85) / 2
        strut_area = 499.64 if c["stretch"] else 448.09
        strut_chord = strut_area / (2 * length)
        eta_s, tip = solve_station(le, chord, STRUT_XC_ON_WING, STRUT_ROOT, length)
        strut_le = np.array([STRUT_ROOT, tip])
        facts.update(strut_eta=eta_s, strut_tip=tip)
        src = "[S0] TBW-II strut" if c["stretch"] else "[S0] strut"
        w("  - name: strut")
        w("    role: strut")
        w("    symmetric: true")
        w("    sections:")
        w(f"      - {{le: {vec(STRUT_ROOT)}, chord: {f(strut_chord)}, twist: 0.0, airfoil: ../airfoils/gt_tbw/strut_section_0.dat}}"
          f"  # [S1] gear-pod tip; chord = {src} area / span")
        w(f"      - {{le: {vec(tip)}, chord: {f(strut_chord)}, twist: 0.0, airfoil: ../airfoils/gt_tbw/strut_section_0.dat}}"
          f"  # derived: on the wing, y-z length = {src} span / 2 = {f(length, 3)} ft")
        w("    panels: {chordwise: 4, spanwise: 16, spacing: cosine}  # cosine: strips clustered at both junctions (VLM junction rule)")
        w("    attach:")
        w(f"      - {{end: tip, surface: wing, eta: {f(eta_s, 5)}, xc: {STRUT_XC_ON_WING}}}  # derived (see docstring), x/c [S1]")
    if c["jury"]:
        length = (31.53 if c["stretch"] else 27.0) / 2
        jury_chord = (82.40 if c["stretch"] else 72.23) / (2 * length)
        strut_chord_arr = np.full(2, strut_chord)
        lower = point_on_surface(strut_le, strut_chord_arr, JURY_ETA_ON_STRUT, JURY_XC_ON_STRUT)
        eta_j, upper = solve_station(le, chord, JURY_XC_ON_WING, lower, length)
        facts.update(jury_eta=eta_j, jury_lower=lower, jury_upper=upper)
        src = "[S0] TBW-II jury" if c["stretch"] else "[S0] jury"
        w("  - name: jury")
        w("    role: jury")
        w("    symmetric: true")
        w("    sections:")
        w(f"      - {{le: {vec(lower)}, chord: {f(jury_chord)}, twist: 0.0, airfoil: ../airfoils/gt_tbw/jury_section_0.dat}}"
          f"  # derived: strut mid-length [S1 station]; chord = {src} area / span")
        w(f"      - {{le: {vec(upper)}, chord: {f(jury_chord)}, twist: 0.0, airfoil: ../airfoils/gt_tbw/jury_section_0.dat}}"
          f"  # derived: on the wing, length = {src} span / 2 = {f(length, 3)} ft")
        w("    panels: {chordwise: 4, spanwise: 6, spacing: cosine}  # cosine: strips clustered at both junctions (VLM junction rule)")
        w("    attach:")
        w(f"      - {{end: root, surface: strut, eta: {JURY_ETA_ON_STRUT}, xc: {JURY_XC_ON_STRUT}}}  # [S1] jury station on the strut")
        w(f"      - {{end: tip, surface: wing, eta: {f(eta_j, 5)}, xc: {JURY_XC_ON_WING}}}  # derived: seed length; x/c [S1]")
    w("  - name: htail   # [S1] T-tail, Tbw.avl 'Htail' sections (in / 12)")
    w("    role: htail")
    w("    symmetric: true")
    w("    sections:")
    w("      - {le: [122.9048, 0.0, 20.0], chord: 11.4033, twist: 0.0, airfoil: naca0009}     # [S1]; t/c 0.09 4-series [S1]")
    w("      - {le: [123.8145, 1.9217, 19.8993], chord: 10.6620, twist: 0.0, airfoil: naca0009}  # [S1]")
    w("      - {le: [131.8203, 18.8323, 19.0130], chord: 4.1394, twist: 0.0, airfoil: naca0009}  # [S1]")
    w("      - {le: [132.0023, 19.2167, 18.9929], chord: 3.9912, twist: 0.0, airfoil: naca0009}  # [S1] tip")
    w("    panels: {chordwise: 6, spanwise: 12, spacing: cosine}  # estimate")
    w("    controls:\n      - {name: elevator, eta: [0.1, 1.0], hinge: 0.7, gain: 1.0, sign_dup: 1}"
      "  # [S1] elevator from the 2nd section (y 1.92 ft = eta 0.1), hinge 0.7c")
    w("  - name: vtail   # [S1] Tbw.avl 'Vtail' sections (in / 12)")
    w("    role: vtail")
    w("    symmetric: false")
    w("    sections:")
    w("      - {le: [105.3427, 0.0, 3.5], chord: 17.2537, twist: 0.0, airfoil: naca0010}   # [S1]; t/c 0.10 [S1]")
    w("      - {le: [106.9321, 0.0, 5.3284], chord: 17.2537, twist: 0.0, airfoil: naca0010}  # [S1] fuselage crown")
    w("      - {le: [120.3411, 0.0, 20.7537], chord: 17.2537, twist: 0.0, airfoil: naca0010}  # [S1] tip under the T-tail")
    w("    panels: {chordwise: 6, spanwise: 10, spacing: cosine}  # estimate")
    w("    controls:\n      - {name: rudder, eta: [0.1, 0.95], hinge: 0.7, gain: 1.0, sign_dup: 1}"
      "  # estimate: the GT model has no rudder; typical transport rudder")
    w("bodies:")
    w("  - {name: fuselage, role: fuselage, length: 124.75, max_diameter: 13.112, nose_length: 21.2, tail_length: 39.4,"
      " position: [0.0, 0.0, 0.0], symmetric: false}")
    w("    # [S1] length 124.75; diameter derived: equal-area circle of the 12.39 x 13.875 ft ellipse;")
    w("    # nose/tail derived from the constant-section x/L 0.17-0.684 [S1]")
    w("  - {name: gear_pod, role: pod, length: 28.0, max_diameter: 5.3, nose_length: 7.0, tail_length: 10.0,"
      " position: [42.0, 9.991, -4.2], symmetric: true}")
    w("    # estimate: one body per side in the GT gear-pod plan (x 35.8-72 ft, z -5.25 ft [S1]); axis at")
    w("    # y = 12.641 - 5.3/2 so the strut root [S1] lies on its surface")
    w("mass:")
    w("  mass: 4662.15      # [S1]/[S3] MTOW 150,000 lbm / 32.174")
    w("  cg: [58.595, 0.0, 5.715]   # [S3]")
    w("  inertia: {Ixx: 1097875.0, Iyy: 2289963.0, Izz: 3348906.0, Ixz: 191138.0}  # [S3] kg m^2 / 1.35582")
    w("flight:")
    w("  mach: 0.70         # [S0] VSPAERO setup")
    w("  speed: 787.73      # [S0] ft/s")
    w("  density: 0.0006    # [S0] slug/ft^3")
    w("  alpha: 2.5         # [S0] lift-curve-slope condition")
    w("  beta: 0.0")
    w("fidelity:")
    w("  aero: {method: vlm, compressibility: pg, bodies: plates}")
    w("  airfoil: {method: table}")
    return "\n".join(L) + "\n", facts


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--write", action="store_true", help="write configs/<case>/aircraft.yaml")
    parser.add_argument("--force", action="store_true", help="overwrite files that differ")
    args = parser.parse_args(argv)
    for case in CASES:
        text, facts = derive(case)
        print(f"{case}: seed chord break s1 = {facts['s1']:.3f} ft", end="")
        if "strut_eta" in facts:
            print(f"; strut tip eta {facts['strut_eta']:.4f} at {np.round(facts['strut_tip'], 3)}", end="")
        if "jury_eta" in facts:
            print(f"; jury {np.round(facts['jury_lower'], 3)} -> {np.round(facts['jury_upper'], 3)} (eta {facts['jury_eta']:.4f})", end="")
        print()
        if args.write:
            path = HERE / case / "aircraft.yaml"
            if path.exists() and path.read_text() != text and not args.force:
                print(f"  {path} differs from the derivation; not overwritten (use --force)")
                continue
            path.parent.mkdir(exist_ok=True)
            path.write_text(text)


if __name__ == "__main__":
    main()
