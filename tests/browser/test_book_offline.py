"""The book offline in a real browser (issue "Green and clean on any machine"): a page of ``make html``
opened from disk in headless Chromium with every non-``file:`` request aborted typesets its mathematics.

Notebook 07 (inline TeX) is built into a temporary folder; its page and the nomenclature page (the most TeX
of the site) are opened as ``file://`` URLs in a browser context whose every other request is aborted and
recorded. MathJax (from the site's
``_static/mathjax``) must replace every TeX expression by its HTML-CSS rendering with the STIX-Web web fonts,
no ``$...$`` may remain in the rendered text, no request may have tried the network and no local file may be
missing. A screenshot goes to the test's temporary folder.

Skipped when Playwright or a Chromium binary is missing (set ``BITLAB_CHROMIUM`` to the binary, or install
``chromium-headless-shell``); with ``BITLAB_REQUIRE_BROWSER=1`` (CI) a missing browser fails instead
(tests/browser/conftest.py, which also launches the browser and starts the Lab server).
"""
from __future__ import annotations

import re
from pathlib import Path

import pytest

from bitlab.runs import book

MATH_NOTEBOOK = "07-bearing-design-criteria.ipynb"
LOCAL = ("file:", "data:", "blob:", "about:")      # what is not the network
pytestmark = pytest.mark.browser


# every TeX expression typeset: as many HTML-CSS renderings as MathJax's script elements holding the TeX
_TYPESET = """() => {
  const tex = document.querySelectorAll('script[type^="math/tex"]').length;
  const done = document.querySelectorAll('span.MathJax').length;
  return window.MathJax && MathJax.Hub && tex > 0 && done === tex && !MathJax.Hub.queue.pending
         && !MathJax.Hub.queue.running;
}"""


@pytest.fixture(scope="module")
def site(tmp_path_factory):
    return book.build(tmp_path_factory.mktemp("book") / "site", [MATH_NOTEBOOK])


@pytest.mark.parametrize("page_name", [f"{Path(MATH_NOTEBOOK).stem}.html", "nomenclature.html"])
def test_a_page_typesets_its_mathematics_with_the_network_blocked(browser, site, page_name, tmp_path):
    from playwright.sync_api import TimeoutError as PlaywrightTimeout

    page_file = site / page_name
    blocked, failed = [], []

    def only_files(route):
        if route.request.url.startswith(LOCAL):
            route.continue_()
        else:
            blocked.append(route.request.url)
            route.abort()

    context = browser.new_context(viewport={"width": 1200, "height": 900})
    try:
        context.route("**/*", only_files)
        page = context.new_page()
        page.on("requestfailed", lambda r: r.url.startswith("about:") or failed.append(f"{r.url}: {r.failure}"))
        page.set_default_timeout(60_000)
        page.goto(page_file.as_uri())
        try:
            page.wait_for_function(_TYPESET, timeout=30_000)
        except PlaywrightTimeout:
            pytest.fail(f"MathJax did not typeset {page_name}; blocked network requests: {blocked}, "
                        f"failed requests: {failed}")
        finally:
            page.screenshot(path=str(tmp_path / f"{Path(page_name).stem}-offline.png"))
        n_tex = page.locator('script[type^="math/tex"]').count()
        errors = page.locator(".MathJax .merror, .MathJax_Error").count()
        stix = page.evaluate("""async () => { await document.fonts.ready;
            return [...document.fonts].filter(f => f.family.includes('STIXMathJax') && f.status === 'loaded')
                                      .map(f => f.family); }""")
        message = page.evaluate("() => (document.getElementById('MathJax_Message') || {}).innerText || ''")
        text = "\n".join(page.locator(".jp-RenderedMarkdown").all_inner_texts())
    finally:
        context.close()
    assert blocked == [], f"the page tried the network: {blocked}"
    assert failed == [], f"requests failed (missing files of the site?): {failed}"
    assert n_tex >= 20 and errors == 0
    assert stix, "MathJax did not load its STIX-Web fonts from the site"
    assert "font" not in message.lower(), message
    raw = re.findall(r"(?<![$\\])\$[^$\n]{1,80}\$", text)
    assert raw == [] and "$$" not in text, f"raw TeX left on the page: {raw[:5]}"
