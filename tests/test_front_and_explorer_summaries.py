"""Notebooks 00 and 12: the reading-order and figure lists, and the explorer's and calculator's summaries."""
import numpy as np
import pytest

import bitlab
from bitlab.bearings.design import thesis_bearings, thesis_loads
from bitlab.explore import BearingCalculator, RowExplorer, summaries
from bitlab.runs import book, front_matter
from bitlab.thesis import chapter6


def test_reading_order_table_lists_every_notebook_with_a_link():
    t = front_matter.reading_order_table()
    order = book.reading_order()
    assert list(t.index) == [o["number"] for o in order]
    assert list(t.columns) == ["notebook", "thesis sections", "runtime (s)"]
    first = order[0]
    assert t.iloc[0]["notebook"] == f'<a href="{first["file"]}">{first["title"]}</a>'


def test_figure_list_has_one_bullet_per_captioned_figure():
    lines = front_matter.figure_list_markdown().splitlines()
    index = book.figure_index()
    assert len(lines) == len(index)
    f = index[0]
    # the link text names the notebook as a reader does ("notebook 02"), not as a file
    assert lines[0] == (f"* **Figure {f['figure']}** ({f['thesis']}): [SVG](../figures/{f['file']}.svg) · "
                        f"[PNG](../figures/{f['file']}.png), in [notebook 02]({f['notebook']})")
    assert f["notebook"].startswith("02-")


def test_key_figures_are_captioned_figures_with_their_alt_text():
    text = front_matter.key_figures_markdown()
    index = {f["file"]: f for f in book.figure_index()}
    for name in front_matter.KEY_FIGURES:
        assert f"](../figures/{name}.svg)" in text and f"**Figure {index[name]['figure']}**" in text
    with pytest.raises(ValueError, match=r"names = \['nope'\]: not captioned figures"):
        front_matter.key_figures_markdown(("nope",))


def test_row_summary_is_energy_rms_of_the_thesis_row(thesis):
    ex = RowExplorer(thesis, motion="axial", n_inserts=20, rpm=150.0, row="thesis", case="150 rpm")
    case = next(c for c in chapter6.cases() if (c.motion, c.n_inserts, c.pattern) == ("axial", 20, "150"))
    e = bitlab.energy_rms(thesis, "axial", chapter6.thesis_pattern(case), 150.0, 0.01)
    e0 = bitlab.energy_rms(thesis, "axial", bitlab.even_row(20), 150.0, 0.01)
    lines = summaries.row_summary(ex).splitlines()
    assert lines[0] == "thesis, Table 6-9: axial, 20 inserts, 150 rpm, damping 1 %"
    assert lines[1] == f"  steady RMS energy  {e:.6g} J" == "  steady RMS energy  0.00360183 J"
    assert lines[2] == f"  even row           {e0:.6g} J"
    assert lines[3] == f"  reduction          {100 * (1 - e / e0):.2f} %" == "  reduction          83.06 %"
    assert lines[4].endswith("True")
    images = summaries.panel_images(ex)
    assert len(images) == len(ex.panels) and images[0].data[:8] == b"\x89PNG\r\n\x1a\n"
    ex.fields["damping_ratio"].widget.value = "1.5"     # refused: nothing shown, the summary says why
    with pytest.raises(ValueError, match="explorer.shown is empty"):
        summaries.row_summary(ex)


def test_bearing_summary_numbers():
    calc = BearingCalculator("front")
    text = summaries.bearing_summary(calc).splitlines()
    ld = thesis_loads()["front"]
    b = thesis_bearings()["front"]
    assert text[0] == f"front bearing, radial {ld.radial_n / 1e3:.2f} kN, axial {ld.axial_n / 1e3:.2f} kN"
    s0 = b.static_safety_factor(ld.radial_n, ld.axial_n)
    assert text[3].startswith(f"  S0 = {s0:.3g} (meets S0 >= 1: {s0 >= 1})")
    d = calc.shown["design"]
    assert f"= {d['L10_h']:.4g} h at 220 cone rpm (meets 200 h: {d['L10_h'] >= 200})" in text[2]
    assert np.isclose(d["L10_h"], d["L10_rev"] / (60 * 220))


def test_row_explorer_takes_the_drillstring_by_keyword(thesis):
    ex = RowExplorer(drillstring=thesis, n_inserts=6, row="even")
    assert ex.string is thesis and ex.shown["energy_j"] == bitlab.energy_rms(thesis, "axial", bitlab.even_row(6), 150.0)


def test_chapter6_findings_are_counted_from_the_tables():
    import pandas as pd
    from bitlab.thesis import summary
    table = pd.DataFrame({"thesis claim (%)": [50.0, 40.0, 30.0], "thesis pattern in bitlab (%)": [49.0, 30.0, 31.5],
                          "optimum - claim": [1.0, -0.4, -3.0]})
    best = pd.DataFrame({"motion": ["lateral", "lateral", "axial"], "reduction_pct": [10.0, 4.9, 5.0]})
    agreement = pd.DataFrame({"seeds": [3, 3, 3], "same verdict for every seed": [True, False, True],
                              "seeds agree within 0.5 pp": [True, False, False]})
    text = summary.chapter6_findings_markdown(table, best, agreement)
    assert "in 2 of 3 cases (median -0.4 points" in text          # 1.0 and -0.4 reach the claim, -3.0 does not
    assert "within 2 points of their claims in 2 of 3" in text    # |49-50| and |31.5-30| <= 2, |30-40| is not
    assert "in 1 of 2 lateral and 1 of 1 axial cases" in text     # 4.9 % does not pay off, 5.0 % does
    assert "3 seeds of the search give the same verdict in 2 of 3" in text and "more than 0.5 points in 2" in text
