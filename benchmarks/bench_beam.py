"""Benchmark: first five bending frequencies of the paper's string at 100 hook loads.

Run:  python benchmarks/bench_beam.py [--elements N] [--hook-loads N]

Compares, in the same process,

* baseline: for every hook load, assemble the string from scratch and call
  ``scipy.linalg.eigh(K, M)`` on the full free-DOF matrices (all eigenpairs);
* drillwhirl: ``frequency_sweep`` -- matrices assembled once, K(H) = Ke + Kg0 + H Kg1
  transformed by the Cholesky factor of M, then per hook load a partial ``syevr``
  solve for the first five pairs (with and without mode vectors), and the alternative
  single batched ``numpy.linalg.eigh`` over all hook loads.

The target is <= 1 s for 100 hook loads; the script exits 1 if it is missed.
"""
from __future__ import annotations

import argparse
import sys
import time

import numpy as np
import scipy.linalg as sla

from drillwhirl.beam import assemble, frequency_sweep
from drillwhirl.case import load_string


def _best(fn, repeat=5):
    best = np.inf
    out = None
    for _ in range(repeat):
        t = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t)
    return best, out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--elements", type=int, default=20)
    ap.add_argument("--hook-loads", type=int, default=100)
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()

    string = load_string("paper-drillstring")
    h = np.linspace(1.5e6, 4.0e6, args.hook_loads)

    def baseline():
        out = np.empty((h.size, 5))
        for i, hh in enumerate(h):
            a = assemble(string, hh, elements=args.elements)
            out[i] = sla.eigh(a.K, a.M, eigvals_only=True)[:5]
        return out

    def fast_vectors():
        return frequency_sweep(string, h, 5, elements=args.elements).omega2

    def fast_values():
        return frequency_sweep(string, h, 5, elements=args.elements, vectors=False).omega2

    def fast_batched():
        return frequency_sweep(string, h, 5, elements=args.elements, solver="batched").omega2

    frequency_sweep(string, h[:2], 5, elements=args.elements)  # warm-up (imports, BLAS)
    t0, ref = _best(baseline, args.repeat)
    t1, w1 = _best(fast_vectors, args.repeat)
    t2, w2 = _best(fast_values, args.repeat)
    t3, w3 = _best(fast_batched, args.repeat)
    err = max(np.abs(w - ref).max() for w in (w1, w2, w3)) / np.abs(ref).max()
    n_free = assemble(string, 0.0, elements=args.elements).K.shape[0]
    print(f"paper-drillstring, {args.elements} elements ({n_free} free DOFs), "
          f"{h.size} hook loads, first 5 frequencies, best of {args.repeat}")
    print(f"  baseline  per-hook-load assembly + scipy.linalg.eigh : {t0 * 1e3:9.2f} ms")
    print(f"  drillwhirl frequency_sweep (with mode vectors)       : {t1 * 1e3:9.2f} ms"
          f"   speed-up x{t0 / t1:6.1f}")
    print(f"  drillwhirl frequency_sweep (frequencies only)        : {t2 * 1e3:9.2f} ms"
          f"   speed-up x{t0 / t2:6.1f}")
    print(f"  drillwhirl frequency_sweep (solver='batched')        : {t3 * 1e3:9.2f} ms"
          f"   speed-up x{t0 / t3:6.1f}")
    print(f"  max relative difference of omega^2 vs baseline       : {err:.1e}")
    ok = t1 <= 1.0 and err < 1e-8
    print("  target <= 1 s:", "met" if ok else "MISSED")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
