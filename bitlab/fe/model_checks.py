"""What a drillstring model is and what its modes do at the supports and the bit (notebook 04).

* :func:`model_summary`: length, elements, stabilisers and mode counts of a model;
* :func:`stabiliser_displacements`: the lateral mode shapes at the stabiliser nodes (0 for pinned supports);
* :func:`bit_participation` and :func:`mode_shape_text`: the bit's mode-shape entries, which set how much
  each mode an insert impulse excites (section 5.3).
"""
from __future__ import annotations

import numpy as np

from ..defaults import MOTIONS

__all__ = ["bit_participation", "mode_shape_text", "model_summary", "stabiliser_displacements"]


def model_summary(drillstring) -> str:
    """One line: name, length (m), elements, stabiliser depths (m) and the lateral/axial/torsional mode counts.

    Parameters
    ----------
    drillstring : Drillstring
        The model to describe.
    """
    s = drillstring
    return (f"{s.name}: length {s.length_m:.2f} m, {s.n_elements} elements, stabilisers at {s.stabiliser_depths_m} m, "
            f"{len(s.natural_frequencies('lateral'))} lateral / {len(s.natural_frequencies('axial'))} axial / "
            f"{len(s.natural_frequencies('torsional'))} torsional modes")


def stabiliser_displacements(drillstring, n_modes: int = 4) -> list:
    """Largest |lateral mode shape| (mass-normalised, m/sqrt(kg)) at the stabiliser nodes of each of the
    first ``n_modes`` lateral modes; pinned supports give exactly 0.

    Parameters
    ----------
    drillstring : bitlab.Drillstring
        The FE model.
    n_modes : int
        Modes checked.
    """
    modal = drillstring.modal("lateral")
    nodes = [drillstring.node_at(d) for d in drillstring.stabiliser_depths_m]
    return [float(abs(modal.shape_on_nodes(k)[nodes]).max()) for k in range(n_modes)]


def bit_participation(drillstring, n_modes: int = 5, motions=("lateral", "torsional", "axial")) -> dict:
    """|phi_bit| of the first ``n_modes`` mass-normalised modes of each motion (1/sqrt(kg), or 1/sqrt(kg m^2)
    for torsion), rounded to 5 decimals.

    Parameters
    ----------
    drillstring : bitlab.Drillstring
        The FE model.
    n_modes : int
        Modes per motion.
    motions : tuple of str
        Any of :data:`bitlab.defaults.MOTIONS`.
    """
    bad = [m for m in motions if m not in MOTIONS]
    if bad:
        raise ValueError(f"motions = {motions!r}; allowed: any of {MOTIONS}")
    return {m: np.round(np.abs(drillstring.modal(m).participation()[:n_modes]), 5) for m in motions}


def mode_shape_text(drillstring, n_stabiliser_modes: int = 4, n_bit_modes: int = 5) -> str:
    """:func:`stabiliser_displacements` and :func:`bit_participation` as printed lines.

    Parameters
    ----------
    drillstring : bitlab.Drillstring
        The FE model.
    n_stabiliser_modes, n_bit_modes : int
        Modes of each check.
    """
    lines = [f"lateral displacement at the stabiliser nodes, first {n_stabiliser_modes} modes: "
             f"{stabiliser_displacements(drillstring, n_stabiliser_modes)}",
             f"bit participation |phi_bit| of the first {n_bit_modes} modes:"]
    lines += [f"  {m:9s} {p}" for m, p in bit_participation(drillstring, n_bit_modes).items()]
    return "\n".join(lines)
