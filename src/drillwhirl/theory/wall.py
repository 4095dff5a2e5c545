r"""Where the wall-free forward orbit reaches the wall, as one speed per chain.

The steady unbalance response of :mod:`drillwhirl.theory.linear` (with the steady twist)
gives each disc's largest radius :math:`|z_{s,i}| + |Z_i(\Omega)|`.  :func:`wall_speed_hz`
is the lowest drive speed at which ``factor`` times it reaches the clearance at some
disc: ``factor = 1`` is the first contact of a slow run-up in steady forward whirl;
``factor = 2`` bounds what a start from rest (or the ringing of impulsive speed steps)
can reach *below the resonance*: the free vibration left behind has at most the forced
amplitude again there (above it, :math:`(1 + \Omega/\omega_n)|Z|`, see
:mod:`drillwhirl.theory.linear`).  A chain's own constant lateral force (gravity in an
inclined hole) enters as the static offset :math:`z_s` of :mod:`drillwhirl.theory.linear`
(with ``factor = 2`` it is doubled too: a bound, not the transient).
"""
from __future__ import annotations

import math

import numpy as np

from ..model.chain import DiscChain
from ._access import lateral_frequencies_hz
from .linear import TWO_PI, contact_intervals_hz, max_radius
from .params import stack

__all__ = ["wall_band_hz", "wall_ratio", "wall_speed_hz"]


def _force(chain: DiscChain):
    """The chain's own constant lateral force (N, 2) [N], None without one."""
    return np.stack([chain.force_x, chain.force_y], axis=-1) if chain.has_lateral_force else None


def _range(chain: DiscChain) -> tuple[float, float]:
    f = np.abs(lateral_frequencies_hz(chain))
    top = 3.0 * float(f.max()) if f.size and f.max() > 0 else 1.0
    return top * 1e-4, top


def wall_band_hz(chain: DiscChain, factor: float = 1.0) -> tuple[float, float]:
    """The first speed band [Hz] where ``factor`` × the steady wall-free orbit reaches the
    clearance at some disc: (lowest speed, speed where it falls below again); (NaN, NaN) if
    it never does below 3 × the highest natural frequency (the end is that limit if it
    does not fall back)."""
    lo, hi = _range(chain)
    scaled = chain.with_(clearance=np.asarray(chain.clearance, dtype=float) / float(factor))
    ivals = sorted((a, b) for disc in contact_intervals_hz(scaled, lo, hi, _force(chain)) for a, b in disc)
    if not ivals:
        return math.nan, math.nan
    start, end = ivals[0]
    for a, b in ivals[1:]:                       # the union over the discs of the first band
        if a <= end:
            end = max(end, b)
    return float(start), float(end)


def wall_speed_hz(chain: DiscChain, factor: float = 1.0) -> float:
    """Lowest drive speed [Hz] at which ``factor`` × the steady wall-free orbit reaches the
    clearance at some disc (NaN if it never does below 3 × the highest natural frequency)."""
    return wall_band_hz(chain, factor)[0]


def wall_ratio(chain: DiscChain, speeds_hz) -> np.ndarray:
    """Largest steady wall-free radius over the clearance, max_i (|z_s,i| + |Z_i|)/δ_i, at
    each speed of ``speeds_hz`` [Hz]."""
    f = np.atleast_1d(np.asarray(speeds_hz, dtype=float))
    p = stack([chain] * f.size, _force(chain))
    return np.max(max_radius(p, TWO_PI * f) / np.asarray(chain.clearance, dtype=float), axis=-1)
