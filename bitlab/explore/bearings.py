"""Bearing calculator: one tapered roller bearing of the cone, rated live as widgets (chapters 7-8).

Loads come from the weight on bit and rotary torque (eqs. 9-1..9-11, :func:`bitlab.bearings.design.thesis_loads`)
or are typed in. The geometry is the thesis's design parameters (Table 8-3: mean diameter, cone and cup
half-angles, roller length, small-end roller diameter, roller count, rows), in inches at the edge
(:mod:`bitlab.units`); the rating reading is a :class:`bitlab.RatingAssumptions`. Shown: the dynamic and
static capacities C and C0 (eqs. 8-6, 8-8), the equivalent loads (eq. 8-9, Tables 7-1, 7-2), the L10 life
(Table 8-2) in cone revolutions and in hours at the cone speed, the static safety factor S0 = C0 / P0, the
largest roller load (Stribeck, eq. 8-3) and its Hertz contact stress (eq. 8-2) on both raceways, and whether
the 200-hour (section 8.2) and S0 requirements are met -- beside the thesis's design of the same bearing
(Table 8-4 rated by bitlab under the same reading and loads) and the thesis's published Table 8-5.
"""
from __future__ import annotations

import html
import time

import ipywidgets as w

from ..bearings.design import thesis_bearings, thesis_loads
from ..bearings.rating import RatingAssumptions, TaperedRollerBearing
from ..checks import check_choice, check_int, check_nonnegative, check_positive, check_real
from ..data import load_table
from ..defaults import BEARING_BIT_RPM, DEFAULT_CONE_TO_BIT_RATIO, REQUIRED_LIFE_H, operating_loads
from ..units import inch_to_m, lbf_to_n, m_to_inch, n_to_lbf, nm_to_ftlbf
from .common import Field, error_argument, number_box, number_span

__all__ = ["BearingCalculator", "FROM_WOB", "TYPED", "bearing_numbers"]

FROM_WOB, TYPED = "from WOB and torque", "typed"
_GEOMETRY = ("mean_diameter_in", "cone_angle_deg", "cup_angle_deg", "roller_length_in", "roller_min_diameter_in",
             "rollers", "rows")


def bearing_numbers(bearing: TaperedRollerBearing, radial_n: float, axial_n: float, bit_rpm: float,
                    cone_to_bit_ratio: float = DEFAULT_CONE_TO_BIT_RATIO) -> dict:
    """Every number the calculator shows for ``bearing`` under the loads (N) at ``bit_rpm`` (SI, via bitlab's calls).

    Parameters
    ----------
    bearing : TaperedRollerBearing
        The bearing rated (Table 8-3 parameters, SI).
    radial_n, axial_n : float
        Radial and axial loads on the bearing (N), >= 0.
    bit_rpm : float
        Bit speed (rpm = rev/min), > 0.
    cone_to_bit_ratio : float, default 2
        Cone revolutions per bit revolution (chapter 5).
    """
    q = bearing.max_roller_load_n(radial_n)
    life_mrev = bearing.life_mrev(radial_n, axial_n)
    return {"C_n": bearing.dynamic_capacity_n(), "C0_n": bearing.static_capacity_n(),
            "P_n": bearing.equivalent_dynamic_load_n(radial_n, axial_n),
            "P0_n": bearing.equivalent_static_load_n(radial_n, axial_n),
            "L10_rev": life_mrev * 1e6, "L10_h": bearing.life_hours(radial_n, axial_n, bit_rpm, cone_to_bit_ratio),
            "cone_rpm": bit_rpm * cone_to_bit_ratio, "S0": bearing.static_safety_factor(radial_n, axial_n),
            "Qmax_n": q, "sigma_inner_pa": bearing.contact_stress(q, "inner").sigma_max_pa,
            "sigma_outer_pa": bearing.contact_stress(q, "outer").sigma_max_pa, "max_rollers": bearing.max_rollers}


class BearingCalculator:
    """The bearing calculator; display ``.widget``. Values can be set from Python (``.fields[name].value``).

    ``bearing`` ("back" or "front") picks the thesis bearing whose Table 8-4 geometry fills the inputs, whose
    loads eqs. 9-8..9-11 give, and whose Table 8-5 results stand beside the computed ones.

    Parameters
    ----------
    bearing : {"front", "back"}, default "front"
        The thesis bearing whose geometry fills the inputs.
    wob_lbf : float, optional
        Weight on bit, lbf (default Table 8-1's maximum).
    torque_ftlbf : float, optional
        Rotary torque, ft lbf (default Table 8-1's maximum).
    bit_rpm : float
        Bit speed, rpm (default Table 8-5's).
    cone_to_bit_ratio : float, default 2
        Cone speed / bit speed (eq. 4-1).
    """

    def __init__(self, bearing: str = "front", *, wob_lbf: float | None = None, torque_ftlbf: float | None = None,
                 bit_rpm: float = BEARING_BIT_RPM, cone_to_bit_ratio: float = DEFAULT_CONE_TO_BIT_RATIO):
        loads = operating_loads()     # Table 8-1's maxima unless given
        wob_lbf = round(float(n_to_lbf(loads.wob_n)), 6) if wob_lbf is None else wob_lbf
        torque_ftlbf = round(float(nm_to_ftlbf(loads.torque_nm)), 6) if torque_ftlbf is None else torque_ftlbf
        self.ratio = check_positive("cone_to_bit_ratio", cone_to_bit_ratio)
        self.table_8_5 = load_table("8-5").set_index("bearing")
        lay = w.Layout(width="160px")
        ft = lambda v: number_box(v, lay)  # noqa: E731
        f = [Field("bearing", "thesis bearing", w.Dropdown(options=("back", "front"), value=bearing, layout=lay)),
             Field("loads", "loads", w.Dropdown(options=(FROM_WOB, TYPED), value=FROM_WOB, layout=lay)),
             Field("wob_lbf", "weight on bit", ft(wob_lbf), unit="lbf", aliases=("total_wob_n",), number=float),
             Field("torque_ftlbf", "rotary torque", ft(torque_ftlbf), unit="ft lbf", aliases=("bit_torque_nm",), number=float),
             Field("radial_lbf", "radial load", ft(0.0), unit="lbf", aliases=("radial_n",), number=float),
             Field("axial_lbf", "axial load", ft(0.0), unit="lbf", aliases=("axial_n",), number=float),
             Field("bit_rpm", "bit speed", ft(bit_rpm), unit="rpm", number=float),
             Field("required_hours", "required life", ft(REQUIRED_LIFE_H), unit="h", number=float),
             Field("min_safety", "required S0", ft(1.0), number=float),
             Field("mean_diameter_in", "mean diameter d_m", ft(1.0), unit="in", aliases=("mean_diameter_m",), number=float),
             Field("cone_angle_deg", "cone angle", ft(20.0), unit="deg", number=float),
             Field("cup_angle_deg", "cup angle", ft(25.0), unit="deg", number=float),
             Field("roller_length_in", "roller length l_t", ft(1.0), unit="in", aliases=("roller_length_m",), number=float),
             Field("roller_min_diameter_in", "roller D_min", ft(0.5), unit="in",
                   aliases=("roller_min_diameter_m", "gamma"), number=float),
             Field("rollers", "rollers Z", number_box(10, lay), number=int),
             Field("rows", "rows i", number_box(1, lay), number=int),
             Field("b_m", "rating factor b_m", ft(1.1), number=float),
             Field("cos_alpha_in_length", "cos(alpha) in length term", w.Checkbox(value=True, indent=False)),
             Field("roller_diameter", "rating roller diameter", w.Dropdown(options=("mean", "max", "min"), layout=lay)),
             Field("contact_angle", "contact angle", w.Dropdown(options=("cup", "cone", "mean"), layout=lay))]
        self.fields = {x.name: x for x in f}
        self.reset_button = w.Button(description="Table 8-4 geometry", icon="undo", layout=w.Layout(width="200px"))
        self.reset_button.on_click(lambda _: self.load_thesis_geometry())
        self.table = w.HTML()
        self.table.add_class("bitlab-bearing-table")
        self.status = w.HTML()
        self.shown = {}
        self.last_update_s = float("nan")
        self._syncing = False
        self.load_thesis_geometry(update=False)
        for x in f:
            x.widget.observe(self._on_change, names="value")
        self.widget = w.VBox([w.HTML("<b>Bearing calculator</b>"),
                              w.HBox([w.VBox([x.box for x in f[:9]] + [self.reset_button]),
                                      w.VBox([x.box for x in f[9:]])]), self.table, self.status])
        self.update()

    def _on_change(self, change):
        if self._syncing:
            return
        if change["owner"] is self.fields["bearing"].widget:
            self.load_thesis_geometry(update=False)
        self.update()

    def load_thesis_geometry(self, update: bool = True) -> None:
        """Fill the geometry with the chosen bearing's Table 8-4 design (inches, degrees, count).

        Parameters
        ----------
        update : bool, default True
            Recompute the table after filling the geometry (False while another change is being applied).
        """
        b = thesis_bearings()[self.fields["bearing"].value]
        vals = {"mean_diameter_in": m_to_inch(b.mean_diameter_m), "cone_angle_deg": b.cone_angle_deg,
                "cup_angle_deg": b.cup_angle_deg, "roller_length_in": m_to_inch(b.roller_length_m),
                "roller_min_diameter_in": m_to_inch(b.roller_min_diameter_m), "rollers": b.rollers, "rows": b.rows}
        self._syncing = True
        try:
            for k, v in vals.items():
                self.fields[k].value = round(float(v), 9) if k not in ("rollers", "rows") else int(v)
        finally:
            self._syncing = False
        if update:
            self.update()

    # ------------------------------------------------------------------ inputs
    def assumptions(self) -> RatingAssumptions:
        """The rating reading chosen in the widgets (:class:`bitlab.bearings.rating.RatingAssumptions`)."""
        fv = {k: x.value for k, x in self.fields.items()}
        return RatingAssumptions(b_m=check_positive("b_m", fv["b_m"]), cos_alpha_in_length=bool(fv["cos_alpha_in_length"]),
                                 roller_diameter=fv["roller_diameter"], contact_angle=fv["contact_angle"])

    def bearing(self) -> TaperedRollerBearing:
        """The bearing the inputs describe (inches converted to SI); ValueError naming the field otherwise."""
        g = {k: self.fields[k].value for k in _GEOMETRY}
        return TaperedRollerBearing(inch_to_m(check_positive("mean_diameter_in", g["mean_diameter_in"])),
                                    g["cone_angle_deg"], g["cup_angle_deg"],
                                    inch_to_m(check_positive("roller_length_in", g["roller_length_in"])),
                                    inch_to_m(check_positive("roller_min_diameter_in", g["roller_min_diameter_in"])),
                                    check_int("rollers", g["rollers"], lo=1), check_int("rows", g["rows"], lo=1),
                                    self.assumptions(), self.fields["bearing"].value)

    def loads_n(self) -> tuple:
        """(radial, axial) load (N) on the chosen bearing: eqs. 9-8..9-11 from WOB and torque, or typed (lbf)."""
        which = check_choice("bearing", self.fields["bearing"].value, ("back", "front"))
        if check_choice("loads", self.fields["loads"].value, (FROM_WOB, TYPED)) == FROM_WOB:
            wob = check_positive("wob_lbf", self.fields["wob_lbf"].value)
            torque = check_positive("torque_ftlbf", self.fields["torque_ftlbf"].value)
            ld = thesis_loads(wob, torque)[which]
            self._syncing = True
            try:     # show the computed loads in the (then read-only) typed-load fields
                self.fields["radial_lbf"].value = round(float(n_to_lbf(ld.radial_n)), 1)
                self.fields["axial_lbf"].value = round(float(n_to_lbf(ld.axial_n)), 1)
            finally:
                self._syncing = False
            return ld.radial_n, ld.axial_n
        return (lbf_to_n(check_nonnegative("radial_lbf", self.fields["radial_lbf"].value)),
                lbf_to_n(check_nonnegative("axial_lbf", self.fields["axial_lbf"].value)))

    def _route(self, message: str):
        names = {a: k for k, x in self.fields.items() for a in (k,) + x.aliases}
        hit = error_argument(message, names)
        return names[hit] if hit else None

    # ------------------------------------------------------------------ update
    def update(self, *_):
        """Recompute from the widgets' values; a refused value is shown beside its widget.

        Parameters
        ----------
        *_
            Ignored: the change events of ipywidgets' ``observe``.
        """
        t0 = time.perf_counter()
        for x in self.fields.values():
            x.clear()
        self.status.value = ""
        typed = self.fields["loads"].value == TYPED
        for k in ("radial_lbf", "axial_lbf"):
            self.fields[k].widget.disabled = not typed
        for k in ("wob_lbf", "torque_ftlbf"):
            self.fields[k].widget.disabled = typed
        errors = {}
        values = {}
        for key, fn in (("loads", self.loads_n), ("bearing", self.bearing),
                        ("bit_rpm", lambda: check_positive("bit_rpm", self.fields["bit_rpm"].value)),
                        ("required_hours", lambda: check_positive("required_hours", self.fields["required_hours"].value)),
                        ("min_safety", lambda: check_real("min_safety", self.fields["min_safety"].value, lo=0.0))):
            try:
                values[key] = fn()
            except (ValueError, TypeError) as exc:
                errors.setdefault(self._route(str(exc)) or key, str(exc))
        if not errors:
            try:
                (fr, fa), b = values["loads"], values["bearing"]
                mine = bearing_numbers(b, fr, fa, values["bit_rpm"], self.ratio)
                ref_b = thesis_bearings(b.assumptions)[b.name]
                ref = bearing_numbers(ref_b, fr, fa, values["bit_rpm"], self.ratio)
            except (ValueError, TypeError) as exc:
                errors[self._route(str(exc)) or "bearing"] = str(exc)
            except Exception as exc:  # never let an unexpected error escape into the kernel's event loop
                errors["status"] = f"{type(exc).__name__}: {exc}"
        if errors:
            for key, msg in errors.items():
                if key in self.fields:
                    self.fields[key].show_error(msg)
                else:
                    self.status.value = f'<span style="color:#b00020">{html.escape(msg)}</span>'
            self.shown = {}
            self.table.value = '<span class="bitlab-invalid">Fix the value marked in red.</span>'
            return
        for d in (mine, ref):
            d["meets_life"] = bool(d["L10_h"] >= values["required_hours"])
            d["meets_s0"] = bool(d["S0"] >= values["min_safety"])
        self.shown = {"design": mine, "thesis": ref, "radial_n": fr, "axial_n": fa}
        self.table.value = self._table(mine, ref, fr, fa, values)
        self.last_update_s = time.perf_counter() - t0

    def _table(self, mine, ref, fr, fa, values) -> str:
        t85 = self.table_8_5.loc[self.fields["bearing"].value]
        same_speed = abs(values["bit_rpm"] - BEARING_BIT_RPM) < 1e-9

        def cell(prefix, key, value, text):
            return f"<td style='text-align:right;padding:0 10px'>{number_span(f'{prefix}-{key}', value, text)}</td>"

        def yes(flag):
            return "<b style='color:#1b7f2a'>yes</b>" if flag else "<b style='color:#b00020'>no</b>"

        published = {"L10_rev": f"{t85['life_mrev'] * 1e6:.3g}", "S0": f"{t85['static_safety_factor']:g}",
                     "L10_h": f"{t85['life_hours_at_110_rpm']:g}" + ("" if same_speed else " (110 rpm)")}
        rows = [("C_n", "dynamic capacity C (kN / lbf)", lambda v: f"{v / 1e3:.2f} / {n_to_lbf(v):.0f}"),
                ("C0_n", "static capacity C0 (kN / lbf)", lambda v: f"{v / 1e3:.2f} / {n_to_lbf(v):.0f}"),
                ("P_n", "equivalent dynamic load P (kN)", lambda v: f"{v / 1e3:.2f}"),
                ("P0_n", "equivalent static load P0 (kN)", lambda v: f"{v / 1e3:.2f}"),
                ("L10_rev", "L10 life (cone revolutions)", lambda v: f"{v:.4g}"),
                ("L10_h", f"L10 life (h) at {mine['cone_rpm']:g} cone rpm", lambda v: f"{v:.4g}"),
                ("S0", "static safety factor S0 = C0 / P0", lambda v: f"{v:.3g}"),
                ("Qmax_n", "largest roller load Q_max (kN)", lambda v: f"{v / 1e3:.2f}"),
                ("sigma_inner_pa", "contact stress, inner raceway (MPa)", lambda v: f"{v / 1e6:.0f}"),
                ("sigma_outer_pa", "contact stress, outer raceway (MPa)", lambda v: f"{v / 1e6:.0f}"),
                ("max_rollers", "rollers that fit (appendix A)", lambda v: f"{v:d}")]
        out = ["<table style='border-collapse:collapse'><tr><th style='text-align:left'>"
               f"radial {fr / 1e3:.2f} kN ({n_to_lbf(fr):.0f} lbf), axial {fa / 1e3:.2f} kN ({n_to_lbf(fa):.0f} lbf)"
               "</th><th>this design</th><th>thesis design (Table 8-4) in bitlab</th><th>Table 8-5 (published)</th></tr>"]
        for key, label, fmt in rows:
            out.append(f"<tr><td>{html.escape(label)}</td>{cell('design', key, mine[key], fmt(mine[key]))}"
                       f"{cell('thesis', key, ref[key], fmt(ref[key]))}"
                       f"<td style='text-align:right;padding:0 10px'>{published.get(key, '')}</td></tr>")
        out.append(f"<tr><td>meets {values['required_hours']:g} h</td><td class='bitlab-design-meets-life' "
                   f"style='text-align:right;padding:0 10px'>{yes(mine['meets_life'])}</td><td style='text-align:right;"
                   f"padding:0 10px'>{yes(ref['meets_life'])}</td><td></td></tr>")
        out.append(f"<tr><td>meets S0 >= {values['min_safety']:g}</td><td class='bitlab-design-meets-s0' "
                   f"style='text-align:right;padding:0 10px'>{yes(mine['meets_s0'])}</td><td style='text-align:right;"
                   f"padding:0 10px'>{yes(ref['meets_s0'])}</td><td></td></tr></table>")
        return "".join(out)
