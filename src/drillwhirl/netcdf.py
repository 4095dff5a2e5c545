"""Result files: every Dataset drillwhirl writes goes through here (netCDF4, atomic).

A file is written under a temporary name in its folder, flushed to disk and renamed into
place, so a reader sees the old file or the complete new one, never a half-written file.
"""
from __future__ import annotations

import os
from pathlib import Path

import xarray as xr

from .errors import InputError

__all__ = ["write_dataset", "open_dataset"]


def write_dataset(ds: xr.Dataset, path: str | os.PathLike) -> Path:
    """Write ``ds`` to netCDF at ``path`` atomically (never a half-written file); the
    folder is created if needed."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}")
    try:
        ds.to_netcdf(tmp, engine="netcdf4")
        with open(tmp, "rb+") as fh:
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()
    return path


def open_dataset(path: str | os.PathLike, kind: str | None = None) -> xr.Dataset:
    """Open a drillwhirl result file fully into memory (the file is closed afterwards).

    ``kind`` (``sweep``, ``map``, ``beam``, ...) checks the file's ``drillwhirl_kind``.
    """
    p = Path(path)
    if not p.is_file():
        raise InputError("FILE", str(path), "an existing drillwhirl result file (.nc)")
    try:
        with xr.open_dataset(p, engine="netcdf4") as ds:
            out = ds.load()
    except (OSError, ValueError) as exc:
        raise InputError("FILE", str(path), f"a readable netCDF file ({exc})") from None
    if kind is not None and out.attrs.get("drillwhirl_kind") != kind:
        raise InputError("dataset", str(path), f"a drillwhirl {kind} dataset (drillwhirl_kind = {kind!r})")
    return out
