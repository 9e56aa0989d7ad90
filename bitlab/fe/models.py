"""Ready drillstring models: the thesis's new model (section 4.4) and Chevallier's BHA (section 4.3)."""
from __future__ import annotations

from ..checks import check_int, check_positive
from .drillstring import STEEL, Drillstring, Segment

__all__ = ["BORE_M", "COLLAR_OD_M", "PIPE_OD_M", "WOB_COMPRESSION_N", "chevallier_bha", "thesis_drillstring"]

#: Drill-collar tube of Table 4-1: 20.3 cm outside, 7.1 cm inside.
COLLAR_OD_M = 0.203
PIPE_OD_M = 0.171
BORE_M = 0.071
WOB_COMPRESSION_N = -1.0e4


def thesis_drillstring(n_elements: int = 16) -> Drillstring:
    """The thesis's new model (section 4.4).

    16 drill-collar elements of 2.4 m (38.4 m), outer/inner diameter 20.3/7.1 cm,
    steel (E = 207 GPa, G = 79.3 GPa, rho = 7833 kg/m^3), a constant compressive
    axial force of 10 kN, clamped top, pinned stabilisers at 16.8 m and 31.2 m,
    free bit end, no added mass. ``n_elements`` (a multiple of 16, so the
    stabilisers stay on nodes) refines the mesh for convergence studies.
    """
    check_int("n_elements", n_elements, lo=16)
    if n_elements % 16:
        raise ValueError(f"n_elements = {n_elements} must be a multiple of 16 so the stabilisers at "
                         "16.8 m and 31.2 m stay on nodes; allowed: 16, 32, 48, ...")
    seg = Segment(38.4, COLLAR_OD_M, BORE_M, n_elements, STEEL, WOB_COMPRESSION_N, "drill collar")
    return Drillstring((seg,), (16.8, 31.2), "clamped", name=f"thesis model ({n_elements} elements)")


def chevallier_bha(element_length_m: float = 0.48) -> Drillstring:
    """Chevallier's BHA (section 4.3, Table 4-1), as bitlab resolves it.

    Table 4-1 lists 16 drill-pipe and 64 drill-collar elements "of 2.4 m", which
    would be 192 m, while the text gives a BHA of about 38 m with stabilisers at
    16.8 m and 31.2 m. bitlab keeps the element *counts* and the 38.4 m length of
    the new model, so each element is 38.4 / 80 = 0.48 m (the stabilisers fall
    on nodes 35 and 65); the 16 drill-pipe elements (7.68 m, a fifth of the
    length, not the "one third" of the text) sit at the top, without axial force,
    and the 64 collar elements below carry the 10 kN compression. Chevallier's
    fluid added mass is not printed in the thesis and is left out.

    ``element_length_m=2.4`` gives the literal reading of Table 4-1 (192 m; the
    stabilisers then fall on nodes 7 and 13), kept to show it cannot be the model
    behind Table 6-1 (notebook 04).
    """
    le = check_positive("element_length_m", element_length_m)
    pipe = Segment(16 * le, PIPE_OD_M, BORE_M, 16, STEEL, 0.0, "drill pipe")
    collar = Segment(64 * le, COLLAR_OD_M, BORE_M, 64, STEEL, WOB_COMPRESSION_N, "drill collar")
    return Drillstring((pipe, collar), (16.8, 31.2), "clamped", name="Chevallier BHA (80 elements)")
