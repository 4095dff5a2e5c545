"""``drillwhirl map``: the driller's operating map (rotary speed × hook load or a case
parameter), one constant-speed run per cell, on Dask worker processes."""
from __future__ import annotations


import json
import logging

import click
import numpy as np

from ..case import load_case
from ..errors import InputError
from ..map.analysis import backward_speed_range
from ..map.params import PARAMETERS, parse_param_option, parse_speeds, parse_time, parse_values
from ..map.predicted import predicted_map
from ..map.run import cells_path, run_map
from ..map.spec import MapSpec
from ..map.spec import INITIAL_DEFAULT
from ..case.case import EXCITE_MODE, HOOK_LOAD
from ..integrate.solver import SolverOptions
from ..reduce.settings import StabiliserSettings
from ..schema import choices, get_option
from ..sweep.options import RunOptions
from ..netcdf import write_dataset
from ..regime.classify import BACKWARD
from ..units import parse_quantity
from .options import CaseOption, case_option, int_option, netcdf_out


@click.command("map")
@click.argument("case_name", metavar="CASE")
@click.option("--speeds", required=True, help="Rotary speeds START:STOP:COUNT (Hz or rpm, e.g. 0.05:0.3:26, 1rpm:3rpm:5).")
@click.option("--hook-loads", default=None, help="Hook loads START:STOP:COUNT of a string case (N, kN, MN, e.g. 2MN:3.5MN:20).")
@click.option("--weights-on-bit", default=None, help="Weights on bit START:STOP:COUNT of a BHA case (N, kN, lbf, klbf, "
                                                     "e.g. 5klbf:45klbf:9): statics and reduction per value.")
@click.option("--param", default=None, help="NAME=START:STOP:COUNT (SI, or with units; inclination in degrees, "
                                            "e.g. inclination=0:60:7), NAME one of: "
                                            + ", ".join(k for k in PARAMETERS if k not in ("hook_load",
                                                                                          "weight_on_bit")) + ".")
@click.option("--dwell", default=None, help="Simulated time per cell (s); default max(1000 s, 20/lowest speed).")
@click.option("--initial", cls=CaseOption, declared=get_option(RunOptions, "initial"), default=INITIAL_DEFAULT,
              show_default=True,
              help="Start of every cell: " + " or ".join(choices(RunOptions, "initial")) + ".")
@click.option("--workers", default=None, help="Worker processes of the local Dask cluster (default: one per core).")
@click.option("--scheduler", default=None, help="Address of a running Dask scheduler (e.g. tcp://host:8786).")
@click.option("--serial", is_flag=True, help="Run the cells one after another in this process (no Dask).")
@case_option("--hook-load", HOOK_LOAD, help="Hook load of a string case for a --param map (N, kN, MN).")
@case_option("--stabilisers", get_option(StabiliserSettings, "count"),
             help="Number of stabilisers of a string case (default 5).")
@case_option("--excite-mode", EXCITE_MODE, help="Tune the unbalance to this lateral mode.")
@case_option("--dt", get_option(SolverOptions, "dt"), help="Time step of rk4 (s); default: auto per cell.")
@click.option("--predict-only", is_flag=True, help="Only the regimes predicted by theory (no simulation): "
                                                     "a preview of 10^4 cells in seconds.")
@click.option("--progress/--no-progress", default=True, help="Show a progress bar counting cells.")
@click.option("--out", required=True, help="Map file (netCDF, .nc); finished cells are kept in OUT.cells/.")
def map_cmd(case_name, speeds, hook_loads, weights_on_bit, param, dwell, initial, workers, scheduler, serial, hook_load, stabilisers,
            excite_mode, dt, predict_only, progress, out) -> None:
    """Compute a regime map over rotary speed × hook load (string cases) or × a case
    parameter, resuming from OUT.cells/ if it was interrupted."""
    outp = netcdf_out(out, "MAP.nc")
    given = [x for x in (hook_loads, weights_on_bit, param) if x is not None]
    if len(given) != 1:
        raise InputError("--hook-loads/--weights-on-bit/--param", " ".join(given) or None,
                         "exactly one of --hook-loads START:STOP:COUNT, --weights-on-bit START:STOP:COUNT or "
                         "--param NAME=START:STOP:COUNT")
    sp = parse_speeds(speeds, "--speeds")
    if hook_loads is not None:
        p = PARAMETERS["hook_load"]
        values = parse_values(p, hook_loads, "--hook-loads")
    elif weights_on_bit is not None:
        p = PARAMETERS["weight_on_bit"]
        values = parse_values(p, weights_on_bit, "--weights-on-bit")
    else:
        p, values = parse_param_option(param, "--param")
        if p.name in ("hook_load", "weight_on_bit"):
            raise InputError("--param", param, f"use --{p.name.replace('_', '-')}s for {p.name.replace('_', ' ')}s")
    if initial not in choices(RunOptions, "initial"):
        raise InputError("--initial", initial, f"one of {', '.join(choices(RunOptions, 'initial'))}")
    n_workers = int_option(workers, "--workers")
    if serial and (n_workers is not None or scheduler):
        raise InputError("--serial", True, "not together with --workers or --scheduler")
    if n_workers is not None and scheduler:
        raise InputError("--workers", workers, "not together with --scheduler (the cluster has its own workers)")
    dwell_s = None if dwell is None else parse_time(dwell, "--dwell")
    hook = None if hook_load is None else parse_quantity(hook_load, "force", "--hook-load")
    if hook is not None and p.name == "hook_load":
        raise InputError("--hook-load", hook_load, "only with --param (the map already varies the hook load)")
    dt_s = None if dt is None else parse_time(dt, "--dt")
    n_stab = int_option(stabilisers, "--stabilisers")
    mode = int_option(excite_mode, "--excite-mode")
    case = load_case(case_name)
    spec = MapSpec(case=case, speeds_hz=tuple(float(v) for v in sp), parameter=p.name,
                   values=tuple(float(v) for v in values), dwell_s=dwell_s, initial=initial, hook_load_n=hook,
                   stabilisers=n_stab, excite_mode=mode, run={"dt_s": dt_s})
    if predict_only:
        if serial or n_workers is not None or scheduler:
            raise InputError("--predict-only", True, "alone: the prediction runs in this process in seconds")
        ds = predicted_map(spec)
        write_dataset(ds, outp)
        worst = ds["predicted_worst_regime"].values
        n_bw = int(np.isin(worst, BACKWARD).sum())
        click.echo(f"wrote {outp}: {sp.size} speeds x {values.size} {p.name} = {worst.size} predicted cells "
                   f"({ds.attrs['method']}); {worst.size - n_bw} safe, {n_bw} with backward whirl")
        return
    logging.getLogger("distributed").setLevel(logging.ERROR)    # the in-process scheduler's INFO lines
    cells = cells_path(outp)
    ds = run_map(spec, cells, serial=serial, workers=n_workers, scheduler=scheduler, progress=progress,
                 log=lambda line: click.echo(line, err=True))
    write_dataset(ds, outp)
    prov = json.loads(ds.attrs["provenance_json"])
    n_safe = int(ds["safe"].values.sum())
    click.echo(f"wrote {outp}: {sp.size} speeds x {values.size} {p.name} = {ds.attrs['n_cells']} cells "
               f"({prov['computed']} computed, {prov['reused']} reused, {prov.get('workers', 1)} worker(s)); "
               f"{n_safe} safe cells; cells kept in {cells}")
    if "prediction_agree_fraction" in ds.attrs:
        click.echo(f"theory agrees with the simulated regime in {ds.attrs['prediction_agree_fraction']:.0%} of the "
                   f"cells")
    rng = backward_speed_range(ds)
    lo = rng["backward_lowest_speed_hz"].values
    if (lo == lo).any():
        click.echo(f"backward whirl from {float(lo[lo == lo].min()):.4g} Hz "
                   f"(lowest speed with backward whirl at any disc)")
    else:
        click.echo("no backward whirl anywhere on the map")


COMMANDS = [map_cmd]
