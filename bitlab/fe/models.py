"""Ready drillstring models: the thesis's new model (section 4.4) and Chevallier's BHA (section 4.3)."""
from __future__ import annotations

from ..checks import check_int, check_positive
from ..data import chevallier_properties, new_model_settings
from .drillstring import STEEL, Drillstring, Segment

__all__ = ["BORE_M", "COLLAR_OD_M", "LENGTH_M", "PIPE_OD_M", "STABILISER_DEPTHS_M", "WOB_COMPRESSION_N", "chevallier_bha",
           "thesis_drillstring"]

_COLLAR = chevallier_properties("drill_collars")
_PIPE = chevallier_properties("drill_pipes")
_NEW = new_model_settings()
#: Drill-collar outer diameter of Table 4-1 (m).
COLLAR_OD_M = _COLLAR["external_diameter"]
#: Drill-pipe outer diameter of Table 4-1 (m).
PIPE_OD_M = _PIPE["external_diameter"]
#: Bore of both tubes, Table 4-1 (m).
BORE_M = _COLLAR["internal_diameter"]
#: Axial force in the collars (N, negative = compression): Table 4-1's 10 kN compressive force.
WOB_COMPRESSION_N = 0.0 - _COLLAR["compressive_force"]
#: Length of the new model (m) and its stabiliser depths (m), section 4.4.
LENGTH_M = _NEW["length"]
STABILISER_DEPTHS_M = (_NEW["stabiliser_1_depth"], _NEW["stabiliser_2_depth"])


def thesis_drillstring(n_elements: int = 16) -> Drillstring:
    """The thesis's new model (section 4.4).

    16 drill-collar elements of 2.4 m (38.4 m), outer/inner diameter 20.3/7.1 cm,
    steel (E = 207 GPa, G = 79.3 GPa, rho = 7833 kg/m^3), a constant compressive
    axial force of 10 kN, clamped top, pinned stabilisers at 16.8 m and 31.2 m,
    free bit end, no added mass. ``n_elements`` (a multiple of 16, so the
    stabilisers stay on nodes) refines the mesh for convergence studies.

    Parameters
    ----------
    n_elements : int, default 16
        Number of drill-collar elements the 38.4 m string is divided into, a multiple of 16.
    """
    check_int("n_elements", n_elements, lo=16)
    if n_elements % 16:
        raise ValueError(f"n_elements = {n_elements} must be a multiple of 16 so the stabilisers at "
                         "16.8 m and 31.2 m stay on nodes; allowed: 16, 32, 48, ...")
    seg = Segment(LENGTH_M, COLLAR_OD_M, BORE_M, n_elements, STEEL, WOB_COMPRESSION_N, "drill collar")
    return Drillstring((seg,), STABILISER_DEPTHS_M, "clamped", name=f"thesis model ({n_elements} elements)")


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

    Parameters
    ----------
    element_length_m : float, default 0.48
        Length of each of the 80 elements, m (2.4: the literal 192 m reading of Table 4-1).
    """
    le = check_positive("element_length_m", element_length_m)
    n_pipe, n_collar = int(_PIPE["number_of_elements"]), int(_COLLAR["number_of_elements"])
    pipe = Segment(n_pipe * le, PIPE_OD_M, BORE_M, n_pipe, STEEL, 0.0 - _PIPE["compressive_force"], "drill pipe")
    collar = Segment(n_collar * le, COLLAR_OD_M, BORE_M, n_collar, STEEL, WOB_COMPRESSION_N, "drill collar")
    return Drillstring((pipe, collar), STABILISER_DEPTHS_M, "clamped", name="Chevallier BHA (80 elements)")
