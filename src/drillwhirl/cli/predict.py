"""``drillwhirl predict``: regime boundaries of a case from theory, in seconds.

Examples::

    drillwhirl predict paper-two-disc
    drillwhirl predict paper-two-disc --excite-mode 2 --speeds 0.3:1.0:15 --json
    drillwhirl predict paper-drillstring --hook-load 3.5MN --speeds 0.005:0.1:20
    drillwhirl predict paper-two-disc --speeds 0.01:0.4:40 --out branches.nc
"""
from __future__ import annotations

import json
import math

import click
import numpy as np

from ..case import load_case
from ..case.case import EXCITE_MODE, HOOK_LOAD
from ..errors import InputError
from ..netcdf import write_dataset
from ..regime.classify import NAMES
from ..study import case_chain
from ..theory import branches, predict, predicted_regime
from ..units import parse_quantity, parse_range
from .options import case_option, int_option, netcdf_out

__all__ = ["predict_cmd", "COMMANDS"]

JSON_KEYS = ("forward_contact_onset_hz", "backward_whirl_hz", "drop_hz", "kinematic_floor_hz", "method")


def _speeds(text: str | None) -> np.ndarray | None:
    if text is None:
        return None
    start, stop, count = parse_range(text, "speed", "--speeds")
    if not start > 0:
        raise InputError("--speeds", text, "START > 0 Hz (drive speeds)")
    if not stop > start:
        raise InputError("--speeds", text, "STOP greater than START")
    if count < 2:
        raise InputError("--speeds", text, "COUNT >= 2 (the speeds span a range)")
    return np.linspace(start, stop, count)


def _clean(x):
    """JSON-safe copy: numpy scalars to floats, non-finite floats to null."""
    if isinstance(x, dict):
        return {k: _clean(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_clean(v) for v in x]
    if isinstance(x, (np.floating, float)):
        return float(x) if math.isfinite(float(x)) else None
    if isinstance(x, np.integer):
        return int(x)
    return x


def _fmt(v) -> str:
    return "none" if v is None else f"{v:.5g} Hz"


@click.command("predict")
@click.argument("case_name", metavar="CASE")
@case_option("--excite-mode", EXCITE_MODE, help="Tune the unbalance to this lateral mode first.")
@click.option("--speeds", default=None, help="Drive speeds START:STOP:COUNT (Hz or rpm); the range examined "
                                             "and the rows of the regime table (default: 0.001-2 x the highest "
                                             "lateral mode, 21 rows).")
@case_option("--hook-load", HOOK_LOAD, help="Hook load of a string case (N, kN, MN).")
@click.option("--json", "as_json", is_flag=True, help="Print the predictions as JSON.")
@click.option("--out", default=None, help="Write the steady branches (bifurcation diagram) as netCDF (.nc).")
def predict_cmd(case_name, excite_mode, speeds, hook_load, as_json, out) -> None:
    """Predict contact onset, backward-whirl speeds, drop speed and kinematic floors of a
    case from steady-state theory (no time integration)."""
    if as_json and out is not None:
        raise InputError("--out", out, "not together with --json (choose one output)")
    outp = None if out is None else netcdf_out(out, "BRANCHES.nc")
    mode = int_option(excite_mode, "--excite-mode")
    sp = _speeds(speeds)
    h = None if hook_load is None else parse_quantity(hook_load, "force", "--hook-load")
    case = load_case(case_name)
    if h is not None and case.kind != "string":
        raise InputError("--hook-load", hook_load, f"only for drill-string cases ({case.name} is a disc chain)")
    chain, _ = case_chain(case, mode, h)
    res = predict(chain, speeds_hz=sp)
    if as_json:
        click.echo(json.dumps(_clean({k: res[k] for k in JSON_KEYS}), indent=2))
        return
    if outp is not None:
        ds = branches(chain, speeds_hz=sp if sp is not None else res["speed_range_hz"])
        ds.attrs["case"] = case.name
        write_dataset(ds, outp)
        click.echo(f"wrote {outp}: {ds.sizes['branch_point']} branch points on {ds.sizes['branch']} branches "
                   f"({', '.join(str(b) for b in ds['branch'].values)})")
    lo, hi = res["speed_range_hz"]
    click.echo(f"{case.name}: {chain.n} discs, speeds {lo:.4g}-{hi:.4g} Hz")
    for i, v in enumerate(res["forward_contact_onset_hz"]):
        click.echo(f"  forward contact onset, disc {i + 1}: {_fmt(v)}")
    bw = ", ".join(f"{a:.5g}-{b:.5g} Hz" for a, b in res["backward_whirl_hz"]) or "nowhere in the range"
    click.echo(f"  rolling backward whirl exists: {bw}")
    click.echo(f"  run-up jumps into backward whirl at {_fmt(res['jump_hz'])}; run-down drops out at "
               f"{_fmt(res['drop_hz'])}")
    click.echo("  kinematic floor f_n delta/R: " + ", ".join(f"mode {k + 1} {v:.4g} Hz"
                                                           for k, v in enumerate(res["kinematic_floor_hz"])))
    rows = sp if sp is not None else np.linspace(lo, hi, 21)
    q = predicted_regime(chain, rows, "quiescent")["regime"][:, 0]
    b = predicted_regime(chain, rows, "backward-whirl")["regime"][:, 0]
    click.echo("  speed [Hz]  from rest -> regime per disc | started rolling -> regime per disc")
    for f, rq, rb in zip(rows, q, b):
        click.echo(f"  {f:10.5g}  " + " ".join(f"{NAMES[int(c)]:>16s}" for c in rq) + " | "
                   + " ".join(f"{NAMES[int(c)]:>16s}" for c in rb))


COMMANDS = [predict_cmd]
