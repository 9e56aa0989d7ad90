"""The claims table of chapter 11: every verdict computed from the model against a stated tolerance."""
import dataclasses

import pandas as pd
import pytest

import bitlab
from bitlab import data, paths
from bitlab.thesis import claims
from bitlab.thesis.verdicts import NOT, PARTLY, REPRODUCED, Claim, first_that_holds, within


@pytest.fixture(scope="module")
def chapter6():
    return pd.read_csv(paths.RESULTS / "chapter6_reductions.csv", dtype={"table": str, "speeds": str})


def verdicts(table):
    return dict(zip(table["claim"], table["verdict"]))


def test_verdicts_and_their_counts(chapter6):
    t = claims.claims_table(chapter6)
    assert t["verdict"].value_counts().to_dict() == {REPRODUCED: 8, PARTLY: 4, NOT: 3}
    v = verdicts(t)
    assert v["Section 8.2: the bearings last the required 200 hours"] == NOT
    assert v["Table 8-5: lives 35 and 3 million revolutions"] == PARTLY
    row = t.set_index("claim").loc["Section 8.2: the bearings last the required 200 hours"]
    # the reason is written from the numbers: ISO 281 front life 181 h against 200 h is 9 % short
    assert "9 % short" in row["reason"] and row["bitlab"] == "181 h front (ISO 281)"
    assert all(isinstance(c, Claim) and c.tolerance >= 0 and c.rule for c in claims.CLAIMS)


def test_a_stiffer_model_breaks_the_frequency_claims(chapter6):
    """5 % stiffer steel moves every frequency by ~2.5 %: the frequency verdicts fall to 'partly'."""
    s = bitlab.thesis_drillstring()
    stiff = dataclasses.replace(s.segments[0].material, youngs_modulus_pa=1.05 * 207e9, shear_modulus_pa=1.05 * 79.3e9)
    s2 = dataclasses.replace(s, segments=(dataclasses.replace(s.segments[0], material=stiff),))
    base = verdicts(claims.claims_table(chapter6, claims=claims.CLAIMS[:2]))
    moved = verdicts(claims.claims_table(chapter6, drillstring=s2, claims=claims.CLAIMS[:2]))
    assert set(base.values()) == {REPRODUCED}
    assert set(moved.values()) == {PARTLY}


def test_a_changed_thesis_value_changes_the_verdict(chapter6, monkeypatch):
    """If Table 8-5 printed a front safety factor of 1.5, ISO 76's 1.23 would not reproduce it."""
    original = data.load_table

    def patched(table):
        df = original(table)
        if table == "8-5":
            df.loc[df["bearing"] == "front", "static_safety_factor"] = 1.5
        return df
    monkeypatch.setattr(data, "load_table", patched)
    s0 = [c for c in claims.CLAIMS if c.claim.startswith("Table 8-5: static")]
    row = claims.claims_table(chapter6, claims=tuple(s0)).iloc[0]
    assert row["verdict"] == NOT
    assert row["thesis"] == "2.8, 1.5" and row["reason"] == "ISO 76 gives 2.80 and 1.23"


def test_the_rules():
    assert within([0.004, -0.005], 0.005) and not within(0.0051, 0.005)
    assert first_that_holds(True, False) == REPRODUCED
    assert first_that_holds(False, True) == PARTLY
    assert first_that_holds(False, False) == NOT and first_that_holds(False) == NOT
