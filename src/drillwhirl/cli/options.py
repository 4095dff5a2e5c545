"""Option parsing shared by the commands: one message per mistake, naming the option."""
from __future__ import annotations

from pathlib import Path

import click

from ..errors import InputError
from ..schema import Option


def int_option(text: str | None, field: str, minimum: int = 1) -> int | None:
    """``text`` as an integer >= ``minimum`` (None stays None)."""
    if text is None:
        return None
    try:
        n = int(str(text).strip())
    except ValueError:
        raise InputError(field, text, f"an integer >= {minimum}") from None
    if n < minimum:
        raise InputError(field, text, f"an integer >= {minimum}")
    return n


def netcdf_out(out: str, example: str = "FILE.nc") -> Path:
    """The ``--out`` path of a result file: not a directory, ending in .nc."""
    p = Path(out)
    if p.exists() and p.is_dir():
        raise InputError("--out", out, f"a file path ({example}), not a directory")
    if p.suffix not in (".nc", ".nc4"):
        raise InputError("--out", out, "a netCDF file name ending in .nc")
    return p


class CaseOption(click.Option):
    """A command-line option that overrides a case option: it carries the declaration
    (``.declared``), takes its help text from the option's doc and unit, and its choices
    from the option's own list.  Its default is None: the case's value applies."""

    def __init__(self, *args, declared: Option, **kw):
        self.declared = declared
        unit = f" [{declared.units}]" if declared.units not in ("", "1") else ""
        kw.setdefault("help", f"{declared.doc[:1].upper()}{declared.doc[1:]}{unit}; default: the case's "
                              f"{declared.file_key}.")
        super().__init__(*args, **kw)


def case_option(flag: str, declared: Option, *, choice: bool = False, **kw):
    """``click.option(flag, ...)`` for the case option ``declared`` (see :class:`CaseOption`);
    ``choice=True`` lets click check the value against the declared choices."""
    if choice:
        kw["type"] = click.Choice(declared.choices)
    return click.option(flag, cls=CaseOption, declared=declared, default=None, **kw)
