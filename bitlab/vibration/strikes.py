"""What the inserts of a cone row deliver: the :class:`Excitation` value.

An excitation is everything about the load except the insert angles: the impulse each insert's strike
delivers (N s, or N m s in torsion), the contact duration of each pulse (s; 0 is the thesis's point impulse,
section 4.5; ``"arc"`` the duration of the contact arc at each speed, :func:`bitlab.vibration.contact.contact_duration_s`),
the pulse shape (:mod:`bitlab.vibration.pulse_shape`) and the part of the energy the objective counts:

``part="total"`` (the thesis's objective, sections 5.3 and 5.5)
    E = KE + PE of the whole motion, including the static deflection under the mean force.
``part="vibration"``
    The energy of the motion about the static deflection under the mean force F = sum_k I_k / T (the mean of
    every modal coordinate removed): the part that the spacing of the inserts can change. The static energy
    1/2 F^2 (K^-1)_bb is reported beside it (:meth:`bitlab.vibration.steady.SteadyEnergy.static_energy`).

Impulses and durations take one value for every insert or one per insert (in the order of the row's angles),
fixed over revolutions, so the steady state stays periodic and the closed form exact.
:meth:`Excitation.at_speed` resolves an excitation at one speed into :class:`Strikes`, the per-insert arrays that
the engine uses.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..checks import check_choice, check_int, check_real
from .contact import ASSUMED_PENETRATION_M, contact_duration_s
from .excitation import DEFAULT_CONE_TO_BIT_RATIO, cone_period_s
from .pulse_shape import PulseShape, as_pulse_shape, check_pulse_s

__all__ = ["Excitation", "Strikes", "ENERGY_PARTS", "POINT_IMPULSE"]

#: The parts of the energy an objective may count.
ENERGY_PARTS = ("total", "vibration")


def _per_insert(name: str, value, lo_open: bool):
    """A float or a tuple of floats, each finite and > 0 (``lo_open``) or >= 0."""
    if isinstance(value, str):
        raise ValueError(f"{name} = {value!r} is not a number; allowed: a number or one per insert")
    arr = np.atleast_1d(np.asarray(value, dtype=object))
    if arr.ndim != 1 or arr.size == 0:
        raise ValueError(f"{name} = {value!r}: allowed a number or a flat, non-empty sequence of numbers (one per insert)")
    out = []
    for v in arr:
        if isinstance(v, bool) or not isinstance(v, (int, float, np.integer, np.floating)):
            raise ValueError(f"{name} = {value!r} holds {v!r}, which is not a real number")
        f = float(v)
        if not np.isfinite(f) or f < 0.0 or (lo_open and f == 0.0):
            raise ValueError(f"{name} = {value!r} holds {v!r}; allowed: finite and {'> 0' if lo_open else '>= 0'}")
        out.append(f)
    return out[0] if np.ndim(value) == 0 else tuple(out)


@dataclass(frozen=True)
class Strikes:
    """An excitation resolved at one speed for rows of N inserts: per-insert arrays (SI).

    Attributes
    ----------
    impulses : tuple of float
        Impulse of each insert's strike (N s), in the order of the row's angles.
    durations_s : tuple of float
        Contact duration of each insert's pulse (s); 0 = point impulse.
    shape : PulseShape
        The pulse shape.
    part : str
        ``"total"`` or ``"vibration"``.
    period_s : float
        The cone period (s).
    """

    impulses: tuple
    durations_s: tuple
    shape: PulseShape
    part: str
    period_s: float

    @property
    def mean_force_n(self) -> float:
        """The mean force over a cone revolution, sum of impulses / T (N)."""
        return float(sum(self.impulses)) / self.period_s

    @property
    def uniform(self) -> bool:
        """True when every insert has the same impulse and duration."""
        return len(set(self.impulses)) == 1 and len(set(self.durations_s)) == 1


@dataclass(frozen=True)
class Excitation:
    """The load a cone row delivers, apart from its insert angles (module docstring).

    Parameters
    ----------
    impulse : float or sequence of float, default 1
        Impulse of each strike (N s, or N m s in torsion), > 0; one value or one per insert (thesis: 1, eq. 4-2).
    pulse_s : float, sequence of float or "arc", default 0
        Contact duration (s), >= 0 and at most one cone revolution; 0 = the thesis's point impulse; one per
        insert; or ``"arc"``: :func:`bitlab.vibration.contact.contact_duration_s` at each speed.
    pulse_shape : str or PulseShape, default "half-sine"
        ``"half-sine"`` or ``"loading"`` (:mod:`bitlab.vibration.pulse_shape`).
    part : {"total", "vibration"}, default "total"
        The energy counted (module docstring).
    penetration_m : float, optional
        Crater depth behind the ``"arc"`` duration (m); default ``ASSUMED_PENETRATION_M`` (1 mm).
    mean_force_n : float, optional
        The row's mean force (N, or N m in torsion), > 0: each strike then delivers F T / N times ``impulse``
        (``impulse`` becomes a relative weight), whatever the speed and insert count. None (default): the
        impulse itself (the thesis: 1 N s a strike, so the mean force grows with inserts and speed).
    """

    impulse: object = 1.0
    pulse_s: object = 0.0
    pulse_shape: object = "half-sine"
    part: str = "total"
    penetration_m: float = ASSUMED_PENETRATION_M
    mean_force_n: object = None

    def __post_init__(self):
        object.__setattr__(self, "impulse", _per_insert("impulse", self.impulse, lo_open=True))
        if isinstance(self.pulse_s, str):
            if self.pulse_s != "arc":
                raise ValueError(f"pulse_s = {self.pulse_s!r}; allowed: a duration in seconds >= 0, one per insert, "
                                 "or \"arc\" (the contact arc's duration at each speed)")
        elif np.ndim(self.pulse_s) == 0:
            object.__setattr__(self, "pulse_s", check_pulse_s(self.pulse_s))
        else:
            object.__setattr__(self, "pulse_s", _per_insert("pulse_s", self.pulse_s, lo_open=False))
            if 0.0 in self.pulse_s and any(d > 0 for d in self.pulse_s):
                raise ValueError(f"pulse_s = {self.pulse_s!r} mixes point impulses (0) and pulses; allowed: all 0 "
                                 "or all > 0")
        object.__setattr__(self, "pulse_shape", as_pulse_shape(self.pulse_shape))
        check_choice("part", self.part, ENERGY_PARTS)
        contact_duration_s(penetration_m=self.penetration_m)          # checks the depth against the row radius
        if self.mean_force_n is not None:
            object.__setattr__(self, "mean_force_n", check_real("mean_force_n", self.mean_force_n, lo=0.0, lo_open=True))

    @property
    def point_impulse(self) -> bool:
        """True for the thesis's point impulses (every duration 0)."""
        return not isinstance(self.pulse_s, str) and not np.any(self.pulse_s)

    def n_inserts(self):
        """The insert count the per-insert values fix (None when every value is one for all)."""
        sizes = {len(v) for v in (self.impulse, self.pulse_s) if isinstance(v, tuple)}
        if len(sizes) > 1:
            raise ValueError(f"impulse and pulse_s give {sorted(sizes)} values: one per insert must agree")
        return sizes.pop() if sizes else None

    def durations_at(self, rpm: float, n_inserts: int, cone_to_bit_ratio: float = DEFAULT_CONE_TO_BIT_RATIO) -> tuple:
        """The contact duration of each of ``n_inserts`` pulses at ``rpm`` (s), checked against the cone period.

        Parameters
        ----------
        rpm : float
            Bit speed (rpm = rev/min).
        n_inserts : int
            Inserts in the row.
        cone_to_bit_ratio : float, default 2
            Cone revolutions per bit revolution.
        """
        n = self._check_count(n_inserts)
        period = cone_period_s(rpm, cone_to_bit_ratio)
        if isinstance(self.pulse_s, str):
            d = (contact_duration_s(rpm, self.penetration_m, cone_to_bit_ratio=cone_to_bit_ratio),) * n
        elif isinstance(self.pulse_s, tuple):
            d = self.pulse_s
        else:
            d = (self.pulse_s,) * n
        for v in set(d):
            check_pulse_s(v, period)
        return tuple(float(v) for v in d)

    def _check_count(self, n_inserts: int) -> int:
        n = check_int("n_inserts", n_inserts, lo=1)
        fixed = self.n_inserts()
        if fixed is not None and fixed != n:
            raise ValueError(f"the excitation gives {fixed} per-insert values but the row has {n} inserts; "
                             "allowed: one value per insert of the row")
        return n

    def at_speed(self, rpm: float, n_inserts: int, cone_to_bit_ratio: float = DEFAULT_CONE_TO_BIT_RATIO) -> Strikes:
        """The excitation resolved at ``rpm`` for rows of ``n_inserts``: :class:`Strikes`.

        Parameters
        ----------
        rpm : float
            Bit speed (rpm = rev/min).
        n_inserts : int
            Inserts in the row.
        cone_to_bit_ratio : float, default 2
            Cone revolutions per bit revolution.
        """
        n = self._check_count(n_inserts)
        imp = self.impulse if isinstance(self.impulse, tuple) else (self.impulse,) * n
        period = cone_period_s(rpm, cone_to_bit_ratio)
        if self.mean_force_n is not None:
            imp = tuple(self.mean_force_n * period / n * w for w in imp)
        return Strikes(tuple(float(v) for v in imp), self.durations_at(rpm, n, cone_to_bit_ratio), self.pulse_shape,
                       self.part, period)

    def replace(self, **changes) -> "Excitation":
        """A copy with some fields changed (checked again).

        Parameters
        ----------
        **changes
            Fields of :class:`Excitation` and their new values.
        """
        fields = dict(impulse=self.impulse, pulse_s=self.pulse_s, pulse_shape=self.pulse_shape, part=self.part,
                      penetration_m=self.penetration_m, mean_force_n=self.mean_force_n)
        unknown = set(changes) - set(fields)
        if unknown:
            raise ValueError(f"unknown Excitation field(s) {sorted(unknown)}; allowed: {sorted(fields)}")
        fields.update(changes)
        return Excitation(**fields)


#: The thesis's excitation: unit point impulses, total energy.
POINT_IMPULSE = Excitation()
