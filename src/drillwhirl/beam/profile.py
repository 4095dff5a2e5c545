r"""A beam given element by element, assembled in banded form.

The paper string (:class:`~drillwhirl.beam.string.DrillString`) has a few uniform sections;
a bottom-hole assembly has dozens of components, a buoyed weight, a weight on bit and
interior supports.  :class:`ElementBeam` is the general input both reduce to: node
positions and per-element section properties.  The matrices are the same element matrices
(:mod:`drillwhirl.beam.elements`) with the same DOF numbering as
:mod:`drillwhirl.beam.assembly` -- node :math:`i` carries :math:`w_i` at :math:`2i` and
:math:`\theta_i` at :math:`2i+1` (lateral), or one DOF :math:`i` (axial, torsional bars) --
added into banded storage (:func:`~drillwhirl.beam.banded.assemble_banded`) on the DOFs left
free by supports and boundary conditions.

* Lateral (Euler--Bernoulli, Hermite): :math:`K = K_e + K_g(N)`, :math:`N` the nodal axial
  force (tension positive, linear inside each element: the consistent ``exact`` matrix),
  consistent mass of the lateral mass per length :math:`\mu_l`, consistent loads of a
  uniform lateral load per element.
* Bars (axial, torsional): linear two-node elements, :math:`EA` or :math:`GJ` and the mass
  or polar inertia per length.

Coordinates: ``z_nodes`` increasing from 0 (which end is 0 is the caller's choice: the
bit for a BHA).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .banded import assemble_banded, free_numbering
from .elements import (
    bar_mass_matrix,
    bar_stiffness_matrix,
    geometric_matrix_exact,
    mass_matrix,
    stiffness_matrix,
    uniform_load_vector,
)

__all__ = ["ElementBeam", "LateralParts", "LateralBands", "lateral_parts", "lateral_element_stiffness",
           "lateral_bands", "lateral_forces", "lateral_load", "bar_bands", "lateral_fixed_dofs"]


@dataclass(frozen=True, eq=False)
class ElementBeam:
    """Node positions and per-element section properties (SI).

    Attributes
    ----------
    z_nodes : ndarray (n_nodes,)
        Node positions (m), strictly increasing.
    ei : ndarray (n_elements,)
        Bending stiffness :math:`EI` (N m²).
    lateral_mass : ndarray (n_elements,)
        Mass per length carried in lateral motion (kg/m).
    """

    z_nodes: NDArray[np.float64]
    ei: NDArray[np.float64]
    lateral_mass: NDArray[np.float64]

    @property
    def n_nodes(self) -> int:
        return int(self.z_nodes.size)

    @property
    def n_elements(self) -> int:
        return int(self.z_nodes.size - 1)

    @property
    def element_length(self) -> NDArray[np.float64]:
        return np.diff(self.z_nodes)

    @property
    def element_dofs(self) -> NDArray[np.int64]:
        """Lateral DOFs of each element, ``[w1, θ1, w2, θ2] = 2e + [0, 1, 2, 3]``."""
        return 2 * np.arange(self.n_elements)[:, None] + np.arange(4)[None, :]


@dataclass(frozen=True, eq=False)
class LateralBands:
    """Banded lateral matrices on the free DOFs.

    ``K = Ke + Kg(N)`` (N/m, N/rad, N m/rad blocks), ``M`` consistent mass; ``numbering[g]``
    is the row of global DOF ``g`` (-1 where fixed); ``free`` lists the free global DOFs.
    """

    K: NDArray[np.float64]
    M: NDArray[np.float64]
    numbering: NDArray[np.int64]

    @property
    def free(self) -> NDArray[np.int64]:
        return np.flatnonzero(self.numbering >= 0)

    def expand(self, q: NDArray[np.float64], n_dofs: int) -> NDArray[np.float64]:
        """Vector(s) on the free DOFs (leading axis) -> all DOFs, zeros where fixed."""
        out = np.zeros((n_dofs,) + q.shape[1:], dtype=q.dtype)
        out[self.free] = q
        return out


def lateral_fixed_dofs(n_nodes: int, nodes_w: ArrayLike = (), nodes_theta: ArrayLike = ()) -> NDArray[np.bool_]:
    """Mask of the lateral DOFs fixed by pinned (``w``) and clamped (``w`` and ``θ``) nodes."""
    fixed = np.zeros(2 * n_nodes, dtype=bool)
    fixed[2 * np.asarray(nodes_w, dtype=np.int64)] = True
    fixed[2 * np.asarray(nodes_theta, dtype=np.int64) + 1] = True
    return fixed


@dataclass(frozen=True, eq=False)
class LateralParts:
    r"""Element matrices of a beam that do not depend on its axial force.

    The consistent geometric stiffness is linear in the nodal forces,
    :math:`K_g = N_1 G_1 + N_2 G_2` (:func:`~drillwhirl.beam.elements.geometric_matrix_exact`
    with unit forces), so the element stiffness at any axial-force profile is
    :math:`K_e + N_1 G_1 + N_2 G_2`: no element matrix is rebuilt in a sweep.
    """

    beam: ElementBeam
    ke: NDArray[np.float64]
    g1: NDArray[np.float64]
    g2: NDArray[np.float64]
    me: NDArray[np.float64]


def lateral_parts(beam: ElementBeam) -> LateralParts:
    """Bending, geometric (per unit nodal force) and mass element matrices of ``beam``."""
    le = beam.element_length
    one, zero = np.ones_like(le), np.zeros_like(le)
    return LateralParts(beam=beam, ke=stiffness_matrix(beam.ei, le), g1=geometric_matrix_exact(one, zero, le),
                        g2=geometric_matrix_exact(zero, one, le), me=mass_matrix(beam.lateral_mass, le))


def lateral_element_stiffness(parts: LateralParts, axial_force: ArrayLike) -> NDArray[np.float64]:
    r""":math:`K_e + N_1 G_1 + N_2 G_2` of every element (N/m ...) for the nodal axial force
    :math:`N` (N, tension positive)."""
    n = np.asarray(axial_force, dtype=float)
    return parts.ke + n[:-1, None, None] * parts.g1 + n[1:, None, None] * parts.g2


def lateral_bands(beam: ElementBeam | LateralParts, axial_force: ArrayLike, fixed: NDArray[np.bool_], *,
                  with_mass: bool = True, element_stiffness: NDArray[np.float64] | None = None) -> LateralBands:
    r"""Banded :math:`K_e + K_g(N)` and :math:`M` of ``beam`` on the DOFs not ``fixed``.

    Parameters
    ----------
    beam : ElementBeam or LateralParts
        The beam, or its element matrices (:func:`lateral_parts`, reused in sweeps).
    axial_force : array_like (n_nodes,)
        Axial force :math:`N` at the nodes (N, tension positive); linear inside elements.
    fixed : ndarray of bool (2 n_nodes,)
        Lateral DOFs held at zero (:func:`lateral_fixed_dofs`).
    with_mass : bool
        Also assemble :math:`M` (else an empty array).
    element_stiffness : ndarray (n_elements, 4, 4), optional
        The element stiffness already computed for this ``axial_force``.
    """
    parts = beam if isinstance(beam, LateralParts) else lateral_parts(beam)
    ke = lateral_element_stiffness(parts, axial_force) if element_stiffness is None else element_stiffness
    num = free_numbering(~np.asarray(fixed, dtype=bool))
    dofs = parts.beam.element_dofs
    k = assemble_banded(ke, dofs, num)
    m = assemble_banded(parts.me, dofs, num) if with_mass else np.empty((0, 0))
    return LateralBands(K=k, M=m, numbering=num)


def lateral_forces(beam: ElementBeam, element_stiffness: NDArray[np.float64], u: NDArray[np.float64]) -> NDArray:
    """Internal nodal forces :math:`K u` on all lateral DOFs, element by element (N, N m)."""
    dofs = beam.element_dofs
    fe = np.einsum("eab,eb->ea", element_stiffness, u[dofs])
    out = np.zeros(2 * beam.n_nodes)
    np.add.at(out, dofs, fe)
    return out


def lateral_load(beam: ElementBeam, q: ArrayLike) -> NDArray[np.float64]:
    r"""Consistent global load vector (all lateral DOFs) of a uniform load :math:`q_e` (N/m)
    on each element (:func:`~drillwhirl.beam.elements.uniform_load_vector`)."""
    fe = uniform_load_vector(np.broadcast_to(np.asarray(q, dtype=float), (beam.n_elements,)), beam.element_length)
    f = np.zeros(2 * beam.n_nodes)
    np.add.at(f, beam.element_dofs, fe)
    return f


def bar_bands(z_nodes: ArrayLike, stiffness: ArrayLike, inertia: ArrayLike,
              fixed_nodes: ArrayLike = ()) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.int64]]:
    r"""Banded stiffness and consistent mass of a chain of bar elements (axial or torsional).

    Parameters
    ----------
    z_nodes : array_like (n_nodes,)
        Node positions (m).
    stiffness : array_like (n_elements,)
        :math:`EA` (N) or :math:`GJ` (N m²).
    inertia : array_like (n_elements,)
        Mass per length (kg/m) or polar inertia per length (kg m).
    fixed_nodes : array_like of int
        Nodes held at zero displacement (or rotation).

    Returns
    -------
    K, M : ndarray (2, n_free)
        Upper banded storage (half-bandwidth 1).
    numbering : ndarray of int (n_nodes,)
    """
    z = np.asarray(z_nodes, dtype=float)
    le = np.diff(z)
    keep = np.ones(z.size, dtype=bool)
    keep[np.asarray(fixed_nodes, dtype=np.int64)] = False
    num = free_numbering(keep)
    dofs = np.arange(le.size)[:, None] + np.arange(2)[None, :]
    k = assemble_banded(bar_stiffness_matrix(stiffness, le), dofs, num)
    m = assemble_banded(bar_mass_matrix(inertia, le), dofs, num)
    return k, m, num
