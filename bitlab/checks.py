"""Argument checks that raise a clear ``ValueError`` naming the parameter.

Every public function validates its inputs through these helpers, so bad input
gives ``ValueError: <name> = <value> ...; allowed: <range>`` instead of a NaN, a
silent clip or a traceback from deep inside numpy.
"""
from __future__ import annotations

import functools
import math
import warnings
from numbers import Integral, Real

__all__ = ["check_choice", "check_int", "check_nonnegative", "check_positive", "check_real", "renamed_keywords"]


def _fmt(value) -> str:
    return repr(value)


def check_real(name: str, value, *, lo=None, hi=None, lo_open=False, hi_open=False) -> float:
    """Return ``value`` as float, checking it is a finite real within the bounds."""
    if isinstance(value, bool) or not isinstance(value, Real):
        raise ValueError(f"{name} = {_fmt(value)} is not a real number")
    v = float(value)
    if not math.isfinite(v):
        raise ValueError(f"{name} = {_fmt(value)} is not finite")
    lo_ok = lo is None or (v > lo if lo_open else v >= lo)
    hi_ok = hi is None or (v < hi if hi_open else v <= hi)
    if not (lo_ok and hi_ok):
        left = "(" if lo_open else "["
        right = ")" if hi_open else "]"
        lo_s = "-inf" if lo is None else f"{lo:g}"
        hi_s = "inf" if hi is None else f"{hi:g}"
        raise ValueError(f"{name} = {_fmt(value)} is outside the allowed range {left}{lo_s}, {hi_s}{right}")
    return v


def check_positive(name: str, value) -> float:
    """A finite real > 0."""
    return check_real(name, value, lo=0.0, lo_open=True)


def check_nonnegative(name: str, value) -> float:
    """A finite real >= 0."""
    return check_real(name, value, lo=0.0)


def check_int(name: str, value, *, lo=None, hi=None) -> int:
    """An integer (not bool) within ``[lo, hi]``."""
    if isinstance(value, bool) or not isinstance(value, Integral):
        raise ValueError(f"{name} = {_fmt(value)} is not an integer")
    v = int(value)
    if (lo is not None and v < lo) or (hi is not None and v > hi):
        lo_s = "-inf" if lo is None else str(lo)
        hi_s = "inf" if hi is None else str(hi)
        raise ValueError(f"{name} = {v} is outside the allowed range [{lo_s}, {hi_s}]")
    return v


def check_choice(name: str, value, choices) -> str:
    """One of a fixed set of names."""
    if value not in choices:
        raise ValueError(f"{name} = {_fmt(value)} is not one of {sorted(choices)}")
    return value


def renamed_keywords(**old_to_new):
    """Decorator: keep a renamed keyword argument working for one release, with a ``DeprecationWarning``.

    Parameters
    ----------
    **old_to_new : str
        Old keyword name -> new name, e.g. ``renamed_keywords(string="drillstring", mode="motion")``.

    Examples
    --------
    >>> @renamed_keywords(mode="motion")
    ... def f(motion):
    ...     return motion
    >>> import warnings
    >>> with warnings.catch_warnings(record=True) as w:
    ...     warnings.simplefilter("always")
    ...     f(mode="axial"), w[0].category.__name__
    ('axial', 'DeprecationWarning')
    """
    def wrap(func):
        @functools.wraps(func)
        def inner(*args, **kwargs):
            for old, new in old_to_new.items():
                if old in kwargs:
                    if new in kwargs:
                        raise TypeError(f"{func.__name__}() got both {old}= (deprecated) and {new}=; pass only {new}=")
                    warnings.warn(f"{func.__name__}({old}=...) is deprecated; use {new}=...", DeprecationWarning,
                                  stacklevel=2)
                    kwargs[new] = kwargs.pop(old)
            return func(*args, **kwargs)
        return inner
    return wrap
