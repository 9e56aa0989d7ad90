"""Stored results at the precision they have (issue "Green and clean on any machine"): the table writer of the
studies rounds each quantity as a single record is rounded, and the committed result files are at it."""
from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from bitlab import paths
from bitlab.records import (ENERGY_DIGITS, STORED_DECIMALS, TABLE_DECIMALS, at_stored_precision,
                            table_at_stored_precision)
from bitlab.thesis.search_evidence import write_result


def _table():
    return pd.DataFrame({"motion": ["axial", "lateral", "torsional"], "seed": [0, 1, 2],
                         "reduction_pct": [62.729278997231475, -0.000012, np.nan],
                         "energy_j": [0.0026418548508292, 1234567.891, 3.3e-9],
                         "seconds": [1.26, 12.3456, 0.04], "angles_deg": ["0 120 240"] * 3,
                         "flag": [True, False, True]})


def test_table_rounds_each_quantity_as_a_record_is_rounded():
    t = table_at_stored_precision(_table())
    assert t["reduction_pct"].iloc[0] == 62.7293 and math.isnan(t["reduction_pct"].iloc[2])
    assert math.copysign(1.0, t["reduction_pct"].iloc[1]) == 1.0          # no "-0.0" in a file
    assert list(t["energy_j"]) == [0.002641855, 1234568.0, 3.3e-9]
    assert list(t["seconds"]) == [1.3, 12.3, 0.0]
    for i, row in _table().iterrows():                                   # row by row, the record's rounding
        rec = at_stored_precision(row.to_dict())
        for key in ("energy_j", "seconds"):
            assert t[key].iloc[i] == rec[key]
    assert list(t["seed"]) == [0, 1, 2] and list(t["flag"]) == [True, False, True]
    assert list(t["angles_deg"]) == ["0 120 240"] * 3


def test_write_result_writes_the_rounded_table(tmp_path):
    path = write_result(_table(), tmp_path / "study.csv", "a test")
    text = path.read_text()
    assert "62.7293," in text and "62.72927" not in text and "0.002641855," in text
    assert (tmp_path / "study.provenance.json").exists()


@pytest.mark.parametrize("name", ["best_known_rows", "chapter6_converged_optima", "optimiser_comparison",
                                  "physical_optima", "physical_optima_extra_seeds", "seed_agreement",
                                  "seed_agreement_best", "seed_agreement_vnd", "physical_duration_map",
                                  "physical_best_known", "physical_optima_long", "physical_optima_auto",
                                  "seed_agreement_auto"])
def test_committed_results_are_at_their_precision(name):
    stored = pd.read_csv(paths.RESULTS / f"{name}.csv")
    again = table_at_stored_precision(stored)
    for column in stored.columns:
        if column in STORED_DECIMALS or column in TABLE_DECIMALS or str(column).endswith("energy_j"):
            assert stored[column].equals(again[column]), f"{name}.csv: {column} has more digits than it keeps"
    assert ENERGY_DIGITS == 7
