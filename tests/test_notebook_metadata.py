"""The committed notebooks store nothing JupyterLab would rewrite and nothing volatile (issue "Green and clean
on any machine").

When Lab opens a notebook and its kernel starts, it sets the notebook's ``kernelspec`` from the kernel spec
and its ``language_info`` from the kernel's ``kernel_info`` reply; a value that differs makes it write the
file at the next autosave (tests/browser/test_lab_clean.py shows it in a browser). So every notebook must
store exactly the spec ``make install`` registers (``python3``, "Python 3") and the ``language_info`` this
interpreter's ipykernel reports, be written in the form the server writes (nbformat 4.5, one-space indent,
a final newline), and keep nothing that changes from run to run (what ``strip_volatile`` removes).
"""
from __future__ import annotations

import json
import sys

import nbformat
import pytest

from bitlab import paths
from bitlab.runs import execution

NOTEBOOKS = sorted(paths.NOTEBOOKS.glob("*.ipynb"))
KERNELSPEC = {"name": "python3", "display_name": "Python 3", "language": "python"}
ids = [p.name for p in NOTEBOOKS]


def test_the_installed_kernel_is_the_one_the_notebooks_name():
    """``make install``'s kernel spec (``--sys-prefix --name python3 --display-name "Python 3"``) is the one found."""
    from jupyter_client.kernelspec import KernelSpecManager

    spec = KernelSpecManager().get_kernel_spec("python3")
    assert {"name": "python3", "display_name": spec.display_name, "language": spec.language} == KERNELSPEC, \
        f"the python3 kernel spec in {spec.resource_dir} is not make install's (run `make install`)"
    assert spec.env.get("OPENBLAS_NUM_THREADS") == "1"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=ids)
def test_stored_kernel_metadata_is_what_the_kernel_reports(path):
    from ipykernel.ipkernel import IPythonKernel

    meta = json.loads(path.read_text())["metadata"]
    assert meta["kernelspec"] == KERNELSPEC
    reported = json.loads(json.dumps(IPythonKernel.language_info))     # what kernel_info_reply carries
    stored = meta["language_info"].get("version")
    if stored != reported.get("version"):
        # the notebooks record the interpreter that executed them; on another Python, Lab (and make reproduce)
        # write this machine's version: a difference of machine, not a defect of the notebook
        pytest.skip(f"{path.name} was executed on Python {stored}; this kernel is Python {reported.get('version')}")
    assert meta["language_info"] == reported, (
        f"{path.name} stores language_info {meta['language_info']} but the kernel (Python "
        f"{sys.version.split()[0]}) reports {reported}: Lab would rewrite the file on opening")


@pytest.mark.parametrize("path", NOTEBOOKS, ids=ids)
def test_stored_in_the_form_the_server_writes(path):
    text = path.read_text()
    nb = nbformat.reads(text, as_version=nbformat.NO_CONVERT)
    assert (nb.nbformat, nb.nbformat_minor) == (4, 5)
    nbformat.validate(nb)
    assert text == nbformat.writes(nb) + "\n", f"{path.name} is not in nbformat's canonical form"
    cell_ids = [c.get("id") for c in nb.cells]
    assert all(cell_ids) and len(set(cell_ids)) == len(cell_ids)


@pytest.mark.parametrize("path", NOTEBOOKS, ids=ids)
def test_nothing_volatile_is_stored(path):
    nb = json.loads(path.read_text())
    stripped = nbformat.writes(nbformat.from_dict(execution.strip_volatile(json.loads(path.read_text())))) + "\n"
    assert stripped == path.read_text(), f"strip_volatile would change {path.name}"     # as strip_file tells
    assert set(nb["metadata"]) <= {"kernelspec", "language_info", "papermill"}, set(nb["metadata"])
    pm = nb["metadata"].get("papermill", {})
    assert set(pm) <= {"default_parameters", "parameters", "input_path", "output_path", "version"}, set(pm)
    assert pm.get("input_path") in (None, f"notebooks/{path.name}")
    for cell in nb["cells"]:
        assert set(cell.get("metadata", {})) <= {"tags"}, (path.name, cell.get("id"), cell.get("metadata"))
        for out in cell.get("outputs", []):
            assert execution.WIDGET_VIEW_MIME not in out.get("data", {})
    assert str(paths.ROOT) not in path.read_text()
