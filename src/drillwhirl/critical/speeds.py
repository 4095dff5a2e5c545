r"""Critical rotary speeds and the safe windows between them.

Every mode :math:`n` of positive frequency :math:`f_n` and every excitation of the same
motion and order :math:`k` give a critical speed :math:`N_c = 60 f_n / k` rpm
(:mod:`drillwhirl.critical.orders`).  With a relative ``margin`` :math:`m` the band to
avoid around it is :math:`[N_c (1 - m),\ N_c (1 + m)]`; the **safe windows** are what is
left of the rpm range :math:`[N_{lo}, N_{hi}]` once every band is removed (bands of
critical speeds just outside the range count too).  A buckled mode
(:math:`\omega^2 \le 0`) has no critical speed.
"""
from __future__ import annotations

from typing import Mapping, Sequence

import numpy as np
from numpy.typing import NDArray

from .orders import Excitation

__all__ = ["critical_rpm_table", "avoid_bands", "safe_windows", "safe_mask"]


def critical_rpm_table(frequencies: Mapping[str, NDArray[np.float64]], excitations: Sequence[Excitation],
                       rpm_range: tuple[float, float] | None = None) -> list[dict]:
    """Critical speeds, ascending: ``rpm``, ``kind`` (the motion), ``mode`` (1 = lowest),
    ``order``, ``source``, ``frequency_hz``; only those inside ``rpm_range`` if given."""
    out = []
    for ex in excitations:
        for i, f in enumerate(np.asarray(frequencies[ex.motion], dtype=float)):
            if not f > 0:
                continue
            rpm = float(60.0 * f / ex.order)
            if rpm_range is not None and not rpm_range[0] <= rpm <= rpm_range[1]:
                continue
            out.append({"rpm": rpm, "kind": ex.motion, "mode": i + 1, "order": ex.order, "source": ex.source,
                        "frequency_hz": float(f)})
    return sorted(out, key=lambda d: (d["rpm"], d["kind"], d["mode"]))


def avoid_bands(critical: Sequence[float], margin: float) -> list[list[float]]:
    """Merged bands ``[c (1 - margin), c (1 + margin)]`` around the critical speeds (rpm)."""
    bands = sorted([float(c) * (1.0 - margin), float(c) * (1.0 + margin)] for c in critical if c > 0)
    merged: list[list[float]] = []
    for a, b in bands:
        if merged and a <= merged[-1][1]:
            merged[-1][1] = max(merged[-1][1], b)
        else:
            merged.append([a, b])
    return merged


def safe_windows(critical: Sequence[float], rpm_range: tuple[float, float], margin: float) -> list[list[float]]:
    """Intervals ``[lo, hi]`` of the rpm range at least ``margin`` (relative) away from
    every critical speed, ascending (none of zero width)."""
    lo, hi = float(rpm_range[0]), float(rpm_range[1])
    out, start = [], lo
    for a, b in avoid_bands(critical, margin):
        if b < start:
            continue
        if a > hi:
            break
        if a > start:
            out.append([start, min(a, hi)])
        start = max(start, b)
    if start < hi:
        out.append([start, hi])
    return [w for w in out if w[1] > w[0]]


def safe_mask(critical: Sequence[float], rpm: NDArray[np.float64], margin: float) -> NDArray[np.bool_]:
    """True at the rotary speeds ``rpm`` that lie outside every band."""
    ok = np.ones(rpm.shape, dtype=bool)
    for a, b in avoid_bands(critical, margin):
        ok &= ~((rpm >= a) & (rpm <= b))
    return ok
