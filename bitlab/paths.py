"""Locations of the compendium's folders, resolved from the package itself.

Every path in bitlab goes through this module, so notebooks (which nbval runs in
``notebooks/``), papermill runs (which run in the caller's folder) and the tests
all find the same ``data/`` whatever the working directory.

Runs write only where they are told. Figures and result files go to :func:`output_dir`: the folder
named by the environment variable ``BITLAB_OUTPUT_DIR``, else ``build/outputs/`` (ignored by git).
``bitlab reproduce`` (``make reproduce``) alone sets it to the repository root, so that only it
refreshes the tracked ``figures/`` and ``results/``; tests, nbval and papermill runs never touch them.
"""
from __future__ import annotations

import os
from pathlib import Path

__all__ = ["DATA", "data_file", "figure_file", "FIGURES", "NOTEBOOKS", "OUTPUT_ENV", "output_dir", "RESULTS",
           "results_dir", "ROOT", "THESIS_DATA"]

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
#: Result tables committed with the compendium (read them here; write through :func:`results_dir`).
RESULTS: Path = ROOT / "results"
#: Environment variable naming the folder that receives ``figures/`` and ``results/`` of a run.
OUTPUT_ENV = "BITLAB_OUTPUT_DIR"


def output_dir() -> Path:
    """The folder a run writes ``figures/`` and ``results/`` into (``$BITLAB_OUTPUT_DIR`` or ``build/outputs``)."""
    env = os.environ.get(OUTPUT_ENV, "").strip()
    return Path(env).expanduser().resolve() if env else ROOT / "build" / "outputs"


def data_file(*parts: str) -> Path:
    """Path of a file under ``data/``; raises ``FileNotFoundError`` if missing.

    Parameters
    ----------
    *parts : str
        Path components under ``data/``, e.g. ``"estimates", "bit_body.csv"``.
    """
    path = DATA.joinpath(*parts)
    if not path.exists():
        raise FileNotFoundError(f"bitlab data file not found: {path}")
    return path


def figure_file(name: str) -> Path:
    """Path under ``<output_dir>/figures/`` for a figure called ``name`` (folder created).

    Parameters
    ----------
    name : str
        File name of the figure, e.g. ``"02_damping_models.png"``.
    """
    folder = output_dir() / "figures"
    folder.mkdir(parents=True, exist_ok=True)
    return folder / name


def results_dir(*parts: str) -> Path:
    """A folder under ``<output_dir>/results/`` (created).

    Parameters
    ----------
    *parts : str
        Path components under ``<output_dir>/results/``.
    """
    path = (output_dir() / "results").joinpath(*parts)
    path.mkdir(parents=True, exist_ok=True)
    return path
