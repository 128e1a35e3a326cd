"""Time histories as CSV (S-119 column names, full precision) and back."""
from __future__ import annotations

import csv
import io
from pathlib import Path

import numpy as np

from .jsonout import write_atomic


def write_csv(columns: dict, path: Path) -> Path:
    """The columns as CSV, written whole (write_atomic)."""
    names = list(columns)
    fh = io.StringIO(newline="")
    w = csv.writer(fh)
    w.writerow(names)
    for row in zip(*(columns[n] for n in names)):
        w.writerow([repr(float(v)) for v in row])
    write_atomic(path, fh.getvalue())
    return path


def read_csv(path: Path) -> dict:
    with path.open(newline="") as fh:
        rows = list(csv.reader(fh))
    names = rows[0]
    data = np.array([[float(v) for v in r] for r in rows[1:]])
    return {n: data[:, k] for k, n in enumerate(names)}
