"""Speed of the two-disc whirl core (issue 2).

(a) 500 s at a fixed 0.25 Hz in rolling contact: drillwhirl (rk4 at the automatic step,
    and the implicit rodas5) against SciPy ``solve_ivp`` (RK45 and LSODA) on the same
    compiled right-hand side; ratios printed, plus the whirl frequency each one finds.
(b) The paper's whole §2 programme: mode 1 over 0.096→0.4 Hz and mode 2 over
    0.57→0.96 Hz, each run-up then run-down, 0.0016 Hz steps, 500 s dwell (≈ 435,000 s
    simulated), the two modes in two worker processes.  With ``--convergence`` the
    programme is run again at half the time step and the contact-onset speed and the
    whirl frequencies are compared.

    python benchmarks/bench_sweep.py [--skip-a] [--skip-b] [--convergence] [--out DIR]
"""
from __future__ import annotations

import argparse
import math
import os
import sys
import tempfile
import time

import numpy as np


def part_a() -> None:
    from scipy.integrate import solve_ivp

    from drillwhirl.case import load_case
    from drillwhirl.integrate.solver import SolverOptions, solve
    from drillwhirl.model import dynamics as dyn
    from drillwhirl.model.initial import initial_state
    from drillwhirl.model.layout import split_state
    from drillwhirl.model.stability import auto_time_step

    ch = load_case("paper-two-disc").chain
    f = 0.25
    T = 500.0
    prob = dyn.make_problem(ch, frequency_hz=5 * f)
    dyn.set_drive(prob.args, 0.0, 0.0, 2 * math.pi * f, 0.0)
    u0 = initial_state(ch, f, "backward-whirl")
    dt = auto_time_step(ch, f)

    def whirl(tt, U):
        k = tt > tt[-1] / 2
        q = split_state(U[k])
        ang = np.unwrap(np.arctan2(q.y[:, 0], q.x[:, 0]))
        return (ang[-1] - ang[0]) / (2 * math.pi * (tt[k][-1] - tt[k][0]))

    rows = []
    for label, opts in (("drillwhirl rk4 (dt %.2g s)" % dt, SolverOptions("rk4", dt=dt)),
                        ("drillwhirl rodas5 (rtol 1e-6)", SolverOptions("rodas5", rtol=1e-6, atol=1e-6))):
        solve(prob, 0.0, u0, 1.0, 20, opts)  # compile / load cache
        t0 = time.perf_counter()
        tr = solve(prob, 0.0, u0, T, 20, opts)
        rows.append((label, time.perf_counter() - t0, whirl(tr.t, tr.u), tr.stats["accepted_steps"]))
    base = rows[0][1]

    du = np.empty(u0.size)

    def f_py(t, y):
        dyn.rhs(t, y, prob.args, du)
        return du.copy()

    t_eval = np.linspace(0.0, T, int(T * 20) + 1)
    for method in ("RK45", "LSODA"):
        t0 = time.perf_counter()
        sol = solve_ivp(f_py, (0.0, T), u0, method=method, t_eval=t_eval, rtol=1e-6, atol=1e-6 * prob.scale)
        el = time.perf_counter() - t0
        rows.append((f"scipy solve_ivp {method} (rtol 1e-6)", el, whirl(sol.t, sol.y.T), sol.nfev))
    print(f"(a) 500 s at 0.25 Hz in rolling contact, expected whirl -(R/δ)·spin = {-5 * f:.4f} Hz")
    print(f"    {'method':38s} {'wall s':>9s} {'x rk4':>8s} {'whirl Hz':>10s} {'steps/nfev':>11s}")
    for label, el, w, ns in rows:
        print(f"    {label:38s} {el:9.3f} {el / base:8.1f} {w:10.5f} {ns:11d}")


def _jobs(tmp: str, dt_factor: float, steps_every: int = 1):
    from drillwhirl.case import load_case
    from drillwhirl.model.stability import auto_time_step
    from drillwhirl.study import SweepJob

    ch = load_case("paper-two-disc").chain
    jobs = []
    for mode, (a, b) in ((1, (0.096, 0.4)), (2, (0.57, 0.96))):
        dt = auto_time_step(ch, b) * dt_factor
        jobs.append(SweepJob(case="paper-two-disc", out=os.path.join(tmp, f"mode{mode}_{dt_factor:g}.nc"),
                             excite_mode=mode, label=f"mode {mode}",
                             spec={"start_hz": a, "stop_hz": b, "step_hz": 0.0016 * steps_every, "dwell_s": 500.0,
                                   "direction": "up-down"},
                             run={"dt_s": dt}))
    return jobs


def summarise(path: str) -> dict:
    from drillwhirl.netcdf import open_dataset

    ds = open_dataset(path)
    up = ds.direction.values == "up"
    cf = ds.contact_fraction.values.min(axis=1)
    sp = ds.speed_hz.values
    on = np.flatnonzero(up & (cf > 0.99))
    onset = float(sp[on[0]]) if on.size else float("nan")
    dn = ~up & (cf > 0.99)
    lowest_down = float(sp[dn].min()) if dn.any() else float("nan")
    ratio = ds.peak_hz.values[:, 0] / sp
    back = np.flatnonzero(up & (cf > 0.99))
    whirl_ratio = float(np.median(ratio[back])) if back.size else float("nan")
    return {"onset_hz": onset, "lowest_down_contact_hz": lowest_down, "whirl_over_spin": whirl_ratio,
            "peaks": ds.peak_hz.values[:, 0], "simulated_s": float(ds.dwell_s.values.sum()),
            "integrator_steps": int(ds.attrs.get("solver_accepted_steps", 0))}


def part_b(convergence: bool, outdir: str | None) -> None:
    from drillwhirl.study import run_sweep_job
    from drillwhirl.sweep.parallel import run_jobs

    tmp = outdir or tempfile.mkdtemp(prefix="dw-bench-")
    factors = (1.0, 0.5) if convergence else (1.0,)
    res = {}
    for fac in factors:
        jobs = _jobs(tmp, fac)
        t0 = time.perf_counter()
        out = run_jobs(run_sweep_job, jobs, workers=2)
        wall = time.perf_counter() - t0
        res[fac] = [summarise(j.out) for j in jobs]
        sim = sum(r["simulated_s"] for r in res[fac])
        print(f"(b) §2 programme at {fac:g} x auto dt: {sim:,.0f} s simulated, wall {wall:.1f} s on 2 worker processes "
              f"({sim / wall:,.0f} simulated s per wall s); per job: "
              + ", ".join(f"{o['label']} {o['wall_s']:.1f} s" for o in out))
        for j, r in zip(jobs, res[fac]):
            print(f"    {j.label}: run-up contact onset {r['onset_hz']:.4f} Hz, peak/spin in contact "
                  f"{r['whirl_over_spin']:.4f}, lowest run-down speed still in contact {r['lowest_down_contact_hz']:.4f} Hz")
    if convergence:
        for k, lab in enumerate(("mode 1", "mode 2")):
            a, b = res[1.0][k], res[0.5][k]
            dp = np.nanmax(np.abs(a["peaks"] - b["peaks"]))
            print(f"    convergence {lab}: onset {a['onset_hz']:.4f} vs {b['onset_hz']:.4f} Hz at dt/2; "
                  f"largest peak-frequency change {dp:.2e} Hz")


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--skip-a", action="store_true")
    p.add_argument("--skip-b", action="store_true")
    p.add_argument("--convergence", action="store_true")
    p.add_argument("--out", default=None)
    a = p.parse_args(argv)
    if not a.skip_a:
        part_a()
    if not a.skip_b:
        part_b(a.convergence, a.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
