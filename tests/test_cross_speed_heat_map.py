"""The cross-speed heat map of notebook 06 (Figure 6.5): its data are the eight cross-speed tables it replaces."""
import matplotlib
import numpy as np
import pandas as pd
import pytest

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from bitlab import plotting  # noqa: E402
from bitlab.thesis import chapter6 as c6  # noqa: E402
from bitlab.thesis import chapter6_figures as f6  # noqa: E402
from bitlab.thesis import chapter6_prose as p6  # noqa: E402
from bitlab.thesis import chapter6_tables as t6  # noqa: E402
from bitlab.thesis import search_evidence as se  # noqa: E402

TABLES = ("6-2", "6-3", "6-5", "6-6", "6-8", "6-9", "6-10", "6-11")
SOURCES = dict(zip(("thesis, published", "thesis row (bitlab model)", "bitlab optimum"), t6.CROSS_SPEED_SOURCES))


@pytest.fixture(autouse=True)
def _close():
    yield
    plt.close("all")


@pytest.fixture(scope="module")
def best():
    return se.best_known_rows()


@pytest.fixture(scope="module")
def data(best):
    return t6.cross_speed_data(best)


def test_heat_map_data_are_the_eight_tables_it_replaces(data, best, thesis):
    assert len(data) == 24 * 3 and list(data.columns[:3]) == list(t6.CROSS_SPEED_SOURCES)
    for tid in TABLES:
        speeds = c6.RANGE_SPEEDS if tid in ("6-10", "6-11") else c6.SINGLE_SPEEDS
        table = c6.cross_table(tid, speeds, best, thesis)
        sub = data.xs(tid, level="table")
        for block in table.columns.get_level_values(0).unique():
            rows = sub[sub.index.get_level_values("motion") == block] if tid in ("6-10", "6-11") else \
                sub.xs(block.replace("optimised for ", ""), level="optimised for", drop_level=False)
            assert len(rows) == len(speeds), (tid, block)
            for old, new in SOURCES.items():
                np.testing.assert_allclose(rows[new].to_numpy(float), table[(block, old)].to_numpy(float),
                                           rtol=1e-12, equal_nan=True, err_msg=f"{tid} {block} {old}")
    # spot checks against the printed tables: Table 6-2's 90 rpm row at 150 rpm, +69 % as published and +70.7 %
    # in bitlab's model; Table 6-11's lateral row at 75 rpm, -76 % as published
    cell = data.loc[("6-2", "lateral", 6, "90 rpm", 150.0)]
    assert cell[t6.CROSS_SPEED_SOURCES[0]] == 69.0 and round(cell[t6.CROSS_SPEED_SOURCES[1]], 1) == 70.7
    assert data.loc[("6-11", "lateral", 20, "60/75/90 rpm", 75.0), t6.CROSS_SPEED_SOURCES[0]] == -76.0


def test_the_design_speed_is_minus_the_reduction_and_not_printed(data, best):
    design = data[data["design speed"] & ~data.index.get_level_values("optimised for").str.contains("/")]
    assert len(design) == 18 and design[t6.CROSS_SPEED_SOURCES[0]].isna().all()   # the thesis prints "-" there
    for (table, motion, n, optimised, rpm), row in design.iterrows():
        case = next(c for c in c6.cases() if (c.table, c.motion, c.pattern) == (table, motion, optimised.split()[0]))
        assert row[t6.CROSS_SPEED_SOURCES[2]] == pytest.approx(-c6.evaluate_pattern(case, c6.optimum_angles(best[case])),
                                                               abs=1e-9)
    assert data[t6.CROSS_SPEED_SOURCES[0]].notna().sum() == 72 - 18


def test_heat_map_draws_the_data_in_the_thesis_sign_and_says_so(data):
    fig = f6.cross_speed_figure(data)
    images = [im for ax in fig.axes for im in ax.get_images()]
    assert len(images) == 6                                   # 3 readings x (single-speed, multi-speed)
    single = data[~data.index.get_level_values("optimised for").str.contains("/")]
    drawn = np.ma.filled(images[2].get_array(), np.nan)       # bitlab's optimum, single-speed
    np.testing.assert_allclose(drawn, single[t6.CROSS_SPEED_SOURCES[2]].to_numpy().reshape(18, 3), rtol=1e-12)
    norm = images[0].norm
    assert (norm.vmin, norm.vmax) == (-f6.CROSS_SPEED_CLIP_PCT, f6.CROSS_SPEED_CLIP_PCT)
    assert images[0].get_cmap().name.startswith("RdBu_r")      # blue is negative: less energy
    texts = [t.get_text() for t in fig.axes[2].texts]
    assert "587" in texts and "-91" in texts                   # every cell printed, beyond the clip too
    bar = fig.axes[-1].get_ylabel()
    assert "negative: less energy" in bar and "(%)" in bar
    alt = plotting.figure_alt_text(fig)
    assert alt == fig.bitlab_alt and plotting.alt_numbers_not_shown(fig) == []
    assert "in 17 of 18" in alt and "in 5 of 6" in alt and "from -91 to 587 %" in alt
    assert f6.cross_speed_counts(data) == {"optima": 24, "single-speed": 18, "multi-speed": 6, "speeds": 3,
                                           "single-speed worse elsewhere": 17, "multi-speed lower everywhere": 5}


def test_the_takeaway_is_counted_from_the_data(data):
    text = p6.cross_speed_markdown(data)
    assert "17 of the 18 single-speed optima raise the energy" in text and "9 of them by more than 50 %" in text
    assert "the lateral 20-insert optimum for 90 rpm (Table 6-3), +587.4 % at 60 rpm" in text
    assert "lower at every speed: the lateral 6-insert optimum for 150 rpm (Table 6-2)" in text
    assert "Of the 6 multi-speed optima, 5 lower the energy at every speed" in text
    with pytest.raises(ValueError, match="bitlab optimum"):
        p6.cross_speed_markdown(data.drop(columns=[t6.CROSS_SPEED_SOURCES[2]]))


def test_small_synthetic_heat_map_counts_and_alt_text():
    idx = pd.MultiIndex.from_tuples([("6-2", "lateral", 6, "60 rpm", 60.0), ("6-2", "lateral", 6, "60 rpm", 90.0),
                                     ("6-10", "axial", 6, "60/75/90 rpm", 60.0), ("6-10", "axial", 6, "60/75/90 rpm", 75.0)],
                                    names=["table", "motion", "inserts", "optimised for", "applied at (rpm)"])
    data = pd.DataFrame({t6.CROSS_SPEED_SOURCES[0]: [np.nan, -10.0, -5.0, 3.0],
                         t6.CROSS_SPEED_SOURCES[1]: [-40.0, 12.0, -8.0, -2.0],
                         t6.CROSS_SPEED_SOURCES[2]: [-60.0, 240.0, -14.0, -7.0],
                         "design speed": [True, False, True, True]}, index=idx)
    fig = f6.cross_speed_figure(data)
    assert f6.cross_speed_counts(data)["single-speed worse elsewhere"] == 1
    assert "from -60 to 240 %" in fig.bitlab_alt and plotting.alt_numbers_not_shown(fig) == []
    assert sum(isinstance(p, matplotlib.patches.Rectangle) and not p.get_fill() for p in fig.axes[0].patches) == 1


def test_cross_speed_data_refuses_missing_optima(best):
    case = c6.cases()[0]
    with pytest.raises(ValueError, match="optima has no row for"):
        t6.cross_speed_data({case: best[case]}, case_list=c6.cases()[:2])
