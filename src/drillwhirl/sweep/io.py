"""Atomic result files: written under a temporary name, then renamed into place."""
from __future__ import annotations

import os
from pathlib import Path

import xarray as xr


def write_dataset(ds: xr.Dataset, path: str | os.PathLike) -> Path:
    """Write ``ds`` to netCDF at ``path`` atomically (never a half-written file)."""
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


def open_dataset(path: str | os.PathLike) -> xr.Dataset:
    """Open a drillwhirl result file fully into memory."""
    from ..errors import InputError

    p = Path(path)
    if not p.is_file():
        raise InputError("FILE", str(path), "an existing drillwhirl result file (.nc)")
    try:
        with xr.open_dataset(p, engine="netcdf4") as ds:
            return ds.load()
    except (OSError, ValueError) as exc:
        raise InputError("FILE", str(path), f"a readable netCDF file ({exc})") from None
