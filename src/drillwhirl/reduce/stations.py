r"""Stabiliser stations on the string and their tributary intervals.

Depth :math:`z` is measured down from the top (:math:`z = 0` hook/drive,
:math:`z = L` bit), as in :mod:`drillwhirl.beam`.

**Default positions.**  ``count`` stations equally spaced strictly inside the string,

.. math::

    z_i = \frac{i\,L}{N + 1}, \qquad i = 1 \dots N,

so that the two pinned ends and the :math:`N` stabilisers split the string into
:math:`N + 1` equal spans (50 m spans for five stabilisers on the 300 m paper string:
50, 100, 150, 200, 250 m; the 150 m station sits on the pipe/collar joint).  Equal spans
are the classical choice for lumping a pinned--pinned beam (each mass then carries one
span), they need no knowledge of the mode being studied and they put stations in both
sections; the paper does not give its stabiliser positions.

**Tributary intervals.**  Station :math:`i` carries the string between the mid-points to
its neighbours, :math:`[\tfrac12(z_{i-1} + z_i),\ \tfrac12(z_i + z_{i+1})]`.  At an end
that fixes the quantity (lateral: pinned or clamped; torsion: the drive at the top) the
half-span next to the end goes to the support and is not lumped; at a free end
(lateral: free; torsion: the bit) the last station carries everything down to the end.
"""
from __future__ import annotations

from typing import Iterable

import numpy as np
from numpy.typing import NDArray

from ..beam.string import DrillString
from ..errors import InputError

__all__ = ["DEFAULT_COUNT", "default_depths", "check_depths", "tributary_edges",
           "lateral_edges", "torsional_edges"]

#: Number of stabilisers when none is given (the paper's five-disc model, §3.1).
DEFAULT_COUNT = 5


def default_depths(string: DrillString, count: int = DEFAULT_COUNT) -> NDArray[np.float64]:
    r"""Equally spaced interior stations :math:`z_i = i L/(N+1)` (m), ``i = 1..count``."""
    if isinstance(count, bool) or not isinstance(count, (int, np.integer)) or count < 1:
        raise InputError("stabilisers.count", count, "an integer >= 1")
    n = int(count)
    return string.length_m * np.arange(1, n + 1) / (n + 1)


def check_depths(string: DrillString, depths: Iterable[float],
                 field: str = "stabilisers.depths_m") -> NDArray[np.float64]:
    """Validate stabiliser depths (m): finite, strictly increasing, ``0 < z < L``.

    Raises
    ------
    InputError
        Naming the offending entry ``field[i]``.
    """
    z = [] if depths is None else list(depths)
    if len(z) < 1:
        raise InputError(field, z, "a list of at least one depth in m")
    length = string.length_m
    out = np.empty(len(z))
    for i, v in enumerate(z):
        if isinstance(v, bool) or not isinstance(v, (int, float, np.integer, np.floating)) \
                or not np.isfinite(v) or not 0.0 < float(v) < length:
            raise InputError(f"{field}[{i}]", v, f"a depth 0 < z < {length:g} m (strictly inside the string)")
        out[i] = float(v)
        if i and not out[i] > out[i - 1] + 1e-9 * length:
            raise InputError(f"{field}[{i}]", v,
                             f"a depth below the previous stabiliser ({out[i - 1]:g} m): depths strictly "
                             f"increasing, top first")
    return out


def tributary_edges(depths: NDArray[np.float64], length: float, top_fixed: bool,
                    bottom_fixed: bool) -> NDArray[np.float64]:
    """Edges ``(N + 1,)`` of the tributary intervals of the stations (m).

    Interval ``i`` is ``[edges[i], edges[i+1]]``: mid-points between neighbours; at a
    fixed end the half-span next to it is left to the support, at a free end the
    outermost station takes the string to the end.
    """
    z = np.asarray(depths, dtype=float)
    mid = 0.5 * (z[:-1] + z[1:])
    top = 0.5 * z[0] if top_fixed else 0.0
    bottom = 0.5 * (z[-1] + length) if bottom_fixed else length
    return np.concatenate([[top], mid, [bottom]])


def lateral_edges(string: DrillString, depths: NDArray[np.float64]) -> NDArray[np.float64]:
    """Lateral tributary edges: an end is fixed when it is pinned or clamped."""
    return tributary_edges(depths, string.length_m, string.top != "free", string.bottom != "free")


def torsional_edges(string: DrillString, depths: NDArray[np.float64]) -> NDArray[np.float64]:
    """Torsional tributary edges: the drive holds the top, the bit end is free."""
    return tributary_edges(depths, string.length_m, True, False)
