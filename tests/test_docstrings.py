"""Every public name has a docstring; the main API documents its parameters (after python-control's docstrings_test).

Public: in a module's ``__all__``, defined in that module (re-exports are checked where they are defined), and the
public methods and properties of public classes. In the main API modules (the calls a reader starts from) a
function of two or more arguments must have a NumPy-style ``Parameters`` section.
"""
import importlib
import inspect
import pkgutil

import pytest

import bitlab

MODULES = ["bitlab"] + sorted(m.name for m in pkgutil.walk_packages(bitlab.__path__, "bitlab."))
#: modules whose functions of 2+ arguments must carry a Parameters section
MAIN_API = ("bitlab.vibration.energy", "bitlab.vibration.excitation", "bitlab.patterns.search", "bitlab.fe.models",
            "bitlab.bearings.ansi", "bitlab.records", "bitlab.runs.records", "bitlab.thesis.claims",
            "bitlab.thesis.verdicts")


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


@pytest.mark.parametrize("module_name", MAIN_API)
def test_main_api_functions_document_their_parameters(module_name):
    bad = [name for name, obj in public_objects(module_name)
           if inspect.isfunction(obj) and name.count(".") == module_name.count(".") + 1
           and n_arguments(obj) >= 2 and "Parameters\n" not in inspect.getdoc(obj)]
    assert not bad, f"functions of 2+ arguments without a Parameters section: {bad}"


def test_the_main_calls_carry_examples():
    for obj in (bitlab.energy_rms, bitlab.optimise_row, bitlab.TaperedRollerBearing.life_mrev,
                bitlab.Drillstring.natural_frequencies):
        assert ">>> " in inspect.getdoc(obj), obj.__qualname__
