"""Cold start: the compilation a first ``drillwhirl reproduce`` pays (issue 14).

``reproduce`` compiles the integration kernels once, in the driver, before its workers
start (:func:`drillwhirl.study.jobs.compile_kernels`: a 20 s hold of ``paper-two-disc``,
which also compiles the observer); the workers and every later run load them from the
Numba cache.  This script runs that call in fresh processes:

* **cold**: each with an empty ``NUMBA_CACHE_DIR`` of its own (a fresh install);
* **warm**: the same call again on the cache the cold run left (the baseline: imports,
  cache loading and the 20 s hold itself).

and prints the seconds spent compiling, summed over the outermost ``numba:compile``
events of the process (exact: Numba's own compile events, not a difference of wall
times), the largest kernels by their own (exclusive) compile time, and the cold/warm
wall-time ratio.  Must: at most ``MAX_COMPILE_S`` seconds of compilation (the smallest
of ``--repeats`` cold runs: the machine's speed varies by 20 % or more from run to run).

    python benchmarks/bench_compile.py [--repeats N]

Exit status 1 when the must fails.
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile

MAX_COMPILE_S = 15.0

_CHILD = r"""
import json, time
from collections import defaultdict
from numba.core import event
stack, outer, own = [], [0.0], defaultdict(float)
class _Compiles(event.Listener):
    def on_start(self, ev):
        stack.append([time.perf_counter(), 0.0])
    def on_end(self, ev):
        t0, inner = stack.pop()
        d = time.perf_counter() - t0
        f = ev.data["dispatcher"].py_func
        own[f.__module__.rsplit(".", 1)[-1] + "." + f.__name__] += d - inner
        if stack:
            stack[-1][1] += d
        else:
            outer[0] += d
event.register("numba:compile", _Compiles())
t0 = time.perf_counter()
import warnings
warnings.simplefilter("ignore")
from drillwhirl.study.jobs import compile_kernels
compile_kernels()
print(json.dumps({"wall_s": time.perf_counter() - t0, "compile_s": outer[0], "own": own}))
"""


def _run(cache: str) -> dict:
    env = dict(os.environ, NUMBA_CACHE_DIR=cache)
    out = subprocess.run([sys.executable, "-c", _CHILD], env=env, capture_output=True, text=True, check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def verdict(cold: list[dict], warm: list[dict], limit_s: float = MAX_COMPILE_S) -> bool:
    """The must: the fastest of the cold runs compiled at most ``limit_s`` seconds, and no
    warm run compiled anything (every kernel loaded from the cache).  ``cold`` and
    ``warm`` are the runs' records (``compile_s`` [s] each)."""
    if not cold or len(warm) != len(cold):
        raise ValueError(f"verdict needs one warm run per cold run, got {len(cold)} cold and {len(warm)} warm")
    return min(r["compile_s"] for r in cold) <= limit_s and all(w["compile_s"] == 0.0 for w in warm)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--repeats", type=int, default=3, help="cold runs (each on an empty cache) [-]")
    a = ap.parse_args(argv)
    cold, warm = [], []
    for k in range(a.repeats):
        with tempfile.TemporaryDirectory(prefix="dw-cold-") as cache:
            cold.append(_run(cache))
            warm.append(_run(cache))
        print(f"run {k + 1}: cold {cold[-1]['wall_s']:6.2f} s wall, {cold[-1]['compile_s']:6.2f} s compiling; "
              f"warm {warm[-1]['wall_s']:6.2f} s wall, {warm[-1]['compile_s']:5.2f} s compiling", flush=True)
    best = min(range(a.repeats), key=lambda k: cold[k]["compile_s"])
    print("\nown compile time of the largest kernels (the fastest cold run):")
    for name, s in sorted(cold[best]["own"].items(), key=lambda kv: -kv[1])[:8]:
        print(f"  {s:6.2f} s  {name}")
    ratio = cold[best]["wall_s"] / warm[best]["wall_s"]
    c = cold[best]["compile_s"]
    ok = verdict(cold, warm)
    print(f"\ncold/warm wall ratio {ratio:.2f} (warm: imports, cache loading and the 20 s hold)")
    every = ", ".join(f"{r['compile_s']:.1f}" for r in cold)
    print(f"issue 14: the cold start compiles <= {MAX_COMPILE_S:.0f} s, and a warm start nothing: "
          f"{c:.2f} s (smallest of {a.repeats}; all: {every}), "
          f"warm {max(w['compile_s'] for w in warm):.2f} s -> {'met' if ok else 'NOT met'}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
