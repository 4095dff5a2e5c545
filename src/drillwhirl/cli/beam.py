"""``drillwhirl beam``: bending frequencies of the finite-element string under hook load.

Examples::

    drillwhirl beam paper-drillstring --hook-load 3.5MN --json
    drillwhirl beam paper-drillstring --hook-loads 1.5MN:4MN:51 --out beam.nc
"""
from __future__ import annotations

import json
import math
from pathlib import Path

import click
import numpy as np

from ..beam import GEOMETRIC_CHOICES, beam_dataset, with_elements
from ..case import load_string
from ..errors import DrillwhirlError, InputError
from ..netcdf import write_dataset
from ..units import parse_quantity, parse_range
from .options import int_option

__all__ = ["beam", "COMMANDS"]


def _num(x: float) -> float | None:
    x = float(x)
    return None if not math.isfinite(x) else x


def _run(case, hook_load, hook_loads, modes, geometric, elements, out, as_json) -> None:
    if (hook_load is None) == (hook_loads is None):
        raise InputError("--hook-load", hook_load if hook_load is not None else hook_loads,
                         "give exactly one of --hook-load NEWTONS (e.g. 3.5MN) or "
                         "--hook-loads START:STOP:COUNT (e.g. 1.5MN:4MN:51)")
    if hook_load is not None:
        h = np.array([parse_quantity(hook_load, "force", "--hook-load")])
    else:
        a, b, n = parse_range(hook_loads, "force", "--hook-loads")
        h = np.linspace(a, b, n)
    n_modes = int_option(modes, "--modes", 1)
    n_el = int_option(elements, "--elements", 1)
    if geometric not in GEOMETRIC_CHOICES:
        raise InputError("--geometric", geometric, f"one of {', '.join(GEOMETRIC_CHOICES)}")
    if out is not None and not Path(out).parent.is_dir():
        raise InputError("--out", str(out), "a file in an existing directory")
    string = load_string(case)
    if n_el is not None:
        string = with_elements(string, n_el, "--elements")
    try:
        ds = beam_dataset(string, h, n_modes, geometric=geometric, case=str(case))
    except InputError as exc:
        if exc.field == "n_modes":
            raise InputError("--modes", n_modes, exc.allowed) from None
        raise
    if out is not None:
        write_dataset(ds, out)

    force = ds["axial_force_n"].values
    npt = ds["neutral_point_m"].values
    freq = ds["frequency_hz"].values
    single = h.size == 1
    info = {
        "case": str(case),
        "geometric_stiffness": geometric,
        "n_elements": int(ds.attrs["n_elements"]),
        "weight_n": float(ds["weight_n"]),
        "min_hook_load_n": _num(ds["min_hook_load_n"]),
    }
    if single:
        info.update(
            hook_load_n=float(h[0]),
            frequencies_hz=[float(f) for f in freq[0]],
            neutral_point_m=_num(npt[0]),
            axial_force_top_n=float(force[0, 0]),
            axial_force_bottom_n=float(force[0, -1]),
            weight_on_bit_n=float(ds["weight_on_bit_n"].values[0]),
        )
    else:
        info.update(
            hook_load_n=[float(x) for x in h],
            frequencies_hz=[[float(f) for f in row] for row in freq],
            neutral_point_m=[_num(x) for x in npt],
            axial_force_top_n=[float(x) for x in force[:, 0]],
            axial_force_bottom_n=[float(x) for x in force[:, -1]],
            weight_on_bit_n=[float(x) for x in ds["weight_on_bit_n"].values],
        )
    if out is not None:
        info["out"] = str(out)
    if as_json:
        click.echo(json.dumps(info, indent=2))
        return
    mn = 1e-6
    hmin = info["min_hook_load_n"]
    click.echo(f"case {case}: {string.length_m:g} m, {info['n_elements']} elements, "
               f"{geometric} geometric stiffness, top {string.top}, bottom {string.bottom}")
    click.echo(f"string weight        {info['weight_n'] * mn:10.4f} MN")
    click.echo(f"minimum hook load    {hmin * mn if hmin is not None else float('nan'):10.4f} MN"
               "  (first frequency = 0)")
    head = "  hook load MN   N top MN  N bit MN  WOB MN  neutral m  " + "  ".join(
        f"f{k + 1} Hz".rjust(8) for k in range(freq.shape[1]))
    click.echo(head)
    for i in range(h.size):
        np_txt = "     none" if not np.isfinite(npt[i]) else f"{npt[i]:9.2f}"
        fs = "  ".join(f"{f:8.4f}" for f in freq[i])
        click.echo(f"  {h[i] * mn:12.4f} {force[i, 0] * mn:10.4f} {force[i, -1] * mn:9.4f} "
                   f"{(-force[i, -1]) * mn:7.4f}  {np_txt}  {fs}")
    if np.any(freq[:, 0] < 0):
        click.echo("negative frequency: omega^2 < 0, the string is buckled at that hook load")
    if out is not None:
        click.echo(f"wrote {out}")


@click.command("beam")
@click.argument("case")
@click.option("--hook-load", "hook_load", default=None, metavar="FORCE",
              help="Hook load at the top, N or with a unit: 3.5MN, 800kN.")
@click.option("--hook-loads", "hook_loads", default=None, metavar="START:STOP:COUNT",
              help="A range of hook loads, endpoints included, e.g. 1.5MN:4MN:51.")
@click.option("--modes", default="5", show_default=True, metavar="N",
              help="Number of bending modes.")
@click.option("--geometric", default="exact", show_default=True, metavar="exact|averaged",
              help="Geometric stiffness: consistent for the linear axial force in each "
                   "element (exact), or the paper's Eq. 18 with the averaged nodal force.")
@click.option("--elements", default=None, metavar="N",
              help="Override the total number of elements (shared over sections by length).")
@click.option("--out", default=None, type=click.Path(dir_okay=False, path_type=Path),
              help="Write the results as a netCDF dataset (atomically).")
@click.option("--json", "as_json", is_flag=True, help="Print a JSON object.")
@click.pass_context
def beam(ctx, case, hook_load, hook_loads, modes, geometric, elements, out, as_json):
    """Bending frequencies, axial force and minimum hook load of the FE drill string.

    CASE is a preset name (paper-drillstring) or a path to a TOML file with a [string]
    table.
    """
    try:
        _run(case, hook_load, hook_loads, modes, geometric, elements, out, as_json)
    except DrillwhirlError as exc:
        click.echo(f"error: {exc}", err=True)
        ctx.exit(2)


COMMANDS = [beam]
