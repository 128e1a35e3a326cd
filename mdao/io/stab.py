"""The `.stab` stability file in VSPAERO's own layout, a reader that parses it as OpenVSP does, the CSV
table and the JSON summary.

The layout is VSPAERO 6's (`CalculateStabilityDerivatives` in src/vsp_aero/Solver/vspaero.C and
`VSP_SOLVER::WriteCaseHeader`, OpenVSP 3.19-3.50): a case header of name-value-unit lines after a line
of 185 asterisks; the table of cases (Base_Aero, then each variable perturbed); the derivative table
`Coef Total Alpha Beta p q r Mach U ConGrp_1 ...`; and the `# Result` block with SM and X_np. It is
written in VSPAERO's axes, not this project's:
- CFx, CFy, CFz and CMx, CMy, CMz in the geometry axes (x aft, y right, z up), so CFz is about +CL;
- CL, CD, CS in wind axes; CMl = -CMx, CMm = CMy, CMn = -CMz (body-axis roll, pitch and yaw moments,
  positive right wing down, nose up, nose right);
- derivatives per radian of alpha and beta, per unit p b/2V, q c/2V, r b/2V (body rates, VSPAERO's
  "per rad" of its rate columns), per unit Mach, per unit u/V (M dC/dM, VSPAERO's U column), and per
  radian of each control group's deflection (this project's per-degree values x 180/pi);
- lengths in the configuration's unit (VSPAERO's Lunit), the density in slug/ft^3 or kg/m^3 (Munit =
  slug with feet, kg with metres), the speed in Lunit/s: one unit system in one header. The top
  comment lines say which.
Two departures, both invisible to a token reader such as OpenVSP's: values carry 10 decimals instead of
VSPAERO's 7, so that the file round-trips to 1e-9; and a column this model has no derivative for (the
lifting line's Mach and U) holds `n/a`, which OpenVSP keeps as a string. VSPAERO has no alpha-dot
column: the alpha-dot derivatives are in the CSV and JSON files.
Perturbation cases are first-order from the derivatives (VSPAERO solves each perturbed case); their
deltas are 1 deg of alpha and beta, 0.01 of p b/2V, q c/2V and r b/2V (written as rad/s), 0.01 of
Mach and 1 deg of each control.
"""
from __future__ import annotations

import csv
import io
import math
import re
from dataclasses import dataclass, field
from pathlib import Path

from components.stability import COEFFICIENTS

from ..config.loader import length_factor
from .jsonout import dumps, write_atomic

CASE_HEADER = "*" * 185  # OpenVSP's reader recognises a case header by this exact line
SLUG = 14.593902937206364  # kg
# VSPAERO's coefficient rows and how each comes from this project's (body axes x forward, z down)
ROWS = (("CFx", "CFx", -1.0), ("CFy", "CFy", 1.0), ("CFz", "CFz", -1.0),
        ("CMx", "CMx", -1.0), ("CMy", "CMy", 1.0), ("CMz", "CMz", -1.0),
        ("CL", "CL", 1.0), ("CD", "CD", 1.0), ("CS", "CS", 1.0),
        ("CMl", "CMx", 1.0), ("CMm", "CMy", 1.0), ("CMn", "CMz", 1.0))
# VSPAERO's derivative columns: (column, this project's variable, per-unit scale, units row)
COLUMNS = (("Alpha", "alpha", 1.0, "rad"), ("Beta", "beta", 1.0, "rad"), ("p", "p", 1.0, "rad"),
           ("q", "q", 1.0, "rad"), ("r", "r", 1.0, "rad"), ("Mach", "mach", 1.0, "M"), ("U", "u", 1.0, "u"))
CASES = (("Alpha", "alpha", 1.0, "deg"), ("Beta", "beta", 1.0, "deg"), ("Roll__Rate", "p", 0.01, "rad/Tunit"),
         ("Pitch_Rate", "q", 0.01, "rad/Tunit"), ("Yaw___Rate", "r", 0.01, "rad/Tunit"),
         ("Mach", "mach", 0.01, "no_unit"))
NUMBER = "{:16.10f}"
NOT_MODELLED = "n/a"


def vspaero_value(base_or_derivatives: dict, row: str) -> float:
    """A VSPAERO row's value from this project's coefficients (a dict coefficient -> value)."""
    source, sign = next((s, k) for r, s, k in ROWS if r == row)
    return sign * base_or_derivatives[source]


def _units(ac):
    L = length_factor(ac.config)
    length = ac.config.units.length
    mass, mass_unit = (SLUG, "slug") if length == "ft" else (1.0, "kg")
    return L, length, mass, mass_unit


def _number(value) -> str:
    return f"{NOT_MODELLED:>16}" if value is None else NUMBER.format(value)


def case_header(ac, ref, mach: float, alpha: float, beta: float, density: float, speed: float) -> list[str]:
    """VSPAERO's case header (WriteCaseHeader): the asterisk line, then name-value-unit lines in the
    configuration's units (SI reference, density and speed in; one unit system, see the module)."""
    L, _, mass, _ = _units(ac)
    header = [("Sref_", ref.area / L**2, "Lunit^2"), ("Cref_", ref.chord / L, "Lunit"), ("Bref_", ref.span / L, "Lunit"),
              ("Xcg_", ref.point[0] / L, "Lunit"), ("Ycg_", ref.point[1] / L, "Lunit"),
              ("Zcg_", ref.point[2] / L, "Lunit"), ("Mach_", mach, "no_unit"), ("AoA_", alpha, "deg"),
              ("Beta_", beta, "deg"), ("Rho_", density / mass * L**3, "Munit/Lunit^3"),
              ("Vinf_", speed / L, "Lunit/Tunit"), ("Roll__Rate", 0.0, "rad/Tunit"),
              ("Pitch_Rate", 0.0, "rad/Tunit"), ("Yaw___Rate", 0.0, "rad/Tunit")]
    return [CASE_HEADER, "", f"{'# Name':<20} {'Value   ':>12} {'  Units':<20}"] + [
        f"{name:<20} {NUMBER.format(value):>12} {unit:<20}" for name, value, unit in header]


def stab_text(st) -> str:
    """The `.stab` file of a stability study (mdao.studies.stability.StabilityStudy)."""
    ac, r, ref = st.aircraft, st.result, st.result.reference
    L, length, mass, mass_unit = _units(ac)
    speed = st.flight.speed
    lines = [f"# mdao stability: {ac.name} ({ac.path}), {st.fidelity} ({r.compressibility}), {st.panels} "
             f"{'panels' if st.fidelity == 'vlm' else 'stations'}",
             f"# Lunit = {length}, Munit = {mass_unit}, Tunit = s; VSPAERO's geometry axes (x aft, y right, z up); "
             "moments about Xcg_, Ycg_, Zcg_", ""]
    lines += case_header(ac, ref, r.mach, r.condition.alpha, r.condition.beta, st.flight.density, speed)
    lines += ["", "#", "Case                   Delta    Units    " + "".join(f"{row:>17}" for row, _, _ in ROWS), "#"]
    base = {row: vspaero_value(r.base, row) for row, _, _ in ROWS}
    computed = set(r.variables())

    def derivative(row: str, variable: str):
        if variable not in computed:
            return None
        return vspaero_value({c: r.derivatives[(c, variable)] for c in COEFFICIENTS}, row)

    def case_line(name, delta, unit, values):
        label = f"{name:<22} +{delta:5.3f} {unit:<9}"
        return f"{label:<39} " + "".join(" " + _number(v) for v in values)

    lines.append(case_line("Base_Aero", 0.0, "n/a", base.values()))
    rate_scale = {"p": 2 * speed / ref.span, "q": 2 * speed / ref.chord, "r": 2 * speed / ref.span}
    for name, variable, delta, unit in CASES:
        if variable not in computed:
            continue
        step = math.radians(delta) if variable in ("alpha", "beta") else delta
        shown = delta * rate_scale.get(variable, 1.0)  # rates as VSPAERO prints them, rad/s
        lines.append(case_line(name, shown, unit, [base[row] + derivative(row, variable) * step for row in base]))
    for control in r.controls:
        variable = f"d:{control}"
        lines.append(case_line(control, 1.0, "deg", [base[row] + derivative(row, variable) for row in base]))
    n_controls = len(r.controls)
    lines += ["#", "#",
              "#             Base    Derivative:" + " " * 80 + "             " * n_controls,
              "#             Aero" + "".join(f"{'wrt':>17}" for _ in range(len(COLUMNS) + n_controls)),
              f"{'Coef':<7}{'Total':>16}" + "".join(f"{c:>17}" for c, *_ in COLUMNS)
              + "".join(f"{'ConGrp_' + str(k + 1):>17}" for k in range(n_controls)),
              f"#{'-':>22}" + "".join(f"{'per':>17}" for _ in range(len(COLUMNS) + n_controls)),
              f"#{'-':>22}" + "".join(f"{u:>17}" for *_, u in COLUMNS) + "".join(f"{'rad':>17}" for _ in range(n_controls)),
              "#"]
    per_radian = 180.0 / math.pi
    for row in base:
        values = [derivative(row, variable) for _, variable, _, _ in COLUMNS]
        values += [derivative(row, f"d:{c}") * per_radian for c in r.controls]
        lines.append(f"{row:<7}{_number(base[row])}" + "".join(" " + _number(v) for v in values))
    lines += ["#", "#", "#", f"{'# Result':<20} {'Value   ':>12} {'  Units':<20}"]
    if r.static_margin is not None:
        lines.append(f"{'SM':<20} {NUMBER.format(r.static_margin):>12} {'no_unit':<20}")
    lines += [f"{'X_np':<20} {NUMBER.format(r.x_np / L):>12} {'Lunit':<20}", "#", "#", "#", ""]
    return "\n".join(lines)


@dataclass
class StabFile:
    """A `.stab` file as OpenVSP's reader (VSPAEROMgr::ReadStabFile) sees it: the case header's
    name-value pairs, the case table and the derivative table (row -> column -> value; a value that is
    not a number stays a string), the results (SM, X_np), and the control groups in ConGrp order (their
    names from the case table)."""

    header: dict = field(default_factory=dict)
    cases: dict = field(default_factory=dict)
    derivatives: dict = field(default_factory=dict)
    results: dict = field(default_factory=dict)
    controls: list = field(default_factory=list)
    comments: list = field(default_factory=list)

    def flat(self) -> dict:
        """OpenVSP's result names: FC_<name> for the header, <row>_<column> for the tables, with each
        ConGrp_N column under its control group's name, and SM, X_np."""
        out = {f"FC_{k}": v for k, v in self.header.items()}
        for table in (self.cases, self.derivatives):
            for row, columns in table.items():
                out.update({f"{row}_{self._group_name(col)}": v for col, v in columns.items()})
        out.update(self.results)
        return out

    def _group_name(self, column: str) -> str:
        m = re.fullmatch(r"ConGrp_(\d+)", column)
        return self.controls[int(m.group(1)) - 1] if m and int(m.group(1)) <= len(self.controls) else column


_SEPARATORS = re.compile(r"[ :,\t\n()]+")
_HEADER_SEPARATORS = re.compile(r"[ :,\t\n]+")


def _tokens(line: str, pattern=_SEPARATORS) -> list[str]:
    return [t for t in pattern.split(line) if t]


def _value(token: str):
    try:
        return float(token)
    except ValueError:
        return token


def read_stab(text: str) -> StabFile:
    """Parse a `.stab` text by OpenVSP's rules: tokens split on blanks, ':', ',' and parentheses; a
    case header after the asterisk line, up to its first blank line, taking lines of three tokens;
    comment lines (#) skipped; a table begins at a line whose token count differs from the current
    table's header and continues while rows have that count; the `# Result` block's three-token
    lines. Raises ValueError when there is no case header."""
    out = StabFile()
    lines = text.splitlines()
    i, table, which = 0, None, None
    started = False
    while i < len(lines):
        line = lines[i]
        tokens = _tokens(line)
        i += 1
        if tokens == [CASE_HEADER]:
            started = True
            while i < len(lines) and not _tokens(lines[i], _HEADER_SEPARATORS):
                i += 1
            while i < len(lines) and _tokens(lines[i], _HEADER_SEPARATORS):
                parts = _tokens(lines[i], _HEADER_SEPARATORS)
                if not parts[0].startswith("#") and len(parts) == 3 and isinstance(_value(parts[1]), float):
                    out.header[parts[0]] = float(parts[1])
                i += 1
            continue
        if not started:
            if line.startswith("#"):
                out.comments.append(line[1:].strip())
            continue
        if len(tokens) == 4 and tokens[:2] == ["#", "Result"]:
            while i < len(lines) and not lines[i].startswith("#"):
                parts = _tokens(lines[i])
                if len(parts) == 3 and isinstance(_value(parts[1]), float):
                    out.results[parts[0]] = float(parts[1])
                i += 1
            continue
        if not tokens or tokens[0].startswith("#"):
            continue
        if table is None or len(tokens) != len(table):
            table = tokens
            which = out.cases if tokens[0] == "Case" else out.derivatives if tokens[0] == "Coef" else {}
            continue
        which[tokens[0]] = {column: _value(t) for column, t in zip(table[1:], tokens[1:])}
    if not started:
        raise ValueError("no VSPAERO case header (a line of 185 '*') in the .stab text")
    standard = {name for name, *_ in CASES} | {"Base_Aero"}
    out.controls = [name for name in out.cases if name not in standard]
    return out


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
    """The `.stab` (VSPAERO), `.st` (AVL), CSV and JSON files of a stability study."""
    from ..studies.stability import summary
    from .avl import st_text

    folder.mkdir(parents=True, exist_ok=True)
    r = st.result
    stem = f"{st.aircraft.name}_a{r.condition.alpha:g}_m{r.mach:g}_{st.fidelity}_{r.compressibility}"
    paths = [folder / f"{stem}.stab", folder / f"{stem}.st", folder / f"{stem}.csv", folder / f"{stem}.json"]
    text = dumps(summary(st), "stability derivatives", indent=2)  # first: a non-finite result writes nothing
    for path, content in zip(paths, (stab_text(st), st_text(st), stab_csv(st), text + "\n")):
        write_atomic(path, content)
    return paths
