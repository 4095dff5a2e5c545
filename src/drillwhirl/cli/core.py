"""Commands of the whirl core: ``cases``, ``case show``, ``modes``, ``sweep``."""
from __future__ import annotations

import json
import math
import os
import shutil

import click
import numpy as np

from ..case import load_case, preset_names, read_case_text
from ..case.case import EXCITE_MODE, HOOK_LOAD
from ..errors import DivergenceError, InputError
from ..integrate.solver import SolverOptions
from ..model.modes import lateral_modes, modal_participation, torsional_modes
from ..netcdf import write_dataset
from ..reduce.settings import StabiliserSettings
from ..schema import get_option
from ..study import case_chain, run_case_sweep, sweep_spec
from ..sweep.options import RunOptions
from ..sweep.programme import SweepSpec
from ..units import parse_quantity
from .options import case_option, netcdf_out


def _speed(value, name):
    return None if value is None else parse_quantity(value, "speed", name)


def _time(value, name):
    return None if value is None else parse_quantity(value, "time", name)


@click.command("cases")
def cases() -> None:
    """List the preset cases."""
    for name in preset_names():
        c = load_case(name)
        click.echo(f"{name:22s} {c.description}")


@click.group("case")
def case() -> None:
    """Inspect cases."""


@case.command("show")
@click.argument("name")
def case_show(name: str) -> None:
    """Print a preset (or case file) as a TOML case file to copy and edit."""
    text, _ = read_case_text(name)
    load_case(name)  # it must validate
    click.echo(text, nl=False)


@click.command("modes")
@click.argument("case_name", metavar="CASE")
@case_option("--excite-mode", EXCITE_MODE, type=int, help="Tune the unbalance to this lateral mode first.")
@case_option("--hook-load", HOOK_LOAD, help="Hook load of a string case (N, kN, MN).")
@click.option("--json", "as_json", is_flag=True, help="Print JSON.")
def modes(case_name: str, excite_mode, hook_load, as_json: bool) -> None:
    """Natural frequencies and mode shapes of the linearised chain without contact (Table 2)."""
    c = load_case(case_name)
    h = None if hook_load is None else parse_quantity(hook_load, "force", "--hook-load")
    chain, _ = case_chain(c, excite_mode, h)
    lat = lateral_modes(chain)
    tor = torsional_modes(chain)
    out = {
        "case": c.name,
        "n_disc": chain.n,
        "lateral_hz": lat.frequency_hz.tolist(),
        "lateral_shapes": lat.shapes.T.tolist(),
        "torsional_hz": tor.frequency_hz.tolist(),
        "torsional_shapes": tor.shapes.T.tolist(),
        "modal_participation": modal_participation(chain).tolist(),
        "eccentricity_m": np.asarray(chain.eccentricity).tolist(),
        "phase_rad": np.asarray(chain.phase).tolist(),
    }
    if as_json:
        click.echo(json.dumps(out, indent=2))
        return
    click.echo(f"{c.name}: {chain.n} discs")
    click.echo("lateral modes (Hz) and shapes (max |phi| = 1):")
    for k, f in enumerate(out["lateral_hz"]):
        click.echo(f"  {k + 1}: {f:10.5f}  " + " ".join(f"{v:+.4f}" for v in out["lateral_shapes"][k])
                   + f"   participation {out['modal_participation'][k]:.3f}")
    click.echo("torsional modes (Hz):")
    for k, f in enumerate(out["torsional_hz"]):
        click.echo(f"  {k + 1}: {f:10.5f}  " + " ".join(f"{v:+.4f}" for v in out["torsional_shapes"][k]))


@click.command("sweep")
@click.argument("case_name", metavar="CASE")
@case_option("--excite-mode", EXCITE_MODE, type=int, help="Tune the unbalance to excite this lateral mode alone.")
@case_option("--start", get_option(SweepSpec, "start_hz"), help="First speed (Hz, or e.g. 6rpm).")
@case_option("--stop", get_option(SweepSpec, "stop_hz"), help="Last speed (Hz or rpm).")
@case_option("--step", get_option(SweepSpec, "step_hz"), help="Speed increment (Hz or rpm).")
@case_option("--dwell", get_option(SweepSpec, "dwell_s"), help="Time at each speed (s).")
@case_option("--direction", get_option(SweepSpec, "direction"), choice=True)
@case_option("--transition", get_option(SweepSpec, "transition_s"),
             help="Ramp each speed change over this time (s) instead of the paper's impulsive steps.")
@case_option("--dt", get_option(SolverOptions, "dt"), help="Time step (s) of rk4; 'auto' (default) picks a safe one.")
@case_option("--method", get_option(SolverOptions, "method"), choice=True)
@case_option("--rtol", get_option(SolverOptions, "rtol"), type=float)
@case_option("--samples-per-s", get_option(RunOptions, "samples_per_s"), type=float)
@case_option("--save-samples-per-s", get_option(RunOptions, "save_samples_per_s"), type=float)
@case_option("--hook-load", HOOK_LOAD, help="Hook load of a string case (N, kN, MN).")
@case_option("--stabilisers", get_option(StabiliserSettings, "count"), type=int,
             help="Number of stabilisers of a string case.")
@click.option("--checkpoint", default=None, help="Checkpoint folder (default: OUT + '.ckpt').")
@click.option("--resume", is_flag=True, help="Continue an interrupted run from its checkpoint.")
@click.option("--allow-unstable-dt", is_flag=True, help="Skip the explicit stability check (for experiments).")
@click.option("--adapt-dt", is_flag=True, help="Replace an unstable --dt by the automatic step instead of refusing.")
@click.option("--progress/--no-progress", default=True, help="Show a progress bar.")
@click.option("--out", required=True, help="Result file (netCDF, .nc).")
def sweep(case_name, excite_mode, start, stop, step, dwell, direction, transition, dt, method, rtol, samples_per_s,
          save_samples_per_s, hook_load, stabilisers, checkpoint, resume, allow_unstable_dt, adapt_dt, progress,
          out) -> None:
    """Run a stepped speed sweep (run-up, run-down) and write the result Dataset."""
    outp = netcdf_out(out)
    c = load_case(case_name)
    spec = sweep_spec(c, start_hz=_speed(start, "--start"), stop_hz=_speed(stop, "--stop"),
                      step_hz=_speed(step, "--step"), dwell_s=_time(dwell, "--dwell"), direction=direction,
                      transition_s=_time(transition, "--transition"))
    dt_v = None
    if dt is not None and dt != "auto":
        dt_v = parse_quantity(dt, "time", "--dt")
        if not dt_v > 0:
            raise InputError("--dt", dt, "a time step > 0 s or 'auto'")
    if rtol is not None and not (0 < rtol < 1):
        raise InputError("--rtol", rtol, "a relative tolerance in (0, 1)")
    for name, v in (("--samples-per-s", samples_per_s), ("--save-samples-per-s", save_samples_per_s)):
        if v is not None and not (math.isfinite(v) and v > 0):
            raise InputError(name, v, "a rate > 0 Hz")
    h = None if hook_load is None else parse_quantity(hook_load, "force", "--hook-load")
    ckpt = checkpoint or str(outp) + ".ckpt"
    run_over = {"dt_s": dt_v, "method": method, "rtol": rtol, "samples_per_s": samples_per_s,
                "save_samples_per_s": save_samples_per_s}
    given = {"dwell_s": (dwell, "--dwell"), "samples_per_s": (samples_per_s, "--samples-per-s"),
             "save_samples_per_s": (save_samples_per_s, "--save-samples-per-s")}
    fields = {k: name for k, (v, name) in given.items() if v is not None}
    try:
        ds = run_case_sweep(c, excite_mode=excite_mode, spec=spec, run_over=run_over, hook_load_n=h,
                            stabilisers=stabilisers, allow_unstable=allow_unstable_dt, adapt_dt=adapt_dt,
                            progress=progress, checkpoint=ckpt, resume=resume, fields=fields, out=str(outp),
                            log=lambda line: click.echo(line, err=True))
    except DivergenceError as exc:
        if getattr(exc, "partial", None) is not None:
            part = outp.with_name(outp.stem + ".partial" + outp.suffix)
            write_dataset(exc.partial, part)
            exc.args = (f"{exc} -- the {exc.partial.attrs['completed_steps']} finished steps are in {part}",)
        raise
    write_dataset(ds, outp)
    if os.path.isdir(ckpt):
        shutil.rmtree(ckpt)
    n_up = int((ds.direction.values == "up").sum())
    click.echo(f"wrote {outp}: {ds.sizes['step']} steps ({n_up} up), {ds.sizes['disc']} discs, "
               f"{ds.attrs.get('solver_accepted_steps', 0)} integrator steps")


COMMANDS = [cases, case, modes, sweep]
