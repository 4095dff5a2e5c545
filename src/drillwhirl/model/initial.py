"""Initial states of the disc chain.

* ``quiescent``: every disc at rest at its static equilibrium
  (:func:`~drillwhirl.model.equilibrium.static_equilibrium`: the centre in a vertical
  hole, lying on the low side where the lateral forces press it there), moved by
  ``offset`` [m] (along the angle, 0 by default), torsion θ = 0 and spinning with the
  drive (θ̇ = 0).
* ``backward-whirl``: every disc on the wall (ρ = δ), rolling backwards without slip:
  orbit speed −(R/δ)·Ω·δ along the tangent, so V_rel = 0 at the start.
"""
from __future__ import annotations

import math

import numpy as np

from ..errors import InputError
from .chain import DiscChain
from .equilibrium import static_equilibrium
from .layout import split_state, state_size

KINDS = ("quiescent", "backward-whirl")


def initial_state(chain: DiscChain, speed_hz: float, kind: str = "quiescent", offset: float = 0.0,
                  angle: float = 0.0) -> np.ndarray:
    """State vector u(0) (length 6N+2) for the chosen kind of start.

    Parameters
    ----------
    speed_hz : float
        Drive speed at t = 0 [Hz] (sets the rolling speed of ``backward-whirl``).
    offset : float
        Initial radial offset of ``quiescent`` [m] (must be below the clearance).
    angle : float
        Angle of the initial offset/contact point [rad] (frame rotation).
    """
    n = chain.n
    u = np.zeros(state_size(n))
    p = split_state(u)
    c, s = math.cos(angle), math.sin(angle)
    if kind == "quiescent":
        d = np.asarray(chain.clearance, dtype=float)
        if not (0.0 <= offset) or (chain.contact.enabled and np.any(offset >= d)):
            raise InputError("initial.offset", offset, f"0 <= offset < clearance ({d.min():g} m)")
        p.x[:] = offset * c
        p.y[:] = offset * s
        if chain.has_lateral_force:
            eq = static_equilibrium(chain)
            p.x[:] += eq.x
            p.y[:] += eq.y
    elif kind == "backward-whirl":
        d = np.asarray(chain.clearance, dtype=float)
        R = np.asarray(chain.radius, dtype=float)
        om = 2 * math.pi * speed_hz
        p.x[:] = d * c
        p.y[:] = d * s
        vt = -R * om                 # tangential speed for zero slip: ρ α̇ = −R Ω
        p.vx[:] = -vt * s
        p.vy[:] = vt * c
    else:
        raise InputError("initial", kind, f"one of {', '.join(KINDS)}")
    return u
