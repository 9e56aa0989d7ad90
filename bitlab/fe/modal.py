"""Undamped modal analysis of an assembled drillstring (thesis eqs. 3-12..3-18).

Natural frequencies and mass-normalised mode shapes come from the generalised
symmetric eigenproblem ``K phi = omega^2 M phi`` solved with
:func:`scipy.linalg.eigh` (never ``eig(inv(M) @ K)``). With mass normalisation the
generalised matrices of eqs. (3-14) and (3-16) are ``M' = I`` and
``K' = diag(omega^2)``.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg

from ..checks import check_int

__all__ = ["ModalModel"]


@dataclass(frozen=True)
class ModalModel:
    """Modal data of one vibration mode of a drillstring.

    Attributes
    ----------
    mode : str
        ``"lateral"``, ``"axial"`` or ``"torsional"``
    K, M : numpy.ndarray
        Reduced stiffness and mass matrices (SI)
    omega : numpy.ndarray
        Natural circular frequencies (rad/s), ascending
    shapes : numpy.ndarray
        Mass-normalised mode shapes, one column per mode (``shapes.T @ M @ shapes = I``)
    bit_dof : int
        Index of the DOF the bit impulses load
    dof_labels : tuple
        (node, kind) of every free DOF
    node_depths_m : numpy.ndarray
        Depth of every node (m)
    free_dofs : numpy.ndarray
        Indices of the free DOFs in the unconstrained numbering
    n_full_dofs : int
        DOF count before constraints
    """

    mode: str
    K: np.ndarray
    M: np.ndarray
    omega: np.ndarray
    shapes: np.ndarray
    bit_dof: int
    dof_labels: tuple
    node_depths_m: np.ndarray
    free_dofs: np.ndarray
    n_full_dofs: int

    @classmethod
    def from_assembled(cls, asm) -> "ModalModel":
        """The modal model of an assembled, constrained model: the eigenpairs of K phi = omega^2 M phi.

        Parameters
        ----------
        asm : bitlab.fe.drillstring.AssembledModel
            K, M (free DOFs) and the labels of one motion (:meth:`bitlab.Drillstring.matrices`).

        Returns
        -------
        ModalModel
            Angular frequencies (rad/s) ascending and M-orthonormal shapes, signed so that the bit's entry
            (or the largest) is positive; ``ValueError`` if an eigenvalue is not positive (buckled or free).
        """
        w2, phi = scipy.linalg.eigh(asm.K, asm.M)
        if np.any(w2 <= 0):
            raise ValueError(
                f"the {asm.mode} model has a non-positive eigenvalue ({w2.min():.3g} rad^2/s^2): it is "
                "unstable (compressive axial force above buckling) or not constrained against rigid motion")
        # eigh returns M-orthonormal vectors; fix the sign so the bit DOF (or the largest entry) is positive
        ref = phi[asm.bit_dof] if asm.bit_dof is not None else phi[np.argmax(np.abs(phi), axis=0), np.arange(phi.shape[1])]
        sign = np.where(np.abs(ref) > 1e-12 * np.abs(phi).max(axis=0), np.sign(ref), 1.0)
        phi = phi * sign
        return cls(asm.mode, asm.K, asm.M, np.sqrt(w2), phi, asm.bit_dof, asm.dof_labels,
                   asm.node_depths_m, asm.free_dofs, asm.n_full_dofs)

    @property
    def n_modes(self) -> int:
        """Number of modes kept."""
        return len(self.omega)

    @property
    def frequencies_hz(self) -> np.ndarray:
        """Natural frequencies (Hz), ascending."""
        return self.omega / (2.0 * np.pi)

    def participation(self, dof: int | None = None) -> np.ndarray:
        """Modal amplitude of a unit load at ``dof`` (default: the bit): ``shapes[dof, :]`` (eq. 3-17).

        Parameters
        ----------
        dof : int, optional
            Index of the loaded degree of freedom among the free ones (default: the bit's).
        """
        if dof is None and self.bit_dof is None:
            raise ValueError("dof = None (the bit) is constrained in this model; allowed: a free DOF index")
        d = self.bit_dof if dof is None else check_int("dof", dof, lo=0, hi=self.K.shape[0] - 1)
        return self.shapes[d].copy()

    def shape_on_nodes(self, k: int, component: int = 0) -> np.ndarray:
        """Mode ``k`` (0-based) on all nodes, constrained DOFs set to zero.

        For the lateral mode ``component`` 0 is the displacement, 1 the slope.

        Parameters
        ----------
        k : int
            Mode index, 0-based, in [0, n_modes - 1].
        component : int, default 0
            Lateral modes: 0 the displacement (m), 1 the slope (rad); 0 for rods.
        """
        check_int("k", k, lo=0, hi=self.n_modes - 1)
        per = 2 if self.mode == "lateral" else 1
        full = np.zeros(self.n_full_dofs)
        full[self.free_dofs] = self.shapes[:, k]
        return full[component::per]

    def truncated(self, n_modes: int) -> "ModalModel":
        """The same model keeping only the lowest ``n_modes`` modes.

        Parameters
        ----------
        n_modes : int
            Number of modes kept, in [1, the model's mode count].
        """
        n = check_int("n_modes", n_modes, lo=1, hi=self.n_modes)
        return ModalModel(self.mode, self.K, self.M, self.omega[:n], self.shapes[:, :n], self.bit_dof,
                          self.dof_labels, self.node_depths_m, self.free_dofs, self.n_full_dofs)
