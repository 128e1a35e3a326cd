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
