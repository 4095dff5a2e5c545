"""Benchmark: critical-speed analysis of a 1000-node BHA at 50 weights on bit.

Run:  python benchmarks/bench_critical.py [--nodes 1000] [--wob 50] [--repeat 3]

For each BHA preset refined to about ``--nodes`` nodes, ``critical_sweep`` runs the whole
analysis at ``--wob`` weights on bit (10 ... 90 % of the buoyed weight): the static state
with wall contact (warm-started), the lateral modes about it up to the highest blade-pass
critical frequency of the rpm range, axial and torsional modes, critical speeds and safe
windows.  In the same process it is compared with baselines that solve the same eigen-
problems with general tools:

* ``sparse``: SciPy CSC matrices, ``eigsh`` in shift-invert mode with SuperLU, same count of
  modes, at every weight on bit (the statics are taken from drillwhirl's run);
* ``dense``: ``scipy.linalg.eigh(K, M, subset_by_index)`` on the full matrices, timed at two
  weights on bit and scaled to all of them.

The target is <= 2 s; the script exits 1 if the tangent preset (the first case) misses it or
its frequencies differ from the sparse baseline by more than 1e-5.  The vertical preset (47-50
lateral modes per weight on bit, its long free span) is reported beside it.
"""
from __future__ import annotations

import argparse
import dataclasses
import sys
import time

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
from scipy.sparse.linalg import eigsh

from drillwhirl.beam.banded import band_to_dense
from drillwhirl.beam.profile import lateral_bands
from drillwhirl.bha import bha_beam
from drillwhirl.case import load_case
from drillwhirl.critical import critical_sweep, lateral_supports

CASES = ("bha-12.25in-tangent", "bha-8.5in-vertical")


def _refined(name: str, nodes: int):
    b = load_case(name).bha
    b = dataclasses.replace(b, model=dataclasses.replace(b.model, max_element_length=b.length / (nodes - 1)))
    return b, bha_beam(b).n_nodes


def _matrices(r):
    st = r.state
    fixed = st.fixed.copy()
    fixed[2 * lateral_supports(st, r.convention)] = True
    bands = lateral_bands(st.parts, st.axial_force, fixed, element_stiffness=st.element_stiffness)
    return band_to_dense(bands.K), band_to_dense(bands.M)


def _sparse(results) -> tuple[float, float]:
    t, err = 0.0, 0.0
    for r in results:
        k, m = (sp.csc_matrix(x) for x in _matrices(r))
        n = r.lateral.omega2.size
        t0 = time.perf_counter()
        w = np.sort(eigsh(k, k=n, M=m, sigma=-1.0, which="LM", return_eigenvectors=False))
        t += time.perf_counter() - t0
        err = max(err, float(np.max(np.abs(w / r.lateral.omega2 - 1))))
    return t, err


def _dense(results) -> float:
    picks = [results[0], results[-1]]
    t = 0.0
    for r in picks:
        k, m = _matrices(r)
        t0 = time.perf_counter()
        sla.eigh(k, m, subset_by_index=[0, r.lateral.omega2.size - 1], eigvals_only=True)
        t += time.perf_counter() - t0
    return t / len(picks) * len(results)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--nodes", type=int, default=1000)
    ap.add_argument("--wob", type=int, default=50)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--no-dense", action="store_true", help="skip the (slow) dense baseline")
    args = ap.parse_args()
    ok = True
    for i, name in enumerate(CASES):
        b, nodes = _refined(name, args.nodes)
        wob = np.linspace(0.1, 0.9, args.wob) * b.buoyed_weight
        critical_sweep(b, wob[:2])                                   # warm-up: imports, compiled kernels
        best, res = np.inf, None
        for _ in range(args.repeat):
            t0 = time.perf_counter()
            res = critical_sweep(b, wob)
            best = min(best, time.perf_counter() - t0)
        n_modes = [r.lateral.omega2.size for r in res]
        t_sparse, err = _sparse(res)
        print(f"{name}: {nodes} nodes, {args.wob} weights on bit, {min(n_modes)}-{max(n_modes)} lateral modes "
              f"per weight on bit (up to the 6x blade-pass frequency of 250 rpm), best of {args.repeat}")
        print(f"  drillwhirl critical_sweep (statics + modes + critical speeds) : {best:8.3f} s")
        print(f"  baseline scipy.sparse eigsh + SuperLU, lateral modes only      : {t_sparse:8.3f} s"
              f"   ratio x{t_sparse / best:5.2f}")
        if not args.no_dense:
            t_dense = _dense(res)
            print(f"  baseline dense scipy.linalg.eigh (2 timed, scaled)              : {t_dense:8.3f} s"
                  f"   ratio x{t_dense / best:5.1f}")
        print(f"  max relative difference of omega^2 vs the sparse baseline     : {err:.1e}")
        met = best <= 2.0 and err < 1e-5
        print(f"  target <= 2 s: {'met' if met else 'MISSED'} ({best / args.wob * 1e3:.0f} ms per weight on bit)"
              + ("" if i == 0 else " -- informative: its 50 modes per weight on bit set the cost"))
        if i == 0:
            ok &= met
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
