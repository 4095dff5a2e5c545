"""Option parsing shared by the commands: one message per mistake, naming the option."""
from __future__ import annotations

from pathlib import Path

from ..errors import InputError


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
