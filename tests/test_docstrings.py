"""Every public name has a docstring; every function or method of 2+ arguments a Parameters section.

After python-control's docstrings_test. Public: in a module's ``__all__``, defined in that module (re-exports are
checked where they are defined), and the public methods and properties of public classes. In every module a
public function or method of two or more arguments must have a NumPy-style ``Parameters`` section (issue 11),
except the names on the two allowlists below, which may only shrink.
"""
import importlib
import importlib.util
import inspect
import pkgutil

import pytest

import bitlab

MODULES = ["bitlab"] + sorted(m.name for m in pkgutil.walk_packages(bitlab.__path__, "bitlab."))
#: Functions and methods of 2+ arguments still without a Parameters section, by reason. Each list may only shrink
#: (test_allowlists_only_shrink): document a function, then delete its name here.
#: PENDING: modules helper A owns while notebook 06 is rewritten (bitlab/thesis/chapter6.py and the modules
#: A's branch adds); the names of modules not merged yet are skipped by the shrink test until they exist.
PENDING = set()
#: OVER_LENGTH: the section would have pushed the module past the 400-line limit of tests/test_architecture.py;
#: empty since the five modules were split (bearings/formulas, rig/spectra, runs/links, vibration/periodic,
#: vibration/pulse_integrals). Keep it empty: split a module rather than add a name here.
OVER_LENGTH: set = set()


def public_objects(module_name):
    mod = importlib.import_module(module_name)
    for name in getattr(mod, "__all__", []):
        obj = getattr(mod, name)
        if (inspect.isfunction(obj) or inspect.isclass(obj)) and obj.__module__ == module_name:
            yield f"{module_name}.{name}", obj
            if inspect.isclass(obj):
                for attr, member in vars(obj).items():
                    target = member.fget if isinstance(member, property) else member
                    if not attr.startswith("_") and inspect.isfunction(target):
                        yield f"{module_name}.{name}.{attr}", target


def n_arguments(func):
    params = inspect.signature(func).parameters.values()
    return len([p for p in params if p.name not in ("self", "cls") and p.kind != p.VAR_KEYWORD])


@pytest.mark.parametrize("module_name", MODULES)
def test_every_public_name_has_a_docstring(module_name):
    missing = [name for name, obj in public_objects(module_name) if not (obj.__doc__ or "").strip()]
    assert not missing, f"public names without a docstring: {missing}"


def undocumented_functions(module_name):
    """Public functions and methods of ``module_name`` of 2+ arguments without a ``Parameters`` section."""
    return [name for name, obj in public_objects(module_name)
            if inspect.isfunction(obj) and n_arguments(obj) >= 2 and "Parameters\n" not in (inspect.getdoc(obj) or "")]


@pytest.mark.parametrize("module_name", MODULES)
def test_functions_document_their_parameters(module_name):
    bad = [name for name in undocumented_functions(module_name) if name not in PENDING | OVER_LENGTH]
    assert not bad, f"functions or methods of 2+ arguments without a Parameters section: {bad}"


def test_allowlists_only_shrink():
    """Every allowlisted name still exists and still lacks the section (so a documented one must leave the list)."""
    missing = {name for m in MODULES for name in undocumented_functions(m)}
    # names are bitlab.<subpackage>.<module>.<function or Class.method>
    present = {name for name in PENDING | OVER_LENGTH
               if importlib.util.find_spec(".".join(name.split(".")[:3])) is not None}
    stale = sorted(present - missing)
    assert not stale, f"documented or gone; remove from PENDING / OVER_LENGTH: {stale}"
    assert not PENDING & OVER_LENGTH


def test_the_main_calls_carry_examples():
    for obj in (bitlab.energy_rms, bitlab.optimise_row, bitlab.TaperedRollerBearing.life_mrev,
                bitlab.Drillstring.natural_frequencies):
        assert ">>> " in inspect.getdoc(obj), obj.__qualname__
