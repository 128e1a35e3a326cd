"""OpenVSP models (`.vsp3`, OpenVSP's XML) as this project's aircraft configuration.

What is read, and by which of OpenVSP's rules (its Vehicle file as OpenVSP 3.x writes it):
- every `Geom` of type Wing: its XSecs after the first are segments, each with `Span` (in the segment's
  own plane), `Root_Chord`, `Tip_Chord`, `Sweep` at `Sweep_Location` (x/c), `Dihedral` (absolute, or
  added up when `RelativeDihedralFlag` is 1) and `Twist` (the segment's outer section; the first XSec's
  for the root; added up with `RelativeTwistFlag`). The leading edge of a segment's tip is at
  x_root + span tan(sweep) + loc (c_root - c_tip), y and z moved by span along the dihedral; the
  component's `XForm` (location, rotations about x, y, z in that order, scale) places it; `Sym` with
  the XZ plane makes it symmetric. The twist's pivot (`Twist_Location`) moves the section's leading edge as
  the rotation about it does;
- section shapes: `FOUR_SERIES` (camber, its position, thickness: a NACA designation when whole percent,
  else coordinates), `SIX_SERIES` (written as a 4-digit thickness form of its t/c: noted),
  `CST_AIRFOIL` (Kulfan's class-shape transformation, class exponents 0.5 and 1, the upper and lower
  Bernstein coefficients at their degrees) and `FILE_AIRFOIL` (the points OpenVSP keeps in the model,
  the thickness scaled to ThickChord as OpenVSP does), written as coordinate files;
- `Fuselage` and `Pod` components as bodies of revolution: the length, the largest section (a circle of
  equal area), the nose and tail as the runs before and after the largest sections, and the axis height
  of those sections;
- struts and juries (by name) are members whose ends attach to the surface their end lies on, within
  the attachment tolerance; other ends are declared free, and each is noted.
Any other component type is noted and left out.
"""
from __future__ import annotations

import math
from math import comb
from pathlib import Path

import numpy as np

from components.files import read_text

from .avl_geometry import Converted, _attach_members, _body_yaml, _g, _role, _surface_yaml, safe_name

CURVE_FOUR_SERIES, CURVE_SIX_SERIES, CURVE_FILE, CURVE_CST = 7, 8, 12, 13
CURVE_POINT, CURVE_CIRCLE, CURVE_ELLIPSE, CURVE_SUPER_ELLIPSE = 0, 1, 2, 3
PARM_MAX = 1e5  # lengths and angles past this are no aircraft (the configuration schema's length range)
MAX_CST_DEGREE = 20  # OpenVSP's MAX_CST_DEG is 20


class Vsp3FormatError(ValueError):
    """A .vsp3 file that is not an OpenVSP model this reader understands: names the file and the element."""


def read_vsp3(path: str | Path):
    """The parsed XML root of an OpenVSP file; Vsp3FormatError for anything that is not one."""
    import xml.etree.ElementTree as ET

    path = Path(path)
    text = read_text(path, "OpenVSP file", limit=50 * 1024 * 1024)
    if "<!ENTITY" in text or "<!DOCTYPE" in text:
        raise Vsp3FormatError(f"{path}: declares a DOCTYPE or ENTITY: not an OpenVSP file (refused unread)")
    try:
        root = ET.fromstring(text)
    except ET.ParseError as exc:
        line, column = exc.position
        raise Vsp3FormatError(f"{path}: line {line}, column {column}: not well-formed XML "
                              f"({str(exc).split(':')[0]})") from None
    if root.tag != "Vsp_Geometry" or root.find("Vehicle") is None:
        raise Vsp3FormatError(f"{path}: the root element is <{root.tag}>, not OpenVSP's <Vsp_Geometry> with a <Vehicle>")
    root.attrib["_path"] = str(path)
    return root


def _parms(element) -> dict[str, float]:
    out = {}
    if element is None:
        return out
    for p in element:
        value = p.get("Value")
        if value is not None:
            try:
                number = float(value)
            except ValueError:
                continue
            if math.isfinite(number):  # a value that is not a finite number counts as missing
                out[p.tag] = number
    return out


def _need(parms: dict, key: str, where: str, path, low: float = -PARM_MAX, high: float = PARM_MAX,
          positive: bool = False) -> float:
    """A parameter that must be there, a finite number within [low, high] (and > 0 with positive)."""
    if key not in parms:
        raise Vsp3FormatError(f"{path}: {where}: the parameter {key} is missing or not a number")
    value = parms[key]
    if not low <= value <= high or (positive and value <= 0):
        raise Vsp3FormatError(f"{path}: {where}: {key} = {value:g} is outside {'(0' if positive else f'[{low:g}'}, {high:g}]")
    return value


def _rotation(xform: dict) -> np.ndarray:
    """OpenVSP's component rotation: about x, then y, then z (degrees)."""
    rx, ry, rz = (math.radians(xform.get(k, 0.0)) for k in ("X_Rotation", "Y_Rotation", "Z_Rotation"))
    Rx = np.array([[1, 0, 0], [0, math.cos(rx), -math.sin(rx)], [0, math.sin(rx), math.cos(rx)]])
    Ry = np.array([[math.cos(ry), 0, math.sin(ry)], [0, 1, 0], [-math.sin(ry), 0, math.cos(ry)]])
    Rz = np.array([[math.cos(rz), -math.sin(rz), 0], [math.sin(rz), math.cos(rz), 0], [0, 0, 1]])
    return Rz @ Ry @ Rx


def cst_coordinates(upper: list[float], lower: list[float], n: int = 81) -> tuple[np.ndarray, np.ndarray]:
    """Selig-ordered (x, y) of a CST airfoil (Kulfan): y = sqrt(x) (1 - x) sum A_i C(N, i) x^i (1 - x)^(N - i),
    the upper and lower surfaces with their own coefficients and degrees N = len - 1; sharp trailing edge."""
    beta = np.linspace(0.0, np.pi, n)
    x = 0.5 * (1 - np.cos(beta))

    def surface(coeffs):
        N = len(coeffs) - 1
        shape = sum(a * comb(N, i) * x**i * (1 - x) ** (N - i) for i, a in enumerate(coeffs))
        return np.sqrt(x) * (1 - x) * shape

    yu, yl = surface(upper), surface(lower)
    return np.concatenate([x[::-1], x[1:]]), np.concatenate([yu[::-1], yl[1:]])


def _points(text: str | None, what: str, where: str, path) -> np.ndarray:
    """OpenVSP's vector of vec3d: comma-separated x, y, z triples (XmlUtil::ExtractVectorVec3dNode)."""
    try:
        values = np.array([float(v) for v in (text or "").replace("\n", ",").split(",") if v.strip()])
    except ValueError:
        raise Vsp3FormatError(f"{path}: {where}: FileAirfoil {what} holds something that is not a number") from None
    if len(values) < 9 or len(values) % 3 or not np.all(np.isfinite(values)) or np.any(np.abs(values) > 10):
        raise Vsp3FormatError(f"{path}: {where}: FileAirfoil {what}: fewer than 3 finite x, y, z points")
    return values.reshape(-1, 3)


def _file_airfoil(curve, where: str, path, p: dict) -> tuple[np.ndarray, np.ndarray]:
    """A FILE_AIRFOIL curve's Selig-ordered (x, y): the points OpenVSP keeps in the model (upper and lower,
    leading edge to trailing edge), with the thickness about the camber line scaled to ThickChord as
    OpenVSP composes it (FileAirfoil::UpdateCurve: camber + t/c / base t/c x half-thickness)."""
    upper = _points(curve.findtext("FileAirfoil/UpperPnts"), "UpperPnts", where, path)
    lower = _points(curve.findtext("FileAirfoil/LowerPnts"), "LowerPnts", where, path)
    xu, yu = upper[np.argsort(upper[:, 0]), 0], upper[np.argsort(upper[:, 0]), 1]
    xl, yl = lower[np.argsort(lower[:, 0]), 0], lower[np.argsort(lower[:, 0]), 1]
    x = np.unique(np.concatenate([xu, xl]))
    top, bottom = np.interp(x, xu, yu), np.interp(x, xl, yl)
    camber, half = 0.5 * (top + bottom), 0.5 * (top - bottom)
    base = float(np.max(top - bottom))
    if not base > 0:
        raise Vsp3FormatError(f"{path}: {where}: FileAirfoil points enclose no thickness")
    ratio = _need(p, "ThickChord", where, path, 0.0, 0.5, positive=True) / base if "ThickChord" in p else 1.0
    top, bottom = camber + ratio * half, camber - ratio * half
    return np.concatenate([x[::-1], x[1:]]), np.concatenate([top[::-1], bottom[1:]])


def _section_shape(xsec, name: str, k: int, path, notes, files) -> str:
    """The airfoil spec of a wing XSec's curve; writes coordinate files into files."""
    from components.geometry.airfoils import four_digit

    curve = xsec.find("XSec/XSecCurve")
    kind = curve.find("XSecCurve/Type") if curve is not None else None
    if kind is None or not (kind.text or "").strip().lstrip("-").isdigit():
        raise Vsp3FormatError(f"{path}: {name} XSec {k}: no XSecCurve/Type element")
    kind = int(kind.text)
    p = {}
    for group in curve.find("ParmContainer") if curve.find("ParmContainer") is not None else []:
        p.update(_parms(group))  # XSecCurve, UpperCoeff, LowerCoeff, ...
    where = f"{name} XSec {k}"
    if kind in (CURVE_FOUR_SERIES, CURVE_SIX_SERIES):
        t = _need(p, "ThickChord", where, path, 0.0, 0.5, positive=True)
        m = p.get("Camber", 0.0) if kind == CURVE_FOUR_SERIES else 0.0
        loc = p.get("CamberLoc", 0.4)
        if kind == CURVE_SIX_SERIES:
            if p.get("IdealCl", 0.0) != 0.0:
                notes.append(f"{path.name}: {where}: a NACA 6-series of ideal cl {p['IdealCl']:g}: written as a symmetric "
                             f"4-digit thickness form of t/c {t:.4g} (its camber is not carried)")
            else:
                notes.append(f"{path.name}: {where}: a symmetric NACA 6-series: written as the 4-digit thickness form of t/c {t:.4g}")
        digits = (round(m * 100), round(loc * 10), round(t * 100))
        if (abs(m * 100 - digits[0]) < 1e-6 and abs(t * 100 - digits[2]) < 1e-6 and (m == 0 or abs(loc * 10 - digits[1]) < 1e-6)
                and digits[2] > 0):
            return f"naca{digits[0]}{digits[1] if m else 0}{digits[2]:02d}"
        shape = four_digit(m, loc if m else 0.0, t)
        target = f"airfoils/{name}_section_{k}.dat"
        files[target] = f"{name} XSec {k}: {shape.name}\n" + "\n".join(f"{x:.8f} {y:.8f}" for x, y in zip(shape.x, shape.y)) + "\n"
        return target
    if kind == CURVE_CST:
        up = int(_need(p, "UpDegree", where, path, 1, MAX_CST_DEGREE))
        low = int(_need(p, "LowDegree", where, path, 1, MAX_CST_DEGREE))
        upper = [_need(p, f"Au_{i}", where, path, -10.0, 10.0) for i in range(up + 1)]
        lower = [_need(p, f"Al_{i}", where, path, -10.0, 10.0) for i in range(low + 1)]
        if len(upper) < 2 or len(lower) < 2:
            raise Vsp3FormatError(f"{path}: {where}: a CST airfoil without its Au_/Al_ coefficients")
        x, y = cst_coordinates(upper, lower)
        if p.get("TE_Close_Thick_Chord", 0.0) > 0:
            notes.append(f"{path.name}: {where}: CST trailing-edge closure {p['TE_Close_Thick_Chord']:.3g} c is not carried "
                         "(a sharp trailing edge)")
        target = f"airfoils/{name}_section_{k}.dat"
        files[target] = f"{name} XSec {k}: CST, upper {len(upper) - 1}, lower {len(lower) - 1} degrees\n" + "\n".join(
            f"{a:.8f} {b:.8f}" for a, b in zip(x, y)) + "\n"
        return target
    if kind == CURVE_FILE:
        x, y = _file_airfoil(curve, where, path, p)
        target = f"airfoils/{name}_section_{k}.dat"
        label = (curve.findtext("FileAirfoil/AirfoilName") or "file airfoil").strip()[:60]
        files[target] = f"{name} XSec {k}: {label}\n" + "\n".join(f"{a:.8f} {b:.8f}" for a, b in zip(x, y)) + "\n"
        return target
    notes.append(f"{path.name}: {where}: section curve type {kind} is not read: a NACA 0012 stands in for it")
    return "naca0012"


def _wing(geom, name: str, path, notes, files) -> dict:
    pc = geom.find("ParmContainer")
    xform, sym, flags = _parms(pc.find("XForm")), _parms(pc.find("Sym")), _parms(pc.find("WingGeom"))
    xsecs = geom.findall("WingGeom/XSecSurf/XSec")
    if len(xsecs) < 2:
        raise Vsp3FormatError(f"{path}: Wing '{name}': {len(xsecs)} XSec(s); a wing needs a root and a segment")
    segs = [_parms(x.find("ParmContainer/XSec")) for x in xsecs]
    root_chord = _need(segs[1], "Root_Chord", f"Wing '{name}' XSec 1", path, 0.0, PARM_MAX, positive=True)
    le = [np.zeros(3)]
    chords = [root_chord]
    twists = [segs[0].get("Twist", 0.0)]
    twist_locs = [segs[0].get("Twist_Location", 0.25)]
    dihedral = 0.0
    for k in range(1, len(segs)):
        s, where = segs[k], f"Wing '{name}' XSec {k}"
        span, c_root, c_tip = (_need(s, key, where, path, 0.0, PARM_MAX, positive=True)
                               for key in ("Span", "Root_Chord", "Tip_Chord"))
        sweep = math.radians(_need(s, "Sweep", where, path, -89.0, 89.0))
        loc = _need(s, "Sweep_Location", where, path, 0.0, 1.0) if "Sweep_Location" in s else 0.0
        d = _need(s, "Dihedral", where, path, -360.0, 360.0) if "Dihedral" in s else 0.0
        dihedral = dihedral + d if flags.get("RelativeDihedralFlag", 0.0) else d
        base = le[-1]
        tip = base + np.array([span * math.tan(sweep) + loc * (c_root - c_tip), span * math.cos(math.radians(dihedral)),
                               span * math.sin(math.radians(dihedral))])
        le.append(tip)
        chords.append(c_tip)
        t = _need(s, "Twist", where, path, -90.0, 90.0) if "Twist" in s else 0.0
        twists.append(twists[-1] + t if flags.get("RelativeTwistFlag", 0.0) else t)
        twist_locs.append(s.get("Twist_Location", 0.0))
    le, chords, twists = np.array(le), np.array(chords), np.array(twists)
    # the twist pivots about x/c = Twist_Location: the leading edge moves with it (nose up: LE up and aft)
    th = np.radians(twists)
    le[:, 0] += np.array(twist_locs) * chords * (1 - np.cos(th))
    le[:, 2] += np.array(twist_locs) * chords * np.sin(th)
    scale = _need(xform, "Scale", f"Wing '{name}' XForm", path, 0.0, 1e3, positive=True) if "Scale" in xform else 1.0
    origin = np.array([_need(xform, k, f"Wing '{name}' XForm", path) if k in xform else 0.0
                       for k in ("X_Location", "Y_Location", "Z_Location")])
    R = _rotation(xform)
    le = origin + (R @ (le * scale).T).T
    chords = chords * scale
    airfoils = [_section_shape(x, safe_name(name, set()), k, path, notes, files) for k, x in enumerate(xsecs)]
    symmetric = int(sym.get("Sym_Planar_Flag", 0)) & 2 == 2  # OpenVSP's SYM_XZ bit
    if symmetric and np.any(le[:, 1] < -1e-9 * max(1.0, float(np.ptp(le[:, 1])))):
        notes.append(f"{path.name}: Wing '{name}': mirrored about y = 0 while reaching below it: written as two halves")
        symmetric = False
    return dict(name=name, le=le, chord=chords, twist=twists, airfoils=airfoils, symmetric=symmetric, xsecs=len(xsecs))


def _body(geom, name: str, kind: str, path, notes) -> dict | None:
    pc = geom.find("ParmContainer")
    xform = _parms(pc.find("XForm"))
    design = _parms(pc.find("Design"))
    origin = np.array([_need(xform, k, f"{kind} '{name}' XForm", path) if k in xform else 0.0
                       for k in ("X_Location", "Y_Location", "Z_Location")])
    if kind == "Pod":
        length = _need(design, "Length", f"Pod '{name}'", path, 0.0, PARM_MAX, positive=True)
        fine = _need(design, "FineRatio", f"Pod '{name}'", path, 0.0, 1e3, positive=True)
        return dict(name=name, length=length, diameter=length / fine, nose=0.5 * length, tail=0.5 * length,
                    position=origin.tolist(), note=f"Pod '{name}': length {length:.5g}, fineness {fine:.4g}; taken as two cones")
    length = _need(design, "Length", f"Fuselage '{name}'", path, 0.0, PARM_MAX, positive=True)
    xs, radii, zs = [], [], []
    for k, x in enumerate(geom.findall("FuselageGeom/XSecSurf/XSec")):
        loc = _parms(x.find("ParmContainer/XSec"))
        curve = x.find("XSec/XSecCurve")
        kind_el = curve.find("XSecCurve/Type") if curve is not None else None
        ctype = int(kind_el.text) if kind_el is not None and (kind_el.text or "").strip().isdigit() else None
        p = _parms(curve.find("ParmContainer/XSecCurve")) if curve is not None else {}
        if ctype == CURVE_POINT:
            r = 0.0
        elif ctype == CURVE_CIRCLE:
            r = 0.5 * _need(p, "Circle_Diameter", f"Fuselage '{name}' XSec {k}", path, 0.0, PARM_MAX)
        elif ctype in (CURVE_ELLIPSE, CURVE_SUPER_ELLIPSE):
            h = p.get("Ellipse_Height", p.get("Super_Height"))
            w = p.get("Ellipse_Width", p.get("Super_Width"))
            if h is None or w is None or not (0 <= h <= PARM_MAX and 0 <= w <= PARM_MAX):
                raise Vsp3FormatError(f"{path}: Fuselage '{name}' XSec {k}: an ellipse without a height and width in "
                                      f"[0, {PARM_MAX:g}]")
            r = 0.5 * math.sqrt(h * w)  # the circle of equal area
        else:
            h, w = p.get("Height"), p.get("Width")
            if h is None or w is None or not (0 <= h <= PARM_MAX and 0 <= w <= PARM_MAX):
                notes.append(f"{path.name}: Fuselage '{name}' XSec {k}: curve type {ctype} not read: skipped")
                continue
            r = 0.5 * math.sqrt(h * w)
            notes.append(f"{path.name}: Fuselage '{name}' XSec {k}: curve type {ctype} taken as the circle of its height x width")
        where = f"Fuselage '{name}' XSec {k}"
        xs.append((_need(loc, "XLocPercent", where, path, 0.0, 1.0) if "XLocPercent" in loc else 0.0) * length)
        zs.append((_need(loc, "ZLocPercent", where, path, -10.0, 10.0) if "ZLocPercent" in loc else 0.0) * length)
        radii.append(r)
    if len(xs) < 2 or max(radii) <= 0 or xs[-1] <= xs[0]:
        raise Vsp3FormatError(f"{path}: Fuselage '{name}': fewer than 2 readable XSecs, or no length or width")
    radii = np.array(radii)
    full = np.flatnonzero(radii >= radii.max() * (1 - 1e-3))  # sections within 0.1 % of the largest: the constant part
    nose, tail = xs[full[0]] - xs[0], xs[-1] - xs[full[-1]]
    scale = xform.get("Scale", 1.0)
    position = origin + np.array([xs[0], 0.0, zs[full[0]]]) * scale
    return dict(name=name, length=(xs[-1] - xs[0]) * scale, diameter=2 * radii.max() * scale, nose=nose * scale,
                tail=tail * scale, position=position.tolist(),
                note=f"Fuselage '{name}': {len(xs)} XSecs; largest section (equal-area circle) {2 * radii.max() * scale:.5g} "
                     f"from x {xs[full[0]] * scale:.5g} to {xs[full[-1]] * scale:.5g}; cones over nose and tail")


def vsp3_to_config(root, units: str = "ft", name: str | None = None) -> Converted:
    """The aircraft YAML of a parsed OpenVSP model (read_vsp3). OpenVSP has no unit: `units` is the one its
    numbers are in (the Georgia Tech models: ft)."""
    from ..config.checks import END_TOLERANCE_CHORDS

    path = Path(root.attrib["_path"])
    src = path.name
    notes: list[str] = []
    files: dict = {}
    taken: set[str] = set()
    surfaces, bodies = [], []
    for geom in root.find("Vehicle").findall("Geom"):
        name_el, type_el = geom.find("ParmContainer/Name"), geom.find("GeomBase/TypeName")
        if name_el is None or type_el is None:
            raise Vsp3FormatError(f"{path}: a <Geom> without ParmContainer/Name or GeomBase/TypeName")
        geom_name, kind = (name_el.text or "").strip(), (type_el.text or "").strip()
        if kind == "Wing":
            w = _wing(geom, geom_name, path, notes, files)
            role, guessed = _role(geom_name, w["le"])
            if guessed:
                notes.append(f"{src}: Wing '{geom_name}': no role word in its name: taken as a {role} from its orientation")
            if role == "plate":
                notes.append(f"{src}: Wing '{geom_name}' stands in for a body or fairing: role plate (it lifts; its drag is a body's)")
            sname = safe_name(geom_name, taken)
            sections = [dict(le=w["le"][k].tolist(), chord=float(w["chord"][k]), twist=float(w["twist"][k]),
                             airfoil=w["airfoils"][k], line=f"XSec {k}") for k in range(len(w["chord"]))]
            surfaces.append(dict(name=sname, role=role, symmetric=w["symmetric"], sections=sections, controls=[],
                                 panels=dict(chordwise=8 if role not in ("strut", "jury") else 4,
                                             spanwise=max(6, 4 * (w["xsecs"] - 1)) if role != "wing" else 40,
                                             spacing="cosine"),
                                 attach=None, line=f"Geom '{geom_name}'", avl_name=geom_name, component=None))
        elif kind in ("Fuselage", "Pod"):
            b = _body(geom, geom_name, kind, path, notes)
            notes.append(f"{src}: {b.pop('note')}")
            bodies.append(dict(name=safe_name(geom_name, taken), role="fuselage" if kind == "Fuselage" else "pod",
                               length=b["length"], max_diameter=b["diameter"], nose_length=b["nose"],
                               tail_length=b["tail"], position=b["position"], symmetric=False, line=f"Geom '{geom_name}'"))
        else:
            notes.append(f"{src}: Geom '{geom_name}' of type {kind} is not read (wings, fuselages and pods are)")
    if not surfaces:
        raise Vsp3FormatError(f"{path}: no Wing component: nothing this project can analyse")
    notes.append(f"{src}: panels are this project's defaults (wing 8 x 40, tails 8 x 4 per segment, members 4 x ...); "
                 "OpenVSP's tessellation is not a lattice mesh")
    _attach_members(surfaces, END_TOLERANCE_CHORDS, src, notes.append)
    # reference: the first wing's own planform
    from components.geometry.surface import planform_properties

    wing = next((s for s in surfaces if s["role"] == "wing"), surfaces[0])
    le = np.array([x["le"] for x in wing["sections"]])
    chord = np.array([x["chord"] for x in wing["sections"]])
    props = planform_properties(le, chord, wing["symmetric"])
    cg = (props.mac_le + np.array([0.25 * props.mac, 0.0, 0.0])).tolist()
    cg[1] = 0.0
    notes.append(f"{src}: reference from '{wing['name']}': area {props.area:.6g}, MAC {props.mac:.5g}, span {props.span:.6g}; "
                 "moment reference at its MAC's quarter chord (OpenVSP keeps none in the file)")
    length = units if units in ("m", "ft") else "ft"
    rho, speed = (1.225, 50.0) if length == "m" else (0.0023769, 50.0 / 0.3048)
    lines = [f"# Imported by `mdao import` from {src} (OpenVSP); the import's notes list what was approximated.",
             f"name: {name or safe_name(path.stem, set())}", f"units: {{length: {length}, mass: {'kg' if length == 'm' else 'slug'}}}",
             "reference:", f"  area: {_g(props.area)}", f"  chord: {_g(props.mac)}", f"  span: {_g(props.span)}",
             f"  cg: [{', '.join(_g(v) for v in cg)}]", "surfaces:"]
    for s in surfaces:
        lines += _surface_yaml(s, src)
    if bodies:
        lines.append("bodies:")
        lines += [_body_yaml(b) for b in bodies]
    lines.append(f"flight: {{mach: 0.0, speed: {_g(speed)}, density: {rho}}}   # estimate: OpenVSP keeps no flight state")
    lines.append("fidelity: {aero: {method: vlm}}")
    notes.append(f"{src}: no flight state in an OpenVSP model: Mach 0, sea-level density (set flight for a study)")
    return Converted("\n".join(lines) + "\n", notes, files)


def stated_wing(root, name: str) -> dict[str, float]:
    """The totals OpenVSP itself stored for a wing component (TotalSpan, TotalProjectedSpan, TotalArea, TotalAR)."""
    for geom in root.find("Vehicle").findall("Geom"):
        if (geom.findtext("ParmContainer/Name") or "").strip() == name:
            return {k: v for k, v in _parms(geom.find("ParmContainer/WingGeom")).items() if k.startswith("Total")}
    raise KeyError(name)

