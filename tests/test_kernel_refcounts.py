"""The functions called once or more per integrator step do no reference counting.

Numba keeps the reference counts of every array a compiled function holds across a call
whose callee can report an error, around a view made in a loop, and before an early
``return``; the model's ``args`` holds ~36 arrays, so such a function pays ~100 atomic
operations per call.  That was 43 % of an RK4 run (``perf``: ``NRT_incref`` and
``NRT_decref``) before the kernels were written to avoid it (``docs/physics.md``, "What a
step costs"; ``benchmarks/bench_step.py`` measures the speed).  This test fixes the
property itself, not a time: a fresh compilation of each per-step function, for the
argument types the drivers pass, has no ``NRT_incref`` in its LLVM body.  An early
return, a view in a loop or a non-inlined call in one of them makes it fail (checked by
hand: restoring the early ``return False`` of ``_rb_step`` fails the second test)."""
from __future__ import annotations

import math
import re
import sys

import numpy as np
import pytest
from numba import typeof, types

from drillwhirl._jit import njit
from drillwhirl.integrate.solver import _PLACEHOLDER, SolverOptions, solve
from drillwhirl.model import chart, dynamics as dyn
from drillwhirl.model.initial import initial_state

F64 = types.float64
SPECIALISED = "drillwhirl_kernels_drillwhirl_model_dynamics"


def _increfs(py_func, sig, **options) -> int:
    f = njit(**options)(py_func)        # a fresh dispatcher: compiled here, never from the cache
    f.compile(sig)
    ir = f.inspect_llvm(f.signatures[0])
    body = re.findall(r"define [^\n]*\n(.*?)\n}\n", ir, re.S)[0]      # the function itself, not its callees
    return body.count("NRT_incref")


@pytest.fixture(scope="module")
def kernel_types(paper_chain):
    prob = dyn.make_problem(paper_chain, frequency_hz=1.25)
    dyn.set_drive(prob.args, 0.0, 0.0, 2 * math.pi * 0.25, 0.0)
    u0 = initial_state(paper_chain, 0.25, "backward-whirl")
    solve(prob, 0.0, u0, 0.1, 20, SolverOptions("rk4w", dt=3e-3))      # the specialised module, imported
    tab = _PLACEHOLDER
    v = np.zeros(u0.size)
    B = np.zeros((tab.m.size + 4, u0.size))
    return {"args": typeof(prob.args), "work": typeof(prob.work), "tab": typeof(tab), "v": typeof(v),
            "Us": typeof(B[:tab.m.size]), "g": typeof(np.zeros(2 * paper_chain.n))}


def test_the_models_per_step_callables_hold_no_reference_counts(kernel_types):
    a, v, g = kernel_types["args"], kernel_types["v"], kernel_types["g"]
    fm = {"fastmath": {"contract", "arcp", "nsz"}}
    cases = {"rhs": (dyn.rhs, (F64, v, a, v), fm), "switch": (dyn.switch, (F64, v, a, g), {}),
             "monitor": (dyn.monitor, (F64, F64, v, g, a), {}), "step_limit": (dyn.step_limit, (F64, v, a), {}),
             "chart_step": (chart.chart_step, (F64, v, v, a), {}),
             "chart_wprep": (chart.chart_wprep, (F64, v, v, F64, a, kernel_types["work"], v), {}),
             "chart_wsolve": (chart.chart_wsolve, (kernel_types["work"], v, v, a), {})}
    counts = {name: _increfs(f.py_func, sig, **opt) for name, (f, sig, opt) in cases.items()}
    assert counts == dict.fromkeys(cases, 0), counts


def test_the_drivers_per_step_kernels_hold_no_reference_counts(kernel_types):
    """The RK4 step and the W step (the ROS34PW2 step bound to the chart callables, as the
    fixed-grid driver calls it), from the specialised module of the model."""
    mod = sys.modules[SPECIALISED]
    a, v, w, tab, Us = (kernel_types[k] for k in ("args", "v", "work", "tab", "Us"))
    cases = {"_rk4_step__rhs_stage": (mod._rk4_step__rhs_stage, (a, F64, v, v, F64, v, v, v, v, v)),
             "_rb_step__chart_rhs_chart_wprep_chart_wsolve":
                 (mod._rb_step__chart_rhs_chart_wprep_chart_wsolve, (a, w, tab, F64, v, v, F64, Us, v, v, v, v, v, v)),
             "_crossed": (mod._crossed, (kernel_types["g"], kernel_types["g"]))}
    counts = {name: _increfs(f.py_func, sig) for name, (f, sig) in cases.items()}
    assert counts == dict.fromkeys(cases, 0), counts
