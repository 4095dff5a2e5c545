"""The declared accuracy criterion of an integration strategy on a stepped programme
(issue 14), against a reference run of the same programme (RK4 at a fixed step).

Per run-up/run-down and disc, from the per-step reductions of the sweep Datasets:

* **contact-onset speeds on the same step**: in the run-up the first step with any
  contact (a located onset or time in contact) and the first step of sustained contact
  (contact fraction ≥ 0.99, the jump into backward whirl); in the run-down the last step of
  sustained contact and the last step with any contact;
* **whirl/spin ratio per step within 0.1 %**: ``whirl_hz / speed_hz`` (the mean orbital
  rate over the analysed half of the step), |Δ| ≤ 1e-3 · max(|ratio|, 1) on every step;
* **contact fraction per step within 0.01** (time in contact / analysed time, every disc);
* **backward-whirl persistence identical**: the set of run-down steps in which a disc
  whirls backward (``whirl_hz < −0.5 · speed_hz`` in sustained contact) is the same.

:func:`compare` returns the rows of the table and whether every check holds.
"""
from __future__ import annotations

import numpy as np

SUSTAINED = 0.99
RATIO_TOL = 1e-3
FRACTION_TOL = 0.01
BACKWARD = -0.5


def _first(mask: np.ndarray, speeds: np.ndarray) -> float:
    i = np.flatnonzero(mask)
    return float(speeds[i[0]]) if i.size else float("nan")


def observables(ds) -> dict:
    """The observables of the criterion from a sweep Dataset (run-up then run-down)."""
    sp = np.asarray(ds.speed_hz.values, dtype=float)
    up = np.asarray(ds.direction.values) == "up"
    dn = ~up
    cf = np.asarray(ds.contact_fraction.values, dtype=float)           # (step, disc)
    onsets = np.asarray(ds.contact_onsets.values, dtype=float)
    whirl = np.asarray(ds.whirl_hz.values, dtype=float)
    ratio = whirl / sp[:, None]
    any_contact = (cf > 0) | (onsets > 0)
    sustained = cf >= SUSTAINED
    backward = sustained & (ratio < BACKWARD)
    out = {"speed_hz": sp, "up": up, "ratio": ratio, "contact_fraction": cf, "backward": backward}
    nd = cf.shape[1]
    events = {}
    iu, idn = np.flatnonzero(up), np.flatnonzero(dn)
    for d in range(nd):
        events[f"disc {d + 1} up: first contact"] = _first(any_contact[iu, d], sp[iu])
        events[f"disc {d + 1} up: sustained contact"] = _first(sustained[iu, d], sp[iu])
        # the run-down goes from the top speed down: the last step still in contact
        rev = idn[::-1]                                               # lowest speed first
        events[f"disc {d + 1} down: last sustained contact"] = _first(sustained[rev, d], sp[rev])
        events[f"disc {d + 1} down: last contact"] = _first(any_contact[rev, d], sp[rev])
    out["events"] = events
    return out


def _same(a: float, b: float) -> bool:
    return (np.isnan(a) and np.isnan(b)) or a == b


def compare(ref, new) -> tuple[list[tuple[str, str, str, bool]], bool]:
    """Rows (check, reference, new, ok) of the criterion for two sweep Datasets of the same
    programme, and whether all hold."""
    a, b = observables(ref), observables(new)
    rows = []
    if a["speed_hz"].shape != b["speed_hz"].shape or np.any(a["speed_hz"] != b["speed_hz"]):
        return [("same programme", "", "", False)], False
    for k, va in a["events"].items():
        vb = b["events"][k]
        rows.append((f"onset {k} [Hz]", f"{va:.4f}", f"{vb:.4f}", _same(va, vb)))
    ra, rb = a["ratio"], b["ratio"]
    dr = np.abs(rb - ra) / np.maximum(np.abs(ra), 1.0)
    worst = int(np.nanargmax(dr.max(axis=1)))
    rows.append(("whirl/spin per step: largest |Δ|/max(|r|,1)", f"{ra[worst].max():+.4f}",
                 f"{np.nanmax(dr):.2e} at {a['speed_hz'][worst]:.4f} Hz", bool(np.nanmax(dr) <= RATIO_TOL)))
    dcf = np.abs(b["contact_fraction"] - a["contact_fraction"])
    worst = int(np.argmax(dcf.max(axis=1)))
    rows.append(("contact fraction per step: largest |Δ|", f"{a['contact_fraction'][worst].max():.4f}",
                 f"{dcf.max():.2e} at {a['speed_hz'][worst]:.4f} Hz", bool(dcf.max() <= FRACTION_TOL)))
    dn = ~a["up"]
    same_back = bool(np.array_equal(a["backward"][dn], b["backward"][dn]))
    rows.append(("backward whirl in the run-down: steps", f"{int(a['backward'][dn].sum())}",
                 f"{int(b['backward'][dn].sum())} ({'same steps' if same_back else 'DIFFERENT steps'})", same_back))
    return rows, all(r[3] for r in rows)


def format_table(title: str, rows) -> str:
    w = max(len(r[0]) for r in rows)
    lines = [title, f"    {'check':{w}s}  {'reference':>12s}  {'new':>28s}  ok"]
    for name, ra, rb, ok in rows:
        lines.append(f"    {name:{w}s}  {ra:>12s}  {rb:>28s}  {'yes' if ok else 'NO'}")
    return "\n".join(lines)
