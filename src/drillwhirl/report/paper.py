"""What the reference study states, as numbers: the only place the report holds them.

Every claim text that quotes the paper formats its numbers from here, and every
tolerance that rests on how precisely the paper prints a number reads the printed digits
from here (:func:`printed_half_unit`).  Nothing here is a result of drillwhirl.
"""
from __future__ import annotations

import math

__all__ = ["FIG11_PROGRAMME", "HOOK_LOAD_STUDY_N", "MODE1_PROGRAMME", "MODE2_PROGRAMME", "TABLE2_LATERAL_HZ",
           "TABLE3", "printed_half_unit"]

#: Table 2: the lateral natural frequencies as printed [Hz] (text, so the printed digits count).
TABLE2_LATERAL_HZ = ("0.155", "0.72")

#: §2.2: the two-disc programmes (start, stop, step [Hz], dwell [s]).
MODE1_PROGRAMME = (0.096, 0.4, 0.0016, 500.0)
MODE2_PROGRAMME = (0.57, 0.96, 0.0016, 500.0)

#: §3.1: the five-disc programme (start, stop, step [Hz], dwell [s]) and its hook load [N].
FIG11_PROGRAMME = (0.005, 0.04, 0.005, 500.0)
HOOK_LOAD_STUDY_N = 3.5e6

#: Table 3 as printed (SI; the collar density is "4 x 8050"), pipe first.
TABLE3 = {
    "density_kg_m3": (8050.0, 4 * 8050.0),
    "outer_diameter_m": (0.2286, 0.2286),
    "inner_diameter_m": (0.0762, 0.0381),
    "length_m": (150.0, 150.0),
    "clearance_m": (0.01, 0.01),
}


def printed_half_unit(printed: str) -> float:
    """Half a unit in the last printed digit of ``printed`` ("0.72" -> 0.005): the
    rounding the printed number can hide."""
    decimals = len(printed.split(".")[1]) if "." in printed else 0
    return 0.5 * math.pow(10.0, -decimals)
