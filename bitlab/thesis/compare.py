"""Side-by-side tables: the thesis's number, bitlab's number and their difference (notebooks 03-05).

Frequencies against Tables 6-1, 6-4, 6-7 and eqs. 6-1..6-4 (:func:`frequency_table`, :func:`rod_frequency_tables`,
:func:`rod_checks`, :func:`chevallier_table`), mesh convergence against closed forms (:func:`frequency_convergence`,
:func:`convergence_orders`), and independent methods side by side (:func:`impulse_method_table`,
:func:`time_domain_table`). The steel constants are read from :data:`bitlab.fe.drillstring.STEEL` (Table 4-1,
eq. 6-2) and the length from :data:`bitlab.fe.models.LENGTH_M` (section 4.4), never retyped.
"""
from __future__ import annotations

import numpy as np
import pandas as pd

from .. import data as thesis_data
from ..defaults import DEFAULT_DAMPING_RATIO
from ..fe import analytic
from ..fe.drillstring import STEEL
from ..fe.models import LENGTH_M, chevallier_bha, thesis_drillstring
from ..vibration.excitation import even_row
from ..vibration.response import impulse_response_modal, impulse_response_state_space
from ..vibration.time_domain import method_comparison

__all__ = ["ORDER_FIT_FLOOR", "TIME_DOMAIN_CASES", "chevallier_rms_differences", "chevallier_table", "convergence_orders",
           "frequency_convergence", "frequency_table", "impulse_method_table", "literal_chevallier_error",
           "rod_checks", "rod_frequency_tables", "side_by_side", "small", "time_domain_table",
           "within_printed_precision"]

#: The rod modulus of each motion: E for axial, G for torsional motion (Pa), of :data:`STEEL`.
_ROD_MODULUS = {"axial": STEEL.youngs_modulus_pa, "torsional": STEEL.shear_modulus_pa}
#: Thesis tables of the first frequencies of each motion.
_TABLES = {"lateral": "6-1", "torsional": "6-4", "axial": "6-7"}


def side_by_side(index, thesis, bitlab, index_name: str = "mode", unit: str = "Hz", decimals: int = 3) -> pd.DataFrame:
    """A table with columns ``thesis``, ``bitlab``, ``difference`` and ``relative %``.

    Parameters
    ----------
    index : sequence
        Row labels (e.g. mode numbers).
    thesis, bitlab : array_like
        The thesis's and bitlab's values, in ``unit``.
    index_name : str, default "mode"
        Name of the index.
    unit : str, default "Hz"
        Unit shown in the column names.
    decimals : int, default 3
        Decimals of the bitlab and difference columns.
    """
    th = np.asarray(thesis, dtype=float)
    bl = np.asarray(bitlab, dtype=float)
    df = pd.DataFrame({f"thesis ({unit})": th, f"bitlab ({unit})": np.round(bl, decimals),
                       f"bitlab - thesis ({unit})": np.round(bl - th, decimals),
                       "relative (%)": np.round(100 * (bl / th - 1), 2)},
                      index=pd.Index(index, name=index_name))
    return df


def frequency_table(motion: str, drillstring=None) -> pd.DataFrame:
    """Tables 6-1 (new model), 6-4 and 6-7 against bitlab's FE model.

    Parameters
    ----------
    motion : str
        "axial", "torsional" or "lateral" (Tables 6-1, 6-4, 6-7).
    drillstring : Drillstring, optional
        The FE model; default :func:`bitlab.fe.models.thesis_drillstring`.
    """
    drillstring = drillstring or thesis_drillstring()
    ref = thesis_data.natural_frequencies(motion)
    f = drillstring.natural_frequencies(motion)[: len(ref)]
    return side_by_side(ref.index, ref.to_numpy(), f)


def chevallier_table() -> pd.DataFrame:
    """Chevallier's column of Table 6-1 against bitlab's reading of section 4.3 (and the new model)."""
    ref = thesis_data.load_table("6-1")
    f = chevallier_bha().natural_frequencies("lateral")[:9]
    df = side_by_side(ref["mode"], ref["chevallier_hz"], f, decimals=2)
    df["new model, bitlab (Hz)"] = np.round(thesis_drillstring().natural_frequencies("lateral")[:9], 2)
    return df


def rod_checks(length_m: float = LENGTH_M) -> pd.DataFrame:
    """Eqs. (6-1)..(6-4) and the exact (2k-1)c/4L against the FE first torsional and axial modes.

    The moduli and the density are those of :data:`bitlab.fe.drillstring.STEEL` (Table 4-1, eq. 6-2);
    ``length_m`` defaults to the new model's 38.4 m (section 4.4). Frequencies in Hz.

    Parameters
    ----------
    length_m : float, default 38.4
        Length of the rod, m.
    """
    s = thesis_drillstring()
    stated = thesis_data.text_values()
    rho = STEEL.density_kgm3
    rows = []
    for mode in ("torsional", "axial"):
        modulus = _ROD_MODULUS[mode]
        rows.append({"mode": mode,
                     "thesis eq. 6-2/6-4 (Hz)": stated[f"eq_6-{2 if mode == 'torsional' else 4}_{mode}_estimate_hz"],
                     "one-element estimate (Hz)": round(analytic.one_element_rod_estimate_hz(length_m, modulus, rho), 2),
                     "exact c/4L (Hz)": round(float(analytic.rod_fixed_free_frequencies_hz(length_m, modulus, rho, 1)[0]), 3),
                     "FE, 16 elements (Hz)": round(float(s.natural_frequencies(mode)[0]), 3),
                     "thesis table (Hz)": float(thesis_data.natural_frequencies(mode).iloc[0])})
    return pd.DataFrame(rows).set_index("mode")


def frequency_convergence(motion: str, n_elements=(16, 32, 64, 128), n_modes: int = 3) -> pd.DataFrame:
    """FE frequencies of the thesis string for refined meshes, against the exact rod solution
    (axial, torsional) or the finest mesh (lateral, no closed form with stabilisers).

    Parameters
    ----------
    motion : str
        "axial", "torsional" (against the exact rod) or "lateral" (against a 4x finer mesh).
    n_elements : sequence of int, default (16, 32, 64, 128)
        Element counts of the thesis string.
    n_modes : int, default 3
        Frequencies compared per mesh.
    """
    rows = []
    for n in n_elements:
        f = thesis_drillstring(n).natural_frequencies(motion)[:n_modes]
        rows.append(f)
    rows = np.array(rows)
    if motion in ("axial", "torsional"):
        exact = analytic.rod_fixed_free_frequencies_hz(LENGTH_M, _ROD_MODULUS[motion], STEEL.density_kgm3, n_modes)
        ref_name = "exact"
    else:
        exact = thesis_drillstring(max(n_elements) * 4).natural_frequencies(motion)[:n_modes]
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

    Parameters
    ----------
    x : float
        The number (any unit).
    floor : float, default 1e-12
        Below ``abs(x) < floor`` the text is ``"< floor"``.
    """
    return f"< {floor:.0e}" if abs(x) < floor else f"{x:.0e}"


def within_printed_precision(table: pd.DataFrame, decimals: int, unit: str = "Hz") -> bool:
    """Whether every ``bitlab - thesis`` difference of a :func:`side_by_side` table is within half the last
    printed digit of the thesis, 0.5 10^-decimals (plus 1e-9 for binary round-off).

    Parameters
    ----------
    table : pandas.DataFrame
        From :func:`frequency_table` (or :func:`side_by_side`).
    decimals : int
        Decimals the thesis prints (Table 6-1: 2; Tables 6-4, 6-7: 1).
    unit : str
        Unit in the column name.
    """
    return bool((table[f"bitlab - thesis ({unit})"].abs() <= 0.5 * 10.0 ** -decimals + 1e-9).all())


def rod_frequency_tables(drillstring=None) -> pd.DataFrame:
    """Tables 6-4 (torsional) and 6-7 (axial) against bitlab side by side, columns grouped by table (Hz).

    Parameters
    ----------
    drillstring : Drillstring, optional
        The model compared (default :func:`bitlab.thesis_drillstring`).
    """
    return pd.concat({f"{mode} (Table {_TABLES[mode]})": frequency_table(mode, drillstring)
                      for mode in ("torsional", "axial")}, axis=1)


def literal_chevallier_error(element_length_m: float | None = None) -> str:
    """The error the literal reading of Table 4-1 (80 elements of ``element_length_m`` m, default Table 4-1's
    2.4 m) raises.

    The literal 192 m string buckles under its 10 kN compression; returns the ValueError's message, or ""
    if the model turns out stable.

    Parameters
    ----------
    element_length_m : float, optional
        Length of each of the 80 elements, m (default Table 4-1's 2.4 m).
    """
    if element_length_m is None:
        element_length_m = thesis_data.chevallier_properties("drill_collars")["element_length"]
    try:
        chevallier_bha(element_length_m=element_length_m).natural_frequencies("lateral")
    except ValueError as err:
        return str(err)
    return ""


def chevallier_rms_differences(table: pd.DataFrame) -> dict:
    """RMS difference (Hz) of bitlab's reading and of the new model from Chevallier's column of Table 6-1.

    Parameters
    ----------
    table : pandas.DataFrame
        :func:`chevallier_table`.

    Returns
    -------
    dict
        ``{"bitlab_reading_hz": ..., "new_model_hz": ...}``.
    """
    def rms(col):
        return float(np.sqrt(np.mean((table[col] - table["thesis (Hz)"]) ** 2)))
    return {"bitlab_reading_hz": rms("bitlab (Hz)"), "new_model_hz": rms("new model, bitlab (Hz)")}


#: Relative frequency errors below this are at the eigen-solve's round-off floor and left out of an order fit:
#: the lateral model's stiffness spans about ten orders of magnitude, and its 128-element error of f1 (about
#: 5e-8) changes sign from one BLAS kernel to another (:data:`bitlab.fe.analytic.FREQUENCY_ERROR_FLOOR`, the
#: floor Figure 3.1 draws).
ORDER_FIT_FLOOR = analytic.FREQUENCY_ERROR_FLOOR


def convergence_orders(conv: dict, length_m: float = LENGTH_M, modes_k=(1, 2, 3), floor: float = ORDER_FIT_FLOOR) -> dict:
    """Observed order of convergence of each mode's frequency with the element length h = L / n_e.

    Only meshes whose error is above ``floor`` enter the fit (at least two are needed; else NaN).

    Parameters
    ----------
    conv : dict
        Motion -> :func:`frequency_convergence` table.
    length_m : float
        Length of the string (m), default 38.4 m (section 4.4).
    modes_k : tuple of int
        Mode numbers.
    floor : float, default ``ORDER_FIT_FLOOR``
        Relative errors at or below this are left out (round-off).

    Returns
    -------
    dict
        Motion -> list of orders p in error ~ h^p (:func:`bitlab.fe.analytic.observed_order`).
    """
    out = {}
    for motion, df in conv.items():
        h = length_m / df.index.to_numpy()
        orders = []
        for k in modes_k:
            e = df[f"rel. error f{k}"].abs().to_numpy()
            keep = e > floor
            orders.append(analytic.observed_order(h[keep], e[keep]) if keep.sum() >= 2 else float("nan"))
        out[motion] = orders
    return out


def impulse_method_table(drillstring, t_s=None, damping_ratio: float = DEFAULT_DAMPING_RATIO) -> pd.DataFrame:
    """Modal superposition against state space after a unit impulse at the bit, every motion (section 3.6).

    Parameters
    ----------
    drillstring : bitlab.Drillstring
        The FE model.
    t_s : array, optional
        Times (s); default 201 points over 0.5 s.
    damping_ratio : float
        Modal damping ratio of every mode.

    Returns
    -------
    pandas.DataFrame
        Indexed by ``mode``: modes kept, E(0+) (J, text), the largest total-energy difference relative to
        the peak (text via :func:`small`) and whether it is within 1e-9.
    """
    t = np.linspace(0.0, 0.5, 201) if t_s is None else np.asarray(t_s, dtype=float)
    rows = []
    for motion in ("lateral", "torsional", "axial"):
        m = drillstring.modal(motion)
        a = impulse_response_modal(m, t, damping_ratio)
        b = impulse_response_state_space(m, t, damping_ratio)
        diff = np.abs(a.total - b.total).max()
        rows.append({"mode": motion, "modes kept": m.n_modes, "E(0+) (J)": f"{a.total[0]:.6e}",
                     "max |E_modal - E_ss| / max E": small(diff / a.total.max(), 1e-11),
                     "agree to 1e-9": bool(diff <= 1e-9 * a.total.max())})
    return pd.DataFrame(rows).set_index("mode")


#: The cases of notebook 05's comparison of the closed form with the time-domain references:
#: (motion, angles in deg, rpm); the 6-insert rows are arbitrary feasible rows, not thesis rows.
TIME_DOMAIN_CASES = (("lateral", tuple(even_row(20)), 150.0), ("torsional", (0, 50, 101, 132, 148, 268.0), 60.0),
                     ("axial", (0, 14, 86, 169, 274, 299.0), 150.0))


def time_domain_table(drillstring, cases=TIME_DOMAIN_CASES) -> pd.DataFrame:
    """The closed-form steady state against state-space quadrature and lsim (section 5.5; notebook 05).

    Parameters
    ----------
    drillstring : bitlab.Drillstring
        The FE model.
    cases : tuple
        (motion, angles in deg, rpm) per row.

    Returns
    -------
    pandas.DataFrame
        Indexed by ``case``: both steady RMS energies (J, 10 digits, text), their relative difference
        (text via :func:`small`) and lsim's relative error after 30 revolutions
        (:func:`bitlab.vibration.time_domain.method_comparison`).
    """
    rows = []
    for motion, angles, rpm in cases:
        angles = np.asarray(angles, dtype=float)
        d = method_comparison(drillstring, motion, angles, rpm)
        rows.append({"case": f"{motion}, {len(angles)} inserts, {rpm:g} rpm",
                     "closed form (J)": f"{d['steady closed form (J)']:.10g}",
                     "state-space quadrature (J)": f"{d['steady state-space quadrature (J)']:.10g}",
                     "rel. diff": small(d["steady rel. diff"], 1e-10),
                     "rev 30: lsim / closed form - 1": f"{d['lsim rel. diff']:.1e}"})
    return pd.DataFrame(rows).set_index("case")
