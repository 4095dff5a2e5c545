"""``drillwhirl plot FILE.nc --out DIR``: draw the figures of any result file."""
from __future__ import annotations

from pathlib import Path

import click

from ..errors import InputError
from ..netcdf import open_dataset
from ..plots import plot_dataset


@click.command("plot")
@click.argument("file", metavar="FILE.nc")
@click.option("--out", required=True, help="Folder for the figures (PNG).")
@click.option("--with", "over", default=None, metavar="SWEEP.nc",
              help="A sweep whose points are drawn on a branches diagram (drillwhirl predict --out).")
def plot(file: str, out: str, over: str | None) -> None:
    """Draw the figures of a result file (sweep, beam, map, predicted map, branches)."""
    ds = open_dataset(file)
    if over is not None and ds.attrs.get("drillwhirl_kind") != "branches":
        raise InputError("--with", over, "only for a branches file (drillwhirl predict ... --out)")
    paths = plot_dataset(ds, Path(out), None if over is None else open_dataset(over, "sweep"))
    for p in paths:
        click.echo(str(p))


COMMANDS = [plot]
