r"""Finite-element mesh of a :class:`~drillwhirl.beam.string.DrillString`.

Nodes are numbered from the top (:math:`z = 0`) down; :math:`z` is depth (m).  Each
section is divided into equal elements (counts from
:attr:`DrillString.element_counts`), so section boundaries are always nodes and the
section properties are constant inside every element.  Optional extra node depths
(stabiliser positions, sensor positions, ...) split the element that contains them; a
depth within ``1e-9 L`` of an existing node snaps to it.

Global degrees of freedom: node :math:`i` carries :math:`w_i` (lateral deflection, m)
at index :math:`2i` and :math:`\theta_i = \mathrm{d}w/\mathrm{d}z` (rad) at
:math:`2i + 1`; ``Mesh.dof_index[i] == [2 i, 2 i + 1]``.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Iterable

import numpy as np
from numpy.typing import NDArray

from ..errors import InputError
from .string import DrillString, with_elements

__all__ = ["Mesh", "mesh"]


@dataclass(frozen=True, eq=False)
class Mesh:
    """Nodes, elements and per-element properties of a meshed string (SI).

    Attributes
    ----------
    string : DrillString
        The string that was meshed.
    z_nodes : ndarray, shape (n_nodes,)
        Node depths (m), increasing, ``z_nodes[0] = 0``, ``z_nodes[-1] = L``.
    element_section : ndarray of int, shape (n_elements,)
        Index of the section each element belongs to.
    element_length : ndarray, shape (n_elements,)
        Element lengths (m).
    ei : ndarray, shape (n_elements,)
        Bending stiffness :math:`EI` (N m²).
    rho_a : ndarray, shape (n_elements,)
        Mass per length :math:`\\rho_s A` (kg/m) (fluid added mass not included).
    dof_index : ndarray of int, shape (n_nodes, 2)
        Global DOF numbers ``[w, theta]`` of every node.
    """

    string: DrillString
    z_nodes: NDArray[np.float64]
    element_section: NDArray[np.int64]
    element_length: NDArray[np.float64]
    ei: NDArray[np.float64]
    rho_a: NDArray[np.float64]
    dof_index: NDArray[np.int64]

    @property
    def n_nodes(self) -> int:
        return int(self.z_nodes.size)

    @property
    def n_elements(self) -> int:
        return int(self.element_length.size)

    @property
    def n_dofs(self) -> int:
        return 2 * self.n_nodes

    @property
    def element_dofs(self) -> NDArray[np.int64]:
        """Global DOFs of each element, shape (n_elements, 4): ``[w1, θ1, w2, θ2]``."""
        i = np.arange(self.n_elements)
        return np.stack([2 * i, 2 * i + 1, 2 * i + 2, 2 * i + 3], axis=1)

    def node_at(self, z_m: float, field: str = "z") -> int:
        """Index of the node at depth ``z_m`` (m); InputError if there is none there."""
        tol = 1e-9 * self.z_nodes[-1]
        k = int(np.argmin(np.abs(self.z_nodes - z_m)))
        if abs(self.z_nodes[k] - z_m) > tol:
            raise InputError(field, z_m, "the depth of a mesh node (add it with extra_nodes_m)")
        return k


def mesh(
    string: DrillString,
    extra_nodes_m: Iterable[float] | None = None,
    elements: int | None = None,
) -> Mesh:
    """Mesh ``string`` with equal elements per section plus optional exact nodes.

    Parameters
    ----------
    string : DrillString
        The string.
    extra_nodes_m : iterable of float, optional
        Depths (m, 0 <= z <= L) that must be nodes; each splits the element containing it.
    elements : int, optional
        Override the total element count (shared by length, see
        :attr:`DrillString.element_counts`).

    Returns
    -------
    Mesh
    """
    if elements is not None:
        string = with_elements(string, elements)
    z = [0.0]
    sec = []
    top = 0.0
    for k, (s, n) in enumerate(zip(string.sections, string.element_counts)):
        pts = top + s.length_m * np.arange(1, n + 1) / n
        z.extend(pts.tolist())
        sec.extend([k] * n)
        top += s.length_m
    z_arr = np.asarray(z)
    z_arr[-1] = string.length_m
    sec_arr = np.asarray(sec, dtype=np.int64)
    length = string.length_m
    tol = 1e-9 * length
    for i, ze in enumerate([] if extra_nodes_m is None else list(extra_nodes_m)):
        fname = f"extra_nodes_m[{i}]"
        if isinstance(ze, bool) or not isinstance(ze, (int, float, np.floating, np.integer)) \
                or not np.isfinite(ze) or ze < -tol or ze > length + tol:
            raise InputError(fname, ze, f"a depth 0 <= z <= {length:g} m")
        ze = float(ze)
        if np.min(np.abs(z_arr - ze)) <= tol:
            continue
        j = int(np.searchsorted(z_arr, ze))  # z_arr[j-1] < ze < z_arr[j]; element j-1
        z_arr = np.insert(z_arr, j, ze)
        sec_arr = np.insert(sec_arr, j - 1, sec_arr[j - 1])
    secs = string.sections
    ei = np.array([secs[k].bending_stiffness_n_m2 for k in sec_arr])
    rho_a = np.array([secs[k].mass_per_length_kg_m for k in sec_arr])
    n_nodes = z_arr.size
    dof = np.arange(2 * n_nodes, dtype=np.int64).reshape(n_nodes, 2)
    return Mesh(
        string=string,
        z_nodes=z_arr,
        element_section=sec_arr,
        element_length=np.diff(z_arr),
        ei=ei,
        rho_a=rho_a,
        dof_index=dof,
    )
