"""Paper-style figures of a sweep Dataset (they only read the Dataset).

* ``rho_time.png``: ρ/δ against time, one panel per disc, topmost first (Fig. 3/5; Fig. 11
  for the string), shaded by run-up / run-down;
* ``waterfall_up.png`` / ``waterfall_down.png``: contour maps of the averaged one-sided
  spectrum of x, frequency against drive speed (Fig. 4/6);
* ``waterfall_full.png``: the full (signed) spectrum of z = x + i y for run-up and
  run-down, with the lines f = +spin and f = −(R/δ)·spin;
* ``peaks.png``: peak frequency per step and disc against speed (up and down).
"""
from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.colors import LogNorm

from .string import plot_fig11


def _save(fig, path: Path) -> Path:
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)
    return path


def _title(ds) -> str:
    mode = ds.attrs.get("excite_mode")
    t = ds.attrs.get("case", "") or "sweep"
    if mode is not None:
        t += f", mode {mode} excited"
    return t


def plot_rho_time(ds, path: Path) -> Path:
    nd = ds.sizes["disc"]
    fig, axes = plt.subplots(nd, 1, figsize=(9, 1.9 * nd + 0.8), sharex=True, squeeze=False)
    t = ds.time.values
    steps = ds.step_of_time.values if "step_of_time" in ds else None
    direc = ds.direction.values
    for i, ax in enumerate(axes[:, 0]):
        ax.plot(t, ds.rho_over_clearance.values[:, i], lw=0.5, color="tab:blue")
        ax.axhline(1.0, color="k", lw=0.8, ls="--")
        if steps is not None and np.any(direc == "down") and t.size:
            k0 = int(np.flatnonzero(direc == "down")[0])
            tdown = ds.step_start_s.values[k0]
            ax.axvspan(tdown, t[-1], color="0.92", zorder=0)
        ax.set_ylabel(f"ρ/δ {ds.disc_name.values[i]}" if "disc_name" in ds else f"ρ/δ disc {i + 1}")
        ax.set_ylim(0, max(1.2, float(np.nanmax(ds.rho_over_clearance.values[:, i])) * 1.05) if t.size else 1.2)
    axes[-1, 0].set_xlabel("time (s)")
    ax2 = axes[0, 0].twiny()
    ax2.set_xlim(axes[0, 0].get_xlim())
    if ds.sizes["step"]:
        idx = np.linspace(0, ds.sizes["step"] - 1, min(8, ds.sizes["step"])).astype(int)
        ax2.set_xticks(ds.step_start_s.values[idx])
        ax2.set_xticklabels([f"{v:.3g}" for v in ds.speed_hz.values[idx]], fontsize=7)
        ax2.set_xlabel("drive speed (Hz) at step start; grey: run-down", fontsize=8)
    fig.suptitle(f"Radial response / clearance — {_title(ds)}", y=1.0)
    return _save(fig, path)


def _waterfall(ds, direction: str, var: str, freq: str, ax, signed: bool):
    sel = np.flatnonzero(ds.direction.values == direction)
    if sel.size == 0:
        ax.text(0.5, 0.5, f"no {direction} steps", ha="center", transform=ax.transAxes)
        return None
    sp = ds.speed_hz.values[sel]
    f = ds[freq].values
    amp = ds[var].values[sel].max(axis=1)  # envelope over discs
    order = np.argsort(sp)
    sp, amp = sp[order], amp[order]
    vmax = float(np.nanmax(amp))
    vmin = max(vmax * 1e-4, 1e-12)
    if sp.size == 1:
        sp = np.r_[sp, sp + 1e-6]
        amp = np.vstack([amp, amp])
    cs = ax.pcolormesh(f, sp, np.clip(amp, vmin, None), shading="nearest", norm=LogNorm(vmin=vmin, vmax=vmax),
                       cmap="viridis")
    R_over_d = float(np.max(ds.radius_m.values / ds.clearance_m.values)) if "radius_m" in ds else 5.0
    ax.plot(sp, sp, "w--", lw=0.8, label="f = +spin")
    if signed:
        ax.plot(-R_over_d * sp, sp, "r--", lw=0.8, label=f"f = −(R/δ)·spin = −{R_over_d:g}·spin")
    else:
        ax.plot(R_over_d * sp, sp, "r--", lw=0.8, label="|f| = (R/δ)·spin")
    ax.set_ylabel("drive speed (Hz)")
    ax.set_xlabel("response frequency (Hz)" + (" (negative: backward whirl)" if signed else ""))
    ax.legend(loc="upper right", fontsize=7, framealpha=0.6)
    return cs


def plot_waterfall(ds, direction: str, path: Path) -> Path:
    fig, ax = plt.subplots(figsize=(7, 5))
    cs = _waterfall(ds, direction, "spectrum_x", "frequency", ax, signed=False)
    if cs is not None:
        fig.colorbar(cs, ax=ax, label="amplitude of x (m), max over discs")
        sp = ds.speed_hz.values
        fmax = min(float(ds.frequency.values[-1]), 1.3 * 5 * float(sp.max()) + 0.1)
        ax.set_xlim(0, fmax)
    label = "run-up" if direction == "up" else "run-down"
    ax.set_title(f"Averaged waterfall, {label} — {_title(ds)}")
    return _save(fig, path)


def plot_waterfall_full(ds, path: Path) -> Path:
    fig, axes = plt.subplots(1, 2, figsize=(12, 5), sharey=True)
    cs = None
    for ax, d in zip(axes, ("up", "down")):
        c = _waterfall(ds, d, "spectrum_full", "frequency_full", ax, signed=True)
        cs = c or cs
        sp = ds.speed_hz.values
        lim = min(float(np.abs(ds.frequency_full.values).max()), 1.3 * 5 * float(sp.max()) + 0.1)
        ax.set_xlim(-lim, lim)
        ax.set_title(f"full spectrum, {'run-up' if d == 'up' else 'run-down'}")
    if cs is not None:
        fig.colorbar(cs, ax=axes, label="amplitude of z = x + iy (m), max over discs")
    fig.suptitle(f"Full-spectrum waterfall — {_title(ds)}")
    return _save(fig, path)


def plot_peaks(ds, path: Path) -> Path:
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for i in range(ds.sizes["disc"]):
        for d, mk in (("up", "^"), ("down", "v")):
            sel = ds.direction.values == d
            if sel.any():
                ax.plot(ds.speed_hz.values[sel], ds.peak_hz.values[sel, i], mk, ms=3,
                        label=f"{ds.disc_name.values[i]} {d}")
    sp = np.sort(ds.speed_hz.values)
    R_over_d = float(np.max(ds.radius_m.values / ds.clearance_m.values))
    ax.plot(sp, sp, "k:", lw=0.8, label="+spin (forward synchronous)")
    ax.plot(sp, -R_over_d * sp, "r:", lw=0.8, label=f"−{R_over_d:g}·spin (rolling backward whirl)")
    ax.set_xlabel("drive speed (Hz)")
    ax.set_ylabel("full-spectrum peak frequency (Hz)")
    ax.axhline(0, color="0.5", lw=0.5)
    ax.legend(fontsize=7, ncol=2)
    ax.set_title(f"Dominant whirl frequency — {_title(ds)}")
    return _save(fig, path)


def plot_sweep(ds, outdir: Path) -> list[Path]:
    outdir = Path(outdir)
    paths = [plot_rho_time(ds, outdir / "rho_time.png")]
    if "spectrum_x" in ds:
        paths.append(plot_waterfall(ds, "up", outdir / "waterfall_up.png"))
        paths.append(plot_waterfall(ds, "down", outdir / "waterfall_down.png"))
        paths.append(plot_waterfall_full(ds, outdir / "waterfall_full.png"))
    paths.append(plot_peaks(ds, outdir / "peaks.png"))
    if ds.attrs.get("case_kind") == "string":
        paths.append(plot_fig11(ds, outdir / "fig11.png"))
    return paths
