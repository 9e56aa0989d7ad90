"""JupyterLab leaves the tree alone (issue "Green and clean on any machine"): opening a notebook, letting
its kernel start and closing it again must not rewrite the file.

A ``jupyter lab`` server runs as in tests/browser/conftest.py (127.0.0.1, random token, isolated config,
runtime, settings and workspace folders) over COPIES of every notebook, with the autosave interval cut to
one second, so that anything Lab changes on opening (a kernelspec or ``language_info`` that differs from
what the kernel reports, a format it normalises) would be written within the test. The notebooks are opened
in headless Chromium without running a cell, five tabs at a time; once their kernels are idle the test waits
past the autosave interval, checks no tab is marked dirty, closes them (which shuts their kernels down) and
finally compares the bytes and modification times of every copy with the originals (an unchanged mtime: Lab did not even
write the same bytes back) and checks that no other file appeared. Lab does write one thing on opening: a
first checkpoint, ``.ipynb_checkpoints/NAME-checkpoint.ipynb``, a copy of the file, which git ignores; the
test checks that it is a byte copy and that ``.gitignore`` covers it.

A notebook whose stored ``kernelspec`` or ``language_info`` differs from what the kernel reports IS rewritten
by Lab (seen: a ``language_info.version`` of 3.11.6 under a 3.11.7 kernel, a display name "Python 3
(ipykernel)" under the "Python 3" spec of ``make install``) at the first autosave, after which the tab no
longer shows as dirty: the file comparison, not the dirty mark, is what catches it. tests/test_notebook_metadata.py
checks the same agreement without a browser.

Skipped when Playwright or a Chromium binary is missing (set ``BITLAB_CHROMIUM`` to the binary, or install
``chromium-headless-shell``); with ``BITLAB_REQUIRE_BROWSER=1`` (CI) a missing browser fails instead
(tests/browser/conftest.py, which also launches the browser and starts the Lab server).
"""
from __future__ import annotations

import hashlib
import json
import re
import time
import urllib.error
import urllib.request
from pathlib import Path

import pytest

from bitlab import paths

SUMMARY = "00-summary.ipynb"
AUTOSAVE_S = 1
NOTEBOOKS = sorted(p.name for p in paths.NOTEBOOKS.glob("*.ipynb"))
pytestmark = pytest.mark.browser


CHECKPOINTS = ".ipynb_checkpoints"


def _tree(root: Path) -> dict:
    """Every file under ``root`` (hidden ones too, checkpoints aside) with the SHA-256 of its bytes and its mtime."""
    return {p.relative_to(root).as_posix(): (hashlib.sha256(p.read_bytes()).hexdigest(), p.stat().st_mtime_ns)
            for p in sorted(root.rglob("*")) if p.is_file() and CHECKPOINTS not in p.relative_to(root).parts}


@pytest.fixture(scope="module")
def lab(tmp_path_factory, jupyter_lab):
    """A running JupyterLab over copies of every notebook: yields (base URL, token, root folder, output folder)."""
    settings = {"docmanager-extension/plugin": {"autosave": True, "autosaveInterval": AUTOSAVE_S},
                # closing a notebook shuts its kernel down: one kernel at a time
                "notebook-extension/tracker": {"kernelShutdown": True}}
    with jupyter_lab(tmp_path_factory.mktemp("lab_clean"), NOTEBOOKS, settings) as server:
        yield server


def _kernels(lab) -> list:
    """The server's kernels (REST ``/api/kernels``), asked again on a server error.

    While several kernels start at once the server can answer 500 for a moment (seen in CI, a kernel's model
    read mid-start); the list is only how the test waits, so up to five tries a second apart, then the error."""
    base, token = lab[0], lab[1]
    for attempt in range(5):
        try:
            with urllib.request.urlopen(f"{base}/api/kernels?token={token}", timeout=10) as r:
                return json.loads(r.read())
        except urllib.error.HTTPError as err:
            if err.code < 500 or attempt == 4:
                raise
            time.sleep(1.0)


def _wait_idle_kernel(lab, timeout=90):
    """Wait until the server has exactly one kernel and it is idle (the REST view of the status bar's "Idle")."""
    deadline = time.monotonic() + timeout
    while True:
        ks = _kernels(lab)
        if len(ks) == 1 and ks[0].get("execution_state") == "idle":
            return
        assert time.monotonic() < deadline, f"no idle kernel: {ks}"
        time.sleep(0.3)


def _check_and_close(page, lab, name) -> dict:
    """With ``name`` open in ``page``: wait for its idle kernel and past the autosave interval, close its tab.

    Returns what Lab showed: the kernel's name in the status bar and whether the tab was marked dirty."""
    out = lab[3]
    page.locator(".jp-NotebookPanel:not(.lm-mod-hidden) .jp-Notebook .jp-Cell").first.wait_for()
    status = page.locator(".jp-StatusBar-TextItem", has_text=re.compile(r"\|\s*Idle")).first
    status.wait_for(timeout=90_000)
    _wait_idle_kernel(lab)
    kernel = status.inner_text().split("|")[0].strip()
    time.sleep(2 * AUTOSAVE_S)             # an autosave, if Lab changed anything, has happened by now
    tab = page.locator(".lm-DockPanel-tabBar .lm-TabBar-tab", has_text=name).first
    dirty = "jp-mod-dirty" in (tab.get_attribute("class") or "")
    if dirty:
        page.screenshot(path=str(out / f"dirty-{Path(name).stem}.png"))
    tab.locator(".lm-TabBar-tabCloseIcon").click()
    tab.wait_for(state="detached", timeout=30_000)
    deadline = time.monotonic() + 30
    while _kernels(lab) and time.monotonic() < deadline:     # closing shuts the kernel down
        time.sleep(0.2)
    return {"kernel": kernel, "dirty": dirty}


def _new_page(browser):
    page = browser.new_page(viewport={"width": 1400, "height": 1000})
    page.set_default_timeout(60_000)
    return page


def _assert_untouched(lab, before: dict, seen: dict):
    root = lab[2]
    time.sleep(AUTOSAVE_S + 0.5)
    after = _tree(root)
    changed = sorted(k for k in set(before) | set(after) if before.get(k) != after.get(k))
    assert changed == [], f"Lab wrote {changed} (tab dirty: {[n for n, s in seen.items() if s['dirty']]})"
    assert [n for n, s in seen.items() if s["dirty"]] == []
    assert {s["kernel"] for s in seen.values()} == {"Python 3"}
    for name in seen:                  # and the copies are the committed files
        assert (root / name).read_bytes() == (paths.NOTEBOOKS / name).read_bytes()
    # the one file Lab writes on opening: a first checkpoint, a byte copy, ignored by git
    for cp in (root / CHECKPOINTS).glob("*"):
        assert cp.name.endswith("-checkpoint.ipynb"), cp.name
        assert cp.read_bytes() == (root / cp.name.replace("-checkpoint.ipynb", ".ipynb")).read_bytes(), cp.name
    assert f"{CHECKPOINTS}/" in (paths.ROOT / ".gitignore").read_text().splitlines()
    assert _kernels(lab) == []


def test_opening_and_closing_the_summary_leaves_it_unchanged(browser, lab):
    """The summary as ``make lab`` opens it: by its URL."""
    base, token = lab[0], lab[1]
    before = _tree(lab[2])
    page = _new_page(browser)
    try:
        page.goto(f"{base}/lab/tree/{SUMMARY}?token={token}&reset")
        seen = {SUMMARY: _check_and_close(page, lab, SUMMARY)}
    finally:
        page.close()
    _assert_untouched(lab, before, seen)


def _open_check_and_close(page, lab, names) -> dict:
    """Open ``names`` from Lab's file browser, each in its own tab, let all their kernels start, wait past the
    autosave interval once, read each tab's kernel name and dirty mark, and close them all.

    A batch shares one wait for the kernels and one for the autosave (one notebook at a time spent 2 s of
    every 4.5 s asleep). Returns {name: what Lab showed} as :func:`_check_and_close` does."""
    out, seen = lab[3], {}
    for name in names:
        page.locator(".jp-DirListing-item .jp-DirListing-itemText", has_text=re.compile(rf"^{re.escape(name)}$")
                     ).first.dblclick()
        page.locator(".lm-DockPanel-tabBar .lm-TabBar-tab.lm-mod-current", has_text=name).wait_for()
        page.locator(".jp-NotebookPanel:not(.lm-mod-hidden) .jp-Notebook .jp-Cell").first.wait_for()
    deadline = time.monotonic() + 120
    while True:                        # every tab's kernel started and idle (the REST view of "Idle")
        ks = _kernels(lab)
        if len(ks) == len(names) and all(k.get("execution_state") == "idle" for k in ks):
            break
        assert time.monotonic() < deadline, f"not {len(names)} idle kernels: {ks}"
        time.sleep(0.3)
    time.sleep(2 * AUTOSAVE_S)         # an autosave, if Lab changed anything in any tab, has happened by now
    for name in names:
        tab = page.locator(".lm-DockPanel-tabBar .lm-TabBar-tab", has_text=name).first
        tab.click()
        page.locator(".lm-DockPanel-tabBar .lm-TabBar-tab.lm-mod-current", has_text=name).wait_for()
        status = page.locator(".jp-StatusBar-TextItem", has_text=re.compile(r"\|\s*Idle")).first
        status.wait_for(timeout=90_000)
        dirty = "jp-mod-dirty" in (tab.get_attribute("class") or "")
        if dirty:
            page.screenshot(path=str(out / f"dirty-{Path(name).stem}.png"))
        seen[name] = {"kernel": status.inner_text().split("|")[0].strip(), "dirty": dirty}
    for name in names:
        tab = page.locator(".lm-DockPanel-tabBar .lm-TabBar-tab", has_text=name).first
        tab.locator(".lm-TabBar-tabCloseIcon").click()
        tab.wait_for(state="detached", timeout=30_000)
    deadline = time.monotonic() + 30
    while _kernels(lab) and time.monotonic() < deadline:     # closing shuts the kernels down
        time.sleep(0.2)
    return seen


BATCH = 5      # notebooks open at once: five kernels start together on the two cores


def test_opening_and_closing_every_notebook_leaves_them_unchanged(browser, lab):
    """Every other notebook, opened from Lab's file browser in one page, five at a time."""
    base, token = lab[0], lab[1]
    before = _tree(lab[2])
    page = _new_page(browser)
    seen = {}
    others = [n for n in NOTEBOOKS if n != SUMMARY]
    try:
        page.goto(f"{base}/lab?token={token}&reset")
        for i in range(0, len(others), BATCH):
            seen.update(_open_check_and_close(page, lab, others[i:i + BATCH]))
    finally:
        page.close()
    assert len(seen) == len(NOTEBOOKS) - 1
    _assert_untouched(lab, before, seen)
