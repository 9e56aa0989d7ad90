"""Shared pieces of the design explorers: labelled inputs with an error line, figure rendering, parsing.

Every input of an explorer is a :class:`Field`: the ipywidgets control, its label, and an HTML line
beside it that shows the ``ValueError`` message when the value is refused. A figure is drawn on a
plain :class:`matplotlib.figure.Figure` (no pyplot, so drawing from the optimisation thread is safe)
and shown as PNG bytes in an :class:`ipywidgets.Image`, which a saved notebook keeps as a static image.
"""
from __future__ import annotations

import html
import io
import math
import re

import ipywidgets as w
import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

__all__ = ["Field", "Panel", "error_argument", "nice_ceil", "number_box", "number_span", "parse_angles",
           "parse_number", "parse_slider_text", "png_bytes"]

LABEL_WIDTH = "150px"
_ERROR_STYLE = "color:#b00020;font-size:90%"


def parse_number(text, name: str, kind: type = float):
    """A number typed into a box -> ``kind`` (float or int); ValueError naming ``name`` otherwise.

    A browser's number box silently drops what is not a number and turns a pasted "2.5" into 25 or 2;
    the explorers take numbers as text and refuse what they cannot read, saying so beside the box.

    Parameters
    ----------
    text : str or number
        What the box holds.
    name : str
        Argument name used in the error message.
    kind : type, default float
        ``float``, or ``int`` for a count (a whole number is required, "6.0" is accepted).
    """
    if isinstance(text, bool):
        raise TypeError(f"{name} = {text!r} is not a number")
    if isinstance(text, (int, float, np.integer, np.floating)):
        value = float(text)
        shown = _number_text(text)             # messages show 2.5, never np.float64(2.5)
    else:
        raw = str(text).strip()
        if not raw:
            raise ValueError(f"{name} = '' is empty; allowed: a number")
        try:
            value = float(raw)
        except ValueError:
            raise ValueError(f"{name} = {raw!r} is not a number; allowed: digits with an optional decimal point, "
                             "e.g. '150' or '0.01'") from None
        shown = repr(raw)
    if not math.isfinite(value):
        raise ValueError(f"{name} = {shown} is not finite; allowed: a finite number")
    if kind is int:
        if not value.is_integer():
            raise ValueError(f"{name} = {shown} is not a whole number; allowed: a count such as 6 or 20")
        return int(value)
    return value


def _number_text(value) -> str:
    """The text a number box shows for ``value`` (every digit of a float kept, integers without '.0')."""
    if isinstance(value, str):
        return value
    if isinstance(value, (int, np.integer)) or float(value).is_integer():
        return str(int(value))
    return repr(float(value))


def number_box(value, layout=None) -> w.Text:
    """A text box for a number (read with :func:`parse_number` by a :class:`Field` given ``number=``).

    Parameters
    ----------
    value : float or int
        The initial number.
    layout : ipywidgets.Layout, optional
        Its layout.
    """
    return w.Text(value=_number_text(value), continuous_update=False, layout=layout or w.Layout())


def _snap(value: float, step: float) -> float:
    """A slider value on its own grid: arrow keys add ``step`` in binary floating point, so 150 rpm can
    come back as 150.00000000000003, which would reach the record, its file name and the speed keys."""
    decimals = max(0, -math.floor(math.log10(step))) + 3 if step > 0 else 12
    return round(round(value / step) * step, decimals) if step > 0 else value


_SLIDERS = (w.FloatSlider, w.IntSlider, w.FloatRangeSlider, w.IntRangeSlider)
_RANGE_SLIDERS = (w.FloatRangeSlider, w.IntRangeSlider)


def _range_text(value) -> str:
    """The text of a range slider's box: ``"30, 250"``."""
    return ", ".join(_number_text(v) for v in value)


def parse_slider_text(text, slider, name: str):
    """What a slider's number box holds -> a number (a pair for a range slider) within the slider's range.

    A slider's own readout can be typed into, and the browser then clamps a number beyond the range to its
    end without a word; the explorers show a :func:`number_box` instead and refuse such a number here.

    Parameters
    ----------
    text : str
        The box's text: a number, or for a range slider two numbers separated by a comma.
    slider : ipywidgets.FloatSlider, IntSlider, FloatRangeSlider or IntRangeSlider
        The slider (its ``min`` and ``max`` are the allowed range).
    name : str
        Argument name used in the error message.

    Returns
    -------
    float or int, or tuple of two
        The number(s), of the slider's kind.

    Raises
    ------
    ValueError
        For text that is not a number (not two for a range slider), or a number outside ``[min, max]``.
    """
    kind = int if isinstance(slider, (w.IntSlider, w.IntRangeSlider)) else float
    if not isinstance(slider, _RANGE_SLIDERS):
        parts = [text]
    else:
        parts = [p for p in re.split(r"\s*[,;]\s*|\s+", str(text).strip()) if p]
        if len(parts) != 2:
            raise ValueError(f"{name} = {str(text).strip()!r} is not two numbers; allowed: low, high, e.g. "
                             f"'{_number_text(slider.min)}, {_number_text(slider.max)}'")
    values = [parse_number(p, name, kind) for p in parts]
    for v in values:
        if not slider.min <= v <= slider.max:
            shown = f"{str(text).strip()!r}: {_number_text(v)}" if len(values) > 1 else _number_text(v)
            raise ValueError(f"{name} = {shown} is outside the slider's range; allowed: {_number_text(slider.min)} "
                             f"to {_number_text(slider.max)} (type a number within it, or move the slider)")
    return tuple(values) if isinstance(slider, _RANGE_SLIDERS) else values[0]


class Field:
    """An input control with a label and an error line (``.box`` is what is displayed).

    ``name`` is the argument name a ValueError would mention (e.g. ``"damping_ratio"``); ``aliases``
    are further names that route to this field (e.g. the SI name of an inch input). ``number`` (float or
    int) makes the field a number typed as text (:func:`number_box`): :attr:`value` parses it and refuses,
    naming the field, what is not a number of that kind.

    A slider is shown without its own readout, which can be typed into and whose typed number the browser
    clamps to the slider's range without a word; beside it is a number box (:attr:`readout`) that follows the
    slider and can be typed into: :attr:`value` is that box's number, refused (:func:`parse_slider_text`) when
    it is not a number or lies outside the slider's range, and a number typed within the range moves the slider.
    Observe a field with :meth:`observe`, which ignores the slider and the box following each other.

    Parameters
    ----------
    name : str
        The argument name a ValueError would mention, e.g. ``"damping_ratio"``.
    label : str
        The label shown beside the control.
    widget : ipywidgets.Widget
        The input control.
    aliases : sequence of str, default ()
        Further names that route to this field (e.g. the SI name of an inch input).
    unit : str, default ""
        The unit shown after the control.
    number : {float, int}, optional
        The kind of number typed as text, or None for a control holding its own value.
    """

    def __init__(self, name: str, label: str, widget: w.Widget, aliases=(), unit: str = "", number=None):
        self.name = name
        self.number = number
        self.aliases = tuple(aliases)
        self.widget = widget
        self._following = False                 # a slider and its box following each other
        self.readout = self._slider_box(widget, name) if isinstance(widget, _SLIDERS) else None
        self.error = w.HTML(value="", layout=w.Layout(margin="0 0 0 8px"))
        self.error.add_class("bitlab-error")
        self.error.add_class(f"bitlab-error-{name}")
        widget.add_class(f"bitlab-input-{name}")
        self.label = w.HTML(value=f"{html.escape(label)}", layout=w.Layout(width=LABEL_WIDTH))
        parts = [self.label, widget] + ([self.readout] if self.readout is not None else [])
        if unit:
            parts.append(w.HTML(value=f"<small>{html.escape(unit)}</small>", layout=w.Layout(margin="0 0 0 4px")))
        self.box = w.HBox(parts + [self.error])

    def _slider_box(self, slider, name: str) -> w.Text:
        """The number box shown instead of ``slider``'s readout, the two kept in step."""
        value = slider.value
        slider.readout = False
        box = number_box("", w.Layout(width="110px" if isinstance(slider, _RANGE_SLIDERS) else "70px"))
        box.value = _range_text(value) if isinstance(slider, _RANGE_SLIDERS) else _number_text(value)
        box.add_class(f"bitlab-readout-{name}")
        slider.observe(self._slider_moved, names="value")
        box.observe(self._box_typed, names="value")
        return box

    def _follow(self, widget, value) -> None:
        self._following = True
        try:
            widget.value = value
        finally:
            self._following = False

    def _slider_moved(self, change) -> None:
        if not self._following:
            v = change["new"]
            self._follow(self.readout, _range_text(tuple(_snap(x, self.widget.step) for x in v))
                         if isinstance(self.widget, _RANGE_SLIDERS) else _number_text(_snap(v, self.widget.step)))

    def _box_typed(self, change) -> None:
        if not self._following:
            try:
                v = parse_slider_text(change["new"], self.widget, self.name)
            except ValueError:
                return                          # refused by :attr:`value`, the slider left where it was
            if not isinstance(v, tuple) or v[0] <= v[1]:
                self._follow(self.widget, v)

    def observe(self, fn) -> None:
        """Call ``fn(change)`` when the field's value changes (ipywidgets' ``observe`` of ``value``); a slider and
        its number box following each other call it once.

        Parameters
        ----------
        fn : callable
            Called with the change (a dict with ``owner``, ``old``, ``new``).
        """
        for widget in (self.widget,) + ((self.readout,) if self.readout is not None else ()):
            widget.observe(lambda change: None if self._following else fn(change), names="value")

    @property
    def value(self):
        """The field's value: parsed if a number field; a slider's number box parsed and checked against the
        slider's range (which the slider's value is on the slider's grid of)."""
        if self.number is not None:
            return parse_number(self.widget.value, self.name, self.number)
        if self.readout is not None:
            return parse_slider_text(self.readout.value, self.widget, self.name)
        return self.widget.value

    @value.setter
    def value(self, v):
        if self.readout is not None:         # through the box, as if typed: a number beyond the range is refused
            self.readout.value = (v if isinstance(v, str) else _range_text(v) if isinstance(self.widget, _RANGE_SLIDERS)
                                  else _number_text(v))
            return
        self.widget.value = _number_text(v) if isinstance(self.widget, w.Text) and not isinstance(v, str) else v

    def show_error(self, message: str) -> None:
        """Show ``message`` (a refused value's error) beside the widget.

        Parameters
        ----------
        message : str
            The error message; an empty string clears the line.
        """
        self.error.value = f'<span style="{_ERROR_STYLE}">{html.escape(message)}</span>'

    def clear(self) -> None:
        """Clear the error line."""
        self.error.value = ""

    @property
    def message(self) -> str:
        """The error text shown (empty if none)."""
        return html.unescape(re.sub(r"<[^>]+>", "", self.error.value))


def error_argument(message: str, names) -> str | None:
    """Which of ``names`` the bitlab error ``message`` is about (it starts with the argument's name).

    Parameters
    ----------
    message : str
        A bitlab ``ValueError``/``TypeError`` message.
    names : iterable of str
        Candidate argument names; the longest match wins.
    """
    for name in sorted(names, key=len, reverse=True):
        if re.match(rf"{re.escape(name)}\b", message):
            return name
    return None


def parse_angles(text: str, name: str = "angles_deg"):
    """Angles typed as ``"0, 18, 40.5"`` (commas, semicolons or spaces) -> list of floats (degrees).

    Parameters
    ----------
    text : str
        Typed angles (degrees), separated by commas, semicolons or spaces.
    name : str, default "angles_deg"
        Argument name used in the error message.
    """
    parts = [p for p in re.split(r"[,;\s]+", str(text).strip()) if p]
    if not parts:
        raise ValueError(f"{name} = {text!r} is empty; allowed: at least one angle in degrees, e.g. '0, 40, 95'")
    out = []
    for p in parts:
        try:
            out.append(float(p))
        except ValueError:
            raise ValueError(f"{name} = {text!r}: {p!r} is not a number; allowed: angles in degrees separated "
                             "by commas") from None
    return out


def number_span(key: str, value: float, text: str) -> str:
    """HTML for a shown number: ``text`` visible, the full-precision value in ``data-value``.

    Parameters
    ----------
    key : str
        Name put in the span's CSS class ``bitlab-<key>``.
    value : float
        Full-precision value (any unit), written to ``data-value``.
    text : str
        Visible text (HTML-escaped).
    """
    return f'<span class="bitlab-{key}" data-value="{float(value)!r}">{html.escape(text)}</span>'


def nice_ceil(x: float) -> float:
    """The smallest of 1, 1.2, 1.5, 2, 2.5, 3, 4, 5, 6, 8 times a power of ten that is >= ``x`` (> 0):
    a stable axis limit that changes only when the data move past it.

    Parameters
    ----------
    x : float
        The value to round up (> 0).
    """
    if not x > 0 or not math.isfinite(x):
        return 1.0
    e = 10.0 ** math.floor(math.log10(x))
    return next(m * e for m in (1.0, 1.2, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0) if m * e >= x * (1 - 1e-12))


def png_bytes(fig) -> bytes:
    """PNG bytes of what a figure's Agg canvas holds now (fast zlib level; no software stamp).

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        A figure drawn on an Agg canvas.
    """
    from PIL import Image

    canvas = fig.canvas
    w_px, h_px = canvas.get_width_height()
    buf = io.BytesIO()
    Image.frombuffer("RGBA", (w_px, h_px), canvas.buffer_rgba(), "raw", "RGBA", 0, 1).save(
        buf, format="png", compress_level=1)
    return buf.getvalue()


class Panel:
    """One matplotlib axes shown as PNG in an :class:`ipywidgets.Image` (``.image``), redrawn cheaply.

    :meth:`show` redraws the whole *frame* (axes, ticks, the slowly changing artists) only when its key
    changes; otherwise it restores the cached frame and draws just the *animated* artists over it
    (blitting), which is what keeps a slider move well under 200 ms on a slow machine.

    Parameters
    ----------
    size : tuple of float
        Figure size (width, height), inches.
    polar : bool, default False
        Polar axes.
    dpi : int, default 80
        Resolution of the PNG, dots per inch.
    **adjust
        Passed to :meth:`matplotlib.figure.Figure.subplots_adjust`.
    """

    def __init__(self, size, polar: bool = False, dpi: int = 80, **adjust):
        self.fig = Figure(figsize=size, dpi=dpi)
        FigureCanvasAgg(self.fig)
        self.ax = self.fig.add_subplot(1, 1, 1, projection="polar" if polar else None)
        self.fig.subplots_adjust(**adjust)
        self.image = w.Image(format="png", layout=w.Layout(width=f"{size[0] * dpi:.0f}px"))
        self.key = None
        self.state = None
        self.artists = []
        self._background = None

    def _wipe(self):
        ax = self.ax
        for artist in list(ax.lines) + list(ax.patches) + list(ax.texts) + list(ax.collections):
            artist.remove()
        ax.containers.clear()
        if ax.get_legend() is not None:
            ax.get_legend().remove()
        ax.title.set_animated(False)

    def show(self, key, draw_frame, update=None, state=None) -> bool:
        """Show the panel; ``draw_frame(ax)`` draws the frame and returns the animated artists,
        ``update(artists)`` sets their data. Nothing is drawn if neither the frame ``key`` nor the
        animated artists' ``state`` changed. Returns True if the frame was redrawn.

        Parameters
        ----------
        key : hashable
            Identity of the static frame; a new key redraws it.
        draw_frame : callable
            ``draw_frame(ax)`` draws the frame and returns the animated artists.
        update : callable, optional
            ``update(artists)`` sets the animated artists' data.
        state : hashable, optional
            Identity of the animated state; unchanged key and state draw nothing.
        """
        new = key != self.key
        if not new and state is not None and state == self.state:
            return False
        self.state = None
        if new:
            self.key = None
            self._wipe()
            self.artists = list(draw_frame(self.ax) or [])
            for a in self.artists:
                a.set_animated(True)
            self.fig.canvas.draw()
            self._background = self.fig.canvas.copy_from_bbox(self.fig.bbox)
            self.key = key
        else:
            self.fig.canvas.restore_region(self._background)
        if update is not None:
            update(self.artists)
        for a in self.artists:
            self.ax.draw_artist(a)
        self.image.value = png_bytes(self.fig)
        self.state = state
        return new
