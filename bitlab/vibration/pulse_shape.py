"""The force one insert delivers while it is in contact with the rock: pulse shapes as sinusoidal pieces.

A pulse shape is a list of *pieces*. Piece p acts on [o_p, o_p + l_p) after the pulse starts, with the force
Re(A_p exp(j Omega_p (t - o_p))), A_p complex (N per N s of impulse), Omega_p >= 0 (rad/s). Everything else
follows from the pieces in one place: the force history (:meth:`PulseShape.force`), the Fourier transform
used by the independent reference (:meth:`PulseShape.spectrum`) and, in
:class:`bitlab.vibration.steady.SteadyEnergy`, the exact energy (a piece is a forcing oscillator, so the
steady state stays a closed form). A new shape is one subclass here and its test.

Shapes (each of area I, the strike's impulse, over a contact of duration d):

``"half-sine"`` (:class:`HalfSine`, the default; section 4.5 extended to a finite contact)
    f(t) = (pi / 2d) I sin(pi t / d) on [0, d]: symmetric about bottom dead centre.
``"loading"`` (:class:`Loading`)
    The insert loads the rock while it moves in (to bottom dead centre, half the contact arc) and unloads
    quickly after: f rises as a quarter sine over the loading time t_r = ``peak_fraction`` d and falls as a
    quarter cosine over the unloading time t_f = ``unload_ratio`` t_r,
    f = c sin(pi t / 2 t_r) on [0, t_r], c cos(pi (t - t_r) / 2 t_f) on [t_r, t_r + t_f], c = pi I / 2 (t_r + t_f).
    Source of the form: indentation tests of rock by a button insert show a loading branch of the
    force-penetration curve several times less stiff than the unloading branch (Lundberg, *Int. J. Rock Mech.
    Min. Sci.* 19, 1982; Karlsson, Lundberg & Sundin, *Int. J. Rock Mech. Min. Sci.* 26, 1989), so the force
    builds over the inward half of the arc and vanishes after a small part of the outward half. The default
    ``unload_ratio`` 0.2 (unloading stiffness five times the loading stiffness) is an assumption within the
    3-10x reported in those tests; the force is smooth (C1) at its peak.

A duration of 0 is the thesis's point impulse (no pieces).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..checks import check_real

__all__ = ["PulseShape", "HalfSine", "Loading", "PULSE_SHAPES", "as_pulse_shape", "check_pulse_s", "pulse_force",
           "half_sine_spectrum"]


def check_pulse_s(pulse_s, period_s: float | None = None) -> float:
    """Validate a contact-pulse duration (s): a finite real >= 0, at most one cone revolution ``period_s``.

    Parameters
    ----------
    pulse_s : float
        Contact-pulse duration (s), >= 0 (0 = the thesis's point impulse).
    period_s : float, optional
        Cone revolution period (s), the upper limit.
    """
    if isinstance(pulse_s, bool) or not isinstance(pulse_s, (int, float, np.integer, np.floating)):
        raise ValueError(f"pulse_s = {pulse_s!r} is not a real number; allowed: a duration in seconds >= 0 "
                         "(0 = the thesis's point impulse), a sequence of them (one per insert) or \"arc\"")
    d = float(pulse_s)
    if not np.isfinite(d) or d < 0.0:
        raise ValueError(f"pulse_s = {pulse_s!r} s is outside the allowed range [0, one cone revolution]")
    if period_s is not None and d > period_s:
        raise ValueError(f"pulse_s = {pulse_s!r} s is longer than one cone revolution ({period_s:g} s at this "
                         f"speed); allowed: [0, {period_s:g}] s")
    return d


def _g(z, length):
    """(exp(z l) - 1) / z, and l where z = 0 (elementwise)."""
    z = np.asarray(z, dtype=complex)
    small = np.abs(z) * length < 1e-300
    with np.errstate(divide="ignore", invalid="ignore"):
        out = np.expm1(z * length) / z
    return np.where(small, length, out)


class PulseShape:
    """A contact-pulse shape: its sinusoidal pieces for a duration ``d`` (s) and a unit impulse (1 N s).

    Subclasses define :meth:`pieces`; the force and the spectrum are computed from them.
    """

    name = "shape"

    def pieces(self, d: float) -> tuple:
        """The pieces ((offset_s, length_s, omega_rad_s, amplitude_n), ...) of a unit-impulse pulse of duration d.

        Parameters
        ----------
        d : float
            Contact duration (s), > 0.
        """
        raise NotImplementedError

    def support_s(self, d: float) -> float:
        """Time from the pulse start to the end of its last piece (s), <= d.

        Parameters
        ----------
        d : float
            Contact duration (s), > 0.
        """
        return max(o + ln for o, ln, _, _ in self.pieces(d))

    def force(self, t, d: float, impulse: float = 1.0) -> np.ndarray:
        """Force (N) at times ``t`` (s) after the pulse start.

        Parameters
        ----------
        t : array_like
            Times from the pulse start (s).
        d : float
            Contact duration (s), > 0.
        impulse : float, default 1
            Pulse area (N s).
        """
        t = np.asarray(t, dtype=float)
        out = np.zeros_like(t)
        for o, ln, om, amp in self.pieces(d):
            inside = (t >= o) & (t < o + ln)
            out = out + np.where(inside, (amp * np.exp(1j * om * (t - o))).real, 0.0)
        return impulse * out

    def spectrum(self, omega, d: float) -> np.ndarray:
        """Fourier transform F(omega) = int f(t) exp(-j omega t) dt of the unit-impulse pulse (1 at omega = 0).

        Parameters
        ----------
        omega : array_like
            Angular frequencies (rad/s).
        d : float
            Contact duration (s), > 0.
        """
        w = np.asarray(omega, dtype=float)
        out = np.zeros(w.shape, dtype=complex)
        for o, ln, om, amp in self.pieces(d):
            out += np.exp(-1j * w * o) * (amp / 2 * _g(1j * (om - w), ln) + np.conj(amp) / 2 * _g(-1j * (om + w), ln))
        return out

    def __repr__(self) -> str:
        return f"{type(self).__name__}()"


@dataclass(frozen=True, repr=False)
class HalfSine(PulseShape):
    """f(t) = (pi / 2d) I sin(pi t / d) on [0, d] (module docstring)."""

    name = "half-sine"

    def pieces(self, d: float) -> tuple:
        """One piece: (0, d, pi / d, -j pi / 2d).

        Parameters
        ----------
        d : float
            Contact duration (s), > 0.
        """
        return ((0.0, d, np.pi / d, -0.5j * np.pi / d),)


@dataclass(frozen=True)
class Loading(PulseShape):
    """A quarter-sine rise over ``peak_fraction`` d, a quarter-cosine fall over ``unload_ratio`` times that.

    Parameters
    ----------
    peak_fraction : float, default 0.5
        Loading time over the contact duration (bottom dead centre is at half the contact arc), in (0, 1].
    unload_ratio : float, default 0.2
        Unloading time over loading time (loading over unloading stiffness), in (0, 1]; the pulse must end
        within the contact: peak_fraction (1 + unload_ratio) <= 1.
    """

    peak_fraction: float = 0.5
    unload_ratio: float = 0.2
    name = "loading"

    def __post_init__(self):
        p = check_real("peak_fraction", self.peak_fraction, lo=0.0, hi=1.0, lo_open=True)
        r = check_real("unload_ratio", self.unload_ratio, lo=0.0, hi=1.0, lo_open=True)
        if p * (1.0 + r) > 1.0 + 1e-12:
            raise ValueError(f"peak_fraction * (1 + unload_ratio) = {p * (1 + r):g} > 1: the pulse would outlast "
                             "the contact; allowed: <= 1")

    def pieces(self, d: float) -> tuple:
        """Two pieces: the rise (quarter sine) and the fall (quarter cosine) of equal peak c.

        Parameters
        ----------
        d : float
            Contact duration (s), > 0.
        """
        tr = self.peak_fraction * d
        tf = self.unload_ratio * tr
        c = np.pi / (2.0 * (tr + tf))
        return ((0.0, tr, np.pi / (2 * tr), -1j * c), (tr, tf, np.pi / (2 * tf), complex(c)))


#: The pulse shapes by name.
PULSE_SHAPES = {"half-sine": HalfSine(), "loading": Loading()}


def as_pulse_shape(shape) -> PulseShape:
    """A :class:`PulseShape` from a name of :data:`PULSE_SHAPES` or a shape itself.

    Parameters
    ----------
    shape : str or PulseShape
        ``"half-sine"``, ``"loading"`` or a :class:`PulseShape` instance.
    """
    if isinstance(shape, PulseShape):
        return shape
    if isinstance(shape, str) and shape in PULSE_SHAPES:
        return PULSE_SHAPES[shape]
    raise ValueError(f"pulse_shape = {shape!r} is not a pulse shape; allowed: {', '.join(map(repr, PULSE_SHAPES))} "
                     "or a bitlab.vibration.pulse_shape.PulseShape")


def pulse_force(t, pulse_s: float, impulse: float = 1.0, shape="half-sine"):
    """Force of one pulse starting at t = 0 (N); for the half sine (pi / 2d) I sin(pi t / d) on [0, d].

    Parameters
    ----------
    t : array_like
        Times from the pulse start (s).
    pulse_s : float
        Pulse duration d (s), > 0.
    impulse : float, default 1
        Pulse area I (N s).
    shape : str or PulseShape, default "half-sine"
        The pulse shape.
    """
    d = check_pulse_s(pulse_s)
    if d == 0.0:
        raise ValueError("pulse_s = 0 is a point impulse, which has no force history; allowed: pulse_s > 0")
    t = np.asarray(t, dtype=float)
    sh = as_pulse_shape(shape)
    return np.where(t == d, 0.0, sh.force(t, d, impulse))


def half_sine_spectrum(omega, pulse_s: float) -> np.ndarray:
    """|F(omega)| of the unit-area half-sine pulse at ``omega`` (rad/s): 1 at omega = 0.

    |F| = |Omega^2 cos(omega d / 2) / (Omega^2 - omega^2)|, Omega = pi / d (pi / 4 at omega = Omega); above
    Omega it falls as (Omega / omega)^2: the modes far above Omega are barely excited. Its zeros are at
    omega d = (2k + 1) pi, k >= 1 (the first at 1.5 / d Hz).

    Parameters
    ----------
    omega : array_like
        Angular frequencies (rad/s).
    pulse_s : float
        Pulse duration d (s), >= 0 (0: a flat spectrum of 1).
    """
    d = check_pulse_s(pulse_s)
    w = np.asarray(omega, dtype=float)
    if d == 0.0:
        return np.ones_like(w)
    big = np.pi / d
    den = big**2 - w**2
    with np.errstate(divide="ignore", invalid="ignore"):
        val = np.abs(big**2 * np.cos(w * d / 2) / den)
    return np.where(np.abs(den) < 1e-12 * big**2, np.pi / 4, val)
