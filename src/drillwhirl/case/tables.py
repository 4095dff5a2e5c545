"""The disc-chain tables of a case file: ``[discs]``, ``[lateral_stiffness]`` and
``[torsional_stiffness]`` (read into a :class:`~drillwhirl.model.chain.DiscChain`).

``[discs]`` holds the options of :class:`~drillwhirl.model.chain.DiscChain` (declared
there).  A stiffness table gives either the chain form -- springs of each disc to the
reference (``ground_*``) and between neighbours (``coupling_*``), the paper's Eq. 4 -- or
the full symmetric matrix (``matrix_*``), never both; its options are declared here.
"""
from __future__ import annotations

from dataclasses import replace

import numpy as np

from ..contact.wall import ContactLaw
from ..errors import InputError
from ..model.chain import DiscChain, chain_stiffness
from ..schema import Option, check_keys

__all__ = ["DISC_GRAVITY", "DISC_WEIGHT", "STIFFNESS_TABLES", "chain_from_tables", "disc_weights",
           "stiffness_from_table"]

#: Gravity of the disc-chain presets (m/s²): a disc's default weight is (M + m) g.  (The
#: BHA's weights use standard gravity 9.80665, the definition of the lbf.)
DISC_GRAVITY = 9.81
#: ``[discs] weight_n``: the weight of each disc (its lateral force in an inclined hole is
#: weight × sin(inclination), toward the low side).
DISC_WEIGHT = Option("floats", "N", "weight W_i of disc i; in an inclined hole it pushes the disc toward the low "
                     "side with W_i sin(inclination) (default (M_i + m_i) g, g = 9.81 m/s^2, no buoyancy)",
                     default=None, key="weight_n", lo=0)

#: table -> (unit suffix, {form: option}); the forms of a stiffness table.
STIFFNESS_TABLES = {
    "lateral_stiffness": ("n_per_m", {
        "ground": Option("floats", "N/m", "spring of disc i to ground k_i", default=None, key="ground_n_per_m", lo=0),
        "coupling": Option("floats", "N/m", "spring between discs i and i+1 (k_c)", default=None,
                           key="coupling_n_per_m", lo=0),
        "matrix": Option("matrix", "N/m", "full symmetric lateral stiffness matrix", default=None,
                         key="matrix_n_per_m"),
    }),
    "torsional_stiffness": ("n_m_per_rad", {
        "ground": Option("floats", "N m/rad", "spring of disc i to the drive frame (paper k_t1, k_t2)",
                         default=None, key="ground_n_m_per_rad", lo=0),
        "coupling": Option("floats", "N m/rad", "spring between discs i and i+1 (k_tc)", default=None,
                           key="coupling_n_m_per_rad", lo=0),
        "matrix": Option("matrix", "N m/rad", "full symmetric torsional stiffness matrix", default=None,
                         key="matrix_n_m_per_rad"),
    }),
}


def stiffness_from_table(table: dict, key: str, n: int) -> np.ndarray:
    """The n×n stiffness matrix of table ``key`` of a case (see the module docstring)."""
    suffix, opts = STIFFNESS_TABLES[key]
    t = table.get(key)
    if t is None:
        raise InputError(key, None, f"required: a [{key}] table with ground_{suffix} and coupling_{suffix}, "
                                    f"or matrix_{suffix}")
    check_keys(t, [o.file_key for o in opts.values()], key)
    path = {k: f"{key}.{o.file_key}" for k, o in opts.items()}
    if opts["matrix"].file_key in t:
        if opts["ground"].file_key in t or opts["coupling"].file_key in t:
            raise InputError(path["matrix"], "...", f"either matrix_{suffix} or ground/coupling, not both")
        return opts["matrix"].convert(t[opts["matrix"].file_key], path["matrix"], n)
    g = opts["ground"].convert(t.get(opts["ground"].file_key), path["ground"], n)
    c = opts["coupling"].convert(t.get(opts["coupling"].file_key), path["coupling"], n - 1) if n > 1 else None
    g = np.zeros(n) if g is None else g
    c = np.zeros(max(n - 1, 0)) if c is None else c
    return chain_stiffness(g, c)


def chain_from_tables(table: dict, contact: ContactLaw) -> DiscChain:
    """The disc chain of ``[discs]``, ``[lateral_stiffness]``, ``[torsional_stiffness]``."""
    discs = table.get("discs")
    if discs is None:
        raise InputError("discs", None, "required: a [discs] table (or a [string] table for a drill string)")
    check_keys(discs, DiscChain.file_keys() + (DISC_WEIGHT.file_key,), "discs")
    discs = {k: v for k, v in discs.items() if k != DISC_WEIGHT.file_key}
    m = discs.get("mass_kg")
    if not isinstance(m, list) or len(m) < 1:
        raise InputError("discs.mass_kg", m, "a list of disc masses > 0 kg (one per disc, top first)")
    n = len(m)
    zero = np.zeros((n, n))     # the stiffness tables are read after the [discs] values
    chain = DiscChain.from_table(discs, "discs", lateral_stiffness=zero, torsional_stiffness=zero, contact=contact)
    e, R = chain.eccentricity, chain.radius
    for i in range(n):
        if e[i] > R[i]:
            raise InputError(f"discs.eccentricity_m[{i}]", float(e[i]),
                             f"<= the disc radius radius_m[{i}] = {R[i]:g} m (the eccentric mass sits on the disc)")
    return replace(chain, lateral_stiffness=stiffness_from_table(table, "lateral_stiffness", n),
                   torsional_stiffness=stiffness_from_table(table, "torsional_stiffness", n))


def disc_weights(table: dict, chain: DiscChain) -> np.ndarray:
    """``[discs] weight_n`` of a chain case (N per disc), default (M_i + m_i) g."""
    w = DISC_WEIGHT.convert((table.get("discs") or {}).get(DISC_WEIGHT.file_key), f"discs.{DISC_WEIGHT.file_key}",
                            chain.n)
    return chain.lateral_mass * DISC_GRAVITY if w is None else w
