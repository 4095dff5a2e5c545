r"""Maps over the weight on bit and the inclination: one chain per value.

* ``inclination`` on a disc-chain or drill-string case: the case's chain (reduced at its
  hook load for a string) with the lateral force :math:`F_{x,i} = W_i \sin\alpha` of every
  disc -- the case's disc weights (``[discs] weight_n``, default :math:`(M_i + m_i) g`) or
  the tributary steel weight of a string station.  At :math:`\alpha = 0` the force is an
  exact zero: the vertical chain's arithmetic, bit for bit.
* ``weight_on_bit`` or ``inclination`` on a BHA case: the statics and the reduction per
  value (:mod:`drillwhirl.study.bha_case`) on **one station layout**, the stations of all
  the map's operating points (:func:`~drillwhirl.study.bha_case.map_stations`), so that
  every cell has the same discs.

BHA maps also carry the critical speeds of the critical-speed analysis at each value
(:func:`critical_lines`): the lateral 1x lines (unbalance, forward whirl) of every mode and
the torsional 1x lines that cross the map's speed range, over (parameter,
``critical_line``), in Hz; the figures draw them in rpm.
"""
from __future__ import annotations

import numpy as np

from ..bha.loads import sin_deg
from ..case.tables import DISC_GRAVITY
from ..critical.analysis import critical_speeds
from ..model.chain import DiscChain
from ..study.bha_case import bha_case_chain, map_stations

__all__ = ["BHA_VARS", "bha_map_chains", "critical_lines", "inclined_chains"]

#: Per-value variables of BHA maps: name -> (units, long_name).
BHA_VARS = {"weight_on_bit_n": ("N", "weight on bit"),
            "inclination_deg": ("deg", "hole inclination from vertical"),
            "hook_load_n": ("N", "axial force at the top of the listed components (tension positive)"),
            "wall_contacts": ("1", "stations on the wall in the statics")}


def inclined_chains(case, base: DiscChain, values) -> list[DiscChain]:
    """``base`` with the lateral force W sin(value) [value in deg] (chain and string cases)."""
    w = case.weights_n if case.kind == "chain" and case.weights_n is not None else base.lateral_mass * DISC_GRAVITY
    return [base.with_(force_x=np.asarray(w, float) * sin_deg(float(v))) for v in values]


def bha_map_chains(spec) -> tuple[list[DiscChain], dict, dict]:
    """Chains, map attrs and per-value variables of a BHA case mapped over its weight on bit
    or its inclination (one station layout, see the module docstring)."""
    case, name = spec.case, spec.param.name
    vals = [float(v) for v in spec.values]
    wobs = vals if name == "weight_on_bit" else [None] * len(vals)
    incs = vals if name == "inclination" else [None] * len(vals)
    nodes = map_stations(case, wobs, incs)
    chains, reds, attrs = [], [], {}
    for w, a in zip(wobs, incs):
        ch, at, red = bha_case_chain(case, w, a, nodes=nodes, excite_mode=spec.excite_mode, with_attrs=not attrs)
        chains.append(ch)
        reds.append(red)
        attrs = attrs or at
    keep = ("case_kind", "stabiliser_count", "station_count", "station_height_m", "station_kind",
            "wall_stiffness_source", "modelling_choices", "excite_mode")
    attrs = {k: attrs[k] for k in keep if k in attrs}
    attrs["station_kind"] = ", ".join(reds[0].kind)
    variables = {
        "weight_on_bit_n": np.array([r.weight_on_bit_n for r in reds]),
        "inclination_deg": np.array([r.inclination_deg for r in reds]),
        "hook_load_n": np.array([float(r.state.axial_force[-1]) for r in reds]),
        "wall_contacts": np.array([float(np.sum(r.kind_on_wall)) for r in reds]),
    }
    variables = {k: v for k, v in variables.items() if k[:-2] != name and k[:-4] != name}
    lines, labels = critical_lines(case, wobs, incs, np.asarray(spec.speeds_hz, float))
    variables["critical_speed_hz"] = lines
    attrs["critical_line_labels"] = "; ".join(labels)
    return chains, attrs, variables


def critical_lines(case, wobs, incs, speeds_hz: np.ndarray) -> tuple[np.ndarray, list[str]]:
    """Critical rotary speeds [Hz] (value, line) of the lateral 1x and torsional 1x
    excitations, every mode whose line enters [min speed / 1.5, 1.5 max speed]; labels."""
    hi = 1.5 * float(np.max(speeds_hz)) * 60.0
    per = []
    for w, a in zip(wobs, incs):
        cs = critical_speeds(case.bha, w, inclination=a, rpm=(0.0, hi), margin=0.0)
        per.append({"lateral": np.asarray(cs.lateral.frequency_hz, float),
                    "torsional": np.asarray(cs.torsional.frequency_hz, float)})
    lo_f, hi_f = float(np.min(speeds_hz)) / 1.5, 1.5 * float(np.max(speeds_hz))
    cols, labels = [], []
    for kind in ("lateral", "torsional"):
        k_max = max(p[kind].size for p in per)
        for k in range(k_max):
            col = np.array([p[kind][k] if k < p[kind].size else np.nan for p in per])
            if np.any((col >= lo_f) & (col <= hi_f)):
                cols.append(np.where(col > 0, col, np.nan))
                labels.append(f"{kind} 1x mode {k + 1}")
    arr = np.array(cols).T if cols else np.zeros((len(per), 0))
    return arr, labels
