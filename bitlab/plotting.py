"""Figures: one helper to save them, a house style, and the drawings the notebooks share.

:func:`save_figure` writes every figure twice, as SVG (for print and the rendered book) and as a 300-dpi
PNG, deterministically: no dates or software versions in the files, a fixed ``svg.hashsalt``; and it leaves an
existing file untouched when the new rendering equals it within the tolerances of :func:`same_figure` (a
figure of numbers that moved by round-off is not a new figure), so a re-executed notebook leaves ``git
status`` clean unless a figure really changed. Each file carries its alt text (PNG ``Description`` chunk,
SVG ``<desc>``), generated from the data the figure draws: the figure functions attach one with
:func:`describe_figure`, and :func:`figure_alt_text` describes any other figure from its artists;
:func:`alt_numbers_not_shown` lists the numbers an alt text quotes that the figure does not show. :func:`use_style` sets mathtext-friendly fonts; :func:`panel_letters` labels the panels
(a), (b), ...
"""
from __future__ import annotations

import io
import re
import string as _string

import matplotlib
import matplotlib.patches
import matplotlib.text

import numpy as np

from . import paths
from .provenance import write_if_changed

__all__ = ["alt_numbers", "alt_numbers_not_shown", "draw_drillstring", "describe_figure", "FIGURE_DPI",
           "FIGURE_FORMATS", "figure_alt_text", "fmt_pct", "panel_letters", "plot_mode_shapes", "polar_row",
           "PNG_TOLERANCE_LEVELS", "PNG_TOLERANCE_RMS", "same_figure", "save_figure", "shown_numbers", "stored_alt_text", "SVG_TOLERANCE",
           "synthetic_mark", "use_style"]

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
        The figure.
    name : str
        Plain file name, with or without ``.png``.
    dpi : int
        Resolution of the PNG (default 300).
    alt : str, optional
        Alt text stored in the files' description metadata (and listed in ``figures/README.md``); by default
        :func:`figure_alt_text` of ``fig``: the text its figure function generated from the data it draws
        (:func:`describe_figure`), else a description generated from the figure's own artists.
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
    alt = figure_alt_text(fig) if alt is None else alt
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


def draw_drillstring(ax, drillstring, title: str | None = None):
    """Side view of a drillstring: depth down the page, tube width to scale (x10), supports marked.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Where to draw.
    drillstring : Drillstring
        The drillstring drawn (depth in m).
    title : str or None
        Axis title.
    """
    z = drillstring.node_depths_m
    x0 = 0.0
    for seg, (top, bot) in zip(drillstring.element_segments(), zip(z[:-1], z[1:])):
        w = seg.outer_diameter_m * 10 / 2
        wi = seg.inner_diameter_m * 10 / 2
        ax.fill_betweenx([top, bot], x0 - w, x0 + w, color="0.6" if "pipe" in seg.name else "0.35", lw=0)
        ax.fill_betweenx([top, bot], x0 - wi, x0 + wi, color="white", lw=0)
    ax.plot(np.zeros_like(z), z, "k.", ms=3, label="nodes")
    ax.plot([-1.5, 1.5], [0, 0], "k-", lw=4)
    ax.text(1.6, 0, "clamped top" if drillstring.top == "clamped" else "pinned top", va="center", fontsize=8)
    for d in drillstring.stabiliser_depths_m:
        ax.plot([-1.2, 1.2], [d, d], color="tab:blue", lw=3)
        ax.text(1.6, d, f"stabiliser {d:g} m", va="center", fontsize=8, color="tab:blue")
    ax.annotate("bit (impulses)", (0, z[-1]), (1.6, z[-1]), va="center", fontsize=8,
                arrowprops=dict(arrowstyle="->", color="tab:red"), color="tab:red")
    ax.set_ylim(z[-1] * 1.05, -z[-1] * 0.05)
    ax.set_xlim(-3, 6)
    ax.set_xticks([])
    ax.set_ylabel(r"depth $z$ (m)")
    ax.set_title(title or drillstring.name, fontsize=9)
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


# ---- alt text generated from the data a figure draws, and the check that it quotes only what is shown
#: A number quoted in an alt text: not part of a word ("L10", "2nd", "log-2"), an optional sign (also U+2212).
_ALT_NUMBER = re.compile(r"(?<![\w.\-−^])([-+−]?\d+(?:\.\d+)?)(?!\w)")


def fmt_pct(value: float, decimals: int = 0, sign: bool = False) -> str:
    """``value`` (%) formatted with ``decimals`` decimals, never as "-0" (a value that rounds to zero prints 0).

    Parameters
    ----------
    value : float
        A percentage (%).
    decimals : int, default 0
        Decimals printed.
    sign : bool, default False
        Print "+" before a positive value (a reduction, in the tables' convention).
    """
    text = f"{float(value):{'+' if sign else ''}.{int(decimals)}f}"
    if float(text) == 0.0:
        return f"{0.0:.{int(decimals)}f}"
    return text


def describe_figure(fig, alt: str, values=(), labels=()):
    """Attach to ``fig`` its alt text and the numbers it plots; return ``fig``.

    Figure functions call this with an alt text generated from the data they draw; :func:`save_figure` stores
    it in the files, and :func:`alt_numbers_not_shown` checks that every number it quotes is shown.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure (its axes, texts and lines are read).
    alt : str
        The alt text.
    values : array-like of float
        Numbers the figure plots beyond its artists' data (e.g. counts it shows as panels); optional.
    labels : sequence of str
        Text it shows beyond its artists' text; optional.
    """
    if not isinstance(alt, str) or not alt.strip():
        raise ValueError(f"alt = {alt!r}; allowed: a non-empty string")
    fig.bitlab_alt = alt.strip()
    fig.bitlab_values = np.asarray(values, dtype=float).ravel()
    fig.bitlab_labels = tuple(str(x) for x in labels)
    return fig


def _figure_texts(fig) -> list:
    """Every visible text of ``fig``: titles, axis labels, tick labels, legends, annotations."""
    fig.draw_without_rendering()          # tick labels are set at draw time
    ticks, texts = set(), []
    for ax in fig.axes:
        for axis in (ax.xaxis, ax.yaxis):
            lo, hi = sorted(axis.get_view_interval())
            for minor in (False, True):
                labels, locs = axis.get_ticklabels(minor=minor), axis.get_ticklocs(minor=minor)
                ticks |= {id(t) for t in labels}
                texts += [t.get_text() for t, v in zip(labels, locs)      # only the ticks inside the view
                          if lo - 1e-9 * abs(lo) <= v <= hi + 1e-9 * abs(hi)]
    texts += [t.get_text() for t in fig.findobj(matplotlib.text.Text) if t.get_visible() and id(t) not in ticks]
    return [t for t in texts if t] + list(getattr(fig, "bitlab_labels", ()))


def _artist_ranges(fig) -> list:
    """(low, high) of the data each axis draws, per direction: lines, bars and filled areas."""
    out = []
    for ax in fig.axes:
        xs, ys = [], []
        for line in ax.get_lines():               # a point is drawn only where both coordinates are finite
            x, y = np.broadcast_arrays(np.asarray(line.get_xdata(), dtype=float), np.asarray(line.get_ydata(), dtype=float))
            ok = np.isfinite(x) & np.isfinite(y)
            in_x, in_y = line.get_transform().contains_branch_seperately(ax.transData)   # axhline: x in axes units
            xs.append(x[ok] if in_x else np.array([]))
            ys.append(y[ok] if in_y else np.array([]))
        for p in ax.patches:
            if isinstance(p, matplotlib.patches.Rectangle):
                xs.append(np.array([p.get_x(), p.get_x() + p.get_width()]))
                ys.append(np.array([p.get_y(), p.get_y() + p.get_height()]))
        for c in ax.collections:
            for path in c.get_paths():
                v = np.asarray(path.vertices, dtype=float)
                if v.size:
                    xs.append(v[:, 0])
                    ys.append(v[:, 1])
            off = np.asarray(c.get_offsets(), dtype=float)
            if off.size:
                xs.append(off[:, 0])
                ys.append(off[:, 1])
        for d in (xs, ys):
            v = np.concatenate([a.ravel() for a in d]) if d else np.array([])
            v = v[np.isfinite(v)]
            if v.size:
                out.append((float(v.min()), float(v.max())))
    return out


def shown_numbers(fig):
    """What ``fig`` shows: (numbers in its texts, (low, high) ranges of its plotted data and recorded values).

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure (its axes, texts and lines are read).
    """
    numbers = [float(m.replace("−", "-")) for t in _figure_texts(fig) for m in _ALT_NUMBER.findall(t.replace("$", " "))]
    ranges = _artist_ranges(fig)
    rec = getattr(fig, "bitlab_values", np.array([]))
    numbers += [float(v) for v in rec]
    return numbers, ranges


def alt_numbers(alt: str) -> list:
    """The numbers an alt text quotes, as written ("62.7", "-235", "16").

    Parameters
    ----------
    alt : str
        The alt text.
    """
    return [m.replace("−", "-") for m in _ALT_NUMBER.findall(alt)]


def alt_numbers_not_shown(fig, alt: str | None = None) -> list:
    """The numbers quoted in ``alt`` (default ``fig``'s :func:`figure_alt_text`) that ``fig`` does not show.

    A quoted number is shown when it equals, to the digits it is written with, a number in one of the figure's
    texts or recorded values (:func:`describe_figure`), or lies within the range of the data one of its
    axes plots in x or in y (widened by half a unit of its last digit, and by 2 % for rounding).

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure (its axes, texts and lines are read).
    alt : str, optional
        The alt text checked.
    """
    alt = figure_alt_text(fig) if alt is None else alt
    numbers, ranges = shown_numbers(fig)
    bad = []
    for q in alt_numbers(alt):
        v = float(q)
        half = 0.5 * 10.0 ** -(len(q.split(".")[1]) if "." in q else 0)
        if any(abs(v - n) <= half + 1e-9 * abs(n) for n in numbers):
            continue
        if any(lo - half - 0.02 * abs(lo) <= v <= hi + half + 0.02 * abs(hi) for lo, hi in ranges):
            continue
        bad.append(q)
    return bad


_TEX_COMMAND = re.compile(r"\\(mathrm|mathit|mathbf|operatorname|left|right|,|;|!)")


def _plain(text: str) -> str:
    """``text`` without mathtext markup: "$E_{\\mathrm{rms}}$" -> "E_rms", "1.5\\tan" -> "1.5 tan"."""
    text = _TEX_COMMAND.sub("", text)
    text = re.sub(r"\\([A-Za-z]+)", r" \1", text)
    return re.sub(r"\s+", " ", text.replace("$", "").replace("{", "").replace("}", "")).strip()


def _series_phrase(ax, line) -> str | None:
    """"label (from a to b)" of a labelled line, its y range where y is data, else its x position."""
    label = line.get_label()
    if not label or label.startswith("_"):
        return None
    in_x, in_y = line.get_transform().contains_branch_seperately(ax.transData)
    x, y = np.broadcast_arrays(np.asarray(line.get_xdata(), dtype=float), np.asarray(line.get_ydata(), dtype=float))
    ok = np.isfinite(x) & np.isfinite(y)
    v = y[ok] if in_y else x[ok] if in_x else np.array([])
    if not v.size:
        return _plain(label)
    where = "" if in_y else "at x = "
    lo, hi = v.min(), v.max()
    return f"{_plain(label)} ({where}{lo:.3g})" if np.isclose(lo, hi) else f"{_plain(label)} (from {lo:.3g} to {hi:.3g})"


def _panel_phrase(ax) -> str:
    """One panel of :func:`figure_alt_text`: title, axes, x range drawn, each labelled line's range."""
    xs = [np.asarray(ln.get_xdata(), dtype=float) for ln in ax.get_lines()
          if ln.get_transform().contains_branch_seperately(ax.transData)[0]]
    xs = np.concatenate([x[np.isfinite(x)] for x in xs]) if xs else np.array([])
    what = f"{_plain(ax.get_ylabel()) or 'values'} against {_plain(ax.get_xlabel()) or 'position'}"
    if xs.size:
        what += f" from {xs.min():.3g} to {xs.max():.3g}"
    bars = [p.get_height() for p in ax.patches if isinstance(p, matplotlib.patches.Rectangle)]
    if bars:
        what += f", {len(bars)} bars from {min(bars):.3g} to {max(bars):.3g}"
    series = [p for p in (_series_phrase(ax, ln) for ln in ax.get_lines()) if p]
    head = f"{_plain(ax.get_title())}: " if ax.get_title() else ""
    return head + what + (f"; {', '.join(series)}" if series else "")


def figure_alt_text(fig) -> str:
    """Alt text of ``fig``: the one its figure function generated (:func:`describe_figure`), else one generated
    from its artists: the figure's title, then per panel its title, the quantities on its axes with the x
    range drawn, its bars' range and each labelled line's range.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure (its axes, texts and lines are read).
    """
    alt = getattr(fig, "bitlab_alt", None)
    if alt:
        return alt
    axes = [ax for ax in fig.axes if ax.get_visible() and ax.get_label() != "<colorbar>"]
    title = _plain(fig._suptitle.get_text()) + ". " if getattr(fig, "_suptitle", None) else ""
    n = len(axes)
    return title + (f"{n} panels. " if n > 1 else "") + ". ".join(_panel_phrase(ax)[:1].upper() + _panel_phrase(ax)[1:]
                                                                  for ax in axes) + "."


def stored_alt_text(name: str) -> str | None:
    """The alt text stored in the committed ``figures/<name>.png`` (its ``Description`` chunk, written by :func:`save_figure`
    from the figure's data), or None when the file or the chunk is missing.

    Parameters
    ----------
    name : str
        Plain file name, with or without ``.png``.
    """
    from PIL import Image

    stem = name[:-4] if name.endswith(".png") else name
    path = paths.FIGURES / f"{stem}.png"
    if not path.exists():
        return None
    with Image.open(path) as im:
        alt = im.info.get("Description")
    return alt.strip() if isinstance(alt, str) and alt.strip() else None
