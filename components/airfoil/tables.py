"""Viscous polar tables over angle, Reynolds number and Mach number, with a disk cache.

A table is computed once per (section geometry, Re, Mach, n_crit, forced transition, angles, panel
count, solver version) and stored as JSON under the cache folder, so that studies that re-read the
same sections (the lifting line at every design point, optimisers) pay for each polar once.
`mdao.io.polar_csv.write_table_csv` writes them as the CSV the lifting line reads.
"""

from __future__ import annotations

import hashlib
import json
import os
from pathlib import Path

import numpy as np

from .panels import PanelAirfoil
from .polar import viscous_polar, viscous_rows

# bump when a change to the viscous solver changes its results, so that old tables are not reused
SOLVER_VERSION = "viscous-4"
TABLE_COLUMNS = ("alpha", "cl", "cd", "cm", "cdp", "cdf", "xtr_upper", "xtr_lower", "re", "mach")


def default_cache_dir() -> Path:
    """$MDAO_AERO_CACHE, else $XDG_CACHE_HOME/mdao-aero/polars, else ~/.cache/mdao-aero/polars."""
    if os.environ.get("MDAO_AERO_CACHE"):
        return Path(os.environ["MDAO_AERO_CACHE"])
    base = Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache"))
    return base / "mdao-aero" / "polars"


def table_key(panel: PanelAirfoil, reynolds: float, mach: float, ncrit: float, xtr, alphas,
              post_stall: bool = False) -> str:
    """Hash of everything a polar depends on: panel nodes (to 1e-9 chord), flow and solver settings."""
    digest = hashlib.sha256()
    digest.update(np.round(panel.nodes, 9).tobytes())
    settings = {"re": float(reynolds), "mach": float(mach), "ncrit": float(ncrit),
                "xtr": [float(x) for x in xtr], "alpha": [round(float(a), 9) for a in alphas],
                "version": SOLVER_VERSION, "post_stall": bool(post_stall)}
    digest.update(json.dumps(settings, sort_keys=True).encode())
    return digest.hexdigest()[:24]


def cached_polar(panel: PanelAirfoil, reynolds: float, alphas, ncrit: float = 11.0,
                 xtr=(1.0, 1.0), mach: float = 0.0, cache_dir: Path | None = None,
                 progress=None, post_stall: bool = False, warn=None) -> tuple[list[dict], bool]:
    """Polar rows (see `viscous_rows`) and whether they came from the cache. cache_dir=None uses
    `default_cache_dir()`; pass False to neither read nor write the cache.

    An entry is used only if it is whole and unchanged: its checksum matches its points, it holds one
    row per requested angle with the keys the rows have, and every converged row is finite. Anything
    else (a truncated or edited file, a NaN served as converged) is recomputed and replaced, and
    `warn(message)` (default: warnings.warn) says so. A cache that cannot be written is a warning,
    never a lost result. Each process writes its own temporary file and renames it over the entry, so
    two processes computing the same polar cannot interleave their writes."""
    import warnings

    warn = warn or (lambda message: warnings.warn(message, stacklevel=3))
    alphas = [float(a) for a in np.atleast_1d(alphas)]
    path = None
    if cache_dir is not False:
        folder = Path(cache_dir) if cache_dir else default_cache_dir()
        path = folder / f"{table_key(panel, reynolds, mach, ncrit, xtr, alphas, post_stall)}.json"
        if path.is_file():
            problem = None
            try:
                entry = json.loads(path.read_text())
                problem = _entry_problem(entry, alphas)
            except (OSError, ValueError, TypeError, AttributeError) as exc:
                problem = f"unreadable ({type(exc).__name__})"
            if problem is None:
                return entry["points"], True
            warn(f"polar cache entry {path.name}: {problem}; recomputed")
    rows = [{**row, "re": float(reynolds), "mach": float(mach)}
            for row in viscous_rows(viscous_polar(panel, reynolds, alphas, ncrit, tuple(xtr), mach, progress,
                                                  post_stall))]
    if path is not None:
        points = json.dumps(rows, allow_nan=True, sort_keys=True)
        entry = {"re": reynolds, "mach": mach, "ncrit": ncrit, "xtr": list(xtr), "version": SOLVER_VERSION,
                 "post_stall": bool(post_stall), "points": rows, "sha256": hashlib.sha256(points.encode()).hexdigest()}
        tmp = path.with_name(f".{path.stem}.{os.getpid()}.tmp")
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            tmp.write_text(json.dumps(entry, allow_nan=True))
            tmp.replace(path)
        except OSError as exc:
            warn(f"polar cache {path.parent}: not written ({exc.strerror}); the polar is used as computed")
            if tmp.parent.is_dir():
                tmp.unlink(missing_ok=True)
    return rows, False


ROW_KEYS = ("alpha_deg", "cl", "cd", "cdp", "cdf", "cm", "xtr_upper", "xtr_lower", "converged")


def _entry_problem(entry, alphas) -> str | None:
    """Why a cache entry must not be used, or None."""
    import math

    if not isinstance(entry, dict) or not isinstance(entry.get("points"), list):
        return "not a polar entry"
    if "sha256" not in entry:
        return "written without a checksum (by an earlier version)"
    points = entry["points"]
    digest = hashlib.sha256(json.dumps(points, allow_nan=True, sort_keys=True).encode()).hexdigest()
    if entry.get("sha256") != digest:
        return "checksum does not match its points (edited or truncated)"
    if len(points) != len(alphas) or any(not isinstance(p, dict) or any(k not in p for k in ROW_KEYS) for p in points):
        return "rows do not match the requested angles"
    for p in points:
        if p["converged"] and not all(isinstance(p[k], (int, float)) and math.isfinite(p[k])
                                      for k in ("alpha_deg", "cl", "cd", "cm")):
            return f"alpha {p['alpha_deg']}: a converged point that is not finite"
    return None


# section polars for the lifting line (fidelity.airfoil.method viscous_panel): the angles span stall, the Reynolds
# numbers bracket the section's own (the lifting line interpolates in log Re between tables)
LIFTING_LINE_ALPHAS = tuple(float(a) for a in np.arange(-8.0, 22.01, 1.0))
LIFTING_LINE_RE_FACTORS = (0.6, 1.6)
MIN_CONVERGED_POINTS = 12


def section_tables(shape, reynolds: float, ncrit: float = 11.0, mach: float = 0.0,
                   cache_dir: Path | None = None, progress=None, post_stall: bool = False):
    """(PolarTable, Re) pairs computed for a section shape at Reynolds numbers bracketing `reynolds`,
    from converged points only. Raises ValueError when too few points converge for a table."""
    from components.geometry.airfoils import PolarTable

    from .polar import panel_airfoil

    panel = panel_airfoil(shape)
    tables = []
    for factor in LIFTING_LINE_RE_FACTORS:
        re = float(reynolds) * factor
        rows, _ = cached_polar(panel, re, LIFTING_LINE_ALPHAS, ncrit, (1.0, 1.0), mach, cache_dir, progress,
                               post_stall)
        good = [r for r in rows if r["converged"]]
        if len(good) < MIN_CONVERGED_POINTS:
            raise ValueError(f"section '{shape.name}' at Re {re:.3g}: only {len(good)} of {len(rows)} polar "
                             f"points converged, too few for a table")
        columns = {"alpha": np.array([r["alpha_deg"] for r in good]), "cl": np.array([r["cl"] for r in good]),
                   "cd": np.array([r["cd"] for r in good]), "cm": np.array([r["cm"] for r in good])}
        tables.append((PolarTable(name=f"{shape.name} Re {re:.3g}", columns=columns), re))
    return tuple(tables)
