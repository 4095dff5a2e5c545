r"""Gravity against rolling backward whirl: the static force balance of an inclined hole.

A disc rolling backward on the wall at orbit radius :math:`\delta` whirls at
:math:`\omega = (R/\delta)\,\Omega` (:math:`\Omega` the spin); the wall must supply the
centripetal force less what the shaft springs pull inward,

.. math::

    N_i = \tilde M_i\,\omega_i^2\,\delta_i - (K\,\delta)_i ,

with every disc of the chain on its wall in phase (:math:`(K\delta)_i = \sum_j K_{ij}
\delta_j`, the rolling orbit of a chain whirling as one).  A constant lateral force
:math:`W_i \sin\alpha` toward the low side adds to the wall force on the low side and
subtracts from it on the high side, so the orbit can keep the wall all the way round only
while

.. math::

    \tilde M_i \Bigl(\frac{R_i}{\delta_i}\Bigr)^2 \Omega^2 \delta_i - (K\delta)_i > W_i \sin\alpha
    \quad\text{for every disc,}\qquad
    \sin\alpha_b(\Omega) = \min_i \frac{\tilde M_i R_i^2 \Omega^2/\delta_i - (K\delta)_i}{W_i} .

:func:`static_gravity_bound_deg` returns :math:`\alpha_b` [deg] (0 where the whirl cannot
press the wall even in a vertical hole, 90 where the weight can never lift it).  It is an
upper bound only: the weight pushes the orbit once per whirl, the orbit's radius and
speed swing, and the rolling orbit can lose the wall well before the mean normal force
reaches zero (docs/inclination.md).  For Table 1 (M̃ = 1.05 kg, R/δ = 5, (Kδ)_i = 0.01 N,
W = 10.3 N) at 0.3 Hz: 5.1°.

**Rolling needs friction, not only contact.**  To keep rolling at a steady orbit speed,
friction must also carry the weight's tangential component round the orbit,
:math:`W\sin\alpha\,|\sin\theta| \le \mu_d N(\theta)` with
:math:`N(\theta) = \bar N - W\sin\alpha\cos\theta` (θ from the low side).  The worst
angle gives :math:`W\sin\alpha\,\sqrt{1 + \mu_d^2} \le \mu_d \bar N`:

.. math::

    \sin\alpha_f = \frac{\mu_d}{\sqrt{1 + \mu_d^2}}\,\sin\alpha_b ,

0.29 × the static value for μ_d = 0.3 (:func:`friction_gravity_bound_deg`; 1.47° at
0.3 Hz for Table 1).  It is an estimate, not a bound: it leaves out the orbit's forced
swing once per whirl and the tanh law's partial friction in rolling.
"""
from __future__ import annotations

import math

import numpy as np

from ..model.chain import DiscChain

__all__ = ["static_gravity_bound_deg", "friction_gravity_bound_deg", "rolling_wall_force_n"]


def rolling_wall_force_n(chain: DiscChain, speeds_hz) -> np.ndarray:
    r"""Mean wall force :math:`\tilde M R^2\Omega^2/\delta - (K\delta)_i` [N] of rolling
    backward whirl without gravity, (speed, disc)."""
    om = 2.0 * math.pi * np.asarray(speeds_hz, float).reshape(-1, 1)
    d = np.asarray(chain.clearance, float)
    R = np.asarray(chain.radius, float)
    kd = np.asarray(chain.lateral_stiffness, float) @ d
    return chain.lateral_mass * R**2 * om**2 / d - kd


def static_gravity_bound_deg(chain: DiscChain, speeds_hz, weights_n) -> np.ndarray:
    """The inclination [deg] above which the static force balance lets the rolling orbit
    leave the wall on the high side, per speed (see the module docstring)."""
    n = rolling_wall_force_n(chain, speeds_hz)
    w = np.asarray(weights_n, float)
    s = np.min(n / w, axis=1)
    return np.degrees(np.arcsin(np.clip(s, 0.0, 1.0)))


def friction_gravity_bound_deg(chain: DiscChain, speeds_hz, weights_n) -> np.ndarray:
    """The inclination [deg] above which friction can no longer carry the weight's
    tangential component round a rolling orbit, per speed (see the module docstring)."""
    mu = float(chain.contact.friction)
    s = np.sin(np.radians(static_gravity_bound_deg(chain, speeds_hz, weights_n))) * mu / np.sqrt(1.0 + mu * mu)
    return np.degrees(np.arcsin(np.clip(s, 0.0, 1.0)))
