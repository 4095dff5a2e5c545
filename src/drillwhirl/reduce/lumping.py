r"""Integrals of section properties along the string (exact, piecewise constant).

Every section is uniform, so integrals over an interval :math:`[a, b]` are sums over the
section pieces it covers:

.. math::

    \int_a^b q(z)\,\mathrm{d}z = \sum_k q_k\,\bigl|[a, b] \cap [z_k, z_k + L_k]\bigr| .

Used for

* lumped lateral masses :math:`M_i = \int \rho_s A\,\mathrm{d}z` (kg) over the lateral
  tributary interval;
* lumped polar inertias :math:`J_i = \int \rho_s J_p\,\mathrm{d}z` (kg m²),
  :math:`J_p = \pi (d_o^4 - d_i^4)/32` (m⁴), over the torsional tributary interval;
* torsional segment stiffness of sections in series,
  :math:`k_t = \bigl(\int_a^b \mathrm{d}z / (G J_p)\bigr)^{-1}` (N m/rad).
"""
from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..beam.string import DrillString, Section

__all__ = ["integrate", "mass_between", "polar_inertia_between", "torsional_stiffness_between",
           "section_at", "outer_radius_at"]


def integrate(string: DrillString, values: ArrayLike, a: ArrayLike, b: ArrayLike) -> NDArray[np.float64]:
    r""":math:`\int_a^b q\,\mathrm{d}z` for per-section constants ``values`` (one per section).

    ``a`` and ``b`` broadcast; depths are clipped to :math:`[0, L]`; ``b < a`` gives 0.
    """
    q = np.asarray(values, dtype=float)
    tops = np.asarray(string.section_tops_m, dtype=float)
    bots = tops + np.array([s.length_m for s in string.sections])
    lo = np.clip(np.asarray(a, dtype=float), 0.0, string.length_m)[..., None]
    hi = np.clip(np.asarray(b, dtype=float), 0.0, string.length_m)[..., None]
    overlap = np.clip(np.minimum(hi, bots) - np.maximum(lo, tops), 0.0, None)
    return np.sum(overlap * q, axis=-1)


def mass_between(string: DrillString, a: ArrayLike, b: ArrayLike) -> NDArray[np.float64]:
    r"""Steel mass :math:`\int_a^b \rho_s A\,\mathrm{d}z` (kg) (no fluid added mass)."""
    return integrate(string, [s.mass_per_length_kg_m for s in string.sections], a, b)


def polar_inertia_between(string: DrillString, a: ArrayLike, b: ArrayLike) -> NDArray[np.float64]:
    r"""Polar mass moment :math:`\int_a^b \rho_s J_p\,\mathrm{d}z` (kg m²)."""
    return integrate(string, [s.density_kg_m3 * s.polar_moment_m4 for s in string.sections], a, b)


def torsional_stiffness_between(string: DrillString, a: ArrayLike, b: ArrayLike) -> NDArray[np.float64]:
    r"""Stiffness of the shaft between ``a`` and ``b`` in torsion,
    :math:`\bigl(\int_a^b \mathrm{d}z/(G J_p)\bigr)^{-1}` (N m/rad)."""
    compliance = integrate(string, [1.0 / s.torsional_stiffness_n_m2 for s in string.sections], a, b)
    return 1.0 / compliance


def section_at(string: DrillString, z: float) -> Section:
    """The section containing depth ``z`` (m); a joint belongs to the section below it."""
    tops = np.asarray(string.section_tops_m)
    k = int(np.searchsorted(tops, float(z), side="right") - 1)
    return string.sections[min(max(k, 0), len(string.sections) - 1)]


def outer_radius_at(string: DrillString, depths: ArrayLike) -> NDArray[np.float64]:
    """Outer radius :math:`d_o/2` (m) of the string at each depth."""
    return np.array([0.5 * section_at(string, z).outer_diameter_m for z in np.atleast_1d(depths)])
