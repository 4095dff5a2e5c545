"""Contact laws between a disc and the borehole wall (compiled, pure, scalar).

Geometry: disc centre at ρ(cos α, sin α); outward normal n̂ = (cos α, sin α), tangent
t̂ = (-sin α, cos α).  The wall is a penalty spring k_s with dashpot c_s that can only
push (the paper's Eq. 14 with the erratum "a wall cannot pull"); friction is Coulomb
regularised by tanh (Eq. 12) and *opposes* the slip of the contact point (erratum to
Eq. 15-17), so its power F_t V_rel is never positive.

Named non-smooth behaviour:

* **contact onset** at ρ = δ;
* **wall release** where k_s(ρ-δ) + c_s ρ̇ would become negative (the force is clipped
  at 0);
* **friction regularisation** tanh(V_rel/V_0) replacing sign(V_rel).

:func:`contact_switch` is the one switching function whose sign change marks the first
two; it is positive exactly while the wall pushes.
"""
from __future__ import annotations

import math

from numba import njit


@njit(cache=True, inline="always")
def normal_force(gap: float, gap_rate: float, stiffness: float, damping: float) -> float:
    """Wall force F_n [N] for penetration ``gap = ρ - δ`` [m] and its rate ρ̇ [m/s].

    F_n = max(0, k_s gap + c_s ρ̇) if gap > 0 else 0.
    """
    if gap <= 0.0:
        return 0.0
    f = stiffness * gap + damping * gap_rate
    return f if f > 0.0 else 0.0


@njit(cache=True, inline="always")
def friction_force(v_rel: float, f_normal: float, mu: float, v0: float) -> float:
    """Tangential friction F_t [N] along t̂: -μ_d tanh(V_rel/V_0) F_n (opposes slip)."""
    return -mu * math.tanh(v_rel / v0) * f_normal


@njit(cache=True, inline="always")
def friction_slope(v_rel: float, f_normal: float, mu: float, v0: float) -> float:
    """-∂F_t/∂V_rel [N s/m] = μ_d F_n sech²(V_rel/V_0)/V_0 (≥ 0): the friction 'damper'."""
    c = math.cosh(v_rel / v0)
    return mu * f_normal / (v0 * c * c)


@njit(cache=True, inline="always")
def contact_switch(gap: float, gap_rate: float, stiffness: float, damping: float) -> float:
    """Switching function [m]: min(ρ-δ, ρ-δ + (c_s/k_s) ρ̇); > 0 iff the wall pushes."""
    a = gap
    b = gap + damping / stiffness * gap_rate
    return a if a < b else b
