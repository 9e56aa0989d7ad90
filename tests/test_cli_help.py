"""The command line speaks for itself: a version, help text with units on every option, and a wrong option named
before anything else (with the option the user probably meant)."""
import argparse

import pytest

from bitlab.runs import cli
from bitlab.version import __version__


def _subparsers():
    parser = cli.build_parser()
    action = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    return parser, action.choices


def test_version_is_printed(capsys):
    with pytest.raises(SystemExit) as stop:
        cli.main(["--version"])
    assert stop.value.code == 0
    assert capsys.readouterr().out.strip() == f"bitlab {__version__}"


def test_every_option_of_every_command_has_help_text():
    parser, commands = _subparsers()
    missing = [f"{name} {a.option_strings or a.dest}" for name, p in [("bitlab", parser), *commands.items()]
               for a in p._actions if not isinstance(a, argparse._SubParsersAction) and not (a.help or "").strip()]
    assert missing == []


@pytest.mark.parametrize("flag, unit", [("--rpm", "rev/min"), ("--min-gap", "degrees"), ("--damping", "fraction of"),
                                        ("--pulse-s", "(s,"), ("--cross", "rev/min"), ("--part", "(J)")])
def test_physical_options_state_their_unit(flag, unit):
    _, commands = _subparsers()
    action = commands["optimise"]._option_string_actions[flag]
    assert unit in action.help


@pytest.mark.parametrize("argv, named, meant", [
    (["optimise", "--motion", "axial", "--inserts", "6", "--speed", "90"], "--speed", "--rpm"),   # --rpm missing too
    (["optimise", "--motion", "axial", "--inserts", "6", "--rpm", "90", "--sed", "3"], "--sed", "--seed"),
    (["optimise", "--motion", "axial", "--inserts", "6", "--rpm", "90", "--zeta=0.05"], "--zeta", "--damping"),
    (["sweep", "05a", "--grids", "rpm=60"], "--grids", "--grid"),
    (["optimise", "--mode", "axial", "--inserts", "6", "--rpm", "90"], "--mode", "--motion"),
])
def test_a_wrong_option_is_named_with_the_one_meant(argv, named, meant, capsys):
    with pytest.raises(SystemExit) as stop:
        cli.main(argv)
    assert stop.value.code == 2
    err = capsys.readouterr().err
    assert f"unrecognised option {named}; did you mean {meant}?" in err


def test_an_option_with_no_near_name_lists_the_options(capsys):
    with pytest.raises(SystemExit):
        cli.main(["optimise", "--motion", "axial", "--inserts", "6", "--rpm", "90", "--bogus"])
    err = capsys.readouterr().err
    assert "unrecognised option --bogus; the options are" in err and "--rpm" in err


def test_unique_prefixes_parse():
    parser = cli.build_parser()
    a = parser.parse_args(["optimise", "--mot", "axial", "--ins", "6", "--rpm", "90"])
    assert (a.motion, a.inserts, a.rpm) == ("axial", 6, [90.0])


def test_every_papermill_parameter_has_a_type_and_a_help_line():
    """``papermill --help-notebook`` on every parameterised notebook lists a type and a description for each."""
    import papermill as pm
    from bitlab import paths
    seen = 0
    for nb in sorted(paths.NOTEBOOKS.glob("*.ipynb")):
        params = pm.inspect_notebook(str(nb))
        for name, p in params.items():
            seen += 1
            assert p["inferred_type_name"] not in ("None", "", None), f"{nb.name}: {name} has no type"
            assert p["help"].strip(), f"{nb.name}: {name} has no help text"
    assert seen >= 20
