"""Wall-clock timing shared by the benchmarks (each is run as a script from this folder's parent)."""
from __future__ import annotations

import time


def run_times(work, repeats: int = 3, warm_up: bool = True) -> list[float]:
    """Seconds of each of `repeats` calls of work() (after one untimed call when warm_up: compiles,
    caches). Report the minimum: on a shared machine it is the least disturbed sample."""
    if warm_up:
        work()
    out = []
    for _ in range(repeats):
        start = time.perf_counter()
        work()
        out.append(time.perf_counter() - start)
    return out
