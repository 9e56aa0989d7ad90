"""Published numbers of the thesis, read from ``data/thesis/`` (see its PROVENANCE.md).

The one reader of transcribed tables: every module and notebook takes thesis numbers through here,
and every table is read one way, by :func:`read_csv`: UTF-8 with or without a byte-order mark, spaces
around names and text values ignored, a file that cannot be parsed refused with a ``ValueError``
naming it.
"""
from __future__ import annotations

from fractions import Fraction
from pathlib import Path

import pandas as pd

from . import paths

__all__ = ["bearing_load_equations", "bit_specification", "chevallier_properties", "estimates", "load_table",
           "natural_frequencies", "new_model_settings", "operating_point", "read_csv", "table_path", "text_values"]


def read_csv(path, **kwargs) -> pd.DataFrame:
    """A transcribed CSV as a DataFrame: BOM and spaces around header names and text cells removed.

    Parameters
    ----------
    path : str or pathlib.Path
        The CSV file; ``ValueError`` if it does not exist or cannot be read as UTF-8 CSV.
    **kwargs
        Passed to :func:`pandas.read_csv`.
    """
    path = Path(path)
    if not path.exists():
        raise ValueError(f"path = {str(path)!r} does not exist")
    try:
        df = pd.read_csv(path, encoding="utf-8-sig", skipinitialspace=True, **kwargs)
    except (UnicodeDecodeError, pd.errors.ParserError, pd.errors.EmptyDataError) as exc:
        raise ValueError(f"{path.name}: cannot be read as a UTF-8 CSV table ({exc})") from None
    df.columns = [str(c).strip() for c in df.columns]
    if len(set(df.columns)) != len(df.columns):
        raise ValueError(f"{path.name}: repeated column names {list(df.columns)}")
    for c in df.columns:
        if not pd.api.types.is_numeric_dtype(df[c]):
            df[c] = df[c].map(lambda v: v.strip() if isinstance(v, str) else v)
    return df


def estimates(name: str) -> dict:
    """Values of ``data/estimates/<name>.csv`` (numbers bitlab needs that the thesis does not print).

    Parameters
    ----------
    name : str
        The file's stem, e.g. ``"bearing_steel"``.

    Returns
    -------
    dict
        Quantity -> value (float, in the row's unit; see the file's ``basis`` column for the source).

    Examples
    --------
    >>> estimates("bearing_steel")["poissons_ratio"]
    0.3
    """
    folder = paths.DATA / "estimates"
    if not (folder / f"{name}.csv").exists():
        known = sorted(p.stem for p in folder.glob("*.csv"))
        raise ValueError(f"name = {name!r} is not in data/estimates; allowed: {known}")
    df = read_csv(folder / f"{name}.csv")
    return {q: float(v) for q, v in zip(df["quantity"], df["value"])}


def table_path(table: str):
    """The CSV of thesis table ``table`` (e.g. ``"6-1"``, or a full stem such as ``"6-2-to-6-11_patterns"``);
    ``ValueError`` if none.

    Parameters
    ----------
    table : str
        The thesis table number (``"6-1"``) or a full file stem (``"6-2-to-6-11_patterns"``).
    """
    exact = paths.THESIS_DATA / f"table_{table}.csv"
    matches = [exact] if exact.exists() else sorted(paths.THESIS_DATA.glob(f"table_{table}_*.csv"))
    if not matches:
        known = sorted(p.name.split("_")[1] for p in paths.THESIS_DATA.glob("table_*.csv"))
        raise ValueError(f"table = {table!r} is not transcribed; allowed: {known}")
    return matches[0]


def load_table(table: str, **kwargs) -> pd.DataFrame:
    """Thesis table ``table`` (:func:`table_path`) as a DataFrame, exactly as transcribed; ``kwargs`` go to
    :func:`read_csv` (e.g. ``dtype``).

    Parameters
    ----------
    table : str
        The thesis table, e.g. ``"6-1"`` or a full file stem (:func:`table_path`).
    **kwargs
        Passed to :func:`read_csv` (and so to :func:`pandas.read_csv`), e.g. ``dtype``.
    """
    return read_csv(table_path(table), **kwargs)


def natural_frequencies(motion: str) -> pd.Series:
    """Published natural frequencies of the 16-element model (Tables 6-1, 6-4, 6-7), Hz by mode number.

    Parameters
    ----------
    motion : {"lateral", "torsional", "axial"}
        The motion whose published frequencies are returned.
    """
    table = {"lateral": "6-1", "torsional": "6-4", "axial": "6-7"}
    if motion not in table:
        raise ValueError(f"motion = {motion!r} is not one of {sorted(table)}")
    df = load_table(table[motion])
    return df.set_index("mode")["new_model_hz"]


def bearing_load_equations() -> pd.DataFrame:
    """The loads printed as eqs. (9-1)..(9-11) in lbf, indexed by equation number."""
    return read_csv(paths.THESIS_DATA / "eq_9-1-to-9-11_bearing_loads.csv", dtype={"equation": str}).set_index("equation")


def operating_point() -> dict:
    """Scalar settings stated in the thesis text (``operating_point.csv``): {quantity: float}.

    ``min_gap_deg`` (section 5.4), ``damping_ratio`` (5.5), ``required_life_h`` (8.2),
    ``bearing_bit_rpm`` (Table 8-5) and ``life_exponent_roller`` (Table 8-2's 10/3; values written as a
    fraction are read exactly, as the nearest float to the fraction).
    """
    df = read_csv(paths.THESIS_DATA / "operating_point.csv", dtype={"value": str})
    return {r.quantity: float(Fraction(r.value)) for r in df.itertuples()}


def text_values() -> dict:
    """Numbers stated in the thesis's running text, not in a table (``text_values.csv``): {quantity: float}.

    Returns
    -------
    dict
        ``eq_6-2_torsional_estimate_hz`` and ``eq_6-4_axial_estimate_hz`` (the one-element rod
        estimates of eqs. 6-2 and 6-4, Hz) and chapter 11's resonance example:
        ``resonance_example_inserts``, ``resonance_example_rpm``, ``resonance_example_excitation_hz``,
        ``resonance_example_reduction_pct``; and ``published_damping_ratio_max_pct``, the upper end of the
        1-65 % range of published damping ratios that section 2.2.5 cites (Brakel, 1986).
    """
    df = read_csv(paths.THESIS_DATA / "text_values.csv")
    return {r.quantity: float(r.value) for r in df.itertuples()}


def bit_specification(quantity: str, bound: str = "high") -> float:
    """One value of Table 8-1 in its printed unit (``bound`` "low" or "high").

    Parameters
    ----------
    quantity : str
        The row of ``data/thesis/table_8-1_bit_specifications.csv``.
    bound : {"low", "high"}
        Which end of the printed range.
    """
    df = load_table("8-1").set_index("quantity")
    if quantity not in df.index:
        raise ValueError(f"quantity = {quantity!r} is not in Table 8-1; allowed: {sorted(df.index)}")
    if bound not in ("low", "high"):
        raise ValueError(f"bound = {bound!r}; allowed: 'low' or 'high'")
    return float(df.loc[quantity, bound])


def new_model_settings() -> dict:
    """The new model of section 4.4 (``section_4-4_new_model.csv``): {quantity: float}, SI."""
    df = read_csv(paths.THESIS_DATA / "section_4-4_new_model.csv")
    return {r.quantity: float(r.value) for r in df.itertuples()}


def chevallier_properties(column: str) -> dict:
    """Table 4-1's properties of ``column`` ("drill_pipes" or "drill_collars"): {property: float}, SI.

    Parameters
    ----------
    column : {"drill_pipes", "drill_collars"}
        The column of Table 4-1.
    """
    df = load_table("4-1").set_index("property")
    if column not in df.columns:
        raise ValueError(f"column = {column!r}; allowed: {sorted(c for c in df.columns if c != 'unit')}")
    return {k: float(v) for k, v in df[column].items()}
