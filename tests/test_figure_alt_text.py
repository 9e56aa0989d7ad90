"""Figures that show their point, and alt text generated from the data they draw.

Every alt text a figure function generates quotes only numbers the figure shows (a text on it, or a value
inside the range of the data one of its axes plots): :func:`bitlab.plotting.alt_numbers_not_shown` is empty,
and it is not empty for an alt text that describes another figure (the former alt text of Figure 8.1).
"""
import matplotlib
import numpy as np
import pandas as pd
import pytest

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from bitlab import paths, plotting  # noqa: E402
from bitlab.bearings import figures as bearing_figures  # noqa: E402
from bitlab.thesis import chapter6 as c6  # noqa: E402
from bitlab.thesis import chapter6_figures as f6  # noqa: E402
from bitlab.thesis import chapter11_figures as f11  # noqa: E402
from bitlab.thesis import search_evidence as se  # noqa: E402
from bitlab.vibration.curves import BuildUp  # noqa: E402

ELEMENTS = [16, 32, 64, 128, 256, 512]


@pytest.fixture(autouse=True)
def _close():
    yield
    plt.close("all")


def _five():
    keys = [("6-8", "axial", 6, "60"), ("6-8", "axial", 6, "90"), ("6-9", "axial", 20, "90"),
            ("6-2", "lateral", 6, "60"), ("6-3", "lateral", 20, "150")]
    idx = pd.MultiIndex.from_tuples(keys, names=se.KEY)
    return pd.DataFrame({"claim (%)": [10.0, 4.0, 37.0, 58.0, 6.0],
                         "thesis row, thesis model (%)": [7.2, -21.9, 30.0, 56.0, 4.6],
                         "bitlab optimum, thesis model (%)": [26.4, 16.4, 55.3, 62.7, 13.5],
                         "thesis row, converged model (%)": [-45.0, 78.0, -235.6, 34.0, 1e-12],
                         "bitlab optimum, converged model (%)": [72.1, 85.4, 3e-6, 48.4, -1e-11]}, index=idx)


def _cross():
    from bitlab.thesis.chapter6_tables import CROSS_SPEED_SOURCES
    keys = [("6-2", "lateral", 6, f"{o} rpm", a) for o in (60, 90, 150) for a in (60.0, 90.0, 150.0)]
    keys += [("6-10", "axial", 6, "60/75/90 rpm", a) for a in (60.0, 75.0, 90.0)]
    idx = pd.MultiIndex.from_tuples(keys, names=["table", "motion", "inserts", "optimised for", "applied at (rpm)"])
    published = [np.nan, -10.0, -15.0, 10.0, np.nan, 69.0, 78.0, 14.0, np.nan, -5.0, -21.0, 11.0]
    row = [-56.2, -9.7, -19.4, 12.1, -48.7, 70.7, 77.6, 11.6, -17.1, -8.1, 5.5, 23.6]
    best = [-62.7, -7.5, 141.0, -32.3, -57.0, 143.3, -1.9, -35.7, -34.9, -13.6, -6.6, 0.4]
    design = [k[3].startswith(f"{k[4]:g} ") or "/" in k[3] for k in keys]
    return pd.DataFrame(dict(zip(CROSS_SPEED_SOURCES, (published, row, best))) | {"design speed": design}, index=idx)


def _life_trade():
    return pd.DataFrame({"front life (h)": [1249.0, 1202.0, 957.0, np.nan], "back life (h)": [310.0, 224.0, 696.0, np.nan],
                         "best known front life (h)": [1249.0, 1202.0, 957.0, np.nan]},
                        index=pd.Index([1.0, 1.5, 2.0, 3.0], name="required S0"))


def _comparison():
    rows = []
    for method, start, end in (("ga", 10.0, 50.0), ("best", 10.0, 60.0), ("vnd", 40.0, 62.0), ("msl", -8.0, 55.0)):
        for seed in (0, 1, 2):
            for e, v in zip((10, 100, 1000, 10000), np.linspace(start, end, 4) + seed):
                rows.append({"case": "lateral, 6 inserts, 60 rpm", "method": method, "seed": seed, "evaluations": e,
                             "best_reduction_pct": v})
    return pd.DataFrame(rows)


def _mesh():
    conv = {20: pd.DataFrame({"even_point_j": [0.021, 0.029, 0.032, 0.035, 0.037, 0.039], "even_pulse_j": [3.3e-5] * 6,
                              "reduction_pulse_pct": [0.0] * 6}, index=ELEMENTS),
            6: pd.DataFrame({"even_point_j": [0.0017, 0.0022, 0.0030, 0.0042, 0.0059, 0.0083],
                             "even_pulse_j": [1.556e-4, 1.563e-4, 1.565e-4, 1.565e-4, 1.565e-4, 1.565e-4],
                             "reduction_pulse_pct": [89.8, 89.9, 89.9, 89.9, 89.9, 89.9]}, index=ELEMENTS)}
    point = pd.DataFrame({"16-element optimum, reduction (%)": [88.5, 82.2, 78.6, 74.5],
                          "re-optimised, reduction (%)": [88.5, 85.0, 82.0, 76.0]},
                         index=pd.Index(ELEMENTS[:4], name="elements"))
    return point, conv


def _build(level, revolutions, period_s=0.5, swing=0.3):
    """A BuildUp rising to ``level`` J with a revolution-to-revolution swing (the lateral transient)."""
    t = period_s * np.arange(1, revolutions + 1)
    rms = level * (1 + swing * np.exp(-t / 8.0) * (-1.0) ** np.arange(revolutions))
    return BuildUp(t_end=t, rms=rms, mean=rms, steady_rms=level, period_s=period_s)


def _energy_panels():
    return [("lateral, 6 inserts, 60 rpm", {"even row": _build(1.0, 120), "thesis row (bitlab model)": _build(0.44, 120),
                                            "bitlab optimum": _build(0.37, 120)}),
            ("lateral, 6 inserts, 150 rpm", {"even row": _build(2.0, 300, 0.2), "thesis row (bitlab model)":
                                             _build(2.0 * (1 + 1e-4), 300, 0.2), "bitlab optimum": _build(1.3, 300, 0.2)})]


def _figure(name):
    from bitlab.vibration.figures import energy_vs_time
    point, conv = _mesh()
    make = {"converged": lambda: f6.converged_figure(_five()), "cross": lambda: f6.cross_speed_figure(_cross()),
            "comparison": lambda: f6.method_comparison_figure(_comparison(), {"lateral, 6 inserts, 60 rpm": 62.7}),
            "rows": lambda: f6.optimum_rows_figure({c: c6.thesis_pattern(c) for c in c6.cases()[:4]}),
            "mesh": lambda: f11.mesh_models_figure(point, conv, "axial", 150.0),
            "energy": lambda: energy_vs_time(_energy_panels()), "life": lambda: bearing_figures.life_vs_safety(_life_trade())}
    return make[name]()


# ------------------------------------------------------------------------------------- the alt-text check
def test_fmt_pct_never_prints_minus_zero():
    assert [plotting.fmt_pct(v) for v in (-0.4, -0.0, 0.4, -1e-12, 62.73, -21.9)] == ["0", "0", "0", "0", "63", "-22"]
    assert plotting.fmt_pct(62.729, 1, sign=True) == "+62.7" and plotting.fmt_pct(-0.04, 1, sign=True) == "0.0"


def test_alt_numbers_reads_quantities_not_names():
    text = "L10 life of 1st design: 1249 h at 1, -235.6 % (2nd), 16-element mesh, 60/75/90 rpm, log-2 axis."
    assert plotting.alt_numbers(text) == ["1249", "1", "-235.6", "16", "60", "75", "90"]


@pytest.mark.parametrize("name", ["converged", "cross", "comparison", "rows", "mesh", "energy", "life"])
def test_generated_alt_text_quotes_only_what_the_figure_shows(name):
    fig = _figure(name)
    alt = plotting.figure_alt_text(fig)
    assert alt == fig.bitlab_alt and len(plotting.alt_numbers(alt)) >= 5
    assert plotting.alt_numbers_not_shown(fig) == []


def test_an_alt_text_of_another_figure_fails_the_check():
    fig = bearing_figures.life_vs_safety(_life_trade())
    former = ("Log-scale plot of life in hours against required static safety factor from 1 to 3; the front-bearing "
              "curve stays near 2000 hours and falls to about 1500 at 3; the back-bearing curve lies between about "
              "220 and 530 hours, above the dotted 200-hour line; a short black segment at 181 hours runs from 1 to 1.23.")
    assert plotting.alt_numbers_not_shown(fig, former) == ["3", "2000", "1500", "3"]
    alt = fig.bitlab_alt
    assert "from 1 to 2" in alt and "1249 hours" in alt and "957 hours" in alt and "between 224 and 696" in alt
    for wrong in ("0.5 %", "12.3 %", "5000 h"):                  # outside every range and on no label
        assert plotting.alt_numbers_not_shown(fig, f"{alt} {wrong}") == [wrong.split()[0]]


def test_unannotated_figure_gets_an_alt_text_from_its_artists(tmp_path, monkeypatch):
    from PIL import Image
    monkeypatch.setenv(paths.OUTPUT_ENV, str(tmp_path))
    fig, ax = plt.subplots()
    ax.plot([10.0, 20.0, 30.0], [1.5, 2.5, 4.0], label="rising row")
    ax.set(xlabel="speed (rpm)", ylabel="energy (J)", title="a probe")
    alt = plotting.figure_alt_text(fig)
    assert alt == "A probe: energy (J) against speed (rpm) from 10 to 30; rising row (from 1.5 to 4)."
    assert plotting.alt_numbers_not_shown(fig) == []
    png = plotting.save_figure(fig, "probe")
    assert Image.open(png).info["Description"] == alt and "from 10 to 30; rising row" in png.with_suffix(".svg").read_text()
    with pytest.raises(ValueError, match="alt = ''"):
        plotting.describe_figure(fig, "")


def test_book_prefers_the_alt_text_stored_in_the_figure(tmp_path, monkeypatch):
    monkeypatch.setattr(paths, "FIGURES", tmp_path)
    fig, ax = plt.subplots()
    ax.plot([0, 1], [0, 2])
    monkeypatch.setenv(paths.OUTPUT_ENV, str(tmp_path / "out"))
    png = plotting.save_figure(fig, "probe", alt="stored text")
    (tmp_path / "probe.png").write_bytes(png.read_bytes())
    assert plotting.stored_alt_text("probe") == "stored text" and plotting.stored_alt_text("absent") is None


# ------------------------------------------------------------------------------------- what each figure shows
def test_converged_figure_marks_zero_bars_pairs_colours_and_clips_the_outlier():
    t = _five()
    fig = f6.converged_figure(t)
    axial, lateral = fig.axes
    zeros = [ln for ax in fig.axes for ln in ax.get_lines() if ln.get_marker() == "o"]
    assert len(zeros) == int((t.abs() < f6.ZERO_BAR_PCT).to_numpy().sum()) == 3
    assert all(ln.get_ydata()[0] == 0.0 for ln in zeros)
    assert sum(tx.get_text() == "0" for ax in fig.axes for tx in ax.texts) == 3
    assert axial.get_ylim()[0] == f6.CONVERGED_CLIP_PCT and "-236 %" in [tx.get_text() for tx in axial.texts]
    assert min(p.get_y() + p.get_height() for p in axial.patches) == f6.CONVERGED_CLIP_PCT
    assert axial.get_ylim() == lateral.get_ylim()                           # one scale for every motion
    colours = {p.get_label(): matplotlib.colors.to_hex(p.get_facecolor()) for p in fig.legends[0].get_patches()}
    blue = [colours[c] for c in t.columns if "thesis model" in c]
    orange = [colours[c] for c in t.columns if "converged model" in c]
    hue = lambda h: matplotlib.colors.rgb_to_hsv(matplotlib.colors.to_rgb(h))[0]  # noqa: E731
    assert all(0.5 < hue(h) < 0.7 for h in blue) and all(hue(h) < 0.1 for h in orange)
    assert len(fig.legends) == 1 and all(ax.get_legend() is None for ax in fig.axes)
    assert "0 % in 2 cases" in fig.bitlab_alt and "-236 %" in fig.bitlab_alt


def test_cross_speed_heat_map_frames_the_design_speed_and_states_the_sign():
    data = _cross()
    fig = f6.cross_speed_figure(data)
    frames = [p for ax in fig.axes for p in ax.patches if isinstance(p, matplotlib.patches.Rectangle) and not p.get_fill()]
    assert len(frames) == 3 * 3                               # 3 single-speed rows x 3 panels; none for the multi-speed
    assert "negative meaning less energy (the thesis's sign)" in fig.bitlab_alt
    assert "raise the energy at another speed of their table in 2 of 3" in fig.bitlab_alt   # 141 % and 143.3 %
    assert "lower it at every speed in 0 of 1" in fig.bitlab_alt                           # +0.4 % at 90 rpm
    assert "from -63 to 143 %" in fig.bitlab_alt and "141" in [t.get_text() for t in fig.axes[2].texts]


def test_optimiser_comparison_draws_ga_over_best_in_words_with_the_starts():
    table = _comparison()
    fig = f6.method_comparison_figure(table, {"lateral, 6 inserts, 60 rpm": 62.7})
    ax = fig.axes[0]
    lines = {ln.get_label(): ln for ln in ax.get_lines()}
    ga, best = lines[f6.METHOD_NAMES["ga"]], lines[f6.METHOD_NAMES["best"]]
    assert ga.get_zorder() > best.get_zorder() and ga.get_linestyle() == "--" and ga.get_marker() == "o"
    assert best.get_linewidth() > 2 * ga.get_linewidth()
    assert ax.get_ylim()[0] < table["best_reduction_pct"].min() and ax.get_ylim()[1] > 62.7
    names = [tx.get_text() for tx in fig.legends[0].get_texts()]
    assert not {"ga", "de", "msl", "best", "vnd"} & set(names) and "GA (the thesis's search)" in names


def test_mesh_figure_ticks_in_elements_one_colour_per_row_and_says_what_coincides():
    point, conv = _mesh()
    fig = f11.mesh_models_figure(point, conv, "axial", 150.0)
    a, b = fig.axes
    for ax in (a, b):
        assert [t.get_text() for t in ax.get_xticklabels()] == [str(e) for e in ELEMENTS]
        for ln in ax.get_lines():
            n = int(ln.get_label().split()[0])
            assert ln.get_color() == f11.INSERT_COLORS[n]
    same = [ln for ln in a.get_lines() if "coincides" in ln.get_label()]
    assert len(same) == 1 and same[0].get_markerfacecolor() == "none" and same[0].get_label().startswith("6 inserts")


def test_energy_vs_time_shares_the_time_axis_bands_dense_transients_and_prints_no_minus_zero():
    from bitlab.vibration.figures import DENSE_POINTS, energy_vs_time
    fig = energy_vs_time(_energy_panels())
    a, b = fig.axes[:2]
    assert a.get_xlim() == b.get_xlim()
    assert all(len(ln.get_xdata()) <= DENSE_POINTS for ax in (a, b) for ln in ax.get_lines())
    assert len(b.collections) == 3                                # one band per row
    legend = [tx.get_text() for ax in (a, b) for tx in ax.get_legend().get_texts()]
    assert "thesis row (bitlab model): 0 %" in legend and not any("-0 %" in t for t in legend)
    assert "bitlab optimum: 63 %" in legend


def test_optimum_rows_titles_in_words_with_the_tables_sign():
    cases = c6.cases()[:2]
    rows = {c: c6.thesis_pattern(c) for c in cases}
    fig = f6.optimum_rows_figure(rows)
    red = c6.evaluate_pattern(cases[0], rows[cases[0]])
    assert fig.axes[0].get_title() == f"lateral, 6 inserts, 60 rpm\nreduction +{red:.1f} %"
    assert f"lateral, 6 inserts, 60 rpm +{red:.1f} %" in fig.bitlab_alt


@pytest.mark.parametrize("name", ["mode_shapes", "equivalent_loads"])
def test_figures_without_their_own_alt_text_get_one_that_passes_the_check(name):
    import bitlab
    from bitlab.bearings import figures as bearing_figures
    from bitlab.fe import figures as fe_figures
    fig = (fe_figures.mode_shapes_figure(bitlab.thesis_drillstring()) if name == "mode_shapes"
           else bearing_figures.equivalent_loads_figure(12.0))
    alt = plotting.figure_alt_text(fig)
    assert not hasattr(fig, "bitlab_alt") and "$" not in alt and "\\" not in alt
    assert len(plotting.alt_numbers(alt)) >= 4 and plotting.alt_numbers_not_shown(fig) == []
    assert plotting.alt_numbers_not_shown(fig, alt + " 9999") == ["9999"]
