"""The package's requirements: ``import bitlab`` and its computing modules need only numpy, scipy, pandas,
matplotlib, tqdm and pebble; JupyterLab, nbval, papermill, ipykernel and ipywidgets are the extra "notebooks"."""
import subprocess
import sys
import tomllib

from bitlab import paths

NOTEBOOK_PACKAGES = ("jupyterlab", "nbval", "papermill", "ipykernel", "ipywidgets")
#: modules a script or a library user imports; none of them may need the notebook packages
COMPUTING_MODULES = ("bitlab", "bitlab.fe.drillstring", "bitlab.vibration.steady", "bitlab.patterns.search",
                     "bitlab.bearings.design", "bitlab.rig.plan", "bitlab.plotting", "bitlab.runs.records")
BLOCKER = """
import importlib.abc, sys
class Block(importlib.abc.MetaPathFinder):
    def find_spec(self, name, path=None, target=None):
        if name.split(".")[0] in {blocked!r}:
            raise ModuleNotFoundError(f"No module named {{name!r}} (blocked by the test)")
sys.meta_path.insert(0, Block())
for m in {modules!r}:
    __import__(m)
print("ok")
"""


def test_import_bitlab_needs_no_notebook_package():
    code = BLOCKER.format(blocked=set(NOTEBOOK_PACKAGES), modules=COMPUTING_MODULES)
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0 and out.stdout.strip() == "ok", out.stderr[-2000:]


def test_notebook_packages_are_an_extra_and_locked():
    project = tomllib.loads((paths.ROOT / "pyproject.toml").read_text())["project"]
    required = {d.split(">")[0].split("=")[0].split("[")[0] for d in project["dependencies"]}
    extra = {d.split(">")[0] for d in project["optional-dependencies"]["notebooks"]}
    assert extra == set(NOTEBOOK_PACKAGES) and not required & extra
    locked = {line.split("==")[0].lower() for line in (paths.ROOT / "requirements.lock").read_text().splitlines()
              if "==" in line and not line.startswith("#")}
    assert {p.lower() for p in required | extra} <= locked
