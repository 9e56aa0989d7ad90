"""Figure 5.2 (``05_energy_build_up``): the panels of one mode share their x-limits.

The two panels of a row (one mode, 6 and 20 inserts) plot the same quantity on the same time scale, so they
have the same time axis: 1.5 times the slowest settling time of the row, at least ``min_revolutions`` of the
fastest speed. Modes keep their own axis (a lateral row settles in about a minute, a torsional one in a second).
"""
import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from bitlab.vibration.curves import BuildUp  # noqa: E402
from bitlab.vibration.figures import build_up_grid  # noqa: E402


def _build(revolutions_to_settle, period_s, total=None):
    """A BuildUp that leaves the 1 % band for good after ``revolutions_to_settle`` revolutions."""
    total = total or 3 * revolutions_to_settle + 10
    k = np.arange(total)
    rms = np.where(k < revolutions_to_settle - 1, 0.5, 1.0)
    return BuildUp(t_end=period_s * (k + 1), rms=rms, mean=rms, steady_rms=1.0, period_s=period_s)


@pytest.fixture
def figure():
    periods = {60: 0.5, 90: 1 / 3, 150: 0.2}
    settle = {("lateral", 6): (41, 92, 219), ("lateral", 20): (76, 136, 266),
              ("torsional", 6): (2, 3, 3), ("torsional", 20): (2, 3, 2)}
    ups = {key: {r: _build(n, periods[r]) for r, n in zip(periods, counts)} for key, counts in settle.items()}
    for b in ups[("lateral", 20)].values():
        assert b.revolutions_to_within(0.01) in settle[("lateral", 20)]
    fig = build_up_grid(ups)
    yield fig, ups
    plt.close(fig)


def test_panels_of_one_mode_share_x_limits(figure):
    fig, ups = figure
    ax = [a for a in fig.axes if a.get_visible()]
    assert len(ax) == 4
    lim = [a.get_xlim() for a in ax]
    assert lim[0] == lim[1] and lim[2] == lim[3]
    # the row's slowest settling: lateral 20 inserts, 266 revolutions at 150 rpm (0.2 s each), times 1.5
    assert lim[0] == pytest.approx((0.0, 1.5 * 266 * 0.2))
    # torsional: 1.5 times 2 revolutions at 60 rpm (0.5 s each) = 1.5 s, more than 6 revolutions at 150 rpm (1.2 s)
    assert lim[2] == pytest.approx((0.0, 1.5))
    assert lim[0][1] > 50 * lim[2][1]          # each mode keeps its own time scale


def test_min_revolutions_sets_the_shared_axis_of_a_fast_row():
    ups = {("axial", 6): {150: _build(1, 0.2, 40)}, ("axial", 20): {150: _build(2, 0.2, 40)}}
    fig = build_up_grid(ups, min_revolutions=10)
    try:
        assert [a.get_xlim() for a in fig.axes[:2]] == [pytest.approx((0.0, 2.0))] * 2
    finally:
        plt.close(fig)
