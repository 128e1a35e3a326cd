"""JSON that is always valid JSON: a result holding a NaN or an infinity is refused with the place of
the first one, never printed as the `NaN` that most JSON readers reject (and that hides a failed stage)."""
from __future__ import annotations

import json
import math


class NonFiniteResult(ValueError):
    """A result with a NaN or infinity in it; the message names the stage and the field."""


def first_non_finite(value, path: str = "") -> str | None:
    """The path (a.b[2]) of the first NaN or infinity in a JSON-like value, or None."""
    if isinstance(value, float) and not math.isfinite(value):
        return path or "<value>"
    if isinstance(value, dict):
        for k, v in value.items():
            found = first_non_finite(v, f"{path}.{k}" if path else str(k))
            if found:
                return found
    if isinstance(value, (list, tuple)):
        for i, v in enumerate(value):
            found = first_non_finite(v, f"{path}[{i}]")
            if found:
                return found
    return None


def dumps(value, what: str, **options) -> str:
    """json.dumps(value, allow_nan=False), or NonFiniteResult naming `what` and the field."""
    try:
        return json.dumps(value, allow_nan=False, **options)
    except ValueError:
        where = first_non_finite(value) or "a value"
        raise NonFiniteResult(f"{what}: {where} is not finite (nan or inf); the result is refused, not written") from None


def write_atomic(path, text: str) -> None:
    """Write a result file whole or not at all: into a temporary file beside it, then renamed over it,
    so a run killed mid-write leaves the previous file or none, never a truncated one."""
    import os
    from pathlib import Path

    path = Path(path)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    try:
        tmp.write_text(text)
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)


def nulls_for_non_finite(value):
    """A copy with every NaN or infinity replaced by None (JSON null): for records of what happened,
    such as a study's summary, where a failed case is reported as having no value, not refused."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: nulls_for_non_finite(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [nulls_for_non_finite(v) for v in value]
    return value
