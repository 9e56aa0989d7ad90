"""Seal selection from the thesis's seal catalogue (Tables 9-4 and 9-5, section 9.9).

Two seals: a Parker 2-239 O-ring with a back-up ring (to 5,000 psi) and an S-profile
seal for high pressure and temperature (to 20,000 psi), each with elastomers rated
to a maximum temperature. :func:`select_seal` returns the lowest-rated seal that holds
the pressure and the elastomers that hold the temperature, or refuses with the limit
that is exceeded. SI in (Pa, deg C); psi and deg F at the edges through :mod:`bitlab.units`.
"""
from __future__ import annotations

from dataclasses import dataclass

import pandas as pd

from .. import paths
from ..data import read_csv
from ..units import celsius_to_fahrenheit, fahrenheit_to_celsius, pa_to_psi, psi_to_pa
from ..checks import check_real

__all__ = ["catalogue", "elastomers", "EXAMPLE_APPLICATIONS", "SealChoice", "seal_selection_table", "seal_table",
           "select_seal", "select_seal_psi_f"]

#: Example applications (name, gauge pressure psi, temperature F): bitlab's, spanning blasthole drilling
#: (hundreds of psi, section 8.2) to oil wells, and two beyond the catalogue's limits.
EXAMPLE_APPLICATIONS = (("blasthole, air-cooled", 300, 150), ("blasthole, hot rock", 500, 300),
                        ("oil well, 3 km", 4500, 250), ("oil well, HPHT", 15000, 350), ("geothermal", 3000, 390),
                        ("ultra-deep", 25000, 350), ("too hot", 3000, 450))


def catalogue() -> pd.DataFrame:
    """The seals (one row each) with their maximum pressure in psi and Pa."""
    df = read_csv(paths.THESIS_DATA / "table_9-4-9-5_seals.csv")
    df["max_pressure_pa"] = psi_to_pa(df["max_pressure_psi"])
    return df


def elastomers() -> pd.DataFrame:
    """Elastomers per seal with their maximum temperature in F and C."""
    df = read_csv(paths.THESIS_DATA / "table_9-4-9-5_elastomers.csv")
    df["max_temperature_c"] = fahrenheit_to_celsius(df["max_temperature_f"])
    return df


@dataclass(frozen=True)
class SealChoice:
    """The seal chosen for a pressure and temperature, with its margins (:func:`select_seal`).

    Parameters
    ----------
    seal : str
        The seal's name.
    max_pressure_psi : float
        Its rated pressure, psi.
    elastomers : tuple
        (name, max temperature F) of the elastomers that hold the temperature, best first.
    pressure_margin : float
        Rated / applied pressure (-).
    temperature_margin_c : float
        The best elastomer's limit minus the applied temperature, C.
    """

    seal: str
    max_pressure_psi: float
    elastomers: tuple          # (name, max temperature F) that hold the temperature, best first
    pressure_margin: float     # rated / applied pressure
    temperature_margin_c: float  # best elastomer's limit minus the applied temperature


def select_seal(pressure_pa: float, temperature_c: float) -> SealChoice:
    """The seal and elastomers for an application at ``pressure_pa`` (gauge, Pa) and ``temperature_c`` (C).

    Raises ``ValueError`` naming the exceeded limit: above 20,000 psi no seal of the
    catalogue holds; above 400 F no elastomer does.

    Parameters
    ----------
    pressure_pa : float
        Gauge pressure across the seal (Pa), >= 0.
    temperature_c : float
        Operating temperature (deg C), >= -273.15.
    """
    p = check_real("pressure_pa", pressure_pa, lo=0.0)
    t = check_real("temperature_c", temperature_c, lo=-273.15)
    seals = catalogue().sort_values("max_pressure_psi")
    ok = seals[seals["max_pressure_pa"] >= p]
    if ok.empty:
        top = seals["max_pressure_psi"].max()
        raise ValueError(f"pressure_pa = {p:.6g} Pa ({pa_to_psi(p):,.0f} psi) exceeds every seal of Tables 9-4/9-5; "
                         f"allowed: <= {top:,.0f} psi ({psi_to_pa(top):.4g} Pa)")
    el = elastomers()
    for _, s in ok.iterrows():
        cand = el[(el["seal"] == s["seal"]) & (el["max_temperature_c"] >= t)].sort_values("max_temperature_f",
                                                                                          ascending=False)
        if not cand.empty:
            return SealChoice(s["seal"], float(s["max_pressure_psi"]),
                              tuple((r.elastomer, float(r.max_temperature_f)) for r in cand.itertuples()),
                              float(s["max_pressure_pa"] / p) if p > 0 else float("inf"),
                              float(cand["max_temperature_c"].max() - t))
    tmax = el["max_temperature_f"].max()
    raise ValueError(f"temperature_c = {t:g} C ({celsius_to_fahrenheit(t):.0f} F) exceeds every elastomer of the "
                     f"seals that hold {pa_to_psi(p):,.0f} psi; allowed: <= {tmax:.0f} F "
                     f"({fahrenheit_to_celsius(tmax):.1f} C)")


def select_seal_psi_f(pressure_psi: float, temperature_f: float) -> SealChoice:
    """:func:`select_seal` in the thesis's units (psi, F).

    Parameters
    ----------
    pressure_psi : float
        Gauge pressure across the seal (psi), >= 0.
    temperature_f : float
        Operating temperature (deg F), >= -459.67.
    """
    return select_seal(psi_to_pa(check_real("pressure_psi", pressure_psi, lo=0.0)),
                       fahrenheit_to_celsius(check_real("temperature_f", temperature_f, lo=-459.67)))


def seal_table() -> pd.DataFrame:
    """Tables 9-4, 9-5: each seal's application, size, inner diameter and cross-section (inch) and maximum
    pressure in psi and MPa (``"max_pressure_mpa"``)."""
    cat = catalogue()[["seal", "application", "size", "inner_diameter_in", "cross_section_in", "max_pressure_psi",
                       "max_pressure_pa"]]
    return cat.assign(max_pressure_mpa=cat["max_pressure_pa"] / 1e6).drop(columns="max_pressure_pa")


def seal_selection_table(applications=EXAMPLE_APPLICATIONS) -> pd.DataFrame:
    """:func:`select_seal_psi_f` for each application, with the limit named where the catalogue has nothing.

    Parameters
    ----------
    applications : sequence of (str, float, float)
        (name, gauge pressure in psi, temperature in F); default :data:`EXAMPLE_APPLICATIONS`.

    Returns
    -------
    pandas.DataFrame
        Indexed by "application": "pressure (psi)", "temperature (F)", "seal" ("none" if no seal holds),
        "elastomers (max F)" (best first), "pressure margin" (rated / applied pressure) and "limit exceeded"
        ("pressure" above the catalogue's highest rating, else "temperature"; empty when a seal is found).
    """
    p_limit = float(catalogue()["max_pressure_psi"].max())
    rows = []
    for name, p_psi, t_f in applications:
        row = {"application": name, "pressure (psi)": p_psi, "temperature (F)": t_f}
        try:
            c = select_seal_psi_f(p_psi, t_f)
            row.update({"seal": c.seal, "elastomers (max F)": ", ".join(f"{e} ({t:.0f})" for e, t in c.elastomers),
                        "pressure margin": c.pressure_margin, "limit exceeded": ""})
        except ValueError:   # nothing in the catalogue: say which limit, not the exception's text
            row.update({"seal": "none", "elastomers (max F)": "",
                        "limit exceeded": "pressure" if p_psi > p_limit else "temperature"})
        rows.append(row)
    return pd.DataFrame(rows).set_index("application")
