"""Argument checks that raise a clear error naming the parameter.

Every public function validates its inputs through these helpers, so bad input
gives ``ValueError: <name> = <value> ...; allowed: <range>`` (or a
:class:`BadTypeError` for a value of the wrong type) instead of a NaN, a silent
clip or a traceback from deep inside numpy, and it does so before any long work.

A 0-d NumPy array (``np.array(90.0)``) counts as the scalar it holds.
"""
from __future__ import annotations

import math
from numbers import Integral, Real

import numpy as np

__all__ = ["BadTypeError", "SEED_MAX", "check_choice", "check_instance", "check_int", "check_nonnegative",
           "check_plausible", "check_positive", "check_real", "check_seed", "scalar", "type_phrase"]

#: Largest seed every generator bitlab uses accepts (NumPy's legacy and SciPy's seeding take 32 bits).
SEED_MAX = 2**32 - 1


class BadTypeError(TypeError, ValueError):
    """A value of the wrong type. A ``TypeError``, and also a ``ValueError`` so that callers that catch
    every refused input with ``except ValueError`` keep working."""


def type_phrase(value) -> str:
    """``value``'s type with its article, for messages: ``"an int"``, ``"a float"``, ``"a NoneType"``.

    Parameters
    ----------
    value : object
        The value whose type is named.
    """
    name = type(value).__name__
    return f"{'an' if name[:1].lower() in 'aeiou' else 'a'} {name}"


def _fmt(value) -> str:
    if isinstance(value, np.generic):
        value = value.item()
    text = repr(value)
    return text if len(text) <= 80 else text[:77] + "..."


def scalar(value):
    """``value`` itself, or the Python scalar a 0-d NumPy array holds.

    Parameters
    ----------
    value : object
        Any value; a 0-d NumPy array is unwrapped, anything else is returned as it is.
    """
    if isinstance(value, np.ndarray) and value.ndim == 0:
        return value.item()
    return value


def _range(lo, hi, lo_open=False, hi_open=False, fmt="{:g}") -> str:
    left = "(" if lo_open else "["
    right = ")" if hi_open else "]"
    lo_s = "-inf" if lo is None else fmt.format(lo)
    hi_s = "inf" if hi is None else fmt.format(hi)
    return f"{left}{lo_s}, {hi_s}{right}"


def check_real(name: str, value, *, lo=None, hi=None, lo_open=False, hi_open=False) -> float:
    """Return ``value`` as float, checking it is a finite real within the bounds.

    A string, bool or sequence raises :class:`BadTypeError`; NaN, inf or a value outside the
    bounds raise ``ValueError``; both messages give the allowed range.

    Parameters
    ----------
    name : str
        The argument's name as the caller wrote it.
    value : object
        The value given.
    lo, hi : float or None
        Bounds (None: unbounded).
    lo_open, hi_open : bool
        Whether a bound itself is excluded.
    """
    kind = type(value)
    if kind is float or kind is int or kind is np.float64:      # fast path: checks run inside search loops
        v = float(value)
    else:
        v0 = scalar(value)
        if isinstance(v0, (bool, np.bool_)) or not isinstance(v0, Real):
            raise BadTypeError(f"{name} = {_fmt(value)} is not a real number (a {type(value).__name__}); "
                               f"allowed: a finite real in {_range(lo, hi, lo_open, hi_open)}")
        v = float(v0)
    if not math.isfinite(v):
        raise ValueError(f"{name} = {_fmt(value)} is not finite; allowed: a finite real in "
                         f"{_range(lo, hi, lo_open, hi_open)}")
    lo_ok = lo is None or (v > lo if lo_open else v >= lo)
    hi_ok = hi is None or (v < hi if hi_open else v <= hi)
    if not (lo_ok and hi_ok):
        raise ValueError(f"{name} = {_fmt(value)} is outside the allowed range {_range(lo, hi, lo_open, hi_open)}")
    return v


def check_positive(name: str, value) -> float:
    """A finite real > 0.

    Parameters
    ----------
    name : str
        The argument's name as the caller wrote it.
    value : object
        The value given.
    """
    return check_real(name, value, lo=0.0, lo_open=True)


def check_nonnegative(name: str, value) -> float:
    """A finite real >= 0.

    Parameters
    ----------
    name : str
        The argument's name as the caller wrote it.
    value : object
        The value given.
    """
    return check_real(name, value, lo=0.0)


def check_int(name: str, value, *, lo=None, hi=None) -> int:
    """An integer (not bool; a NumPy integer or a 0-d integer array is fine) within ``[lo, hi]``.

    Parameters
    ----------
    name : str
        The argument's name as the caller wrote it.
    value : object
        The value given.
    lo, hi : int or None
        Inclusive bounds (None: unbounded).
    """
    if type(value) is int:
        v = value
    else:
        v0 = scalar(value)
        if isinstance(v0, (bool, np.bool_)) or not isinstance(v0, Integral):
            raise BadTypeError(f"{name} = {_fmt(value)} is not an integer (a {type(value).__name__}); "
                               f"allowed: an integer in {_range(lo, hi, fmt='{}')}")
        v = int(v0)
    if (lo is not None and v < lo) or (hi is not None and v > hi):
        raise ValueError(f"{name} = {v} is outside the allowed range {_range(lo, hi, fmt='{}')}")
    return v


def check_seed(name: str, value) -> int:
    """A random seed: an integer in [0, 2**32 - 1] (what NumPy's and SciPy's generators all accept).

    Parameters
    ----------
    name : str
        The argument's name as the caller wrote it.
    value : object
        The value given.
    """
    return check_int(name, value, lo=0, hi=SEED_MAX)


def check_choice(name: str, value, choices) -> str:
    """One of a fixed set of names.

    Parameters
    ----------
    name : str
        The argument's name as the caller wrote it (used in the message).
    value : object
        The value given.
    choices : collection of str
        The allowed values.
    """
    try:
        ok = value in choices
    except TypeError:          # unhashable value against a set
        ok = False
    if not ok:
        raise ValueError(f"{name} = {_fmt(value)} is not one of {sorted(choices)}")
    return value


def check_instance(name: str, value, cls, allowed: str):
    """``value`` if it is a ``cls``; otherwise :class:`BadTypeError` saying what is allowed.

    Parameters
    ----------
    name : str
        The argument's name as the caller wrote it.
    value : object
        The value given.
    cls : type
        The class required.
    allowed : str
        What to say is allowed, e.g. "a Drillstring, e.g. bitlab.thesis_drillstring()".
    """
    if not isinstance(value, cls):
        raise BadTypeError(f"{name} = {_fmt(value)} is not a {cls.__name__} (a {type(value).__name__}); "
                           f"allowed: {allowed}")
    return value


def check_plausible(name: str, value, lo: float, hi: float, unit: str, why: str, slips=()) -> float:
    """A finite real in the plausible range [lo, hi] (in ``unit``), else ``ValueError`` naming the likely slip.

    ``why`` says where the range comes from; ``slips`` is a sequence of (label, factor): if
    ``value * factor`` falls in the range, the message suggests the caller gave the value in
    ``label`` (e.g. ``("millimetres", 1e-3)`` for a length in metres).

    Parameters
    ----------
    name : str
        The argument's name as the caller wrote it.
    value : object
        The value given, in ``unit``.
    lo, hi : float
        The plausible range, in ``unit``.
    unit : str
        The unit of the range, e.g. "m".
    why : str
        Where the range comes from.
    slips : sequence of (str, float)
        Likely unit slips as (label, factor to ``unit``).
    """
    v = check_real(name, value)
    if lo <= v <= hi:
        return v
    hints = [f"{v:g} {label} = {v * f:.4g} {unit}" for label, f in slips if lo <= v * f <= hi]
    hint = f"; did you mean {' or '.join(hints)}?" if hints else ""
    raise ValueError(f"{name} = {_fmt(value)} {unit} is outside the plausible range [{lo:g}, {hi:g}] {unit} "
                     f"({why}){hint}")
