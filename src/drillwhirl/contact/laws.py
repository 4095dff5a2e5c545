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

These functions are the only copy of the laws: the right-hand side
(:func:`drillwhirl.model.dynamics.rhs`), its exact Jacobian
(:func:`drillwhirl.model.jacobian.wprep`) and the diagnostics
(:mod:`drillwhirl.model.observe`) all call them (``inline="always"``: compiled into each
caller with the caller's floating-point flags), so an edit of a law changes all three.
"""
from __future__ import annotations

import math

from .._jit import njit


@njit(cache=True, inline="always")
def pushing_normal_force(gap: float, gap_rate: float, stiffness: float, damping: float) -> float:
    """The pushing branch of the wall force [N]: k_s gap + c_s ρ̇, unclipped.

    This is the force while the wall pushes (``contact_switch > 0``); the right-hand side
    uses it for a disc whose contact mode is frozen to "pushing" over a step, so that it
    is smooth inside the step (see :mod:`drillwhirl.model.dynamics`).
    """
    return stiffness * gap + damping * gap_rate


@njit(cache=True, inline="always")
def normal_force(gap: float, gap_rate: float, stiffness: float, damping: float) -> float:
    """Wall force F_n [N] for penetration ``gap = ρ - δ`` [m] and its rate ρ̇ [m/s].

    F_n = max(0, k_s gap + c_s ρ̇) if gap > 0 else 0 (:func:`pushing_normal_force`,
    clipped: a wall cannot pull).
    """
    if gap <= 0.0:
        return 0.0
    f = pushing_normal_force(gap, gap_rate, stiffness, damping)
    return f if f > 0.0 else 0.0


@njit(cache=True, inline="always")
def friction_force(slip: float, f_normal: float, mu_d: float) -> float:
    """Tangential friction F_t [N] along t̂: -μ_d tanh(s) F_n (opposes slip).

    ``slip`` is the normalised slip s = V_rel/V_0 [-], formed by the caller: the
    right-hand side multiplies by the precomputed 1/V_0, the Jacobian and the
    diagnostics divide by V_0 (the two roundings can differ in the last bit of s; each
    caller keeps the arithmetic it has always had).  F_t is linear in F_n, so
    ``friction_force(s, 1.0, mu_d)`` is ∂F_t/∂F_n.
    """
    return -mu_d * math.tanh(slip) * f_normal


@njit(cache=True, inline="always")
def friction_slope(slip: float, f_normal: float, mu_d: float, v0: float) -> float:
    """-∂F_t/∂V_rel [N s/m] = μ_d F_n sech²(s)/V_0 (≥ 0): the friction 'damper'.

    ``slip`` = V_rel/V_0 as for :func:`friction_force`; ``v0`` = V_0 [m/s].
    """
    c = math.cosh(slip)
    return mu_d * f_normal / (v0 * c * c)


@njit(cache=True, inline="always")
def contact_switch(gap: float, gap_rate: float, stiffness: float, damping: float) -> float:
    """Switching function [m]: min(ρ-δ, ρ-δ + (c_s/k_s) ρ̇); > 0 iff the wall pushes."""
    a = gap
    b = gap + damping / stiffness * gap_rate
    return a if a < b else b
