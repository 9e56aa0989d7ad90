"""Notebook 04's figures and checks (bitlab.fe.figures, fe.model_checks, thesis.compare) assert numbers."""
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

import bitlab  # noqa: E402
from bitlab.fe import figures, model_checks  # noqa: E402
from bitlab.thesis import compare  # noqa: E402


def test_model_summary(thesis):
    assert model_checks.model_summary(thesis) == (
        "thesis model (16 elements): length 38.40 m, 16 elements, stabilisers at (16.8, 31.2) m, "
        "30 lateral / 16 axial / 16 torsional modes")


def test_stabilisers_are_nodes_of_every_lateral_mode(thesis):
    assert model_checks.stabiliser_displacements(thesis, 6) == [0.0] * 6
    part = model_checks.bit_participation(thesis, 3)
    np.testing.assert_allclose(part["axial"], np.round(np.abs(thesis.modal("axial").participation()[:3]), 5))
    assert part["torsional"][0] == pytest.approx(0.20138, abs=1e-5)
    text = model_checks.mode_shape_text(thesis).splitlines()
    assert text[0].endswith("[0.0, 0.0, 0.0, 0.0]") and text[2].startswith("  lateral   [0.0391")
    with pytest.raises(ValueError, match="motions"):
        model_checks.bit_participation(thesis, 3, motions=("bending",))


def test_mode_shapes_figure_plots_normalised_shapes(thesis):
    fig = figures.mode_shapes_figure(thesis)
    ax_axial = fig.axes[2]
    modal = thesis.modal("axial")
    y = modal.shape_on_nodes(0)
    np.testing.assert_allclose(ax_axial.lines[0].get_xdata(), y / np.abs(y).max())
    np.testing.assert_allclose(ax_axial.lines[0].get_ydata(), modal.node_depths_m)
    assert "(m)" in ax_axial.get_ylabel() and "33.48 Hz" in ax_axial.lines[0].get_label()
    stab = [ln.get_ydata()[0] for ln in fig.axes[0].lines if ln.get_linestyle() == ":"]
    assert stab == [16.8, 31.2]
    plt.close(fig)


def test_drillstring_models_figure_marks_the_stabilisers(thesis):
    fig = figures.drillstring_models_figure(bitlab.chevallier_bha(), thesis)
    assert len(fig.axes) == 2 and "(m)" in fig.axes[0].get_ylabel()
    blue = [ln.get_ydata()[0] for ln in fig.axes[1].lines if ln.get_color() == "tab:blue"]
    assert blue == [16.8, 31.2]
    plt.close(fig)


def test_frequency_agreement_and_chevallier(thesis):
    assert compare.within_printed_precision(compare.frequency_table("lateral"), 2)
    assert not compare.within_printed_precision(compare.frequency_table("lateral"), 3)
    rods = compare.rod_frequency_tables()
    assert rods[("axial (Table 6-7)", "thesis (Hz)")].iloc[0] == 33.5
    assert compare.within_printed_precision(rods["torsional (Table 6-4)"], 1)
    assert "non-positive eigenvalue" in compare.literal_chevallier_error()
    rms = compare.chevallier_rms_differences(compare.chevallier_table())
    assert rms["bitlab_reading_hz"] == pytest.approx(0.455, abs=5e-4)
    assert rms["new_model_hz"] == pytest.approx(0.676, abs=5e-4)
