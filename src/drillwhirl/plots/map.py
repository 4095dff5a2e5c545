"""Figures of an operating map (they only read the map Dataset).

* ``map_regimes.png``: the regime of every disc over (rotary speed, parameter), and the most
  harmful regime over the discs, with the **safe operating window** (the cells where no
  disc whirls backward) outlined in black; dashed lines: the lateral natural frequencies
  f_n of the chain; dotted: the speed f_1·δ/R at which rolling backward whirl would whirl
  at f_1 (below it a rolling backward orbit cannot press on the wall);
* ``map_quantities.png``: whirl frequency / speed (most backward disc), contact fraction,
  peak wall force and bending severity (largest over the discs), with the same outline.

:func:`plot_map_pair` draws two maps of the same grid from different starts side by side
with the cells where they differ (coexisting states, hysteresis).
"""
from __future__ import annotations

import warnings
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.colors import BoundaryNorm, ListedColormap
from matplotlib.patches import Patch

from ..map.analysis import coexistence
from ..regime.classify import BACKWARD, CODES, DESCRIPTIONS
from ..units import to_si

REGIME_COLOURS = {
    -1: "#bdbdbd",   # undetermined
    0: "#c7e9c0",    # no contact
    1: "#fed976",    # impacts
    2: "#fd8d3c",    # forward rub
    3: "#d7301f",    # backward rolling
    4: "#7f0000",    # backward slipping
    5: "#6a51a3",    # stick-slip
    6: "#9ecae1",    # lying on the low side
}


def _save(fig, path: Path) -> Path:
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)
    return path


def _edges(v: np.ndarray) -> np.ndarray:
    v = np.asarray(v, dtype=float)
    if v.size == 1:
        w = 0.05 * abs(v[0]) if v[0] != 0 else 0.5
        return np.array([v[0] - w, v[0] + w])
    mid = 0.5 * (v[1:] + v[:-1])
    return np.concatenate([[v[0] - (mid[0] - v[0])], mid, [v[-1] + (v[-1] - mid[-1])]])


def _drillers(ds) -> bool:
    """Driller's units (rpm, klbf) for BHA maps; the paper's maps stay in Hz and N."""
    return ds.attrs.get("case_kind") == "bha"


def _speed_axis(ds) -> tuple[float, str]:
    """(scale from Hz, label) of the rotary-speed axis: a display choice (Datasets stay SI)."""
    return (60.0, "rotary speed (rpm)") if _drillers(ds) else (1.0, "rotary speed (Hz)")


def _param_axis(ds):
    p = ds.attrs["parameter"]
    vals = ds[p].values.astype(float)
    units = ds[p].attrs.get("units", "")
    scale, label_units = 1.0, units
    if units == "N" and _drillers(ds):
        scale, label_units = 1.0 / to_si("1 klbf", "N", "klbf"), "klbf"
    elif units == "N" and np.nanmax(np.abs(vals)) >= 1e5:
        scale, label_units = 1e-6, "MN"
    elif units == "N" and np.nanmax(np.abs(vals)) >= 1e2:
        scale, label_units = 1e-3, "kN"
    label = p.replace("_", " ") + ("" if label_units in ("", "1") else f" ({label_units})")
    return p, vals * scale, scale, label


def _regime_cmap():
    cmap = ListedColormap([REGIME_COLOURS[c] for c in CODES])
    norm = BoundaryNorm(np.arange(CODES[0] - 0.5, CODES[-1] + 1.0), cmap.N)
    return cmap, norm


def _outline(ax, xs_e, ys_e, safe: np.ndarray, **kw) -> None:
    """Outline the region of ``safe`` (speed × parameter) cells on the cell edges."""
    kw = {"color": "k", "lw": 2.0, **kw}
    S, P = safe.shape
    for i in range(S):
        for j in range(P):
            if not safe[i, j]:
                continue
            x0, x1, y0, y1 = xs_e[i], xs_e[i + 1], ys_e[j], ys_e[j + 1]
            if i == 0 or not safe[i - 1, j]:
                ax.plot([x0, x0], [y0, y1], **kw)
            if i == S - 1 or not safe[i + 1, j]:
                ax.plot([x1, x1], [y0, y1], **kw)
            if j == 0 or not safe[i, j - 1]:
                ax.plot([x0, x1], [y0, y0], **kw)
            if j == P - 1 or not safe[i, j + 1]:
                ax.plot([x0, x1], [y1, y1], **kw)


def _critical(ax, ds, p, yvals, xscale) -> None:
    """The critical speeds of the critical-speed analysis (BHA maps): one line per mode."""
    if "critical_speed_hz" not in ds or yvals.size < 1:
        return
    c = ds["critical_speed_hz"].transpose(p, "critical_line").values * xscale
    labels = str(ds.attrs.get("critical_line_labels", "")).split("; ")
    y = yvals if yvals.size > 1 else np.array([yvals[0] * 0.95, yvals[0] * 1.05])
    for k in range(c.shape[1]):
        ck = c[:, k] if yvals.size > 1 else np.repeat(c[:, k], 2)
        tors = k < len(labels) and labels[k].startswith("torsional")
        ax.plot(ck, y, color="w", lw=2.2)
        ax.plot(ck, y, color="#6a51a3" if tors else "#08519c", lw=1.1, ls="-." if tors else "-")


def _guides(ax, ds, p, yvals, xs_e, ys_e, xscale: float = 1.0) -> None:
    """Natural-frequency lines f = f_n(parameter), the rolling limit f_1 δ/R and, on BHA
    maps, the critical speeds of the critical-speed analysis."""
    if "lateral_mode_hz" not in ds:
        return
    _critical(ax, ds, p, yvals, xscale)
    if _drillers(ds):              # the chain's own frequencies would hide the critical-speed lines
        ax.set_xlim(xs_e[0], xs_e[-1])
        ax.set_ylim(ys_e[0], ys_e[-1])
        return
    f = ds["lateral_mode_hz"].transpose(p, "mode").values * xscale
    xlo, xhi = xs_e[0], xs_e[-1]
    y = yvals
    if y.size == 1:
        y = np.array([ys_e[0], ys_e[-1]])
        f = np.repeat(f, 2, axis=0)
    for k in range(f.shape[1]):
        fk = f[:, k]
        if np.any((fk >= xlo) & (fk <= xhi)):
            ax.plot(fk, y, "w--", lw=1.0)
            ax.plot(fk, y, "k--", lw=0.5)
    ratio = (ds["clearance_m"] / ds["radius_m"]).transpose(p, "disc").values.max(axis=1)
    if ratio.size != f.shape[0]:
        ratio = np.repeat(ratio, 2)
    lim = f[:, 0] * ratio
    if np.any((lim >= xlo) & (lim <= xhi)):
        ax.plot(lim, y, "k:", lw=1.0)
    if "weight_on_bit_n" in ds and ds["weight_on_bit_n"].dims == (p,) and yvals.size > 1:
        wob = ds["weight_on_bit_n"].values
        if wob.min() < 0 < wob.max():                  # hook load = string weight: bit off bottom above
            order = np.argsort(wob)
            y0 = float(np.interp(0.0, wob[order], yvals[order]))
            ax.axhline(y0, color="k", ls="-.", lw=0.8)
            ax.text(xlo, y0, " WOB = 0", fontsize=6, va="bottom")
    ax.set_xlim(xlo, xhi)
    ax.set_ylim(ys_e[0], ys_e[-1])


def _title(ds) -> str:
    return f"{ds.attrs.get('case', '')}, start {ds.attrs.get('initial', '')}, dwell {ds.attrs.get('dwell_s', 0):g} s"


def _regime_panel(ax, ds, codes, label):
    p, yv, _, ylabel = _param_axis(ds)
    xscale, xlabel = _speed_axis(ds)
    xs = ds["speed"].values * xscale
    xs_e, ys_e = _edges(xs), _edges(yv)
    cmap, norm = _regime_cmap()
    ax.pcolormesh(xs_e, ys_e, codes.T, cmap=cmap, norm=norm)
    _guides(ax, ds, p, yv, xs_e, ys_e, xscale)
    _outline(ax, xs_e, ys_e, ds["safe"].transpose("speed", p).values.astype(bool))
    if "predicted_worst_regime" in ds and "regime" in ds:      # theory beside the simulated cells
        pred_bw = np.isin(ds["predicted_worst_regime"].transpose("speed", p).values, BACKWARD)
        _outline(ax, xs_e, ys_e, pred_bw, color="#00bcd4", lw=1.4, ls="--")
    ax.set_title(label, fontsize=9)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)


def _legend(fig, codes_present, predicted: bool = False, critical: bool = False):
    handles = [Patch(facecolor=REGIME_COLOURS[c], edgecolor="0.4", label=DESCRIPTIONS[c]) for c in CODES
               if c in codes_present]
    handles.append(plt.Line2D([], [], color="k", lw=2, label="safe window (no backward whirl at any disc)"))
    if predicted:
        handles.append(plt.Line2D([], [], color="#00bcd4", lw=1.4, ls="--",
                                  label="backward whirl predicted by theory (drillwhirl predict)"))
    if critical:
        handles.append(plt.Line2D([], [], color="#08519c", lw=1.1, label="critical speed, lateral 1x (critical-speed "
                                  "analysis, stabilisers as supports)"))
        handles.append(plt.Line2D([], [], color="#6a51a3", lw=1.1, ls="-.", label="critical speed, torsional 1x"))
    else:
        handles.append(plt.Line2D([], [], color="k", ls="--", lw=0.8, label="lateral natural frequency f_n"))
        handles.append(plt.Line2D([], [], color="k", ls=":", lw=1.0, label="f_1 δ/R (rolling whirl at f_1)"))
    fig.legend(handles=handles, loc="lower center", ncol=3, fontsize=7, frameon=False, bbox_to_anchor=(0.5, 0.0))


def plot_regimes(ds, path: Path) -> Path:
    p = ds.attrs["parameter"]
    reg = ds["regime"].transpose("speed", p, "disc").values
    nd = reg.shape[2]
    npan = nd + 1
    ncol = min(npan, 3)
    nrow = int(np.ceil(npan / ncol))
    fig, axes = plt.subplots(nrow, ncol, figsize=(4.4 * ncol, 3.4 * nrow + 0.9), squeeze=False)
    names = ds["disc_name"].values if "disc_name" in ds else [f"disc {i + 1}" for i in range(nd)]
    _regime_panel(axes.flat[0], ds, ds["worst_regime"].transpose("speed", p).values, "most harmful regime over the discs")
    for d in range(nd):
        _regime_panel(axes.flat[d + 1], ds, reg[:, :, d], str(names[d]))
    for ax in list(axes.flat)[npan:]:
        ax.set_visible(False)
    _legend(fig, set(np.unique(reg).tolist()) | set(np.unique(ds["worst_regime"].values).tolist()),
            "predicted_worst_regime" in ds, "critical_speed_hz" in ds)
    fig.suptitle(f"Whirl regimes and the safe operating window — {_title(ds)}", y=1.0)
    fig.tight_layout(rect=(0, 0.75 / fig.get_size_inches()[1], 1, 0.97))
    return _save(fig, path)


def plot_quantities(ds, path: Path) -> Path:
    p, yv, _, ylabel = _param_axis(ds)
    xscale, xlabel = _speed_axis(ds)
    xs = ds["speed"].values * xscale
    xs_e, ys_e = _edges(xs), _edges(yv)
    safe = ds["safe"].transpose("speed", p).values.astype(bool)
    sp = ds["speed"].values[:, None, None]
    def largest(name):      # a diverged cell is all-NaN over its discs: NaN, drawn blank
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)
            return np.nanmax(ds[name].transpose("speed", p, "disc").values, axis=2)

    with np.errstate(invalid="ignore", divide="ignore"), warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        ratio = np.nanmin(ds["whirl_hz"].transpose("speed", p, "disc").values / sp, axis=2)
    panels = [
        ("whirl frequency / speed (most backward disc)", ratio, "RdBu", None),
        ("contact fraction (largest over the discs)", largest("contact_fraction"), "viridis", (0, 1)),
        ("peak wall force (N, largest over the discs)", largest("max_normal_force_n"), "magma", None),
        ("bending severity 2πa|f_w − f_s| (m/s, largest)", largest("bending_severity_m_per_s"), "inferno", None),
    ]
    fig, axes = plt.subplots(2, 2, figsize=(10, 7.5), squeeze=False)
    for ax, (label, val, cmap, lim) in zip(axes.flat, panels):
        kw = {}
        if cmap == "RdBu":
            m = np.nanmax(np.abs(val)) if np.isfinite(val).any() else 1.0
            kw = {"vmin": -m, "vmax": m}
        elif lim is not None:
            kw = {"vmin": lim[0], "vmax": lim[1]}
        pc = ax.pcolormesh(xs_e, ys_e, val.T, cmap=cmap, **kw)
        fig.colorbar(pc, ax=ax)
        _guides(ax, ds, p, yv, xs_e, ys_e, xscale)
        _outline(ax, xs_e, ys_e, safe, color="c", lw=1.6)
        ax.set_title(label, fontsize=9)
        ax.set_xlabel(xlabel)
        ax.set_ylabel(ylabel)
    fig.suptitle(f"Map quantities (cyan: safe window) — {_title(ds)}")
    fig.tight_layout()
    return _save(fig, path)


def plot_predicted(ds, outdir: Path) -> list[Path]:
    """The map predicted by theory alone (``map --predict-only``): the most harmful
    predicted regime with the predicted safe window outlined."""
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    p = ds.attrs["parameter"]
    worst = ds["predicted_worst_regime"].transpose("speed", p).values
    fig, ax = plt.subplots(figsize=(6.0, 4.6))
    _regime_panel(ax, ds, worst, "most harmful predicted regime over the discs")
    _legend(fig, set(np.unique(worst).tolist()))
    fig.suptitle(f"Predicted regimes (theory, no simulation) — {ds.attrs.get('case', '')}, start "
                 f"{ds.attrs.get('initial', '')}", y=1.0)
    fig.tight_layout(rect=(0, 0.75 / fig.get_size_inches()[1], 1, 0.97))
    return [_save(fig, outdir / "map_predicted.png")]


def plot_map(ds, outdir: Path) -> list[Path]:
    """Write the figures of a map Dataset into ``outdir``; returns their paths."""
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    return [plot_regimes(ds, outdir / "map_regimes.png"), plot_quantities(ds, outdir / "map_quantities.png")]


def plot_map_pair(a, b, outdir: Path, name: str = "map_hysteresis.png") -> Path:
    """Two maps of one grid from different starts (e.g. quiescent / backward-whirl): the
    most harmful regime of each, and the cells where the second whirls backward and the
    first does not (hysteresis: the two states coexist there)."""
    c = coexistence(a, b)
    p, yv, _, ylabel = _param_axis(a)
    xscale, xlabel = _speed_axis(a)
    xs = a["speed"].values * xscale
    xs_e, ys_e = _edges(xs), _edges(yv)
    fig, axes = plt.subplots(1, 3, figsize=(14, 4.4), squeeze=False)
    for ax, ds in zip(axes[0, :2], (a, b)):
        _regime_panel(ax, ds, ds["worst_regime"].transpose("speed", p).values,
                      f"start {ds.attrs.get('initial')}: most harmful regime")
    ax = axes[0, 2]
    h = c["hysteresis"].transpose("speed", p).values
    ax.pcolormesh(xs_e, ys_e, h.T, cmap=ListedColormap(["#f0f0f0", "#d7301f"]), vmin=0, vmax=1)
    _guides(ax, a, p, yv, xs_e, ys_e, xscale)
    ax.set_title(f"backward whirl only from the {b.attrs.get('initial')} start (coexisting states)", fontsize=9)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    codes = set(np.unique(a["worst_regime"].values).tolist()) | set(np.unique(b["worst_regime"].values).tolist())
    _legend(fig, codes)
    fig.suptitle(f"Hysteresis as two maps — {a.attrs.get('case', '')}, dwell {a.attrs.get('dwell_s', 0):g} s", y=1.02)
    fig.tight_layout(rect=(0, 0.75 / fig.get_size_inches()[1], 1, 1))
    path = Path(outdir) / name
    Path(outdir).mkdir(parents=True, exist_ok=True)
    return _save(fig, path)


__all__ = ["plot_map", "plot_map_pair", "plot_regimes", "plot_quantities"]
