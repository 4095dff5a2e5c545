"""Cost of one integrator step against the cost of the model's right-hand side (issue 14).

The steps of the fixed-grid methods are a few evaluations of the right-hand side plus
the driver's bookkeeping (switching functions, diagnostics, the copies of the state).
This script measures, in this process, on the paper's two-disc model:

* the right-hand side alone: ``dynamics.rhs`` called in a compiled loop (the baseline);
* the step of ``rk4`` (4 right-hand sides), ``rk4r`` and ``rk4w`` (W steps of 4 stages,
  a 6×6 LU per pushing disc and the chart maps) in free flight (0.25 Hz, no contact) and
  in rolling contact (0.25 Hz, backward whirl), over ``--duration`` seconds each;

and prints µs per step and the step's cost in right-hand sides.  Must: an ``rk4`` step
costs at most ``MAX_RK4_RHS`` right-hand sides.  That is the figure a per-call overhead
shows in: before the kernels stopped reference counting in the step loop, an rk4 step
cost 1.8 µs, ~70 right-hand sides, 43 % of it in ``NRT_incref``/``NRT_decref``
(``perf``); after, 0.5 µs.

    python benchmarks/bench_step.py [--duration S]

Exit status 1 when a must fails.
"""
from __future__ import annotations

import argparse
import math
import sys
import time

import numpy as np

MAX_RK4_RHS = 30.0     # rk4 step / rhs evaluation at most (measured ~12-18 after the fix, ~70 before)


def _rhs_cost(prob, u0, calls: int = 2_000_000) -> float:
    """Seconds per evaluation of the model's rhs, in a compiled loop that changes the state
    at every call (so that nothing is hoisted out of it).  The loop calls ``rhs_stage``,
    the same function compiled inline, as the RK4 step's stages do: the figure is the
    right-hand side's arithmetic, not the cost of a call (a call of ``rhs`` that LLVM does
    not inline keeps the reference counts of ``args``: 45 against 28 ns measured)."""
    from numba import njit

    from drillwhirl.model import dynamics as dyn

    @njit
    def loop(n, u, args, du):
        s = 0.0
        for k in range(n):
            u[0] += 1e-15
            dyn.rhs_stage(0.0, u, args, du)
            s += du[3]
        return s

    u = u0.copy()
    du = np.empty_like(u)
    loop(10, u, prob.args, du)
    best = math.inf
    for _ in range(3):
        t0 = time.perf_counter()
        loop(calls, u, prob.args, du)
        best = min(best, (time.perf_counter() - t0) / calls)
    return best


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--duration", type=float, default=2000.0, help="simulated seconds per run [s]")
    a = ap.parse_args(argv)

    from drillwhirl.case import load_case
    from drillwhirl.integrate.solver import SolverOptions, solve
    from drillwhirl.model import dynamics as dyn
    from drillwhirl.model.initial import initial_state
    from drillwhirl.model.stability import auto_time_step

    ch = load_case("paper-two-disc").chain
    f = 0.25
    prob = dyn.make_problem(ch, frequency_hz=5 * f)
    dyn.set_drive(prob.args, 0.0, 0.0, 2 * math.pi * f, 0.0)
    dt = auto_time_step(ch, f)
    rhs_s = _rhs_cost(prob, initial_state(ch, f, "backward-whirl"))
    print(f"two-disc model at {f} Hz, dt {dt * 1e3:.2f} ms; rhs call {rhs_s * 1e9:.0f} ns (baseline)")
    print(f"    {'regime':16s} {'method':6s} {'steps':>9s} {'us/step':>8s} {'rhs/step':>9s} {'in rhs':>8s}")
    good = True
    for regime, init in (("free flight", None), ("rolling contact", "backward-whirl")):
        u0 = initial_state(ch, f, init) if init else initial_state(ch, f)
        for method in ("rk4", "rk4r", "rk4w"):
            opts = SolverOptions(method, dt=dt)
            solve(prob, 0.0, u0, 1.0, 20, opts)         # compile / load the cache
            best = math.inf
            for _ in range(3):
                t0 = time.perf_counter()
                tr = solve(prob, 0.0, u0, a.duration, 20, opts)
                best = min(best, time.perf_counter() - t0)
            steps = tr.stats["accepted_steps"]
            per = best / steps
            ratio = per / rhs_s
            evals = tr.stats["rhs_evaluations"] / steps
            fine = method != "rk4" or ratio <= MAX_RK4_RHS
            good &= fine
            print(f"    {regime:16s} {method:6s} {steps:9d} {per * 1e6:8.3f} {ratio:9.1f} {evals:8.2f}"
                  f"{'' if fine else f'   FAILED (> {MAX_RK4_RHS:g})'}")
    print("rhs/step: the step's cost in calls of rhs; in rhs: the rhs evaluations the step makes")
    return 0 if good else 1


if __name__ == "__main__":
    sys.exit(main())
