"""bitlab: a computational compendium of the thesis *Innovations in Rotary Drill
Bit Design to Reduce Vibration and Improve Durability*.

The public calls later chapters and tests rely on are re-exported here.
"""
from .drillstring import (Drillstring, Material, RigidBody, Segment, STEEL, chevallier_bha,
                          thesis_drillstring)
from .modal import ModalModel

__version__ = "0.1.0"

__all__ = ["Drillstring", "Material", "RigidBody", "Segment", "STEEL", "ModalModel",
           "chevallier_bha", "thesis_drillstring", "__version__"]
