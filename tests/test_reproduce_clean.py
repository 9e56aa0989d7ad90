"""The writer rules that keep ``git status`` clean after ``make reproduce`` unless a result changed.

* :func:`bitlab.plotting.save_figure` leaves a figure file untouched (bytes and modification time) when the
  new rendering equals it within :func:`bitlab.plotting.same_figure`'s tolerances, and rewrites it otherwise;
* :func:`bitlab.runs.execution.keep_unchanged_images` does the same for a notebook's embedded PNG images;
* :func:`bitlab.rig.records.write_record` writes the signal at its stated precision and keeps a stored
  record whose samples agree to that precision;
* :func:`bitlab.vibration.figures.frequency_convergence_figure` draws errors below the round-off floor on the floor.
"""
import base64
import io
import os

import matplotlib
import numpy as np
import pytest

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from bitlab import paths, plotting  # noqa: E402
from bitlab.provenance import write_if_changed  # noqa: E402
from bitlab.rig import records as rs  # noqa: E402
from bitlab.runs import execution  # noqa: E402

OLD = 1_000_000_000          # a modification time (2001) no save in this test can produce


def _figure(scale=1.0, shift=0.0):
    fig, ax = plt.subplots(figsize=(3, 2))
    x = np.linspace(1.0, 2.0, 40)
    ax.semilogy(x, scale * np.exp(3 * x) + shift, "o-", ms=3)
    ax.set_xlabel(r"$h$ (m)")
    return fig


def _save(name, alt="a rising curve", **kw):
    fig = _figure(**kw)
    try:
        return plotting.save_figure(fig, name, alt=alt)
    finally:
        plt.close(fig)


def _state(png):
    return [(p.read_bytes(), p.stat().st_mtime_ns) for p in (png, png.with_suffix(".svg"))]


def _age(png):
    for p in (png, png.with_suffix(".svg")):
        os.utime(p, (OLD, OLD))


@pytest.fixture
def out(tmp_path, monkeypatch):
    monkeypatch.setenv(paths.OUTPUT_ENV, str(tmp_path))
    return tmp_path


def test_a_figure_moved_by_round_off_is_not_rewritten(out):
    png = _save("probe")
    _age(png)
    before = _state(png)
    _save("probe", scale=1 + 1e-13)
    assert _state(png) == before
    # a change 1e-5 of the data: other SVG digits, still the same figure (3e-4 pt, far below 1/8 pixel)
    fig = _figure(scale=1 + 1e-5)
    buf = io.BytesIO()
    with matplotlib.rc_context({"svg.hashsalt": "bitlab", "svg.fonttype": "path"}):
        fig.savefig(buf, format="svg", bbox_inches="tight", metadata={"Date": None, "Creator": None,
                                                                       "Description": "a rising curve"})
    plt.close(fig)
    assert buf.getvalue() != png.with_suffix(".svg").read_bytes()
    assert plotting.same_figure(png.with_suffix(".svg").read_bytes(), buf.getvalue(), "svg")
    _save("probe", scale=1 + 1e-5)
    assert _state(png) == before


def test_a_changed_figure_or_alt_text_is_rewritten(out):
    png = _save("probe")
    _age(png)
    first = _state(png)
    _save("probe", scale=1.05)                          # the curve moves by 5 %: a real change
    moved = _state(png)
    assert all(a[0] != b[0] and b[1] != OLD * 10**9 for a, b in zip(first, moved))
    _age(png)
    _save("probe", scale=1.05, alt="another description")
    assert all(a[0] != b[0] for a, b in zip(moved, _state(png)))


def test_same_figure_tolerances():
    fig = _figure()
    a, b = io.BytesIO(), io.BytesIO()
    fig.savefig(a, format="png", dpi=100)
    plt.close(fig)
    img = plt.imread(io.BytesIO(a.getvalue()))
    img8 = (img * 255).round().astype(np.uint8)
    nudged = img8.copy()
    nudged[5, 5, 0] = np.uint8(abs(int(nudged[5, 5, 0]) - plotting.PNG_TOLERANCE_LEVELS))   # at the tolerance
    far = img8.copy()
    far[5:8, 5:8, :3] = 0                                # a dark speck: visible
    enc = []
    for arr in (img8, nudged, far):
        buf = io.BytesIO()
        plt.imsave(buf, arr, format="png")
        enc.append(buf.getvalue())
    assert plotting.same_figure(enc[0], enc[1], "png")
    assert not plotting.same_figure(enc[0], enc[2], "png")
    svg = b'<svg><path id="p0abc" d="M 1.000000 2.000000 L 3 4"/><use xlink:href="#p0abc" x="5"/><desc>t</desc></svg>'
    assert plotting.same_figure(svg, svg.replace(b"p0abc", b"pffff9").replace(b"2.000000", b"2.01"), "svg")
    assert not plotting.same_figure(svg, svg.replace(b"2.000000", b"2.1"), "svg")       # 0.1 pt
    assert not plotting.same_figure(svg, svg.replace(b"<desc>t", b"<desc>u"), "svg")   # the alt text
    assert not plotting.same_figure(b"%PDF-1", b"%PDF-2", "pdf")


def _notebook(png: bytes) -> dict:
    data = {"image/png": base64.b64encode(png).decode(), "text/plain": ["<Figure>"]}
    return {"cells": [{"cell_type": "code", "id": "c1", "source": ["plot()"], "metadata": {},
                       "outputs": [{"output_type": "display_data", "data": data, "metadata": {}}]}],
            "metadata": {}, "nbformat": 4, "nbformat_minor": 5}


def _inline_pngs():
    """An inline figure, the same with one anti-aliased pixel one level off (what round-off does), and with a
    visible speck."""
    from PIL import Image

    fig = _figure()
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=90)
    plt.close(fig)
    base = np.array(Image.open(io.BytesIO(buf.getvalue())).convert("RGBA"))
    one = base.copy()
    one[10, 10, 1] ^= 1
    speck = base.copy()
    speck[10:14, 10:14, :3] = 0
    out = []
    for arr in (base, one, speck):
        b = io.BytesIO()
        Image.fromarray(arr).save(b, format="png")
        out.append(b.getvalue())
    return out


def test_embedded_images_that_only_moved_by_round_off_keep_their_bytes():
    base, one, speck = _inline_pngs()
    assert base != one
    stored = _notebook(base)
    keep = stored["cells"][0]["outputs"][0]["data"]["image/png"]
    same = _notebook(one)
    assert execution.keep_unchanged_images(same, stored) == 1
    assert same["cells"][0]["outputs"][0]["data"]["image/png"] == keep
    changed = _notebook(speck)
    assert execution.keep_unchanged_images(changed, stored) == 0
    assert changed["cells"][0]["outputs"][0]["data"]["image/png"] != keep
    other_source = _notebook(one)
    other_source["cells"][0]["source"] = ["plot(other)"]
    assert execution.keep_unchanged_images(other_source, stored) == 0


def test_records_are_written_at_their_stated_precision_and_kept_when_equal(tmp_path):
    t = np.arange(2000) / 5000.0
    x = 168.0 * np.sin(2 * np.pi * 73.3 * t) * np.exp(-t)
    path = rs.write_record(tmp_path / "r.csv", t, x, "acceleration", "m/s^2", {"source": "SYNTHETIC test"})
    q = rs.signal_resolution(x)
    assert q == pytest.approx(1e-4) and rs.RECORD_SIGNAL_DIGITS == 7
    body = [line.split(",")[1] for line in path.read_text().splitlines() if line[:1].isdigit()]
    assert all(len(v.split(".")[1]) == 4 for v in body if "." in v) and "-0.0000" not in body
    assert np.abs(rs.read_record(path).x - x).max() <= 0.5 * q * (1 + 1e-9)
    os.utime(path, (OLD, OLD))
    before = (path.read_bytes(), path.stat().st_mtime_ns)
    rs.write_record(path, t, x * (1 + 1e-12), "acceleration", "m/s^2", {"source": "SYNTHETIC test"})
    tipped = x.copy()
    k = 7
    tipped[k] = (np.floor(x[k] / q) + 0.5) * q            # a sample on a rounding boundary ...
    rs.write_record(path, t, tipped, "acceleration", "m/s^2", {"source": "SYNTHETIC test"})
    rs.write_record(path, t, tipped + np.where(np.arange(t.size) == k, 1e-12, 0.0), "acceleration", "m/s^2",
                    {"source": "SYNTHETIC test"})        # ... that round-off tips the other way
    assert (path.read_bytes(), path.stat().st_mtime_ns) == before
    changed = x + np.where(np.arange(t.size) == k, 10 * q, 0.0)
    rs.write_record(path, t, changed, "acceleration", "m/s^2", {"source": "SYNTHETIC test"})
    assert path.read_bytes() != before[0]
    rs.write_record(path, t, changed, "acceleration", "m/s^2", {"source": "another source"})
    assert "another source" in path.read_text()
    # a record stored with more digits than it has is rewritten at the stated precision
    path.write_text(path.read_text().replace(",0.0000\n", ",0.00000001\n"))
    rs.write_record(path, t, changed, "acceleration", "m/s^2", {"source": "another source"})
    assert ",0.00000001\n" not in path.read_text() and ",0.0000\n" in path.read_text()


def test_write_if_changed(tmp_path):
    p = tmp_path / "a.txt"
    assert write_if_changed(p, "1.0\n") and not write_if_changed(p, "1.0\n")
    assert not write_if_changed(p, "1.0000001\n", same=lambda a, b: abs(float(a) - float(b)) < 1e-6)
    assert p.read_text() == "1.0\n"
    assert write_if_changed(p, "2.0\n", same=lambda a, b: abs(float(a) - float(b)) < 1e-6)
    assert p.read_text() == "2.0\n"


def test_mesh_convergence_figure_draws_round_off_on_the_floor():
    import pandas as pd
    from bitlab.vibration import figures

    idx = pd.Index([16, 32, 64, 128], name="elements")
    rods = pd.DataFrame({"rel. error f1": [4e-4, 1e-4, 2.5e-5, 6e-6], "rel. error f3": [1e-2, 2.5e-3, 6e-4, 1.6e-4]},
                        index=idx)
    lateral = pd.DataFrame({"rel. error f1": [2.4e-5, 1.5e-6, 6.6e-8, -2.5e-8],
                            "rel. error f3": [1.9e-4, 1.2e-5, 7.4e-7, 4.6e-8]}, index=idx)
    fig = figures.frequency_convergence_figure({"axial": rods, "torsional": rods, "lateral": lateral})
    try:
        floor = figures.MESH_ERROR_FLOOR
        data = [ln for ln in fig.axes[1].get_lines() if ln.get_label().startswith("lateral")]
        assert all(np.min(ln.get_ydata()) >= floor for ln in data)
        assert np.sum(np.concatenate([ln.get_ydata() for ln in data]) == floor) == 5
        assert any("round-off floor 2e-6" in t.get_text() for t in fig.axes[1].get_legend().get_texts())
        assert not any("round-off" in t.get_text() for t in fig.axes[0].get_legend().get_texts())
    finally:
        plt.close(fig)
    with pytest.raises(ValueError, match="floor"):
        figures.frequency_convergence_figure({"axial": rods, "torsional": rods, "lateral": lateral}, floor=0.0)
