"""bitlab's physical model of a cone row on the drillstring: :func:`physical_model` (the string and its excitation).

The thesis's model (16 elements, unit point impulses, total energy) does not converge with the mesh and counts
the static deflection that no spacing can change. The physical model makes each of its choices a named
assumption with a source:

============================  =====================================================================================
choice                        value (source)
============================  =====================================================================================
mesh                          :data:`PHYSICAL_ELEMENTS` elements per motion: the coarsest of 16, 32, ..., 256
                              whose even-row and random-row energies are within 0.1 % of 512 elements at the speeds
                              and insert counts of chapter 6 (lateral 128; axial 256; torsional 256, where 20
                              inserts at 150 rpm stay 0.2 % off: the rods converge as h^2); a test re-derives it
bit body                      the estimated 77 kg body at the bit node (``data/estimates/bit_body.csv``)
contact duration              the contact arc's duration at each speed, ``pulse_s="arc"`` (1 mm crater depth,
                              :func:`bitlab.vibration.contact.contact_duration_s`: 27.4 ms at 60 rpm, 11.0 ms at 150)
pulse shape                   half sine (``"loading"`` is the alternative studied)
mean force                    the row's share of Table 8-1's weight on bit (axial), its lateral component, and the
                              row's share of the rotary torque (torsional): :func:`row_mean_force`
energy counted                ``part="vibration"``: the motion about the static deflection under the mean force
damping                       1 % in every mode (section 5.5), as in the thesis
============================  =====================================================================================
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from .. import units
from ..checks import check_choice, check_int
from ..data import bit_specification, estimates
from ..defaults import DEFAULT_DAMPING_RATIO, MOTIONS
from ..fe.models import thesis_drillstring
from .contact import ASSUMED_PENETRATION_M, with_bit_body
from .energy import energy_model
from .strikes import Excitation

__all__ = ["PHYSICAL_ELEMENTS", "PhysicalModel", "physical_model", "row_mean_force", "PHYSICAL_TOLERANCE"]

#: Elements of the physical model's mesh per motion (see the module docstring; re-derived by the tests).
PHYSICAL_ELEMENTS = {"lateral": 128, "axial": 256, "torsional": 256}
#: Relative RMS tolerance of the reduced evaluation on the physical model: a hundred times below the mesh's own
#: 0.1 % (the stored physical-model results were computed with it; at 1e-6 the check keeps 15-95 % more modes).
PHYSICAL_TOLERANCE = 1e-5


def row_mean_force(motion: str) -> float:
    """The mean force one insert row delivers (N; N m in torsion), from Table 8-1 and ``data/estimates/row_loads.csv``.

    Axial: the cone's weight on bit (Table 8-1, high) over the rows of a cone. Lateral: its horizontal
    component, cot(56 deg) of the axial (the insert force normal to the row, Table 8-1's cone orientation).
    Torsional: the rotary torque (Table 8-1, high) over cones and rows.

    Parameters
    ----------
    motion : {"lateral", "axial", "torsional"}
        The motion.
    """
    check_choice("motion", motion, MOTIONS)
    rows = estimates("row_loads")
    axial = float(units.lbf_to_n(bit_specification("total_wob_per_cone"))) / rows["rows_per_cone"]
    if motion == "axial":
        return axial
    if motion == "lateral":
        return axial / np.tan(np.radians(bit_specification("cone_orientation_to_horizon")))
    return float(units.ftlbf_to_nm(bit_specification("rotary_torque"))) / (rows["cones"] * rows["rows_per_cone"])


@dataclass(frozen=True)
class PhysicalModel:
    """The physical model: per motion, a meshed string and its excitation (:func:`physical_model`).

    Attributes
    ----------
    elements : dict
        Elements of the mesh per motion.
    pulse_s : object
        The contact duration (s, or "arc").
    pulse_shape : str
        The pulse shape.
    part : str
        The energy counted.
    bit_body : bool
        Whether the bit body is in the string.
    mean_force : bool
        Whether the impulses come from the row's mean force (else 1 N s a strike).
    penetration_m : float
        Crater depth behind the arc duration (m).
    """

    elements: tuple
    pulse_s: object = "arc"
    pulse_shape: str = "half-sine"
    part: str = "vibration"
    bit_body: bool = True
    mean_force: bool = True
    penetration_m: float = ASSUMED_PENETRATION_M

    def mesh(self, motion: str) -> int:
        """Elements of the mesh of ``motion``.

        Parameters
        ----------
        motion : {"lateral", "axial", "torsional"}
            The motion.
        """
        return dict(self.elements)[check_choice("motion", motion, MOTIONS)]

    def drillstring(self, motion: str):
        """The meshed thesis string of ``motion`` (with the bit body when the model has it).

        Parameters
        ----------
        motion : {"lateral", "axial", "torsional"}
            The motion.
        """
        return _string(self.mesh(motion), self.bit_body)

    def excitation(self, motion: str) -> Excitation:
        """The excitation of ``motion`` (its mean force is the row's share, :func:`row_mean_force`).

        Parameters
        ----------
        motion : {"lateral", "axial", "torsional"}
            The motion.
        """
        return Excitation(pulse_s=self.pulse_s, pulse_shape=self.pulse_shape, part=self.part,
                          mean_force_n=row_mean_force(motion) if self.mean_force else None,
                          penetration_m=self.penetration_m)

    def energy_model(self, motion: str, damping=DEFAULT_DAMPING_RATIO, tolerance: float = PHYSICAL_TOLERANCE):
        """The cached :class:`bitlab.SteadyEnergy` of ``motion`` on this model.

        Parameters
        ----------
        motion : {"lateral", "axial", "torsional"}
            The motion.
        damping : float or damping model, default 0.01
            Modal damping.
        tolerance : float, default ``PHYSICAL_TOLERANCE``
            Relative RMS tolerance of the reduced evaluation.
        """
        return energy_model(self.drillstring(motion), motion, damping, excitation=self.excitation(motion),
                            tolerance=tolerance)

    def assumptions(self):
        """The model's choices as a table: choice, value and source (notebook 05).

        Returns
        -------
        pandas.DataFrame
            One row per choice.
        """
        import pandas as pd

        from .contact import bit_body_estimates, contact_duration_s
        est = bit_body_estimates()
        arc = (f"the contact arc at each speed ({self.penetration_m * 1e3:g} mm crater: "
               f"{contact_duration_s(60.0, self.penetration_m) * 1e3:.1f} ms at 60 rpm, "
               f"{contact_duration_s(150.0, self.penetration_m) * 1e3:.1f} ms at 150 rpm)") if self.pulse_s == "arc" \
            else f"{float(self.pulse_s) * 1e3:.1f} ms at every speed"
        force = ", ".join(f"{m} {row_mean_force(m) / 1e3:.2f} k{'N m' if m == 'torsional' else 'N'}" for m in MOTIONS)
        rows = [("mesh", ", ".join(f"{m} {n}" for m, n in self.elements) + " elements",
                 "coarsest within 0.1 % of 512 elements (bitlab.vibration.physical)"),
                ("bit body", f"{est['mass'][0]:g} kg at the bit" if self.bit_body else "none",
                 "estimate, data/estimates/bit_body.csv"),
                ("contact duration", arc, "bitlab.vibration.contact (chord of the contact arc)"),
                ("pulse shape", self.pulse_shape, "bitlab.vibration.pulse_shape"),
                ("mean force of the row", force if self.mean_force else "1 N s a strike (the thesis)",
                 "Table 8-1 and data/estimates/row_loads.csv"),
                ("energy counted", {"vibration": "about the static deflection", "total": "total (static included)"}[self.part],
                 "bitlab.vibration.strikes"),
                ("damping", "1 % in every mode", "section 5.5 (the thesis)")]
        return pd.DataFrame(rows, columns=["choice", "value", "source"])

    def optimise_kwargs(self, motion: str, tolerance: float = PHYSICAL_TOLERANCE) -> dict:
        """Keywords of :func:`bitlab.optimise_row` that put a search of ``motion`` on this model.

        Parameters
        ----------
        motion : {"lateral", "axial", "torsional"}
            The motion.
        tolerance : float, default ``PHYSICAL_TOLERANCE``
            Relative RMS tolerance of the reduced evaluation.
        """
        return {"drillstring": self.drillstring(motion), "excitation": self.excitation(motion), "tolerance": tolerance}


@lru_cache(maxsize=32)
def _string(elements: int, bit_body: bool):
    string = thesis_drillstring(elements)
    return with_bit_body(string) if bit_body else string


def physical_model(elements=None, *, pulse_s="arc", pulse_shape: str = "half-sine", part: str = "vibration",
                   bit_body: bool = True, mean_force: bool = True,
                   penetration_m: float = ASSUMED_PENETRATION_M) -> PhysicalModel:
    """bitlab's physical model (module docstring); each keyword turns one of its choices back or varies it.

    Parameters
    ----------
    elements : int or dict, optional
        Elements of the thesis string's mesh (a multiple of 16 in [16, 1024]) for every motion, or per motion;
        default ``PHYSICAL_ELEMENTS``.
    pulse_s : float or "arc", default "arc"
        Contact duration (s) or the contact arc's duration at each speed.
    pulse_shape : {"half-sine", "loading"}, default "half-sine"
        The pulse shape.
    part : {"total", "vibration"}, default "vibration"
        The energy counted.
    bit_body : bool, default True
        Add the estimated bit body at the bit.
    mean_force : bool, default True
        Impulses from the row's mean force (else the thesis's 1 N s a strike).
    penetration_m : float, default ``ASSUMED_PENETRATION_M`` (1 mm)
        Crater depth behind the arc duration (m).

    Examples
    --------
    >>> m = physical_model()
    >>> m.mesh("lateral"), m.part, m.excitation("axial").pulse_s
    (128, 'vibration', 'arc')
    """
    el = dict(PHYSICAL_ELEMENTS) if elements is None else \
        (dict(elements) if isinstance(elements, dict) else {m: elements for m in MOTIONS})
    for motion, n in el.items():
        check_choice("elements motion", motion, MOTIONS)
        check_int("elements", n, lo=16, hi=1024)
        if n % 16:
            raise ValueError(f"elements = {n!r} must be a multiple of 16 (the thesis mesh refined); allowed: 16, 32, ...")
    Excitation(pulse_s=pulse_s, pulse_shape=pulse_shape, part=part, penetration_m=penetration_m)   # checked first
    return PhysicalModel(tuple(sorted((m, int(n)) for m, n in el.items())), pulse_s, pulse_shape, part,
                         bool(bit_body), bool(mean_force), float(penetration_m))
