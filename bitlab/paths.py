"""Locations of the compendium's folders, resolved from the package itself.

Every path in bitlab goes through this module, so notebooks (which nbval runs in
``notebooks/``), papermill runs (which run in the caller's folder) and the tests
all find the same ``data/`` and ``figures/`` whatever the working directory.
"""
from __future__ import annotations

from pathlib import Path

#: Repository root (the folder holding ``pyproject.toml``).
ROOT: Path = Path(__file__).resolve().parent.parent
#: Transcribed thesis tables and other inputs.
DATA: Path = ROOT / "data"
#: Thesis tables transcribed to CSV (with ``PROVENANCE.md``).
THESIS_DATA: Path = DATA / "thesis"
#: Figures written by the notebooks through :func:`bitlab.plotting.save_figure`.
FIGURES: Path = ROOT / "figures"
#: The numbered chapter notebooks.
NOTEBOOKS: Path = ROOT / "notebooks"
#: Result tables and papermill result files.
RESULTS: Path = ROOT / "results"


def data_file(*parts: str) -> Path:
    """Path of a file under ``data/``; raises ``FileNotFoundError`` if missing."""
    path = DATA.joinpath(*parts)
    if not path.exists():
        raise FileNotFoundError(f"bitlab data file not found: {path}")
    return path


def figure_file(name: str) -> Path:
    """Path under ``figures/`` for a figure called ``name`` (folder created)."""
    FIGURES.mkdir(parents=True, exist_ok=True)
    return FIGURES / name


def results_dir(*parts: str) -> Path:
    """A folder under ``results/`` (created)."""
    path = RESULTS.joinpath(*parts)
    path.mkdir(parents=True, exist_ok=True)
    return path
