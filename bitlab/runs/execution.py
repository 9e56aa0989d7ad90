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
  bars off);
* :func:`kernel_dir` is the one temporary folder of a kernel (its connection file, its Unix sockets),
  named after the process that owns it, and :func:`remove_stale_kernel_dirs` removes the ones whose
  owner is gone (a run killed before its own clean-up).

:func:`execute_notebook` writes into a temporary file beside its destination and replaces the
destination only when the notebook ran to its end: an interrupt (SIGINT), a failing cell or a kill
leaves a notebook as it was, never half-executed.
"""
from __future__ import annotations

import base64
import binascii
import json
import os
import shutil
import signal
import tempfile
import threading
from pathlib import Path

from .. import paths
from ..plotting import same_figure
from ..provenance import BLAS_THREAD_VARIABLES, write_text_atomic

__all__ = ["VOLATILE_NOTEBOOK_KEYS", "VOLATILE_CELL_KEYS", "WIDGET_VIEW_MIME", "strip_volatile",
           "strip_file", "keep_unchanged_images", "pinned_environment", "kernel_manager", "execute_notebook",
           "KERNEL_DIR_PREFIX", "kernel_dir", "remove_stale_kernel_dirs", "running_name", "run_papermill",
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


#: Prefix of a kernel's temporary folder: ``bitlab-kernel-<owner PID>-<random>`` in :func:`tempfile.gettempdir`.
KERNEL_DIR_PREFIX = "bitlab-kernel-"


#: Longest temporary folder a kernel folder is made in: "<folder>/bitlab-kernel-<pid>-XXXXXXXX/kernel-NNNNN"
#: must stay under the 107 bytes of a Unix socket address.
MAX_KERNEL_PARENT_CHARS = 60


def kernel_parent_dir() -> str:
    """The folder kernel folders are made in: the system's temporary folder, or ``/tmp`` when that is too long
    for the kernel's Unix socket addresses (:data:`MAX_KERNEL_PARENT_CHARS`; a long ``TMPDIR`` would otherwise
    make every kernel fail to start with "ZMQError: File name too long")."""
    folder = tempfile.gettempdir()
    return folder if len(folder) <= MAX_KERNEL_PARENT_CHARS or not os.path.isdir("/tmp") else "/tmp"


def kernel_dir() -> Path:
    """A new temporary folder for one kernel's connection file and sockets, named after this process's PID
    (in :func:`kernel_parent_dir`)."""
    return Path(tempfile.mkdtemp(prefix=f"{KERNEL_DIR_PREFIX}{os.getpid()}-", dir=kernel_parent_dir()))


def _pid_alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:             # another user's process
        return True
    return True


def remove_stale_kernel_dirs(tmp=None) -> list:
    """Remove the kernel folders (:func:`kernel_dir`) whose owner process is gone; return the ones removed.

    Parameters
    ----------
    tmp : path-like, optional
        The temporary folder searched (default :func:`kernel_parent_dir`).
    """
    removed = []
    for folder in Path(tmp or kernel_parent_dir()).glob(f"{KERNEL_DIR_PREFIX}*-*"):
        owner = folder.name[len(KERNEL_DIR_PREFIX):].split("-", 1)[0]
        if folder.is_dir() and owner.isdigit() and not _pid_alive(int(owner)):
            shutil.rmtree(folder, ignore_errors=True)
            removed.append(folder)
    return removed


def kernel_manager(kernel_name: str = "python3", ipc_dir=None):
    """A Jupyter kernel manager: CurveZMQ-encrypted TCP when available (else plain TCP), or Unix sockets.

    Parameters
    ----------
    kernel_name : str
        The kernel spec.
    ipc_dir : str or Path or None
        A folder for the kernel's Unix-domain sockets (``transport="ipc"``) and its connection file: no TCP
        port is chosen at all, so kernels started at the same moment by parallel sweep workers cannot race
        for one port (with TCP, each picks a free port and binds it later; a second process can take it in
        between). None: TCP, the connection file in Jupyter's runtime folder.

    Returns
    -------
    jupyter_client.manager.KernelManager
        A manager of the kernel ``kernel_name``, not started yet.
    """
    from jupyter_client.manager import KernelManager

    if ipc_dir is not None:
        return KernelManager(kernel_name=kernel_name, transport="ipc", ip=str(Path(ipc_dir) / "kernel"),
                             connection_file=str(Path(ipc_dir) / "kernel.json"))
    try:
        return KernelManager(kernel_name=kernel_name, transport_encryption="auto")
    except Exception:  # older jupyter_client or pyzmq without curve: the plain manager
        return KernelManager(kernel_name=kernel_name)


_PAPERMILL_GRACE_S = 0.5     # s papermill gets to return after its kernel was killed


def run_papermill(km, src, dst, **kwargs):
    """:func:`papermill.execute_notebook` of ``src`` into ``dst`` on the kernel manager ``km``, in a helper thread.

    nbclient, run in the main thread, takes SIGINT and SIGTERM for itself and does not stop a kernel it does not
    own, so a Ctrl-C or a sweep's SIGTERM would leave the cell running. In a helper thread it installs no
    handler; an exception that reaches this (main) thread while the notebook runs - ``KeyboardInterrupt`` from
    SIGINT, ``SystemExit`` from a SIGTERM handler - kills the kernel at once and is raised again (after at
    most :data:`_PAPERMILL_GRACE_S` s for papermill to return: nbclient may wait for ever for the output of a
    dead kernel, so its thread, a daemon, is then left behind).

    Parameters
    ----------
    km : jupyter_client.manager.KernelManager
        The kernel manager (the caller shuts its kernel down).
    src, dst : str
        The notebook executed and where the executed notebook goes.
    **kwargs
        Passed to :func:`papermill.execute_notebook`.
    """
    import papermill

    box, done = {}, threading.Event()     # an Event, not join(): a join cut by KeyboardInterrupt loses the thread

    def target():
        try:
            box["nb"] = papermill.execute_notebook(src, dst, km=km, **kwargs)
        except BaseException as exc:  # noqa: BLE001 - handed to the calling thread
            box["error"] = exc
        finally:
            done.set()

    threading.Thread(target=target, name="bitlab-papermill", daemon=True).start()
    try:
        while not done.wait(0.1):
            pass
    except BaseException:
        if km.has_kernel:
            try:
                km.signal_kernel(signal.SIGKILL)
            except Exception:  # noqa: BLE001 - already gone
                pass
        done.wait(_PAPERMILL_GRACE_S)      # nbclient may wait for a dead kernel's output for ever: not us

        raise
    if "error" in box:
        raise box["error"]
    return box["nb"]


def running_name(dst) -> Path:
    """The temporary file a notebook is executed into before it replaces ``dst``: ``.<name>.<PID>.running.ipynb``.

    Parameters
    ----------
    dst : path-like
        The notebook the run will replace.

    Returns
    -------
    pathlib.Path
        Beside ``dst``, named after it and this process's PID.
    """
    dst = Path(dst)
    return dst.with_name(f".{dst.stem}.{os.getpid()}.running.ipynb")


def _remove_stale_running(folder: Path) -> None:
    """Remove temporary notebooks (:func:`running_name`) of ``folder`` whose process is gone (a kill)."""
    for tmp in folder.glob(".*.running.ipynb"):
        pid = tmp.name[:-len(".running.ipynb")].rsplit(".", 1)[-1]
        if pid.isdigit() and not _pid_alive(int(pid)):
            tmp.unlink(missing_ok=True)


def _record_output_path(tmp: Path, dst: Path) -> None:
    """Write ``dst``, not the temporary file, as papermill's ``output_path`` of the executed notebook ``tmp``."""
    import nbformat

    nb = nbformat.read(str(tmp), as_version=4)
    pm = nb.metadata.get("papermill")
    if isinstance(pm, dict) and pm.get("output_path") != str(dst):
        pm["output_path"] = str(dst)
        write_text_atomic(tmp, nbformat.writes(nb))


def execute_notebook(src, dst=None, parameters: dict | None = None, kernel_name: str = "python3",
                     cwd=None, strip: bool = True, **kwargs):
    """Execute ``src`` into ``dst`` (default: in place) with papermill; strip volatile metadata.

    The kernel gets :func:`pinned_environment`; ``kwargs`` go to :func:`papermill.execute_notebook`. With
    ``strip``, embedded images that equal the ones ``dst`` held before within the figure tolerances keep
    their stored bytes (:func:`keep_unchanged_images`). The notebook is executed into a temporary file beside
    ``dst`` (:func:`running_name`) that replaces ``dst`` only when every cell ran: an exception
    (``KeyboardInterrupt`` included) or a kill leaves ``dst`` as it was, and ``dst`` is not rewritten when
    nothing in it changed. Returns the executed notebook (``nbformat.NotebookNode``).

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
    src = Path(src)
    dst = Path(dst) if dst else src
    previous = dst.read_text() if dst.is_file() else None
    for k, v in pinned_environment().items():
        os.environ.setdefault(k, v)
    kwargs.setdefault("progress_bar", False)
    kwargs.setdefault("log_output", False)
    kwargs.setdefault("request_save_on_cell_execute", False)   # written once, at the end (or on a cell's error)
    _remove_stale_running(dst.parent)
    remove_stale_kernel_dirs()
    tmp, kdir = running_name(dst), kernel_dir()
    km = kernel_manager(kernel_name)
    km.connection_file = str(kdir / "kernel.json")
    try:
        nb = run_papermill(km, str(src), str(tmp), parameters=parameters or {}, kernel_name=kernel_name,
                           cwd=str(cwd or src.parent), **kwargs)
        _record_output_path(tmp, dst)
        if strip:
            strip_file(tmp, previous=previous)
        if previous is not None and tmp.read_text() == previous:
            tmp.unlink()                    # nothing changed: dst keeps its bytes and its time
        else:
            os.replace(tmp, dst)
    finally:
        if km.has_kernel:           # papermill does not own a kernel manager it was given
            km.shutdown_kernel(now=False)
        tmp.unlink(missing_ok=True)
        shutil.rmtree(kdir, ignore_errors=True)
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
