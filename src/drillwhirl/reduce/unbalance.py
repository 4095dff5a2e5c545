r"""The unbalance of a reduced string: part of the string's own steel, tuned to one mode.

The eccentric mass :math:`m_i` at radius :math:`e_i` is an off-axis part of the lumped
section, not an added body (:func:`~drillwhirl.reduce.reduction.chain_from_reduction`):
the lateral mass :math:`M_i + m_i` is the lumped steel mass and the spinning inertia
:math:`J_i + m_i e_i^2` is the steel's polar inertia :math:`J_{s,i}`.  The equations of
motion see the unbalance only through :math:`M_i + m_i`, :math:`m_i e_i` and
:math:`J_i + m_i e_i^2`, so how :math:`m_i e_i` is split between mass and radius does not
change the dynamics; it only decides whether the mass sits inside the stabiliser.

Mode tuning (:func:`tune_string_to_mode`) takes the pattern of
:func:`drillwhirl.model.modes.tune_to_mode` (:math:`m_i e_i \propto |\tilde M_i \phi_{n,i}|`,
total :math:`\sum m_i e_i` kept) and carries it in the *masses* at the given radius (Table
3's e), as the paper does ("both the mass and position of the eccentricity have to be
altered"): :math:`m_i = u_i / e_i`, :math:`M_i = (M+m)_i - m_i`,
:math:`J_i = J_{s,i} - m_i e_i^2`.  Tuning the radii instead puts the bottom stabiliser's
eccentric mass at 0.117 m, outside its 0.1143 m radius.
"""
from __future__ import annotations

import warnings

import numpy as np
from numpy.typing import ArrayLike

from ..errors import DrillwhirlWarning, InputError
from ..model.chain import DiscChain
from ..model.modes import tune_to_mode

__all__ = ["check_inside", "tune_string_to_mode"]


def check_inside(eccentricity_m: ArrayLike, radius_m: ArrayLike, field: str = "stabilisers.eccentricity_m") -> None:
    """Warn (:class:`DrillwhirlWarning`) when an eccentric mass sits outside its stabiliser (e > R)."""
    e = np.broadcast_to(np.asarray(eccentricity_m, dtype=float), np.shape(radius_m))
    R = np.asarray(radius_m, dtype=float)
    out = np.flatnonzero(e > R)
    if out.size:
        i = int(out[0])
        warnings.warn(f"{field}[{i}] = {e[i]:g} m is larger than the stabiliser radius {R[i]:g} m: the eccentric "
                      "mass sits outside the stabiliser", DrillwhirlWarning, stacklevel=3)


def tune_string_to_mode(chain: DiscChain, mode: int, eccentricity_m: ArrayLike) -> DiscChain:
    """The reduced-string ``chain`` with its unbalance tuned to lateral ``mode`` (1-based),
    the pattern carried by the eccentric masses at radius ``eccentricity_m`` [m].

    ``chain`` must hold the steel's totals: ``chain.lateral_mass`` the lumped masses and
    ``chain.torsional_inertia`` the steel polar inertias (as
    :func:`~drillwhirl.reduce.reduction.chain_from_reduction` builds it); both are kept.

    Raises
    ------
    InputError
        If a tuned eccentric mass is not below its lumped mass, or its ``m e²`` not below
        the steel's polar inertia.
    """
    lumped = np.asarray(chain.lateral_mass, dtype=float)
    steel = np.asarray(chain.torsional_inertia, dtype=float)
    tuned = tune_to_mode(chain, mode)
    u = np.asarray(tuned.unbalance, dtype=float)
    e = np.broadcast_to(np.asarray(eccentricity_m, dtype=float), u.shape).copy()
    if np.any((u > 0) & ~(e > 0)):
        i = int(np.flatnonzero((u > 0) & ~(e > 0))[0])
        raise InputError(f"stabilisers.eccentricity_m[{i}]", float(e[i]), f"> 0 m: mode {mode} needs unbalance on "
                         f"stabiliser {i + 1}")
    m = np.where(u > 0, u / np.where(e > 0, e, 1.0), 0.0)
    for i in range(u.size):
        if not m[i] < lumped[i]:
            raise InputError(f"stabilisers.eccentric_mass_kg[{i}]", float(m[i]),
                             f"< the lumped mass {lumped[i]:.6g} kg of stabiliser {i + 1}: mode {mode} needs "
                             f"m e = {u[i]:.4g} kg m at e = {e[i]:g} m (raise stabilisers.eccentricity_m)")
        if not m[i] * e[i] ** 2 < steel[i]:
            raise InputError(f"stabilisers.eccentricity_m[{i}]", float(e[i]),
                             f"m e^2 below the steel's polar inertia {steel[i]:.6g} kg m^2 of stabiliser {i + 1}")
    check_inside(e, chain.radius)
    return tuned.with_(eccentric_mass=m, eccentricity=e, mass=lumped - m, polar_inertia=steel - m * e**2)
