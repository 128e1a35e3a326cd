"""Plots of a VLM result, like the seed thesis figures: spanwise loading per surface, dCp on the planform."""
from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import PolyCollection  # noqa: E402


def spanwise_plot(result, lattice, path: Path, title: str, length_unit: str = "m", scale: float = 1.0,
                  show_cdi: bool = False) -> Path:
    """cl, c*cl/cref (and induced cd) against span (y) for every lifting surface (not body plates)."""
    return spanwise_plot_cases([(result.strips, lattice, "")], path, title, length_unit, scale, show_cdi)


def spanwise_plot_cases(cases, path: Path, title: str, length_unit: str = "m", scale: float = 1.0,
                        show_cdi: bool = False) -> Path:
    """Several cases (strips, lattice, label) on one figure: colour per surface, line style per case."""
    keys = [("cl", "section cl"), ("ccl_cref", "c cl / c_ref")] + ([("cdi", "section cd_i")] if show_cdi else [])
    fig, axes = plt.subplots(len(keys), 1, figsize=(9, 3.2 * len(keys)), sharex=True)
    styles = ["-", "--", ":", "-."]
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for c, (st, lattice, label) in enumerate(cases):
        for k, name in enumerate(lattice.surfaces):
            if lattice.roles[k] == "body":
                continue
            sel = st["surface"] == k
            y = st["y"][sel] / scale
            order = np.argsort(y)
            for ax, (key, _) in zip(axes, keys):
                ax.plot(y[order], st[key][sel][order], styles[c % len(styles)], color=colours[k % len(colours)],
                        label=f"{name} {label}".strip(), lw=1.2)
    for ax, (_, ylabel) in zip(axes, keys):
        ax.set_ylabel(ylabel)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7, ncol=2)
    axes[-1].set_xlabel(f"y ({length_unit})")
    axes[0].set_title(title)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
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
