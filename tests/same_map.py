"""Comparing two map Datasets cell for cell (shared by the cluster tests)."""
from __future__ import annotations

import xarray as xr


def assert_same_map(a: xr.Dataset, b: xr.Dataset) -> None:
    """Cell for cell the same data; attrs the same but for provenance (wall times, workers)."""
    xr.testing.assert_identical(a.drop_attrs(), b.drop_attrs())
    pa, pb = dict(a.attrs), dict(b.attrs)
    pa.pop("provenance_json")
    pb.pop("provenance_json")
    assert pa == pb
