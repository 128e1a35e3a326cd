"""Plots of a VLM result, like the seed thesis figures: spanwise loading per surface, dCp on the planform."""
from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import PolyCollection  # noqa: E402


def spanwise_plot(result, lattice, path: Path, title: str, length_unit: str = "m", scale: float = 1.0) -> Path:
    """cl and c*cl/cref against span (y, or z for vertical surfaces) for every lifting surface."""
    st = result.strips
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(9, 7), sharex=True)
    for k, name in enumerate(lattice.surfaces):
        if lattice.roles[k] == "body":
            continue
        sel = st["surface"] == k
        y = st["y"][sel] / scale
        order = np.argsort(y)
        ax1.plot(y[order], st["cl"][sel][order], ".-", label=name, ms=3)
        ax2.plot(y[order], st["ccl_cref"][sel][order], ".-", label=name, ms=3)
    ax1.set_ylabel("section cl")
    ax2.set_ylabel("c cl / c_ref")
    ax2.set_xlabel(f"y ({length_unit})")
    for ax in (ax1, ax2):
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    ax1.set_title(title)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)
    return path


def delta_cp_plot(result, lattice, path: Path, title: str, length_unit: str = "m", scale: float = 1.0) -> Path:
    """Top view of every panel coloured by its loading dCp (panels drawn from their bound/control geometry)."""
    fig, ax = plt.subplots(figsize=(10, 7))
    a, b, cp = lattice.a / scale, lattice.b / scale, lattice.cp / scale
    # Panel outline in x-y: bound segment ends, pushed fore/aft by half the bound-to-control distance x 2.
    dx = (cp[:, 0] - 0.5 * (a[:, 0] + b[:, 0])) * 2.0
    quads = np.stack([
        np.column_stack([a[:, 0] - 0.5 * dx, a[:, 1]]),
        np.column_stack([b[:, 0] - 0.5 * dx, b[:, 1]]),
        np.column_stack([b[:, 0] + 1.5 * dx, b[:, 1]]),
        np.column_stack([a[:, 0] + 1.5 * dx, a[:, 1]]),
    ], axis=1)
    horizontal = np.abs(lattice.normal[:, 2]) > 0.3
    dcp = result.delta_cp
    lim = np.percentile(np.abs(dcp[horizontal]), 98) if np.any(horizontal) else 1.0
    coll = PolyCollection(quads[horizontal][:, :, ::-1], array=dcp[horizontal], cmap="viridis",
                          edgecolors="none", clim=(min(0.0, dcp[horizontal].min()), lim))
    ax.add_collection(coll)
    ax.autoscale()
    ax.set_aspect("equal")
    ax.invert_yaxis()
    ax.set_xlabel(f"y ({length_unit})")
    ax.set_ylabel(f"x ({length_unit}), aft down")
    fig.colorbar(coll, ax=ax, label="dCp")
    ax.set_title(title)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)
    return path
