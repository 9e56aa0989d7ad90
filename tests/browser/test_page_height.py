"""Notebook 06 and its two successors read as pages of at most 9,000 px in the book at 1400 px wide.

The three chapter-6 notebooks are built with the book's builder (:func:`bitlab.runs.book.build`, the pages
``make html`` writes, from the stored outputs; nothing is executed) into a temporary folder, each page is
opened from disk in headless Chromium with a 1400 px wide window and every non-``file:`` request aborted, and
once its images are loaded and MathJax has typeset it, the document's full height is measured.

Skipped without Playwright or a Chromium (an error under ``BITLAB_REQUIRE_BROWSER=1``; tests/browser/conftest.py).
"""
from __future__ import annotations

from pathlib import Path

import pytest

from bitlab.runs import book

NOTEBOOKS = ("06-optimisation-results.ipynb", "06a-converged-and-physical-models.ipynb",
             "06b-seeds-and-optimisers.ipynb")
WIDTH_PX, MAX_HEIGHT_PX = 1400, 9000
pytestmark = pytest.mark.browser

# every image decoded and every TeX expression typeset (or no TeX at all)
_SETTLED = """() => {
  if (![...document.images].every(i => i.complete)) return false;
  const tex = document.querySelectorAll('script[type^="math/tex"]').length;
  if (tex === 0) return true;
  return window.MathJax && MathJax.Hub && document.querySelectorAll('span.MathJax').length === tex
         && !MathJax.Hub.queue.pending && !MathJax.Hub.queue.running;
}"""


@pytest.fixture(scope="module")
def site(tmp_path_factory):
    return book.build(tmp_path_factory.mktemp("book") / "site", list(NOTEBOOKS))


@pytest.mark.parametrize("notebook", NOTEBOOKS)
def test_chapter_6_page_is_at_most_9000_px_at_1400_px_wide(browser, site, notebook, tmp_path):
    page_file = site / f"{Path(notebook).stem}.html"
    context = browser.new_context(viewport={"width": WIDTH_PX, "height": 900})
    try:
        context.route("**/*", lambda r: r.continue_() if r.request.url.startswith(("file:", "data:", "blob:"))
                      else r.abort())
        page = context.new_page()
        page.goto(page_file.as_uri())
        page.wait_for_function(_SETTLED, timeout=60_000)
        broken = page.evaluate("() => [...document.images].filter(i => i.naturalWidth === 0).map(i => i.src)")
        height = page.evaluate("() => document.documentElement.scrollHeight")
        width = page.evaluate("() => document.documentElement.clientWidth")
    finally:
        context.close()
    print(f"{notebook}: {height} px at {width} px")
    assert broken == [], f"{notebook}: images not found, the height would be wrong: {broken}"
    assert width == WIDTH_PX
    assert 2000 < height <= MAX_HEIGHT_PX, f"{notebook}: {height} px tall at {WIDTH_PX} px wide"
