"""bitlab: a computational compendium of the thesis *Innovations in Rotary Drill
Bit Design to Reduce Vibration and Improve Durability*.

The public calls later chapters and tests rely on are re-exported here:

* the drillstring FE model: :class:`Drillstring`, :class:`Segment`, :func:`thesis_drillstring`,
  :func:`chevallier_bha` (chapters 3-4);
* the steady-state vibratory energy under a cone row: :func:`energy_rms`,
  :func:`energy_rms_batch` (chapters 3.6, 4.5, 5);
* the insert-pattern optimisation: :func:`optimise_row` (chapters 5-6);
* the cone bearings: :class:`TaperedRollerBearing` (chapters 7-9).
"""
from .bearings import RatingAssumptions, TaperedRollerBearing
from .drillstring import (Drillstring, Material, RigidBody, Segment, STEEL, chevallier_bha,
                          thesis_drillstring)
from .energy import PeriodicEnergy, energy_rms, energy_rms_batch
from .excitation import DEFAULT_CONE_TO_BIT_RATIO, even_row
from .modal import ModalModel
from .optimise import RowOptimum, optimise_row

__version__ = "0.1.0"

__all__ = ["Drillstring", "Material", "RigidBody", "Segment", "STEEL", "ModalModel", "PeriodicEnergy",
           "DEFAULT_CONE_TO_BIT_RATIO", "chevallier_bha", "energy_rms", "energy_rms_batch", "even_row",
           "optimise_row", "RowOptimum", "TaperedRollerBearing", "RatingAssumptions", "thesis_drillstring", "__version__"]
