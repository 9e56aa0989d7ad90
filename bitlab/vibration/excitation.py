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

from ..checks import check_int, check_positive, check_real
from ..defaults import DEFAULT_CONE_TO_BIT_RATIO, DEFAULT_MIN_GAP_DEG

__all__ = ["DEFAULT_CONE_TO_BIT_RATIO", "DEFAULT_MIN_GAP_DEG", "cone_period_s", "cyclic_gaps_deg", "even_row",
           "even_spacing_s", "impulse_times_s", "insert_passing_frequency_hz", "resonance_rpm", "validate_row",
           "validate_rows"]


def cone_period_s(rpm: float, cone_to_bit_ratio: float = DEFAULT_CONE_TO_BIT_RATIO) -> float:
    """Cone revolution period T (s), eq. (4-1) with d/D = 1 / cone_to_bit_ratio.

    Parameters
    ----------
    rpm : float
        Bit speed, rpm, > 0.
    cone_to_bit_ratio : float
        Cone revolutions per bit revolution (default 2, module docstring).

    Returns
    -------
    float
        T = 60 / (rpm cone_to_bit_ratio), s.
    """
    r = check_positive("rpm", rpm)
    k = check_positive("cone_to_bit_ratio", cone_to_bit_ratio)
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
    k = check_positive("cone_to_bit_ratio", cone_to_bit_ratio)
    rpm = np.asarray(rpm, dtype=float)
    if np.any(~np.isfinite(rpm)) or np.any(rpm <= 0):
        raise ValueError(f"rpm = {rpm!r} must be finite and > 0")
    return n * rpm * k / 60.0


def even_row(n_inserts: int) -> np.ndarray:
    """Angles (degrees) of N evenly spaced inserts, starting at 0."""
    n = check_int("n_inserts", n_inserts, lo=1)
    return 360.0 * np.arange(n) / n


def cyclic_gaps_deg(angles_deg: np.ndarray) -> np.ndarray:
    """Gaps between consecutive sorted angles, the last one wrapping through 360 (degrees)."""
    a = np.sort(np.asarray(angles_deg, dtype=float), axis=-1)
    return np.diff(np.concatenate([a, a[..., :1] + 360.0], axis=-1), axis=-1)


def validate_row(angles_deg, min_gap_deg: float = DEFAULT_MIN_GAP_DEG, *, name: str = "angles_deg") -> np.ndarray:
    """Check one insert row and return its angles sorted ascending (degrees).

    Rules (section 5.4): at least one insert; every angle finite and in [0, 360);
    every cyclic gap between neighbours >= ``min_gap_deg`` (a tolerance of 1e-9
    degree absorbs rounding). A violation raises ``ValueError`` naming the
    offending angle or gap.

    Parameters
    ----------
    angles_deg : array_like
        Insert angles of the row, degrees.
    min_gap_deg : float
        Smallest allowed cyclic gap, degrees (default 9, section 5.4).
    name : str
        The argument's name in error messages.
    """
    a = np.asarray(angles_deg, dtype=float)
    if a.ndim != 1 or a.size < 1:
        raise ValueError(f"{name} must be a 1-D sequence of at least one angle; got shape {a.shape}")
    g = check_real("min_gap_deg", min_gap_deg, lo=0.0, hi=360.0)
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{name} contains a non-finite angle: {a[~np.isfinite(a)][0]!r}")
    bad = (a < 0.0) | (a >= 360.0)
    if np.any(bad):
        raise ValueError(f"{name} contains {a[bad][0]!r} degrees; allowed: [0, 360)")
    order = np.sort(a)
    if a.size > 1:
        gaps = cyclic_gaps_deg(order)
        k = int(np.argmin(gaps))
        if gaps[k] < g - 1e-9:
            nxt = order[(k + 1) % a.size]
            raise ValueError(f"{name}: the gap from {order[k]:g} to {nxt:g} degrees is {gaps[k]:g} degrees, below "
                             f"min_gap_deg = {g:g}; allowed: every cyclic gap >= {g:g} degrees")
    return order


def validate_rows(patterns_deg, min_gap_deg: float = DEFAULT_MIN_GAP_DEG) -> np.ndarray:
    """Validate a batch of rows (shape (B, N)); returns them sorted along the last axis.

    Parameters
    ----------
    patterns_deg : array_like
        Rows of insert angles, degrees, shape (B, N) (or (N,) for one row).
    min_gap_deg : float
        Smallest allowed cyclic gap, degrees (default 9, section 5.4).
    """
    p = np.asarray(patterns_deg, dtype=float)
    if p.ndim == 1:
        return validate_row(p, min_gap_deg)[None, :]
    if p.ndim != 2 or p.shape[1] < 1:
        raise ValueError(f"patterns_deg must have shape (B, N) with N >= 1; got shape {p.shape}")
    if not np.all(np.isfinite(p)):
        raise ValueError("patterns_deg contains a non-finite angle")
    if np.any((p < 0.0) | (p >= 360.0)):
        raise ValueError(f"patterns_deg contains {p[(p < 0) | (p >= 360)][0]!r} degrees; allowed: [0, 360)")
    s = np.sort(p, axis=1)
    if s.shape[1] > 1:
        gaps = cyclic_gaps_deg(s)
        if np.any(gaps < min_gap_deg - 1e-9):
            b, k = np.unravel_index(np.argmin(gaps), gaps.shape)
            raise ValueError(f"patterns_deg row {b}: a gap of {gaps[b, k]:g} degrees after {s[b, k]:g} is below "
                             f"min_gap_deg = {min_gap_deg:g}")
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
    k = check_positive("cone_to_bit_ratio", cone_to_bit_ratio)
    f = np.asarray(natural_frequencies_hz, dtype=float)
    return 60.0 * f / (n * h * k)
