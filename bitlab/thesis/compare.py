"""Side-by-side tables: the thesis's number, bitlab's number and their difference."""
from __future__ import annotations

import numpy as np
import pandas as pd

from ..fe import analytic

from .. import data as thesis_data
from ..fe.models import chevallier_bha, thesis_drillstring

__all__ = ["chevallier_table", "frequency_table", "mesh_convergence", "rod_checks", "side_by_side", "small"]


def side_by_side(index, thesis, bitlab, index_name: str = "mode", unit: str = "Hz", decimals: int = 3) -> pd.DataFrame:
    """A table with columns ``thesis``, ``bitlab``, ``difference`` and ``relative %``."""
    th = np.asarray(thesis, dtype=float)
    bl = np.asarray(bitlab, dtype=float)
    df = pd.DataFrame({f"thesis ({unit})": th, f"bitlab ({unit})": np.round(bl, decimals),
                       f"bitlab - thesis ({unit})": np.round(bl - th, decimals),
                       "relative (%)": np.round(100 * (bl / th - 1), 2)},
                      index=pd.Index(index, name=index_name))
    return df


def frequency_table(mode: str, string=None) -> pd.DataFrame:
    """Tables 6-1 (new model), 6-4 and 6-7 against bitlab's FE model."""
    string = string or thesis_drillstring()
    ref = thesis_data.natural_frequencies(mode)
    f = string.natural_frequencies(mode)[: len(ref)]
    return side_by_side(ref.index, ref.to_numpy(), f)


def chevallier_table() -> pd.DataFrame:
    """Chevallier's column of Table 6-1 against bitlab's reading of section 4.3 (and the new model)."""
    ref = thesis_data.load_table("6-1")
    f = chevallier_bha().natural_frequencies("lateral")[:9]
    df = side_by_side(ref["mode"], ref["chevallier_hz"], f, decimals=2)
    df["new model, bitlab (Hz)"] = np.round(thesis_drillstring().natural_frequencies("lateral")[:9], 2)
    return df


def rod_checks(length_m: float = 38.4) -> pd.DataFrame:
    """Eqs. (6-1)..(6-4) and the exact (2k-1)c/4L against the FE first torsional and axial modes."""
    s = thesis_drillstring()
    stated = thesis_data.text_values()
    rows = []
    for mode, modulus in (("torsional", 79.3e9), ("axial", 207e9)):
        rows.append({"mode": mode,
                     "thesis eq. 6-2/6-4 (Hz)": stated[f"eq_6-{2 if mode == 'torsional' else 4}_{mode}_estimate_hz"],
                     "one-element estimate (Hz)": round(analytic.one_element_rod_estimate_hz(length_m, modulus, 7833.0), 2),
                     "exact c/4L (Hz)": round(float(analytic.rod_fixed_free_frequencies_hz(length_m, modulus, 7833.0, 1)[0]), 3),
                     "FE, 16 elements (Hz)": round(float(s.natural_frequencies(mode)[0]), 3),
                     "thesis table (Hz)": float(thesis_data.natural_frequencies(mode).iloc[0])})
    return pd.DataFrame(rows).set_index("mode")


def mesh_convergence(mode: str, n_elements=(16, 32, 64, 128), n_modes: int = 3) -> pd.DataFrame:
    """FE frequencies of the thesis string for refined meshes, against the exact rod solution
    (axial, torsional) or the finest mesh (lateral, no closed form with stabilisers)."""
    rows = []
    for n in n_elements:
        f = thesis_drillstring(n).natural_frequencies(mode)[:n_modes]
        rows.append(f)
    rows = np.array(rows)
    if mode in ("axial", "torsional"):
        modulus = 207e9 if mode == "axial" else 79.3e9
        exact = analytic.rod_fixed_free_frequencies_hz(38.4, modulus, 7833.0, n_modes)
        ref_name = "exact"
    else:
        exact = thesis_drillstring(max(n_elements) * 4).natural_frequencies(mode)[:n_modes]
        ref_name = f"{max(n_elements) * 4} elements"
    df = pd.DataFrame(rows, index=pd.Index(n_elements, name="elements"),
                      columns=[f"f{k + 1} (Hz)" for k in range(n_modes)])
    for k in range(n_modes):
        df[f"rel. error f{k + 1}"] = rows[:, k] / exact[k] - 1
    df.attrs["reference"] = ref_name
    df.attrs["exact"] = exact
    return df


def small(x: float, floor: float = 1e-12) -> str:
    """A round-off-sized number for printing: ``"< floor"`` below ``floor``, else one significant digit.

    Keeps notebook outputs stable (nbval) where the exact round-off would vary.
    """
    return f"< {floor:.0e}" if abs(x) < floor else f"{x:.0e}"
