"""The sweep Dataset: the public result contract of a speed programme.

Dimensions: ``step`` (speed steps), ``disc``, ``time`` (decimated samples),
``frequency`` (one-sided grid, Hz) and ``frequency_full`` (signed grid, Hz).

Per step: ``speed_hz(step)``, ``direction(step)`` ('up'/'down'/'hold'),
``step_start_s``, ``dwell_s`` and the reductions of :data:`~drillwhirl.sweep.reductions.STEP_VARS`
over (step, disc), among them ``contact_fraction``, ``peak_hz`` (signed, full spectrum),
``peak_onesided_hz`` and ``whirl_hz``; spectra ``spectrum_x(step, disc, frequency)`` and
``spectrum_full(step, disc, frequency_full)``.

Time series: ``x``, ``y``, ``theta``, ``rho_over_clearance`` (time, disc) and the drive
speed ``drive_speed_hz(time)`` (the per-step name ``speed_hz`` is taken by the step
variable; ``step_of_time(time)`` maps each sample to its step).

Every variable has ``units`` and ``long_name``; model parameters, run options and solver
statistics are attributes (``parameters_json``, ``run_options_json``,
``solver_stats_json`` plus flat copies).  Wall-clock times and host names live only in
``provenance_json`` so that two runs of the same inputs give identical data.
"""
from __future__ import annotations

import json
from dataclasses import asdict

import numpy as np
import xarray as xr

from .._version import __version__
from ..model.chain import DiscChain
from ..regime.classify import add_regimes
from .reductions import STEP_VARS


def chain_parameters(chain: DiscChain) -> dict:
    """The chain as a JSON-able dict (SI units)."""
    d = {}
    for k in ("mass", "eccentric_mass", "eccentricity", "phase", "polar_inertia", "lateral_damping",
              "torsional_damping", "radius", "clearance", "lateral_stiffness", "torsional_stiffness", "force_x",
              "force_y"):
        d[k] = np.asarray(getattr(chain, k), dtype=float).tolist()
    d["contact"] = asdict(chain.contact)
    d["names"] = chain.disc_names()
    return d


def build_dataset(chain: DiscChain, steps, options, state, grids, case_name: str = "",
                  case_attrs: dict | None = None) -> xr.Dataset:
    """Assemble the Dataset from a :class:`~drillwhirl.sweep.checkpoint.SweepState`."""
    n = chain.n
    ns = state.next_step
    f1, f2 = grids
    disc = np.arange(n)
    data = {}
    data["speed_hz"] = (("step",), np.array([s.speed_hz for s in steps[:ns]]),
                        {"units": "Hz", "long_name": "drive speed at the start of the step"})
    data["end_speed_hz"] = (("step",), np.array([s.end_speed_hz for s in steps[:ns]]),
                            {"units": "Hz", "long_name": "drive speed at the end of the step"})
    data["direction"] = (("step",), np.array([s.direction for s in steps[:ns]], dtype=object),
                         {"long_name": "sweep direction of the step (up, down or hold)"})
    starts = np.concatenate([[0.0], np.cumsum([s.dwell_s for s in steps[:ns]])])[:ns]
    data["step_start_s"] = (("step",), starts, {"units": "s", "long_name": "start time of the step"})
    data["dwell_s"] = (("step",), np.array([s.dwell_s for s in steps[:ns]]),
                       {"units": "s", "long_name": "duration of the step"})
    for key, (units, long) in STEP_VARS.items():
        arr = np.array(state.rows[key], dtype=float).reshape(ns, n)
        data[key] = (("step", "disc"), arr, {"units": units, "long_name": long})
    data["friction_work_j"] = (("step",), np.array(state.friction_work[:ns]),
                               {"units": "J", "long_name": "work done by wall friction during the step (<= 0)"})
    data["other_work_j"] = (("step",), np.array(state.other_work[:ns]),
                            {"units": "J", "long_name": "work of damping, wall dashpot and drive during the step"})
    if ns and len(state.spec_x):
        sx = np.array(state.spec_x, dtype=np.float32).reshape(ns, n, -1)
        sz = np.array(state.spec_z, dtype=np.float32).reshape(ns, n, -1)
        if sx.shape[2] == f1.size and sz.shape[2] == f2.size:
            data["spectrum_x"] = (("step", "disc", "frequency"), sx,
                                  {"units": "m", "long_name": "averaged one-sided amplitude spectrum of x"})
            data["spectrum_full"] = (("step", "disc", "frequency_full"), sz,
                                     {"units": "m", "long_name": "averaged full spectrum of z = x + i y "
                                      "(negative frequency: backward whirl)"})
    cat = lambda k: np.concatenate(state.ts[k]) if state.ts[k] else np.zeros((0, n) if k in ("x", "y", "theta", "rho") else 0)
    t = cat("time")
    data["x"] = (("time", "disc"), cat("x").reshape(-1, n), {"units": "m", "long_name": "lateral displacement x"})
    data["y"] = (("time", "disc"), cat("y").reshape(-1, n), {"units": "m", "long_name": "lateral displacement y"})
    data["theta"] = (("time", "disc"), cat("theta").reshape(-1, n),
                     {"units": "rad", "long_name": "torsion angle relative to the drive"})
    data["rho_over_clearance"] = (("time", "disc"), cat("rho").reshape(-1, n),
                                  {"units": "1", "long_name": "radial position / clearance (ρ/δ)"})
    data["drive_speed_hz"] = (("time",), cat("speed"), {"units": "Hz", "long_name": "drive speed Ψ̇/2π"})
    data["step_of_time"] = (("time",), cat("step").astype(np.int64), {"units": "1", "long_name": "speed step of the sample"})
    for key, units, long in (("clearance", "m", "radial clearance δ"), ("radius", "m", "disc radius R"),
                             ("mass", "kg", "disc mass M"), ("eccentric_mass", "kg", "eccentric mass m"),
                             ("eccentricity", "m", "eccentricity e"), ("phase", "rad", "unbalance phase φ")):
        data[key + ("_m" if units == "m" else "_kg" if units == "kg" else "_rad")] = (
            ("disc",), np.asarray(getattr(chain, key), dtype=float), {"units": units, "long_name": long})
    if chain.has_lateral_force:          # gravity in an inclined hole (the low-side regime reads it)
        data["lateral_force_n"] = (("disc",), np.hypot(chain.force_x, chain.force_y),
                                   {"units": "N", "long_name": "constant lateral force on the disc (its weight "
                                    "component toward the low side)"})
    coords = {
        "step": ("step", np.arange(ns), {"long_name": "speed step index"}),
        "disc": ("disc", disc, {"long_name": "disc index (0 = top)"}),
        "disc_name": ("disc", np.array(chain.disc_names(), dtype=object), {"long_name": "disc name"}),
        "time": ("time", t, {"units": "s", "long_name": "time"}),
        "frequency": ("frequency", f1, {"units": "Hz", "long_name": "frequency (one-sided)"}),
        "frequency_full": ("frequency_full", f2, {"units": "Hz", "long_name": "frequency (signed, full spectrum)"}),
    }
    ds = xr.Dataset(data, coords=coords)
    params = chain_parameters(chain)
    opts = options.to_dict()
    stats = dict(state.stats)
    wall = stats.pop("wall_time_s", 0.0)
    ds.attrs.update({
        "drillwhirl_kind": "sweep",
        "drillwhirl_version": __version__,
        "title": f"drillwhirl speed sweep{(' of ' + case_name) if case_name else ''}",
        "case": case_name,
        "n_disc": n,
        "completed_steps": ns,
        "total_steps": len(steps),
        "parameters_json": json.dumps(params, sort_keys=True),
        "run_options_json": json.dumps(opts, sort_keys=True, default=str),
        "solver_stats_json": json.dumps(stats, sort_keys=True),
        "solver_method": options.solver.method,
        "solver_order": options.solver.order,
        "samples_per_s": options.samples_per_s,
        **chain.contact.dataset_attrs(),
        "spectrum_resolution_hz": options.spectrum.resolution_hz(steps[0].dwell_s),
        "provenance_json": json.dumps({"wall_time_s": wall, "step_wall_s": [float(w) for w in state.step_wall]}),
    })
    for k, v in stats.items():
        ds.attrs["solver_" + k] = v
    if case_attrs:
        ds.attrs.update(case_attrs)
    ds = add_regimes(ds)        # regime(step, disc) and bending indicators
    return ds
