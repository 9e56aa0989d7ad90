"""The cone-row excitation of section 4.5: a periodic train of unit impulses.

Cone speed. Eq. (4-1) gives the cone revolution period T = (60 / rpm) (d / D),
with D the bit diameter and d the diameter of the cone row at the bit's outer
diameter. A cone rolling on the hole bottom turns D/d times per bit revolution;
section 5.5's "d/D = 2" would make the cone turn at half the bit speed, while
chapter 11 (20 inserts at 150 rpm excite 100 Hz) and Table 8-5 (35 million
revolutions = 2625 h at 110 rpm) both need the cone to turn *twice* per bit
revolution. bitlab therefore takes the cone-to-bit speed ratio D/d as the
parameter ``cone_to_bit_ratio`` with default 2.0, i.e. T = 60 / (rpm * 2).
"""
from __future__ import annotations

import numpy as np

from ..checks import BadTypeError, check_int, check_real, scalar
from ..defaults import DEFAULT_CONE_TO_BIT_RATIO, DEFAULT_MIN_GAP_DEG, MOTIONS
from ..fe.drillstring import Drillstring, Segment
from ..plausibility import MAX_CONE_TO_BIT_RATIO, MAX_RPM, warn_if_radians

__all__ = ["DEFAULT_CONE_TO_BIT_RATIO", "DEFAULT_MIN_GAP_DEG", "MAX_RPM", "check_rpm",
           "check_rpms", "check_cone_to_bit_ratio", "check_operating_point", "check_min_gap", "check_drillstring", "cone_period_s",
           "even_spacing_s", "insert_passing_frequency_hz", "even_row", "cyclic_gaps_deg", "validate_row",
           "validate_rows", "impulse_times_s", "resonance_rpm"]



def check_rpm(rpm, name: str = "rpm") -> float:
    """A speed in rev/min: finite, in (0, :data:`MAX_RPM`]; a 0-d array counts as its scalar.

    Parameters
    ----------
    rpm : float
        Bit speed, rpm.
    name : str
        The argument's name in error messages.
    """
    return check_real(name, rpm, lo=0.0, hi=MAX_RPM, lo_open=True)


def check_rpms(rpm, name: str = "rpm") -> tuple:
    """One speed or a non-empty sequence of speeds (rev/min), each as :func:`check_rpm`; a tuple of floats.

    Parameters
    ----------
    rpm : float or sequence of float
        Bit speed(s), rpm.
    name : str
        The argument's name in error messages.
    """
    rpm = scalar(rpm)
    if isinstance(rpm, (str, bytes)):
        raise BadTypeError(f"{name} = {rpm!r} is a string; allowed: a speed or a list of speeds in "
                           f"(0, {MAX_RPM:g}] rpm")
    items = list(np.ravel(rpm)) if isinstance(rpm, (list, tuple, np.ndarray)) else [rpm]
    if len(items) == 0:
        raise ValueError(f"{name} = {rpm!r} is empty; allowed: one speed or a non-empty list of speeds in "
                         f"(0, {MAX_RPM:g}] rpm")
    out = []
    for v in items:
        try:
            out.append(check_rpm(v, name))
        except ValueError as err:
            if len(items) == 1:
                raise
            shown = v.item() if isinstance(v, np.generic) else v
            raise type(err)(f"{name} = {rpm!r} contains {shown!r}: {err}") from None
    return tuple(out)


def check_cone_to_bit_ratio(ratio, name: str = "cone_to_bit_ratio") -> float:
    """Cone revolutions per bit revolution, in (0, :data:`MAX_CONE_TO_BIT_RATIO`].

    Parameters
    ----------
    ratio : float
        Cone revolutions per bit revolution.
    name : str
        The argument's name in error messages.
    """
    return check_real(name, ratio, lo=0.0, hi=MAX_CONE_TO_BIT_RATIO, lo_open=True)


def check_min_gap(min_gap_deg, n_inserts: int | None = None, name: str = "min_gap_deg",
                  count_name: str | None = None) -> float:
    """A minimum cyclic gap (degrees) in [0, 360 / n_inserts]: n inserts cannot all keep larger gaps.

    Parameters
    ----------
    min_gap_deg : float
        Minimum cyclic gap between neighbouring inserts, degrees (section 5.4).
    n_inserts : int or None
        Inserts of the row (None: only [0, 360] is checked).
    name : str
        The argument's name in error messages.
    count_name : str or None
        The caller's name for the insert count (e.g. ``"n_inserts"``), named in the message.
    """
    hi = 360.0 if n_inserts is None or n_inserts < 2 else 360.0 / n_inserts
    try:
        return check_real(name, min_gap_deg, lo=0.0, hi=hi + 1e-9)
    except BadTypeError:
        raise
    except ValueError:
        g = scalar(min_gap_deg)
        if not (isinstance(g, (int, float)) and np.isfinite(g) and g > hi):
            raise
        what = f"{count_name} = {n_inserts}" if count_name else f"a row of {n_inserts} inserts"
        product = f"{count_name} * {name}" if count_name else f"N * {name}"
        raise ValueError(f"{name} = {g!r} is outside the allowed range [0, {hi:g}] for {what}: {product} = "
                         f"{n_inserts} * {g:g} = {n_inserts * g:g} degrees exceeds 360") from None


def check_drillstring(string, name: str = "string") -> Drillstring:
    """``string`` if it is a :class:`bitlab.Drillstring`; a :class:`BadTypeError` that says how otherwise.

    Parameters
    ----------
    string : Drillstring
        The value to check.
    name : str
        The argument's name in error messages.
    """
    if isinstance(string, Drillstring):
        return string
    if isinstance(string, Segment):
        raise BadTypeError(f"{name} = Segment({string.name!r}, ...) is one bitlab.Segment, not a bitlab.Drillstring; allowed: a "
                           "Drillstring, e.g. bitlab.Drillstring((segment,)) or bitlab.thesis_drillstring()")
    raise BadTypeError(f"{name} = {string!r} is not a bitlab.Drillstring (a {type(string).__name__}); allowed: a "
                       "Drillstring, e.g. bitlab.thesis_drillstring()")


def check_operating_point(drillstring, motion: str, rpm, cone_to_bit_ratio=DEFAULT_CONE_TO_BIT_RATIO) -> None:
    """The checks every energy entry point makes first: a Drillstring, a motion, one speed and a
    speed ratio (``ValueError`` / :class:`bitlab.checks.BadTypeError` naming the argument).

    Parameters
    ----------
    drillstring : Drillstring
        The FE model.
    motion : str
        "lateral", "axial" or "torsional".
    rpm : float
        Bit speed, rpm.
    cone_to_bit_ratio : float
        Cone revolutions per bit revolution.
    """
    check_drillstring(drillstring, "drillstring")
    if motion not in MOTIONS:
        raise ValueError(f"motion = {motion!r} is not one of {sorted(MOTIONS)}")
    drillstring.check_bit_free(motion)
    check_rpm(rpm)
    check_cone_to_bit_ratio(cone_to_bit_ratio)


def cone_period_s(rpm: float, cone_to_bit_ratio: float = DEFAULT_CONE_TO_BIT_RATIO) -> float:
    """Cone revolution period T (s), eq. (4-1) with d/D = 1 / cone_to_bit_ratio.

    Parameters
    ----------
    rpm : float
        Bit speed, rpm, in (0, 1000] (:func:`check_rpm`).
    cone_to_bit_ratio : float
        Cone revolutions per bit revolution (default 2, module docstring).

    Returns
    -------
    float
        T = 60 / (rpm cone_to_bit_ratio), s.
    """
    r = check_rpm(rpm)
    k = check_cone_to_bit_ratio(cone_to_bit_ratio)
    return 60.0 / (r * k)


def even_spacing_s(rpm: float, n_inserts: int, cone_to_bit_ratio: float = DEFAULT_CONE_TO_BIT_RATIO) -> float:
    """Time between impulses of an evenly spaced row, eq. (4-2): T / N (s).

    Parameters
    ----------
    rpm : float
        Bit speed, rpm, > 0.
    n_inserts : int
        Inserts N of the row, >= 1.
    cone_to_bit_ratio : float
        Cone revolutions per bit revolution (default 2, module docstring).
    """
    n = check_int("n_inserts", n_inserts, lo=1)
    return cone_period_s(rpm, cone_to_bit_ratio) / n


def insert_passing_frequency_hz(n_inserts: int, rpm, cone_to_bit_ratio: float = DEFAULT_CONE_TO_BIT_RATIO):
    """Impulse rate of an evenly spaced row, N / T (Hz); ``rpm`` may be an array.

    Parameters
    ----------
    n_inserts : int
        Inserts N of the row, >= 1.
    rpm : float or array_like
        Bit speed(s), rpm, > 0.
    cone_to_bit_ratio : float
        Cone revolutions per bit revolution (default 2, module docstring).

    Returns
    -------
    float or numpy.ndarray
        N rpm cone_to_bit_ratio / 60, Hz (chapter 11: 20 inserts at 150 rpm give 100 Hz).
    """
    n = check_int("n_inserts", n_inserts, lo=1)
    k = check_cone_to_bit_ratio(cone_to_bit_ratio)
    if np.ndim(rpm) == 0:
        return n * check_rpm(rpm) * k / 60.0
    r = np.asarray(check_rpms(rpm), dtype=float).reshape(np.shape(rpm))
    return n * r * k / 60.0


def even_row(n_inserts: int) -> np.ndarray:
    """Angles (degrees) of N evenly spaced inserts, starting at 0.

    Parameters
    ----------
    n_inserts : int
        Number of inserts N (>= 1).
    """
    n = check_int("n_inserts", n_inserts, lo=1)
    return 360.0 * np.arange(n) / n


def cyclic_gaps_deg(angles_deg: np.ndarray) -> np.ndarray:
    """Gaps between consecutive sorted angles, the last one wrapping through 360 (degrees).

    Parameters
    ----------
    angles_deg : numpy.ndarray
        Insert angles, degrees (any order).
    """
    a = np.sort(np.asarray(angles_deg, dtype=float), axis=-1)
    return np.diff(np.concatenate([a, a[..., :1] + 360.0], axis=-1), axis=-1)


def _angle_array(value, name: str) -> np.ndarray:
    """``value`` as a float array of angles; a string, non-numeric entries or a ragged batch raise with ``name``."""
    if isinstance(value, (str, bytes)):
        raise BadTypeError(f"{name} = {value!r} is a string; allowed: a sequence of angles in degrees, "
                           "e.g. [0, 120, 240]")
    try:
        a = np.asarray(value)
    except ValueError:
        lengths = [len(r) if hasattr(r, "__len__") else 1 for r in value]
        raise ValueError(f"{name} is ragged: its rows have {lengths} angles; allowed: a (B, N) array, every row "
                         "with the same number N of inserts") from None
    if a.dtype == object:
        lengths = sorted({len(r) if hasattr(r, "__len__") else 1 for r in a.ravel()})
        if a.ndim == 1 and len(lengths) > 1:
            raise ValueError(f"{name} is ragged: its rows have {lengths} angles; allowed: a (B, N) array, every "
                             "row with the same number N of inserts")
    if a.dtype.kind not in "iuf":
        raise BadTypeError(f"{name} = {value!r} holds {a.dtype} values, not numbers; allowed: angles in degrees "
                           "(real numbers in [0, 360))")
    return a.astype(float)


def _check_sorted_rows(s: np.ndarray, g: float, name: str, batch: bool) -> None:
    """Cyclic gaps of sorted rows ``s`` (B, N): every gap > 0 (distinct angles) and >= g."""
    if s.shape[1] < 2:
        return
    gaps = cyclic_gaps_deg(s)
    b, k = np.unravel_index(np.argmin(gaps), gaps.shape)
    worst = gaps[b, k]
    where = f"{name} row {b}" if batch else name
    n = s.shape[1]
    if worst <= 0.0:
        raise ValueError(f"{where}: the angle {s[b, k]:g} degrees appears more than once (the gap after it is 0 degrees); allowed: distinct "
                         f"angles with every cyclic gap >= min_gap_deg = {g:g} degrees")
    if worst < g - 1e-9:
        raise ValueError(f"{where}: the gap from {s[b, k]:g} to {s[b, (k + 1) % n]:g} degrees is {worst:g} "
                         f"degrees, below min_gap_deg = {g:g}; allowed: every cyclic gap >= {g:g} degrees")


def validate_row(angles_deg, min_gap_deg: float = DEFAULT_MIN_GAP_DEG, *, name: str = "angles_deg",
                 warn_radians: bool = True) -> np.ndarray:
    """Check one insert row and return its angles sorted ascending (degrees).

    Rules (section 5.4): at least one insert; every angle a finite real in [0, 360);
    the angles distinct; every cyclic gap between neighbours >= ``min_gap_deg``, itself
    in [0, 360 / N] (a tolerance of 1e-9 degree absorbs rounding). A violation raises
    ``ValueError`` (a :class:`bitlab.checks.BadTypeError` for a string or non-numeric
    entries) naming ``name`` and the offending angle or gap. A row of two or more angles all below
    2 pi = 6.283 degrees is accepted with a ``UserWarning`` that they look like radians
    (:func:`bitlab.plausibility.warn_if_radians`; ``warn_radians=False`` for rows already checked).

    Parameters
    ----------
    angles_deg : array_like
        Insert angles of the row, degrees.
    min_gap_deg : float
        Smallest allowed cyclic gap, degrees (default 9, section 5.4).
    name : str
        The argument's name in error messages.
    warn_radians : bool, default True
        Whether to warn about a row that looks like radians.
    """
    a = _angle_array(angles_deg, name)
    if a.ndim != 1 or a.size < 1:
        raise ValueError(f"{name} must be a 1-D sequence of at least one angle; got shape {a.shape}")
    g = check_min_gap(min_gap_deg, a.size)
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{name} contains a non-finite angle: {a[~np.isfinite(a)][0]!r}; allowed: [0, 360)")
    bad = (a < 0.0) | (a >= 360.0)
    if np.any(bad):
        raise ValueError(f"{name} contains {a[bad][0]!r} degrees; allowed: [0, 360)")
    order = np.sort(a)
    _check_sorted_rows(order[None, :], g, name, batch=False)
    if warn_radians:
        warn_if_radians(name, order)
    return order


def validate_rows(patterns_deg, min_gap_deg: float = DEFAULT_MIN_GAP_DEG, *, name: str = "patterns_deg") -> np.ndarray:
    """Validate a batch of rows (shape (B, N)) as :func:`validate_row`; returns them sorted along the last axis.

    Parameters
    ----------
    patterns_deg : array_like
        Rows of insert angles, degrees, shape (B, N) (or (N,) for one row).
    min_gap_deg : float
        Smallest allowed cyclic gap, degrees (default 9, section 5.4).
    name : str
        The argument's name in error messages.
    """
    p = _angle_array(patterns_deg, name)
    if p.ndim == 1:
        return validate_row(p, min_gap_deg, name=name)[None, :]
    if p.ndim != 2 or p.shape[1] < 1 or p.shape[0] < 1:
        raise ValueError(f"{name} must have shape (B, N) with B, N >= 1; got shape {p.shape}")
    g = check_min_gap(min_gap_deg, p.shape[1])
    if not np.all(np.isfinite(p)):
        raise ValueError(f"{name} contains a non-finite angle: {p[~np.isfinite(p)][0]!r}; allowed: [0, 360)")
    if np.any((p < 0.0) | (p >= 360.0)):
        raise ValueError(f"{name} contains {p[(p < 0) | (p >= 360)][0]!r} degrees; allowed: [0, 360)")
    s = np.sort(p, axis=1)
    _check_sorted_rows(s, g, name, batch=True)
    if p.shape[1] >= 2 and s[:, -1].max() < 2.0 * np.pi:
        warn_if_radians(name, s.ravel())
    return s


def impulse_times_s(angles_deg, rpm: float, cone_to_bit_ratio: float = DEFAULT_CONE_TO_BIT_RATIO) -> np.ndarray:
    """Impulse times within one cone revolution, t_k = theta_k / 360 * T (s), sorted (eq. 4-1).

    Parameters
    ----------
    angles_deg : array_like
        Insert angles of the row, degrees, in [0, 360).
    rpm : float
        Bit speed, rpm, > 0.
    cone_to_bit_ratio : float
        Cone revolutions per bit revolution (default 2, module docstring).
    """
    a = validate_row(angles_deg, 0.0)
    return a / 360.0 * cone_period_s(rpm, cone_to_bit_ratio)


def resonance_rpm(n_inserts: int, natural_frequencies_hz, cone_to_bit_ratio: float = DEFAULT_CONE_TO_BIT_RATIO,
                  harmonic: int = 1) -> np.ndarray:
    """Bit speeds (rpm) at which the even row's ``harmonic``-th insert-passing harmonic meets each natural frequency.

    Parameters
    ----------
    n_inserts : int
        Inserts N of the even row, >= 1.
    natural_frequencies_hz : array_like
        Natural frequencies, Hz.
    cone_to_bit_ratio : float
        Cone revolutions per bit revolution (default 2, module docstring).
    harmonic : int
        Harmonic h of the insert-passing frequency, >= 1.

    Returns
    -------
    numpy.ndarray
        60 f / (N h cone_to_bit_ratio), rpm.
    """
    n = check_int("n_inserts", n_inserts, lo=1)
    h = check_int("harmonic", harmonic, lo=1)
    k = check_cone_to_bit_ratio(cone_to_bit_ratio)
    f = np.asarray(natural_frequencies_hz, dtype=float)
    return 60.0 * f / (n * h * k)
