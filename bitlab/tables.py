"""Tables for reading: one formatting rule for every notebook (floor 0, generic).

:func:`show` turns a DataFrame into a :class:`Table` that Jupyter renders as a pandas ``Styler``
(HTML) and prints as plain text, both with

* sensible precision chosen from the column name and the values: percentages ``(%)`` to 0.1,
  energies ``(J)`` and other physical quantities to 3 significant figures, counts as integers,
  text left-aligned and never truncated;
* missing values shown as an em dash, never as ``nan`` or an exception's text;
* no tiny negative zero ("-0.0" becomes "0.0");
* for a row MultiIndex, each group label at the top of the rows it spans (not at their bottom, where a
  reader takes it for the next group's) and a rule above each new group.

The HTML has a fixed ``uuid`` derived from the table's content, so a re-executed notebook stores
byte-identical output (the clean-reproduce check of issue 12 relies on it), and the plain-text
``repr`` carries no memory address (nbval compares it).
"""
from __future__ import annotations

import hashlib
import math
import re
from numbers import Integral, Real

import numpy as np
import pandas as pd

__all__ = ["Table", "show", "format_value", "column_format", "MISSING"]

#: How a missing value is shown.
MISSING = "—"

_PERCENT = re.compile(r"(\(%\)|%|pct|percent|margin \(%\))", re.I)
_COUNT = re.compile(r"(^|\b)(count|rollers|inserts|evaluations|revolutions to|n_|Z$|max Z|mode$|modes kept|"
                    r"nearest mode|draws|seed|samples|elements)", re.I)


def _sig(x: float, digits: int) -> str:
    if x == 0 or not math.isfinite(x):
        return f"{x:.{max(digits - 1, 0)}f}" if x == 0 else str(x)
    mag = math.floor(math.log10(abs(x)))
    if -4 <= mag < 6:
        decimals = max(digits - 1 - mag, 0)
        return f"{x:,.{decimals}f}" if abs(x) >= 1e4 else f"{x:.{decimals}f}"
    return f"{x:.{digits - 1}e}"


def format_value(x, kind: str = "auto", digits: int = 3) -> str:
    """One cell as text.

    Parameters
    ----------
    x : object
        The value; ``None`` and NaN become :data:`MISSING`.
    kind : {"auto", "percent", "count", "sig", "text", "raw"}
        ``percent``: 0.1 (``88.5``); ``count``: integer; ``sig``: ``digits`` significant figures;
        ``raw``: ``str(x)``; ``auto``: integers as counts, other reals to ``digits`` significant figures.
    digits : int
        Significant figures for ``sig`` (default 3).
    """
    if x is None or (isinstance(x, float) and math.isnan(x)) or x is pd.NA or x is pd.NaT:
        return MISSING
    if isinstance(x, (bool, np.bool_)):
        return "yes" if x else "no"
    if kind in ("text", "raw") or not isinstance(x, (Real, np.number)):
        return str(x)
    v = float(x)
    if math.isnan(v):
        return MISSING
    if kind == "percent":
        s = f"{v:.1f}"
        return "0.0" if s in ("-0.0",) else s
    if kind == "count" or (kind == "auto" and isinstance(x, (Integral, np.integer))):
        return f"{int(round(v)):d}"
    s = _sig(v, digits)
    return s.lstrip("-") if float(s.replace(",", "")) == 0 else s


def column_format(name, values) -> str:
    """The ``kind`` :func:`format_value` uses for a column called ``name`` holding ``values``.

    Parameters
    ----------
    name : str
        Column name (its unit suffix decides the kind: "(%)" percentages, "(J)" energies, ...).
    values : sequence
        The column's values.
    """
    label = " ".join(map(str, name)) if isinstance(name, tuple) else str(name)
    vals = pd.Series(values)
    numeric = pd.to_numeric(vals, errors="coerce")
    if numeric.notna().sum() == 0 or vals.dtype == object and numeric.notna().sum() < vals.notna().sum():
        return "text"
    finite = numeric.dropna()
    if _PERCENT.search(label):
        return "percent"
    if pd.api.types.is_integer_dtype(vals) or (_COUNT.search(label) and bool((finite == finite.round()).all())):
        return "count"
    return "sig"


_STYLES = [{"selector": "th", "props": [("text-align", "left"), ("vertical-align", "bottom")]},
           {"selector": "th.row_heading", "props": [("vertical-align", "top")]},
           {"selector": "td", "props": [("text-align", "left"), ("white-space", "normal"), ("max-width", "60em")]},
           {"selector": "caption", "props": [("caption-side", "top"), ("text-align", "left"), ("font-weight", "bold")]}]


def _group_rules(index) -> list:
    """A rule above every row where the outermost label of a row MultiIndex changes (no rule for a flat index)."""
    if not isinstance(index, pd.MultiIndex) or len(index) < 2:
        return []
    outer = index.get_level_values(0)
    starts = [i for i in range(1, len(outer)) if outer[i] != outer[i - 1]]
    return [{"selector": f"td.row{i}, th.row_heading.row{i}", "props": [("border-top", "1px solid #888")]}
            for i in starts]


class Table:
    """A formatted table: ``_repr_html_`` is a pandas Styler, ``repr`` is aligned plain text.

    Build it with :func:`show`. ``.styler`` is the underlying :class:`pandas.io.formats.style.Styler`,
    ``.text`` the formatted :class:`pandas.DataFrame` of strings.

    Parameters
    ----------
    text : pandas.DataFrame
        The formatted table, strings.
    styler : pandas.io.formats.style.Styler
        Its HTML form.
    caption : str, optional
        Caption.
    """

    def __init__(self, text: pd.DataFrame, styler, caption: str | None = None):
        self.text = text
        self.styler = styler
        self.caption = caption

    def _repr_html_(self) -> str:
        return self.styler.to_html()

    def __repr__(self) -> str:
        body = self.text.to_string(max_colwidth=None, justify="left")
        return (self.caption + "\n" + body) if self.caption else body

    def to_html(self) -> str:
        """The HTML (with a content-derived, fixed uuid)."""
        return self.styler.to_html()


def show(df, *, caption: str | None = None, digits: int = 3, formats: dict | None = None,
         index: bool = True, transpose: bool = False) -> Table:
    """Format ``df`` for reading (see the module docstring) and return a :class:`Table`.

    Parameters
    ----------
    df : pandas.DataFrame or pandas.Series
        The table (a Series becomes one column).
    caption : str, optional
        Shown above the table.
    digits : int
        Significant figures for physical quantities (default 3).
    formats : dict, optional
        Column name -> kind (see :func:`format_value`) or a callable, overriding the automatic choice,
        e.g. ``{"angle (deg)": "raw"}``.
    index : bool
        Show the index (default True).
    transpose : bool
        Format column by column, then show the columns as rows (for tables of one row per object).
    """
    if isinstance(df, pd.Series):
        df = df.to_frame()
    if not isinstance(df, pd.DataFrame):
        raise TypeError(f"df = {type(df).__name__} is not a pandas DataFrame or Series")
    if not isinstance(digits, Integral) or not 1 <= digits <= 15:
        raise ValueError(f"digits = {digits!r}; allowed: an integer in [1, 15]")
    formats = dict(formats or {})
    text = pd.DataFrame(index=df.index)
    for j, col in enumerate(df.columns):
        values = df.iloc[:, j]
        kind = formats.get(col, None) or column_format(col, values)
        if callable(kind):
            cells = [kind(v) for v in values]
        elif kind in ("text", "raw"):
            cells = [format_value(v, "raw") for v in values]
        else:
            cells = [format_value(v, kind, digits) for v in values]
        text[j] = cells
    text.columns = df.columns
    if pd.api.types.is_float_dtype(text.index) and not isinstance(text.index, pd.MultiIndex):
        text.index = pd.Index([f"{v:g}" for v in text.index], name=text.index.name)
    numeric_cols = [c for j, c in enumerate(df.columns)
                    if (formats.get(c) or column_format(c, df.iloc[:, j])) not in ("text", "raw")]
    if transpose:
        text = text.T
        numeric_cols = []
    digest = hashlib.sha1(pd.util.hash_pandas_object(text.reset_index(drop=True).astype(str), index=False)
                          .to_numpy().tobytes() + repr(list(map(str, df.columns))).encode()).hexdigest()[:10]
    styler = text.style.set_uuid(f"bitlab-{digest}")
    if caption:
        styler = styler.set_caption(caption)
    styler = styler.set_table_styles(_STYLES + _group_rules(text.index if index and not transpose else None))
    if numeric_cols:
        styler = styler.set_properties(subset=numeric_cols, **{"text-align": "right",
                                                               "font-variant-numeric": "tabular-nums"})
    if not index:
        styler = styler.hide(axis="index")
    return Table(text, styler, caption)
