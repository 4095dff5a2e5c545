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
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np

from ..beam import beam_dataset, min_hook_load
from ..case import load_case, load_string
from ..cluster import close_client, open_client
from ..map import MapSpec, run_map
from ..model.modes import lateral_modes, torsional_modes
from ..netcdf import write_dataset
from ..study import SweepJob, run_sweep_job
from ..study.jobs import compile_kernels
from .claims_incline import with_static_bound
from .figures import plot_file, plot_pair, plot_sweep
from .paper import MODE1_PROGRAMME, MODE2_PROGRAMME
from .write import write_report

QUICK_FACTOR = 8
#: Dask priorities on the report's cluster (higher first): figures as soon as their files
#: exist, the sweeps (longest first, :func:`_longest_first`), then the maps' cells (the
#: string map's first, priority = maps after it + 1).
FIGURE_PRIORITY = 100
SWEEP_PRIORITY = 10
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


def _one_map(spec: MapSpec, client, progress: bool, priority: int):
    """A map of the report on ``client`` and its wall time (the inclination map with its
    static bound)."""
    t1 = time.perf_counter()
    mds = run_map(spec, client=client, progress=progress, priority=priority)
    if spec.parameter == "inclination":
        mds = with_static_bound(mds, spec.case)
    return mds, time.perf_counter() - t1


def _longest_first(jobs: list[SweepJob]) -> list[int]:
    """The order in which the sweeps are submitted: the string's first, highest mode first,
    then the two-disc ones, mode 2 before mode 1.  That is longest first (measured: string
    mode 3 ~33 s, two-disc mode 2 ~16 s and mode 1 ~13 s, string mode 2 ~6 s, the rest
    < 2 s): a long sweep started last ends last with the other worker idle (it did: 9 s of
    one idle core at the end of the string map)."""
    return sorted(range(len(jobs)), key=lambda k: ("paper-drillstring" != jobs[k].case, -(jobs[k].excite_mode or 0), k))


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

    # --- sweeps, maps and figures on one cluster ----------------------------------------
    jobs = _two_disc_jobs(data, quick) + _string_jobs(data, quick)
    nw = workers or 2
    compile_kernels()          # here once, before the workers (they load the kernels from the cache)
    log(f"running {len(jobs)} sweeps and the operating maps on {nw} worker processes ...")
    client, cluster = open_client(workers=nw)
    try:
        sweeps, sweep_figs = {}, {}
        for k in _longest_first(jobs):
            sweeps[k] = client.submit(run_sweep_job, jobs[k], pure=False, key=f"sweep-{k}", priority=SWEEP_PRIORITY)
            # its figures on a worker as soon as it is done, before any waiting map cell
            sweep_figs[k] = client.submit(plot_sweep, sweeps[k], str(figs / Path(jobs[k].out).stem), pure=False,
                                          key=f"figures-sweep-{k}", priority=FIGURE_PRIORITY)
        maps, map_wall, map_figs = {}, {}, {}
        # every map at once, one driver thread each, the string map's cells first (Dask
        # priority): the workers compute the other maps' cells while the driver assembles the
        # string map and its predictions (8.5 s, measured; one map after the other, the
        # workers waited for it)
        specs = _map_specs(quick)
        with ThreadPoolExecutor(max_workers=len(specs)) as pool:
            running = {name: pool.submit(_one_map, spec, client, progress and k == 0, len(specs) - k)
                       for k, (name, spec) in enumerate(specs.items())}
            for name, fut in running.items():
                mds, map_wall[name] = fut.result()
                write_dataset(mds, data / f"{name}.nc")
                maps[name] = mds
                log(f"  map {name}: {mds.sizes['speed']} x {mds.sizes[mds.attrs['parameter']]} cells in "
                    f"{map_wall[name]:.1f} s")
                if name in ("map_string", "map_two_disc_inclination"):
                    map_figs[name] = client.submit(plot_file, str(data / f"{name}.nc"), str(figs / name),
                                                   pure=False, key=f"figures-{name}", priority=FIGURE_PRIORITY)
                elif name == "map_two_disc_backward":
                    map_figs["map_two_disc"] = client.submit(plot_pair, str(data / "map_two_disc_rest.nc"),
                                                             str(data / f"{name}.nc"), str(figs / "map_two_disc"),
                                                             pure=False, key="figures-map_two_disc",
                                                             priority=FIGURE_PRIORITY)

        # --- beam (Fig. 8-10) ------------------------------------------------------------
        string = load_string("paper-drillstring")
        hmin = min_hook_load(string)
        hooks = np.unique(np.r_[np.linspace(hmin, 3.6e6, 12 if quick else 41), hmin, 3.5e6])
        write_dataset(beam_dataset(string, hooks, 5, case="paper-drillstring"), data / "beam.nc")
        beam_figs = client.submit(plot_file, str(data / "beam.nc"), str(figs / "beam"), pure=False, key="figures-beam",
                                  priority=FIGURE_PRIORITY)

        summaries = client.gather([sweeps[k] for k in range(len(jobs))])
        drawn = {k: client.gather(f) for k, f in sweep_figs.items()}
        drawn_maps = {k: client.gather(f) for k, f in map_figs.items()}
        drawn_beam = beam_figs.result()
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

    # --- the figure list, in the report's order ---------------------------------------------
    figure_list: list[tuple[str, Path]] = []
    captions = {
        "two_disc_mode1": "Two-disc, mode 1 (Fig. 3–4)", "two_disc_mode2": "Two-disc, mode 2 (Fig. 5–6)",
        "two_disc_mode2_low": "Two-disc, mode 2 over the mode-1 range (no contact)",
        "string_mode1": "Five stabilisers, mode 1 (Fig. 11)", "string_mode2": "Five stabilisers, mode 2",
        "string_mode3": "Five stabilisers, mode 3",
    }
    for k, j in enumerate(jobs):
        name = Path(j.out).stem
        for p in map(Path, drawn[k]):
            figure_list.append((f"{captions.get(name, name)}: {p.stem.replace('_', ' ')}", p))
    for p in map(Path, drawn_beam):
        figure_list.append((f"Drill string (Fig. 8–10): {p.stem.replace('_', ' ')}", p))
    for p in map(Path, drawn_maps["map_string"]):
        figure_list.append((f"Driller's operating map (speed × hook load): {p.stem.replace('_', ' ')}", p))
    figure_list.append(("Two-disc map, speed × unbalance, from rest and from backward whirl (hysteresis)",
                        Path(drawn_maps["map_two_disc"])))
    for p in map(Path, drawn_maps["map_two_disc_inclination"]):
        figure_list.append((f"Extension: two-disc map, speed × inclination, from backward whirl: "
                            f"{p.stem.replace('_', ' ')}", p))

    # --- claims and report, from the files in data/ -------------------------------------
    claims = write_report(out, quick=quick, runs=summaries, run_warnings=run_warnings, figures=figure_list,
                          started=t0)
    return {"report": out / "report.md", "claims": claims, "wall_s": time.perf_counter() - t0,
            "figures": [p for _, p in figure_list]}
