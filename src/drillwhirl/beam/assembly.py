r"""Global assembly, boundary conditions and the affine hook-load decomposition.

Because the axial force is :math:`N(z) = H - W(z)` and both geometric-stiffness
formulations are linear in the nodal forces, the global stiffness is affine in the hook
load :math:`H`:

.. math::

    K(H) = K_e + K_{g0} + H\,K_{g1},

where :math:`K_{g0} = K_g(-W(z))` is the geometric stiffness of the self-weight alone
(:math:`H = 0`) and :math:`K_{g1} = K_g(1)` that of a uniform unit tension (1 N).
:func:`assemble_parts` builds the four :math:`H`-independent matrices once; every
hook load after that costs one matrix addition.

Public contract for model reduction (static condensation, mass lumping)
----------------------------------------------------------------------
:func:`assemble` returns an :class:`Assembled` whose matrices are restricted to the
free DOFs.  The DOF bookkeeping:

* ``z_nodes[i]`` is the depth (m) of node ``i`` (top = 0);
* ``dof_index[i] = [2 i, 2 i + 1]`` are the *global* DOFs ``[w_i, θ_i]``
  (deflection in m, rotation in rad);
* ``free_dofs`` lists the global DOFs kept after the boundary conditions, increasing;
  row/column ``k`` of ``K``, ``M``, ... is global DOF ``free_dofs[k]``;
* ``free_position(g)`` maps global DOFs to rows (-1 where constrained), and
  ``translation_rows(nodes)`` gives the rows of the translations of chosen nodes.

Units: rows/columns of :math:`w` are in m, of :math:`\theta` in rad, so ``K`` blocks
are N/m, N/rad, N m/rad and ``M`` blocks kg, kg m, kg m².  To condense onto the
translations of nodes ``S`` (master rows ``m = translation_rows(S)``, slave rows the
rest ``s``): :math:`K_r = K_{mm} - K_{ms} K_{ss}^{-1} K_{sm}`.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Iterable

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import InputError
from .axial import weight_above
from .elements import (
    GEOMETRIC_CHOICES,
    geometric_matrix,
    mass_matrix,
    stiffness_matrix,
)
from .meshing import Mesh, mesh as make_mesh
from .string import DrillString

__all__ = [
    "check_geometric",
    "assemble_global",
    "constrained_dofs",
    "free_dofs",
    "Parts",
    "assemble_parts",
    "Assembled",
    "assemble",
]


def check_geometric(kind: str, field: str = "geometric") -> str:
    """Return ``kind`` if it is one of ``exact``, ``averaged``; else InputError."""
    if kind not in GEOMETRIC_CHOICES:
        raise InputError(field, kind, f"one of {', '.join(GEOMETRIC_CHOICES)}")
    return kind


def assemble_global(m: Mesh, element_matrices: NDArray[np.float64]) -> NDArray[np.float64]:
    """Add element matrices ``(n_elements, 4, 4)`` into a dense ``(n_dofs, n_dofs)`` matrix."""
    out = np.zeros((m.n_dofs, m.n_dofs))
    d = m.element_dofs
    np.add.at(out, (d[:, :, None], d[:, None, :]), element_matrices)
    return out


def constrained_dofs(m: Mesh) -> NDArray[np.int64]:
    """Global DOFs fixed by the boundary conditions (pinned: w; clamped: w, θ; free: none)."""
    fixed = []
    for bc, node in ((m.string.top, 0), (m.string.bottom, m.n_nodes - 1)):
        if bc in ("pinned", "clamped"):
            fixed.append(m.dof_index[node, 0])
        if bc == "clamped":
            fixed.append(m.dof_index[node, 1])
    return np.array(sorted(fixed), dtype=np.int64)


def free_dofs(m: Mesh) -> NDArray[np.int64]:
    """Global DOFs left free by the boundary conditions, increasing."""
    return np.setdiff1d(np.arange(m.n_dofs), constrained_dofs(m))


@dataclass(frozen=True, eq=False)
class Parts:
    """Hook-load independent global matrices (full, no boundary conditions applied).

    ``K(H) = Ke + Kg0 + H * Kg1``; ``M`` is the consistent mass.  See module docstring.
    """

    mesh: Mesh
    geometric: str
    Ke: NDArray[np.float64]
    M: NDArray[np.float64]
    Kg0: NDArray[np.float64]
    Kg1: NDArray[np.float64]
    free_dofs: NDArray[np.int64]

    def restrict(self, a: NDArray[np.float64]) -> NDArray[np.float64]:
        """Rows and columns of ``a`` at the free DOFs."""
        f = self.free_dofs
        return a[np.ix_(f, f)]


def assemble_parts(m: Mesh, geometric: str = "exact") -> Parts:
    """Assemble :math:`K_e`, :math:`M`, :math:`K_{g0}`, :math:`K_{g1}` for mesh ``m``.

    Parameters
    ----------
    m : Mesh
    geometric : {"exact", "averaged"}
        Geometric-stiffness formulation: consistent matrix for the linear force inside
        each element (default) or the paper's Eq. 18 with the averaged nodal force.
    """
    check_geometric(geometric)
    le = m.element_length
    ke = assemble_global(m, stiffness_matrix(m.ei, le))
    me = assemble_global(m, mass_matrix(m.rho_a, le))
    n0 = -weight_above(m.string, m.z_nodes)  # N(z) at H = 0
    kg0 = assemble_global(m, geometric_matrix(n0[:-1], n0[1:], le, geometric))
    one = np.ones_like(le)
    kg1 = assemble_global(m, geometric_matrix(one, one, le, geometric))
    return Parts(mesh=m, geometric=geometric, Ke=ke, M=me, Kg0=kg0, Kg1=kg1,
                 free_dofs=free_dofs(m))


@dataclass(frozen=True, eq=False)
class Assembled:
    """Global matrices at one hook load with the boundary conditions applied.

    Attributes
    ----------
    hook_load_n : float
        Hook load :math:`H` (N).
    K : ndarray (n_free, n_free)
        Total stiffness :math:`K_e + K_g(N)` on the free DOFs.
    M : ndarray (n_free, n_free)
        Consistent mass on the free DOFs.
    Ke, Kg : ndarray (n_free, n_free)
        Bending and geometric parts, ``K = Ke + Kg``, ``Kg = Kg0 + H Kg1``.
    Kg0, Kg1 : ndarray (n_free, n_free)
        Self-weight part and unit-tension part of ``Kg``.
    z_nodes : ndarray (n_nodes,)
        Node depths (m).
    dof_index : ndarray (n_nodes, 2)
        Global DOFs ``[w, θ]`` of each node.
    free_dofs : ndarray (n_free,)
        Global DOF of each row/column.
    axial_force_n : ndarray (n_nodes,)
        :math:`N` at the nodes (N, tension positive).
    geometric : str
        ``"exact"`` or ``"averaged"``.
    mesh : Mesh
    """

    hook_load_n: float
    K: NDArray[np.float64]
    M: NDArray[np.float64]
    Ke: NDArray[np.float64]
    Kg: NDArray[np.float64]
    Kg0: NDArray[np.float64]
    Kg1: NDArray[np.float64]
    z_nodes: NDArray[np.float64]
    dof_index: NDArray[np.int64]
    free_dofs: NDArray[np.int64]
    axial_force_n: NDArray[np.float64]
    geometric: str
    mesh: Mesh

    def free_position(self, global_dofs: ArrayLike) -> NDArray[np.int64]:
        """Row in the free matrices of each global DOF (-1 if it is constrained)."""
        g = np.atleast_1d(np.asarray(global_dofs, dtype=np.int64))
        pos = np.full(self.mesh.n_dofs, -1, dtype=np.int64)
        pos[self.free_dofs] = np.arange(self.free_dofs.size)
        return pos[g]

    def translation_rows(self, nodes: ArrayLike) -> NDArray[np.int64]:
        """Rows of the deflections :math:`w` of ``nodes`` (-1 where pinned/clamped)."""
        return self.free_position(self.dof_index[np.atleast_1d(nodes), 0])

    def expand(self, q_free: NDArray[np.float64]) -> NDArray[np.float64]:
        """Vector(s) on the free DOFs (leading axis) -> all DOFs, zeros where constrained."""
        q = np.asarray(q_free)
        out = np.zeros((self.mesh.n_dofs,) + q.shape[1:], dtype=q.dtype)
        out[self.free_dofs] = q
        return out


def assemble(
    string: DrillString,
    hook_load: float,
    *,
    geometric: str = "exact",
    elements: int | None = None,
    extra_nodes_m: Iterable[float] | None = None,
    mesh: Mesh | None = None,
    parts: Parts | None = None,
) -> Assembled:
    """Assemble the global matrices of ``string`` at hook load ``hook_load`` (N).

    Parameters
    ----------
    string : DrillString
    hook_load : float
        :math:`H` (N); tension positive at the top.
    geometric : {"exact", "averaged"}
    elements : int, optional
        Override the total element count.
    extra_nodes_m : iterable of float, optional
        Depths (m) that must be nodes (e.g. stabilisers), see :func:`~drillwhirl.beam.meshing.mesh`.
    mesh, parts : optional
        Reuse a mesh / pre-assembled parts (then ``elements``/``extra_nodes_m`` are ignored).

    Returns
    -------
    Assembled
        See the module docstring for the DOF contract.
    """
    if parts is None:
        if mesh is None:
            mesh = make_mesh(string, extra_nodes_m=extra_nodes_m, elements=elements)
        parts = assemble_parts(mesh, geometric)
    m = parts.mesh
    h = float(hook_load)
    r = parts.restrict
    ke, kg0, kg1 = r(parts.Ke), r(parts.Kg0), r(parts.Kg1)
    kg = kg0 + h * kg1
    return Assembled(
        hook_load_n=h,
        K=ke + kg,
        M=r(parts.M),
        Ke=ke,
        Kg=kg,
        Kg0=kg0,
        Kg1=kg1,
        z_nodes=m.z_nodes,
        dof_index=m.dof_index,
        free_dofs=parts.free_dofs,
        axial_force_n=h - weight_above(m.string, m.z_nodes),
        geometric=parts.geometric,
        mesh=m,
    )
