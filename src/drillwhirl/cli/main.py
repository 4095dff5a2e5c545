"""``drillwhirl`` command-line entry point: a thin shell over the library.

Each command lives in its own module of :mod:`drillwhirl.cli` and is registered here.
Errors a user can cause (:class:`~drillwhirl.errors.DrillwhirlError`) are printed as one
line on stderr with exit status 2 -- never a traceback.
"""
from __future__ import annotations

import sys

import click

from ..errors import DrillwhirlError


class _Group(click.Group):
    def invoke(self, ctx):
        try:
            return super().invoke(ctx)
        except DrillwhirlError as exc:
            click.echo(f"error: {exc}", err=True)
            ctx.exit(2)


@click.group(cls=_Group)
@click.version_option(package_name="drillwhirl")
def main() -> None:
    """Drillstring-borehole whirl: modes, sweeps, spectra, FE string, maps, reproduction."""


def _register() -> None:
    from . import beam as _beam
    from . import core as _core
    from . import plot as _plot

    for mod in (_core, _beam, _plot):
        for cmd in getattr(mod, "COMMANDS", ()):
            main.add_command(cmd)
    try:  # later commands register themselves when their modules exist
        from . import later as _later  # noqa: F401
    except ImportError:
        pass


_register()

if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
