"""Figures.  Plotting only reads Datasets; it computes no physics."""
from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")

from ..errors import InputError  # noqa: E402


def plot_dataset(ds, outdir: Path) -> list[Path]:
    """Dispatch on ``ds.attrs['drillwhirl_kind']`` and return the written PNG paths."""
    kind = ds.attrs.get("drillwhirl_kind")
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    if kind == "sweep":
        from .sweep import plot_sweep

        return plot_sweep(ds, outdir)
    if kind == "beam":
        from .beam import plot_beam

        return plot_beam(ds, outdir)
    if kind == "map":
        from .map import plot_map

        return plot_map(ds, outdir)
    raise InputError("FILE", kind, "a drillwhirl result (drillwhirl_kind = sweep, beam or map)")
