"""JupyterLab in a real browser (issue 13): the design explorer of notebook 12, driven in headless Chromium.

A ``jupyter lab`` server is started on a free port of 127.0.0.1 with a random token, its root a temporary
folder holding COPIES of the notebooks (the repository's files are never opened by the server), and every
Jupyter config, runtime, settings and workspace folder pointed into the same temporary folder. Playwright
drives the system's Chromium (Playwright's own browser download is not used): run all cells, move the speed
slider, type a row and a refused damping ratio, and check the numbers the page shows against bitlab computed
here, independently. The summary notebook (00), if present, must render without error outputs. Screenshots
go to the test's temporary folder (``--basetemp`` keeps them).

Skipped when Playwright or a Chromium binary is missing (set ``BITLAB_CHROMIUM`` to the binary, or install
``chromium-headless-shell``); with ``BITLAB_REQUIRE_BROWSER=1`` (CI) a missing browser fails instead
(tests/browser/conftest.py, which also launches the browser and starts the Lab server).
"""
from __future__ import annotations

import json
import re
import time

import pytest

import bitlab
from bitlab.thesis import chapter6

EXPLORER = "12-design-explorer.ipynb"
SUMMARY = "00-summary.ipynb"
pytestmark = pytest.mark.browser


@pytest.fixture(scope="module")
def lab(tmp_path_factory, jupyter_lab):
    """A running JupyterLab over copies of the notebooks: yields (base URL, token, root folder, output folder)."""
    # every cell in the page (no virtual scrolling), so the test can find the widgets wherever they are
    settings = {"notebook-extension/tracker": {"windowingMode": "none"}}
    with jupyter_lab(tmp_path_factory.mktemp("lab"), (EXPLORER, SUMMARY), settings) as server:
        yield server


def _open(browser, lab, name):
    base, token, _, _ = lab
    page = browser.new_page(viewport={"width": 1400, "height": 1000})
    page.set_default_timeout(60_000)
    page.goto(f"{base}/lab/tree/{name}?token={token}&reset")
    page.locator(".jp-Notebook .jp-Cell").first.wait_for()
    # the kernel is up when the status bar says so; before that "Run All Cells" does nothing
    page.locator(".jp-StatusBar-TextItem", has_text=re.compile(r"\|\s*Idle")).first.wait_for(timeout=90_000)
    return page


def _number(page, cls):
    el = page.locator(f".bitlab-row-summary .bitlab-{cls}").last
    return float(el.get_attribute("data-value")), el.inner_text()


def _wait_summary(page, text):
    page.locator(".bitlab-row-summary").last.filter(has_text=text).wait_for()


def test_explorer_in_jupyterlab(browser, lab, thesis):
    out = lab[3]
    page = _open(browser, lab, EXPLORER)
    try:
        _drive_explorer(page, out, thesis)
    except Exception:
        page.screenshot(path=str(out / "failure.png"))
        raise
    finally:
        page.close()


def _drive_explorer(page, out, thesis):
    page.locator(".lm-MenuBar-itemLabel", has_text="Run").first.click()
    page.locator(".lm-Menu-itemLabel", has_text=re.compile(r"^Run All Cells$")).click()
    summary = page.locator(".bitlab-row-summary .bitlab-energy").last
    summary.wait_for(timeout=90_000)
    widget = page.locator(".bitlab-row-summary").last.locator("xpath=ancestor::div[contains(@class,'widget-vbox')][1]")
    widget.scroll_into_view_if_needed()
    page.screenshot(path=str(out / "01-lab-explorer-initial.png"))

    # initial state: the thesis's Table 6-9 row, axial, 20 inserts, 150 rpm
    case = next(c for c in chapter6.cases() if (c.motion, c.n_inserts, c.pattern) == ("axial", 20, "150"))
    row = chapter6.thesis_pattern(case)
    e, e_text = _number(page, "energy")
    assert e == bitlab.energy_rms(thesis, "axial", row, 150.0) and e_text == f"{e:.6g}"

    # move the speed slider: drag its handle to the right, then three arrow-key steps
    handle = page.locator(".bitlab-input-rpm .noUi-handle").last
    box = handle.bounding_box()
    page.mouse.move(box["x"] + box["width"] / 2, box["y"] + box["height"] / 2)
    page.mouse.down()
    page.mouse.move(box["x"] + box["width"] / 2 + 40, box["y"] + box["height"] / 2, steps=5)
    page.mouse.up()
    handle.focus()
    for _ in range(3):
        page.keyboard.press("ArrowRight")
    readout = page.locator(".bitlab-readout-rpm input").last      # the number box beside the slider
    # The box and then the summary follow the slider once the kernel has redrawn; each of the four moves may
    # redraw, so wait until the box has held one speed for a second and the summary shows it, then read the
    # speed and the energy from ONE snapshot of the summary (reading them apart can mix two redraws).
    deadline, last, since = time.monotonic() + 60, None, time.monotonic()
    while True:
        rpm = float(readout.input_value())
        if rpm != last:
            last, since = rpm, time.monotonic()
        snapshot = page.locator(".bitlab-row-summary").last.inner_html()
        shown = re.search(r", ([0-9.]+) rpm,", snapshot)
        if rpm != 150.0 and time.monotonic() - since > 1.0 and shown and float(shown.group(1)) == rpm:
            break
        assert time.monotonic() < deadline, f"the box ({rpm:g} rpm) or the summary did not follow the slider"
        time.sleep(0.2)
    e = float(re.search(r'class="bitlab-energy" data-value="([^"]+)"', snapshot).group(1))
    assert e == bitlab.energy_rms(thesis, "axial", row, rpm)

    # a speed typed beyond the slider is refused beside it (a slider's own readout would clamp it to 300)
    readout.fill("500")
    readout.press("Enter")
    err = page.locator(".bitlab-error-rpm").last.filter(has_text="outside the slider's range")
    err.wait_for()
    assert err.inner_text().strip().startswith("rpm = 500 is outside the slider's range; allowed: 10 to 300")
    readout.fill(f"{rpm:g}")
    readout.press("Enter")
    page.locator(".bitlab-row-summary .bitlab-energy").last.wait_for()
    assert _number(page, "energy")[0] == e

    # type a row of six inserts
    angles = [0.0, 30.0, 75.0, 130.0, 200.0, 290.0]
    box = page.locator(".bitlab-input-angles_deg input").last
    box.fill(", ".join(f"{a:g}" for a in angles))
    box.press("Enter")
    _wait_summary(page, "6 inserts")
    e, e_text = _number(page, "energy")
    e0 = bitlab.energy_rms(thesis, "axial", bitlab.even_row(6), rpm)
    red, red_text = _number(page, "reduction")
    assert e == bitlab.energy_rms(thesis, "axial", angles, rpm) and e_text == f"{e:.6g}"
    assert red == pytest.approx(100 * (1 - e / e0), rel=1e-12) and red_text == f"{100 * (1 - e / e0):.2f}"
    assert float(_number(page, "even-energy")[0]) == e0
    widget.scroll_into_view_if_needed()
    page.screenshot(path=str(out / "02-lab-explorer-typed-row.png"))
    widget.screenshot(path=str(out / "03-explorer-widget.png"))

    # a refused value: bitlab's message beside the widget, and the kernel still answers
    damping = page.locator(".bitlab-input-damping_ratio input").last
    damping.fill("1.5")
    damping.press("Enter")
    err = page.locator(".bitlab-error-damping_ratio").last.filter(has_text="damping_ratio")
    err.wait_for()
    with pytest.raises(ValueError) as msg:
        bitlab.energy_rms(thesis, "axial", angles, rpm, 1.5)
    assert err.inner_text().strip() == str(msg.value)
    damping.fill("0.01")
    damping.press("Enter")
    page.locator(".bitlab-row-summary .bitlab-energy").last.wait_for()
    assert _number(page, "energy")[0] == bitlab.energy_rms(thesis, "axial", angles, rpm)

    # a pasted "2.5" reaches the kernel as typed (a browser number box would show 25 and send 2)
    inserts = page.locator(".bitlab-input-n_inserts input").last
    inserts.fill("2.5")
    inserts.press("Enter")
    err = page.locator(".bitlab-error-n_inserts").last.filter(has_text="not a whole number")
    err.wait_for()
    assert err.inner_text().strip() == "n_inserts = '2.5' is not a whole number; allowed: a count such as 6 or 20"
    assert inserts.input_value() == "2.5"

    # the bearing calculator rendered with the front bearing's numbers
    table = page.locator(".bitlab-bearing-table").last
    table.scroll_into_view_if_needed()
    from bitlab.bearings.design import thesis_bearings, thesis_loads
    ld = thesis_loads()["front"]
    s0 = float(table.locator(".bitlab-design-S0").get_attribute("data-value"))
    assert s0 == thesis_bearings()["front"].static_safety_factor(ld.radial_n, ld.axial_n)
    page.locator(".bitlab-bearing-table").last.locator(
        "xpath=ancestor::div[contains(@class,'widget-vbox')][1]").screenshot(path=str(out / "04-bearing-calculator.png"))
    errors = page.locator(".jp-OutputArea-output[data-mime-type='application/vnd.jupyter.stderr']")
    assert not [t for t in errors.all_inner_texts() if "Traceback" in t or "Error" in t]


def test_summary_renders_without_errors(browser, lab):
    root, out = lab[2], lab[3]
    if not (root / SUMMARY).exists():
        pytest.skip(f"notebooks/{SUMMARY} does not exist yet")
    stored = json.loads((root / SUMMARY).read_text())
    assert not [o for c in stored["cells"] for o in c.get("outputs", []) if o.get("output_type") == "error"]
    page = _open(browser, lab, SUMMARY)
    page.locator(".jp-RenderedMarkdown").first.wait_for()
    page.screenshot(path=str(out / "05-summary.png"))
    errors = page.locator(".jp-OutputArea-output[data-mime-type='application/vnd.jupyter.stderr']")
    assert not [t for t in errors.all_inner_texts() if "Traceback" in t or "Error" in t]
    page.close()
