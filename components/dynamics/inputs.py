"""Control inputs of a run: constant values and time histories from CSV, interpolated linearly."""
from __future__ import annotations

import csv
from pathlib import Path

import numpy as np


class InputError(ValueError):
    """A control history that cannot be used; the message names the file, row and reason."""


class ControlHistory:
    """CSV with a `time` column (s, strictly increasing) and one column per control (model units).
    Values are interpolated linearly and held at the ends."""

    def __init__(self, path: str | Path):
        self.path = Path(path)
        try:
            with self.path.open(newline="") as fh:
                numbered = [(n, r) for n, r in enumerate(csv.reader(fh), start=1)
                            if r and not r[0].lstrip().startswith("#")]
        except OSError as exc:
            raise InputError(f"{self.path}: {exc.strerror}") from None
        rows = [r for _, r in numbered]
        lines = [n for n, _ in numbered[1:]]
        if len(rows) < 2 or "time" not in [c.strip() for c in rows[0]]:
            raise InputError(f"{self.path}: needs a header with a 'time' column and at least one row")
        header = [c.strip() for c in rows[0]]
        try:
            data = np.array([[float(v) for v in r] for r in rows[1:]])
        except ValueError as exc:
            raise InputError(f"{self.path}: {exc}") from None
        if data.shape[1] != len(header) or not np.all(np.isfinite(data)):
            raise InputError(f"{self.path}: every row needs {len(header)} finite numbers")
        t = data[:, header.index("time")]
        bad = np.flatnonzero(np.diff(t) <= 0)
        if bad.size:
            raise InputError(f"{self.path}:{lines[bad[0] + 1]}: time does not increase "
                             f"({t[bad[0]]:g} then {t[bad[0] + 1]:g} s)")
        self.time = t
        self.columns = {h: data[:, k] for k, h in enumerate(header) if h != "time"}

    def __call__(self, t: float) -> dict:
        return {name: float(np.interp(t, self.time, values)) for name, values in self.columns.items()}


def schedule(constant: dict, history: ControlHistory | None = None):
    """controls(t): the constant values, overridden by the history's columns."""
    constant = dict(constant)
    if history is None:
        return lambda t: dict(constant)
    return lambda t: {**constant, **history(t)}


class Gust:
    """An imposed air-mass velocity (m/s): a step from `start`, or a 1-cosine gust
    (amplitude/2 (1 - cos(2 pi (t - start) / duration)) over `duration`, the certification shape), in
    local NED or body axes."""

    def __init__(self, kind: str, axes: str, start: float, amplitude, duration: float = 0.0):
        if kind not in ("step", "one_minus_cosine"):
            raise InputError(f"gust kind '{kind}' is not step or one_minus_cosine")
        if axes not in ("ned", "body"):
            raise InputError(f"gust axes '{axes}' are not ned or body")
        if kind == "one_minus_cosine" and not duration > 0:
            raise InputError("a 1-cosine gust needs a positive duration")
        self.kind, self.axes, self.start, self.duration = kind, axes, float(start), float(duration)
        self.amplitude = np.asarray(amplitude, float)

    def __call__(self, t: float) -> np.ndarray:
        s = t - self.start
        if s < 0:
            return np.zeros(3)
        if self.kind == "step":
            return self.amplitude.copy()
        if s > self.duration:
            return np.zeros(3)
        return 0.5 * self.amplitude * (1.0 - np.cos(2 * np.pi * s / self.duration))


def wind_field(gusts: list[Gust]):
    """wind(t) -> (NED velocity, body velocity) of the air mass, m/s, summing the gusts; None without."""
    if not gusts:
        return None

    def wind(t):
        ned, body = np.zeros(3), np.zeros(3)
        for g in gusts:
            if g.axes == "ned":
                ned = ned + g(t)
            else:
                body = body + g(t)
        return ned, body

    return wind
