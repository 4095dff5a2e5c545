r"""Torsional chain of the stabilisers: shaft springs and lumped polar inertias.

The torsion angles :math:`\theta_i` of the chain are measured relative to the drive angle
:math:`\Psi(t)` imposed at the top (:mod:`drillwhirl.model.chain`).  The shaft between
two points is a torsion spring; sections in series add compliances,

.. math::

    k_{t}(a, b) = \Bigl(\int_a^b \frac{\mathrm{d}z}{G J_p}\Bigr)^{-1}\ (\mathrm{N\,m/rad}),
    \qquad J_p = \frac{\pi}{32}\,(d_o^4 - d_i^4)\ (\mathrm{m^4}),

so a uniform span of length :math:`l` gives :math:`GJ_p/l`.  The drive holds the top:
the span :math:`[0, z_1]` is a spring from the top stabiliser to the drive frame (the
paper's :math:`k_{t1}`); the spans :math:`[z_i, z_{i+1}]` couple neighbours
(:math:`k_{tc}`); the bit end is free in torsion (no bit--rock torque, §3), so the
bottom stabiliser has no spring below it (the paper's :math:`k_{t2} = 0`):

.. math::

    K_t = \mathrm{chain}\bigl(\text{ground} = [k_t(0, z_1), 0, \dots, 0],\
    \text{coupling} = [k_t(z_1, z_2), \dots, k_t(z_{N-1}, z_N)]\bigr).

Polar inertia of disc :math:`i`: :math:`J_i = \int \rho_s J_p\,\mathrm{d}z` over its
torsional tributary interval (half-spans to the neighbours; the half-span below the drive
is carried by the drive; the bottom disc carries everything down to the bit), plus an
optional stabiliser inertia.
"""
from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..beam.string import DrillString
from ..model.chain import chain_stiffness
from .lumping import polar_inertia_between, torsional_stiffness_between
from .stations import torsional_edges

__all__ = ["torsional_segments", "torsional_stiffness", "polar_inertias"]


def torsional_segments(string: DrillString, depths_m: NDArray[np.float64]) -> NDArray[np.float64]:
    """Shaft springs (N m/rad): ``[k(0, z_1), k(z_1, z_2), ..., k(z_{N-1}, z_N)]``."""
    z = np.asarray(depths_m, dtype=float)
    pts = np.concatenate([[0.0], z])
    return torsional_stiffness_between(string, pts[:-1], pts[1:])


def torsional_stiffness(string: DrillString, depths_m: NDArray[np.float64]) -> NDArray[np.float64]:
    """Torsional stiffness matrix :math:`K_t` (N m/rad), drive at the top, bit free."""
    seg = torsional_segments(string, depths_m)
    ground = np.zeros(seg.size)
    ground[0] = seg[0]
    return chain_stiffness(ground, seg[1:])


def polar_inertias(string: DrillString, depths_m: NDArray[np.float64],
                   stabiliser_kg_m2: ArrayLike = 0.0) -> NDArray[np.float64]:
    r"""Lumped polar inertias :math:`J_i` (kg m²) over the torsional tributary intervals."""
    e = torsional_edges(string, np.asarray(depths_m, dtype=float))
    return polar_inertia_between(string, e[:-1], e[1:]) + np.asarray(stabiliser_kg_m2, dtype=float)
