"""``drillwhirl reproduce``: regenerate every table and figure of the study, with a report.

Products (all from the presets, nothing typed by hand):

* Table 2 — natural frequencies and mode shapes of the two-disc model;
* Fig. 3–6 — two-disc run-up and run-down for modes 1 and 2 (ρ/δ histories, averaged
  waterfalls, full-spectrum waterfalls), plus mode 2 over the mode-1 range;
* Fig. 8–10 — string frequencies against hook load, axial force, first mode shapes;
* Fig. 11 — the five-stabiliser sweep;
* the driller's operating map (rotary speed × hook load, five stabilisers) and the
  two-disc hysteresis map (rotary speed × unbalance from rest and from backward whirl);
* an extension beyond the paper: the two-disc model in an inclined hole (rotary speed ×
  inclination from backward whirl, coarse) against the static force-balance bound.

The sweeps and the map cells are independent, so they share one Dask cluster of worker
processes: the sweeps are submitted first, the map cells queue behind them and fill the
workers as the sweeps finish.  Every
number of the report is read back from the result files (``data/*.nc``); ``claims.json``
holds them in machine-readable form.
"""
from __future__ import annotations

import json
import time
from pathlib import Path

import numpy as np

from ..beam import beam_dataset, min_hook_load
from ..case import load_case, load_string
from ..cluster import close_client, open_client
from ..map import MapSpec, run_map
from ..model.modes import lateral_modes, torsional_modes
from ..netcdf import open_dataset, write_dataset
from ..plots import plot_dataset
from ..plots.map import plot_map_pair
from ..study import SweepJob, run_sweep_job
from ..study.jobs import compile_kernels
from .claims_incline import with_static_bound
from .paper import MODE1_PROGRAMME, MODE2_PROGRAMME
from .write import write_report

QUICK_FACTOR = 8
#: The coarse inclination map of the report (the full study: benchmarks/inclination_study.py).
INCLINE_SPEEDS = (0.1, 0.2, 0.3)
INCLINE_DEGREES = (0.0, 0.5, 1.0, 1.5, 2.0)


def _two_disc_jobs(data: Path, quick: bool) -> list[SweepJob]:
    """The §2.2 programmes (paper.MODE1_PROGRAMME, MODE2_PROGRAMME; --quick: QUICK_FACTOR x the step)."""
    (a1, b1, step, dwell), (a2, b2, _, _) = MODE1_PROGRAMME, MODE2_PROGRAMME
    fine = step * (QUICK_FACTOR if quick else 1)

    def spec(a, b, st, direction):
        return {"start_hz": a, "stop_hz": b, "step_hz": st, "dwell_s": dwell, "direction": direction}

    return [
        SweepJob("paper-two-disc", str(data / "two_disc_mode1.nc"), excite_mode=1, label="two-disc mode 1",
                 spec=spec(a1, b1, fine, "up-down")),
        SweepJob("paper-two-disc", str(data / "two_disc_mode2.nc"), excite_mode=2, label="two-disc mode 2",
                 spec=spec(a2, b2, fine, "up-down")),
        SweepJob("paper-two-disc", str(data / "two_disc_mode2_low.nc"), excite_mode=2,
                 label="two-disc mode 2 over the mode-1 range", spec=spec(a1, b1, step * QUICK_FACTOR, "up")),
    ]


def _string_jobs(data: Path, quick: bool) -> list[SweepJob]:
    """Fig. 11: mode 1 on the paper's programme (0.005-0.04 Hz); modes 2 and 3 have their
    natural frequencies above it (0.10 and 0.18 Hz at 2.1 MN), so their run-ups continue
    past them, with a stiffer wall (1e9 N/m) that keeps the faster rolling whirl's
    penetration at about 1 % of the clearance."""
    jobs = [SweepJob("paper-drillstring", str(data / "string_mode1.nc"), excite_mode=1,
                     label="five-stabiliser string mode 1")]
    if not quick:
        for mode, stop in ((2, 0.13), (3, 0.24)):
            jobs.append(SweepJob("paper-drillstring", str(data / f"string_mode{mode}.nc"), excite_mode=mode,
                                 label=f"five-stabiliser string mode {mode} (to {stop} Hz, k_s = 1e9 N/m)",
                                 spec={"stop_hz": stop}, patch={"contact": {"stiffness_n_per_m": 1e9}}))
    return jobs


def _map_specs(quick: bool) -> dict:
    """The maps of the report: the driller's map of the string and the two-disc hysteresis."""
    string = load_case("paper-drillstring")
    hmin = min_hook_load(load_string("paper-drillstring"))
    ns, nh = (6, 4) if quick else (16, 12)
    hooks = tuple(np.round(np.linspace(hmin * 1.005, 3.5e6, nh), -3))
    two = load_case("paper-two-disc")
    nt, nu = (6, 3) if quick else (14, 5)
    speeds2 = tuple(np.round(np.linspace(0.05, 0.30, nt), 4))
    unb = tuple(np.round(np.linspace(0.5, 2.0, nu), 3))
    return {
        "map_string": MapSpec(case=string, speeds_hz=tuple(np.round(np.linspace(0.005, 0.1, ns), 4)),
                              parameter="hook_load", values=hooks),
        "map_two_disc_rest": MapSpec(case=two, speeds_hz=speeds2, parameter="unbalance", values=unb),
        "map_two_disc_backward": MapSpec(case=two, speeds_hz=speeds2, parameter="unbalance", values=unb,
                                         initial="backward-whirl"),
        # extension beyond the paper: gravity in an inclined hole (docs/inclination.md)
        "map_two_disc_inclination": MapSpec(case=two, speeds_hz=INCLINE_SPEEDS, parameter="inclination",
                                            values=INCLINE_DEGREES, initial="backward-whirl"),
    }


def reproduce(outdir: str | Path = "results", quick: bool = False, workers: int | None = None,
              progress: bool = True, log=print) -> dict:
    """Run every product into ``outdir``; returns {'report': path, 'claims': [...], 'wall_s': ...}."""
    t0 = time.perf_counter()
    out = Path(outdir)
    data = out / "data"
    figs = out / "figures"
    data.mkdir(parents=True, exist_ok=True)
    figs.mkdir(parents=True, exist_ok=True)

    # --- Table 2 ---------------------------------------------------------------------
    case = load_case("paper-two-disc")
    lat, tor = lateral_modes(case.chain), torsional_modes(case.chain)
    modes = {"lateral_hz": lat.frequency_hz.tolist(), "lateral_shapes": lat.shapes.T.tolist(),
             "torsional_hz": tor.frequency_hz.tolist(), "torsional_shapes": tor.shapes.T.tolist()}
    (data / "table2_modes.json").write_text(json.dumps(modes, indent=2))

    # --- sweeps and maps on one cluster ---------------------------------------------
    jobs = _two_disc_jobs(data, quick) + _string_jobs(data, quick)
    nw = workers or 2
    compile_kernels()          # here once, before the workers (they load the kernels from the cache)
    log(f"running {len(jobs)} sweeps and the operating maps on {nw} worker processes ...")
    client, cluster = open_client(workers=nw)
    try:
        futures = [client.submit(run_sweep_job, j, pure=False, key=f"sweep-{k}") for k, j in enumerate(jobs)]
        maps, map_wall = {}, {}
        for name, spec in _map_specs(quick).items():
            t1 = time.perf_counter()
            mds = run_map(spec, client=client, progress=progress)
            if spec.parameter == "inclination":
                mds = with_static_bound(mds, spec.case)
            write_dataset(mds, data / f"{name}.nc")
            maps[name] = mds
            map_wall[name] = time.perf_counter() - t1
            log(f"  map {name}: {mds.sizes['speed']} x {mds.sizes[mds.attrs['parameter']]} cells in "
                f"{map_wall[name]:.1f} s")
        summaries = client.gather(futures)
    finally:
        close_client(client, cluster)
    run_warnings = []
    for s_ in summaries:
        log(f"  {s_['label']}: {s_['steps']} speed steps in {s_['wall_s']:.1f} s")
        for w in s_.get("warnings", []):
            log(f"  warning ({s_['label']}): {w}")
            run_warnings.append(f"{s_['label']}: {w}")
    summaries += [{"label": f"map {k}", "steps": int(v.sizes["speed"] * v.sizes[v.attrs["parameter"]]),
                   "wall_s": map_wall[k],
                   "integrator_steps": 0} for k, v in maps.items()]

    # --- beam (Fig. 8-10) ----------------------------------------------------------------
    string = load_string("paper-drillstring")
    hmin = min_hook_load(string)
    hooks = np.unique(np.r_[np.linspace(hmin, 3.6e6, 12 if quick else 41), hmin, 3.5e6])
    bds = beam_dataset(string, hooks, 5, case="paper-drillstring")
    write_dataset(bds, data / "beam.nc")

    # --- figures ---------------------------------------------------------------------
    figure_list: list[tuple[str, Path]] = []
    captions = {
        "two_disc_mode1": "Two-disc, mode 1 (Fig. 3–4)", "two_disc_mode2": "Two-disc, mode 2 (Fig. 5–6)",
        "two_disc_mode2_low": "Two-disc, mode 2 over the mode-1 range (no contact)",
        "string_mode1": "Five stabilisers, mode 1 (Fig. 11)", "string_mode2": "Five stabilisers, mode 2",
        "string_mode3": "Five stabilisers, mode 3",
    }
    for j in jobs:
        name = Path(j.out).stem
        ds = open_dataset(j.out)
        for p in plot_dataset(ds, figs / name):
            figure_list.append((f"{captions.get(name, name)}: {p.stem.replace('_', ' ')}", p))
    bds_r = open_dataset(data / "beam.nc")
    for p in plot_dataset(bds_r, figs / "beam"):
        figure_list.append((f"Drill string (Fig. 8–10): {p.stem.replace('_', ' ')}", p))
    maps_r = {k: open_dataset(data / f"{k}.nc") for k in maps}
    for p in plot_dataset(maps_r["map_string"], figs / "map_string"):
        figure_list.append((f"Driller's operating map (speed × hook load): {p.stem.replace('_', ' ')}", p))
    p = plot_map_pair(maps_r["map_two_disc_rest"], maps_r["map_two_disc_backward"], figs / "map_two_disc")
    figure_list.append(("Two-disc map, speed × unbalance, from rest and from backward whirl (hysteresis)", p))

    inc = maps_r["map_two_disc_inclination"]
    for p in plot_dataset(inc, figs / "map_two_disc_inclination"):
        figure_list.append((f"Extension: two-disc map, speed × inclination, from backward whirl: "
                            f"{p.stem.replace('_', ' ')}", p))

    # --- claims and report, from the files in data/ -------------------------------------
    claims = write_report(out, quick=quick, runs=summaries, run_warnings=run_warnings, figures=figure_list,
                          started=t0)
    return {"report": out / "report.md", "claims": claims, "wall_s": time.perf_counter() - t0,
            "figures": [p for _, p in figure_list]}
