"""bitlab: a computational compendium of the thesis *Innovations in Rotary Drill
Bit Design to Reduce Vibration and Improve Durability*.

The package is built in floors (``ARCHITECTURE.md``): helpers on floor 0, the FE drillstring
(:mod:`bitlab.fe`), vibration (:mod:`bitlab.vibration`) and bearings (:mod:`bitlab.bearings`),
insert-pattern search (:mod:`bitlab.patterns`) and the rig (:mod:`bitlab.rig`), the reproduction of the
thesis (:mod:`bitlab.thesis`) and the user's doors (:mod:`bitlab.runs`). The calls most readers need are
re-exported here:

* the drillstring FE model: :class:`Drillstring`, :class:`Segment`, :func:`thesis_drillstring`,
  :func:`chevallier_bha` (chapters 3-4);
* the steady-state vibratory energy under a cone row: :func:`energy_rms`,
  :func:`energy_rms_batch` (chapters 3.6, 4.5, 5);
* the one energy engine :class:`SteadyEnergy` and what the inserts deliver, :class:`Excitation` (impulse,
  contact pulse and its shape, per insert, total or vibration energy), the reduced evaluation of
  converged meshes (:mod:`bitlab.vibration.reduced`) and the contact duration and bit body (:mod:`bitlab.vibration.contact`);
* bitlab's physical model (:func:`physical_model`: converged mesh, bit body, contact arc, the row's share of
  the weight on bit, vibration about the static deflection) and insert scatter (:class:`Scatter`);
* the insert-pattern optimisation: :func:`optimise_row` (chapters 5-6);
* the cone bearings: :class:`TaperedRollerBearing` (chapters 7-9).
"""
from .bearings.rating import RatingAssumptions, TaperedRollerBearing
from .fe.drillstring import Drillstring, Material, RigidBody, Segment, STEEL
from .fe.models import chevallier_bha, thesis_drillstring
from .fe.modal import ModalModel
from .patterns.search import RowOptimum, optimise_row
from .version import __version__
from .vibration.energy import energy_model, energy_rms, energy_rms_batch
from .vibration.excitation import DEFAULT_CONE_TO_BIT_RATIO, even_row
from .vibration.steady import SteadyEnergy
from .vibration.strikes import Excitation
from .vibration.physical import PhysicalModel, physical_model
from .vibration.robust import Scatter
from .vibration.contact import DEFAULT_PULSE_S, bit_body, contact_duration_s, with_bit_body

__all__ = ["Drillstring", "Material", "RigidBody", "Segment", "STEEL", "ModalModel", "SteadyEnergy", "Excitation", "energy_model", "PhysicalModel", "physical_model", "Scatter",
           "DEFAULT_CONE_TO_BIT_RATIO", "chevallier_bha", "energy_rms", "energy_rms_batch", "even_row",
           "optimise_row", "RowOptimum", "TaperedRollerBearing", "RatingAssumptions", "thesis_drillstring", "__version__",
           "DEFAULT_PULSE_S", "bit_body", "contact_duration_s", "with_bit_body"]
