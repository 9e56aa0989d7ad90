"""The on-disk store of a sweep: run folders, provenance records with checksums, the folder lock, the table.

A sweep folder ``OUT/<name>/`` holds one folder per run and the sweep's table::

    OUT/<name>/.sweep.lock             flock()ed by the sweep using the folder; holds its PID
    OUT/<name>/<run-slug>/provenance.json
    OUT/<name>/<run-slug>/<result files>
    OUT/<name>/sweep.csv               this grid's runs only (and sweep.parquet with pyarrow)
    OUT/<name>/.partial/new/<run-slug>/  where a run writes while it runs (its staging folder)
    OUT/<name>/.partial/old/<run-slug>/  a run's earlier folder for the instant of the swap

A run is written into its staging folder and moved into place only once its record is complete and
checksummed (:func:`commit_run`: two renames); until then the earlier folder, record and files stay as
they were, so a redo that is interrupted or killed loses nothing (:func:`recover_staging` undoes a swap
cut between its two renames and removes what an interrupted sweep left in ``.partial``), and a redo that
fails where the earlier run succeeded is discarded (:mod:`bitlab.runs.engine` never commits it).

``provenance.json`` records the run's parameters, status, error, times, the bitlab version and git
revision that made it, and the SHA-256 of every file the run produced (``files``). A finished run
is reused only when its record parses, its parameters are the run's, the rerun policy allows it and
every file still has its checksum; otherwise it is redone, with the reason reported.
"""
from __future__ import annotations

import contextlib
import errno
import fcntl
import hashlib
import json
import os
import shutil
from pathlib import Path

import pandas as pd

from .. import provenance
from .records import result_fields

__all__ = ["PROVENANCE_FILE", "LOCK_FILE", "RERUN_POLICIES", "FolderLocked", "sha256_file", "check_out_dir",
           "lock_folder", "read_record", "write_record", "assess", "read_results", "clean_temporaries",
           "foreign_problems", "write_table", "missing_ancestors", "remove_empty", "STAGING_DIR", "stage_name",
           "verified_record", "commit_run", "discard_stage", "recover_staging"]

PROVENANCE_FILE = "provenance.json"
LOCK_FILE = ".sweep.lock"
#: ``never``: reuse every verified run; ``failed``: redo failed runs; ``stale``: also redo runs made by
#: another bitlab version or git revision; ``all``: redo every run.
RERUN_POLICIES = ("never", "failed", "stale", "all")
#: Folder of a sweep folder where runs are staged (``new/<run>``) and swapped (``old/<run>``).
STAGING_DIR = ".partial"


class FolderLocked(ValueError):
    """Another sweep holds the output folder's lock."""


def sha256_file(path) -> str:
    """Hex SHA-256 of the file at ``path``.

    Parameters
    ----------
    path : str or pathlib.Path
        The file to hash.
    """
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def check_out_dir(folder, argument: str = "--out") -> Path:
    """Refuse, before anything is created, an output folder that is a file or cannot be written.

    Parameters
    ----------
    folder : path-like
        The folder (it may not exist yet; its nearest existing ancestor must then be writable).
    argument : str
        How the caller named the folder, for the message.

    Raises
    ------
    ValueError
        Naming ``argument`` and the path.
    """
    folder = Path(folder).expanduser().absolute()
    probe = folder
    while not probe.exists():
        if probe.is_symlink() or probe.parent == probe:
            raise ValueError(f"{argument} {folder}: {probe} cannot be created")
        probe = probe.parent
    if not probe.is_dir():
        raise ValueError(f"{argument} {folder}: {probe} is a file, not a folder; give a folder")
    if not os.access(probe, os.W_OK | os.X_OK):
        raise ValueError(f"{argument} {folder}: the folder {probe} is not writable")
    return folder


def missing_ancestors(folder) -> list:
    """The folders of ``folder``'s path that do not exist yet, deepest first (for :func:`remove_empty`).

    Parameters
    ----------
    folder : str or pathlib.Path
        A folder about to be created.
    """
    folder, out = Path(folder).absolute(), []
    while not folder.exists() and folder.parent != folder:
        out.append(folder)
        folder = folder.parent
    return out


def remove_empty(folders) -> None:
    """Remove ``folders`` (deepest first) that hold nothing but a lock file: undo a refused sweep's mkdir.

    Parameters
    ----------
    folders : list of pathlib.Path
        Folders created by the sweep (:func:`missing_ancestors`), deepest first.
    """
    for folder in folders:
        try:
            (Path(folder) / LOCK_FILE).unlink(missing_ok=True)
            Path(folder).rmdir()
        except OSError:
            return


@contextlib.contextmanager
def lock_folder(folder, argument: str = "--out"):
    """Hold an exclusive ``flock`` on ``folder/.sweep.lock`` (the folder is created).

    Parameters
    ----------
    folder : str or path
        The sweep folder (created if missing).
    argument : str, default "--out"
        Name of the command-line argument, used in the messages.

    Yields
    ------
    pathlib.Path
        ``folder``, locked until the ``with`` block ends.

    Raises
    ------
    FolderLocked
        When another process holds it; the message names the folder and the holder's PID.
    ValueError
        When the folder cannot be created or written (``argument`` and the OS error named).
    """
    folder = Path(folder)
    try:
        folder.mkdir(parents=True, exist_ok=True)
        fd = os.open(folder / LOCK_FILE, os.O_RDWR | os.O_CREAT | os.O_CLOEXEC, 0o644)
    except OSError as exc:
        raise ValueError(f"{argument} {folder}: cannot write there ({exc.strerror})") from None
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError as exc:
            if exc.errno not in (errno.EWOULDBLOCK, errno.EAGAIN, errno.EACCES):
                raise
            holder = os.pread(fd, 64, 0).decode(errors="replace").strip() or "unknown"
            raise FolderLocked(f"{argument} {folder} is in use by another sweep (PID {holder}); wait for it to "
                               "finish or give another --out") from None
        os.ftruncate(fd, 0)
        os.pwrite(fd, f"{os.getpid()}\n".encode(), 0)
        yield folder
    finally:
        os.close(fd)                      # releases the lock (forked workers hold it until they exit)


def read_record(run_dir):
    """``(record, problem)``: the run's provenance record, or None and why it could not be read.

    Parameters
    ----------
    run_dir : str or pathlib.Path
        The run's folder.
    """
    f = Path(run_dir) / PROVENANCE_FILE
    if not f.exists():
        return None, None
    try:
        rec = json.loads(f.read_text())
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        return None, f"{f} is not a readable record ({type(exc).__name__}: {exc})"
    if not isinstance(rec, dict) or "status" not in rec:
        return None, f"{f} is not a run record (no 'status')"
    return rec, None


def write_record(run_dir, record: dict, files=()) -> dict:
    """Checksum ``files`` (names in ``run_dir``), add them as ``record["files"]``, write atomically.

    Parameters
    ----------
    run_dir : str or path
        The run's folder.
    record : dict
        The provenance record (copied, not changed).
    files : iterable of str, default ()
        File names in ``run_dir`` to checksum (SHA-256); missing ones are skipped.
    """
    run_dir = Path(run_dir)
    record = dict(record, files={n: sha256_file(run_dir / n) for n in files if (run_dir / n).is_file()})
    provenance.write_json_atomic(run_dir / PROVENANCE_FILE, record)
    return record


def _canonical(params: dict):
    return json.loads(json.dumps(params, default=float))


def verified_record(run_dir, params: dict):
    """``(record, problem)``: the run's record if it parses, has ``params`` and every file has its checksum.

    Parameters
    ----------
    run_dir : path-like
        The run's folder.
    params : dict
        The run's parameters (must equal the recorded ones).

    Returns
    -------
    (record or None, str or None)
        The verified record, or None and what is wrong (None too for a run never started).
    """
    rec, problem = read_record(run_dir)
    if problem:
        return None, problem
    if rec is None:
        return None, ("an earlier attempt did not finish" if Path(run_dir).exists() else None)
    if _canonical(params) != rec.get("parameters"):
        return None, f"the folder held a run with other parameters {rec.get('parameters')}"
    files = rec.get("files")
    if not isinstance(files, dict):
        return None, "the record has no checksums (made by an older bitlab)"
    for name, digest in files.items():
        f = Path(run_dir) / name
        if not f.is_file():
            return None, f"result file {name} is missing"
        if sha256_file(f) != digest:
            return None, f"result file {name} was changed or truncated (SHA-256 differs from the record)"
    return rec, None


def assess(run_dir, params: dict, policy: str, stamp: dict):
    """Whether a run can be reused.

    Parameters
    ----------
    run_dir : path-like
        The run's folder.
    params : dict
        The run's parameters (must equal the recorded ones).
    policy : {"never", "failed", "stale", "all"}
        The rerun policy (:data:`RERUN_POLICIES`).
    stamp : dict
        :func:`bitlab.provenance.stamp` of this sweep (``bitlab_version``, ``git_revision``).

    Returns
    -------
    (record or None, note or None)
        The record to reuse, or None and a note saying why the run is (re)done; the note is None
        for a run never started.
    """
    rec, problem = verified_record(run_dir, params)
    if rec is None:
        return None, (f"redone: {problem}" if problem else None)
    if policy == "all":
        return None, "redone: --rerun all"
    if rec["status"] != "ok" and policy != "never":
        return None, None
    if policy == "stale":
        for key in ("bitlab_version", "git_revision"):
            if rec.get(key) != stamp.get(key):
                return None, f"redone: stale, made by {key} {rec.get(key)} (now {stamp.get(key)})"
    return rec, None


def stage_name(name: str) -> str:
    """The staging folder of run ``name``, relative to the sweep folder, where the run writes while it runs.

    Parameters
    ----------
    name : str
        The run's folder name (its parameter slug).

    Returns
    -------
    str
        ``.partial/new/<name>``.
    """
    return f"{STAGING_DIR}/new/{name}"


def discard_stage(sweep_dir, name: str) -> None:
    """Remove run ``name``'s staging folder (a redo that did not finish; the earlier folder is untouched).

    Parameters
    ----------
    sweep_dir : str or path
        The sweep folder.
    name : str
        The run's folder name.
    """
    shutil.rmtree(Path(sweep_dir) / stage_name(name), ignore_errors=True)


def commit_run(sweep_dir, name: str, record: dict, files=()) -> dict:
    """Write ``record`` into run ``name``'s staging folder, then swap the folder into ``sweep_dir/name``.

    The earlier run folder is renamed to ``.partial/old/<name>``, the staging folder to ``<name>``, and the
    earlier folder removed: a kill between the two renames leaves the earlier folder for
    :func:`recover_staging` to put back, never a folder with a half-written record.

    Parameters
    ----------
    sweep_dir : str or path
        The sweep folder.
    name : str
        The run's folder name.
    record : dict
        Its provenance record (``files`` are checksummed in the staging folder, see :func:`write_record`).
    files : iterable of str
        Names of the run's result files in the staging folder.
    """
    sweep_dir = Path(sweep_dir)
    stage, final, old = sweep_dir / stage_name(name), sweep_dir / name, sweep_dir / STAGING_DIR / "old" / name
    stage.mkdir(parents=True, exist_ok=True)
    clean_temporaries(stage)
    record = write_record(stage, record, files)
    shutil.rmtree(old, ignore_errors=True)
    if final.exists():
        old.parent.mkdir(parents=True, exist_ok=True)
        os.rename(final, old)
    os.rename(stage, final)
    shutil.rmtree(old, ignore_errors=True)
    return record


def recover_staging(sweep_dir) -> None:
    """Put back run folders a swap was cut from (``.partial/old/<run>`` without ``<run>``); remove ``.partial``.

    Parameters
    ----------
    sweep_dir : str or path
        The sweep folder (locked by the caller: no run of it is in flight).
    """
    sweep_dir = Path(sweep_dir)
    old = sweep_dir / STAGING_DIR / "old"
    if old.is_dir():
        for folder in old.iterdir():
            if folder.is_dir() and not (sweep_dir / folder.name).exists():
                os.rename(folder, sweep_dir / folder.name)
    shutil.rmtree(sweep_dir / STAGING_DIR, ignore_errors=True)


def read_results(run_dir, record: dict) -> dict:
    """The flat result fields of a run: :func:`bitlab.runs.records.result_fields` of every JSON result file
    (checksummed) merged; a file that cannot be read as one is left out.

    Parameters
    ----------
    run_dir : str or path
        The run's folder.
    record : dict or None
        Its provenance record; the JSON files under ``record["files"]`` are read.
    """
    out = {}
    for name in (record or {}).get("files", {}):
        if name.endswith(".json"):
            try:
                out.update(result_fields(Path(run_dir) / name))
            except (OSError, ValueError):               # json.JSONDecodeError is a ValueError
                continue
    return out


def clean_temporaries(run_dir) -> None:
    """Remove the temporary notebooks (``.*.running.ipynb``) a killed run left in ``run_dir``.

    Parameters
    ----------
    run_dir : str or pathlib.Path
        The run's folder.
    """
    run_dir = Path(run_dir)
    if run_dir.is_dir():
        for tmp in run_dir.glob(".*.running.ipynb"):
            tmp.unlink(missing_ok=True)


def foreign_problems(sweep_dir, grid_runs) -> list:
    """Messages about unreadable records of run folders of ``sweep_dir`` that are not in ``grid_runs``.

    Parameters
    ----------
    sweep_dir : str or path
        The sweep folder.
    grid_runs : container of str
        Run-folder names of the current grid (these are skipped).
    """
    out = []
    for prov in sorted(Path(sweep_dir).glob(f"*/{PROVENANCE_FILE}")):
        if prov.parent.name not in grid_runs and not prov.parent.name.startswith("."):
            rec, problem = read_record(prov.parent)
            if problem:
                out.append(f"ignored (not in this grid): {problem}")
    return out


def write_table(df: pd.DataFrame, sweep_dir) -> list:
    """Write ``sweep.csv`` (and ``sweep.parquet`` when pyarrow is installed) atomically.

    Parameters
    ----------
    df : pandas.DataFrame
        The sweep's table.
    sweep_dir : str or path
        The sweep folder.
    """
    sweep_dir = Path(sweep_dir)
    written = [provenance.write_text_atomic(sweep_dir / "sweep.csv", df.to_csv(index=False))]
    try:
        import pyarrow  # noqa: F401
    except ImportError:
        return written
    tmp = sweep_dir / f".sweep.parquet.{os.getpid()}.tmp"
    try:
        df.to_parquet(tmp, index=False)
        os.replace(tmp, sweep_dir / "sweep.parquet")
    finally:
        tmp.unlink(missing_ok=True)
    written.append(sweep_dir / "sweep.parquet")
    return written
