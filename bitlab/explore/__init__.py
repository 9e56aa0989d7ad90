"""Interactive design in JupyterLab (issue 13): the insert-row explorer and the bearing calculator.

A top-floor wing: it may import every other part of bitlab, and nothing in bitlab imports it (so
ipywidgets stays out of the numerical core). In a notebook::

    from bitlab.explore import RowExplorer, BearingCalculator
    RowExplorer().widget          # chapters 4-6: a cone row's vibratory energy, live
    BearingCalculator().widget    # chapters 7-8: a tapered roller bearing's ratings, live

Every shown number is a bitlab call on the widgets' values (:func:`bitlab.energy_rms`,
:class:`bitlab.TaperedRollerBearing`); the tests drive the widgets from Python and check them.
"""
from .bearings import TYPED, BearingCalculator
from .rows import RowExplorer
from .sources import stored_optimum

__all__ = ["BearingCalculator", "RowExplorer", "stored_optimum", "TYPED"]
