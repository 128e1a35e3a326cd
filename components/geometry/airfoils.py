"""Airfoil shapes: NACA 4- and 5-digit generators, Selig/Lednicer coordinate files, polar-table files.

Coordinates are non-dimensional (x/c, y/c), returned in Selig order: from the trailing edge over the
upper surface to the leading edge and back along the lower surface. The mean camber line is what the
lattice needs (camber slope at control points); the full contour is what the panel code needs.

References: Abbott & von Doenhoff, *Theory of Wing Sections* (1959), sec. 6.4 (4-digit) and 6.6
(5-digit, with the mean-line constants m, k1 and, for reflexed lines, k2/k1 tabulated there).
The thickness form uses the closed-trailing-edge coefficient -0.1036 so every section has a sharp TE.
"""
from __future__ import annotations

import csv
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from components.files import TextFileError, excerpt, read_text

NACA_PATTERN = re.compile(r"^naca\s*-?\s*(\d{4}|\d{5})$", re.IGNORECASE)

# 5-digit mean lines, design cl = 0.3 (first digit 2): p -> (m, k1) standard; (m, k1, k2/k1) reflexed.
_FIVE_DIGIT_STANDARD = {1: (0.0580, 361.40), 2: (0.1260, 51.640), 3: (0.2025, 15.957), 4: (0.2900, 6.643), 5: (0.3910, 3.230)}
_FIVE_DIGIT_REFLEXED = {
    2: (0.1300, 51.990, 0.000764),
    3: (0.2170, 15.793, 0.00677),
    4: (0.3180, 6.520, 0.0303),
    5: (0.4410, 3.191, 0.1355),
}


class AirfoilError(ValueError):
    """An airfoil designation or file that cannot be used; the message says why."""


@dataclass(frozen=True)
class Airfoil:
    """A section shape. `x`, `y` in Selig order (TE -> upper -> LE -> lower -> TE), chord-normalised."""

    name: str
    x: np.ndarray
    y: np.ndarray
    mean_line: tuple[np.ndarray, np.ndarray] | None = None  # (x/c, z/c) where the shape is defined by one

    def camber_line(self, x_over_c: np.ndarray) -> np.ndarray:
        """Mean camber height z/c at the given x/c: the defining mean line of generated sections, else
        the average of the upper and lower surfaces at equal x/c (as AVL does for coordinate files)."""
        if self.mean_line is not None:
            return np.interp(x_over_c, *self.mean_line)
        upper, lower = split_surfaces(self.x, self.y)
        return 0.5 * (np.interp(x_over_c, *upper) + np.interp(x_over_c, *lower))

    def camber_slope(self, x_over_c: np.ndarray, dx: float = 1e-3) -> np.ndarray:
        """d(z/c)/d(x/c) of the mean camber line, by central difference on the interpolated line."""
        xc = np.clip(np.asarray(x_over_c, dtype=float), dx, 1.0 - dx)
        return (self.camber_line(xc + dx) - self.camber_line(xc - dx)) / (2.0 * dx)

    @property
    def thickness(self) -> float:
        """Maximum thickness t/c."""
        upper, lower = split_surfaces(self.x, self.y)
        xs = np.linspace(0.0, 1.0, 401)
        return float(np.max(np.interp(xs, *upper) - np.interp(xs, *lower)))


def split_surfaces(x: np.ndarray, y: np.ndarray) -> tuple[tuple[np.ndarray, np.ndarray], tuple[np.ndarray, np.ndarray]]:
    """Upper and lower surfaces, each as (x ascending, y), from Selig-ordered coordinates."""
    i_le = int(np.argmin(x))
    xu, yu = x[: i_le + 1][::-1], y[: i_le + 1][::-1]
    xl, yl = x[i_le:], y[i_le:]
    if np.mean(yu) < np.mean(yl):  # clockwise file: swap so 'upper' really is the upper surface
        (xu, yu), (xl, yl) = (xl, yl), (xu, yu)
    return (xu, yu), (xl, yl)


def naca(designation: str, n_points: int = 161) -> Airfoil:
    """NACA 4- or 5-digit section with cosine-spaced points and a closed (sharp) trailing edge."""
    match = NACA_PATTERN.match(designation.strip())
    if not match:
        raise AirfoilError(f"'{designation}' is not a NACA 4- or 5-digit designation (e.g. naca2412, naca23015)")
    digits = match.group(1)
    beta = np.linspace(0.0, np.pi, (n_points + 1) // 2)
    xc = 0.5 * (1.0 - np.cos(beta))
    t = int(digits[-2:]) / 100.0
    if t <= 0:
        raise AirfoilError(f"'{designation}': thickness digits must be > 0")
    if len(digits) == 4:
        yc, dyc = _four_digit_camber(xc, int(digits[0]) / 100.0, int(digits[1]) / 10.0, designation)
    else:
        yc, dyc = _five_digit_camber(xc, digits, designation)
    return _with_thickness(f"NACA {digits}", xc, yc, dyc, t)


def four_digit(camber: float, camber_position: float, thickness: float, n_points: int = 161) -> Airfoil:
    """A NACA 4-digit section of any (not only whole-percent) camber, camber position and thickness, as
    OpenVSP's FOUR_SERIES curve is given: fractions of the chord."""
    beta = np.linspace(0.0, np.pi, (n_points + 1) // 2)
    xc = 0.5 * (1.0 - np.cos(beta))
    yc, dyc = _four_digit_camber(xc, camber, camber_position, "four-series")
    return _with_thickness(f"NACA 4-series {camber:.4g}/{camber_position:.4g}/{thickness:.4g}", xc, yc, dyc, thickness)


def _with_thickness(name, xc, yc, dyc, t) -> Airfoil:
    # Closed-TE thickness form (last coefficient -0.1036 instead of -0.1015).
    yt = 5.0 * t * (0.2969 * np.sqrt(xc) - 0.1260 * xc - 0.3516 * xc**2 + 0.2843 * xc**3 - 0.1036 * xc**4)
    theta = np.arctan(dyc)
    xu, yu = xc - yt * np.sin(theta), yc + yt * np.cos(theta)
    xl, yl = xc + yt * np.sin(theta), yc - yt * np.cos(theta)
    x = np.concatenate([xu[::-1], xl[1:]])
    y = np.concatenate([yu[::-1], yl[1:]])
    return Airfoil(name=name, x=x, y=y, mean_line=(xc, yc))


def _four_digit_camber(xc, m, p, designation):
    if m == 0:
        return np.zeros_like(xc), np.zeros_like(xc)
    if not 0 < p < 1:
        raise AirfoilError(f"'{designation}': a cambered 4-digit section needs a camber position digit 1-9")
    fore = xc < p
    yc = np.where(fore, m / p**2 * (2 * p * xc - xc**2), m / (1 - p) ** 2 * (1 - 2 * p + 2 * p * xc - xc**2))
    dyc = np.where(fore, 2 * m / p**2 * (p - xc), 2 * m / (1 - p) ** 2 * (p - xc))
    return yc, dyc


def _five_digit_camber(xc, digits, designation):
    design_cl_scale = int(digits[0]) / 2.0  # tables are for design cl 0.3 (first digit 2)
    p_digit, reflex = int(digits[1]), int(digits[2])
    if reflex == 0 and p_digit in _FIVE_DIGIT_STANDARD:
        m, k1 = _FIVE_DIGIT_STANDARD[p_digit]
        fore = xc < m
        yc = np.where(fore, k1 / 6 * (xc**3 - 3 * m * xc**2 + m**2 * (3 - m) * xc), k1 * m**3 / 6 * (1 - xc))
        dyc = np.where(fore, k1 / 6 * (3 * xc**2 - 6 * m * xc + m**2 * (3 - m)), -k1 * m**3 / 6)
    elif reflex == 1 and p_digit in _FIVE_DIGIT_REFLEXED:
        m, k1, k21 = _FIVE_DIGIT_REFLEXED[p_digit]
        fore = xc < m
        yc = np.where(
            fore,
            k1 / 6 * ((xc - m) ** 3 - k21 * (1 - m) ** 3 * xc - m**3 * xc + m**3),
            k1 / 6 * (k21 * (xc - m) ** 3 - k21 * (1 - m) ** 3 * xc - m**3 * xc + m**3),
        )
        dyc = np.where(
            fore,
            k1 / 6 * (3 * (xc - m) ** 2 - k21 * (1 - m) ** 3 - m**3),
            k1 / 6 * (3 * k21 * (xc - m) ** 2 - k21 * (1 - m) ** 3 - m**3),
        )
    else:
        raise AirfoilError(f"'{designation}': unsupported 5-digit mean line '{digits[:3]}' (second digit 1-5, third 0 or 1)")
    return design_cl_scale * yc, design_cl_scale * dyc


def read_coordinates(path: Path) -> Airfoil:
    """Read a Selig (TE-upper-LE-lower-TE) or Lednicer (counts line, upper LE->TE, lower LE->TE) file."""
    try:
        lines = read_text(path, "airfoil file").splitlines()
    except TextFileError as exc:
        raise AirfoilError(str(exc)) from None
    name = lines[0].strip() if lines else ""
    rows = []
    for line in lines[1:]:
        parts = line.replace(",", " ").split()
        if not parts:
            continue
        try:
            values = [float(p) for p in parts[:2]]
        except ValueError:
            raise AirfoilError(f"airfoil file '{path}': line '{excerpt(line)}' is not two numbers") from None
        if len(values) != 2:
            raise AirfoilError(f"airfoil file '{path}': line '{excerpt(line)}' is not two numbers")
        rows.append(values)
    if len(rows) < 5:
        raise AirfoilError(f"airfoil file '{path}': fewer than 5 coordinate points")
    data = np.array(rows)
    if not np.all(np.isfinite(data)):
        raise AirfoilError(f"airfoil file '{path}': non-finite coordinates")
    if data[0, 0] > 1.5 and data[0, 1] > 1.5:  # Lednicer: first row holds the point counts
        n_up, n_lo = int(data[0, 0]), int(data[0, 1])
        pts = data[1:]
        if len(pts) != n_up + n_lo:
            raise AirfoilError(f"Lednicer file '{path}': header says {n_up}+{n_lo} points, found {len(pts)}")
        upper, lower = pts[:n_up], pts[n_up:]
        x = np.concatenate([upper[::-1, 0], lower[1:, 0] if np.allclose(lower[0], upper[0]) else lower[:, 0]])
        y = np.concatenate([upper[::-1, 1], lower[1:, 1] if np.allclose(lower[0], upper[0]) else lower[:, 1]])
    else:
        x, y = data[:, 0], data[:, 1]
    i_le = int(np.argmin(x))
    if 0 < i_le < len(x) - 1 and np.mean(y[:i_le]) < np.mean(y[i_le:]):
        x, y = x[::-1], y[::-1]  # clockwise file (lower surface first): store in Selig order
    chord = x.max() - x.min()
    if chord <= 0:
        raise AirfoilError(f"airfoil file '{path}': zero chord")
    x0 = x[np.argmin(x)]
    y0 = y[np.argmin(x)]
    return Airfoil(name=name or Path(path).stem, x=(x - x0) / chord, y=(y - y0) / chord)


@dataclass(frozen=True)
class PolarTable:
    """A 2D polar from a CSV file: columns alpha (deg), cl, and optionally cd, cm, re, mach."""

    name: str
    columns: dict[str, np.ndarray]

    def camber_slope(self, x_over_c):
        """A polar table carries no shape: the lattice treats it as an uncambered section."""
        return np.zeros_like(np.asarray(x_over_c, dtype=float))


def read_polar_table(path: Path) -> PolarTable:
    """A polar table CSV, checked as a section's polar must be: at least 3 rows of finite numbers,
    alpha strictly increasing (no repeated angle), cd >= 0 where there is a cd column, and alpha in
    degrees (lift rising faster than 0.5 per unit of the alpha column is no airfoil's in degrees:
    thin-airfoil theory gives 0.11 per degree, 6.3 per radian; a fall, past stall, may be abrupt)."""
    try:
        text = read_text(path, "polar table")
    except TextFileError as exc:
        raise AirfoilError(str(exc)) from None
    rows = [r for r in csv.reader(line for line in text.splitlines() if not line.lstrip().startswith("#")) if r]
    if len(rows) < 4:
        raise AirfoilError(f"polar table '{path}': needs a header and at least 3 rows (it has {max(len(rows) - 1, 0)})")
    header = [h.strip().lower() for h in rows[0]]
    for required in ("alpha", "cl"):
        if required not in header:
            raise AirfoilError(f"polar table '{path}': no '{required}' column (header: {excerpt(', '.join(header))})")
    values = []
    for number, row in enumerate(rows[1:], start=2):
        try:
            values.append([float(v) for v in row])
        except ValueError:
            raise AirfoilError(f"polar table '{path}': row {number}: '{excerpt(','.join(row))}' is not all numbers") from None
        if len(row) != len(header):
            raise AirfoilError(f"polar table '{path}': row {number} has {len(row)} columns, the header {len(header)}")
    values = np.array(values)
    columns = {h: values[:, i] for i, h in enumerate(header)}
    bad = np.flatnonzero(~np.all(np.isfinite(values), axis=1))
    if len(bad):
        raise AirfoilError(f"polar table '{path}': row {bad[0] + 2}: a value is not finite (nan or inf)")
    alpha, cl = columns["alpha"], columns["cl"]
    steps = np.diff(alpha)
    if np.any(steps <= 0):
        k = int(np.flatnonzero(steps <= 0)[0])
        raise AirfoilError(f"polar table '{path}': alpha must increase row by row (row {k + 3}: {alpha[k + 1]:g} after "
                           f"{alpha[k]:g})")
    if "cd" in columns and np.any(columns["cd"] < 0):
        k = int(np.flatnonzero(columns["cd"] < 0)[0])
        raise AirfoilError(f"polar table '{path}': row {k + 2}: cd {columns['cd'][k]:g} is negative")
    slope = np.max(np.diff(cl) / steps)
    if slope > 0.5:
        raise AirfoilError(f"polar table '{path}': the lift slope reaches {slope:.2f} per unit of alpha; alpha must be "
                           "in degrees (is the column in radians?)")
    return PolarTable(name=Path(path).stem, columns=columns)


def is_polar_table(path: Path) -> bool:
    return Path(path).suffix.lower() in (".csv", ".polar")


def load_airfoil(spec: str, base_dir: Path | None = None) -> Airfoil | PolarTable:
    """Resolve an airfoil string: a NACA designation, a coordinate file or a polar-table file."""
    if NACA_PATTERN.match(spec.strip()):
        return naca(spec)
    if spec.strip().lower().startswith("naca") and not Path(spec).suffix:
        raise AirfoilError(f"'{spec}' is not a NACA 4- or 5-digit designation (e.g. naca2412, naca23015)")
    path = Path(spec)
    if base_dir is not None and not path.is_absolute():
        path = Path(base_dir) / path
    if not path.is_file():
        raise AirfoilError(f"airfoil file '{spec}' not found (looked for {path})")
    return read_polar_table(path) if is_polar_table(path) else read_coordinates(path)
