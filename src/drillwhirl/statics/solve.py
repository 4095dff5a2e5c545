r"""Statics of a BHA in an inclined hole: a beam-column with one-sided wall contact.

The problem, in the plane containing gravity (lateral deflection :math:`w` positive toward
the low side, :math:`z` up from the bit):

.. math::

    (EI\,w'')'' - (N\,w')' = q, \qquad q = w_b \sin\alpha, \qquad
    N(z) = -\mathrm{WOB} + \cos\alpha \int_0^z w_b\,\mathrm{d}s,

discretised with the Hermite beam elements (:mod:`drillwhirl.beam.profile`): the bending
stiffness, the consistent geometric stiffness of the effective axial force (tension
positive; compression softens) and the consistent load of the buoyed lateral weight.

Boundary conditions: at the bit (:math:`z = 0`) ``pinned`` holds the bit on the hole axis
(:math:`w = 0`), ``clamped`` also its direction (:math:`w' = 0`); at the top of the listed
components ``pinned``/``clamped`` hold it on the hole axis (the string above centralises it),
``free`` leaves it free.  Every other node has one-sided wall contact on both sides:
:math:`-\delta_i \le w_i \le \delta_i` with :math:`\delta_i` its radial clearance
(:mod:`drillwhirl.bha.mesh`), solved as a complementarity problem
(:mod:`drillwhirl.statics.contact`).  Contact is at the nodes (between nodes the Hermite
interpolation may exceed the gap by a fraction of the sag of one element).

Not modelled: out-of-plane (helical) buckling, friction and drag, hole curvature, bit--rock
interaction beyond the boundary condition, and large deflections (the theory is linear in
:math:`w` with the axial force from the loads).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Sequence

import numpy as np
from numpy.typing import NDArray

from ..beam.profile import (LateralParts, lateral_bands, lateral_element_stiffness, lateral_fixed_dofs, lateral_forces,
                            lateral_load, lateral_parts)
from ..bha.bha import Bha
from ..bha.loads import cos_deg, sin_deg
from ..bha.mesh import BhaBeam, bha_beam
from .contact import solve_box_qp
from .state import StaticState

__all__ = ["StaticsModel", "statics_model", "solve_state", "solve_statics", "statics_sweep"]


@dataclass(frozen=True, eq=False)
class StaticsModel:
    """What does not change with the weight on bit or the inclination: the mesh, its
    element matrices, the boundary DOFs and the buoyed weight below each node (N)."""

    beam: BhaBeam
    parts: LateralParts
    fixed: NDArray[np.bool_]
    weight_below: NDArray[np.float64]


def statics_model(bha: Bha) -> StaticsModel:
    """Mesh ``bha`` and set its boundary conditions (see the module docstring)."""
    beam = bha_beam(bha)
    top = beam.n_nodes - 1
    w_nodes = [0] + ([top] if bha.model.top in ("pinned", "clamped") else [])
    t_nodes = ([0] if bha.model.bit == "clamped" else []) + ([top] if bha.model.top == "clamped" else [])
    below = np.r_[0.0, np.cumsum(beam.buoyed_weight * beam.element_length)]
    fixed = lateral_fixed_dofs(beam.n_nodes, w_nodes, t_nodes)
    return StaticsModel(beam=beam, parts=lateral_parts(beam.lateral), fixed=fixed, weight_below=below)


def solve_state(model: StaticsModel, weight_on_bit: float, inclination: float,
                start: StaticState | None = None) -> StaticState:
    """The stable static state at ``weight_on_bit`` (N) and ``inclination`` (degrees).

    No range check on the weight on bit here (a weight on bit above the assembly's own
    weight means the string above pushes): use :func:`solve_statics` for checked input.
    ``start`` warm-starts the contact set (a neighbouring state of a sweep).
    """
    beam = model.beam
    n = beam.n_nodes
    force = -float(weight_on_bit) + cos_deg(inclination) * model.weight_below
    lat = model.parts.beam
    ke = lateral_element_stiffness(model.parts, force)
    bands = lateral_bands(model.parts, force, model.fixed, with_mass=False, element_stiffness=ke)
    f_all = lateral_load(lat, beam.buoyed_weight * sin_deg(inclination))
    free = bands.free
    w_free = free[free % 2 == 0]
    rows = bands.numbering[w_free]
    gap = beam.node_gap[w_free // 2]
    nf = free.size
    lower, upper = np.full(nf, -np.inf), np.full(nf, np.inf)
    lower[rows], upper[rows] = -gap, gap
    side0 = u0 = None
    if start is not None:
        side0 = np.zeros(nf, dtype=np.int8)
        side0[rows] = start.side[w_free // 2]
        both = np.empty(2 * n)
        both[0::2], both[1::2] = start.deflection, start.rotation
        u0 = both[free]
    pull = np.zeros(nf)
    pull[rows] = 1.0
    sol = solve_box_qp(bands.K, f_all[free], lower, upper, side0, u0=u0, pull=pull)
    u = bands.expand(sol.u, 2 * n)
    r = lateral_forces(lat, ke, u) - f_all
    side = np.zeros(n, dtype=np.int8)
    side[w_free // 2] = sol.side[rows]
    on = (side != 0) | model.fixed[0::2]
    node_force = np.where(on, -r[0::2], 0.0)
    return StaticState(beam=beam, weight_on_bit=float(weight_on_bit), inclination=float(inclination),
                       axial_force=force, deflection=u[0::2].copy(), rotation=u[1::2].copy(), node_force=node_force,
                       side=side, fixed=model.fixed, stiffness=bands, parts=model.parts, element_stiffness=ke,
                       load=f_all, iterations=sol.iterations,
                       method=sol.method)


def solve_statics(bha: Bha, weight_on_bit: Any = None, inclination: Any = None, *,
                  model: StaticsModel | None = None, start: StaticState | None = None) -> StaticState:
    """The static state of ``bha`` at its operating point, or at ``weight_on_bit`` (N or a
    string with a unit) and ``inclination`` (degrees or a string), checked like the case
    file (:meth:`~drillwhirl.bha.bha.Bha.at`)."""
    b = bha.at(weight_on_bit, inclination)
    return solve_state(model or statics_model(b), b.weight_on_bit, b.well.inclination, start)


def statics_sweep(bha: Bha, weights_on_bit: Sequence[float], inclination: float | None = None) -> list[StaticState]:
    """Static states at several weights on bit (N), each warm-started from the previous one."""
    b = bha.at(None, inclination)
    model = statics_model(b)
    out: list[StaticState] = []
    for w in weights_on_bit:
        wob = b.check_weight_on_bit(float(w), "weight_on_bit")
        out.append(solve_state(model, wob, b.well.inclination, out[-1] if out else None))
    return out
