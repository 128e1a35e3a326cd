"""Time histories as CSV (S-119 column names, full precision) and back."""
from __future__ import annotations

import csv
from pathlib import Path

import numpy as np


def write_csv(columns: dict, path: Path) -> Path:
    names = list(columns)
    with path.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(names)
        for row in zip(*(columns[n] for n in names)):
            w.writerow([repr(float(v)) for v in row])
    return path


def read_csv(path: Path) -> dict:
    with path.open(newline="") as fh:
        rows = list(csv.reader(fh))
    names = rows[0]
    data = np.array([[float(v) for v in r] for r in rows[1:]])
    return {n: data[:, k] for k, n in enumerate(names)}
