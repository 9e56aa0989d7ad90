"""NumPy-style docstrings, checked by numpydoc's own validator (``numpydoc.validate.validate``).

Validated: every function and class in the ``__all__`` of every bitlab module, in the module that defines it
(a re-export is the same object, checked once, at home), and the public methods and properties of those
classes. Constants in ``__all__`` carry no docstring of their own and are not validated.

Checked: every error code of ``numpydoc.validate.ERROR_MSGS`` except those in :data:`IGNORED`, each ignored
for the reason given there. Among those checked: GL08 (a docstring), SS01/SS03 (a summary line, ending in a
period), PR01 (every parameter of a function, a method or a class's constructor documented), PR02 (no
documented parameter the signature lacks), PR03 (in the signature's order), PR07 (each with a description),
PR10 (``name : type``), RT02/RT03/RT04/RT05 (a Returns section, where one is written, well formed), YD01 (a
generator's Yields section), GL03..GL10 and SA02..SA04 (layout). A new code of a later numpydoc is checked
until it is ignored here, with its reason.

One departure from numpydoc, in :class:`RecordValidator`: a class's fields described in its ``Attributes``
section count as documented constructor parameters (bitlab's result records describe their fields there);
for such a class the order of the entries is not checked (PR03).
"""
import importlib
import inspect
import pkgutil
import textwrap

import pytest
from numpydoc.docscrape import get_doc_object
from numpydoc.validate import ERROR_MSGS, Validator, validate

import bitlab

MODULES = ["bitlab"] + sorted(m.name for m in pkgutil.walk_packages(bitlab.__path__, "bitlab."))
#: numpydoc codes not checked, with the reason
IGNORED = {
    "ES01": "an extended summary is optional: a one-line docstring can say all there is",
    "EX01": "examples are required only on the main calls (test_the_main_calls_carry_examples)",
    "SA01": "a See Also section is optional",
    "RT01": "bitlab's summary line names what is returned, with its unit; a Returns section is written where "
            "the value needs more (its type or its parts)",
    "SS02": "a summary may start with a symbol or a name as written in code (``rpm``, ``gamma``, eq. 8-6)",
    "SS05": "bitlab's summaries are noun phrases (what is returned), not imperative verbs",
    "SS06": "a summary may wrap at the 120-column line length",
    "GL02": "closing quotes may close the last line of text (the house layout of short docstrings)",
    "PR04": "a parameter's type may be left to the signature's annotation",
    "PR08": "a parameter's description may start with a symbol or a name as written in code",
    "PR09": "a parameter's description may end with a unit or a range, without a period",
}
CHECKED = sorted(set(ERROR_MSGS) - set(IGNORED))


class RecordValidator(Validator):
    """numpydoc's validator, except that a class's ``Attributes`` entries also document its constructor's parameters."""

    def __init__(self, obj_name: str):
        super().__init__(get_doc_object(Validator._load_obj(obj_name)))

    @property
    def doc_all_parameters(self):
        params = super().doc_all_parameters
        if not inspect.isclass(self.obj):
            return params
        signature = self.signature_parameters
        fields = {k: v for k, v in self._doc_parameters(["Attributes"]).items() if k in signature and k not in params}
        if not fields:
            return params
        merged = params | fields          # in the signature's order; documented names it lacks stay (PR02)
        return {k: merged[k] for k in sorted(merged, key=lambda k: signature.index(k) if k in signature else 1e9)}


def public_names(module_name: str):
    """The validated names of one module: its functions and classes in ``__all__`` defined there, their methods."""
    mod = importlib.import_module(module_name)
    for name in getattr(mod, "__all__", []):
        obj = getattr(mod, name)
        if (inspect.isfunction(obj) or inspect.isclass(obj)) and obj.__module__ == module_name:
            yield f"{module_name}.{name}", obj
            if inspect.isclass(obj):
                for attr, member in vars(obj).items():
                    target = member.fget if isinstance(member, property) else member
                    target = target.__func__ if isinstance(target, (staticmethod, classmethod)) else target
                    if not attr.startswith("_") and inspect.isfunction(target):
                        yield f"{module_name}.{name}.{attr}", target


def failures(name: str, obj) -> list[str]:
    """The checked numpydoc errors of ``name``, as "CODE message"."""
    return [f"{code} {msg}" for code, msg in validate(name, validator_cls=RecordValidator)["errors"]
            if code not in IGNORED]


def test_the_ignored_codes_are_numpydoc_codes():
    assert set(IGNORED) <= set(ERROR_MSGS)
    assert {"GL08", "PR01", "PR02", "PR03", "PR07", "PR10", "SS01"} <= set(CHECKED)


def test_every_module_has_names_to_validate():
    names = [n for m in MODULES for n, _ in public_names(m)]
    assert len(names) == len(set(names)) > 700          # 809 names when written


@pytest.mark.parametrize("module_name", MODULES)
def test_numpydoc_validation(module_name):
    bad = {name: errs for name, obj in public_names(module_name) if (errs := failures(name, obj))}
    assert not bad, "numpydoc validation failed:\n" + "\n".join(
        f"{name}: {e}" for name, errs in bad.items() for e in errs)


def test_the_validation_bites(tmp_path, monkeypatch):
    """A function with an undocumented and a misnamed parameter, classes without a docstring or with an
    undocumented field: reported; a field described under Attributes counts as documented."""
    (tmp_path / "badly_documented.py").write_text(textwrap.dedent('''
        def mass_kg(volume_m3, density_kgm3):
            """Mass of a body, kg.

            Parameters
            ----------
            volume : float
                Volume, m^3.
            """
            return volume_m3 * density_kgm3


        class Bare:
            pass


        class Point:
            """A point.

            Parameters
            ----------
            x_m : float
                Abscissa, m.

            Attributes
            ----------
            y_m : float
                Ordinate, m.
            """

            def __init__(self, x_m, y_m, z_m):
                self.x_m, self.y_m, self.z_m = x_m, y_m, z_m
        '''))
    monkeypatch.syspath_prepend(str(tmp_path))
    module = importlib.import_module("badly_documented")
    codes = {e.split()[0] for e in failures("badly_documented.mass_kg", module.mass_kg)}
    assert codes == {"PR01", "PR02"}
    assert [e.split()[0] for e in failures("badly_documented.Bare", module.Bare)] == ["GL08"]
    assert [e for e in failures("badly_documented.Point", module.Point)] == ["PR01 Parameters {'z_m'} not documented"]


def test_the_main_calls_carry_examples():
    for obj in (bitlab.energy_rms, bitlab.optimise_row, bitlab.TaperedRollerBearing.life_mrev,
                bitlab.Drillstring.natural_frequencies):
        assert ">>> " in inspect.getdoc(obj), obj.__qualname__
