"""The inclination study's claims (an extension beyond the paper), each with its criterion.

:func:`inclination_edges` reads a speed × inclination map started in backward whirl: per
speed, the largest inclination with backward whirl at any disc (the edge, known to within
one grid step) and whether backward whirl there is contiguous from 0° (it never comes back
at a larger inclination).  :func:`inclination_claims` sets the edge against the static
force-balance bound (:func:`drillwhirl.theory.static_gravity_bound_deg`).

Criteria (written so that they can fail):

* ``incline_trend`` -- reproduced when at every speed the backward cells form one run
  from the vertical up (the region shrinks monotonically as the inclination grows) and the
  number of backward cells never increases with the inclination;
* ``incline_bound`` -- reproduced when at every speed with backward whirl in the vertical
  hole the measured edge lies at or below the static bound (within one grid step), i.e. the
  bound is an upper limit.
"""
from __future__ import annotations

import numpy as np

from ..map.analysis import backward_any
from .claims import DIFFERING, NOT_CHECKABLE, REPRODUCED, Claim

__all__ = ["inclination_edges", "inclination_claims"]


def inclination_edges(ds) -> dict:
    """Per speed: ``edge_deg`` (largest inclination with backward whirl; NaN: none),
    ``next_deg`` (the next grid inclination, without it; NaN at the top of the grid),
    ``contiguous`` (backward from 0° up to the edge and not above) and the counts of
    backward cells per inclination."""
    if ds.attrs.get("parameter") != "inclination":
        raise ValueError("a speed x inclination map")
    bw = backward_any(ds).values.astype(bool)             # (speed, inclination)
    inc = ds["inclination"].values.astype(float)
    edge, nxt, contiguous = [], [], []
    for row in bw:
        k = np.flatnonzero(row)
        if k.size == 0:
            edge.append(np.nan)
            nxt.append(inc[0])
            contiguous.append(True)
            continue
        last = int(k[-1])
        edge.append(float(inc[last]))
        nxt.append(float(inc[last + 1]) if last + 1 < inc.size else np.nan)
        contiguous.append(bool(row[:last + 1].all()))
    return {"speed_hz": ds["speed"].values.astype(float).tolist(), "inclination_deg": inc.tolist(),
            "edge_deg": edge, "next_deg": nxt, "contiguous": contiguous,
            "backward_cells_per_inclination": bw.sum(axis=0).astype(int).tolist()}


def inclination_claims(ds, bound_deg) -> list[Claim]:
    """The trend and bound claims of a speed × inclination map from backward whirl;
    ``bound_deg`` is the static bound per speed of the map."""
    e = inclination_edges(ds)
    bound = np.asarray(bound_deg, float)
    counts = np.asarray(e["backward_cells_per_inclination"])
    out = []
    if counts.sum() == 0:
        return [Claim("incline_trend", "extension (inclined hole)", "backward whirl survives a small inclination and "
                      "its region shrinks as the inclination grows", "no backward whirl anywhere on the map",
                      NOT_CHECKABLE)]
    mono = bool(np.all(np.diff(counts) <= 0) and all(e["contiguous"]))
    step = float(np.min(np.diff(e["inclination_deg"]))) if len(e["inclination_deg"]) > 1 else float("nan")
    rows = [f"{f:.3g} Hz: {('none' if not np.isfinite(a) else f'{a:g}°')}" for f, a in zip(e["speed_hz"], e["edge_deg"])]
    out.append(Claim("incline_trend", "extension (inclined hole)",
                     "started in backward whirl, the backward-whirl region of the speed × inclination map shrinks "
                     "monotonically as the inclination grows (criterion: per speed one run of backward cells from 0°, "
                     "and the count of backward cells never rises with the inclination)",
                     f"backward cells per inclination {counts.tolist()} over {e['inclination_deg'][0]:g}–"
                     f"{e['inclination_deg'][-1]:g}° (grid {step:g}°); edge per speed: " + ", ".join(rows),
                     REPRODUCED if mono else DIFFERING, e))
    has = np.isfinite(np.asarray(e["edge_deg"], float)) & (np.asarray(e["edge_deg"], float) > -1)
    vert = backward_any(ds).values.astype(bool)[:, 0]
    sel = vert & has
    if not sel.any():
        return out
    edge = np.asarray(e["edge_deg"], float)[sel]
    below = bool(np.all(edge <= bound[sel] + step))
    ratio = edge / np.where(bound[sel] > 0, bound[sel], np.nan)
    out.append(Claim("incline_bound", "extension (inclined hole)",
                     "the static force balance M̃(R/δ)²Ω²δ − (Kδ)ᵢ > W sin α is only an upper limit of the inclination "
                     "at which backward whirl survives (criterion: measured edge ≤ bound + one grid step at every "
                     "speed)",
                     "measured edge / static bound = " + ", ".join(
                         f"{a:g}°/{b:.3g}°" for a, b in zip(edge, bound[sel])) +
                     f" (ratio {np.nanmin(ratio):.2f}–{np.nanmax(ratio):.2f})",
                     REPRODUCED if below else DIFFERING,
                     {"edge_deg": edge.tolist(), "bound_deg": bound[sel].tolist()}))
    return out
