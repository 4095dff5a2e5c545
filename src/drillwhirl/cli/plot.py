"""``drillwhirl plot FILE.nc --out DIR``: draw the figures of any result file."""
from __future__ import annotations

from pathlib import Path

import click

from ..netcdf import open_dataset
from ..plots import plot_dataset


@click.command("plot")
@click.argument("file", metavar="FILE.nc")
@click.option("--out", required=True, help="Folder for the figures (PNG).")
def plot(file: str, out: str) -> None:
    """Draw the paper-style figures of a result file (sweep, beam or map)."""
    ds = open_dataset(file)
    paths = plot_dataset(ds, Path(out))
    for p in paths:
        click.echo(str(p))


COMMANDS = [plot]
