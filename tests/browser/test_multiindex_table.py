"""A row-MultiIndex table in the book, in a real browser: every group label sits at the top of its rows.

``bitlab.tables.show`` of a (motion, inserts, rpm) table, the shape of notebook 05's settling table, is put
into a one-cell notebook and exported with the book's own exporter (:func:`bitlab.runs.book.exporter`, the
page ``make html`` writes, with its CSS), opened from a temporary file in headless Chromium at 1400 px. From
the elements' bounding boxes: each row-spanning ``th``'s text starts within 3 px of the text of the first row
it spans (not in the middle of its span, where a reader takes it for a later group's), and the rows where the
outer label changes carry a rule.

Skipped without Playwright or a Chromium (an error under ``BITLAB_REQUIRE_BROWSER=1``; tests/browser/conftest.py).
"""
from __future__ import annotations

import nbformat
import pandas as pd
import pytest

from bitlab.runs import book
from bitlab.tables import show

pytestmark = pytest.mark.browser

# text top of every spanning th, of the first td of its row, of the last row it spans; the rule widths by row
_BOXES = """() => {
  const top = el => { const r = document.createRange(); r.selectNodeContents(el);
                      return r.getBoundingClientRect().top; };
  const rows = [...document.querySelectorAll('table[id^="T_bitlab"] tbody tr')];
  const spans = [];
  rows.forEach((tr, i) => {
    for (const th of tr.querySelectorAll('th[rowspan]')) {
      const n = +th.getAttribute('rowspan');
      if (n < 2) continue;
      spans.push({label: th.textContent.trim(), n, th: top(th), first: top(tr.querySelector('td')),
                  last: top(rows[i + n - 1].querySelector('td')), height: th.getBoundingClientRect().height,
                  row: tr.getBoundingClientRect().height});
    }
  });
  const rules = rows.map(tr => parseFloat(getComputedStyle(tr.querySelector('td')).borderTopWidth));
  return {spans, rules};
}"""


def _table():
    idx = pd.MultiIndex.from_product([["lateral", "torsional", "axial"], [6, 20], [60, 90, 150]],
                                     names=["motion", "inserts", "rpm"])
    df = pd.DataFrame({"steady RMS (J)": [0.01 * (k + 1) for k in range(len(idx))],
                       "note": ["a longer note that wraps onto a second line in a narrow column " * (k % 2)
                                for k in range(len(idx))]}, index=idx)
    return show(df, caption="Steady state of the even rows")


@pytest.fixture(scope="module")
def page_file(tmp_path_factory):
    nb = nbformat.v4.new_notebook()
    table = _table()
    cell = nbformat.v4.new_code_cell("show(df)")
    cell.outputs = [nbformat.v4.new_output("display_data", data={"text/html": table.to_html(),
                                                                  "text/plain": repr(table)})]
    nb.cells = [cell]
    nb.metadata["title"] = "MultiIndex table"
    body, _ = book.exporter().from_notebook_node(nb)
    path = tmp_path_factory.mktemp("multiindex") / "table.html"
    path.write_text(body)
    return path


def test_group_labels_sit_at_the_top_of_their_rows_with_a_rule_above_each_group(browser, page_file, tmp_path):
    context = browser.new_context(viewport={"width": 1400, "height": 900})
    try:
        context.route("**/*", lambda r: r.continue_() if r.request.url.startswith("file:") else r.abort())
        page = context.new_page()
        page.goto(page_file.as_uri())
        boxes = page.evaluate(_BOXES)
        page.screenshot(path=str(tmp_path / "multiindex.png"), full_page=True)
    finally:
        context.close()
    spans = boxes["spans"]
    assert [s["label"] for s in spans if s["n"] == 6] == ["lateral", "torsional", "axial"]
    assert sum(s["n"] == 3 for s in spans) == 6                  # inserts 6 and 20 within each motion
    for s in spans:
        assert s["height"] > 1.5 * s["row"], f"{s['label']}: the th does not span its rows"
        assert abs(s["th"] - s["first"]) <= 3, f"{s['label']}: text {s['th'] - s['first']:.1f} px below its first row"
        assert s["last"] - s["th"] > 10, f"{s['label']}: not above its last row"
    rules = boxes["rules"]
    assert [i for i, w in enumerate(rules) if w >= 1] == [6, 12]   # a rule where the motion changes, nowhere else
