"""AVL geometry files (`.avl`): a reader that keeps AVL's own reading rules, the conversion to this
project's aircraft configuration, and a writer of a configuration as an `.avl` file AVL reads.

Reading rules, as AVL 3.40's `INPUT` and `RDLINE` (ainput.f) apply them:
- a line whose first character is `!` or `#` is a comment, as is a blank line; on other lines anything
  from a `!` on is dropped (a `#` inside a line is kept);
- the header is the title, Mach, `iYsym iZsym Zsym`, `Sref Cref Bref`, `Xref Yref Zref`, then an optional
  `CDp` line (a line that reads as a number);
- a keyword is known by its first four characters, in any case (`SURF`, `SECT`, `YDUP`, `COMP` or `INDE`,
  `SCAL`, `TRAN`, `ANGL`, `NOWA`, `NOAL`, `NOLO`, `NACA`, `AIRF`, `AFIL`, `CONT`, `CLAF`, `CDCL`, `DESI`,
  `BODY`, `BFIL`); each takes its values from the next significant line; an unknown line is ignored,
  as AVL ignores it, and listed;
- numbers are separated by blanks or commas; a `SECTION` line needs at least Xle Yle Zle Chord Ainc,
  Nspan and Sspace come as a pair;
- `SCALE` multiplies the section coordinates (the chord by the x factor), `TRANSLATE` is added after,
  `ANGLE` is added to every section's Ainc (MAKESURF, amake.f).

What AVL does not carry and this project needs (a member's attachments, a surface's role, which
sections only bound a control, the flight state, mass and fidelity) is written by `avl_text` in full-line
comments beginning `#mdao:` with a JSON value, which AVL skips and `read_avl` reads back; so an exported
file imports to the same configuration (`tests/mdao/io/test_avl_geometry.py`).
"""
from __future__ import annotations

import json
import math
import re
import shutil
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from components.files import excerpt, read_text
from components.geometry.surface import spanwise_coordinate

MAX_COUNT = 100_000  # vortices along one direction of one surface: far past any lattice AVL or this project solves
MARK = "#mdao:"  # a full-line comment AVL skips, carrying what AVL lacks as JSON
KEYWORDS = ("SURF", "SECT", "YDUP", "COMP", "INDE", "SCAL", "TRAN", "ANGL", "NOWA", "NOAL", "NOLO", "NACA", "AIRF",
            "AFIL", "CONT", "CLAF", "CDCL", "DESI", "BODY", "BFIL")


class AvlFormatError(ValueError):
    """An .avl file that cannot be read: the message names the file, the line and the reason."""


@dataclass
class AvlControl:
    name: str
    gain: float
    xhinge: float  # x/c of the hinge; negative: a leading-edge control over 0..-xhinge (AVL's rule)
    hinge_vector: tuple[float, float, float]  # (0, 0, 0): along the hinge line
    sign_dup: float
    line: int


@dataclass
class AvlSection:
    xyz: tuple[float, float, float]
    chord: float
    ainc: float  # deg
    line: int
    nspan: int | None = None
    sspace: float | None = None
    naca: str | None = None  # 4 digits
    afile: str | None = None
    afile_range: tuple[float, float] | None = None
    coordinates: list[tuple[float, float]] | None = None  # an inline AIRFOIL block
    claf: float | None = None
    cdcl: tuple[float, ...] | None = None
    controls: list[AvlControl] = field(default_factory=list)
    design: list[str] = field(default_factory=list)
    marks: dict = field(default_factory=dict)  # from #mdao: comments
    keyword_lines: dict = field(default_factory=dict)  # CLAF / CDCL / DESIGN / AFILE ... -> its line


@dataclass
class AvlSurface:
    name: str
    line: int
    nchord: int
    cspace: float
    nspan: int | None = None
    sspace: float | None = None
    component: int | None = None
    component_line: int | None = None
    ydup: float | None = None
    scale: tuple[float, float, float] = (1.0, 1.0, 1.0)
    translate: tuple[float, float, float] = (0.0, 0.0, 0.0)
    angle: float = 0.0
    flags: dict = field(default_factory=dict)  # NOWAKE / NOALBE / NOLOAD -> line
    sections: list[AvlSection] = field(default_factory=list)
    marks: dict = field(default_factory=dict)


@dataclass
class AvlBody:
    name: str
    line: int
    nbody: int
    bspace: float
    ydup: float | None = None
    scale: tuple[float, float, float] = (1.0, 1.0, 1.0)
    translate: tuple[float, float, float] = (0.0, 0.0, 0.0)
    bfile: str | None = None
    bfile_line: int | None = None
    marks: dict = field(default_factory=dict)


@dataclass
class AvlFile:
    path: Path
    title: str
    mach: float
    iysym: int
    izsym: int
    zsym: float
    sref: float
    cref: float
    bref: float
    xref: tuple[float, float, float]
    cdp: float | None = None
    surfaces: list[AvlSurface] = field(default_factory=list)
    bodies: list[AvlBody] = field(default_factory=list)
    ignored: list[tuple[int, str]] = field(default_factory=list)  # (line, text) AVL ignores too
    marks: dict = field(default_factory=dict)


class _Lines:
    """The significant lines of the file, numbered from 1, as RDLINE returns them; `#mdao:` comments are
    collected for whatever is being read when they appear."""

    def __init__(self, path: Path, text: str):
        self.path = path
        self.items: list[tuple[int, str]] = []
        self.marks: dict[int, dict] = {}  # index into items -> marks seen just before it
        pending: dict = {}
        for number, raw in enumerate(text.splitlines(), start=1):
            if raw.startswith(MARK):
                try:
                    value = json.loads(raw[len(MARK):])
                except json.JSONDecodeError:
                    raise AvlFormatError(f"{path}: line {number}: '{excerpt(raw)}' is not a JSON {MARK} comment") from None
                if not isinstance(value, dict):
                    raise AvlFormatError(f"{path}: line {number}: a {MARK} comment holds a JSON object")
                pending.update(value)
                continue
            if not raw.strip() or raw[0] in "!#":
                continue
            line = raw.strip()
            cut = line.find("!")
            if cut > 0:
                line = line[:cut].rstrip()
            if pending:
                self.marks[len(self.items)] = pending
                pending = {}
            self.items.append((number, line))
        self.trailing = pending
        self.next = 0

    def get(self, what: str) -> tuple[int, str]:
        if self.next >= len(self.items):
            last = self.items[-1][0] if self.items else 0
            raise AvlFormatError(f"{self.path}: line {last}: the file ends where {what} should follow (truncated?)")
        item = self.items[self.next]
        self.next += 1
        return item

    def peek(self) -> tuple[int, str] | None:
        return self.items[self.next] if self.next < len(self.items) else None

    def marks_before(self, index: int) -> dict:
        return self.marks.get(index, {})


def _numbers(path, number: int, line: str, least: int, what: str) -> list[float]:
    values = []
    for token in re.split(r"[\s,]+", line.strip()):
        if not token:
            continue
        try:
            value = float(token.replace("d", "e").replace("D", "e"))
        except ValueError:
            break
        if not math.isfinite(value):
            raise AvlFormatError(f"{path}: line {number}: {what}: '{excerpt(token)}' is not a finite number")
        values.append(value)
    if len(values) < least:
        raise AvlFormatError(f"{path}: line {number}: {what}: expected at least {least} numbers, read "
                             f"{len(values)} from '{excerpt(line)}'")
    return values


def read_avl(path: str | Path) -> AvlFile:
    """The AVL file's contents as AVL reads them (no coordinate transforms yet). AvlFormatError names the
    file and line of anything AVL would stop on."""
    path = Path(path)
    lines = _Lines(path, read_text(path, "AVL file"))
    _, title = lines.get("the title")
    n, text = lines.get("the Mach number")
    mach = _numbers(path, n, text, 1, "Mach")[0]
    n, text = lines.get("iYsym iZsym Zsym")
    sym = _numbers(path, n, text, 3, "iYsym iZsym Zsym")
    n, text = lines.get("Sref Cref Bref")
    sref, cref, bref = _numbers(path, n, text, 3, "Sref Cref Bref")[:3]
    n, text = lines.get("Xref Yref Zref")
    xref = tuple(_numbers(path, n, text, 3, "Xref Yref Zref")[:3])
    avl = AvlFile(path, title.strip(), mach, int(np.sign(sym[0])), int(np.sign(sym[1])), sym[2],
                  sref, cref, bref, xref, marks=dict(lines.marks_before(0)))
    peek = lines.peek()
    if peek is not None and peek[1][:4].upper() not in KEYWORDS:
        try:
            avl.cdp = float(re.split(r"[\s,]+", peek[1])[0])
            lines.get("CDp")
        except ValueError:
            pass
    surface: AvlSurface | None = None
    body: AvlBody | None = None
    section: AvlSection | None = None
    while lines.peek() is not None:
        index = lines.next
        n, text = lines.get("a keyword")
        marks = lines.marks_before(index)
        key = text[:4].upper()
        if key == "SURF":
            _, name = lines.get("the surface's name")
            n2, head = lines.get("Nchordwise Cspace [Nspanwise Sspace]")
            values = _numbers(path, n2, head, 2, "Nchordwise Cspace")
            counts = [values[0]] + ([values[2]] if len(values) >= 4 else [])
            if not all(1 <= c <= MAX_COUNT for c in counts):
                raise AvlFormatError(f"{path}: line {n2}: vortex counts {', '.join(f'{c:g}' for c in counts)}: each must be "
                                     f"1 to {MAX_COUNT}")
            surface = AvlSurface(name.strip(), n, int(values[0] + 0.001), values[1], marks=dict(marks))
            if len(values) >= 4:
                surface.nspan, surface.sspace = int(values[2] + 0.001), values[3]
            avl.surfaces.append(surface)
            body, section = None, None
        elif key == "BODY":
            _, name = lines.get("the body's name")
            n2, head = lines.get("Nbody Bspace")
            values = _numbers(path, n2, head, 2, "Nbody Bspace")
            body = AvlBody(name.strip(), n, int(values[0] + 0.001), values[1], marks=dict(marks))
            avl.bodies.append(body)
            surface, section = None, None
        elif key in ("YDUP", "SCAL", "TRAN", "ANGL", "COMP", "INDE"):
            owner = surface or body
            if owner is None or (key in ("COMP", "INDE") and surface is None):
                avl.ignored.append((n, text))  # AVL: "Misplaced line"
                continue
            n2, value_line = lines.get(f"the value of {text.split()[0]}")
            if key == "YDUP":
                owner.ydup = _numbers(path, n2, value_line, 1, "YDUPLICATE")[0]
            elif key == "SCAL":
                owner.scale = tuple(_numbers(path, n2, value_line, 3, "SCALE")[:3])
            elif key == "TRAN":
                owner.translate = tuple(_numbers(path, n2, value_line, 3, "TRANSLATE")[:3])
            elif key == "ANGL":
                if surface is None:
                    avl.ignored.append((n, text))
                    continue
                surface.angle = _numbers(path, n2, value_line, 1, "ANGLE")[0]
            else:
                surface.component = int(_numbers(path, n2, value_line, 1, "COMPONENT")[0])
                surface.component_line = n
        elif key in ("NOWA", "NOAL", "NOLO"):
            if surface is None:
                avl.ignored.append((n, text))
                continue
            surface.flags[{"NOWA": "NOWAKE", "NOAL": "NOALBE", "NOLO": "NOLOAD"}[key]] = n
        elif key == "SECT":
            if surface is None:
                avl.ignored.append((n, text))
                continue
            n2, value_line = lines.get("Xle Yle Zle Chord Ainc [Nspan Sspace]")
            values = _numbers(path, n2, value_line, 5, "Xle Yle Zle Chord Ainc")
            section = AvlSection(tuple(values[:3]), values[3], values[4], n2, marks=dict(marks))
            if len(values) >= 7 and not 0 <= values[5] <= MAX_COUNT:
                raise AvlFormatError(f"{path}: line {n2}: Nspan {values[5]:g}: must be 0 to {MAX_COUNT}")
            if len(values) >= 7:
                section.nspan, section.sspace = int(values[5] + 0.001), values[6]
            surface.sections.append(section)
        elif key in ("NACA", "AIRF", "AFIL", "CLAF", "CDCL", "CONT", "DESI"):
            if section is None:
                avl.ignored.append((n, text))
                continue
            section.keyword_lines[key] = n
            if key == "AIRF":
                section.coordinates = _inline_airfoil(path, lines, n)
                continue
            n2, value_line = lines.get(f"the value of {text.split()[0]}")
            if key == "NACA":
                digits = value_line.split()[0]
                if not re.fullmatch(r"\d{4}", digits):
                    raise AvlFormatError(f"{path}: line {n2}: NACA: '{excerpt(digits)}' is not a 4-digit designation")
                section.naca = digits
                if len(value_line.split()) > 1:
                    section.afile_range = tuple(_numbers(path, n2, " ".join(value_line.split()[1:]), 2, "NACA x range")[:2])
            elif key == "AFIL":
                name, rest = _file_name(value_line)
                section.afile = name
                if rest:
                    section.afile_range = tuple(_numbers(path, n2, rest, 2, "AFILE x range")[:2])
            elif key == "CLAF":
                section.claf = _numbers(path, n2, value_line, 1, "CLAF")[0]
            elif key == "CDCL":
                section.cdcl = tuple(_numbers(path, n2, value_line, 6, "CDCL")[:6])
            elif key == "DESI":
                section.design.append(value_line.split()[0])
            else:
                parts = value_line.split(None, 1)
                values = _numbers(path, n2, parts[1], 0, "CONTROL") if len(parts) > 1 else []
                values += [None] * (6 - len(values))
                hvec = tuple(v or 0.0 for v in values[2:5])
                section.controls.append(AvlControl(parts[0], 1.0 if values[0] is None else values[0],
                                                   0.0 if values[1] is None else values[1], hvec,
                                                   1.0 if values[5] is None else values[5], n2))
        elif key == "BFIL":
            if body is None:
                avl.ignored.append((n, text))
                continue
            n2, value_line = lines.get("the body file's name")
            body.bfile, _ = _file_name(value_line)
            body.bfile_line = n2
        else:
            avl.ignored.append((n, text))
    for s in avl.surfaces:
        if len(s.sections) < 2:
            raise AvlFormatError(f"{path}: line {s.line}: surface '{excerpt(s.name)}' has {len(s.sections)} "
                                 "SECTION(s); a surface needs at least 2")
    return avl


def _file_name(line: str) -> tuple[str, str]:
    """AVL's file-name rule: a name in double quotes may hold blanks, else it ends at the first blank."""
    line = line.strip()
    if line.startswith('"') and '"' in line[1:]:
        end = line.index('"', 1)
        return line[1:end], line[end + 1:].strip()
    parts = line.split(None, 1)
    return parts[0], (parts[1] if len(parts) > 1 else "")


def _inline_airfoil(path, lines: _Lines, keyword_line: int) -> list[tuple[float, float]]:
    """An AIRFOIL block: its optional x range line, then coordinate pairs up to the first line that is
    not two numbers, which AVL then reads as the next keyword."""
    lines.get("the AIRFOIL line")
    points = []
    while lines.peek() is not None:
        n, text = lines.peek()
        tokens = re.split(r"[\s,]+", text.strip())
        try:
            x, y = float(tokens[0]), float(tokens[1])
        except (ValueError, IndexError):
            break
        points.append((x, y))
        lines.get("a coordinate")
    if len(points) < 5:
        raise AvlFormatError(f"{path}: line {keyword_line}: AIRFOIL has {len(points)} coordinate points; at least 5")
    return points


# ----------------------------------------------------------------------------- to a configuration

UNIT_OF = {"m": ("m", "kg", 1.0), "ft": ("ft", "slug", 1.0), "in": ("ft", "slug", 1.0 / 12.0)}
ROLE_WORDS = (("strut", "strut"), ("jury", "jury"), ("canard", "canard"), ("fin", "vtail"), ("vtail", "vtail"),
              ("vert", "vtail"), ("rudder", "vtail"), ("stab", "htail"), ("htail", "htail"), ("horiz", "htail"),
              ("elev", "htail"), ("tail", "htail"), ("wing", "wing"), ("fus", "plate"), ("body", "plate"),
              ("pod", "plate"), ("nacelle", "plate"), ("fairing", "plate"), ("boom", "plate"))
MIRROR_TOLERANCE = 1e-6  # x the reference span: two surfaces are one mirrored pair when their sections agree to this


@dataclass
class Converted:
    """An imported configuration: the YAML text, the notes (every approximation or keyword not carried,
    each naming its line), and the airfoil files to place beside it (destination name -> source path or
    coordinate text)."""

    text: str
    notes: list[str]
    files: dict[str, Path | str]


def safe_name(text: str, taken: set[str]) -> str:
    name = re.sub(r"[^A-Za-z0-9_.+-]+", "_", text.strip()).strip("_.+-") or "surface"
    if not name[0].isalnum():
        name = "s" + name
    name = name[:60]
    base, k = name, 2
    while name in taken or name == "none":
        name, k = f"{base}_{k}", k + 1
    taken.add(name)
    return name


def _role(name: str, le: np.ndarray) -> tuple[str, bool]:
    lower = name.lower()
    for word, role in ROLE_WORDS:
        if word in lower:
            return role, False
    d = le[-1] - le[0]
    return ("vtail" if abs(d[2]) > abs(d[1]) else "wing"), True


def _spacing(value: float | None) -> tuple[str, bool]:
    """AVL's Sspace (3 equal, 2 sine, 1 cosine, 0 equal, negatives the mirror) as cosine or uniform; exact
    for the pure values 1, -1, 0 and 3."""
    if value is None:
        return "uniform", False
    a = abs(value)
    if a < 0.5 or a >= 2.5:
        return "uniform", a not in (0.0, 3.0)
    return "cosine", a != 1.0


def avl_to_config(avl: AvlFile, units: str | None = None, name: str | None = None) -> Converted:
    """The aircraft YAML of an AVL file, with `units` the length unit the AVL file's numbers
    are in (m, ft, or in, which is converted to ft). Surfaces that are each other's mirror image become one
    symmetric surface; YDUPLICATE 0 makes a surface symmetric; strut and jury ends within the attachment
    tolerance of another surface attach to it, the others are declared free."""
    from ..config.checks import END_TOLERANCE_CHORDS
    from ..config.schema import LENGTH_MAX

    src = avl.path.name
    notes: list[str] = []
    if units is None:
        units = avl.marks.get("units")
        if units is None:
            units = "m"
            notes.append(f"{src}: an AVL file has no units: its lengths are taken as metres (mdao import --units)")
    length, mass_unit, factor = UNIT_OF[units]
    files: dict[str, Path | str] = {}
    note = notes.append
    if units == "in":
        note(f"{src}: lengths read in inches and written in feet (/ 12)")
    for n, text in avl.ignored:
        note(f"{src}: line {n}: '{excerpt(text)}' ignored (AVL ignores it too: not a keyword here)")
    if avl.izsym != 0:
        note(f"{src}: iZsym {avl.izsym} (ground or free-surface image at Z = {avl.zsym:g}) is not represented: "
             "the configuration is in free air")
    if avl.iysym < 0:
        note(f"{src}: iYsym -1 (antisymmetric free surface at y = 0) is not represented")
    if avl.cdp:
        note(f"{src}: CDp {avl.cdp:g} (a fixed profile drag) is not carried; fidelity.drag builds the drag up")

    taken: set[str] = set()
    built = []  # dicts per surface, before mirror merging
    for s in avl.surfaces:
        scale, shift = np.array(s.scale), np.array(s.translate)
        with np.errstate(over="ignore", invalid="ignore"):
            le = (np.array([sec.xyz for sec in s.sections]) * scale + shift) * factor
            chord = np.array([sec.chord for sec in s.sections]) * scale[0] * factor
        for sec, point, c in zip(s.sections, le, chord):  # the schema's range, before any arithmetic on them
            if not (np.all(np.abs(point) <= LENGTH_MAX) and 0 < c <= LENGTH_MAX):
                raise AvlFormatError(f"{avl.path}: line {sec.line}: section of '{excerpt(s.name)}' at {point.tolist()} "
                                     f"with chord {c:g}: outside (0, {LENGTH_MAX:g}] after SCALE and TRANSLATE")
        twist = np.array([sec.ainc for sec in s.sections]) + s.angle
        built.append(dict(avl=s, le=le, chord=chord, twist=twist, sections=list(s.sections), symmetric=False,
                          mirror_of=None))
        for flag, n in s.flags.items():
            note(f"{src}: line {n}: {flag} on '{s.name}' is not represented: the surface "
                 + {"NOWAKE": "sheds a wake like any other", "NOALBE": "sees the free-stream angles and rates",
                    "NOLOAD": "counts in the totals"}[flag])
        if s.scale[0] != s.scale[1] or s.scale[1] != s.scale[2]:
            note(f"{src}: line {s.line}: SCALE {s.scale} on '{s.name}' applied to the section coordinates, the chord "
                 "by the x factor (as AVL does)")

    b_ref = avl.bref * factor
    # YDUPLICATE and the y-symmetry plane
    extra = []
    for item in built:
        s, le = item["avl"], item["le"]
        ydup = s.ydup if s.ydup is not None else (0.0 if avl.iysym > 0 else None)
        if ydup is None:
            continue
        if abs(ydup) <= MIRROR_TOLERANCE * max(b_ref, 1.0):
            if np.all(le[:, 1] <= MIRROR_TOLERANCE * b_ref) and np.any(le[:, 1] < -MIRROR_TOLERANCE * b_ref):
                item["le"] = le[::-1] * np.array([1.0, -1.0, 1.0])  # the image holds the right half, left to right
                item["chord"], item["twist"] = item["chord"][::-1], item["twist"][::-1]
                item["sections"] = item["sections"][::-1]
                item["flipped"] = True
            item["symmetric"] = True
        else:
            note(f"{src}: line {s.line}: YDUPLICATE {ydup:g} on '{s.name}' (a plane other than y = 0): written as "
                 "two surfaces, the second the image")
            image = dict(item, le=(le * np.array([1.0, -1.0, 1.0]) + np.array([0.0, 2 * ydup * factor, 0.0]))[::-1],
                         chord=item["chord"][::-1], twist=item["twist"][::-1], sections=item["sections"][::-1],
                         image=True)
            extra.append(image)
    built += extra

    # mirror pairs written as two surfaces (OpenVSP's export): one symmetric surface
    for a in built:
        if a["symmetric"] or a["mirror_of"] is not None:
            continue
        for b in built:
            if b is a or b["symmetric"] or b["mirror_of"] is not None or a.get("merged"):
                continue
            if len(a["le"]) != len(b["le"]) or np.any(a["le"][:, 1] < -MIRROR_TOLERANCE * b_ref):
                continue
            mirrored = b["le"][::-1] * np.array([1.0, -1.0, 1.0])
            tol = MIRROR_TOLERANCE * max(b_ref, 1.0)
            if (np.allclose(mirrored, a["le"], atol=tol, rtol=0) and np.allclose(b["chord"][::-1], a["chord"], atol=tol, rtol=0)
                    and np.allclose(b["twist"][::-1], a["twist"], atol=1e-6, rtol=0)):
                a["symmetric"], a["merged"], b["mirror_of"] = True, b, a
                note(f"{src}: line {b['avl'].line}: '{b['avl'].name}' is the mirror image of '{a['avl'].name}' "
                     f"(line {a['avl'].line}): the two are one symmetric surface")
                break
    surfaces = [item for item in built if item["mirror_of"] is None]
    # COMPONENT: AVL's default is one per surface; only a shared index groups surfaces
    counts: dict = {}
    for item in surfaces:
        if item["avl"].component is not None:
            counts[item["avl"].component] = counts.get(item["avl"].component, 0) + 1
    for item in surfaces:
        c = item["avl"].component
        item["component"] = item["avl"].marks.get("component") or (f"c{c}" if c is not None and counts[c] > 1 else None)

    out_surfaces = []
    for item in surfaces:
        s = item["avl"]
        surface_name = safe_name(s.name + ("_image" if item.get("image") else ""), taken)
        item["name"] = surface_name
        le, chord, twist, sections = item["le"], item["chord"], item["twist"], item["sections"]
        role, guessed = _role(s.name, le)
        if "role" in s.marks:
            role, guessed = s.marks["role"], False
        if guessed:
            note(f"{src}: line {s.line}: '{s.name}' has no role word in its name: taken as a {role} from its "
                 "orientation; set role if it is another")
        if role == "plate" and "role" not in s.marks:
            note(f"{src}: line {s.line}: '{s.name}' is a sheet standing in for a body: role plate (it lifts in the "
                 "lattice; its drag is a body's, to be added as a body)")
        # Spanwise strips: the surface's count, else the sections' (AVL gives one or the other)
        if s.nspan:
            spanwise, sspace = s.nspan, s.sspace
            spacing, approx = _spacing(sspace)
        else:
            counts = [sec.nspan or 0 for sec in sections[:-1]] if not item.get("flipped") else \
                [sec.nspan or 0 for sec in sections[1:]]
            spanwise = max(sum(counts), 1)
            spaces = {sec.sspace for sec in s.sections if sec.nspan}
            sspace = next(iter(spaces)) if len(spaces) == 1 else 1.0
            spacing, approx = _spacing(sspace)
            if (len(spaces) > 1 or counts) and "panels" not in s.marks:
                note(f"{src}: line {s.line}: '{s.name}' sets strips per section ({'+'.join(str(c) for c in counts)}): "
                     f"taken as {spanwise} {spacing}-spaced strips over the (half) span")
            if not sum(counts):
                note(f"{src}: line {s.line}: '{s.name}' gives no spanwise count: 1 strip; set panels.spanwise")
        if "panels" in s.marks:  # an exported file: this project's own mesh
            spanwise, spacing, approx = s.marks["panels"]["spanwise"], s.marks["panels"]["spacing"], False
        elif approx:
            note(f"{src}: line {s.line}: Sspace {sspace:g} on '{s.name}' taken as {spacing} spacing")
        if s.cspace not in (0.0, 3.0, -3.0):
            note(f"{src}: line {s.line}: Cspace {s.cspace:g} on '{s.name}': this lattice spaces its {s.nchord} chordwise "
                 "panels uniformly")
        out_sections = []
        keep = [k for k, sec in enumerate(sections) if not sec.marks.get("control_break")]
        for k, sec in enumerate(sections):
            airfoil = _section_airfoil(sec, src, s.name, surface_name, k, avl.path.parent, files, note)
            out_sections.append(dict(le=le[k].tolist(), chord=float(chord[k]), twist=float(twist[k]),
                                     airfoil=airfoil, line=sec.line))
            kl = sec.keyword_lines
            if sec.claf is not None:
                note(f"{src}: line {kl.get('CLAF', sec.line)}: CLAF {sec.claf:g} is not carried per section; "
                     "fidelity.aero.section_lift_slope (thickness or viscous) computes each section's slope")
            if sec.cdcl is not None:
                note(f"{src}: line {kl.get('CDCL', sec.line)}: CDCL (a three-point drag polar) is not carried; give the section polar "
                     "tables, or use the drag build-up")
            for d in sec.design:
                note(f"{src}: line {kl.get('DESI', sec.line)}: DESIGN {d} is not carried; a study's design variables take its place")
        s_coord = spanwise_coordinate(le)
        controls = _controls(item, s_coord, src, note)
        attach = s.marks.get("attach")
        out_surfaces.append(dict(name=surface_name, role=role, symmetric=item["symmetric"],
                                 sections=[out_sections[k] for k in keep], keep=keep, le=le, chord=chord,
                                 panels=dict(chordwise=s.nchord, spanwise=spanwise, spacing=spacing),
                                 controls=controls, attach=attach, line=s.line, avl_name=s.name,
                                 component=item["component"], component_line=s.component_line))

    _attach_members(out_surfaces, END_TOLERANCE_CHORDS, src, note)
    bodies = [_body(b, avl.path.parent, factor, taken, src, note) for b in avl.bodies]
    bodies = [b for b in bodies if b is not None]

    title = avl.title if re.search(r"[A-Za-z0-9]{2}", avl.title) else avl.path.stem
    name = name or avl.marks.get("name") or safe_name(title, set())
    flight = avl.marks.get("flight")
    if flight is None:
        sound = 340.294 if length == "m" else 340.294 / 0.3048  # ISA sea level
        speed = avl.mach * sound if avl.mach > 0 else (50.0 if length == "m" else 50.0 / 0.3048)
        rho = 1.225 if length == "m" else 0.0023769
        flight = {"mach": avl.mach, "speed": round(speed, 4), "density": rho}
        note(f"{src}: an AVL file has no flight state: Mach {avl.mach:g}, speed {speed:.5g} {length}/s "
             f"({'the ISA sea-level sound speed times Mach' if avl.mach > 0 else 'an estimate'}) and sea-level density "
             "(they set Reynolds numbers and dimensional loads)")
    text = _yaml(name, avl, src, length, mass_unit, factor, out_surfaces, bodies, flight)
    return Converted(text, notes, files)


def _section_airfoil(sec: AvlSection, src, surface_name, name, k, folder: Path, files, note) -> str:
    if sec.afile_range is not None:
        line = sec.keyword_lines.get("AFIL", sec.keyword_lines.get("NACA", sec.line))
        note(f"{src}: line {line}: the airfoil's x range {sec.afile_range} is not carried: the whole section is used")
    if sec.naca:
        return f"naca{sec.naca}"
    if sec.afile:
        source = Path(sec.afile) if Path(sec.afile).is_absolute() else folder / sec.afile
        _inside(sec.afile, source, folder, src, sec.keyword_lines.get("AFIL", sec.line))
        if not source.is_file():
            line = sec.keyword_lines.get("AFIL", sec.line)
            note(f"{src}: line {line}: airfoil file '{sec.afile}' not found: a flat camber line (naca0012), as AVL uses "
                 "for a missing file")
            return "naca0012"
        target = "airfoils/" + safe_name(Path(sec.afile).name, set())
        files[target] = source
        return target
    if sec.coordinates:
        target = f"airfoils/{name}_section_{k}.dat"
        files[target] = f"{surface_name} section {k} (inline AIRFOIL of {src})\n" + "\n".join(
            f"{x:.8f} {y:.8f}" for x, y in sec.coordinates) + "\n"
        return target
    return "naca0012"  # AVL's default section is a flat camber line; 0012's is flat too


def _inside(spec: str, path: Path, folder: Path, src: str, line) -> None:
    """A file an .avl names stays in its folder's tree (the configuration loader's rule), unless
    mdao --allow-outside-files: an AVL file someone else wrote must not make the import copy any file."""
    from components.geometry.airfoils import AirfoilError

    from ..config.loader import _inside_tree

    try:
        _inside_tree(spec, path, folder, "file")
    except AirfoilError as exc:
        raise AvlFormatError(f"{src}: line {line}: {exc}") from None


def _controls(item, s_coord, src, note) -> list[dict]:
    """AVL controls run between consecutive sections that both declare them; each unbroken run becomes one
    control over that eta range, with the mean hinge and gain of its sections."""
    sections, total = item["sections"], s_coord[-1]
    merged = item.get("merged")
    names = []
    for sec in sections:
        for c in sec.controls:
            if c.name not in names:
                names.append(c.name)
    out = []
    for cname in names:
        declared = [next((c for c in sec.controls if c.name == cname), None) for sec in sections]
        k = 0
        while k < len(sections) - 1:
            if declared[k] is None or declared[k + 1] is None:
                k += 1
                continue
            j = k
            while j + 1 < len(sections) and declared[j + 1] is not None:
                j += 1
            run = declared[k:j + 1]
            lines = ", ".join(str(c.line) for c in run)
            hinges = [c.xhinge for c in run]
            if min(hinges) < 0:
                note(f"{src}: lines {lines}: control '{cname}' is a leading-edge device (Xhinge < 0): not represented")
                k = j
                continue
            if max(abs(v) for c in run for v in c.hinge_vector) > 0:
                note(f"{src}: lines {lines}: control '{cname}' has its own hinge vector: taken along the hinge line")
            hinge, gain = float(np.mean(hinges)), float(np.mean([c.gain for c in run]))
            if max(hinges) - min(hinges) > 1e-9:
                note(f"{src}: lines {lines}: control '{cname}' hinge x/c varies ({', '.join(f'{h:g}' for h in hinges)}): "
                     f"one hinge at {hinge:.4g}")
            if max(c.gain for c in run) - min(c.gain for c in run) > 1e-9:
                note(f"{src}: lines {lines}: control '{cname}' gain varies: one gain {gain:.4g}")
            sign = run[0].sign_dup
            if merged is not None:
                twin = [next((c for c in sec.controls if c.name == cname), None) for sec in merged["sections"]]
                twin_gains = [c.gain for c in twin if c is not None]
                sign = 1.0 if not twin_gains or np.sign(np.mean(twin_gains)) == np.sign(gain) else -1.0
                if not twin_gains:
                    note(f"{src}: control '{cname}' is on one side only of the merged pair: both sides get it")
            lo, hi = s_coord[k] / total, s_coord[j] / total
            if item.get("flipped"):
                lo, hi = 1 - hi, 1 - lo
            ctl = dict(name=safe_name(cname, set()), eta=[float(lo), float(hi)], hinge=hinge, gain=gain,
                       sign_dup=-1 if sign < 0 else 1, lines=lines)
            if not 0 < hinge < 1:
                note(f"{src}: lines {lines}: control '{cname}' hinge x/c {hinge:g} is outside (0, 1): not represented")
            else:
                out.append(ctl)
            k = j
    return out


def _attach_members(surfaces: list[dict], tolerance_chords: float, src, note) -> None:
    """Each strut or jury end within tolerance_chords x its chord of another surface's planform attaches to
    it at the nearest point's (eta, x/c); other ends are declared free. Marks from an exported file win."""
    from components.geometry.surface import SurfaceGeometry

    from ..config.checks import planform_distance

    geoms = {s["name"]: SurfaceGeometry(s["name"], s["role"], s["symmetric"], np.array([x["le"] for x in s["sections"]]),
                                        np.array([x["chord"] for x in s["sections"]]),
                                        np.zeros(len(s["sections"]))) for s in surfaces}
    for s in surfaces:
        if s["role"] not in ("strut", "jury") or s["attach"] is not None:
            continue
        attach = []
        le, chord = geoms[s["name"]].le, geoms[s["name"]].chord
        for end, i in (("root", 0), ("tip", -1)):
            with np.errstate(divide="ignore", invalid="ignore"):  # a degenerate host (the checks refuse it later)
                gaps = [(float(planform_distance(le[i], g)), n) for n, g in geoms.items() if n != s["name"]]
            best = min(((d if np.isfinite(d) else np.inf, n) for d, n in gaps), default=(np.inf, None))
            gap, host = best
            tol = tolerance_chords * chord[i]
            if host is not None and gap <= tol:
                eta, xc = _station_on(le[i], geoms[host])
                attach.append(dict(end=end, surface=host, eta=eta, xc=xc))
                note(f"{src}: {_where(s)}: '{s['avl_name']}' {end} end is {gap:.3g} from '{host}' "
                     f"(tolerance {tol:.3g}): attached at eta {eta:.5f}, x/c {xc:.4f}")
            else:
                attach.append(dict(end=end, surface="none"))
                note(f"{src}: {_where(s)}: '{s['avl_name']}' {end} end meets no surface (nearest '{host}' at "
                     f"{gap:.3g}, tolerance {tol:.3g}): declared free")
        s["attach"] = attach


def _where(s: dict) -> str:
    return s["line"] if isinstance(s["line"], str) else f"line {s['line']}"


def _station_on(point: np.ndarray, host) -> tuple[float, float]:
    """(eta, x/c) of the host planform point nearest to `point`: eta by the y-z arclength of the host's
    leading edge, x/c clipped to [0, 1]."""
    s = spanwise_coordinate(host.le)
    if not s[-1] > 0:  # a host with no span (the checks refuse it): its root
        return 0.0, 0.0
    best = (np.inf, 0.0, 0.0)
    for k in range(len(s) - 1):
        a, b = host.le[k, 1:], host.le[k + 1, 1:]
        d = b - a
        if not np.dot(d, d) > 0:
            continue
        u = float(np.clip(np.dot(point[1:] - a, d) / np.dot(d, d), 0.0, 1.0))
        yz = a + u * d
        x_le = host.le[k, 0] + u * (host.le[k + 1, 0] - host.le[k, 0])
        c = host.chord[k] + u * (host.chord[k + 1] - host.chord[k])
        if not c > 0:
            continue
        xc = float(np.clip((point[0] - x_le) / c, 0.0, 1.0))
        dist = float(np.hypot(np.linalg.norm(point[1:] - yz), point[0] - (x_le + xc * c)))
        if dist < best[0]:
            best = (dist, (s[k] + u * (s[k + 1] - s[k])) / s[-1], xc)
    return float(best[1]), float(best[2])


def _body(b: AvlBody, folder: Path, factor: float, taken, src, note) -> dict | None:
    """An AVL body as this project's body of revolution: length and largest diameter from its BFILE shape,
    the nose and tail as the runs where the radius is below its largest value."""
    if b.bfile is None:
        note(f"{src}: line {b.line}: BODY '{b.name}' has no BFILE shape: not imported")
        return None
    path = Path(b.bfile) if Path(b.bfile).is_absolute() else folder / b.bfile
    _inside(b.bfile, path, folder, src, b.bfile_line)
    try:
        rows = [[float(v) for v in line.replace(",", " ").split()[:2]]
                for line in read_text(path, "AVL body file").splitlines()[1:] if line.strip()]
    except (ValueError, OSError) as exc:
        note(f"{src}: line {b.bfile_line}: BODY '{b.name}': its BFILE '{b.bfile}' cannot be read ({exc}): not imported")
        return None
    xy = np.array([r for r in rows if len(r) == 2])
    if len(xy) < 3:
        note(f"{src}: line {b.bfile_line}: BODY '{b.name}': BFILE '{b.bfile}' has under 3 points: not imported")
        return None
    from components.geometry.airfoils import split_surfaces

    order = np.argsort(xy[:, 0])
    x0, x1 = xy[order[0], 0], xy[order[-1], 0]
    try:
        upper, lower = split_surfaces(xy[:, 0], xy[:, 1])
        grid = np.unique(np.concatenate([upper[0], lower[0]]))
        radius = 0.5 * (np.interp(grid, *upper) - np.interp(grid, *lower))
        centre = 0.5 * (np.interp(grid, *upper) + np.interp(grid, *lower))
    except ValueError:
        note(f"{src}: line {b.bfile_line}: BODY '{b.name}': BFILE '{b.bfile}' is not a closed profile: not imported")
        return None
    sx, sy, sz = b.scale
    length = (x1 - x0) * sx * factor
    rmax = float(np.max(radius))
    full = np.flatnonzero(radius >= rmax * (1 - 1e-9))
    nose = (grid[full[0]] - x0) * sx * factor
    tail = (x1 - grid[full[-1]]) * sx * factor
    diameter = 2 * rmax * 0.5 * (sy + sz) * factor
    z_axis = float(centre[full[0]]) * sz
    position = [(x0 * sx + b.translate[0]) * factor, b.translate[1] * factor, (z_axis + b.translate[2]) * factor]
    ydup = b.ydup
    symmetric = ydup is not None and abs(ydup) < 1e-12 and position[1] > 0
    if ydup is not None and not symmetric:
        note(f"{src}: line {b.line}: BODY '{b.name}' YDUPLICATE {ydup:g} is not carried: one body")
    if sy != sz:
        note(f"{src}: line {b.line}: BODY '{b.name}' scaled {sy:g} in y and {sz:g} in z: a round body of their mean")
    note(f"{src}: line {b.line}: BODY '{b.name}' as a body of revolution: length {length:.5g}, diameter {diameter:.5g}, "
         f"nose {nose:.4g}, tail {tail:.4g} (cones over nose and tail, as this project's bodies are)")
    return dict(name=safe_name(b.name, taken), role=b.marks.get("role", "fuselage"), length=length, max_diameter=diameter,
                nose_length=nose, tail_length=tail, position=position, symmetric=symmetric, line=b.line)


def _g(value: float) -> str:
    """A number as the YAML writes it: 12 significant digits, so files round-trip to 1e-9 relative."""
    text = f"{float(value):.12g}"
    return "0" if text == "-0" else text


def _flow(value) -> str:
    import yaml

    if isinstance(value, str):
        return value if re.fullmatch(r"[A-Za-z0-9_./+-]+", value) else json.dumps(value)
    return yaml.safe_dump(value, default_flow_style=True, width=10**6, sort_keys=False).strip()


def _surface_yaml(s: dict, src: str) -> list[str]:
    """The YAML lines of one imported surface, each number's source named beside it."""
    where = s["line"] if isinstance(s["line"], str) else f"SURFACE '{s['avl_name']}', line {s['line']}"
    w = [f"  - name: {s['name']}   # {where}",
         f"    role: {s['role']}", f"    symmetric: {'true' if s['symmetric'] else 'false'}", "    sections:"]
    for sec in s["sections"]:
        where = sec["line"] if isinstance(sec["line"], str) else f"line {sec['line']}"
        w.append(f"      - {{le: [{', '.join(_g(v) for v in sec['le'])}], chord: {_g(sec['chord'])}, "
                 f"twist: {_g(sec['twist'])}, airfoil: {_flow(sec['airfoil'])}}}   # {where}")
    if s.get("component"):
        w.append(f"    component: {s['component']}" + (f"   # COMPONENT line {s['component_line']}" if s.get("component_line") else ""))
    p = s["panels"]
    w.append(f"    panels: {{chordwise: {p['chordwise']}, spanwise: {p['spanwise']}, spacing: {p['spacing']}}}")
    if s["controls"]:
        w.append("    controls:")
        for c in s["controls"]:
            lines = f"   # lines {c['lines']}" if c.get("lines") else ""
            w.append(f"      - {{name: {c['name']}, eta: [{_g(c['eta'][0])}, {_g(c['eta'][1])}], hinge: {_g(c['hinge'])}, "
                     f"gain: {_g(c['gain'])}, sign_dup: {c['sign_dup']}}}{lines}")
    if s["attach"] == "none":
        w.append("    attach: none")
    elif s["attach"]:
        w.append("    attach:")
        for a in s["attach"]:
            if a["surface"] == "none":
                w.append(f"      - {{end: {a['end']}, surface: none}}   # free: meets no surface in {src}")
            else:
                w.append(f"      - {{end: {a['end']}, surface: {a['surface']}, eta: {_g(a['eta'])}, xc: {_g(a['xc'])}}}")
    return w


def _body_yaml(b: dict) -> str:
    where = b["line"] if isinstance(b["line"], str) else f"BODY line {b['line']}"
    return (f"  - {{name: {b['name']}, role: {b['role']}, length: {_g(b['length'])}, max_diameter: "
            f"{_g(b['max_diameter'])}, nose_length: {_g(b['nose_length'])}, tail_length: {_g(b['tail_length'])}, "
            f"position: [{', '.join(_g(v) for v in b['position'])}], symmetric: {'true' if b['symmetric'] else 'false'}}}   # {where}")


def _yaml(name, avl: AvlFile, src, length, mass_unit, factor, surfaces, bodies, flight) -> str:
    ref = avl.marks.get("reference") or dict(area=avl.sref * factor**2, chord=avl.cref * factor, span=avl.bref * factor,
                                             cg=[v * factor for v in avl.xref])
    w = []
    w.append(f"# Imported by `mdao import` from {src}: '{avl.title}'")
    w.append("# Each number's AVL line is given beside it; the import's notes list what was approximated or not carried.")
    w.append(f"name: {name}")
    w.append(f"units: {{length: {length}, mass: {mass_unit}}}")
    w.append("reference:")
    w.append(f"  area: {_g(ref['area'])}   # Sref")
    w.append(f"  chord: {_g(ref['chord'])}   # Cref")
    w.append(f"  span: {_g(ref['span'])}   # Bref")
    w.append(f"  cg: [{', '.join(_g(v) for v in ref['cg'])}]   # Xref Yref Zref")
    w.append("surfaces:")
    for s in surfaces:
        w += _surface_yaml(s, src)
    if bodies:
        w.append("bodies:")
        w += [_body_yaml(b) for b in bodies]
    if avl.marks.get("mass"):
        w.append(f"mass: {_flow(avl.marks['mass'])}")
    w.append(f"flight: {_flow(flight)}")
    w.append(f"fidelity: {_flow(avl.marks.get('fidelity', {'aero': {'method': 'vlm'}}))}")
    return "\n".join(w) + "\n"


def write_import(converted: Converted, folder: Path, overwrite: bool = False) -> Path:
    """Write the imported aircraft.yaml and its airfoil files into `folder`. Nothing there is replaced
    unless `overwrite`: an existing file that differs is refused, naming it."""
    folder = Path(folder)
    target = folder / "aircraft.yaml"
    clashes = []
    if target.exists() and not overwrite:
        clashes.append(target)
    for name, source in converted.files.items():
        dest = folder / name
        if dest.exists() and not overwrite:
            same = dest.read_bytes() == (source.read_bytes() if isinstance(source, Path) else source.encode())
            if not same:
                clashes.append(dest)
    if clashes:
        raise FileExistsError(f"{clashes[0]} exists; pass --overwrite to replace it"
                              + (f" (and {len(clashes) - 1} more)" if len(clashes) > 1 else ""))
    (folder / "airfoils").mkdir(parents=True, exist_ok=True)
    for name, source in converted.files.items():
        dest = folder / name
        if isinstance(source, Path):
            shutil.copyfile(source, dest)
        else:
            dest.write_text(source)
    from .jsonout import write_atomic

    write_atomic(target, converted.text)
    return target


# ----------------------------------------------------------------------------- from a configuration


def avl_text(ac, folder: Path) -> tuple[str, dict[str, Path | str], list[str]]:
    """An .avl file of a loaded configuration (mdao.config.LoadedAircraft), in the file's own units, with
    the files it names (destination name in `folder` -> source path or text) and notes on what AVL
    cannot hold. Each control's span ends get a section of their own where they fall inside a segment
    (AVL controls run between sections), marked `#mdao: {"control_break": true}` so that an import
    drops them again; what AVL lacks travels in `#mdao:` comments (module docstring)."""
    from components.geometry.airfoils import Airfoil, load_airfoil

    config = ac.config
    notes: list[str] = []
    files: dict[str, Path | str] = {}
    marks = {"name": config.name, "units": config.units.length,
             "reference": config.reference.model_dump(), "flight": config.flight.model_dump(exclude_none=True),
             "fidelity": config.fidelity.model_dump(exclude_defaults=True)}
    if config.mass is not None:
        marks["mass"] = config.mass.model_dump()
    ref = config.reference
    w = [f"{MARK} {json.dumps(marks)}", config.name, "#Mach", _g(config.flight.mach), "#IYsym IZsym Zsym", "0 0 0",
         "#Sref Cref Bref", f"{_g(ref.area)} {_g(ref.chord)} {_g(ref.span)}", "#Xref Yref Zref",
         " ".join(_g(v) for v in ref.cg)]
    components = sorted({s.component for s in config.surfaces if s.component})
    base = ac.path.parent
    for surf in config.surfaces:
        surface_marks = {"role": surf.role, "panels": surf.panels.model_dump()}
        if surf.attach:
            surface_marks["attach"] = [a.model_dump(exclude_none=True) for a in surf.attach]
        if surf.component:
            surface_marks["component"] = surf.component
        p = surf.panels
        w += ["#" + "-" * 60, f"{MARK} {json.dumps(surface_marks)}", "SURFACE", surf.name, "#Nchordwise Cspace Nspanwise Sspace",
              f"{p.chordwise} 0.0"]
        if surf.component:
            w += ["COMPONENT", str(components.index(surf.component) + 1)]
        if surf.symmetric:
            w += ["YDUPLICATE", "0.0"]
        le = np.array([s.le for s in surf.sections])
        chord = np.array([s.chord for s in surf.sections])
        twist = np.array([s.twist for s in surf.sections])
        s_coord = spanwise_coordinate(le)
        eta = s_coord / s_coord[-1]
        # a control end within 1e-9 of a section is that section (the import writes 12 digits)
        stations = sorted({float(v) for c in surf.controls for v in c.eta if np.min(np.abs(eta - v)) > 1e-9})
        rows = [(float(e), k, None) for k, e in enumerate(eta)]
        for e in stations:
            k = int(np.clip(np.searchsorted(eta, e) - 1, 0, len(eta) - 2))
            rows.append((e, k, (e - eta[k]) / (eta[k + 1] - eta[k])))
        rows.sort(key=lambda r: r[0])
        # AVL's strips per segment: this lattice's strips whose control points fall in it (at least one)
        from components.geometry.surface import span_distribution

        cp_t = np.real(span_distribution(le, p.spanwise, p.spacing).cp_t)
        edges = np.array([r[0] for r in rows])
        per_segment = np.maximum(1, np.histogram(cp_t, bins=edges)[0])
        sspace = "1.0" if p.spacing == "cosine" else "0.0"
        for j, (e, k, u) in enumerate(rows):
            if u is None:
                point, c, t, airfoil = le[k], chord[k], twist[k], surf.sections[k].airfoil
                w += ["SECTION"]
            else:
                from components.geometry.surface import ruled_incidence

                point = le[k] + u * (le[k + 1] - le[k])
                c = chord[k] + u * (chord[k + 1] - chord[k])
                t = float(ruled_incidence(twist, chord, np.array([k]), np.array([u]))[0])
                airfoil = surf.sections[k].airfoil if u < 0.5 else surf.sections[k + 1].airfoil
                w += [f"{MARK} {json.dumps({'control_break': True})}", "SECTION"]
            spacing = f" {per_segment[j]} {sspace}" if j < len(per_segment) else ""
            w += ["#Xle Yle Zle Chord Ainc [Nspan Sspace]", f"{' '.join(_g(v) for v in point)} {_g(c)} {_g(t)}{spacing}"]
            w += _airfoil_lines(airfoil, base, folder, files, notes, surf.name, load_airfoil, Airfoil)
            for ctl in surf.controls:
                if ctl.eta[0] - 1e-9 <= e <= ctl.eta[1] + 1e-9:
                    w += ["CONTROL", "#name gain Xhinge XYZhvec SgnDup",
                          f"{ctl.name} {_g(ctl.gain)} {_g(ctl.hinge)} 0 0 0 {ctl.sign_dup}"]
    for body in config.bodies:
        name = safe_name(f"{body.name}_body", set()) + ".dat"
        r, L, nose, tail = body.max_diameter / 2, body.length, body.nose_length, body.tail_length
        profile = [(L, 0.0), (L - tail, r), (nose, r), (0.0, 0.0), (nose, -r), (L - tail, -r), (L, 0.0)]
        files[name] = f"{body.name} (body of revolution: cones over nose and tail)\n" + "\n".join(
            f"{_g(x)} {_g(y)}" for x, y in profile) + "\n"
        w += ["#" + "-" * 60, f"{MARK} {json.dumps({'role': body.role})}", "BODY", body.name, "#Nbody Bspace", "24 1.0"]
        if body.symmetric:
            w += ["YDUPLICATE", "0.0"]
        w += ["TRANSLATE", " ".join(_g(v) for v in body.position), "BFILE", name]
        notes.append(f"body '{body.name}': written as an AVL BODY (AVL models it by source and doublet lines; this "
                     f"project by {config.fidelity.aero.bodies} plates or slender-body terms)")
    return "\n".join(w) + "\n", files, notes


def _airfoil_lines(spec: str, base: Path, folder: Path, files, notes, surface: str, load_airfoil, Airfoil) -> list[str]:
    match = re.fullmatch(r"naca\s*-?\s*(\d{4})", spec.strip(), re.IGNORECASE)
    if match:
        return ["NACA", match.group(1)]
    shape = load_airfoil(spec, base)
    if not isinstance(shape, Airfoil):
        notes.append(f"surface '{surface}': '{spec}' is a polar table, which AVL cannot read: a flat camber line there")
        return []
    if re.fullmatch(r"naca\s*-?\s*\d{5}", spec.strip(), re.IGNORECASE):
        name = f"airfoils/{spec.strip().lower()}.dat"
        files[name] = f"{spec}\n" + "\n".join(f"{x:.8f} {y:.8f}" for x, y in zip(shape.x, shape.y)) + "\n"
    else:
        source = Path(spec) if Path(spec).is_absolute() else base / spec
        name = "airfoils/" + safe_name(source.name, set())
        files[name] = source
    return ["AFILE", name]


def write_avl(ac, out: Path, overwrite: bool = False) -> tuple[Path, list[str]]:
    """Write `<out>/<name>.avl` and its airfoil and body files; an existing file that differs is refused
    unless `overwrite`. Returns the file and the notes on what AVL cannot hold."""
    out = Path(out)
    text, files, notes = avl_text(ac, out)
    target = out / f"{ac.config.name}.avl"
    converted = Converted(text, notes, files)
    clashes = [target] if target.exists() and not overwrite and target.read_text() != text else []
    clashes += [out / n for n, src in files.items() if (out / n).exists() and not overwrite
                and (out / n).read_bytes() != (src.read_bytes() if isinstance(src, Path) else src.encode())]
    if clashes:
        raise FileExistsError(f"{clashes[0]} exists; pass --overwrite to replace it")
    (out / "airfoils").mkdir(parents=True, exist_ok=True)
    for name, src in files.items():
        if isinstance(src, Path):
            shutil.copyfile(src, out / name)
        else:
            (out / name).write_text(src)
    from .jsonout import write_atomic

    write_atomic(target, converted.text)
    return target, notes
