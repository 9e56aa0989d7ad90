"""The record of one thesis claim and the rules that turn numbers into a verdict (chapter 11).

A :class:`Claim` is data: what the thesis says, how its values are read from ``data/thesis/``, how bitlab
computes the same quantity, the tolerance, the rule in words and the rule as a function. :func:`assess`
runs it, so the verdict and its reason follow the numbers: a model change that breaks a claim changes
its verdict (``tests/test_claims.py``).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable, Mapping

import numpy as np

__all__ = ["Claim", "NOT", "PARTLY", "REPRODUCED", "VERDICTS", "assess", "first_that_holds", "within"]

REPRODUCED, PARTLY, NOT = "reproduced", "partly", "not reproduced"
#: The verdicts, best first.
VERDICTS = (REPRODUCED, PARTLY, NOT)


@dataclass(frozen=True)
class Claim:
    """One claim of the thesis, checked against bitlab's model.

    Parameters
    ----------
    claim : str
        Where the thesis says it and what it says.
    thesis : callable
        ``thesis() -> dict``: the thesis's values, read from ``data/thesis/`` through :mod:`bitlab.data`.
    bitlab : callable
        ``bitlab(evidence) -> dict``: bitlab's numbers for the same quantities (``evidence`` carries the
        drillstring model and the chapter-6 optima, see :class:`bitlab.thesis.claims.Evidence`).
    tolerance : float
        The allowed difference, in ``unit``.
    unit : str
        Unit of ``tolerance`` ("Hz", "%", "points", "in", ...).
    rule : str
        The rule in words.
    judge : callable
        ``judge(thesis_values, bitlab_values, tolerance) -> verdict`` (one of :data:`VERDICTS`).
    shown : tuple of str
        ``str.format`` templates of the table's "thesis" and "bitlab" columns (fields: the keys of both dicts).
    reasons : mapping
        A reason template per verdict (same fields, plus ``tol``).
    """

    claim: str
    thesis: Callable[[], dict]
    bitlab: Callable[[object], dict]
    tolerance: float
    unit: str
    rule: str
    judge: Callable[[dict, dict, float], str]
    shown: tuple
    reasons: Mapping[str, str] = field(default_factory=dict)


def within(deviation, tolerance: float) -> bool:
    """True if every ``|deviation|`` is at most ``tolerance`` (with a 1e-12 allowance for round-off).

    Parameters
    ----------
    deviation : float or array_like
        Differences bitlab - thesis, in the claim's unit.
    tolerance : float
        The allowed magnitude, same unit.
    """
    return bool(np.all(np.abs(np.asarray(deviation, dtype=float)) <= tolerance + 1e-12))


def first_that_holds(*conditions: bool) -> str:
    """The verdict of the first true condition: ``(reproduced-if, partly-if)``, else "not reproduced".

    Parameters
    ----------
    *conditions : bool
        The condition for "reproduced", then (optionally) the one for "partly"; ``True`` as the
        second makes "partly" the fallback.

    Returns
    -------
    str
        :data:`REPRODUCED`, :data:`PARTLY` or :data:`NOT`.
    """
    for verdict, holds in zip(VERDICTS, conditions):
        if holds:
            return verdict
    return NOT


def assess(claim: Claim, evidence) -> dict:
    """Run one claim: read the thesis's values, compute bitlab's, judge, and write the row.

    Parameters
    ----------
    claim : Claim
        The claim to check.
    evidence : object
        What bitlab's computations need (:class:`bitlab.thesis.claims.Evidence`).

    Returns
    -------
    dict
        ``claim``, ``thesis``, ``bitlab``, ``tolerance``, ``verdict``, ``reason``: one row of the claims table.
    """
    th, bl = claim.thesis(), claim.bitlab(evidence)
    verdict = claim.judge(th, bl, claim.tolerance)
    if verdict not in VERDICTS:
        raise ValueError(f"judge of {claim.claim!r} returned verdict = {verdict!r}; allowed: {VERDICTS}")
    fields = {**th, **bl, "tol": claim.tolerance}
    reason = claim.reasons.get(verdict, "{verdict}: " + claim.rule)
    return {"claim": claim.claim, "thesis": claim.shown[0].format(**fields), "bitlab": claim.shown[1].format(**fields),
            "tolerance": f"{claim.tolerance:g} {claim.unit}".strip(), "verdict": verdict,
            "reason": reason.format(verdict=verdict, **fields)}
