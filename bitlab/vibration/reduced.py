"""The reduced evaluation of the steady energy for mesh-converged models: how many modes to keep.

The exact closed form (:mod:`bitlab.vibration.steady`) costs about 2N (3m)^2 complex products per row
for m modes: right for the 30-mode thesis model, 1000x too much for a 512-element string.
Under a finite contact pulse most of those modes carry almost nothing:

* a mode far above the pulse's corner frequency Omega = pi / d responds quasi-statically,
  q_i ~ phi_i f(t) / omega_i^2; its energy is f^2 phi_i^2 / (2 omega_i^2);
* what is left, the ringing that the pulse's kinks start, has an amplitude
  ~ phi_i Omega^2 / omega_i^3 (the half-sine spectrum falls as (Omega / omega)^2).

The reduced model keeps the lowest ``m`` modes exactly and adds the omitted modes'
quasi-static energy through the residual flexibility at the bit,
G_r = (K^-1)_bit,bit - sum_{kept} phi_i^2 / omega_i^2 (a *static correction*; the energy
stays an exact closed form, see ``residual_flexibility`` in :class:`bitlab.vibration.segments.SegmentForms`).

Tolerance (checked, per speed and insert count). ``tolerance`` is the relative error of
the RMS energy. Because the omitted energy falls steeply with the cut-off (about m^-4 in
the tests), the error of the model with m modes is estimated by its difference to the
model with 2m modes, on a probe set of rows (the even row and six seeded random rows).
``m`` starts at the modes below 8 Omega (at least 16) and doubles until that difference is
below ``tolerance / 10`` (the model with 2m modes, or the exact model once 2m reaches every
mode, is then the *reference*); a bisection then takes the smallest m whose difference to
the reference is below ``tolerance / 3``, so the estimated error is below
tolerance / 3 + tolerance / 10. The check is cached per (cone period, insert count). Near a resonance of the pulse's corner frequency
Omega with a lightly damped mode the closed form itself carries a rounding floor (its
homogeneous and particular parts cancel; about 1e-7 relative for the even row of 20
overlapping pulses on the first axial mode): when the doubling reaches the full model,
the floor is measured (the same model with its modes summed in reverse order) and
differences below twice that floor count as converged, as long as the floor stays below
tolerance / 6; when the doubling stalls (a change not four times smaller than the one before, as truncation
errors fall) and the change is within twice the measured floor, the model is at its rounding floor: it is
accepted and the floor recorded in ``engine.noise``. For the vibration part, where the segments' coefficients
are of the static energy's size and cancel, the slow terms are integrated by quadrature
(:mod:`bitlab.vibration.segments`), which lowers that floor from about 2e-3 to about 1e-10 for the even row of
20 lateral inserts under long pulses (vibration energy 5e-5 of the static); before, the check could keep every
mode there, or accept a value off by tens of percent. It is a check, not a proof: the tests compare the
reduced value against the full exact one on random rows of every motion.
A point impulse (``pulse_s = 0``) has no valid reduction (every mode carries energy); the
engine then evaluates every mode.
"""
from __future__ import annotations

import numpy as np

from .excitation import even_row
from ..checks import check_real

__all__ = ["choose_mode_count", "check_tolerance", "DEFAULT_TOLERANCE", "SMALL_MODEL_MODES",
           "PROBE_ROWS"]

#: Default relative error of the RMS energy for the reduced evaluation.
DEFAULT_TOLERANCE = 1e-6
#: Models with at most this many modes are always evaluated exactly (reduction would not pay).
SMALL_MODEL_MODES = 48
#: Seeded random rows (besides the even row) on which the mode count is checked.
PROBE_ROWS = 6


def check_tolerance(tolerance) -> float:
    """A relative RMS error in the open interval (0, 0.1).

    Parameters
    ----------
    tolerance : float
        The relative RMS error to check.
    """
    return check_real("tolerance", tolerance, lo=0.0, hi=0.1, lo_open=True, hi_open=True)


def choose_mode_count(engine, strikes, n_inserts: int, key) -> int:
    """The smallest mode count whose RMS energy is within ``engine.tolerance`` on the probe rows (module docstring).

    Parameters
    ----------
    engine : bitlab.vibration.steady.SteadyEnergy
        The engine (its ``probe_rms``, ``tolerance``, ``n`` and ``omega``); its ``checks`` and ``noise`` record
        the decision under ``key``.
    strikes : bitlab.vibration.strikes.Strikes
        The excitation at one speed.
    n_inserts : int
        Inserts per row.
    key : hashable
        The record key.
    """
    tol = engine.tolerance
    rng = np.random.default_rng(20240515 + n_inserts)
    probes = np.concatenate([even_row(n_inserts)[None, :],
                             np.sort(rng.uniform(0.0, 360.0, (PROBE_ROWS, n_inserts)), axis=1)])
    log, values = [], {}
    big = max(om for d in set(strikes.durations_s) for _, _, om, _ in strikes.shape.pieces(d))
    m = int(max(16, np.searchsorted(engine.omega, 8.0 * big)))
    m = min(m, engine.n)

    def rms(k):
        if k not in values:
            values[k] = engine.probe_rms(strikes, k, probes)
        return values[k]

    def diff(k, ref):
        return float(np.max(np.abs(rms(k) / rms(ref) - 1.0)))

    def noise(k):
        return float(np.max(np.abs(engine.probe_rms(strikes, k, probes, reverse=True) / rms(k) - 1.0)))

    # 1. a reference: double m until the m -> 2m change is below tolerance / 10
    floor, previous = 0.0, None
    while True:
        if 2 * m >= engine.n:
            ref = engine.n
            break
        err = diff(m, 2 * m)
        log.append((m, 2 * m, err))
        if err <= tol / 10.0:
            ref = 2 * m
            break
        stalled = previous is not None and err > previous / 4.0      # truncation errors fall as m^-4
        if err < tol / 2.0 or stalled:   # is the change above the rounding floor?
            floor = noise(2 * m)
            engine.noise[key] = floor
            if err <= 2.0 * floor and (floor < tol / 6.0 or stalled):
                ref = 2 * m              # converged to the rounding floor (recorded in engine.noise)
                break
        previous = err
        m *= 2
    # 2. the smallest m (bisection) within tolerance / 3 of the reference
    lo, hi = max(1, m // 2), ref
    if ref < engine.n or hi > SMALL_MODEL_MODES:
        while hi - lo > max(2, hi // 16):
            mid = (lo + hi) // 2
            e = diff(mid, ref)
            log.append((mid, ref, e))
            if e <= max(tol / 3.0, 2.0 * floor) and e < tol / 2.0:
                hi = mid
            else:
                lo = mid
    engine.checks[key] = log
    return hi
