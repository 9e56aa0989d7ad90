"""Damping models of section 2.2.5, all expressed as modal damping ratios.

* :class:`ConstantDamping` -- one ratio for every mode (section 5.5 uses 1 %);
* :class:`RayleighDamping` -- C = alpha M + beta K, eq. (2-1), fitted to two modes;
* :class:`PowerLawDamping` -- zeta = a f^b with f in Hz, eq. (2-2).

Every model gives ``ratios(omega)`` for the modal path and ``matrix(model)`` for
the state-space path (the physical C, eq. 3-15 inverted for mass-normalised modes:
``C = M Phi diag(2 zeta omega) Phi^T M``; for Rayleigh damping that equals alpha M + beta K).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..defaults import DEFAULT_DAMPING_RATIO
from ..checks import BadTypeError, check_positive, check_real

__all__ = ["as_damping", "check_damping_ratio", "ConstantDamping", "DAMPING_RATIO_RANGE", "DampingModel",
           "PowerLawDamping", "RayleighDamping"]

#: Modal damping ratios accepted, [1e-6, 0.999]. The impulse responses of chapter 3 are for underdamped modes
#: (zeta < 1); within this range the closed-form steady-state energy agrees with the independent state-space
#: reference (:func:`bitlab.vibration.time_domain.steady_rms_state_space`) to better than 1e-9 relative
#: (tests/test_bad_input_round2.py). Outside it the closed form loses accuracy to cancellation: near 0 the
#: energy integrals over a segment subtract terms of order 1 / (zeta omega) (lateral even row of 20 at 150 rpm,
#: 16 elements: 1e-6 relative error at zeta = 1e-10, 8 % at 1e-12, 100 % at 1e-20), near 1 the damped
#: frequency omega sqrt(1 - zeta^2) vanishes and the phasor jumps 1 / omega_d blow up (4e-6 at 0.99999,
#: 7.6e-5 at 1 - 1e-6, 100 % at 1 - 1e-9). Measured drillstring damping is 1e-3 to 0.3.
DAMPING_RATIO_RANGE = (1e-6, 0.999)
_DAMPING_WHY = ("the closed-form steady-state energy is accurate to 1e-9 against the state-space reference only "
                "there: below it the energy integrals cancel to within 1 / (zeta omega), above it the damped "
                "frequency omega sqrt(1 - zeta^2) vanishes")


def check_damping_ratio(name: str, value) -> float:
    """A modal damping ratio in :data:`DAMPING_RATIO_RANGE`; ``ValueError`` with the range and its reason.

    Parameters
    ----------
    name : str
        The argument's name as the caller wrote it.
    value : object
        The ratio (dimensionless).
    """
    lo, hi = DAMPING_RATIO_RANGE
    try:
        return check_real(name, value, lo=lo, hi=hi)
    except BadTypeError:
        raise
    except ValueError as err:
        raise ValueError(f"{err} ({_DAMPING_WHY})") from None


def _check_ratios(zeta: np.ndarray, where: str) -> np.ndarray:
    lo, hi = DAMPING_RATIO_RANGE
    ok = np.isfinite(zeta) & (zeta >= lo) & (zeta <= hi)
    if not np.all(ok):
        bad = zeta[~ok][0]
        raise ValueError(f"{where} gives a modal damping ratio of {bad!r}; allowed: [{lo:g}, {hi:g}] "
                         f"(the impulse responses of chapter 3 are for underdamped modes, zeta in (0, 1), and "
                         f"{_DAMPING_WHY})")
    return zeta


class DampingModel:
    """Base class: subclasses define :meth:`ratios`."""

    def ratios(self, omega: np.ndarray) -> np.ndarray:  # pragma: no cover - interface
        """Modal damping ratios at the natural angular frequencies ``omega`` (rad/s), dimensionless.

        Parameters
        ----------
        omega : numpy.ndarray
            Natural angular frequencies, rad/s.
        """
        raise NotImplementedError

    def matrix(self, model) -> np.ndarray:
        """Physical damping matrix C (N s/m) of a :class:`bitlab.fe.modal.ModalModel` (all modes).

        Parameters
        ----------
        model : bitlab.fe.modal.ModalModel
            The modal model (its M, mode shapes and angular frequencies).
        """
        z = self.ratios(model.omega)
        Mphi = model.M @ model.shapes
        return Mphi @ np.diag(2.0 * z * model.omega) @ Mphi.T


@dataclass(frozen=True)
class ConstantDamping(DampingModel):
    """The same ratio ``zeta`` (in :data:`DAMPING_RATIO_RANGE`, [1e-6, 0.999]) for every mode.

    Parameters
    ----------
    zeta : float, default 0.01
        The damping ratio, in [1e-6, 0.999].
    """

    zeta: float = DEFAULT_DAMPING_RATIO

    def __post_init__(self):
        check_damping_ratio("damping_ratio", self.zeta)

    def ratios(self, omega):
        """Damping ratio of each mode at the angular frequencies ``omega`` (rad/s).

        Parameters
        ----------
        omega : array_like
            Natural angular frequencies, rad/s.
        """
        return np.full(np.shape(omega), float(self.zeta))


@dataclass(frozen=True)
class RayleighDamping(DampingModel):
    """C = alpha M + beta K (eq. 2-1); modal ratio zeta = alpha / (2 omega) + beta omega / 2.

    Parameters
    ----------
    alpha : float
        Mass coefficient, 1/s.
    beta : float
        Stiffness coefficient, s.
    """

    alpha: float
    beta: float

    def __post_init__(self):
        check_real("alpha", self.alpha, lo=0.0)
        check_real("beta", self.beta, lo=0.0)
        if self.alpha == 0.0 and self.beta == 0.0:
            raise ValueError("alpha = 0 and beta = 0 give no damping; allowed: alpha, beta >= 0, not both 0")

    @classmethod
    def fit(cls, f1_hz: float, f2_hz: float, zeta1: float = DEFAULT_DAMPING_RATIO, zeta2: float | None = None) -> "RayleighDamping":
        """Coefficients that give ``zeta1`` at ``f1_hz`` and ``zeta2`` (default zeta1) at ``f2_hz``.

        Parameters
        ----------
        f1_hz : float
            First frequency, Hz (> 0).
        f2_hz : float
            Second frequency, Hz (> 0, not ``f1_hz``).
        zeta1 : float, default 0.01
            Damping ratio at ``f1_hz``.
        zeta2 : float, optional
            Damping ratio at ``f2_hz`` (default ``zeta1``).
        """
        f1 = check_positive("f1_hz", f1_hz)
        f2 = check_positive("f2_hz", f2_hz)
        if f1 == f2:
            raise ValueError(f"f1_hz = f2_hz = {f1!r}; allowed: two different frequencies")
        z1 = check_damping_ratio("zeta1", zeta1)
        z2 = z1 if zeta2 is None else check_damping_ratio("zeta2", zeta2)
        w1, w2 = 2 * np.pi * f1, 2 * np.pi * f2
        a = np.array([[1 / (2 * w1), w1 / 2], [1 / (2 * w2), w2 / 2]])
        alpha, beta = np.linalg.solve(a, [z1, z2])
        if alpha < 0 or beta < 0:
            raise ValueError(f"zeta1 = {z1!r} at {f1!r} Hz and zeta2 = {z2!r} at {f2!r} Hz need a negative "
                             "Rayleigh coefficient; allowed: ratios that give alpha, beta >= 0")
        return cls(float(alpha), float(beta))

    def ratios(self, omega):
        """Damping ratio of each mode at the angular frequencies ``omega`` (rad/s).

        Parameters
        ----------
        omega : array_like
            Natural angular frequencies, rad/s.
        """
        omega = np.asarray(omega, dtype=float)
        return _check_ratios(self.alpha / (2.0 * omega) + self.beta * omega / 2.0, "RayleighDamping")

    def matrix(self, model):
        """Rayleigh damping matrix C = alpha M + beta K (N s/m) of the model's full matrices (eq. 2-1).

        Parameters
        ----------
        model : bitlab.fe.modal.ModalModel
            The modal model (its full M and K).
        """
        return self.alpha * model.M + self.beta * model.K


@dataclass(frozen=True)
class PowerLawDamping(DampingModel):
    """zeta = a f^b with f the natural frequency in Hz (eq. 2-2, Spanos et al. 1997; Payne 1992).

    Parameters
    ----------
    a : float
        Coefficient a of zeta = a f^b.
    b : float
        Exponent b.
    """

    a: float
    b: float

    def __post_init__(self):
        check_positive("a", self.a)
        check_real("b", self.b)

    def ratios(self, omega):
        """Damping ratio of each mode at the angular frequencies ``omega`` (rad/s).

        Parameters
        ----------
        omega : array_like
            Natural angular frequencies, rad/s.
        """
        f = np.asarray(omega, dtype=float) / (2 * np.pi)
        return _check_ratios(self.a * f**self.b, "PowerLawDamping")


def as_damping(damping) -> DampingModel:
    """Accept a :class:`DampingModel` or a number (a constant ratio).

    Parameters
    ----------
    damping : DampingModel or float
        A damping model, or one ratio for every mode (in [1e-6, 0.999]).
    """
    if isinstance(damping, DampingModel):
        return damping
    return ConstantDamping(check_damping_ratio("damping_ratio", damping))
