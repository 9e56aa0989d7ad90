"""Figures: one helper to save them, a house style, and the drawings the notebooks share.

:func:`save_figure` writes every figure twice, as SVG (for print and the rendered book) and as a 300-dpi
PNG, deterministically: no dates or software versions in the files, a fixed ``svg.hashsalt``; and it leaves an
existing file untouched when the new rendering equals it within the tolerances of :func:`same_figure` (a
figure of numbers that moved by round-off is not a new figure), so a re-executed notebook leaves ``git
status`` clean unless a figure really changed. Each file carries its alt text (PNG ``Description`` chunk,
SVG ``<desc>``). :func:`use_style` sets mathtext-friendly fonts; :func:`panel_letters` labels the panels
(a), (b), ...
"""
from __future__ import annotations

import io
import re
import string as _string

import matplotlib

import numpy as np

from . import paths
from .provenance import write_if_changed

__all__ = ["draw_drillstring", "FIGURE_DPI", "FIGURE_FORMATS", "panel_letters", "plot_mode_shapes", "polar_row",
           "PNG_TOLERANCE_LEVELS", "PNG_TOLERANCE_RMS", "same_figure", "save_figure", "SVG_TOLERANCE", "synthetic_mark",
           "use_style"]

#: Resolution of the PNG copy (dpi).
FIGURE_DPI = 300
#: The files :func:`save_figure` writes, in this order (the first is returned).
FIGURE_FORMATS = ("png", "svg")
#: PNG: the largest difference of any pixel channel (levels of 255) of a rendering that counts as unchanged: 1/8
#: of full scale, what an anti-aliased edge that moves by 1/8 pixel (10 micrometres at 300 dpi) does to its
#: pixels. Numbers that move by round-off (1e-13 relative) flip a few edge pixels by one or two levels; the
#: same figure under another BLAS kernel or thread count (errors of 1e-8 relative) by up to about 15.
PNG_TOLERANCE_LEVELS = 32
#: PNG: the largest RMS difference over all pixels and channels (levels of 255, the measure of
#: :func:`matplotlib.testing.compare.compare_images`) that counts as unchanged; catches a faint change of a
#: large area (a background tint) that stays under :data:`PNG_TOLERANCE_LEVELS` everywhere.
PNG_TOLERANCE_RMS = 0.5
#: SVG: the largest difference of a number inside an attribute (path coordinates and transforms, in points of
#: 1/72 inch) that counts as unchanged: 0.03 pt, 1/8 pixel at 300 dpi (10 micrometres). Text between the tags
#: (alt text, styles) and the structure must be equal.
SVG_TOLERANCE = 0.03


def _same_png(old: bytes, new: bytes) -> bool:
    from matplotlib.testing.compare import calculate_rms
    from PIL import Image

    a, b = Image.open(io.BytesIO(old)), Image.open(io.BytesIO(new))
    if a.size != b.size or a.mode != b.mode or a.info != b.info:     # info: dpi and the text chunks (alt text)
        return False
    x = np.asarray(a.convert("RGBA"), dtype=np.int16)
    y = np.asarray(b.convert("RGBA"), dtype=np.int16)
    return bool(np.abs(x - y).max() <= PNG_TOLERANCE_LEVELS and calculate_rms(x, y) <= PNG_TOLERANCE_RMS)


_SVG_ID = re.compile(r'\bid="([^"]+)"')
_SVG_REF = re.compile(r'(id="|#)([^"\s)#;,]+)')
_SVG_ATTRIBUTE = re.compile(r'(="[^"]*")')
_NUMBER = re.compile(r"[-+]?(?:\d+\.\d*|\.\d+|\d+)(?:[eE][-+]?\d+)?")


def _svg_canonical(text: str) -> list:
    """The SVG as [outside, attribute, outside, ...] with its ids renamed in order of definition (matplotlib
    names clip paths and markers by a hash of their content, which moves with the last digit)."""
    ids = {}
    for m in _SVG_ID.finditer(text):
        ids.setdefault(m.group(1), f"id{len(ids)}")
    text = _SVG_REF.sub(lambda m: m.group(1) + ids.get(m.group(2), m.group(2)), text)
    return _SVG_ATTRIBUTE.split(text)


def _same_numbers(a: str, b: str, tol: float) -> bool:
    """``a`` and ``b`` equal except for numbers, which may differ by ``tol``."""
    pa, pb = _NUMBER.split(a), _NUMBER.split(b)
    if pa != pb:
        return False
    na, nb = np.array(_NUMBER.findall(a), dtype=float), np.array(_NUMBER.findall(b), dtype=float)
    return na.shape == nb.shape and bool(np.all(np.abs(na - nb) <= tol))


def _same_svg(old: bytes, new: bytes) -> bool:
    pa, pb = _svg_canonical(old.decode()), _svg_canonical(new.decode())
    if len(pa) != len(pb):
        return False
    return all((x == y) if k % 2 == 0 else _same_numbers(x, y, SVG_TOLERANCE) for k, (x, y) in enumerate(zip(pa, pb)))


def same_figure(old: bytes, new: bytes, fmt: str = "png") -> bool:
    """Whether two renderings of a figure in format ``fmt`` are the same figure within the stated tolerances.

    * PNG: the same pixel size, mode and metadata (resolution, alt text), no pixel channel differing by more
      than :data:`PNG_TOLERANCE_LEVELS` of 255 and an RMS difference (``compare_images``' measure) of at most
      :data:`PNG_TOLERANCE_RMS`;
    * SVG: after renaming the ids in order of definition, the same text outside the attributes and, inside
      them, numbers that differ by at most :data:`SVG_TOLERANCE` (points);
    * PDF and anything else: byte equality.

    Parameters
    ----------
    old, new : bytes
        The two files' contents.
    fmt : str
        "png", "svg" or "pdf".
    """
    if old == new:
        return True
    try:
        if fmt == "png":
            return _same_png(old, new)
        if fmt == "svg":
            return _same_svg(old, new)
    except (OSError, ValueError, UnicodeDecodeError):   # an unreadable old file is not the same figure
        return False
    return False


def save_figure(fig, name: str, dpi: int = FIGURE_DPI, alt: str | None = None, formats=FIGURE_FORMATS):
    """Save ``fig`` as ``figures/<name>.svg`` and ``figures/<name>.png`` (``dpi``) and return the PNG path.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
    name : str
        Plain file name, with or without ``.png``.
    dpi : int
        Resolution of the PNG (default 300).
    alt : str, optional
        Alt text stored in the files' description metadata (and listed in ``figures/README.md``).
    formats : tuple of str
        Any of "png", "svg", "pdf".

    Notes
    -----
    The files carry no date, no software version and a fixed SVG hash salt, so they are byte-identical
    from run to run when the numbers drawn are. Each file is written atomically and only when it changed:
    an existing file is left untouched (bytes and modification time) when the new rendering equals it
    within the tolerances of :func:`same_figure` (PNG: no pixel channel off by more than
    :data:`PNG_TOLERANCE_LEVELS` of 255 and RMS at most :data:`PNG_TOLERANCE_RMS`; SVG: the same text and
    every number within :data:`SVG_TOLERANCE` pt; PDF: the same bytes). So data that moved by round-off
    (1e-13 relative, a sub-micrometre shift on paper) keep the stored file, while any visible change
    rewrites both files. The PNG path is returned either way.
    """
    if not name or "/" in name or "\\" in name:
        raise ValueError(f"name = {name!r} must be a plain file name without folders")
    if not isinstance(dpi, int) or not 50 <= dpi <= 1200:
        raise ValueError(f"dpi = {dpi!r}; allowed: an integer in [50, 1200]")
    bad = [f for f in formats if f not in ("png", "svg", "pdf")]
    if bad or not formats:
        raise ValueError(f"formats = {formats!r}; allowed: a non-empty tuple of 'png', 'svg', 'pdf'")
    stem = name[:-4] if name.endswith(".png") else name
    meta = {"png": {"Software": None}, "svg": {"Date": None, "Creator": None},
            "pdf": {"CreationDate": None, "ModDate": None, "Producer": None, "Creator": None}}
    if alt:
        meta["png"]["Description"] = alt
        meta["svg"]["Description"] = alt
        meta["pdf"]["Subject"] = alt
    out = []
    with matplotlib.rc_context({"svg.hashsalt": "bitlab", "svg.fonttype": "path", "pdf.fonttype": 42}):
        for fmt in formats:
            path = paths.figure_file(f"{stem}.{fmt}")
            buf = io.BytesIO()
            fig.savefig(buf, dpi=dpi, bbox_inches="tight", metadata=meta[fmt], format=fmt)
            write_if_changed(path, buf.getvalue(), same=lambda old, new, f=fmt: same_figure(old, new, f))
            out.append(path)
    return out[0]


def panel_letters(axes, x: float = -0.02, y: float = 1.02, start: int = 0, **kwargs):
    """Write (a), (b), ... at the top left of each axis in ``axes`` (any nesting); return the letters.

    Parameters
    ----------
    axes : Axes or nested sequence of Axes
        The panels, in reading order.
    x, y : float
        Position in axes coordinates.
    start : int
        Index of the first letter (0 = "a").
    **kwargs
        Passed to ``Axes.text``.
    """
    flat = list(np.ravel(np.asarray(axes, dtype=object)))
    letters = []
    for i, ax in enumerate(flat):
        letter = f"({_string.ascii_lowercase[start + i]})"
        ax.text(x, y, letter, transform=ax.transAxes, ha="right", va="bottom", fontweight="bold",
                fontsize=kwargs.get("fontsize", 10))
        letters.append(letter)
    return letters


def synthetic_mark(ax, text: str = "SYNTHETIC"):
    """A faint diagonal watermark marking a panel whose data are not measurements.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        The panel.
    text : str
        The watermark.
    """
    ax.text(0.5, 0.5, text, transform=ax.transAxes, ha="center", va="center", rotation=20, fontsize=22,
            color="tab:red", alpha=0.18, fontweight="bold", zorder=0)
    return ax


def draw_drillstring(ax, string, title: str | None = None):
    """Side view of a drillstring: depth down the page, tube width to scale (x10), supports marked.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Where to draw.
    string : Drillstring
        The string drawn (depth in m).
    title : str or None
        Axis title.
    """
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
    ax.set_ylabel(r"depth $z$ (m)")
    ax.set_title(title or string.name, fontsize=9)
    return ax


def plot_mode_shapes(ax, modal, n: int = 4, component: int = 0):
    """The first ``n`` mode shapes against depth, each scaled to unit maximum.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Where to draw.
    modal : ModalModel
        The modes (frequencies in Hz in the legend).
    n : int
        Modes drawn.
    component : int
        Degree of freedom per node drawn (0: displacement).
    """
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
    """A light, consistent style for every notebook figure (mathtext in the labels, STIX-like maths)."""
    matplotlib.rcParams.update({"figure.dpi": 90, "axes.grid": True, "grid.alpha": 0.3,
                                "font.size": 9, "savefig.dpi": FIGURE_DPI, "mathtext.fontset": "dejavusans",
                                "axes.titlesize": 9, "legend.fontsize": 7, "svg.hashsalt": "bitlab",
                                "path.simplify": True})


def polar_row(ax, angles_deg, label: str = "", color=None, radius: float = 1.0):
    """Inserts of a cone row on a polar axis (``ax`` made with ``projection="polar"``).

    Parameters
    ----------
    ax : matplotlib.projections.polar.PolarAxes
        Where to draw.
    angles_deg : array (N,)
        The insert angles, degrees.
    label : str
        Legend label.
    color : colour or None
        Marker colour.
    radius : float
        Radius of the markers.
    """
    a = np.deg2rad(np.asarray(angles_deg, dtype=float))
    ax.plot(np.r_[a, a[:1]], np.full(a.size + 1, radius), "-", color=color, lw=0.6, alpha=0.5)
    ax.plot(a, np.full(a.size, radius), "o", color=color, ms=4, label=label)
    ax.set_rticks([])
    ax.set_ylim(0, radius * 1.15)
    return ax
