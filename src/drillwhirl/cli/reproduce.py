"""``drillwhirl reproduce [--out DIR] [--quick]``: every table and figure of the study."""
from __future__ import annotations

import click

from ..errors import InputError
from ..report.reproduce import reproduce as run


@click.command("reproduce")
@click.option("--out", default="results", show_default=True, help="Output folder.")
@click.option("--quick", is_flag=True, help="Coarse speed steps: a first look in well under a minute.")
@click.option("--workers", type=int, default=None, help="Worker processes (default 2).")
@click.option("--progress/--no-progress", default=True)
def reproduce(out: str, quick: bool, workers, progress: bool) -> None:
    """Regenerate Table 2, Fig. 3-6, 8-11 and the operating map with a comparison report."""
    if workers is not None and workers < 1:
        raise InputError("--workers", workers, "an integer >= 1")
    res = run(out, quick=quick, workers=workers, progress=progress, log=lambda s: click.echo(s, err=True))
    counts = {}
    for c in res["claims"]:
        counts[c.status] = counts.get(c.status, 0) + 1
    click.echo(f"report: {res['report']} ({', '.join(f'{v} {k}' for k, v in counts.items())}); "
               f"{len(res['figures'])} figures; {res['wall_s']:.0f} s")


COMMANDS = [reproduce]
