r"""``[whirl]`` of a BHA case: the unbalance and damping of the whirl chain's stations.

The stations of a BHA (:mod:`drillwhirl.study.bha`) are known only after its statics, so
every per-station value is one number for all stations or a list, top first, of the
length that ``drillwhirl reduce CASE`` reports.

**Unbalance** (``unbalance_kg_m``, :math:`m_i e_i`): the default is
:data:`DEFAULT_MASS_CENTRE_OFFSET_M` × the station's lateral mass, i.e. each station's mass
centre sits 1 mm off its axis -- the order of the straightness tolerance of a collar over
a joint and of a bent or worn tool (a choice, not a measured value; the maps' sensitivity
to it is in docs/inclination.md).  The eccentric mass sits at ``eccentricity_m`` (default
0.05 m, the paper's Table 3 value), so :math:`m_i = (m e)_i / e_i`, part of the station's
mass (:math:`M_i = \tilde M_i - m_i`).

**Damping**: a ratio of each station's own frequency on the condensed stiffness,
:math:`c_i = 2\zeta\sqrt{|K_{ii}|\tilde M_i}` (N s/m), and in torsion
:math:`c_{t,i} = 2\zeta_t\sqrt{K_{t,ii} J_i}` (N m s/rad); default
:math:`\zeta = \zeta_t = 0.05` (mud and contact losses of a BHA, of the order the modal
analyses of the industry assume; not measured here).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

import numpy as np

from ..errors import InputError
from ..schema import Validated, option

__all__ = ["DEFAULT_MASS_CENTRE_OFFSET_M", "BhaWhirlSettings"]

#: Offset of each station's mass centre from its axis when the case gives no unbalance (m).
DEFAULT_MASS_CENTRE_OFFSET_M = 1e-3


@dataclass(frozen=True)
class BhaWhirlSettings(Validated):
    """``[whirl]`` of a BHA case (SI; per-station values: one number or a list, top first)."""

    TABLE = "whirl"

    unbalance_kg_m: float | np.ndarray | None = option(
        "floats", "kg m", "unbalance m e of each station (default: 1 mm x the station's lateral mass)",
        default=None, lo=0)
    eccentricity_m: float | np.ndarray = option("floats", "m", "radius e of the eccentric mass", default=0.05,
                                                lo=0, lo_open=True)
    phase_rad: float | np.ndarray = option("floats", "rad", "angular position of the eccentric mass", default=0.0)
    lateral_damping_ratio: float = option("float", "1", "lateral damping ratio zeta: c_i = 2 zeta sqrt(|K_ii| M_i)",
                                          default=0.05, lo=0.0, hi=1.0)
    max_station_spacing_m: float = option("float", "m", "longest span between whirl stations (bit and top "
                                          "included); longer spans get equally spaced body stations", default=20.0,
                                          lo=0.5)
    torsional_damping_ratio: float = option("float", "1", "torsional damping ratio zeta_t: c_t,i = 2 zeta_t "
                                            "sqrt(K_t,ii J_i)", default=0.05, lo=0.0, hi=1.0)

    def _per_station(self, name: str, n: int, names: Sequence[str]) -> np.ndarray:
        v = getattr(self, name)
        a = np.asarray(v, dtype=float)
        if a.ndim == 0:
            return np.full(n, float(a))
        if a.shape != (n,):
            raise InputError(f"whirl.{name}", a.tolist(), f"one number or a list of {n} (one per station, top "
                                                           f"first: {', '.join(names)})")
        return a.copy()

    def station_values(self, lateral_mass, stiffness, polar_inertia, torsional_stiffness,
                       names: Sequence[str]) -> dict:
        """Per-station eccentric mass, eccentricity, phase and damping (arrays, top first)."""
        mt = np.asarray(lateral_mass, float)
        n = mt.size
        ub = mt * DEFAULT_MASS_CENTRE_OFFSET_M if self.unbalance_kg_m is None else \
            self._per_station("unbalance_kg_m", n, names)
        e = self._per_station("eccentricity_m", n, names)
        m = ub / e
        for i in range(n):
            if not m[i] < mt[i]:
                raise InputError(f"whirl.unbalance_kg_m[{i}]", float(ub[i]),
                                 f"< e x the lateral mass of station {names[i]} ({e[i] * mt[i]:.4g} kg m): the "
                                 f"eccentric mass is part of the station's mass")
        kii = np.abs(np.diag(np.asarray(stiffness, float)))
        ktii = np.abs(np.diag(np.asarray(torsional_stiffness, float)))
        return {"eccentric_mass_kg": m, "eccentricity_m": e, "phase_rad": self._per_station("phase_rad", n, names),
                "unbalance_kg_m": ub,
                "lateral_damping_n_s_per_m": 2.0 * self.lateral_damping_ratio * np.sqrt(kii * mt),
                "torsional_damping_n_m_s_per_rad": 2.0 * self.torsional_damping_ratio *
                np.sqrt(ktii * np.asarray(polar_inertia, float))}
