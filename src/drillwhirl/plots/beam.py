"""Figures 8--10 of the paper from a beam dataset (:mod:`drillwhirl.beam.dataset`).

* ``beam_frequencies.png`` (Fig. 8): first five bending frequencies against hook load;
* ``beam_axial_force.png`` (Fig. 9): axial force along the string for several hook loads;
* ``beam_mode1.png`` (Fig. 10): first mode shape for several hook loads.
"""
from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import xarray as xr  # noqa: E402

__all__ = ["plot_beam", "pick_hook_loads"]


def pick_hook_loads(h: np.ndarray, n: int = 5, minimum: float | None = None) -> np.ndarray:
    """Indices of up to ``n`` hook loads spread evenly over ``h`` (those >= ``minimum``
    if at least two such exist)."""
    idx = np.arange(h.size)
    if minimum is not None and np.isfinite(minimum):
        ok = idx[h >= minimum]
        if ok.size >= 2:
            idx = ok
    if idx.size <= n:
        return idx
    return idx[np.unique(np.round(np.linspace(0, idx.size - 1, n)).astype(int))]


def _section_lines(ax, ds: xr.Dataset, horizontal: bool = True) -> None:
    tops = np.atleast_1d(ds.attrs.get("section_top_m", []))[1:]
    for z in tops:
        (ax.axhline if horizontal else ax.axvline)(z, color="0.6", lw=0.8, ls=":")


def plot_beam(ds: xr.Dataset, outdir: Path) -> list[Path]:
    """Draw Figs. 8, 9 and 10 into ``outdir`` (created if needed); return the PNG paths."""
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    h = np.asarray(ds["hook_load"].values, dtype=float)
    hmn = h * 1e-6
    hmin = float(ds["min_hook_load_n"]) if "min_hook_load_n" in ds else float("nan")
    z = np.asarray(ds["z_m"].values)
    title = str(ds.attrs.get("case", "")) or "drill string"
    geo = ds.attrs.get("geometric_stiffness", "")
    nel = ds.attrs.get("n_elements", "")
    sub = f"{title}: {nel} elements, {geo} geometric stiffness"
    paths = []

    # Fig. 8 -- frequencies against hook load
    fig, ax = plt.subplots(figsize=(7, 4.8), constrained_layout=True)
    f = np.asarray(ds["frequency_hz"].values)
    nm = min(5, f.shape[1])
    for k in range(nm):
        fk = np.where(f[:, k] >= 0, f[:, k], np.nan)
        hk = hmn
        if k == 0 and np.isfinite(hmin) and h.min() <= hmin <= h.max():
            # the exact point where the first frequency reaches zero
            j = int(np.searchsorted(h, hmin))
            hk, fk = np.insert(hmn, j, hmin * 1e-6), np.insert(fk, j, 0.0)
        ax.plot(hk, fk, marker="o" if h.size < 25 else None, ms=3, label=f"mode {k + 1}")
    if np.isfinite(hmin):
        ax.axvline(hmin * 1e-6, color="k", ls="--", lw=1,
                   label=f"minimum hook load {hmin * 1e-6:.3f} MN")
        if hmin > h.min():
            ax.axvspan(h.min() * 1e-6, min(hmin, h.max()) * 1e-6, color="0.9", zorder=0,
                       label="buckled: omega_1^2 < 0 (negative modes not drawn)")
    w = float(ds["weight_n"])
    if h.min() <= w <= h.max():
        ax.axvline(w * 1e-6, color="tab:gray", ls=":", lw=1,
                   label=f"string weight {w * 1e-6:.3f} MN")
    ax.set_xlabel("hook load H (MN)")
    ax.set_ylabel("bending natural frequency (Hz)")
    ax.set_ylim(bottom=0)
    ax.set_title(f"First {nm} bending frequencies vs hook load (Fig. 8)\n{sub}", fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="upper left")
    p = outdir / "beam_frequencies.png"
    fig.savefig(p, dpi=120)
    plt.close(fig)
    paths.append(p)

    # Fig. 9 -- axial force along the string
    sel = pick_hook_loads(h, 5)
    fig, ax = plt.subplots(figsize=(6, 6), constrained_layout=True)
    nforce = np.asarray(ds["axial_force_n"].values)
    for i in sel:
        ax.plot(nforce[i] * 1e-6, z, label=f"H = {hmn[i]:.3f} MN")
    ax.axvline(0.0, color="k", lw=1)
    _section_lines(ax, ds)
    ax.invert_yaxis()
    ax.set_xlabel("axial force N (MN), tension > 0")
    ax.set_ylabel("depth z (m)")
    ax.set_title(f"Axial force along the string (Fig. 9)\n{sub}", fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    p = outdir / "beam_axial_force.png"
    fig.savefig(p, dpi=120)
    plt.close(fig)
    paths.append(p)

    # Fig. 10 -- first mode shape
    sel = pick_hook_loads(h, 5, minimum=hmin)
    fig, ax = plt.subplots(figsize=(6, 6), constrained_layout=True)
    shape = np.asarray(ds["mode_shape"].sel(mode=1).values)
    for i in sel:
        tag = "" if f[i, 0] >= 0 else " (buckled)"
        ax.plot(shape[i], z, label=f"H = {hmn[i]:.3f} MN, f1 = {f[i, 0]:.4f} Hz{tag}")
    ax.axvline(0.0, color="k", lw=0.8)
    _section_lines(ax, ds)
    ax.invert_yaxis()
    ax.set_xlabel("first mode lateral deflection w / max|w| (-)")
    ax.set_ylabel("depth z (m)")
    ax.set_title(f"First (buckling) mode shape vs hook load (Fig. 10)\n{sub}", fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    p = outdir / "beam_mode1.png"
    fig.savefig(p, dpi=120)
    plt.close(fig)
    paths.append(p)
    return paths
