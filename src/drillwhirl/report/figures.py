"""The report's figures as tasks for the worker processes of ``reproduce``.

Each function reads result files and writes figures (the plotting modules only read
Datasets), so they can run on any worker as soon as their files exist: the figures of a
sweep are drawn while the maps are still computing, and two workers draw twice as fast as
the driver alone (measured: the 41 figures of the full reproduce take ~16 s in one
process).  They return the paths they wrote, as strings (what travels back to the driver).
"""
from __future__ import annotations

from pathlib import Path

from ..netcdf import open_dataset
from ..plots import plot_dataset
from ..plots.map import plot_map_pair

__all__ = ["plot_file", "plot_pair", "plot_sweep"]


def plot_file(path: str, outdir: str) -> list[str]:
    """The figures of the result file ``path`` (a sweep, map or beam Dataset) into ``outdir``."""
    return [str(p) for p in plot_dataset(open_dataset(path), Path(outdir))]


def plot_sweep(summary: dict, outdir: str) -> list[str]:
    """The figures of a finished sweep job (``summary``: what ``run_sweep_job`` returned)."""
    return plot_file(summary["out"], outdir)


def plot_pair(path_a: str, path_b: str, stem: str) -> str:
    """The side-by-side figure of two maps over the same axes (from rest, from backward whirl)."""
    return str(plot_map_pair(open_dataset(path_a), open_dataset(path_b), Path(stem)))
