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

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from . import elements as el
from ..data import chevallier_properties, new_model_settings
from ..defaults import MOTIONS
from ..checks import (BadTypeError, check_choice, check_int, check_nonnegative, check_positive, check_real,
                      scalar)
from ..plausibility import (check_axial_force_n, check_moduli_consistent, check_mud_density_kgm3,
                            check_segment_length_m, check_tube_diameter_m, check_tube_material)

TOP_CONDITIONS = ("clamped", "pinned")
#: Most finite elements a drillstring may have (all segments together). The matrices are dense: the
#: lateral model of 4096 elements has 8194 DOFs, 2 x 537 MB for K and M and an eigen-solve of minutes;
#: 10**6 elements would need 7.28 TiB per matrix. The converged models of notebook 11 use 512.
MAX_ELEMENTS = 4096

__all__ = ["AssembledModel", "Drillstring", "MAX_ELEMENTS", "Material", "RigidBody", "STEEL", "Segment",
           "TOP_CONDITIONS"]


@dataclass(frozen=True)
class Material:
    """Isotropic elastic material (SI). Defaults: the steel of Table 4-1 and eq. (6-2).

    Parameters
    ----------
    name : str, default "steel"
        Label.
    youngs_modulus_pa : float
        Young's modulus E, Pa (default Table 4-1's).
    shear_modulus_pa : float
        Shear modulus G, Pa (default eq. 6-2's).
    density_kgm3 : float
        Density, kg/m^3 (default Table 4-1's).
    """

    name: str = "steel"
    youngs_modulus_pa: float = chevallier_properties("drill_collars")["youngs_modulus"]
    shear_modulus_pa: float = new_model_settings()["shear_modulus"]
    density_kgm3: float = chevallier_properties("drill_collars")["density"]

    def __post_init__(self):
        check_tube_material(self.youngs_modulus_pa, self.shear_modulus_pa, self.density_kgm3)
        check_moduli_consistent(self.youngs_modulus_pa, self.shear_modulus_pa)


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
        Constant axial force P (N), positive in tension (eq. 3-1); at most twice the yield of the strongest
        drillstring steels, |P| / A <= 2 GPa (:func:`bitlab.plausibility.check_axial_force_n`)
    name : str, default ""
        Label, e.g. ``"drill collar"``

    Notes
    -----
    ``length_m`` must lie in [1e-3, 2e4] m (a length in millimetres is refused naming the slip) and
    ``n_elements`` in [1, :data:`MAX_ELEMENTS`].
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
        check_segment_length_m("length_m", self.length_m)
        check_positive("outer_diameter_m", self.outer_diameter_m)
        check_tube_diameter_m("outer_diameter_m", self.outer_diameter_m)
        check_nonnegative("inner_diameter_m", self.inner_diameter_m)
        if self.inner_diameter_m >= self.outer_diameter_m:
            raise ValueError(
                f"inner_diameter_m = {self.inner_diameter_m!r} must be smaller than "
                f"outer_diameter_m = {self.outer_diameter_m!r}; allowed: [0, {self.outer_diameter_m!r})")
        try:
            check_int("n_elements", self.n_elements, lo=1, hi=MAX_ELEMENTS)
        except BadTypeError:
            raise
        except ValueError as err:
            raise ValueError(f"{err} (MAX_ELEMENTS: the dense matrices of more elements do not fit in memory; "
                             f"{_dense_size(self.n_elements)} per matrix for the lateral model)") from None
        check_real("axial_force_n", self.axial_force_n)
        check_axial_force_n("axial_force_n", self.axial_force_n, self.area_m2)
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


def _dense_size(n_elements: int) -> str:
    """Size of one dense lateral matrix of ``n_elements`` elements, e.g. ``'7.28 TiB'``."""
    size = float((2 * (n_elements + 1)) ** 2 * 8)
    for unit in ("B", "KiB", "MiB", "GiB", "TiB", "PiB"):
        if size < 1024 or unit == "PiB":
            return f"{size:.3g} {unit}"
        size /= 1024


@dataclass(frozen=True)
class RigidBody:
    """A lumped rigid body attached at the node at ``depth_m`` (e.g. the bit).

    ``mass_kg`` adds to the lateral and axial translation, ``transverse_inertia_kgm2``
    to the lateral rotation (slope) and ``polar_inertia_kgm2`` to the twist.

    Parameters
    ----------
    depth_m : float
        Depth of its node from the top, m.
    mass_kg : float, default 0
        Mass, kg (lateral and axial translation).
    polar_inertia_kgm2 : float, default 0
        Polar moment of inertia, kg m^2 (twist).
    transverse_inertia_kgm2 : float, default 0
        Transverse moment of inertia, kg m^2 (lateral rotation).
    name : str, default ""
        Label, e.g. ``"bit"``.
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

    Parameters
    ----------
    mode : str
        The motion: "lateral", "torsional" or "axial".
    K : numpy.ndarray
        Stiffness matrix on the free DOFs.
    M : numpy.ndarray
        Mass matrix on the free DOFs.
    dof_labels : tuple
        Name of each free DOF (node index and kind).
    bit_dof : int
        Index of the free DOF the bit's impulses load.
    node_depths_m : numpy.ndarray
        Depth of each node from the top, m.
    free_dofs : numpy.ndarray
        Indices of the free DOFs among all DOFs.
    n_full_dofs : int
        Number of DOFs before the constraints.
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
        each must coincide with a node, in (0, total length]; a sequence even for one stabiliser, e.g.
        ``(16.8,)`` (a bare number is refused). A stabiliser at the bit (total length) suits modal checks
        (a pinned-pinned beam), but the bit's impulses cannot load the lateral model then: the lateral
        energy refuses it.
    top : str, default "clamped"
        ``"clamped"`` (default, section 4.3) or ``"pinned"``
    rigid_bodies : sequence of RigidBody, default ()
        Sequence of :class:`RigidBody` at nodes
    mud_density_kgm3, added_mass_coefficient : float, default 0
        Fluid added mass of eq. (3-3) for the
        lateral mode (M_i: mud inside the bore; C_m M_o: C_m times the mud the tube
        displaces); both 0 by default (section 4.4: no added mass). The density is refused above
        3500 kg/m^3 and warned below 50 kg/m^3 (a specific gravity or ppg given as kg/m^3)
    name : str, default ""
        Label

    Notes
    -----
    The total number of elements is at most :data:`MAX_ELEMENTS`. Compression past the string's lateral
    buckling load is refused (for every motion) before any eigen-solve.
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
        depths = scalar(self.stabiliser_depths_m)
        if isinstance(depths, (str, bytes)) or not hasattr(depths, "__iter__"):
            raise BadTypeError(f"stabiliser_depths_m = {depths!r} is not a sequence (a {type(depths).__name__}); "
                               f"allowed: a sequence of depths in m, e.g. ({depths!r},) for one stabiliser or () "
                               "for none")
        object.__setattr__(self, "stabiliser_depths_m",
                           tuple(check_real("stabiliser_depths_m", d) for d in depths))
        if isinstance(self.rigid_bodies, RigidBody) or not hasattr(self.rigid_bodies, "__iter__"):
            raise BadTypeError(f"rigid_bodies = {self.rigid_bodies!r} is not a sequence; allowed: a sequence of "
                               "bitlab.RigidBody, e.g. (body,)")
        object.__setattr__(self, "rigid_bodies", tuple(self.rigid_bodies))
        if len(self.segments) == 0:
            raise ValueError("segments = () is empty; allowed: at least one bitlab.Segment")
        for s in self.segments:
            if not isinstance(s, Segment):
                raise ValueError(f"segments contains {s!r}, which is not a bitlab.Segment")
        check_choice("top", self.top, TOP_CONDITIONS)
        check_mud_density_kgm3("mud_density_kgm3", self.mud_density_kgm3)
        check_nonnegative("added_mass_coefficient", self.added_mass_coefficient)
        if self.n_elements > MAX_ELEMENTS:
            counts = [s.n_elements for s in self.segments]
            raise ValueError(f"segments have {self.n_elements} elements in all ({counts}), outside the allowed range "
                             f"[1, {MAX_ELEMENTS}] (MAX_ELEMENTS: the dense matrices of more elements do not fit in "
                             f"memory; {_dense_size(self.n_elements)} per matrix for the lateral model)")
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

    def check_bit_free(self, motion: str) -> None:
        """Refuse a model whose bit DOF of ``motion`` is constrained (a stabiliser at the bit, lateral motion):
        the bit's impulses would do no work on it. ``ValueError`` naming ``stabiliser_depths_m``.

        Parameters
        ----------
        motion : str
            "lateral", "axial" or "torsional" (only the lateral bit DOF can be constrained).
        """
        if motion != "lateral":
            return
        for d in self.stabiliser_depths_m:
            if self.node_at(d, "stabiliser_depths_m") == self.bit_node:
                raise ValueError(
                    f"stabiliser_depths_m = {self.stabiliser_depths_m!r} puts a stabiliser at {d:g} m, the bit "
                    f"(the string is {self.length_m:g} m long): the bit's lateral displacement is fixed, so the "
                    f"inserts' impulses at the bit cannot load the lateral model; allowed for the lateral energy: "
                    f"stabiliser depths in (0, {self.length_m:g}) m, above the bit")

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

    def matrices(self, motion: str) -> AssembledModel:
        """Assemble and constrain K and M for ``motion`` (see the module docstring).

        Parameters
        ----------
        motion : {"lateral", "torsional", "axial"}
            The motion to assemble.
        """
        check_choice("motion", motion, MOTIONS)
        cache = self._cache
        if ("asm", motion) not in cache:
            cache[("asm", motion)] = self._assemble(motion)
        return cache[("asm", motion)]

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
    def modal(self, motion: str):
        """The :class:`bitlab.fe.modal.ModalModel` of ``motion`` (cached).

        Parameters
        ----------
        motion : {"lateral", "torsional", "axial"}
            The motion whose modal model is returned.
        """
        from .modal import ModalModel
        asm = self.matrices(motion)
        if ("modal", motion) not in self._cache:
            self.check_buckling()
            self._cache[("modal", motion)] = ModalModel.from_assembled(asm)
        return self._cache[("modal", motion)]

    def check_buckling(self) -> None:
        """Refuse compression past the string's lateral buckling load, whatever the motion studied.

        The axial and torsional models do not contain the axial force, but a string compressed past
        buckling has no straight equilibrium for them to vibrate about. The test is a Cholesky factorisation of
        the lateral stiffness (elastic plus geometric, eq. 3-1), cheaper than the eigen-solve it precedes; on
        failure the buckling load factor (the generalised eigenproblem of the two stiffness parts) gives the
        largest compression allowed. ``ValueError`` naming ``axial_force_n`` and that limit.
        """
        forces = [s.axial_force_n for s in self.segments]
        if min(forces) >= 0.0 or self._cache.get("buckling_ok"):
            return
        K = self.matrices("lateral").K
        try:
            np.linalg.cholesky(K)
            self._cache["buckling_ok"] = True
            return
        except np.linalg.LinAlgError:
            pass
        import scipy.linalg
        elastic = self._lateral_elastic_stiffness()
        try:
            mu = scipy.linalg.eigh(K - elastic, elastic, eigvals_only=True)
        except (np.linalg.LinAlgError, ValueError):
            return      # the elastic part itself is singular (not constrained): from_assembled says so
        factor = -1.0 / mu.min() if mu.min() < 0 else np.inf
        k = int(np.argmin(forces))
        seg = self.segments[k]
        label = f" ({seg.name!r})" if seg.name else ""
        limit = forces[k] * factor
        others = "" if len(self.segments) == 1 else (
            f"; with the other segments' forces scaled alike: every axial_force_n times {factor:.4g}")
        raise ValueError(
            f"axial_force_n = {forces[k]!r} N of segment {k}{label} compresses the string past its lateral buckling "
            f"load (the lateral stiffness with the geometric term of eq. 3-1 is not positive definite: the lateral "
            f"eigen-solve would give a non-positive eigenvalue, and no motion has a straight equilibrium to vibrate about); the string buckles at {factor:.4g} x the given forces; "
            f"allowed: axial_force_n > {limit:.6g} N for this string, its supports and mesh{others}")

    def _lateral_elastic_stiffness(self) -> np.ndarray:
        """The reduced lateral stiffness without the axial force's geometric term."""
        asm = self.matrices("lateral")
        n = asm.n_full_dofs
        K = np.zeros((n, n))
        for e, seg in enumerate(self.element_segments()):
            ei = seg.material.youngs_modulus_pa * seg.second_moment_m4
            K[2 * e:2 * e + 4, 2 * e:2 * e + 4] += el.beam_elastic_stiffness(seg.element_length_m, ei)
        return K[np.ix_(asm.free_dofs, asm.free_dofs)]

    def natural_frequencies(self, motion: str) -> np.ndarray:
        """Natural frequencies of ``motion`` in Hz, ascending (all modes of the model; Tables 6-1, 6-4, 6-7).

        Parameters
        ----------
        motion : str
            "lateral", "axial" or "torsional".

        Examples
        --------
        >>> import bitlab
        >>> bitlab.thesis_drillstring().natural_frequencies("axial")[:2].round(1)
        array([ 33.5, 100.8])
        """
        return self.modal(motion).frequencies_hz.copy()

    def refined(self, factor: int) -> "Drillstring":
        """The same string with every segment's mesh refined ``factor`` (>= 1) times.

        Parameters
        ----------
        factor : int
            Elements per former element (>= 1).
        """
        check_int("factor", factor, lo=1)
        if self.n_elements * factor > MAX_ELEMENTS:
            raise ValueError(f"factor = {factor} refines {self.n_elements} elements to {self.n_elements * factor}, "
                             f"above MAX_ELEMENTS = {MAX_ELEMENTS}; allowed: factor in [1, "
                             f"{max(1, MAX_ELEMENTS // self.n_elements)}]")
        segs = tuple(Segment(s.length_m, s.outer_diameter_m, s.inner_diameter_m, s.n_elements * factor,
                             s.material, s.axial_force_n, s.name) for s in self.segments)
        return Drillstring(segs, self.stabiliser_depths_m, self.top, self.rigid_bodies,
                           self.mud_density_kgm3, self.added_mass_coefficient, self.name)
