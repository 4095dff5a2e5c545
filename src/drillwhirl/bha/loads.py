r"""Weights, buoyancy, masses per length and the axial force of a BHA (z from the bit up).

Per length of a component with steel mass per length :math:`\mu_s`, steel density
:math:`\rho_s`, in mud of density :math:`\rho_m`:

.. math::

    w_{air} = \mu_s g_n, \qquad
    w_b = \mu_s g_n \Bigl(1 - \frac{\rho_m}{\rho_s}\Bigr) = BF\,w_{air}
    \quad\text{(buoyed weight; Archimedes on the steel volume } \mu_s/\rho_s),

with the buoyancy factor :math:`BF = 1 - \rho_m/\rho_s` (field form
:math:`1 - MW[\text{ppg}]/65.5` for steel).  The hydrostatic pressure inside and outside is
folded into the **effective axial force**, the one that enters the geometric stiffness.
With the weight on bit WOB and inclination :math:`\alpha`, equilibrium of the BHA below
height :math:`z` gives (tension positive)

.. math::

    N(z) = -\mathrm{WOB} + \cos\alpha\,W_b(z), \qquad W_b(z) = \int_0^z w_b\,\mathrm{d}s,

so the hook load at the top of the listed components (length :math:`L`) is
:math:`N(L) = W_b(L)\cos\alpha - \mathrm{WOB}` (negative: the string above pushes) and the
**neutral point** is the height where :math:`N = 0`: :math:`\mathrm{WOB}/(w_b\cos\alpha)`
for a uniform collar string.  Drag is not modelled.

Masses per length of the dynamic analyses (see ``docs/bha.md``):

* lateral: :math:`\mu_s + \rho_m A_i + C_a \rho_m A_o` (steel, the mud inside, and the added
  mass of the displaced mud, :math:`A_o = \pi d_o^2/4`);
* axial: :math:`\mu_s + \rho_m A_i` (the mud column inside moves with the pipe; the mud
  outside is not carried);
* torsional: the steel's polar moment :math:`\mu_s (d_o^2 + d_i^2)/8` (neither mud column
  turns with the pipe, to first order).
"""
from __future__ import annotations

import math
from typing import Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .components import Component
from .fields import G_N

__all__ = ["cos_deg", "sin_deg", "air_weight_per_length", "buoyed_weight_per_length", "lateral_mass_per_length",
           "axial_mass_per_length", "buoyed_weight_below", "axial_force", "neutral_point"]


def cos_deg(angle_deg: float) -> float:
    """cos of an angle in degrees, exactly 0 at 90° (so a horizontal hole has no axial weight)."""
    return 0.0 if angle_deg == 90.0 else math.cos(math.radians(angle_deg))


def sin_deg(angle_deg: float) -> float:
    """sin of an angle in degrees, exactly 0 at 0° (a vertical hole has no lateral weight)."""
    return 0.0 if angle_deg == 0.0 else math.sin(math.radians(angle_deg))


def air_weight_per_length(c: Component) -> float:
    r""":math:`w_{air} = \mu_s g_n` (N/m)."""
    return c.steel_mass_per_length * G_N


def buoyed_weight_per_length(c: Component, mud_density: float) -> float:
    r""":math:`w_b = \mu_s g_n (1 - \rho_m/\rho_s)` (N/m)."""
    return (c.steel_mass_per_length - mud_density * c.steel_volume_per_length) * G_N


def lateral_mass_per_length(c: Component, mud_density: float, added_mass_coefficient: float) -> float:
    r""":math:`\mu_s + \rho_m A_i + C_a \rho_m A_o` (kg/m)."""
    return c.steel_mass_per_length + mud_density * (c.bore_area + added_mass_coefficient * c.outer_area)


def axial_mass_per_length(c: Component, mud_density: float) -> float:
    r""":math:`\mu_s + \rho_m A_i` (kg/m)."""
    return c.steel_mass_per_length + mud_density * c.bore_area


def _segments(components: Sequence[Component], mud_density: float):
    """(bottom, top, w_b) of each component's stack of joints, from the bit up."""
    out, z = [], 0.0
    for c in components:
        out.append((z, z + c.total_length, buoyed_weight_per_length(c, mud_density)))
        z += c.total_length
    return out


def buoyed_weight_below(components: Sequence[Component], mud_density: float, z: ArrayLike) -> NDArray[np.float64]:
    r""":math:`W_b(z)`: buoyed weight of the BHA between the bit and height ``z`` (N)."""
    zz = np.asarray(z, dtype=float)
    out = np.zeros_like(zz)
    for lo, hi, w in _segments(components, mud_density):
        out = out + w * np.clip(zz - lo, 0.0, hi - lo)
    return out


def axial_force(components: Sequence[Component], mud_density: float, inclination_deg: float,
                weight_on_bit: float, z: ArrayLike) -> NDArray[np.float64]:
    r""":math:`N(z) = -\mathrm{WOB} + \cos\alpha\,W_b(z)` (N, tension positive)."""
    return -float(weight_on_bit) + cos_deg(inclination_deg) * buoyed_weight_below(
        components, mud_density, z)


def neutral_point(components: Sequence[Component], mud_density: float, inclination_deg: float,
                  weight_on_bit: float) -> float | None:
    """Height above the bit (m) where the effective axial force is zero; ``None`` where there
    is none within the listed components (the top in compression, or no axial weight at 90°
    with WOB > 0).  With no weight on bit the force vanishes at the bit: 0."""
    wob = float(weight_on_bit)
    cos_a = cos_deg(inclination_deg)
    if wob == 0.0:
        return 0.0
    need = wob
    for lo, hi, w in _segments(components, mud_density):
        wa = w * cos_a
        if wa > 0.0 and need <= wa * (hi - lo):
            return lo + need / wa
        need -= wa * (hi - lo)
    return None
