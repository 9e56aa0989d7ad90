"""The answer-first blocks that open the chapter notebooks: their numbers against closed forms and a second path."""
import json
import math
import re

import pytest

import bitlab
from bitlab import paths
from bitlab.thesis import claims, findings, summary
from bitlab.vibration import chapter2


def _numbers(text):
    return [float(x) for x in re.findall(r"-?\d+(?:\.\d+)?", text)]


@pytest.mark.parametrize("notebook", sorted(findings.NOTEBOOK_CLAIMS))
def test_claims_block_states_every_verdict_of_its_claims(notebook):
    text = findings.claims_findings(notebook)
    table = claims.claims_table(summary.chapter6_table())
    mine = table[table["claim"].str.startswith(findings.NOTEBOOK_CLAIMS[notebook])]
    bullets = [line for line in text.splitlines() if line.startswith("- ")]
    assert len(bullets) == len(mine) == len(findings.NOTEBOOK_CLAIMS[notebook])
    for bullet, row in zip(bullets, mine.itertuples()):
        assert row.claim in bullet and f"**{row.verdict}**" in bullet and row.bitlab in bullet


def test_claims_block_refuses_an_unknown_notebook():
    with pytest.raises(ValueError, match=r"notebook='06'.*'04', '05', '08', '09'"):
        findings.claims_findings("06")


def test_element_block_gives_the_theoretical_convergence_orders():
    text = findings.element_findings()
    orders = re.search(r"refinement: axial ([\d.]+); torsional ([\d.]+); lateral ([\d.]+)", text)
    assert tuple(map(float, orders.groups())) == (2.0, 2.0, 4.0)     # linear rods h^2, cubic beam h^4
    assert "2 zero eigenvalues" in text and "are symmetric" in text and "3 of 3 motions" in text


def test_damping_block_two_insert_reductions_against_a_direct_evaluation():
    s = bitlab.thesis_drillstring()
    text = findings.damping_findings(s)
    rpm = float(re.search(r"at ([\d.]+) rpm the best", text).group(1))
    sweep = chapter2.two_insert_sweep(s, rpm=rpm).summary()
    for motion in ("lateral", "torsional", "axial"):
        shown = float(re.search(rf"{motion} ([\d.]+) %", text).group(1))
        theta = sweep.loc[motion].iloc[0]
        direct = 100 * (1 - bitlab.energy_rms(s, motion, [0.0, theta], rpm) / bitlab.energy_rms(s, motion, [0.0, 180.0], rpm))
        assert shown == pytest.approx(direct, abs=0.05) and shown > 0      # the even row is not the quietest
    assert "< 1e-12 of a single impulse" in text


def test_bearing_block_static_rating_meets_its_iso76_definition():
    text = findings.bearing_criteria_findings()
    stress = float(re.search(r"carries ([\d.]+) MPa against the 4000 MPa", text).group(1))
    assert abs(stress / 4000.0 - 1.0) < 0.01                  # ISO 76 defines C0 at 4000 MPa on the inner race
    iso, ansi = map(float, re.search(r"b_m = 1: ([\d.]+) and ([\d.]+) lbf", text).groups())
    assert iso == pytest.approx(ansi, rel=1e-4)


def test_rig_block_test_hours_from_the_weibull_closed_form():
    text = findings.rig_findings(n_cones=4, confidence=0.9, weibull_slope=1.5)
    hours = float(re.search(r"for (\d+) h each", text).group(1))
    # zero-failure demonstration: n (t / eta)^beta = -ln(1 - C), with L10 = eta (-ln 0.9)^(1/beta), L10 = 200 h
    closed = 200.0 * (math.log(1 / 0.1) / (4 * math.log(1 / 0.9))) ** (1 / 1.5)
    assert hours == round(closed)
    with pytest.raises(ValueError, match="n_cones"):
        findings.rig_findings(n_cones=0)


@pytest.mark.parametrize("name", ["02", "03", "04", "05", "07", "08", "09", "10"])
def test_the_findings_block_is_the_first_output_of_its_notebook(name):
    path = next(paths.ROOT.glob(f"notebooks/{name}-*.ipynb"))
    nb = json.loads(path.read_text())
    shown = [c for c in nb["cells"] if c["cell_type"] == "code" and c.get("outputs")
             and "parameters" not in c["metadata"].get("tags", [])]
    first = "".join(shown[0]["outputs"][0]["data"]["text/markdown"])
    assert first.startswith("**What this chapter finds**")
