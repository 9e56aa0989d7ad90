"""The house rules of ARCHITECTURE.md, checked over the source so they cannot silently regress.

The floors, the rooms kept apart and the absence of import cycles are import-linter contracts in
pyproject.toml (``[tool.importlinter]``): ``lint-imports`` must report every one kept, and the same contracts,
broken on purpose in a temporary configuration, must be reported broken (the check bites). What import-linter
cannot see is checked here by hand: an import of another module's ``_private`` name, a module without
``__all__``, a function over 60 lines (modules have no size rule: one job each), a module that ARCHITECTURE.md
does not name, and a floor there that differs from the contract's.
"""
import ast
import json
import importlib
import pathlib
import re
import subprocess
import sys
import tomllib

import pytest

import bitlab
from bitlab import paths

PACKAGE = pathlib.Path(bitlab.__file__).parent
PYPROJECT = paths.ROOT / "pyproject.toml"
ARCHITECTURE = paths.ROOT / "ARCHITECTURE.md"
MAX_FUNCTION_LINES = 60
#: the console script of import-linter, beside the interpreter running the tests (the venv's bin/)
LINT_IMPORTS = pathlib.Path(sys.executable).parent / "lint-imports"


def modules():
    out = {}
    for path in sorted(PACKAGE.rglob("*.py")):
        rel = path.relative_to(PACKAGE).with_suffix("")
        parts = list(rel.parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join(["bitlab", *parts])] = path
    return out


def resolve(module: str, path: pathlib.Path, node: ast.ImportFrom) -> str:
    if node.level == 0:
        return node.module or ""
    base = module.split(".")
    if path.name != "__init__.py":
        base = base[:-1]
    base = base[: len(base) - (node.level - 1)]
    return ".".join(base + ([node.module] if node.module else []))


def imports(module: str, path: pathlib.Path):
    """(target module, imported names) of every bitlab import in the file, lazy ones included."""
    tree = ast.parse(path.read_text())
    found = []
    mods = modules()
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            target = resolve(module, path, node)
            if not target.startswith("bitlab"):
                continue
            for alias in node.names:
                sub = f"{target}.{alias.name}"
                found.append((sub, None) if sub in mods else (target, alias.name))
        elif isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name.startswith("bitlab"):
                    found.append((alias.name, None))
    return found


def test_no_private_name_imported_from_another_module():
    bad = [f"{mod} imports {name} from {target}" for mod, path in modules().items()
           for target, name in imports(mod, path)
           if name and name.startswith("_") and not name.startswith("__")]
    assert not bad, "\n".join(bad)


@pytest.mark.parametrize("module", [m for m, p in modules().items() if p.name != "__init__.py"])
def test_module_declares_all_and_stays_small(module):
    path = modules()[module]
    src = path.read_text()
    tree = ast.parse(src)
    names = [t.id for n in tree.body if isinstance(n, ast.Assign) for t in n.targets if isinstance(t, ast.Name)]
    assert "__all__" in names, f"{module} declares no __all__"
    long = [f"{n.name} ({function_code_lines(n)} lines)" for n in ast.walk(tree)
            if isinstance(n, (ast.FunctionDef, ast.AsyncFunctionDef)) and function_code_lines(n) > MAX_FUNCTION_LINES]
    assert not long, f"{module}: functions over {MAX_FUNCTION_LINES} lines (docstring not counted): {long}"


def function_code_lines(node) -> int:
    """Lines of a function without its docstring (a full NumPy docstring must not push code out)."""
    n = node.end_lineno - node.lineno + 1
    first = node.body[0]
    if isinstance(first, ast.Expr) and isinstance(first.value, ast.Constant) and isinstance(first.value.value, str):
        n -= first.end_lineno - first.lineno + 1
    return n


def test_all_names_exist():
    missing = []
    for mod, path in modules().items():
        m = importlib.import_module(mod)
        missing += [f"{mod}.{n}" for n in getattr(m, "__all__", []) if not hasattr(m, n)]
    assert not missing, missing


def test_public_api_of_the_package_root():
    for name in ["Drillstring", "Segment", "RigidBody", "Material", "STEEL", "thesis_drillstring", "chevallier_bha",
                 "energy_rms", "energy_rms_batch", "even_row", "optimise_row", "RowOptimum", "TaperedRollerBearing",
                 "RatingAssumptions", "ModalModel", "SteadyEnergy", "Excitation"]:
        assert name in bitlab.__all__ and hasattr(bitlab, name), name


# ------------------------------------------------------------------ import-linter: the floors as contracts
def project_contracts() -> list[dict]:
    """The import-linter contracts of pyproject.toml, as dicts."""
    return tomllib.loads(PYPROJECT.read_text())["tool"]["importlinter"]["contracts"]


def contract(contract_id: str) -> dict:
    return dict(next(c for c in project_contracts() if c["id"] == contract_id))


def lint_imports(config: pathlib.Path, cwd: pathlib.Path) -> subprocess.CompletedProcess:
    """``lint-imports`` on ``config``, run in ``cwd`` (its import path too), with no cache (nothing written)."""
    env = {"PATH": str(LINT_IMPORTS.parent), "PYTHONPATH": str(cwd), "COLUMNS": "200", "NO_COLOR": "1",
           "HOME": str(cwd)}
    return subprocess.run([str(LINT_IMPORTS), "--no-cache", "--no-logo", "--config", str(config)], cwd=cwd,
                          env=env, capture_output=True, text=True, timeout=120)


def write_config(folder: pathlib.Path, contracts: list[dict], root: str = "bitlab") -> pathlib.Path:
    """A pyproject-style import-linter configuration of ``contracts`` (JSON strings and lists are TOML values)."""
    lines = ["[tool.importlinter]", f"root_package = {json.dumps(root)}"]
    for c in contracts:
        lines += ["", "[[tool.importlinter.contracts]]", *(f"{k} = {json.dumps(v)}" for k, v in c.items())]
    path = folder / "importlinter.toml"
    path.write_text("\n".join(lines) + "\n")
    return path


def test_every_import_contract_is_kept(tmp_path):
    contracts = project_contracts()
    assert {c["type"] for c in contracts} == {"layers", "forbidden", "acyclic_siblings"}
    run = lint_imports(PYPROJECT, tmp_path)
    assert run.returncode == 0, run.stdout + run.stderr
    assert f"Contracts: {len(contracts)} kept, 0 broken." in run.stdout, run.stdout
    n_files = int(re.search(r"Analyzed (\d+) files", run.stdout).group(1))
    assert n_files == len(modules())             # every module of bitlab was in the graph


def _swap_fe_above_vibration(c):
    layers = c["layers"]
    i, j = layers.index("vibration : bearings"), layers.index("fe")
    layers[i], layers[j] = layers[j], layers[i]
    return c


def _drop_rig(c):
    c["layers"] = [layer.replace("patterns : rig", "patterns") for layer in c["layers"]]
    return c


def _forbid_vibration_to_rig(c):
    c["forbidden_modules"] = [*c["forbidden_modules"], "bitlab.vibration"]
    return c


#: (contract of pyproject.toml, how it is broken on purpose, what lint-imports must then report)
BROKEN_ON_PURPOSE = {
    "fe above vibration": ("floors", _swap_fe_above_vibration, "bitlab.vibration is not allowed to import bitlab.fe"),
    "a room left off the floors": ("floors", _drop_rig, "- bitlab.rig"),
    "rig kept from vibration": ("rig-without-patterns", _forbid_vibration_to_rig,
                                "bitlab.rig is not allowed to import bitlab.vibration"),
}


@pytest.mark.parametrize("case", BROKEN_ON_PURPOSE)
def test_a_contract_broken_on_purpose_is_reported(case, tmp_path):
    """The project's contract, changed so that an import bitlab really has breaks it: lint-imports must fail."""
    contract_id, breaking, message = BROKEN_ON_PURPOSE[case]
    run = lint_imports(write_config(tmp_path, [breaking(contract(contract_id))]), tmp_path)
    assert run.returncode == 1, run.stdout + run.stderr
    assert "Contracts: 0 kept, 1 broken." in run.stdout and message in run.stdout, run.stdout


def test_an_import_cycle_is_reported(tmp_path):
    """The project's no-cycles contract over a small package whose two modules import each other."""
    pkg = tmp_path / "loop"
    (pkg / "inner").mkdir(parents=True)
    (pkg / "__init__.py").write_text("")
    (pkg / "inner" / "__init__.py").write_text("")
    (pkg / "inner" / "a.py").write_text("def f():\n    from loop.inner import b\n    return b\n")
    (pkg / "inner" / "b.py").write_text("from loop.inner import a\n")
    (pkg / "c.py").write_text("from loop.inner import a\n")          # a one-way import is no cycle
    loop = dict(contract("no-cycles"), ancestors=["loop"])
    run = lint_imports(write_config(tmp_path, [loop], root="loop"), tmp_path)
    assert run.returncode == 1, run.stdout + run.stderr
    assert "Contracts: 0 kept, 1 broken." in run.stdout and "loop.inner" in run.stdout, run.stdout
    assert "loop.c" not in run.stdout.split("Broken contracts")[1]


# -------------------------------------------------------------- ARCHITECTURE.md names every module, floor by floor
def floor_plan() -> tuple[dict, dict]:
    """ARCHITECTURE.md's floor plan: {room: floor} and {room: its text}; room "" is floor 0's top-level modules.

    A room starts at column 9 of the plan's code block with its subpackage's name; it runs to the next room."""
    block = ARCHITECTURE.read_text().split("```")[1]
    rooms = sorted(p.name for p in PACKAGE.iterdir() if (p / "__init__.py").exists())
    header = re.compile(rf"^(?:floor \d+|\s*)\s+({'|'.join(rooms)})/?\s")
    floors, text, floor, room = {}, {}, None, None
    for line in block.splitlines():
        new_floor = re.match(r"^floor (\d+)", line)
        floor = int(new_floor.group(1)) if new_floor else floor
        m = header.match(line)
        if m and line.index(m.group(1)) == 9:
            room = m.group(1)
        elif new_floor and floor == 0:
            room = ""
        elif room is None:
            continue
        else:
            text[room] += "\n" + line
            continue
        floors[room], text[room] = floor, line[9:]
    return floors, text


def test_architecture_md_names_every_module_in_its_room():
    _, text = floor_plan()
    unnamed = []
    for mod, path in modules().items():
        parts = mod.split(".")[1:]
        if path.name == "__init__.py":
            continue
        room, name = (parts[0], parts[1]) if len(parts) == 2 else ("", parts[0])
        if name not in re.findall(r"\w+", text.get(room, "")):
            unnamed.append(mod)
    assert not unnamed, f"modules ARCHITECTURE.md does not name in their room: {unnamed}"


def test_architecture_md_floors_are_the_contracts_floors():
    floors, _ = floor_plan()
    layers = contract("floors")["layers"]
    from_contract = {}
    for i, layer in enumerate(layers):
        for room in layer.split(":"):
            room = room.strip()
            is_room = (PACKAGE / room / "__init__.py").exists()
            from_contract[room if is_room else f"({room})"] = len(layers) - 1 - i
    top_level = {f"({m.split('.')[1]})" for m, p in modules().items() if m.count(".") == 1 and p.name != "__init__.py"}
    assert {k: v for k, v in from_contract.items() if not k.startswith("(")} == {k: v for k, v in floors.items() if k}
    assert {k for k, v in from_contract.items() if k.startswith("(")} == top_level
    assert {v for k, v in from_contract.items() if k.startswith("(")} == {floors[""]} == {0}
