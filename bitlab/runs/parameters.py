"""Validation of notebook (papermill) parameters, with the same clear errors as the library, and run names.

* :func:`optimisation_parameters` checks the parameters of an optimisation run (notebook 05, sweeps);
* :func:`refuse_undeclared_parameters` refuses, inside a notebook run by papermill, a parameter the
  notebook's ``parameters`` cell does not declare (papermill itself only warns and runs with defaults);
* :func:`slug` and :func:`optimisation_result_name` give file names that differ whenever the
  parameters differ, so two runs never overwrite each other.
"""
from __future__ import annotations

import ast
import difflib
import hashlib
import re

import numpy as np

from ..checks import check_choice, check_int, check_real, check_seed
from ..defaults import DEFAULT_CONE_TO_BIT_RATIO, DEFAULT_DAMPING_RATIO, DEFAULT_MIN_GAP_DEG, MOTIONS
from ..patterns.objective import check_rpms
from ..patterns.restarts import check_budget
from ..patterns.search import METHODS
from ..vibration.contact import contact_duration_s
from ..vibration.damping import check_damping_ratio
from ..vibration.excitation import check_cone_to_bit_ratio, cone_period_s
from ..vibration.pulse_shape import PULSE_SHAPES, check_pulse_s
from ..vibration.strikes import ENERGY_PARTS

__all__ = ["optimisation_parameters", "OPTIMISATION_DEFAULTS", "RENAMED", "SLUG_KEYS", "closest_name", "run_pulse_s", "slug", "optimisation_result_name",
           "declared_and_injected", "refuse_undeclared_parameters"]

#: The parameters that always name an optimisation run's result file (:func:`optimisation_result_name`).
SLUG_KEYS = ("motion", "n_inserts", "rpm", "method", "seed")
#: Parameter names that were renamed: old name -> the name to use (named in the error for the old one).
RENAMED = {"mode": "motion"}

#: Longest file name :func:`slug` returns; longer labels end in a hash of the whole label (characters).
MAX_NAME = 150


def optimisation_parameters(motion="axial", n_inserts=20, rpm=150.0, method="best", seed=0,
                            min_gap_deg=DEFAULT_MIN_GAP_DEG, cone_to_bit_ratio=DEFAULT_CONE_TO_BIT_RATIO,
                            damping_ratio=DEFAULT_DAMPING_RATIO, budget="auto", pulse_s=0.0, part="total",
                            pulse_shape="half-sine") -> dict:
    """Check the parameters of an optimisation run and return them normalised (rpm as a list).

    Parameters
    ----------
    motion : {"lateral", "axial", "torsional"}
        The motion optimised.
    n_inserts : int
        Inserts in the row (>= 2).
    rpm : float or list of float
        Bit speed(s) (rpm, > 0); several give the mean energy over them.
    method : {"best", "de", "ga", "polish", "vnd"}
    seed : int
        Random seed (>= 0).
    min_gap_deg : float
        Minimum gap between inserts (deg, in [0, 180]; section 5.4).
    cone_to_bit_ratio : float
        Cone revolutions per bit revolution (in (0, 10]).
    damping_ratio : float
        Modal damping ratio (in [1e-6, 0.999], :data:`bitlab.vibration.damping.DAMPING_RATIO_RANGE`; section 5.5).
    budget : {"auto", "normal", "quick"} or float
        A named budget (``"auto"``: :func:`bitlab.optimise_row`'s default) (``method="best"`` and ``"vnd"`` also ``"long"``) or seconds of an anytime search (finite, > 0).
    pulse_s : float or "arc"
        Contact duration of each insert's pulse (s, >= 0; 0 = the thesis's point impulse), at most one
        cone revolution at every speed; or ``"arc"``: the contact arc's duration at each speed
        (:func:`bitlab.vibration.contact.contact_duration_s`, about 11 ms at 150 rpm).
    part : {"total", "vibration"}
        The energy the objective counts (J): ``"total"`` (KE + PE, the thesis's) or ``"vibration"`` (the
        motion about the static deflection under the mean force; :class:`bitlab.Excitation`).
    pulse_shape : {"half-sine", "loading"}
        Shape of each contact pulse (:mod:`bitlab.vibration.pulse_shape`); no effect with ``pulse_s = 0``.

    Raises
    ------
    ValueError
        Naming the parameter, its value and the allowed range.
    """
    p = {"motion": check_choice("motion", motion, MOTIONS),
         "n_inserts": check_int("n_inserts", n_inserts, lo=2),
         "rpm": list(check_rpms(rpm)),
         "method": check_choice("method", method, METHODS),
         "seed": check_seed("seed", seed),
         "min_gap_deg": check_real("min_gap_deg", min_gap_deg, lo=0.0, hi=180.0),
         "cone_to_bit_ratio": check_cone_to_bit_ratio(cone_to_bit_ratio),
         "damping_ratio": check_damping_ratio("damping_ratio", damping_ratio),
         "budget": check_budget(budget, method),
         "pulse_s": _check_run_pulse_s(pulse_s),
         "part": check_choice("part", part, ENERGY_PARTS),
         "pulse_shape": check_choice("pulse_shape", pulse_shape, tuple(PULSE_SHAPES))}
    if p["n_inserts"] * p["min_gap_deg"] > 360.0 + 1e-9:
        raise ValueError(f"n_inserts * min_gap_deg = {p['n_inserts']} * {p['min_gap_deg']:g} exceeds 360; "
                         "allowed: n_inserts * min_gap_deg <= 360")
    for r in p["rpm"]:
        check_pulse_s(run_pulse_s(p, r), cone_period_s(r, p["cone_to_bit_ratio"]))
    return p


def _check_run_pulse_s(pulse_s):
    """A run's ``pulse_s``: ``"arc"`` or one duration (s) >= 0 for every insert (no per-insert sequence)."""
    if isinstance(pulse_s, str) and pulse_s == "arc":
        return pulse_s
    if isinstance(pulse_s, str) or np.ndim(pulse_s) != 0:
        raise ValueError(f"pulse_s = {pulse_s!r} is neither a duration nor \"arc\"; allowed: a duration in seconds "
                         ">= 0 (0 = the thesis's point impulse) or \"arc\" (the contact arc's duration at each speed)")
    return check_pulse_s(pulse_s)                                # the library's check of one duration


def run_pulse_s(params: dict, rpm: float) -> float:
    """The contact duration (s) of a run's pulses at one speed: ``pulse_s``, or the contact arc's duration.

    Parameters
    ----------
    params : dict
        A run's parameters (:func:`optimisation_parameters`; ``pulse_s`` and ``cone_to_bit_ratio`` are read).
    rpm : float
        Bit speed (rpm = rev/min), > 0.
    """
    pulse_s = params.get("pulse_s", 0.0)
    if pulse_s != "arc":
        return pulse_s
    return contact_duration_s(rpm, cone_to_bit_ratio=params.get("cone_to_bit_ratio", DEFAULT_CONE_TO_BIT_RATIO))


#: The normalised defaults of :func:`optimisation_parameters`.
OPTIMISATION_DEFAULTS = optimisation_parameters()


def _text(v) -> str:
    if isinstance(v, (list, tuple)):
        return "-".join(_text(x) for x in v)
    if isinstance(v, float):
        short = f"{v:g}"
        return short if float(short) == v else repr(v)      # never two values with one label
    return str(v)


def slug(params: dict) -> str:
    """A file-name-safe label of a parameter set, e.g. ``motion=axial_n_inserts=20_rpm=150``.

    Floats are written as short as they round-trip (``150``, ``0.0100001``), so different values
    give different labels; a label that needed other characters replaced by ``_``, or is longer than
    :data:`MAX_NAME` characters, is cut and ends in the first 12 hex digits of the SHA-256 of the label.

    Parameters
    ----------
    params : dict
        Parameter names and values.
    """
    text = "_".join(f"{k}={_text(v)}" for k, v in params.items())
    safe = re.sub(r"[^A-Za-z0-9=._-]+", "_", text)
    if safe != text or len(safe) > MAX_NAME:            # sanitised or long: keep it unique with a hash
        safe = f"{safe[:MAX_NAME - 13]}_{hashlib.sha256(text.encode()).hexdigest()[:12]}"
    return safe


def optimisation_result_name(params: dict) -> str:
    """The result file name of an optimisation run: motion, inserts, speeds, method and seed, then every
    other parameter that differs from :data:`OPTIMISATION_DEFAULTS`, e.g.
    ``motion=axial_n_inserts=20_rpm=150_method=best_seed=0_damping_ratio=0.02.json``.

    Parameters
    ----------
    params : dict
        Normalised parameters (from :func:`optimisation_parameters`).
    """
    named = {k: params[k] for k in SLUG_KEYS}
    named |= {k: v for k, v in params.items() if k not in SLUG_KEYS and OPTIMISATION_DEFAULTS.get(k) != v}
    return slug(named) + ".json"


def _assigned(source: str) -> list:
    names = []
    for node in ast.walk(ast.parse(source)):
        targets = node.targets if isinstance(node, ast.Assign) else \
            [node.target] if isinstance(node, (ast.AnnAssign, ast.AugAssign)) else []
        for t in targets:
            names += [n.id for n in ast.walk(t) if isinstance(n, ast.Name)]
    return names


def declared_and_injected(history) -> tuple:
    """``(declared, injected)`` parameter names from a kernel's input history (IPython's ``In``).

    papermill puts the cell it injects (first line exactly ``# Parameters``) right after the cell
    tagged ``parameters``, so the latest injected cell and the cell before it are read. Both are
    None when no parameters were injected.

    Parameters
    ----------
    history : list of str
        The kernel's input history, oldest cell first.
    """
    cells = [c for c in (history or []) if isinstance(c, str)]
    for j in range(len(cells) - 1, 0, -1):
        if cells[j].lstrip().split("\n", 1)[0].rstrip() == "# Parameters":
            try:
                return _assigned(cells[j - 1]), _assigned(cells[j])
            except SyntaxError:
                return None, None
    return None, None


def closest_name(name: str, allowed) -> str | None:
    """The allowed parameter a caller most likely meant by ``name``: its new name if it was renamed
    (:data:`RENAMED`, e.g. ``mode`` -> ``motion``), else the closest spelling, else None.

    Parameters
    ----------
    name : str
        The unknown parameter as the caller wrote it.
    allowed : sequence of str
        The parameters that exist.
    """
    allowed = list(allowed)
    if RENAMED.get(name) in allowed:
        return RENAMED[name]
    near = difflib.get_close_matches(name, allowed, n=1)
    return near[0] if near else None


def refuse_undeclared_parameters(history=None) -> None:
    """Refuse, in a notebook run by papermill, a parameter its ``parameters`` cell does not declare.

    Parameters
    ----------
    history : list of str, optional
        The kernel's input history; default IPython's ``In`` of the running kernel. Outside
        IPython, or when nothing was injected, this does nothing.

    Raises
    ------
    ValueError
        Naming the undeclared parameter, the closest declared one and every declared one.
    """
    if history is None:
        try:
            from IPython import get_ipython
        except ImportError:          # pragma: no cover - IPython is a dependency of papermill
            return
        ip = get_ipython()
        history = ip.user_ns.get("In", []) if ip is not None else []
    declared, injected = declared_and_injected(history)
    if not injected:
        return
    unknown = [n for n in injected if n not in declared]
    if unknown:
        near = closest_name(unknown[0], declared)
        raise ValueError(f"parameter {unknown[0]!r} is not declared in this notebook's parameters cell"
                         + (f" (did you mean {near!r}?)" if near else "") + f"; declared: {sorted(declared)}")
