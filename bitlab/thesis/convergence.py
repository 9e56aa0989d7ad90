"""Mesh convergence of the vibration objective: finite contact pulse against the point impulse (issue 10).

Under the thesis's point impulse the energy put into the string grows with the sum of the
squared bit mode shapes, so the even row's energy and the optimum's reduction drift with
every mesh refinement. Under a finite contact pulse (:mod:`bitlab.vibration.pulse_shape`) the modes far
above the pulse's corner frequency carry almost nothing and both converge.
:func:`energy_mesh_convergence` tabulates both for one motion; :func:`energy_mesh_convergence_figure`
draws the three motions side by side. The refined meshes are evaluated with the reduced
model of :mod:`bitlab.vibration.reduced` at its checked tolerance.
"""
from __future__ import annotations

import numpy as np

from ..vibration.contact import DEFAULT_PULSE_S
from ..fe.models import thesis_drillstring
from ..vibration.energy import energy_model, energy_rms
from ..vibration.excitation import even_row
from ..patterns.search import optimise_row
from ..checks import check_int

__all__ = ["damping_convergence", "energy_mesh_convergence", "energy_mesh_convergence_figure", "pulse_sensitivity"]

def energy_mesh_convergence(motion: str, elements=(256, 512), pulse_s: float = DEFAULT_PULSE_S, n_inserts: int = 20,
                     rpm: float = 150.0, damping_ratio=0.01, seed: int = 0, tolerance: float = 1e-6,
                     method: str = "polish", budget: str = "quick", point_optimum: bool = False):
    """Even-row energy and optimum reduction on the thesis model refined to each of ``elements``.

    Columns: ``elements``, ``modes``, ``modes_kept`` (reduced pulse model), ``even_pulse_j``,
    ``reduction_pulse_pct``, ``even_point_j`` and, if ``point_optimum``, ``reduction_point_pct``
    (the point-impulse optimum needs the full model: slow on fine meshes).

    Parameters
    ----------
    motion : str
        "lateral", "axial" or "torsional".
    elements : sequence of int, default (256, 512)
        Element counts of the thesis string.
    pulse_s : float, default ``DEFAULT_PULSE_S``
        Half-sine contact-pulse duration (s).
    n_inserts : int, default 20
        Inserts in the row, >= 2.
    rpm : float, default 150
        Bit speed (rpm = rev/min).
    damping_ratio : float, default 0.01
        Modal damping ratio (section 5.5).
    seed : int, default 0
        Optimiser seed.
    tolerance : float, default 1e-6
        Relative tolerance of the reduced pulse model (:mod:`bitlab.vibration.reduced`).
    method, budget : str, default "polish", "quick"
        Optimiser and evaluation budget of :func:`bitlab.optimise_row`.
    point_optimum : bool, default False
        Also optimise under the point impulse (full model; slow on fine meshes).
    """
    import pandas as pd

    n = check_int("n_inserts", n_inserts, lo=2)
    rows = []
    for ne in elements:
        s = thesis_drillstring(int(ne))
        rec = {"elements": int(ne), "modes": s.modal(motion).n_modes}
        model = energy_model(s, motion, float(damping_ratio), 1.0, float(pulse_s), tolerance)
        rec["modes_kept"] = model.modes_kept(rpm, n) if hasattr(model, "modes_kept") else rec["modes"]
        rec["even_pulse_j"] = energy_rms(s, motion, even_row(n), rpm, damping_ratio, pulse_s=pulse_s,
                                         tolerance=tolerance)
        opt = optimise_row(s, motion, n, rpm, method=method, seed=seed, budget=budget, damping_ratio=damping_ratio,
                           pulse_s=pulse_s, tolerance=tolerance, announce_cost=False)
        rec["reduction_pulse_pct"] = opt.reduction_pct
        rec["even_point_j"] = energy_rms(s, motion, even_row(n), rpm, damping_ratio)
        if point_optimum:
            rec["reduction_point_pct"] = optimise_row(s, motion, n, rpm, method=method, seed=seed, budget=budget,
                                                      damping_ratio=damping_ratio,
                                                      announce_cost=False).reduction_pct
        rows.append(rec)
    return pd.DataFrame(rows)


def energy_mesh_convergence_figure(tables: dict, pulse_s: float = DEFAULT_PULSE_S):
    """Figure: per motion (``tables[motion]`` from :func:`energy_mesh_convergence`), the even row's energy relative
    to its finest-mesh value and the optimum's reduction against the element count, pulse beside point impulse.

    Parameters
    ----------
    tables : dict
        Motion -> table from :func:`energy_mesh_convergence`.
    pulse_s : float, default ``DEFAULT_PULSE_S``
        Contact-pulse duration (s), for the legend.
    """
    import matplotlib.pyplot as plt

    modes = list(tables)
    fig, axes = plt.subplots(2, len(modes), figsize=(4.2 * len(modes), 6.0), squeeze=False)
    for j, mode in enumerate(modes):
        t = tables[mode]
        ax = axes[0, j]
        ax.plot(t["elements"], t["even_pulse_j"] / t["even_pulse_j"].iloc[-1], "o-",
                label=f"half-sine pulse {pulse_s * 1e3:.1f} ms")
        ax.plot(t["elements"], t["even_point_j"] / t["even_point_j"].iloc[-1], "s--", label="point impulse (thesis)")
        ax.set_xscale("log", base=2)
        ax.set_title(f"{mode}: even row's RMS energy")
        ax.set_ylabel("relative to the finest mesh")
        ax.legend(fontsize=8)
        ax = axes[1, j]
        ax.plot(t["elements"], t["reduction_pulse_pct"], "o-", label="pulse")
        if "reduction_point_pct" in t:
            ax.plot(t["elements"], t["reduction_point_pct"], "s--", label="point impulse")
        ax.set_xscale("log", base=2)
        ax.set_xlabel("elements")
        ax.set_ylabel("optimum's reduction (%)")
        ax.legend(fontsize=8)
    fig.tight_layout()
    return fig


def pulse_sensitivity(drillstring, motion: str, n_inserts: int, rpm, durations_s, method: str = "polish",
                      seed: int = 0, budget: str = "quick", damping_ratio=0.01, tolerance: float = 1e-6):
    """How the conclusions move with the contact duration: for each duration (s), the even row's
    energy, the optimum's reduction and its angles. ``0`` in ``durations_s`` is the point impulse.

    Returns a pandas DataFrame with one row per duration.

    Parameters
    ----------
    drillstring : Drillstring
        The FE model.
    motion : str
        "lateral", "axial" or "torsional".
    n_inserts : int
        Inserts in the row.
    rpm : float or sequence of float
        Bit speed(s) (rpm = rev/min).
    durations_s : iterable of float
        Contact-pulse durations (s); 0 is the point impulse.
    method : str, default "polish"
        Optimiser of :func:`bitlab.optimise_row`.
    seed : int, default 0
        Optimiser seed.
    budget : str, default "quick"
        Evaluation budget of :func:`bitlab.optimise_row`.
    damping_ratio : float, default 0.01
        Modal damping ratio.
    tolerance : float, default 1e-6
        Relative tolerance of the reduced pulse model.
    """
    import pandas as pd

    rows = []
    for d in durations_s:
        res = optimise_row(drillstring, motion, n_inserts, rpm, method=method, seed=seed, budget=budget,
                           damping_ratio=damping_ratio, pulse_s=float(d), tolerance=tolerance, announce_cost=False)
        r0 = res.rpms[0]
        rows.append({"pulse_s": float(d), "even_energy_j": res.even_energy_j,
                     "even_energy_at_first_rpm_j": energy_rms(drillstring, motion, even_row(n_inserts), r0,
                                                              damping_ratio, pulse_s=float(d), tolerance=tolerance),
                     "reduction_pct": res.reduction_pct, "angles_deg": np.round(res.angles_deg, 2).tolist()})
    return pd.DataFrame(rows)


def damping_convergence(motion: str, n_inserts: int, rpm: float, ratios, angles_16, elements: int = 256,
                        point_elements: int = 128, pulse_s: float = DEFAULT_PULSE_S, seed: int = 0,
                        tolerance: float = 1e-4):
    """The damping study on both models: for each modal damping ratio, the reduction of ``angles_16`` (the
    16-element point-impulse optimum at 1 %) on the 16-element and on a ``point_elements`` point-impulse model,
    and, on the ``elements``-element model under the pulse, the even row's energy and a re-optimised row's
    reduction (``method="polish"``, quick budget, seeded), rounded to the precision the tolerance gives it
    (200 ``tolerance`` pp: 0.1 pp at 1e-4). Returns a DataFrame indexed by the ratio.

    Parameters
    ----------
    motion : str
        "lateral", "axial" or "torsional".
    n_inserts : int
        Inserts in the row.
    rpm : float
        Bit speed (rpm = rev/min).
    ratios : iterable of float
        Modal damping ratios.
    angles_16 : array_like
        The 16-element point-impulse optimum at 1 % damping (degrees).
    elements : int, default 256
        Elements of the model under the pulse.
    point_elements : int, default 128
        Elements of the finer point-impulse model.
    pulse_s : float, default ``DEFAULT_PULSE_S``
        Contact-pulse duration (s).
    seed : int, default 0
        Optimiser seed.
    tolerance : float, default 1e-4
        Relative tolerance of the reduced pulse model.
    """
    import pandas as pd

    coarse, fine = thesis_drillstring(16), thesis_drillstring(int(point_elements))
    conv = thesis_drillstring(int(elements))
    a = np.asarray(angles_16, dtype=float)
    # two RMS values within ``tolerance`` each: the reduction 100 (1 - E / E0) within 200 tolerance pp
    decimals = max(0, int(np.floor(-np.log10(200.0 * tolerance))))
    rows = []
    for z in ratios:
        z = float(z)
        rec = {"damping ratio": z}
        for label, s in (("16 el., point", coarse), (f"{point_elements} el., point", fine)):
            e0 = energy_rms(s, motion, even_row(n_inserts), rpm, z)
            rec[f"{label}: 1 % optimum (%)"] = 100 * (1 - energy_rms(s, motion, a, rpm, z) / e0)
        rec[f"{elements} el., pulse: even (J)"] = energy_rms(conv, motion, even_row(n_inserts), rpm, z, pulse_s=pulse_s,
                                                          tolerance=tolerance)
        reduction = optimise_row(
            conv, motion, n_inserts, rpm, method="polish", seed=seed, budget="quick", damping_ratio=z, pulse_s=pulse_s,
            tolerance=tolerance, announce_cost=False).reduction_pct
        rec[f"{elements} el., pulse: re-optimised (%)"] = round(reduction, decimals) + 0.0     # its precision
        rows.append(rec)
    return pd.DataFrame(rows).set_index("damping ratio")
