"""Speed and accuracy of the two-disc whirl core (issues 2 and 14).

(a) 200 s at a fixed 0.25 Hz in rolling contact.  drillwhirl's methods (rk4 at the
    automatic step, rk4r, rk4w, rodas5) and SciPy ``solve_ivp`` (RK45, LSODA, Radau) on the same
    physical model: the SciPy right-hand side applies the wall's physical (clipped) law,
    the contact mode set from the state's own switching function at every call, so no
    frozen mode is left over from another run; Radau gets the exact Jacobian.  Matched
    tolerances rtol = 1e-6, atol = 1e-6 × the state scale for every adaptive method.
    Reference: rk4 at half the automatic step.  Printed: time ratio to rk4, whirl/spin
    and its error, contact fraction and largest wall force of the analysed half (SciPy's
    from its 20 Hz samples).  Must: every run succeeds and whirls within 1e-3 of the
    reference (the same model, integrated correctly).
(b) The paper's whole §2 programme: mode 1 over 0.096→0.4 Hz and mode 2 over
    0.57→0.96 Hz, each run-up then run-down, 0.0016 Hz steps, 500 s dwell (≈ 435,000 s
    simulated), the two modes in two worker processes, for rk4 at the automatic step
    (3.4 ms, the reference and baseline), ``--method`` (default rk4w) and rk4 at half the
    automatic step (1.7 ms), all in this run, on one Dask cluster of two workers started
    and warmed up (imports, kernels loaded) before the clocks start: a programme's wall
    time is that of its two jobs on a running cluster (the start, ~5 s, is printed
    apart).  Printed: wall time of each (and the CPU time
    of its jobs: the machine is shared), the ratio to the baseline, and the accuracy
    criterion of :mod:`criterion` against both rk4 runs.  Must: the criterion holds
    against both; ``--max-wall S`` also requires the method's wall time ≤ S.

    python benchmarks/bench_sweep.py [--skip-a] [--skip-b] [--method M] [--max-wall S]
                                     [--steps-every K] [--out DIR]

Exit status 1 when a must fails.
"""
from __future__ import annotations

import argparse
import math
import os
import sys
import tempfile
import time
from dataclasses import replace

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from criterion import compare, format_table  # noqa: E402  (the benchmark's own module)


# ----------------------------------------------------------------------------- (a)
def _whirl(tt, U):
    from drillwhirl.model.layout import split_state

    q = split_state(U)
    out = []
    for d in range(q.x.shape[1]):
        ang = np.unwrap(np.arctan2(q.y[:, d], q.x[:, d]))
        out.append((ang[-1] - ang[0]) / (2 * math.pi * (tt[-1] - tt[0])))
    return np.array(out)


def part_a(T: float = 200.0) -> bool:
    from scipy.integrate import solve_ivp

    from drillwhirl.case import load_case
    from drillwhirl.integrate.solver import SolverOptions, solve
    from drillwhirl.model import dynamics as dyn
    from drillwhirl.model.initial import initial_state
    from drillwhirl.model.jacobian import dense_jacobian
    from drillwhirl.model.layout import read_diagnostics, reset_diagnostics
    from drillwhirl.model.observe import observe
    from drillwhirl.model.stability import auto_time_step

    ch = load_case("paper-two-disc").chain
    f = 0.25
    n = ch.n
    prob = dyn.make_problem(ch, frequency_hz=5 * f)
    dyn.set_drive(prob.args, 0.0, 0.0, 2 * math.pi * f, 0.0)
    u0 = initial_state(ch, f, "backward-whirl")
    dt = auto_time_step(ch, f)
    scale = np.where(np.isfinite(prob.scale), prob.scale, 1.0)       # the work integrals: 1 J for SciPy
    t_from = T / 2

    def sampled(tt, U):
        k = tt > t_from
        psid = np.full(k.sum(), 2 * math.pi * f)
        obs = observe(U[k], 2 * math.pi * f * tt[k], psid, prob.args)
        return _whirl(tt[k], U[k]) / f, (obs["fn"] > 0).mean(axis=0), obs["fn"].max(axis=0)

    rows = []
    drill = (("rk4 (dt/2, reference)", SolverOptions("rk4", dt=dt / 2)),
             (f"rk4 (dt {dt * 1e3:.2f} ms)", SolverOptions("rk4", dt=dt)),
             ("rk4r (dt as rk4)", SolverOptions("rk4r", dt=dt)),
             ("rk4w (dt as rk4)", SolverOptions("rk4w", dt=dt)),
             ("rodas5 (rtol 1e-6)", SolverOptions("rodas5", rtol=1e-6, atol=1e-6)))
    for label, opts in drill:
        solve(prob, 0.0, u0, 1.0, 20, opts)                  # compile / load the cache
        reset_diagnostics(prob.args, t_from)
        t0 = time.process_time()
        tr = solve(prob, 0.0, u0, T, 20, opts)
        cpu = time.process_time() - t0
        d = read_diagnostics(prob.args)
        w, _, _ = sampled(tr.t, tr.u)
        rows.append((label, cpu, tr.status == 0, w, d["contact_time_s"] / (T - t_from), d["max_normal_force_n"],
                     tr.stats["accepted_steps"]))

    du = np.empty(u0.size)
    g = np.empty(2 * n)

    def clipped(t, y):
        """The physical law: the wall pushes disc i iff its switching function is > 0."""
        dyn.switch(t, y, prob.args, g)
        prob.args.contact_mode[:] = g[:n] > 0.0
        dyn.rhs(t, y, prob.args, du)
        return du.copy()

    def jac(t, y):
        return dense_jacobian(t, y, clipped(t, y), prob.args)

    t_eval = np.linspace(0.0, T, int(T * 20) + 1)[1:]
    for method in ("RK45", "LSODA", "Radau"):
        kw = {"jac": jac} if method == "Radau" else {}
        t0 = time.process_time()
        sol = solve_ivp(clipped, (0.0, T), u0, method=method, t_eval=t_eval, rtol=1e-6, atol=1e-6 * scale, **kw)
        cpu = time.process_time() - t0
        ok = bool(sol.success) and sol.t.size == t_eval.size
        w, cf, fmax = sampled(sol.t, sol.y.T) if ok else (np.full(n, np.nan),) * 3
        rows.append((f"scipy {method} (rtol 1e-6, clipped law)", cpu, ok, w, cf, fmax, int(sol.nfev)))
    ref_w = rows[0][3]
    base = rows[1][1]
    print(f"(a) {T:g} s at {f} Hz in rolling contact (two discs); expected whirl/spin −R/δ = −5; CPU time of this "
          f"process (load {_load()})")
    print(f"    {'method':40s} {'cpu s':>8s} {'/ rk4':>7s} {'whirl/spin':>20s} {'rel err':>8s} {'contact':>12s} "
          f"{'max F_n N':>14s} {'steps/nfev':>10s}")
    good = True
    for label, cpu, ok, w, cf, fmax, ns in rows:
        err = float(np.nanmax(np.abs(w / ref_w - 1.0)))
        fine = ok and err <= 1e-3
        good &= fine
        print(f"    {label:40s} {cpu:8.2f} {cpu / base:7.2f} {' '.join(f'{x:+.5f}' for x in w):>20s} {err:8.1e} "
              f"{' '.join(f'{x:.3f}' for x in cf):>12s} {' '.join(f'{x:6.3f}' for x in fmax):>14s} {ns:10d}"
              f"{'' if fine else '   FAILED'}")
    return good


# ----------------------------------------------------------------------------- (b)
TARGET_WALL_S = 20.0    # issue 14's must for the programme's wall time (informational; --max-wall makes it a must)
GOAL_WALL_S = 10.0      # and its target


def _load() -> str:
    try:
        return " ".join(f"{v:.2f}" for v in os.getloadavg())
    except OSError:
        return "n/a"


def _jobs(tmp: str, tag: str, run: dict, steps_every: int = 1):
    from drillwhirl.study import SweepJob

    return [SweepJob(case="paper-two-disc", out=os.path.join(tmp, f"mode{mode}_{tag}.nc"), excite_mode=mode,
                     label=f"mode {mode}",
                     spec={"start_hz": a, "stop_hz": b, "step_hz": 0.0016 * steps_every, "dwell_s": 500.0,
                           "direction": "up-down"}, run=run)
            for mode, (a, b) in ((1, (0.096, 0.4)), (2, (0.57, 0.96)))]


def _timed_job(job) -> dict:
    """run_sweep_job with the CPU time of the worker process."""
    from drillwhirl.study import run_sweep_job

    c0 = time.process_time()
    out = run_sweep_job(job)
    out["cpu_s"] = time.process_time() - c0
    return out


def _warm_worker(jobs) -> None:
    """Run the short warm-up jobs in a worker (imports, kernels loaded from the cache)."""
    from drillwhirl.study import run_sweep_job

    for job in jobs:
        run_sweep_job(replace(job, out=job.out.replace(".nc", f"-{os.getpid()}.nc")))


def part_b(method: str, max_wall: float | None, steps_every: int, outdir: str | None) -> bool:
    from drillwhirl.case import load_case
    from drillwhirl.cluster import close_client, open_client
    from drillwhirl.model.stability import auto_time_step
    from drillwhirl.netcdf import open_dataset
    from drillwhirl.sweep.parallel import run_jobs
    from drillwhirl.study import run_sweep_job

    tmp = outdir or tempfile.mkdtemp(prefix="dw-bench-")
    ch = load_case("paper-two-disc").chain
    dt_auto = auto_time_step(ch, 0.96)
    configs = (("rk4", f"rk4 at the automatic step ({dt_auto * 1e3:.2f} ms): baseline", {"method": "rk4"}),
               (method, f"{method}", {"method": method}),
               ("rk4_half", f"rk4 at half the automatic step ({dt_auto * 5e2:.2f} ms)",
                {"method": "rk4", "dt_s": dt_auto / 2}))
    # compile (or load) the kernels once, so that no worker compiles while being timed
    warm = [replace(_jobs(tmp, "warm-" + tag, run)[0], spec={"start_hz": 0.1, "stop_hz": 0.1, "step_hz": 0.0016,
                                                           "dwell_s": 20.0, "direction": "up"})
            for tag, _, run in configs]
    for job in warm:
        run_sweep_job(job)
    # one cluster of two worker processes for every run, started and warmed up (imports, the
    # kernels loaded from the cache) before any clock starts: the programme's time is that of
    # its two jobs on a running cluster, as the baseline (46 s, the longer job) is
    t0 = time.perf_counter()
    client, cluster = open_client(2, None, 2)
    client.run(_warm_worker, warm)
    start = time.perf_counter() - t0
    print(f"(b) cluster of 2 worker processes started and warmed up in {start:.1f} s (not in the times below)",
          flush=True)
    res = {}
    try:
        for tag, label, run in configs:
            jobs = _jobs(tmp, tag, run, steps_every)
            t0 = time.perf_counter()
            out = run_jobs(_timed_job, jobs, scheduler=cluster.scheduler_address)
            wall = time.perf_counter() - t0
            res[tag] = {"label": label, "wall": wall, "jobs": out, "ds": [open_dataset(j.out) for j in jobs]}
            sim = sum(float(d.dwell_s.values.sum()) for d in res[tag]["ds"])
            print(f"(b) §2 programme, {label}: {sim:,.0f} s simulated, wall {wall:.1f} s on 2 worker processes; "
                  "per job " + ", ".join(f"{o['label']} {o['wall_s']:.1f} s wall / {o['cpu_s']:.1f} s CPU, "
                                         f"{o['integrator_steps']:,} steps" for o in out) + f" (load {_load()})",
                  flush=True)
    finally:
        close_client(client, cluster)
    base, new = res["rk4"], res[method]
    cpu = lambda r: max(o["cpu_s"] for o in r["jobs"])  # noqa: E731 - the longer job decides the wall time
    print(f"    {method} against the baseline: wall {base['wall'] / new['wall']:.2f}x faster "
          f"({new['wall']:.1f} s against {base['wall']:.1f} s); CPU of the longer job "
          f"{cpu(base) / cpu(new):.2f}x ({cpu(new):.1f} s against {cpu(base):.1f} s)")
    good = True
    for ref_tag in ("rk4", "rk4_half"):
        for k, lab in enumerate(("mode 1", "mode 2")):
            rows, ok = compare(res[ref_tag]["ds"][k], new["ds"][k])
            good &= ok
            print(format_table(f"    accuracy criterion, {lab}: {method} against {res[ref_tag]['label']} "
                               f"-> {'holds' if ok else 'FAILS'}", rows))
    for k, lab in enumerate(("mode 1", "mode 2")):     # context: the two references against each other
        rows, ok = compare(res["rk4_half"]["ds"][k], base["ds"][k])
        print(format_table(f"    (context) {lab}: rk4 at the automatic step against rk4 at half of it "
                           f"-> {'holds' if ok else 'fails'}", rows))
    print(f"    issue 14: the programme in <= {TARGET_WALL_S:g} s wall (target <= {GOAL_WALL_S:g} s): "
          f"{new['wall']:.1f} s, {'met' if new['wall'] <= TARGET_WALL_S else 'NOT met'}"
          f"{' (and the target)' if new['wall'] <= GOAL_WALL_S else ''}")
    if max_wall is not None and new["wall"] > max_wall:
        print(f"    MUST FAIL: {method} took {new['wall']:.1f} s wall > {max_wall:g} s")
        good = False
    return good


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--skip-a", action="store_true")
    p.add_argument("--skip-b", action="store_true")
    p.add_argument("--method", default="rk4w", help="the strategy judged in (b) (default rk4w)")
    p.add_argument("--max-wall", type=float, default=None, help="(b): the method's wall time must not exceed this [s]")
    p.add_argument("--steps-every", type=int, default=1, help="(b): coarser programme, K x the speed step (quick look)")
    p.add_argument("--out", default=None)
    a = p.parse_args(argv)
    good = True
    if not a.skip_a:
        good &= part_a()
    if not a.skip_b:
        good &= part_b(a.method, a.max_wall, a.steps_every, a.out)
    print("all musts hold" if good else "A MUST FAILED")
    return 0 if good else 1


if __name__ == "__main__":
    sys.exit(main())
