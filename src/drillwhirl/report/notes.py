"""Notes of the report on the paper's inconsistencies, written from the claims' numbers.

Nothing here is typed by hand: each note reads the values a claim measured (so it follows
the data when the data change) and is left out when its claim is absent.
"""
from __future__ import annotations

from .criteria import Claim, fmt
from .paper import HOOK_LOAD_STUDY_N, TABLE2_LATERAL_HZ

__all__ = ["data_notes"]


def data_notes(claims: list[Claim]) -> list[str]:
    """The notes that follow from the measured values of ``claims`` (by key)."""
    by = {c.key: c for c in claims}
    out = []
    f2 = by.get("f2")
    if f2 is not None:
        v = f2.values
        printed = float(TABLE2_LATERAL_HZ[1])
        f, f_m = v["lateral_hz_2"], v["lateral_hz_2_mass_alone"]
        out.append(f"Table 2 prints {TABLE2_LATERAL_HZ[1]} Hz for the second lateral mode: Table 1 with the "
                   f"eccentric mass moving laterally (M+m) gives {fmt(f, 4)} Hz ({(printed - f) / f:+.1%}), with M "
                   f"alone {fmt(f_m, 4)} Hz ({(printed - f_m) / f_m:+.1%}); the printed value matches neither to "
                   "its last digit.")
    h35 = by.get("h35")
    if h35 is not None:
        v = h35.values
        out.append(f"§3.1: with Table 3 as printed the string weighs {v['weight_n'] / 1e6:.3f} MN, so the stated "
                   f"{HOOK_LOAD_STUDY_N / 1e6:g} MN hook load leaves it all in tension "
                   f"({v['bit_axial_force_n'] / 1e6:+.3f} MN at the bit); the minimum hook load of our model is "
                   f"{v['min_hook_load_n'] / 1e6:.4f} MN, reported instead of tuning the data.")
    return out
