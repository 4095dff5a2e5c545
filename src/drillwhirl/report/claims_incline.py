"""The inclination study's claims (an extension beyond the paper), each decided by criteria.

:func:`inclination_edges` reads a speed × inclination map started in backward whirl: per
speed, the largest inclination with backward whirl at any disc (the edge, known to within
one grid step) and whether backward whirl there is contiguous from 0° (it never comes back
at a larger inclination).  :func:`inclination_claims` sets the edge against the static
force-balance bound (:func:`drillwhirl.theory.static_gravity_bound_deg`).

Criteria (written so that they can fail):

* ``incline_trend`` -- the region shrinks monotonically as the inclination grows: the
  number of speeds whose backward cells are *not* one run from the vertical up is 0, and
  the largest rise of the count of backward cells from one inclination to the next is
  ≤ 0;
* ``incline_bound`` -- the static bound is an upper limit: the largest excess of the
  measured edge over the bound, over the speeds with backward whirl in the vertical hole,
  is ≤ one grid step (the edge is known to one grid step).
"""
from __future__ import annotations

import numpy as np

from ..map.analysis import backward_any
from ..theory import static_gravity_bound_deg
from .criteria import Allowed, Claim, Criterion

__all__ = ["BOUND_VAR", "inclination_edges", "inclination_claims", "with_static_bound"]

#: The map variable that carries the static bound per speed (written by reproduce).
BOUND_VAR = "static_gravity_bound_deg"

SECTION = "extension (inclined hole)"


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
    ``bound_deg`` is the static bound per speed of the map [deg]."""
    e = inclination_edges(ds)
    bound = np.asarray(bound_deg, float)
    counts = np.asarray(e["backward_cells_per_inclination"])
    inc = np.asarray(e["inclination_deg"], float)
    step = float(np.min(np.diff(inc))) if inc.size > 1 else float("nan")
    rows = [f"{f:.3g} Hz: {('none' if not np.isfinite(a) else f'{a:g}°')}" for f, a in zip(e["speed_hz"], e["edge_deg"])]
    measured = (f"backward cells per inclination {counts.tolist()} over {inc[0]:g}–{inc[-1]:g}° (grid {step:g}°); "
                f"edge per speed: " + ", ".join(rows))
    paper = ("started in backward whirl, the backward-whirl region of the speed × inclination map shrinks "
             "monotonically as the inclination grows")
    if counts.sum() == 0:
        return [Claim("incline_trend", SECTION, paper, "no backward whirl anywhere on the map", (), e,
                      reason="no backward whirl to follow")]
    broken = sum(not c for c in e["contiguous"])
    rise = int(np.max(np.diff(counts))) if counts.size > 1 else 0
    out = [Claim("incline_trend", SECTION, paper, measured, (
        Criterion("speeds whose backward cells are not one run from the lowest inclination up", broken,
                  Allowed.one_of(0), "monotone shrinking: backward whirl lost at an inclination never returns above it"),
        Criterion("largest rise of the backward-cell count from one inclination to the next", rise,
                  Allowed.at_most(0), "monotone shrinking: the region never grows with the inclination", "cells"),
    ), e)]
    vert = backward_any(ds).values.astype(bool)[:, 0]
    edge_all = np.asarray(e["edge_deg"], float)
    sel = vert & np.isfinite(edge_all)
    if not sel.any():
        return out
    edge = edge_all[sel]
    excess = float(np.max(edge - bound[sel]))
    ratio = edge / np.where(bound[sel] > 0, bound[sel], np.nan)
    out.append(Claim(
        "incline_bound", SECTION,
        "the static force balance M̃(R/δ)²Ω²δ − (Kδ)ᵢ > W sin α is only an upper limit of the inclination at which "
        "backward whirl survives",
        "measured edge / static bound = " + ", ".join(f"{a:g}°/{b:.3g}°" for a, b in zip(edge, bound[sel]))
        + (f" (ratio {np.nanmin(ratio):.2f}–{np.nanmax(ratio):.2f})" if np.isfinite(ratio).any() else ""),
        (Criterion("largest excess of the measured edge over the static bound", excess, Allowed.at_most(step),
                   f"the edge is known to one grid step ({step:g}°) of the map", "deg"),),
        {"edge_deg": edge.tolist(), "bound_deg": bound[sel].tolist()}))
    return out


def with_static_bound(ds, case):
    """``ds`` (a speed × inclination map of a disc-chain case) with :data:`BOUND_VAR`, the
    static force-balance bound per speed [deg], so that the claims can be decided from the
    result file alone."""
    bound = static_gravity_bound_deg(case.chain, ds["speed"].values, case.weights_n)
    return ds.assign({BOUND_VAR: ("speed", np.asarray(bound, float),
                                  {"units": "deg", "long_name": "static force-balance bound of backward whirl "
                                   "(mean rolling wall force = weight component)"})})
