"""The drillers' chart from a critical-speed Dataset (:mod:`drillwhirl.critical.dataset`).

* ``critical_chart.png``: critical rotary speed against weight on bit, one line per mode and
  excitation, the bands to avoid (critical speed ± margin) shaded, the safe region white;
* ``critical_statics.png``: static deflection along the BHA (with the clearance) and the
  wall forces at the lowest, middle and highest weight on bit.
"""
from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import xarray as xr  # noqa: E402

from ..units import KLBF_N  # noqa: E402

__all__ = ["plot_critical", "KLBF_N"]

_COLOURS = {"lateral": ("#1f4e9e", "#3a8fd6", "#7fb8ec", "#0b2a5c"), "axial": ("#2c8c3c",), "torsional": ("#b8860b",)}


def _chart(ds: xr.Dataset, path: Path) -> Path:
    wob = ds["weight_on_bit"].values / KLBF_N
    lo, hi, m = ds.attrs["rpm_min"], ds.attrs["rpm_max"], ds.attrs["margin"]
    fig, ax = plt.subplots(figsize=(8.0, 5.6), constrained_layout=True)
    safe = ds["safe"].values
    rpm = ds["rpm"].values
    if wob.size > 1:
        ax.pcolormesh(wob, rpm, (1 - safe.T).astype(float), cmap=matplotlib.colors.ListedColormap(["white",
                      "#f4c7c3"]), vmin=0, vmax=1, shading="nearest", rasterized=True)
    else:
        for a, b in _runs(rpm, safe[0] == 0):
            ax.axhspan(a, b, color="#f4c7c3")
    seen = set()
    counters: dict[str, int] = {}
    for j in range(ds.sizes["excitation"]):
        kind = str(ds["excitation_kind"].values[j])
        order = int(ds["excitation_order"].values[j])
        k = counters.get(kind, 0)
        counters[kind] = k + 1
        colour = _COLOURS[kind][k % len(_COLOURS[kind])]
        style = "-" if order == 1 else "--"
        label = f"{kind} {order}x ({ds['excitation_source'].values[j]})"
        for i in range(ds.sizes["mode"]):
            y = ds["critical_rpm"].values[:, j, i]
            if not np.any((y >= lo * (1 - m)) & (y <= hi * (1 + m))):
                continue
            lab = label if label not in seen else None
            seen.add(label)
            if wob.size > 1:
                ax.plot(wob, y, style, color=colour, lw=1.3, label=lab)
            else:
                ax.plot(wob, y, "o", color=colour, label=lab)
    ax.set_ylim(lo, hi)
    ax.set_xlabel("weight on bit (klbf)")
    ax.set_ylabel("rotary speed (rpm)")
    top = ax.secondary_xaxis("top", functions=(lambda x: x * KLBF_N / 1e3, lambda x: x * 1e3 / KLBF_N))
    top.set_xlabel("weight on bit (kN)")
    ax.set_title(f"{ds.attrs.get('case', '')}: critical speeds, stabilisers = {ds.attrs['stabilisers']}, "
                 f"shaded: within {m:.0%} of a critical speed", fontsize=9)
    if seen:
        ax.legend(fontsize=7, loc="upper left", framealpha=0.9)
    fig.savefig(path, dpi=130)
    plt.close(fig)
    return path


def _runs(x: np.ndarray, flag: np.ndarray) -> list[tuple[float, float]]:
    out, start = [], None
    for xi, f in zip(x, flag):
        if f and start is None:
            start = xi
        if not f and start is not None:
            out.append((start, xi))
            start = None
    if start is not None:
        out.append((start, x[-1]))
    return out


def _statics(ds: xr.Dataset, path: Path) -> Path:
    z = ds["position_m"].values
    n = ds.sizes["weight_on_bit"]
    pick = sorted({0, n // 2, n - 1})
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(8.0, 6.0), sharex=True, constrained_layout=True)
    gap = ds["clearance_m"].values * 1e3
    a1.fill_between(z, gap, gap.max() * 1.2, color="0.85", step="mid", label="wall (clearance)")
    a1.fill_between(z, -gap, -gap.max() * 1.2, color="0.85", step="mid")
    for i in pick:
        w = ds["weight_on_bit"].values[i] / KLBF_N
        a1.plot(z, ds["lateral_deflection_m"].values[i] * 1e3, lw=1.2, label=f"WOB {w:.1f} klbf")
        f = ds["contact_force_n"].values[i]
        on = f != 0
        a2.plot(z[on], f[on] / 1e3, "o", ms=3, label=f"WOB {w:.1f} klbf")
    a1.set_ylabel("deflection (mm, + low side)")
    a1.legend(fontsize=7)
    a2.axhline(0, color="0.5", lw=0.8)
    a2.set_ylabel("wall / support force (kN, + low side)")
    a2.set_xlabel("height above the bit (m)")
    a1.set_title(f"{ds.attrs.get('case', '')}: static state, inclination {ds.attrs['inclination_deg']:g} deg",
                 fontsize=9)
    fig.savefig(path, dpi=130)
    plt.close(fig)
    return path


def plot_critical(ds: xr.Dataset, outdir: Path) -> list[Path]:
    """Write the drillers' chart and the statics figure; return their paths."""
    outdir = Path(outdir)
    return [_chart(ds, outdir / "critical_chart.png"), _statics(ds, outdir / "critical_statics.png")]
