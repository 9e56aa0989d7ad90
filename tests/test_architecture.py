"""The house rules of ARCHITECTURE.md, checked over the source so they cannot silently regress.

Every module's floor is computed from its place in the package; an import that climbs to a higher floor,
an import cycle, an import of another module's ``_private`` name, a module without ``__all__``, a
function over 60 lines fails here (modules have no size rule: one job each).
"""
import ast
import pathlib

import pytest

import bitlab

PACKAGE = pathlib.Path(bitlab.__file__).parent
#: floor of each top-level module or subpackage (ARCHITECTURE.md)
FLOORS = {"checks": 0, "units": 0, "paths": 0, "plotting": 0, "data": 0, "defaults": 0, "provenance": 0,
          "records": 0, "version": 0, "tables": 0, "plausibility": 0, "progress": 0,
          "fe": 1, "vibration": 2, "bearings": 2, "patterns": 3, "rig": 3, "thesis": 4, "runs": 5, "explore": 5}
#: rooms that may not see each other although their floors would allow it
FORBIDDEN = {("bearings", "vibration"), ("bearings", "fe"), ("bearings", "patterns"), ("rig", "patterns")}
MAX_FUNCTION_LINES = 60


def modules():
    out = {}
    for path in sorted(PACKAGE.rglob("*.py")):
        rel = path.relative_to(PACKAGE).with_suffix("")
        parts = list(rel.parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join(["bitlab", *parts])] = path
    return out


def room(module: str) -> str:
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else ""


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


def test_every_module_has_a_known_floor():
    unknown = {room(m) for m in modules() if room(m) and room(m) not in FLOORS}
    assert not unknown, f"modules outside the floor plan: {unknown}; add them to ARCHITECTURE.md and FLOORS"


def test_imports_never_climb_and_forbidden_rooms_stay_apart():
    bad = []
    for mod, path in modules().items():
        if mod == "bitlab":
            continue
        mine = room(mod)
        for target, _ in imports(mod, path):
            theirs = room(target)
            if not theirs or theirs == mine:
                continue
            if FLOORS[theirs] > FLOORS[mine] or (mine, theirs) in FORBIDDEN:
                bad.append(f"{mod} (floor {FLOORS[mine]}) imports {target} (floor {FLOORS[theirs]})")
    assert not bad, "\n".join(bad)


def test_no_import_cycle():
    mods = modules()
    graph = {m: {t for t, _ in imports(m, p) if t in mods and t != m and t != "bitlab"} for m, p in mods.items()
             if m != "bitlab"}
    # package __init__ files only hold docstrings here; a cycle through one is still a cycle
    state, stack, cycles = {}, [], []

    def visit(m):
        state[m] = 1
        stack.append(m)
        for t in graph.get(m, ()):
            if state.get(t) == 1:
                cycles.append(stack[stack.index(t):] + [t])
            elif t not in state:
                visit(t)
        stack.pop()
        state[m] = 2

    for m in graph:
        if m not in state:
            visit(m)
    assert not cycles, "import cycles: " + "; ".join(" -> ".join(c) for c in cycles)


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
    import importlib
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
