"""bitlab's one result type (floor 0): :class:`Record`, a dataclass with a table, a plot and a file.

A result class derives from :class:`Record` and is a dataclass (frozen for a computed result) whose field names
carry their units (``angles_deg``, ``energy_j``, ``press_force_n``, ``front_life_h``). Every record has the same
method set (the model: ROSS's result objects and python-control's ``TimeResponseData``):

* :meth:`Record.to_dict` / :meth:`Record.from_dict`: JSON-ready values (NumPy arrays and tuples as lists,
  NumPy scalars as Python numbers, nested records as dicts) and back from the field types. Field metadata
  tunes a field: ``{"key": "rpm"}`` writes it under another key, ``{"record": False}`` leaves it out (e.g. a
  long history);
* :meth:`Record.save` / :meth:`Record.load`: that dict as a JSON file, written atomically, read back with
  a ``ValueError`` naming the file and the keys when it is not such a record (a result with a file format of
  its own, such as the rig's CSV records, saves and loads that);
* :meth:`Record.to_pandas`: the record as a table (by default one row of its scalar fields, nested records
  and dicts flattened as ``outer.inner``; a result with a natural table, such as a curve over time or the
  inserts of a row, gives that);
* :meth:`Record.plot`: its figure on a matplotlib axes (a result with nothing to draw says so).

The energy's curves (:mod:`bitlab.vibration.curves`), the optimum of a row search
(:class:`bitlab.patterns.search.RowOptimum`) and its run record, the bearing design, the rig's test plan and
its vibration records are records. :func:`at_stored_precision` rounds a stored row or record to the precision
its numbers have (:data:`STORED_DECIMALS`).
"""
from __future__ import annotations

import dataclasses
import json
import typing
from pathlib import Path

import numpy as np

from .provenance import write_json_atomic

__all__ = ["ENERGY_DIGITS", "ENERGY_KEYS", "Record", "flat_fields", "plot_axes", "STORED_DECIMALS", "TABLE_DECIMALS", "at_stored_precision", "plain",
           "table_at_stored_precision"]

#: Decimals each stored number keeps, by key: a reduction to 1e-4 pp (the reduced evaluation at the physical
#: model's tolerance moves it by up to about 2e-3 pp; a rerun of the same seed by 3e-4 pp) and so a restart's
#: reduction and a cross-speed change, a map's reduction to 1e-3 pp (its tolerance allows 0.2 pp), a search's
#: wall time and a run's duration to 0.01 s, a study's times to 0.1 s. Energies (:data:`ENERGY_KEYS`) keep 7
#: significant digits.
STORED_DECIMALS = {"reduction_pct": 4, "restart_best_pct": 4, "restart_median_pct": 4, "restart_worst_pct": 4,
                   "best_reduction_pct": 4, "final_reduction_pct": 4, "reduction (%)": 3, "standard error (pp)": 4,
                   "duration (ms)": 4, "seconds": 1, "wall_time_s": 2, "duration_s": 2}
#: Significant digits a stored energy keeps (J).
ENERGY_DIGITS = 7


def plain(value):
    """``value`` as JSON-ready Python: arrays and tuples to lists, NumPy scalars to numbers, records to dicts.

    Parameters
    ----------
    value : object
        A number, string, array, sequence, dict or :class:`Record`.

    Returns
    -------
    object
        The same content built from ``dict``, ``list``, ``float``, ``int``, ``bool``, ``str`` and ``None``.
    """
    if isinstance(value, Record):
        return value.to_dict()
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, (list, tuple)):
        return [plain(v) for v in value]
    if isinstance(value, dict):
        return {k: plain(v) for k, v in value.items()}
    return value


#: The energies a stored row or record keeps to :data:`ENERGY_DIGITS` significant digits (J).
ENERGY_KEYS = ("energy_j", "even_energy_j")
#: Decimals a stored TABLE also keeps: the contact-pulse duration of each run, s (0.1 microsecond, as
#: "duration (ms)"). Not for records, whose ``pulse_s`` may be a list, one duration per insert.
TABLE_DECIMALS = STORED_DECIMALS | {"pulse_s": 7}


def _stored_value(key, value, decimals: dict = STORED_DECIMALS) -> float:
    """``value`` of ``key`` at its stored precision (``key`` in ``decimals`` or :data:`ENERGY_KEYS`)."""
    if key in decimals:
        return round(float(value), decimals[key]) + 0.0           # + 0.0: no "-0.0" in the files
    return float(f"{float(value):.{ENERGY_DIGITS}g}")


def at_stored_precision(record: dict) -> dict:
    """A stored row or record at the precision its numbers have: each key of :data:`STORED_DECIMALS` rounded to
    its decimals, ``energy_j`` and ``even_energy_j`` (J) to 7 significant digits; other keys as given.

    Parameters
    ----------
    record : dict
        One row of a study, or the ``result`` of an optimisation record; None values are kept.

    Returns
    -------
    dict
        A copy, rounded (never ``-0.0``).
    """
    out = dict(record)
    for key in (*STORED_DECIMALS, *ENERGY_KEYS):
        if out.get(key) is not None:
            out[key] = _stored_value(key, out[key])
    return out


def table_at_stored_precision(table):
    """A stored table at the precision its numbers have: each column :func:`at_stored_precision` rounds in a row,
    and the pulse duration ``pulse_s`` (:data:`TABLE_DECIMALS`), rounded value by value as there (Python's
    correctly rounded ``round``); other columns and missing values as given.

    Parameters
    ----------
    table : pandas.DataFrame
        A study's table, one run or point per row.

    Returns
    -------
    pandas.DataFrame
        A copy, rounded (never ``-0.0``).
    """
    out = table.copy()
    for column in out.columns:
        numeric = getattr(out[column].dtype, "kind", "O") in "fiu"      # numbers only (not bool, text)
        if numeric and (column in TABLE_DECIMALS or column in ENERGY_KEYS):
            out[column] = [v if v != v else _stored_value(column, v, TABLE_DECIMALS) for v in out[column]]
    return out


def _restore(hint, value):
    """``value`` (from :func:`plain`) as the field type ``hint`` asks for."""
    if value is None:
        return None
    if hint is np.ndarray:
        return np.asarray(value, dtype=float)
    if isinstance(hint, type) and issubclass(hint, Record):
        return hint.from_dict(value)
    if hint is tuple or typing.get_origin(hint) is tuple:
        return tuple(value)
    if hint is float and isinstance(value, (int, float)):
        return float(value)
    return value


class Record:
    """The one result type: ``to_dict`` / ``from_dict``, ``save`` / ``load``, ``to_pandas`` and ``plot`` (module docstring).

    Examples
    --------
    >>> from dataclasses import dataclass
    >>> @dataclass(frozen=True)
    ... class Reading(Record):
    ...     angles_deg: np.ndarray
    ...     energy_j: float
    >>> r = Reading(np.array([0.0, 90.0]), 0.5)
    >>> r.to_dict()
    {'angles_deg': [0.0, 90.0], 'energy_j': 0.5}
    >>> Reading.from_dict(r.to_dict()).angles_deg
    array([ 0., 90.])
    """

    def to_dict(self) -> dict:
        """The record as a JSON-ready dict: one key per field (units in the names), values via :func:`plain`."""
        out = {}
        for f in dataclasses.fields(self):
            if f.metadata.get("record", True):
                out[f.metadata.get("key", f.name)] = plain(getattr(self, f.name))
        return out

    @classmethod
    def from_dict(cls, data: dict):
        """Rebuild a record from :meth:`to_dict`'s dict; fields left out of the dict take their defaults.

        Parameters
        ----------
        data : dict
            Keys as :meth:`to_dict` writes them.

        Returns
        -------
        Record
            An instance of ``cls``; ``ValueError`` for a key that is not a field.
        """
        hints = typing.get_type_hints(cls)
        fields = [f for f in dataclasses.fields(cls) if f.init]
        keys = {f.metadata.get("key", f.name): f for f in fields}
        unknown = sorted(set(data) - set(keys))
        if unknown:
            raise ValueError(f"data has keys {unknown} that are not fields of {cls.__name__}; allowed: {sorted(keys)}")
        required = dataclasses.MISSING
        missing = sorted(k for k, f in keys.items() if k not in data and f.default is required
                         and f.default_factory is required)
        if missing:
            raise ValueError(f"data lacks the keys {missing} that {cls.__name__} needs; it has {sorted(data)}")
        return cls(**{f.name: _restore(hints.get(f.name), data[k]) for k, f in keys.items() if k in data})

    def save(self, path) -> Path:
        """Write the record as JSON (:meth:`to_dict`), atomically: a reader never sees half a file.

        Parameters
        ----------
        path : str or pathlib.Path
            The file written (its folder is created).

        Returns
        -------
        pathlib.Path
            The file.
        """
        return write_json_atomic(_path("path", path), self.to_dict())

    @classmethod
    def load(cls, path):
        """Read a record written by :meth:`save` (or any JSON file of :meth:`to_dict`'s keys).

        Parameters
        ----------
        path : str or pathlib.Path
            The JSON file.

        Returns
        -------
        Record
            An instance of ``cls``; a ``ValueError`` naming the file when it is not JSON or not such a record.
        """
        file = _path("path", path)
        try:
            data = json.loads(file.read_text())
        except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
            raise ValueError(f"path = {str(path)!r} is not a readable JSON file (a record of type {cls.__name__}): "
                             f"{exc}") from exc
        if not isinstance(data, dict):
            raise ValueError(f"path = {str(path)!r} holds a JSON {type(data).__name__}, not a record of type "
                             f"{cls.__name__} (a JSON object)")
        try:
            return cls.from_dict(data)
        except (ValueError, TypeError) as exc:          # a key it lacks or does not know, a value of the wrong kind
            raise ValueError(f"path = {str(path)!r} is not a record of type {cls.__name__}: {exc}") from exc

    def to_pandas(self):
        """The record as a table: one row of its scalar fields (nested records and dicts as ``outer.inner``
        columns; lists and arrays left out). Results with a natural table override this.

        Returns
        -------
        pandas.DataFrame
            One row.
        """
        import pandas as pd
        return pd.DataFrame([flat_fields(self.to_dict())])

    def plot(self, ax=None):
        """Draw the record on ``ax`` (a new figure when None) and return the axes; results with a figure
        override this.

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            Where to draw.
        """
        raise TypeError(f"a record of type {type(self).__name__} has no plot; its numbers are in to_pandas()")


def _path(name: str, path) -> Path:
    """``path`` as a Path; a ``TypeError`` naming the argument when it is not a path."""
    if isinstance(path, (bool, int, float)) or not isinstance(path, (str, Path)) and not hasattr(path, "__fspath__"):
        raise TypeError(f"{name} = {path!r} is not a file path; allowed: a str or pathlib.Path")
    if not str(path).strip():
        raise ValueError(f"{name} = {str(path)!r} is empty; allowed: a file path")
    return Path(path)


def flat_fields(data: dict, prefix: str = "") -> dict:
    """The scalars of a :meth:`Record.to_dict` dict, nested dicts as ``outer.inner`` keys (lists left out).

    Parameters
    ----------
    data : dict
        A record's dict.
    prefix : str, default ""
        Put before every key.

    Returns
    -------
    dict
        Flat key -> scalar.

    Examples
    --------
    >>> flat_fields({"a": 1.0, "b": {"c": "x"}, "d": [1, 2]})
    {'a': 1.0, 'b.c': 'x'}
    """
    out = {}
    for key, value in data.items():
        if isinstance(value, dict):
            out.update(flat_fields(value, f"{prefix}{key}."))
        elif not isinstance(value, list):
            out[f"{prefix}{key}"] = value
    return out


def plot_axes(ax=None, projection: str | None = None):
    """``ax``, or the axes of a new figure (with ``projection``) when None: where a :meth:`Record.plot` draws.

    Parameters
    ----------
    ax : matplotlib.axes.Axes, optional
        Given axes (returned as they are).
    projection : str, optional
        Projection of new axes, e.g. ``"polar"``.
    """
    if ax is not None:
        return ax
    import matplotlib.pyplot as plt
    return plt.figure().add_subplot(projection=projection)
