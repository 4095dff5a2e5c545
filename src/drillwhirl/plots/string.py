"""Fig. 11 of the reference study for a string sweep: ρ_i/δ_i against time, topmost first.

Only reads the sweep Dataset (with the string outputs of
:func:`drillwhirl.reduce.outputs.add_string_outputs` when present): one panel per
stabiliser, the wall at ρ/δ = 1, alternate speed steps shaded, the drive speed of each
step on the top axis, and the first contact of each stabiliser marked with its order.
"""
from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

__all__ = ["plot_fig11"]


def plot_fig11(ds, path: Path) -> Path:
    """Write the Fig. 11 analogue of a string sweep to ``path`` (PNG) and return it."""
    nd = ds.sizes["disc"]
    t = ds.time.values
    rho = ds.rho_over_clearance.values.reshape(-1, nd)
    starts = ds.step_start_s.values
    ends = starts + ds.dwell_s.values
    names = ds.disc_name.values if "disc_name" in ds else [f"disc {i + 1}" for i in range(nd)]
    height = 1.35 * nd + 1.2
    fig, axes = plt.subplots(nd, 1, figsize=(9, height), sharex=True, squeeze=False)
    fig.subplots_adjust(top=1.0 - 0.95 / height, hspace=0.3)
    top = max(1.15, float(np.nanmax(rho)) * 1.05) if rho.size else 1.15
    for i, ax in enumerate(axes[:, 0]):
        for k in range(0, starts.size, 2):
            ax.axvspan(starts[k], ends[k], color="0.94", zorder=0, lw=0)
        ax.plot(t, rho[:, i], lw=0.5, color="tab:blue")
        ax.axhline(1.0, color="k", lw=0.8, ls="--")
        ax.set_ylim(0, top)
        ax.set_ylabel(f"ρ{i + 1}/δ{i + 1}", rotation=0, ha="right", va="center")
        ax.text(0.005, 0.9, str(names[i]), transform=ax.transAxes, fontsize=7, va="top")
        if "contact_onset_time_s" in ds:
            to = float(ds.contact_onset_time_s.values[i])
            if np.isfinite(to):
                ax.axvline(to, color="tab:red", lw=0.8)
                ax.text(to, top * 0.97, f" #{int(ds.contact_order.values[i])}  {float(ds.contact_onset_speed_hz.values[i]):.3g} Hz",
                        color="tab:red", fontsize=7, va="top")
    axes[-1, 0].set_xlabel("time (s)")
    if starts.size:
        ax2 = axes[0, 0].twiny()
        ax2.set_xlim(axes[0, 0].get_xlim())
        ax2.set_xticks(0.5 * (starts + ends))
        ax2.set_xticklabels([f"{v:.3g}" for v in ds.speed_hz.values], fontsize=7)
        ax2.set_xlabel("drive speed (Hz) of each step", fontsize=8)
    mode = ds.attrs.get("excite_mode")
    hook = ds.attrs.get("hook_load_n")
    title = ds.attrs.get("case", "") or "string sweep"
    if mode is not None:
        title += f", mode {mode} excited"
    if hook is not None:
        title += f", hook load {float(hook) / 1e6:.3g} MN"
    fig.suptitle(f"Radial response / clearance, topmost stabiliser first — {title}", y=1.0, fontsize=10)
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)
    return Path(path)
