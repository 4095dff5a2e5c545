r"""The BHA as beam sections: joints expanded, meshed from the bit upward, per-element data.

Positions :math:`z` are heights above the bit along the hole (m): the bit face at
:math:`z = 0`, the top of the listed components at :math:`z = L`.

Mesh: every joint (each of a component's ``count``) is split into
:math:`\lceil l_j / l_{\max}\rceil` equal elements (``[model] max_element_length``), an even
number for a stabiliser so that the middle of its length is a node (where the
critical-speed analysis puts its support).  Joint ends are always nodes; the element data
are the joint's (:mod:`drillwhirl.bha.loads`).

Wall gap of a node: the radial clearance :math:`(D_{hole} - D_c)/2` of its joint, with
:math:`D_c` the diameter touching the wall (``blade_od`` at the stabilisers, ``od``
elsewhere); a node shared by two joints takes the smaller gap (the larger diameter reaches
the wall first) and is attributed to that joint.  **The bit acts at** :math:`z = 0`: its
gauge is where its lateral condition (``[model] bit``) holds it on the hole axis, and the
rest of its length is a short body of diameter ``od`` (so a full-gauge bit does not turn a
pinned bit into a clamped one).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..beam.profile import ElementBeam
from .bha import Bha
from .components import Component
from .loads import axial_mass_per_length, buoyed_weight_per_length, lateral_mass_per_length

__all__ = ["Joint", "joints", "BhaBeam", "bha_beam"]


@dataclass(frozen=True)
class Joint:
    """One joint of the BHA (a component repeated ``count`` times gives ``count`` joints).

    ``component`` is its index in ``Bha.components``, ``number`` its place within them;
    ``bottom_m``/``top_m`` its ends above the bit; ``clearance_m`` its radial wall gap.
    """

    component: int
    number: int
    spec: Component
    bottom_m: float
    top_m: float
    clearance_m: float

    @property
    def kind(self) -> str:
        return self.spec.kind


def joints(bha: Bha) -> tuple[Joint, ...]:
    """Every joint of the BHA, from the bit upward."""
    out, z = [], 0.0
    hole = bha.well.hole_diameter
    for i, c in enumerate(bha.components):
        gap = 0.5 * (hole - c.contact_diameter)
        for k in range(c.count):
            top = z + c.length
            out.append(Joint(component=i, number=k, spec=c, bottom_m=z, top_m=top, clearance_m=gap))
            z = top
    return tuple(out)


@dataclass(frozen=True, eq=False)
class BhaBeam:
    """The meshed BHA (SI).  Arrays over elements (``n_el``) and nodes (``n_nodes``).

    Attributes
    ----------
    bha : Bha
    joints : tuple of Joint
    z_nodes : (n_nodes,) heights above the bit (m)
    element_joint : (n_el,) joint index of each element
    ei, ea, gj : (n_el,) bending (N m²), axial (N), torsional (N m²) stiffness
    lateral_mass, axial_mass : (n_el,) masses per length of lateral / axial motion (kg/m)
    polar_inertia : (n_el,) polar mass moment per length (kg m)
    buoyed_weight : (n_el,) buoyed weight per length (N/m)
    node_gap : (n_nodes,) radial wall gap (m)
    node_joint : (n_nodes,) joint index a node is attributed to
    stabiliser_nodes : (n_stab,) node at the middle of each stabiliser joint
    """

    bha: Bha
    joints: tuple[Joint, ...]
    z_nodes: NDArray[np.float64]
    element_joint: NDArray[np.int64]
    ei: NDArray[np.float64]
    ea: NDArray[np.float64]
    gj: NDArray[np.float64]
    lateral_mass: NDArray[np.float64]
    axial_mass: NDArray[np.float64]
    polar_inertia: NDArray[np.float64]
    buoyed_weight: NDArray[np.float64]
    node_gap: NDArray[np.float64]
    node_joint: NDArray[np.int64]
    stabiliser_nodes: NDArray[np.int64]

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
    def lateral(self) -> ElementBeam:
        """The lateral beam (EI and lateral mass per element)."""
        return ElementBeam(z_nodes=self.z_nodes, ei=self.ei, lateral_mass=self.lateral_mass)

    @property
    def node_kind(self) -> tuple[str, ...]:
        """Component kind each node is attributed to."""
        return tuple(self.joints[j].kind for j in self.node_joint)

    @property
    def bit_nodes(self) -> NDArray[np.int64]:
        """Node 0 and every node attributed to the bit."""
        kinds = self.node_kind
        return np.array(sorted({0} | {i for i, k in enumerate(kinds) if k == "bit"}), dtype=np.int64)


def _element_count(j: Joint, max_len: float) -> int:
    n = max(1, math.ceil(j.spec.length / max_len * (1.0 - 1e-12)))
    if j.kind == "stabiliser" and n % 2:
        n += 1
    return n


def bha_beam(bha: Bha) -> BhaBeam:
    """Mesh ``bha`` (see the module docstring)."""
    js = joints(bha)
    rho, ca = bha.well.mud_density, bha.model.added_mass_coefficient
    z, ej, stab = [0.0], [], []
    for k, j in enumerate(js):
        n = _element_count(j, bha.model.max_element_length)
        pts = j.bottom_m + j.spec.length * np.arange(1, n + 1) / n
        pts[-1] = j.top_m
        if j.kind == "stabiliser":
            stab.append(len(z) - 1 + n // 2)
        z.extend(pts.tolist())
        ej.extend([k] * n)
    z_arr = np.asarray(z)
    e_arr = np.asarray(ej, dtype=np.int64)
    per = np.array([[c.bending_stiffness, c.axial_stiffness, c.torsional_stiffness,
                     lateral_mass_per_length(c, rho, ca), axial_mass_per_length(c, rho), c.polar_inertia_per_length,
                     buoyed_weight_per_length(c, rho)] for c in (j.spec for j in js)])[e_arr]
    hole = bha.well.hole_diameter
    gaps = np.array([0.5 * (hole - j.spec.od) if j.kind == "bit" else j.clearance_m for j in js])
    lower = np.r_[e_arr[0], e_arr]                       # joint below (or at) each node
    upper = np.r_[e_arr, e_arr[-1]]                      # joint above (or at) each node
    take_upper = gaps[upper] < gaps[lower]
    node_joint = np.where(take_upper, upper, lower)
    return BhaBeam(bha=bha, joints=js, z_nodes=z_arr, element_joint=e_arr, ei=per[:, 0], ea=per[:, 1],
                   gj=per[:, 2], lateral_mass=per[:, 3], axial_mass=per[:, 4], polar_inertia=per[:, 5],
                   buoyed_weight=per[:, 6], node_gap=gaps[node_joint], node_joint=node_joint,
                   stabiliser_nodes=np.asarray(stab, dtype=np.int64))
