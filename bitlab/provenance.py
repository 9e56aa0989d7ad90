"""Provenance of a result: bitlab version, git revision, package versions, and atomic writes."""
from __future__ import annotations

import json
import os
import subprocess
import tempfile
from importlib import metadata
from pathlib import Path

from . import paths
from .version import __version__

__all__ = ["BLAS_THREAD_VARIABLES", "PACKAGES", "REVISION_VARIABLE", "git_revision", "package_versions",
           "pin_blas_threads", "run_info", "stamp", "write_bytes_atomic", "write_if_changed", "write_json_atomic",
           "write_text_atomic"]

PACKAGES = ("numpy", "scipy", "pandas", "matplotlib", "papermill", "nbval")
#: Environment variables that set the BLAS thread count of a process and the kernels it starts.
BLAS_THREAD_VARIABLES = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")


def pin_blas_threads() -> None:
    """One BLAS thread for the kernels we start, unless the caller set a count (environment.md)."""
    for var in BLAS_THREAD_VARIABLES:
        os.environ.setdefault(var, "1")


#: Environment variable through which a caller fixes the revision for everything it starts (``bitlab
#: reproduce`` sets it before writing any file, so later notebooks do not record a ``-dirty`` tree that
#: earlier notebooks of the same run made dirty).
REVISION_VARIABLE = "BITLAB_GIT_REVISION"


def git_revision() -> str:
    """The repository's HEAD commit (with ``-dirty`` if the tree has changes), or ``"unknown"``.

    If the environment variable ``BITLAB_GIT_REVISION`` is set, its value is returned instead.
    """
    if os.environ.get(REVISION_VARIABLE):
        return os.environ[REVISION_VARIABLE]
    try:
        rev = subprocess.run(["git", "rev-parse", "HEAD"], cwd=paths.ROOT, capture_output=True, text=True,
                             timeout=10).stdout.strip()
        if not rev:
            return "unknown"
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"], cwd=paths.ROOT,
                               capture_output=True, text=True, timeout=10).stdout.strip()
        return rev + ("-dirty" if dirty else "")
    except (OSError, subprocess.SubprocessError):
        return "unknown"


def package_versions() -> dict:
    """Installed versions of the packages a result depends on ({name: version or None})."""
    out = {}
    for name in PACKAGES:
        try:
            out[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            out[name] = None
    return out


def stamp() -> dict:
    """What produced a result: bitlab version, git revision and package versions."""
    return {"bitlab_version": __version__, "git_revision": git_revision(), "packages": package_versions()}


def run_info(start: float | None = None) -> dict:
    """Where and how a run happened: start time (UTC, ISO 8601), duration (s), host, Python, BLAS settings.

    ``start`` is a :func:`time.time` stamp taken when the run began (the duration is measured to now).

    Parameters
    ----------
    start : float, optional
        :func:`time.time` when the run began (default: now, a duration of zero).
    """
    import datetime
    import platform
    import sys
    import time

    now = time.time()
    start = now if start is None else float(start)
    blas = {v: os.environ.get(v) for v in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")}
    try:
        import numpy as np
        cfg = np.show_config(mode="dicts")
        blas["numpy_blas"] = (cfg.get("Build Dependencies", {}).get("blas", {}) or {}).get("name")
    except Exception:  # pragma: no cover - numpy without show_config dicts
        blas["numpy_blas"] = None
    return {"start_time": datetime.datetime.fromtimestamp(start, datetime.timezone.utc).isoformat(timespec="seconds"),
            "duration_s": round(now - start, 3), "host": platform.node(), "python": sys.version.split()[0],
            "platform": platform.platform(), "blas": blas}


def write_bytes_atomic(path, data: bytes) -> Path:
    """Write ``data`` to ``path`` through a temporary file in the same folder and a rename.

    Parameters
    ----------
    path : str or Path
        The file written.
    data : bytes
        Its content.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
    return path


def write_text_atomic(path, text: str) -> Path:
    """Write ``text`` to ``path`` through a temporary file in the same folder and a rename.

    Parameters
    ----------
    path : str or Path
        The file written.
    text : str
        Its content.
    """
    return write_bytes_atomic(path, text.encode())


def write_if_changed(path, content, same=None) -> bool:
    """Write ``content`` (str or bytes) to ``path`` atomically unless the file already holds it; return whether
    it was written.

    The rule every stored figure and table follows, so a re-run leaves ``git status`` clean unless a result
    changed: an existing file is left untouched (bytes and modification time) when its content equals
    ``content`` byte for byte, or when ``same(old, new)`` says the two are equal at the stated precision of
    what they hold (``old`` and ``new`` of the type of ``content``). Otherwise it is replaced.

    Parameters
    ----------
    path : str or Path
        The file.
    content : str or bytes
        Its new content.
    same : callable or None
        ``same(old, new) -> bool``, the writer's own tolerance rule; None means byte equality only.
    """
    path = Path(path)
    data = content.encode() if isinstance(content, str) else bytes(content)
    if path.is_file():
        old = path.read_bytes()
        if old == data:
            return False
        if same is not None:
            try:
                old_c = old.decode() if isinstance(content, str) else old
                if same(old_c, content):
                    return False
            except (UnicodeDecodeError, ValueError):
                pass        # an unreadable old file is replaced
    write_bytes_atomic(path, data)
    return True


def write_json_atomic(path, data) -> Path:
    """Write ``data`` as indented JSON to ``path`` atomically (:func:`write_text_atomic`); NumPy numbers as floats.

    Parameters
    ----------
    path : str or Path
        The file written.
    data : object
        JSON-serialisable content (NumPy numbers allowed).
    """
    return write_text_atomic(path, json.dumps(data, indent=1, sort_keys=False, default=float) + "\n")
