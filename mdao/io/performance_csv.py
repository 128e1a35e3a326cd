"""CSV files of the performance stage: the trimmed polar and the speed polar, one row per point,
untrimmed points kept with their reason."""
from __future__ import annotations

import csv
import io
from pathlib import Path

from .jsonout import write_atomic

TRIMMED_COLUMNS = ("alpha", "trimmed", "deflection", "CL", "CD", "Cm", "L_over_D", "CDi", "CDp", "CD_friction",
                   "CD_form", "CD_interference", "CD_wave", "reason")
SPEED_COLUMNS = ("speed_kmh", "trimmed", "sink", "glide_ratio", "alpha", "deflection", "CL", "CD", "reason")


def _write(path: Path, columns, rows) -> Path:
    """The table written whole (write_atomic): a killed run never leaves half a CSV."""
    handle = io.StringIO(newline="")
    writer = csv.writer(handle)
    writer.writerow(columns)
    for row in rows:
        writer.writerow(["" if row.get(c) is None else row.get(c, "") for c in columns])
    write_atomic(path, handle.getvalue())
    return path


def write_performance_csv(out: dict, folder: Path) -> list[Path]:
    """trimmed_polar.csv and speed_polar.csv in folder (created); angles deg, speeds km/h, sink m/s."""
    folder.mkdir(parents=True, exist_ok=True)
    return [_write(folder / "trimmed_polar.csv", TRIMMED_COLUMNS, out["trimmed_polar"]),
            _write(folder / "speed_polar.csv", SPEED_COLUMNS, out["speed_polar"])]
