r"""Static axial force along a hanging string under hook load.

With :math:`z` the depth below the top, :math:`H` the hook load (N, pulling up at the
top) and :math:`w(z)` the weight per length, equilibrium of the string above :math:`z`
gives the axial force (**tension positive**)

.. math::

    N(z) = H - W(z), \qquad W(z) = \int_0^z w(s)\,\mathrm{d}s,\qquad
    w = (\rho_s - \rho_f)\,A\,g .

:math:`W(L)` is the string weight, the bit carries the **weight on bit**
:math:`\mathrm{WOB} = -N(L) = W(L) - H` (compressive force at the bit; negative means
the bit would have to pull), and the **neutral point** is the depth where :math:`N = 0`.

Buoyancy: with drilling fluid of density :math:`\rho_f` inside and outside the pipe,
the hydrostatic pressure is folded into the *effective tension* and the self-weight is
replaced by the buoyed weight :math:`(\rho_s - \rho_f) A g` per metre (Archimedes on
the steel area only; the effective tension is what governs lateral stability).  The
paper neglects the fluid: ``fluid_density_kg_m3 = 0``.  The mass matrix always uses
:math:`\rho_s A` (no fluid added mass).
"""
from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .string import DrillString

__all__ = [
    "weight_per_length",
    "string_weight",
    "weight_above",
    "axial_force",
    "neutral_point",
    "weight_on_bit",
]


def weight_per_length(string: DrillString) -> NDArray[np.float64]:
    r"""Buoyed weight per length :math:`(\rho_s - \rho_f) A g` of each section (N/m)."""
    g, rf = string.gravity_m_s2, string.fluid_density_kg_m3
    return np.array([(s.density_kg_m3 - rf) * s.area_m2 * g for s in string.sections])


def string_weight(string: DrillString) -> float:
    r"""Buoyed weight of the whole string :math:`W(L) = \sum_k w_k L_k` (N)."""
    lengths = np.array([s.length_m for s in string.sections])
    return float(np.sum(weight_per_length(string) * lengths))


def weight_above(string: DrillString, z: ArrayLike) -> NDArray[np.float64]:
    r"""Weight :math:`W(z)` of the string above depth ``z`` (N); piecewise linear.

    Depths are clipped to :math:`[0, L]`.
    """
    zz = np.clip(np.asarray(z, dtype=float), 0.0, string.length_m)
    tops = np.array(string.section_tops_m)
    lengths = np.array([s.length_m for s in string.sections])
    w = weight_per_length(string)
    inside = np.clip(zz[..., None] - tops, 0.0, lengths)  # metres of each section above z
    return np.sum(inside * w, axis=-1)


def axial_force(string: DrillString, hook_load: ArrayLike, z: ArrayLike) -> NDArray[np.float64]:
    r"""Axial force :math:`N(z) = H - W(z)` (N, tension positive).

    Parameters
    ----------
    hook_load : float or array, shape (n_h,)
        Hook load(s) :math:`H` (N).
    z : array, shape (n_z,)
        Depths (m).

    Returns
    -------
    ndarray
        Shape ``np.shape(hook_load) + np.shape(z)``.
    """
    h = np.asarray(hook_load, dtype=float)
    return h[..., None] - weight_above(string, np.atleast_1d(z)) if h.ndim else \
        float(h) - weight_above(string, z)


def neutral_point(string: DrillString, hook_load: float) -> float | None:
    """Depth (m) where :math:`N = 0`, or ``None`` if the string is all in tension
    (:math:`H > W(L)`) or all in compression (:math:`H < 0`)."""
    h = float(hook_load)
    total = string_weight(string)
    if h < 0.0 or h > total:
        return None
    z = 0.0
    for s, w in zip(string.sections, weight_per_length(string)):
        ws = w * s.length_m
        if h <= ws:
            return z + (h / w if w > 0 else 0.0)
        h -= ws
        z += s.length_m
    return string.length_m


def weight_on_bit(string: DrillString, hook_load: float) -> float:
    r"""Weight on bit :math:`\mathrm{WOB} = -N(L) = W(L) - H` (N)."""
    return string_weight(string) - float(hook_load)
