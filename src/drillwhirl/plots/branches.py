"""The steady branches as a bifurcation diagram (``drillwhirl predict … --out``), with the
points of a simulated sweep on top (it only reads the Datasets).

Upper panel: the orbit radius of each disc over the clearance against the drive speed
(forward synchronous without the wall, forward full rub, rolling backward whirl); solid
where the branch is stable, dotted where it is not.  Lower panel: whirl / spin.  A sweep
adds, per speed step and disc, its mean radius over the clearance and its whirl ratio
(filled markers: run-up, open: run-down).
"""
from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

COLOURS = {"forward_free": "#2b8cbe", "forward_rub": "#fd8d3c", "backward": "#d7301f"}


def _colour(name: str) -> str:
    for k, c in COLOURS.items():
        if str(name).startswith(k):
            return c
    return "0.3"


def _runs(mask: np.ndarray):
    """Index ranges (start, stop) of the runs of True in ``mask``."""
    idx = np.flatnonzero(np.diff(np.r_[0, mask.astype(np.int8), 0]))
    return list(zip(idx[::2], idx[1::2]))


def plot_branches(ds, outdir: Path, sweep=None) -> list[Path]:
    """``branches.png`` of a branches Dataset, with ``sweep`` (a sweep Dataset) on top."""
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    delta = np.asarray(ds["clearance_m"].values if "clearance_m" in ds else [np.nan] * ds.sizes["disc"], float)
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(7.0, 6.4), sharex=True)
    bid = ds["branch_id"].values
    for b, name in enumerate(ds["branch"].values):
        sel = (bid == b) & (ds["exists"].values > 0)
        if not sel.any():
            continue
        f = ds["speed_hz"].values[sel]
        amp = ds["amplitude_m"].values[sel] / (delta if np.all(np.isfinite(delta)) else 1.0)
        ratio = ds["whirl_hz"].values[sel] / f
        stable = ds["stable"].values[sel] > 0
        order = np.argsort(f, kind="stable")
        for d in range(amp.shape[1]):
            for s_lo, s_hi in _runs(stable[order]):
                a1.plot(f[order][s_lo:s_hi], amp[order][s_lo:s_hi, d], "-", color=_colour(name), lw=1.4)
            for u_lo, u_hi in _runs(~stable[order]):
                a1.plot(f[order][u_lo:u_hi], amp[order][u_lo:u_hi, d], ":", color=_colour(name), lw=1.0)
        a2.plot(f[order], ratio[order], ".", ms=1.5, color=_colour(name), label=str(name))
    if sweep is not None:
        sp = sweep["speed_hz"].values
        up = sweep["direction"].values == "up"
        rho = sweep["rho_mean_over_clearance"].values
        wr = sweep["whirl_hz"].values / sp[:, None]
        for d in range(rho.shape[1]):
            a1.plot(sp[up], rho[up, d], "ko", ms=3, mfc="k", label="sweep, run-up" if d == 0 else None)
            a1.plot(sp[~up], rho[~up, d], "ko", ms=3, mfc="none", label="sweep, run-down" if d == 0 else None)
            a2.plot(sp[up], wr[up, d], "ko", ms=3, mfc="k")
            a2.plot(sp[~up], wr[~up, d], "ko", ms=3, mfc="none")
    a1.axhline(1.0, color="k", lw=0.6, ls="--")
    a1.set_ylabel("orbit radius / clearance")
    a1.set_yscale("log")
    a1.legend(fontsize=7, loc="lower right")
    a2.set_ylabel("whirl / spin")
    a2.set_xlabel("drive speed (Hz)")
    a2.legend(fontsize=7, loc="lower left", markerscale=6)
    a1.set_title(f"Steady branches ({ds.attrs.get('case', '')}): solid stable, dotted unstable", fontsize=9)
    fig.tight_layout()
    path = outdir / "branches.png"
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)
    return [path]
