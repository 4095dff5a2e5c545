"""Figures.  Plotting only reads Datasets; it computes no physics."""
from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")

from ..errors import InputError  # noqa: E402
from .beam import plot_beam  # noqa: E402
from .branches import plot_branches  # noqa: E402
from .critical import plot_critical  # noqa: E402
from .map import plot_map, plot_map_pair, plot_predicted  # noqa: E402
from .sweep import plot_sweep  # noqa: E402

__all__ = ["plot_beam", "plot_branches", "plot_critical", "plot_dataset", "plot_map", "plot_map_pair", "plot_predicted",
           "plot_sweep"]


def plot_dataset(ds, outdir: Path, over=None) -> list[Path]:
    """Dispatch on ``ds.attrs['drillwhirl_kind']`` and return the written PNG paths.
    ``over``: a sweep Dataset whose points are drawn on a branches diagram."""
    kind = ds.attrs.get("drillwhirl_kind")
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    if kind == "sweep":
        return plot_sweep(ds, outdir)
    if kind == "beam":
        return plot_beam(ds, outdir)
    if kind == "map":
        return plot_map(ds, outdir)
    if kind == "predicted_map":
        return plot_predicted(ds, outdir)
    if kind == "branches":
        return plot_branches(ds, outdir, sweep=over)
    if kind == "critical":
        return plot_critical(ds, outdir)
    raise InputError("FILE", kind, "a drillwhirl result (drillwhirl_kind = sweep, beam, map, predicted_map, branches "
                     "or critical)")
