"""Progress bars for long kernel loops (tqdm on stderr, only on a terminal)."""
from __future__ import annotations

import sys


def polar_progress():
    """A `progress(done, total, reynolds)` callback drawing one tqdm bar per polar, or None when stderr
    is not a terminal (CI logs, pipes)."""
    if not sys.stderr.isatty():
        return None
    from tqdm import tqdm

    bars = {}

    def update(done: int, total: int, reynolds: float):
        bar = bars.get(reynolds)
        if bar is None:
            bar = bars[reynolds] = tqdm(total=total, desc=f"polar Re {reynolds:.3g}", leave=False)
        bar.update(done - bar.n)
        if done >= total:
            bar.close()

    return update


def time_progress(t_end: float):
    """A `progress(t)` callback drawing a simulated-time bar to t_end, or None off a terminal."""
    if not sys.stderr.isatty():
        return None
    from tqdm import tqdm

    bar = tqdm(total=t_end, desc="simulated time (s)", leave=False, bar_format="{l_bar}{bar}| {n:.1f}/{total:.1f}")

    def update(t: float):
        bar.update(min(t, t_end) - bar.n)
        if t >= t_end:
            bar.close()

    return update
