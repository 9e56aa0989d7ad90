"""Figures: one helper to save them, and the drawings the notebooks share."""
from __future__ import annotations

import matplotlib

import numpy as np

from . import paths

__all__ = ["draw_drillstring", "plot_mode_shapes", "polar_row", "save_figure", "use_style"]


def save_figure(fig, name: str, dpi: int = 110):
    """Save ``fig`` as ``figures/<name>.png`` and return the path.

    The metadata is stripped of the software version so files are reproducible.
    """
    if not name or "/" in name or "\\" in name:
        raise ValueError(f"name = {name!r} must be a plain file name without folders")
    path = paths.figure_file(name if name.endswith(".png") else name + ".png")
    fig.savefig(path, dpi=dpi, bbox_inches="tight", metadata={"Software": None})
    return path


def draw_drillstring(ax, string, title: str | None = None):
    """Side view of a drillstring: depth down the page, tube width to scale (x10), supports marked."""
    z = string.node_depths_m
    x0 = 0.0
    for seg, (top, bot) in zip(string.element_segments(), zip(z[:-1], z[1:])):
        w = seg.outer_diameter_m * 10 / 2
        wi = seg.inner_diameter_m * 10 / 2
        ax.fill_betweenx([top, bot], x0 - w, x0 + w, color="0.6" if "pipe" in seg.name else "0.35", lw=0)
        ax.fill_betweenx([top, bot], x0 - wi, x0 + wi, color="white", lw=0)
    ax.plot(np.zeros_like(z), z, "k.", ms=3, label="nodes")
    ax.plot([-1.5, 1.5], [0, 0], "k-", lw=4)
    ax.text(1.6, 0, "clamped top" if string.top == "clamped" else "pinned top", va="center", fontsize=8)
    for d in string.stabiliser_depths_m:
        ax.plot([-1.2, 1.2], [d, d], color="tab:blue", lw=3)
        ax.text(1.6, d, f"stabiliser {d:g} m", va="center", fontsize=8, color="tab:blue")
    ax.annotate("bit (impulses)", (0, z[-1]), (1.6, z[-1]), va="center", fontsize=8,
                arrowprops=dict(arrowstyle="->", color="tab:red"), color="tab:red")
    ax.set_ylim(z[-1] * 1.05, -z[-1] * 0.05)
    ax.set_xlim(-3, 6)
    ax.set_xticks([])
    ax.set_ylabel("depth (m)")
    ax.set_title(title or string.name, fontsize=9)
    return ax


def plot_mode_shapes(ax, modal, n: int = 4, component: int = 0):
    """The first ``n`` mode shapes against depth, each scaled to unit maximum."""
    z = modal.node_depths_m
    for k in range(min(n, modal.n_modes)):
        y = modal.shape_on_nodes(k, component)
        y = y / np.abs(y).max()
        ax.plot(y, z, label=f"mode {k + 1}: {modal.frequencies_hz[k]:.2f} Hz")
    ax.axvline(0, color="0.7", lw=0.8)
    ax.set_ylim(z[-1], 0)
    ax.set_xlabel("normalised amplitude")
    ax.set_ylabel("depth (m)")
    ax.legend(fontsize=7, loc="lower left")
    return ax


def use_style():
    """A light, consistent style for every notebook figure."""
    matplotlib.rcParams.update({"figure.dpi": 90, "axes.grid": True, "grid.alpha": 0.3,
                                "font.size": 9, "savefig.dpi": 110})


def polar_row(ax, angles_deg, label: str = "", color=None, radius: float = 1.0):
    """Inserts of a cone row on a polar axis (``ax`` made with ``projection="polar"``)."""
    a = np.deg2rad(np.asarray(angles_deg, dtype=float))
    ax.plot(np.r_[a, a[:1]], np.full(a.size + 1, radius), "-", color=color, lw=0.6, alpha=0.5)
    ax.plot(a, np.full(a.size, radius), "o", color=color, ms=4, label=label)
    ax.set_rticks([])
    ax.set_ylim(0, radius * 1.15)
    return ax
