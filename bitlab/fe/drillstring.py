"""The drillstring: segments, supports and lumped bodies, assembled per vibration mode.

A :class:`Drillstring` is a column hanging from its top node (depth 0) down to the
bit (the last node). It is built from :class:`Segment` objects, each meshed into
equal elements (thesis sections 4.3 and 4.4). For one vibration mode
(``"lateral"``, ``"axial"`` or ``"torsional"``) :meth:`Drillstring.matrices`
assembles the global stiffness and mass matrices of chapter 3 and applies the
supports by *eliminating* the constrained degrees of freedom (no penalty springs):

* top: ``"clamped"`` fixes every DOF of node 0; ``"pinned"`` fixes the lateral
  displacement only (axial and torsional: fixed either way);
* stabilisers (lateral mode only, section 4.4): lateral displacement fixed,
  slope free;
* the bit end is free.
"""
from __future__ import annotations

import warnings
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from . import elements as el
from ..data import chevallier_properties, new_model_settings
from ..defaults import MOTIONS
from ..checks import (BadTypeError, check_choice, check_int, check_nonnegative, check_positive, check_real,
                      renamed_keywords)
from ..plausibility import check_tube_diameter_m, check_tube_material

MODES = MOTIONS  #: alias of :data:`bitlab.defaults.MOTIONS`
TOP_CONDITIONS = ("clamped", "pinned")

__all__ = ["AssembledModel", "Drillstring", "MODES", "Material", "RigidBody", "STEEL", "Segment", "TOP_CONDITIONS"]


@dataclass(frozen=True)
class Material:
    """Isotropic elastic material (SI). Defaults: the steel of Table 4-1 and eq. (6-2)."""

    name: str = "steel"
    youngs_modulus_pa: float = chevallier_properties("drill_collars")["youngs_modulus"]
    shear_modulus_pa: float = new_model_settings()["shear_modulus"]
    density_kgm3: float = chevallier_properties("drill_collars")["density"]

    def __post_init__(self):
        check_tube_material(self.youngs_modulus_pa, self.shear_modulus_pa, self.density_kgm3)


STEEL = Material()


@dataclass(frozen=True)
class Segment:
    """A uniform tubular length of the string, meshed into ``n_elements`` equal elements.

    Parameters
    ----------
    length_m : float
        Segment length (m), > 0
    outer_diameter_m, inner_diameter_m : float
        Tube diameters (m), 0 <= inner < outer
    n_elements : int, default 1
        Number of equal finite elements, >= 1
    material : Material, default STEEL
        :class:`Material`
    axial_force_n : float, default 0
        Constant axial force P (N), positive in tension (eq. 3-1)
    name : str, default ""
        Label, e.g. ``"drill collar"``
    """

    length_m: float
    outer_diameter_m: float
    inner_diameter_m: float
    n_elements: int = 1
    material: Material = STEEL
    axial_force_n: float = 0.0
    name: str = ""

    def __post_init__(self):
        check_positive("length_m", self.length_m)
        check_positive("outer_diameter_m", self.outer_diameter_m)
        check_tube_diameter_m("outer_diameter_m", self.outer_diameter_m)
        check_nonnegative("inner_diameter_m", self.inner_diameter_m)
        if self.inner_diameter_m >= self.outer_diameter_m:
            raise ValueError(
                f"inner_diameter_m = {self.inner_diameter_m!r} must be smaller than "
                f"outer_diameter_m = {self.outer_diameter_m!r}; allowed: [0, {self.outer_diameter_m!r})")
        check_int("n_elements", self.n_elements, lo=1)
        check_real("axial_force_n", self.axial_force_n)
        if not isinstance(self.material, Material):
            raise ValueError(f"material = {self.material!r} is not a bitlab.Material")

    @property
    def element_length_m(self) -> float:
        """Length of one element, m."""
        return self.length_m / self.n_elements

    @property
    def area_m2(self) -> float:
        """Cross-section area of the tube, m^2 (eq. 3-1's A)."""
        return el.tube_area(self.outer_diameter_m, self.inner_diameter_m)

    @property
    def second_moment_m4(self) -> float:
        """Second moment of area of the tube, m^4 (bending, eqs. 3-5, 3-6)."""
        return el.tube_second_moment(self.outer_diameter_m, self.inner_diameter_m)

    @property
    def polar_moment_m4(self) -> float:
        """Polar moment of area of the tube, m^4 (torsion, eqs. 3-3, 3-4)."""
        return el.tube_polar_moment(self.outer_diameter_m, self.inner_diameter_m)

    @property
    def mass_kg(self) -> float:
        """Mass of the segment, kg."""
        return self.material.density_kgm3 * self.area_m2 * self.length_m


@dataclass(frozen=True)
class RigidBody:
    """A lumped rigid body attached at the node at ``depth_m`` (e.g. the bit).

    ``mass_kg`` adds to the lateral and axial translation, ``transverse_inertia_kgm2``
    to the lateral rotation (slope) and ``polar_inertia_kgm2`` to the twist.
    """

    depth_m: float
    mass_kg: float = 0.0
    polar_inertia_kgm2: float = 0.0
    transverse_inertia_kgm2: float = 0.0
    name: str = ""

    def __post_init__(self):
        check_nonnegative("depth_m", self.depth_m)
        check_nonnegative("mass_kg", self.mass_kg)
        check_nonnegative("polar_inertia_kgm2", self.polar_inertia_kgm2)
        check_nonnegative("transverse_inertia_kgm2", self.transverse_inertia_kgm2)


@dataclass(frozen=True)
class AssembledModel:
    """Reduced stiffness and mass matrices of one vibration mode.

    ``K`` and ``M`` act on the free DOFs only; ``dof_labels[i]`` names free DOF i
    (node index and kind); ``bit_dof`` is the index of the DOF that the bit's
    impulses load (lateral displacement, axial displacement or twist of the last node).
    """

    mode: str
    K: np.ndarray
    M: np.ndarray
    dof_labels: tuple
    bit_dof: int
    node_depths_m: np.ndarray
    free_dofs: np.ndarray
    n_full_dofs: int


@dataclass(frozen=True)
class Drillstring:
    """A drillstring FE model (thesis chapter 4).

    Parameters
    ----------
    segments : sequence of Segment
        Sequence of :class:`Segment`, top to bottom
    stabiliser_depths_m : sequence of float, default ()
        Depths (m, from the top) of pinned lateral supports;
        each must coincide with a node, in (0, total length]
    top : str, default "clamped"
        ``"clamped"`` (default, section 4.3) or ``"pinned"``
    rigid_bodies : sequence of RigidBody, default ()
        Sequence of :class:`RigidBody` at nodes
    mud_density_kgm3, added_mass_coefficient : float, default 0
        Fluid added mass of eq. (3-3) for the
        lateral mode (M_i: mud inside the bore; C_m M_o: C_m times the mud the tube
        displaces); both 0 by default (section 4.4: no added mass)
    name : str, default ""
        Label
    """

    segments: tuple
    stabiliser_depths_m: tuple = ()
    top: str = "clamped"
    rigid_bodies: tuple = ()
    mud_density_kgm3: float = 0.0
    added_mass_coefficient: float = 0.0
    name: str = ""

    def __post_init__(self):
        if isinstance(self.segments, Segment):
            raise BadTypeError(f"segments = Segment({self.segments.name!r}, ...) is one bitlab.Segment; allowed: a "
                               "sequence of Segments, e.g. (segment,)")
        if not hasattr(self.segments, "__iter__") or isinstance(self.segments, (str, bytes)):
            raise BadTypeError(f"segments = {self.segments!r} is not a sequence of bitlab.Segment; allowed: a "
                               "sequence of Segments, e.g. (segment,)")
        object.__setattr__(self, "segments", tuple(self.segments))
        object.__setattr__(self, "stabiliser_depths_m", tuple(float(d) for d in self.stabiliser_depths_m))
        object.__setattr__(self, "rigid_bodies", tuple(self.rigid_bodies))
        if len(self.segments) == 0:
            raise ValueError("segments = () is empty; allowed: at least one bitlab.Segment")
        for s in self.segments:
            if not isinstance(s, Segment):
                raise ValueError(f"segments contains {s!r}, which is not a bitlab.Segment")
        check_choice("top", self.top, TOP_CONDITIONS)
        check_nonnegative("mud_density_kgm3", self.mud_density_kgm3)
        check_nonnegative("added_mass_coefficient", self.added_mass_coefficient)
        length = self.length_m
        for d in self.stabiliser_depths_m:
            check_real("stabiliser_depths_m", d, lo=0.0, hi=length, lo_open=True)
            self.node_at(d, "stabiliser_depths_m")
        for b in self.rigid_bodies:
            if not isinstance(b, RigidBody):
                raise ValueError(f"rigid_bodies contains {b!r}, which is not a bitlab.RigidBody")
            check_real("rigid_bodies.depth_m", b.depth_m, lo=0.0, hi=length)
            self.node_at(b.depth_m, "rigid_bodies.depth_m")

    # ------------------------------------------------------------------ geometry
    @property
    def length_m(self) -> float:
        """Total length (m)."""
        return float(sum(s.length_m for s in self.segments))

    @property
    def n_elements(self) -> int:
        """Number of finite elements of the string (all segments)."""
        return int(sum(s.n_elements for s in self.segments))

    @cached_property
    def node_depths_m(self) -> np.ndarray:
        """Depth of every node from the top (m); node 0 is the top, the last is the bit."""
        z = [0.0]
        for s in self.segments:
            for _ in range(s.n_elements):
                z.append(z[-1] + s.element_length_m)
        return np.array(z)

    @property
    def bit_node(self) -> int:
        """Index of the bit node (the free bottom end, the last node)."""
        return len(self.node_depths_m) - 1

    def node_at(self, depth_m: float, parameter: str = "depth_m") -> int:
        """Index of the node at ``depth_m``; ``ValueError`` if no node lies there.

        Parameters
        ----------
        depth_m : float
            Depth along the string from the top (m).
        parameter : str, default "depth_m"
            Argument name used in the error message.
        """
        z = self.node_depths_m
        j = int(np.argmin(np.abs(z - depth_m)))
        tol = 1e-9 * max(1.0, self.length_m)
        if abs(z[j] - depth_m) > tol:
            lo = z[max(j - 1, 0)] if z[j] > depth_m else z[j]
            hi = z[j] if z[j] > depth_m else z[min(j + 1, len(z) - 1)]
            raise ValueError(
                f"{parameter} = {depth_m!r} m is not at a node; allowed: a node depth in "
                f"[0, {self.length_m:g}] m (nearest nodes at {lo:g} m and {hi:g} m)")
        return j

    def element_segments(self):
        """The segment of every element, top to bottom."""
        return [s for s in self.segments for _ in range(s.n_elements)]

    # ------------------------------------------------------------------ assembly
    def _element_matrices(self, mode: str, seg: Segment):
        le = seg.element_length_m
        mat = seg.material
        if mode == "lateral":
            ei = mat.youngs_modulus_pa * seg.second_moment_m4
            k = el.beam_stiffness(le, ei, seg.axial_force_n)
            steel = mat.density_kgm3 * seg.area_m2 * le
            if self.mud_density_kgm3 > 0.0:
                inner = self.mud_density_kgm3 * np.pi / 4 * seg.inner_diameter_m**2 * le
                outer = self.mud_density_kgm3 * np.pi / 4 * seg.outer_diameter_m**2 * le
                mt = el.added_mass_total(steel, inner, outer, self.added_mass_coefficient)
            else:
                mt = steel
            m = el.beam_mass(le, mt, mat.density_kgm3 * seg.second_moment_m4)
            return k, m
        if mode == "axial":
            return (el.axial_stiffness(le, mat.youngs_modulus_pa, seg.area_m2),
                    el.axial_mass(le, mat.density_kgm3, seg.area_m2))
        return (el.torsional_stiffness(le, mat.shear_modulus_pa, seg.polar_moment_m4),
                el.torsional_mass(le, mat.density_kgm3, seg.polar_moment_m4))

    def matrices(self, mode: str) -> AssembledModel:
        """Assemble and constrain K and M for ``mode`` (see the module docstring)."""
        check_choice("mode", mode, MODES)
        cache = self._cache
        if ("asm", mode) not in cache:
            cache[("asm", mode)] = self._assemble(mode)
        return cache[("asm", mode)]

    @cached_property
    def _cache(self) -> dict:
        return {}

    def _assemble(self, mode: str) -> AssembledModel:
        n_nodes = self.n_elements + 1
        per = 2 if mode == "lateral" else 1
        n = per * n_nodes
        K = np.zeros((n, n))
        M = np.zeros((n, n))
        for e, seg in enumerate(self.element_segments()):
            k, m = self._element_matrices(mode, seg)
            sl = slice(per * e, per * e + 2 * per)
            K[sl, sl] += k
            M[sl, sl] += m
        for body in self.rigid_bodies:
            j = self.node_at(body.depth_m)
            if mode == "lateral":
                M[2 * j, 2 * j] += body.mass_kg
                M[2 * j + 1, 2 * j + 1] += body.transverse_inertia_kgm2
            elif mode == "axial":
                M[j, j] += body.mass_kg
            else:
                M[j, j] += body.polar_inertia_kgm2
        fixed = set()
        if mode == "lateral":
            fixed.add(0)
            if self.top == "clamped":
                fixed.add(1)
            for d in self.stabiliser_depths_m:
                fixed.add(2 * self.node_at(d))
            kinds = ("v", "theta")
            labels_full = [(j, kinds[i]) for j in range(n_nodes) for i in range(2)]
            bit_full = 2 * (n_nodes - 1)
        else:
            fixed.add(0)
            kind = "u" if mode == "axial" else "phi"
            labels_full = [(j, kind) for j in range(n_nodes)]
            bit_full = n_nodes - 1
        free = np.array([i for i in range(n) if i not in fixed])
        Kr = K[np.ix_(free, free)]
        Mr = M[np.ix_(free, free)]
        hit = np.flatnonzero(free == bit_full)
        bit_dof = int(hit[0]) if hit.size else None  # None: the bit DOF is constrained
        return AssembledModel(mode=mode, K=Kr, M=Mr, dof_labels=tuple(labels_full[i] for i in free),
                              bit_dof=bit_dof, node_depths_m=self.node_depths_m.copy(), free_dofs=free,
                              n_full_dofs=n)

    # ------------------------------------------------------------------ modal
    def modal(self, mode: str):
        """The :class:`bitlab.fe.modal.ModalModel` of ``mode`` (cached)."""
        from .modal import ModalModel
        asm = self.matrices(mode)
        if ("modal", mode) not in self._cache:
            self._cache[("modal", mode)] = ModalModel.from_assembled(asm)
        return self._cache[("modal", mode)]

    @renamed_keywords(mode="motion")
    def natural_frequencies(self, motion: str) -> np.ndarray:
        """Natural frequencies of ``motion`` in Hz, ascending (all modes of the model; Tables 6-1, 6-4, 6-7).

        Parameters
        ----------
        motion : str
            "lateral", "axial" or "torsional" (old keyword ``mode=`` warns).

        Examples
        --------
        >>> import bitlab
        >>> bitlab.thesis_drillstring().natural_frequencies("axial")[:2].round(1)
        array([ 33.5, 100.8])
        """
        return self.modal(motion).frequencies_hz.copy()

    def with_elements_per_element(self, factor: int) -> "Drillstring":
        """Deprecated name of :meth:`refined` (kept for one release; warns)."""
        warnings.warn("Drillstring.with_elements_per_element() is deprecated; use Drillstring.refined()",
                      DeprecationWarning, stacklevel=2)
        return self.refined(factor)

    def refined(self, factor: int) -> "Drillstring":
        """The same string with every segment's mesh refined ``factor`` (>= 1) times."""
        check_int("factor", factor, lo=1)
        segs = tuple(Segment(s.length_m, s.outer_diameter_m, s.inner_diameter_m, s.n_elements * factor,
                             s.material, s.axial_force_n, s.name) for s in self.segments)
        return Drillstring(segs, self.stabiliser_depths_m, self.top, self.rigid_bodies,
                           self.mud_density_kgm3, self.added_mass_coefficient, self.name)
