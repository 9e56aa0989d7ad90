"""Progress bars for the loops that take more than a few seconds (floor 0).

:func:`progress` wraps :func:`tqdm.auto.tqdm` (a widget in Jupyter, text in a terminal). It is off
when the environment variable ``BITLAB_PROGRESS`` is ``"0"``: ``bitlab reproduce``, ``make test`` and
nbval set it, because a progress bar's timings would change the stored notebook outputs on every run.
"""
from __future__ import annotations

import os

__all__ = ["progress", "enabled", "PROGRESS_VARIABLE"]

#: Set to "0" to switch every bitlab progress bar off.
PROGRESS_VARIABLE = "BITLAB_PROGRESS"


def enabled() -> bool:
    """Whether progress bars are on (``BITLAB_PROGRESS`` is not "0")."""
    return os.environ.get(PROGRESS_VARIABLE, "1") != "0"


def _tqdm_class():
    """tqdm's notebook widget when ipywidgets is installed, else the text bar (no warning either way)."""
    try:
        import ipywidgets  # noqa: F401
        from tqdm.auto import tqdm
    except ImportError:
        from tqdm.std import tqdm
    return tqdm


def progress(iterable=None, total=None, desc: str | None = None, disable: bool | None = None, **kwargs):
    """A notebook-aware progress bar over ``iterable`` (or a manual one of ``total`` steps).

    Off (a silent pass-through with the same interface) when ``disable`` is true or, if ``disable`` is
    None, when ``BITLAB_PROGRESS`` is "0".

    Parameters
    ----------
    iterable : iterable or None
        What to iterate over (None: a manual bar of ``total`` steps).
    total : int or None
        Number of steps.
    desc : str or None
        Label of the bar.
    disable : bool or None
        True: no bar; None: follow ``BITLAB_PROGRESS``.
    **kwargs
        Passed to ``tqdm``.
    """
    off = (not enabled()) if disable is None else bool(disable)
    if off:
        from tqdm.std import tqdm
        return tqdm(iterable, total=total, desc=desc, disable=True, **kwargs)
    return _tqdm_class()(iterable, total=total, desc=desc, leave=False, **kwargs)
