"""The paper's statements set beside our results, each decided by written criteria.

Every :class:`~drillwhirl.report.criteria.Claim` carries the paper's statement, what we
measured (numbers read from the result Datasets) and its
:class:`~drillwhirl.report.criteria.Criterion` list: the measured value, the values
allowed and how they were derived.  The status is computed from the criteria, never
given.  The claims by source:

* :mod:`.claims_two_disc` — Table 2 and the two-disc sweeps (§2.2, Fig. 3–6);
* :mod:`.claims_beam` — the finite-element string (§3, Table 3, Fig. 8–10, the 3.5 MN);
* :mod:`.claims_string` — the five-stabiliser sweeps (§3.1, Fig. 11);
* :mod:`.claims_map` — the operating maps (§2.2 and §4 as maps).
"""
from __future__ import annotations

from .claims_beam import beam_claims, table3_weight_n
from .claims_map import map_claims, onset_check
from .claims_string import contact_groups, string_claims
from .claims_two_disc import mode_claims, no_contact_claim, sweep_summary, table2_claims
from .criteria import DIFFERING, NOT_CHECKABLE, REPRODUCED, STATUSES, Allowed, Claim, Criterion

__all__ = ["DIFFERING", "NOT_CHECKABLE", "REPRODUCED", "STATUSES", "Allowed", "Claim", "Criterion", "beam_claims",
           "contact_groups", "map_claims", "mode_claims", "no_contact_claim", "onset_check", "string_claims",
           "sweep_summary", "table2_claims", "table3_weight_n", "two_disc_claims"]


def two_disc_claims(mode1, mode2=None, mode2_low=None) -> list[Claim]:
    """Table 2 and the two-disc sweep claims from the sweep Datasets (mode 1 run-up/down,
    mode 2 run-up/down, mode 2 over the mode-1 range; the last two optional)."""
    s1 = sweep_summary(mode1)
    out = table2_claims(mode1) + mode_claims(s1, 1, "mode 1 run-up")
    out += no_contact_claim(mode2_low, sweep_summary(mode2_low) if mode2_low is not None else None)
    if mode2 is not None:
        out += mode_claims(sweep_summary(mode2), 2, "mode 2 run-up")
    return out
