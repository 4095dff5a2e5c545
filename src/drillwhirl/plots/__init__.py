"""Figures.  Plotting only reads Datasets; it computes no physics."""
from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")

from ..errors import InputError  # noqa: E402
from .beam import plot_beam  # noqa: E402
from .critical import plot_critical  # noqa: E402
from .map import plot_map, plot_map_pair  # noqa: E402
from .sweep import plot_sweep  # noqa: E402

__all__ = ["plot_beam", "plot_critical", "plot_dataset", "plot_map", "plot_map_pair", "plot_sweep"]


def plot_dataset(ds, outdir: Path) -> list[Path]:
    """Dispatch on ``ds.attrs['drillwhirl_kind']`` and return the written PNG paths."""
    kind = ds.attrs.get("drillwhirl_kind")
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    if kind == "sweep":
        return plot_sweep(ds, outdir)
    if kind == "beam":
        return plot_beam(ds, outdir)
    if kind == "map":
        return plot_map(ds, outdir)
    if kind == "critical":
        return plot_critical(ds, outdir)
    raise InputError("FILE", kind, "a drillwhirl result (drillwhirl_kind = sweep, beam, map or critical)")
