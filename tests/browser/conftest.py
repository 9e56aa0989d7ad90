"""What every browser test needs, written once: a Chromium to drive, Playwright driving it, a JupyterLab server.

``chromium`` (session, autouse) finds the Chromium binary: ``BITLAB_CHROMIUM`` if set, else the first of
:data:`CANDIDATES` on the ``PATH`` or on disk; Playwright's own browser download is never used. When no binary
or no Playwright is found every test here is skipped, and with ``BITLAB_REQUIRE_BROWSER=1`` (CI) it is an error
instead. ``browser`` (one per test module) is that Chromium, headless, launched by Playwright. ``jupyter_lab``
starts a ``jupyter lab`` server on a free port of 127.0.0.1 with a random token, its root a temporary folder
holding COPIES of the notebooks named (the repository's files are never opened by the server), and every
Jupyter config, runtime, settings and workspace folder pointed into the same temporary folder.

The suite runs with ``--import-mode=importlib``, where a test module cannot import a helper module beside it:
shared pieces are fixtures here.
"""
from __future__ import annotations

import contextlib
import json
import os
import shutil
import socket
import subprocess
import sys
import time
import urllib.request
import uuid
from pathlib import Path

import pytest

from bitlab import paths

CANDIDATES = ("chromium-headless-shell", "chromium", "chromium-browser", "/usr/lib/chromium/chromium-headless-shell",
              "/usr/lib/chromium/chromium")
LAUNCH_ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
               "--disable-background-networking", "--disable-component-update", "--disable-sync"]
REQUIRE_ENV = "BITLAB_REQUIRE_BROWSER"


def find_browser() -> str | None:
    """The Chromium binary to drive: ``BITLAB_CHROMIUM``, else the first candidate found."""
    env = os.environ.get("BITLAB_CHROMIUM")
    if env:
        return env if Path(env).exists() else None
    for c in CANDIDATES:
        p = shutil.which(c) or (c if Path(c).is_file() and os.access(c, os.X_OK) else None)
        if p:
            return p
    return None


def what_is_missing(binary: str | None) -> str | None:
    """Why the browser tests cannot run (no binary, no Playwright), or None when they can."""
    if binary is None:
        return "no Chromium binary (install chromium-headless-shell or set BITLAB_CHROMIUM)"
    try:
        import playwright.sync_api  # noqa: F401
    except ImportError:
        return "playwright is not installed"
    return None


@pytest.fixture(scope="session", autouse=True)
def chromium() -> str:
    """The Chromium binary; every browser test is skipped without one (an error under BITLAB_REQUIRE_BROWSER=1)."""
    binary = find_browser()
    missing = what_is_missing(binary)
    if missing and os.environ.get(REQUIRE_ENV) == "1":
        pytest.fail(f"{REQUIRE_ENV}=1 but {missing}", pytrace=False)
    if missing:
        pytest.skip(missing)
    return binary


@pytest.fixture(scope="module")
def browser(chromium):
    """The system's Chromium, headless, driven by Playwright (one per test module)."""
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        b = p.chromium.launch(executable_path=chromium, args=LAUNCH_ARGS, headless=True)
        try:
            yield b
        finally:
            b.close()


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _write_settings(tmp: Path, settings: dict) -> None:
    """Lab's user settings: ``{"notebook-extension/tracker": {...}}`` -> settings/@jupyterlab/...-settings."""
    for key, values in settings.items():
        extension, plugin = key.split("/")
        folder = tmp / "settings" / "@jupyterlab" / extension
        folder.mkdir(parents=True, exist_ok=True)
        (folder / f"{plugin}.jupyterlab-settings").write_text(json.dumps(values))


def _lab_command(port: int, token: str, root: Path) -> list:
    cmd = [sys.executable, "-m", "jupyter", "lab", "--no-browser", f"--port={port}", "--ip=127.0.0.1",
           f"--ServerApp.token={token}", "--ServerApp.open_browser=False", f"--ServerApp.root_dir={root}",
           "--ServerApp.port_retries=0", "--LabApp.check_for_updates_class=jupyterlab.NeverCheckForUpdate"]
    if hasattr(os, "getuid") and os.getuid() == 0:
        cmd.append("--allow-root")
    return cmd


def _wait_for_lab(proc, base: str, token: str, log: Path, timeout_s: float = 60) -> None:
    deadline = time.monotonic() + timeout_s
    while True:
        try:
            with urllib.request.urlopen(f"{base}/api/status?token={token}", timeout=2) as r:
                if r.status == 200:
                    return
        except OSError:
            pass
        if proc.poll() is not None or time.monotonic() > deadline:
            raise RuntimeError(f"jupyter lab did not start:\n{log.read_text()[-3000:]}")
        time.sleep(0.3)


@contextlib.contextmanager
def _running_lab(tmp: Path, notebooks, settings: dict):
    root, out, conf = tmp / "root", tmp / "screenshots", tmp / "config"
    for d in (root, out, conf / "labconfig"):
        d.mkdir(parents=True)
    for name in notebooks:
        if (paths.NOTEBOOKS / name).exists():
            shutil.copy2(paths.NOTEBOOKS / name, root / name)
    # no news or update checks: nothing but the page talks to the network
    (conf / "labconfig" / "page_config.json").write_text(json.dumps(
        {"disabledExtensions": {"@jupyterlab/apputils-extension:announcements": True}}))
    _write_settings(tmp, settings)
    port, token = _free_port(), uuid.uuid4().hex
    env = dict(os.environ, JUPYTER_CONFIG_DIR=str(conf), JUPYTER_RUNTIME_DIR=str(tmp / "runtime"),
               JUPYTER_DATA_DIR=str(tmp / "data"),
               JUPYTERLAB_SETTINGS_DIR=str(tmp / "settings"), JUPYTERLAB_WORKSPACES_DIR=str(tmp / "workspaces"),
               IPYTHONDIR=str(tmp / "ipython"), MPLCONFIGDIR=str(tmp / "mpl"), OPENBLAS_NUM_THREADS="1",
               OMP_NUM_THREADS="1", MKL_NUM_THREADS="1")
    log_path = tmp / "jupyter.log"
    with open(log_path, "w") as log:
        proc = subprocess.Popen(_lab_command(port, token, root), cwd=root, env=env, stdout=log,
                                stderr=subprocess.STDOUT)
        base = f"http://127.0.0.1:{port}"
        try:
            _wait_for_lab(proc, base, token, log_path)
            yield base, token, root, out
        finally:
            proc.terminate()
            try:
                proc.wait(15)
            except subprocess.TimeoutExpired:
                proc.kill()


@pytest.fixture(scope="session")
def jupyter_lab(chromium):
    """Start JupyterLab: ``with jupyter_lab(tmp, notebooks, settings) as (base_url, token, root, screenshots):``.

    ``tmp`` is an empty temporary folder; ``notebooks`` the file names in notebooks/ to copy into the server's
    root (those that exist); ``settings`` Lab user settings by ``"extension/plugin"``, e.g.
    ``{"notebook-extension/tracker": {"windowingMode": "none"}}``. The server stops when the block ends."""
    return _running_lab
