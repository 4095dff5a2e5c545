r"""The static state of a BHA in its hole: deflection, wall contacts and forces, axial force.

Sign conventions (one plane, the one containing gravity): the lateral deflection
:math:`w` is positive toward the **low side**; a node force is the force the BHA exerts on
the wall (or, at a boundary node, on its support), positive toward the low side, so a
contact on the low side has a positive force and one on the high side a negative force.
With these signs the node forces add up to the lateral weight
:math:`\sum_i F_i = \int_0^L w_b \sin\alpha\,\mathrm{d}z` (equilibrium, checked in the tests).

The bit's side force is the sum over the bit's nodes (its support at :math:`z = 0` and any
contact of its gauge): positive means the bit pushes the low side of the hole (a dropping
tendency), negative the high side (building).  The bit tilt is :math:`\theta(0) = w'(0)`,
positive when the assembly leans toward the low side going up (the bit then points to the
high side).

:class:`StaticState` keeps what the later analyses need: node positions, deflection and
rotation, the contact set with its forces, the axial-force profile, the boundary DOFs, the
banded stiffness about the state and the load vector (the model reduction of the
inclined-hole whirl work starts from it).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..beam.profile import LateralBands, LateralParts
from ..bha.mesh import BhaBeam

__all__ = ["StaticState"]


@dataclass(frozen=True, eq=False)
class StaticState:
    """A stable static state (SI; positions above the bit, deflection + toward the low side).

    Attributes
    ----------
    beam : BhaBeam
        The meshed BHA.
    weight_on_bit : float
        WOB (N).
    inclination : float
        Hole inclination (degrees).
    axial_force : ndarray (n_nodes,)
        Effective axial force at the nodes (N, tension positive).
    deflection, rotation : ndarray (n_nodes,)
        :math:`w` (m, + low side) and :math:`\\theta = w'` (rad) at the nodes.
    node_force : ndarray (n_nodes,)
        Force of the BHA on the wall or support at each node (N, + toward the low side);
        zero off the wall.
    side : ndarray of int8 (n_nodes,)
        +1: on the low-side wall, -1: on the high-side wall, 0: off the wall (or a
        boundary node).
    fixed : ndarray of bool (2 n_nodes,)
        Lateral DOFs held by the boundary conditions.
    stiffness : LateralBands
        Banded :math:`K_e + K_g(N)` on the DOFs free of boundary conditions.
    parts : LateralParts
        The element matrices (bending, geometric per unit force, mass).
    element_stiffness : ndarray (n_elements, 4, 4)
        Element stiffness :math:`K_e + K_g(N)` at this state's axial force.
    load : ndarray (2 n_nodes,)
        Consistent lateral load (N, N m).
    iterations : int
        Linear solves of the contact solver.
    method : str
        How the contact problem was solved (see :mod:`drillwhirl.statics.contact`).
    """

    beam: BhaBeam
    weight_on_bit: float
    inclination: float
    axial_force: NDArray[np.float64]
    deflection: NDArray[np.float64]
    rotation: NDArray[np.float64]
    node_force: NDArray[np.float64]
    side: NDArray[np.int8]
    fixed: NDArray[np.bool_]
    stiffness: LateralBands
    parts: LateralParts
    element_stiffness: NDArray[np.float64]
    load: NDArray[np.float64]
    iterations: int
    method: str

    @property
    def z_nodes(self) -> NDArray[np.float64]:
        return self.beam.z_nodes

    @property
    def contact_nodes(self) -> NDArray[np.int64]:
        """Nodes on the wall (the bit's included)."""
        return np.flatnonzero(self.side != 0)

    @property
    def wall_contact_nodes(self) -> NDArray[np.int64]:
        """Nodes on the wall above the bit (the bit's own nodes left out)."""
        return np.setdiff1d(self.contact_nodes, self.beam.bit_nodes)

    @property
    def bit_side_force(self) -> float:
        """Side force of the bit on the formation (N, + toward the low side)."""
        return float(self.node_force[self.beam.bit_nodes].sum())

    @property
    def top_side_force(self) -> float:
        """Force on the top support (N, + toward the low side); 0 for a free top."""
        top = self.beam.n_nodes - 1
        return float(self.node_force[top]) if self.fixed[2 * top] else 0.0

    @property
    def bit_tilt_deg(self) -> float:
        """:math:`\\theta(0)` in degrees."""
        return math.degrees(float(self.rotation[0]))

    @property
    def max_deflection(self) -> float:
        """Largest :math:`|w|` at the nodes (m)."""
        return float(np.max(np.abs(self.deflection)))

    @property
    def lateral_weight(self) -> float:
        """Lateral component of the buoyed weight, :math:`\\int w_b \\sin\\alpha` (N)."""
        return float(self.load[0::2].sum())

    def contacts(self) -> list[dict]:
        """Wall contacts above the bit, from the bit up: ``position_m``, ``side_force_n``
        (+ low side), ``side`` (``"low"``/``"high"``), ``kind``, ``name``, ``component``."""
        out = []
        js = self.beam.joints
        for i in self.wall_contact_nodes:
            j = js[self.beam.node_joint[i]]
            out.append({"position_m": float(self.z_nodes[i]), "side_force_n": float(self.node_force[i]),
                        "side": "low" if self.side[i] > 0 else "high", "kind": j.kind, "name": j.spec.label,
                        "component": j.component})
        return out

    def to_dict(self) -> dict:
        """What ``drillwhirl statics --json`` prints (SI)."""
        return {
            "weight_on_bit_n": self.weight_on_bit,
            "inclination_deg": self.inclination,
            "hook_load_n": float(self.axial_force[-1]),
            "contacts": self.contacts(),
            "bit_side_force_n": self.bit_side_force,
            "top_side_force_n": self.top_side_force,
            "bit_tilt_deg": self.bit_tilt_deg,
            "max_deflection_m": self.max_deflection,
            "lateral_weight_n": self.lateral_weight,
            "deflection": {"position_m": self.z_nodes.tolist(), "lateral_m": self.deflection.tolist()},
            "axial_force": {"position_m": self.z_nodes.tolist(), "axial_force_n": self.axial_force.tolist()},
            "solver": {"method": self.method, "linear_solves": self.iterations},
        }
