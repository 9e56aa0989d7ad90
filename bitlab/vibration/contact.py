"""The insert-rock contact: a default pulse duration from the cutting geometry, and the bit's own body.

Contact duration (an assumption, derived here). A gauge-row insert of a cone that rolls on
the hole bottom engages the rock while its tip is below the uncut surface. With the row
radius r (eq. 4-1: the row diameter is D / cone_to_bit_ratio, D the bit diameter of
Table 8-1) and the crater depth delta one insert cuts, the insert is in contact over the cone
rotation 2 alpha, cos(alpha) = 1 - delta / r, so

    d = 2 arccos(1 - delta / r) / omega_cone,   omega_cone = 2 pi cone_to_bit_ratio rpm / 60.

With D = 10 5/8 in, ratio 2 (r = 67.5 mm) and the assumed delta = 1 mm of
``data/estimates/bit_body.csv``, alpha = 9.9 degrees and d = 15.0 ms at the thesis's
110 rpm (Table 8-5), 11.0 ms at 150 rpm: at 20 inserts (18 degree pitch, 2 alpha = 19.7
degrees) one or two inserts are in contact at any time, as usually reported for roller-cone
rows. :data:`DEFAULT_PULSE_S` is that value at 110 rpm; :func:`contact_duration_s` gives it at
any speed. The public calls keep ``pulse_s = 0`` (the thesis's point impulse) as their
default; the converged-model studies use :data:`DEFAULT_PULSE_S`, and
:func:`bitlab.thesis.convergence.pulse_sensitivity` shows how the conclusions move over a range of durations.

Bit body. ``data/estimates/bit_body.csv`` holds an *estimate* of the mass (77 kg) and
inertias of a 10 5/8 in tricone bit (see its ``basis`` column and PROVENANCE.md);
:func:`bit_body` turns it into a :class:`bitlab.RigidBody` at the bit node and
:func:`with_bit_body` adds it to a string.
"""
from __future__ import annotations

import csv
from functools import lru_cache

import numpy as np

from .. import paths, units
from ..defaults import BEARING_BIT_RPM
from ..fe.drillstring import Drillstring, RigidBody
from .excitation import DEFAULT_CONE_TO_BIT_RATIO
from ..data import load_table
from ..checks import check_positive

__all__ = ["bit_body_estimates", "bit_diameter_m", "bit_body", "with_bit_body", "contact_duration_s",
           "DEFAULT_PULSE_S", "ASSUMED_PENETRATION_M", "REFERENCE_RPM"]

#: The operating speed of the thesis's bearing chapter (Table 8-5), rpm, at which the default duration is set.
REFERENCE_RPM = BEARING_BIT_RPM


@lru_cache(maxsize=1)
def bit_body_estimates() -> dict:
    """The rows of ``data/estimates/bit_body.csv``: quantity -> (value, unit, basis)."""
    with open(paths.data_file("estimates", "bit_body.csv"), newline="") as fh:
        return {r["quantity"]: (float(r["value"]), r["unit"], r["basis"]) for r in csv.DictReader(fh)}


@lru_cache(maxsize=1)
def bit_diameter_m() -> float:
    """Bit diameter of Table 8-1 (m)."""
    row = load_table("8-1").set_index("quantity").loc["bit_diameter"]
    return float(units.inch_to_m(row["low"]))


#: Assumed crater depth one insert cuts (m), from ``data/estimates/bit_body.csv``.
ASSUMED_PENETRATION_M = bit_body_estimates()["penetration_per_insert"][0] * 1e-3


def contact_duration_s(rpm: float = REFERENCE_RPM, penetration_m: float = ASSUMED_PENETRATION_M,
                       bit_diameter: float | None = None,
                       cone_to_bit_ratio: float = DEFAULT_CONE_TO_BIT_RATIO) -> float:
    """Insert-rock contact time (s) from the contact arc over the cone's angular speed (module docstring).

    Parameters
    ----------
    rpm : float, default 110
        Bit speed (rpm = rev/min), > 0; the cone turns ``cone_to_bit_ratio`` times faster.
    penetration_m : float, default ``ASSUMED_PENETRATION_M``
        Crater depth delta one insert cuts (m), > 0 and below the row radius.
    bit_diameter : float, optional
        Bit diameter D (m), > 0; default Table 8-1's 10 5/8 in.
    cone_to_bit_ratio : float, default 2
        Cone revolutions per bit revolution; the row radius is D / (2 ratio) (eq. 4-1).
    """
    r_rpm = check_positive("rpm", rpm)
    delta = check_positive("penetration_m", penetration_m)
    k = check_positive("cone_to_bit_ratio", cone_to_bit_ratio)
    dia = bit_diameter_m() if bit_diameter is None else check_positive("bit_diameter", bit_diameter)
    r = dia / (2.0 * k)
    if delta >= r:
        raise ValueError(f"penetration_m = {penetration_m!r} must be below the row radius {r:g} m")
    alpha = np.arccos(1.0 - delta / r)
    omega_cone = 2.0 * np.pi * k * r_rpm / 60.0
    return float(2.0 * alpha / omega_cone)


#: Default contact duration for the converged model (s): :func:`contact_duration_s` at 110 rpm (about 15 ms).
DEFAULT_PULSE_S = contact_duration_s()


def bit_body(drillstring: Drillstring) -> RigidBody:
    """The estimated bit body (mass, polar and transverse inertia) as a RigidBody at ``drillstring``'s bit node.

    Parameters
    ----------
    drillstring : Drillstring
        The drillstring whose bit is estimated.
    """
    est = bit_body_estimates()
    return RigidBody(float(drillstring.length_m), est["mass"][0], est["polar_inertia"][0],
                     est["transverse_inertia"][0], name="drill bit (estimate)")


def with_bit_body(drillstring: Drillstring) -> Drillstring:
    """``drillstring`` with :func:`bit_body` added at its bit node.

    Parameters
    ----------
    drillstring : Drillstring
        The drillstring without a bit body.
    """
    return Drillstring(drillstring.segments, drillstring.stabiliser_depths_m, drillstring.top,
                       tuple(drillstring.rigid_bodies) + (bit_body(drillstring),), drillstring.mud_density_kgm3,
                       drillstring.added_mass_coefficient, (drillstring.name + " + bit body").strip())
