"""Executing the notebooks so that a re-run leaves ``git status`` clean unless a result changed.

* :func:`strip_volatile` removes what changes from run to run without any number changing: papermill's
  start and end times, durations and status per cell and per notebook, ``execution`` timestamps, the
  absolute input and output paths (kept relative to the repository), and absolute repository paths
  inside outputs;
* :func:`keep_unchanged_images` puts back a stored embedded image (``image/png`` output) where the new
  rendering equals it within the tolerances of :func:`bitlab.plotting.same_figure`: an inline figure of
  numbers that moved by round-off is not a new output, so its base64 text stays as it was;
* :func:`execute_notebook` runs one notebook with papermill in a kernel whose ZeroMQ transport is
  CurveZMQ-encrypted when the installation supports it (no "running over TCP without encryption"
  warning), with one BLAS thread, strips the result and keeps the unchanged images;
* :func:`pinned_environment` is the environment every notebook kernel gets (one BLAS thread, progress
  bars off).
"""
from __future__ import annotations

import base64
import binascii
import json
import os
from pathlib import Path

from .. import paths
from ..plotting import same_figure
from ..provenance import BLAS_THREAD_VARIABLES, write_text_atomic

__all__ = ["VOLATILE_NOTEBOOK_KEYS", "VOLATILE_CELL_KEYS", "WIDGET_VIEW_MIME", "BLAS_THREAD_VARIABLES", "strip_volatile",
           "strip_file", "keep_unchanged_images", "pinned_environment", "kernel_manager", "execute_notebook",
           "RUNTIMES_FILE", "read_runtimes", "update_runtimes"]

#: papermill keys of the notebook metadata that change on every run.
VOLATILE_NOTEBOOK_KEYS = ("start_time", "end_time", "duration", "exception", "environment_variables")
#: Cell metadata that change on every run (papermill's timing, Jupyter's execution timestamps).
VOLATILE_CELL_KEYS = ("papermill", "execution", "ExecuteTime", "collapsed", "scrolled")


#: The output type of a live ipywidget; its model id is random, so stored notebooks keep only the fallback.
WIDGET_VIEW_MIME = "application/vnd.jupyter.widget-view+json"


def _relative(path: str, root: Path) -> str:
    if not Path(path).is_absolute():
        return Path(path).as_posix()
    try:
        return Path(path).resolve().relative_to(root).as_posix()
    except (ValueError, OSError):
        return Path(path).name


def _scrub_text(text: str, root: str) -> str:
    return text.replace(root + os.sep, "").replace(root, ".")


def _merge_streams(outputs: list) -> list:
    """Consecutive stream outputs of the same name as one (how a print is chunked depends on timing)."""
    merged = []
    for out in outputs:
        prev = merged[-1] if merged else None
        if (out.get("output_type") == "stream" and prev is not None and prev.get("output_type") == "stream"
                and prev.get("name") == out.get("name")):
            text = lambda o: "".join(o["text"]) if isinstance(o["text"], list) else o["text"]  # noqa: E731
            prev["text"] = text(prev) + text(out)
        else:
            merged.append(out)
    return merged


def strip_volatile(nb: dict, root=None) -> dict:
    """Return ``nb`` (a notebook as a dict, changed in place) without run-to-run volatile metadata.

    Parameters
    ----------
    nb : dict
        A notebook in nbformat 4 JSON form.
    root : path, optional
        Repository root whose absolute path is removed from metadata and outputs (default
        :data:`bitlab.paths.ROOT`).
    """
    if not isinstance(nb, dict) or "cells" not in nb:
        raise TypeError(f"nb = {type(nb).__name__} is not a notebook dict with 'cells'")
    root = Path(root or paths.ROOT).resolve()
    root_s = str(root)
    meta = nb.setdefault("metadata", {})
    pm = meta.get("papermill")
    if isinstance(pm, dict):
        for key in VOLATILE_NOTEBOOK_KEYS:
            pm.pop(key, None)
        for key in ("input_path", "output_path"):
            if pm.get(key):
                pm[key] = _relative(pm[key], root)
    # live widgets get new random model ids at every run: keep their text fallback, not the widget state
    meta.pop("widgets", None)
    for cell in nb["cells"]:
        for out in cell.get("outputs", []):
            if isinstance(out.get("data"), dict):
                out["data"].pop(WIDGET_VIEW_MIME, None)
        cmeta = cell.get("metadata", {})
        for key in VOLATILE_CELL_KEYS:
            cmeta.pop(key, None)
        if "outputs" in cell:
            cell["outputs"] = _merge_streams(cell["outputs"])
        for out in cell.get("outputs", []):
            if "text" in out:
                text = "".join(out["text"]) if isinstance(out["text"], list) else out["text"]
                out["text"] = _scrub_text(text, root_s)
            for mime, value in out.get("data", {}).items():
                if mime.startswith("text/") and isinstance(value, (str, list)):
                    text = "".join(value) if isinstance(value, list) else value
                    out["data"][mime] = _scrub_text(text, root_s)
    return nb


def _text(value) -> str:
    return "".join(value) if isinstance(value, list) else (value or "")


def _png(value) -> bytes | None:
    try:
        return base64.b64decode(_text(value), validate=False)
    except (binascii.Error, TypeError, ValueError):
        return None


def keep_unchanged_images(new: dict, old: dict) -> int:
    """Put ``old``'s embedded PNG images back into ``new`` (changed in place) where they are the same figure.

    Cells are matched by their id (else by position) and must have the same source; outputs by position and
    type. An ``image/png`` output is replaced by the stored one when the two decode to the same figure
    within the tolerances of :func:`bitlab.plotting.same_figure` (the rule :func:`bitlab.plotting.save_figure`
    applies to the figure files), so an inline figure whose numbers moved by round-off keeps its stored
    bytes. Returns how many images were kept.

    Parameters
    ----------
    new : dict
        The freshly executed notebook (nbformat 4 JSON form).
    old : dict
        The notebook as stored before the execution.
    """
    old_cells = old.get("cells", [])
    by_id = {c.get("id"): c for c in old_cells if c.get("id")}
    kept = 0
    for i, cell in enumerate(new.get("cells", [])):
        prev = by_id.get(cell.get("id")) or (old_cells[i] if i < len(old_cells) else None)
        if prev is None or _text(prev.get("source")) != _text(cell.get("source")):
            continue
        for out, was in zip(cell.get("outputs", []), prev.get("outputs", [])):
            a, b = (was.get("data") or {}).get("image/png"), (out.get("data") or {}).get("image/png")
            if out.get("output_type") != was.get("output_type") or a is None or b is None or a == b:
                continue
            pa, pb = _png(a), _png(b)
            if pa is not None and pb is not None and same_figure(pa, pb, "png"):
                out["data"]["image/png"] = a
                kept += 1
    return kept


def strip_file(path, root=None, previous: str | None = None) -> bool:
    """Strip the notebook file ``path`` in place; return whether it changed.

    Parameters
    ----------
    path : str or path
        The ``.ipynb`` file, rewritten atomically when it changes.
    root : path, optional
        Repository root whose absolute path is removed (see :func:`strip_volatile`).
    previous : str, optional
        The notebook's text before it was executed: its embedded images are kept where the new ones are the
        same figure (:func:`keep_unchanged_images`).
    """
    import nbformat

    path = Path(path)
    before = path.read_text()
    nb = strip_volatile(json.loads(before), root)
    if previous:
        try:
            keep_unchanged_images(nb, json.loads(previous))
        except ValueError:      # the stored notebook was not JSON: nothing to keep
            pass
    after = nbformat.writes(nbformat.from_dict(nb))
    after = after if after.endswith("\n") else after + "\n"
    if after != before:
        write_text_atomic(path, after)
        return True
    return False


def pinned_environment(progress: bool = False) -> dict:
    """Environment variables every notebook kernel runs with (one BLAS thread, progress bars off).

    Parameters
    ----------
    progress : bool, default False
        Whether the kernels show progress bars (``BITLAB_PROGRESS``).
    """
    env = {v: os.environ.get(v, "1") for v in BLAS_THREAD_VARIABLES}
    env["BITLAB_PROGRESS"] = "1" if progress else "0"
    return env


def kernel_manager(kernel_name: str = "python3", ipc_dir=None):
    """A Jupyter kernel manager: CurveZMQ-encrypted TCP when available (else plain TCP), or Unix sockets.

    Parameters
    ----------
    kernel_name : str
        The kernel spec.
    ipc_dir : str or Path or None
        A folder for the kernel's Unix-domain sockets (``transport="ipc"``): no TCP port is chosen at all,
        so kernels started at the same moment by parallel sweep workers cannot race for one port (with TCP,
        each picks a free port and binds it later; a second process can take it in between). None: TCP.

    Returns
    -------
    jupyter_client.manager.KernelManager
        A manager of the kernel ``kernel_name``, not started yet.
    """
    from jupyter_client.manager import KernelManager

    if ipc_dir is not None:
        return KernelManager(kernel_name=kernel_name, transport="ipc", ip=str(Path(ipc_dir) / "kernel"))
    try:
        return KernelManager(kernel_name=kernel_name, transport_encryption="auto")
    except Exception:  # older jupyter_client or pyzmq without curve: the plain manager
        return KernelManager(kernel_name=kernel_name)


def execute_notebook(src, dst=None, parameters: dict | None = None, kernel_name: str = "python3",
                     cwd=None, strip: bool = True, **kwargs):
    """Execute ``src`` into ``dst`` (default: in place) with papermill; strip volatile metadata.

    The kernel gets :func:`pinned_environment`; ``kwargs`` go to :func:`papermill.execute_notebook`. With
    ``strip``, embedded images that equal the ones ``dst`` held before within the figure tolerances keep
    their stored bytes (:func:`keep_unchanged_images`).
    Returns the executed notebook (``nbformat.NotebookNode``).

    Parameters
    ----------
    src : str or path
        The notebook to execute.
    dst : str or path, optional
        Where the executed notebook goes; default ``src`` (in place).
    parameters : dict, optional
        Papermill parameters for the cell tagged ``parameters``.
    kernel_name : str, default "python3"
        Jupyter kernel spec.
    cwd : path, optional
        Working directory of the kernel; default the notebook's folder.
    strip : bool, default True
        Strip volatile metadata from ``dst`` afterwards (:func:`strip_file`).
    **kwargs
        Passed to :func:`papermill.execute_notebook`.
    """
    import papermill

    src = Path(src)
    dst = Path(dst) if dst else src
    previous = dst.read_text() if dst.is_file() else None
    for k, v in pinned_environment().items():
        os.environ.setdefault(k, v)
    kwargs.setdefault("progress_bar", False)
    kwargs.setdefault("log_output", False)
    km = kernel_manager(kernel_name)
    try:
        nb = papermill.execute_notebook(str(src), str(dst), parameters=parameters or {}, kernel_name=kernel_name,
                                        cwd=str(cwd or src.parent), km=km, **kwargs)
    finally:
        if km.has_kernel:           # papermill does not own a kernel manager it was given
            km.shutdown_kernel(now=False)
    if strip:
        strip_file(dst, previous=previous)
    return nb


#: Measured runtimes of the notebooks (s), read by the summary notebook's reading order.
RUNTIMES_FILE = paths.NOTEBOOKS / "runtimes.json"


def read_runtimes() -> dict:
    """Notebook stem -> runtime (s) of the last :func:`update_runtimes` (empty if never measured)."""
    try:
        return json.loads(RUNTIMES_FILE.read_text())
    except (OSError, ValueError):
        return {}


def _round_runtime(seconds: float) -> float:
    """A runtime rounded to one significant figure (at least 1 s): runs differ by a few per cent."""
    import math
    s = max(float(seconds), 1.0)
    p = 10 ** math.floor(math.log10(s))
    return float(round(s / p) * p)


def update_runtimes(measured: dict, factor: float = 1.5) -> bool:
    """Record ``measured`` runtimes (stem -> s), rounded; rewrite the file only when a stored value is
    missing or off by more than ``factor``, so a normal re-run leaves it untouched. Returns whether it
    was written.

    Parameters
    ----------
    measured : dict
        Notebook stem -> measured runtime (s).
    factor : float, default 1.5
        Tolerated ratio to a stored runtime, > 1.
    """
    if not factor > 1:
        raise ValueError(f"factor = {factor!r}; allowed: > 1")
    stored = read_runtimes()
    new = dict(stored)
    for stem, t in measured.items():
        old = stored.get(stem)
        if old is None or not (old / factor <= t <= old * factor):
            new[stem] = _round_runtime(t)
    if new == stored:
        return False
    write_text_atomic(RUNTIMES_FILE, json.dumps(dict(sorted(new.items())), indent=1) + "\n")
    return True
