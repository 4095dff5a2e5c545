"""``drillwhirl`` command-line entry point: a thin shell over the library.

Each command lives in its own module of :mod:`drillwhirl.cli` and is registered here.
Errors a user can cause (:class:`~drillwhirl.errors.DrillwhirlError`) and running out of
memory (:class:`MemoryError`) are printed as one line on stderr with exit status 2 --
never a traceback.
"""
from __future__ import annotations

import sys
import warnings

import click

from ..errors import DrillwhirlError, DrillwhirlWarning
from . import beam, bha, core, plot, predict, reduce, reproduce
from . import map as map_cmd


def _show_warning(message, category, filename, lineno, file=None, line=None):
    if issubclass(category, DrillwhirlWarning):
        click.echo(f"warning: {message}", err=True)
    else:  # other libraries' warnings stay out of the user's way
        pass


class _Group(click.Group):
    def invoke(self, ctx):
        warnings.showwarning = _show_warning
        try:
            return super().invoke(ctx)
        except DrillwhirlError as exc:
            click.echo(f"error: {exc}", err=True)
            ctx.exit(2)
        except MemoryError as exc:    # NumPy's _ArrayMemoryError too: never a traceback
            detail = str(exc).splitlines()[0] if str(exc) else "an allocation failed"
            click.echo(f"error: out of memory ({detail}); use a shorter dwell, a lower sampling rate or a smaller "
                       "grid (the run estimates its memory before it starts)", err=True)
            ctx.exit(2)


@click.group(cls=_Group)
@click.version_option(package_name="drillwhirl")
def main() -> None:
    """Drillstring-borehole whirl: modes, sweeps, spectra, FE string, maps, reproduction."""


for _mod in (core, beam, plot, reduce, map_cmd, predict, reproduce, bha):
    for _cmd in _mod.COMMANDS:
        main.add_command(_cmd)

if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
