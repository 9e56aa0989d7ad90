"""Interactive design in JupyterLab (issue 13): the insert-row explorer and the bearing calculator.

A top-floor wing: it may import every other part of bitlab, and nothing in bitlab imports it (so
ipywidgets stays out of the numerical core). In a notebook::

    from bitlab.explore import RowExplorer, BearingCalculator
    RowExplorer().widget          # chapters 4-6: a cone row's vibratory energy, live
    BearingCalculator().widget    # chapters 7-8: a tapered roller bearing's ratings, live

Every shown number is a bitlab call on the widgets' values (:func:`bitlab.energy_rms`,
:class:`bitlab.TaperedRollerBearing`); the tests drive the widgets from Python and check them.
"""
from .bearings import FROM_WOB, TYPED, BearingCalculator, bearing_numbers
from .record import optimisation_record, write_record
from .rows import CASES, IMPULSE, PULSE, ROWS, RowExplorer
from .search import OptimisationCancelled, OptimisePanel
from .sources import pulse_available, stored_optimum, thesis_case

__all__ = ["BearingCalculator", "RowExplorer", "OptimisePanel", "OptimisationCancelled", "bearing_numbers",
           "optimisation_record", "write_record", "pulse_available", "stored_optimum", "thesis_case", "CASES", "IMPULSE", "PULSE",
           "ROWS", "FROM_WOB", "TYPED"]
