"""Internals of the integrators: named tableaus and the method registry, the code
generator of the specialised kernels, and located events on a problem with a known
crossing time (through the generic kernels and through a specialised module).

The declared orders themselves are fitted in ``tests/test_core_integrators.py``; here we
only check that that fit covers every registered method against the registry's orders.
"""
import ast
import hashlib
import importlib
import inspect
import math
import pkgutil
import copy
import sys
import textwrap

import numpy as np
import pytest
from numba import njit
from numba.core.registry import CPUDispatcher

from drillwhirl.integrate import kernels, solver as solve_mod, specialise, steps, tableaus
from drillwhirl.integrate.solver import Problem, SolverOptions, solve
from drillwhirl.integrate.tableaus import METHOD_ORDER, TABLEAUS, ExplicitTableau, RosenbrockTableau

DECLARED = {"rk4": (4, None), "dopri5": (5, 4), "rosw3": (3, 2), "rodas5": (5, 4), "rk4r": (4, None), "rk4w": (3, 2)}


# ----------------------------------------------------------------------------- tableaus
def test_tableaus_are_named_and_carry_their_orders():
    assert set(TABLEAUS) == set(DECLARED)
    for name, tab in TABLEAUS.items():
        assert isinstance(tab, (ExplicitTableau, RosenbrockTableau)), name
        assert (tab.order, tab.embedded_order) == DECLARED[name], name
        assert METHOD_ORDER[name] == tab.order
    for name in ("rosw3", "rodas5"):
        tab = TABLEAUS[name]
        assert isinstance(tab, RosenbrockTableau)
        ns = tab.m.size
        assert tab.a.shape == tab.c.shape == (ns, ns)
        assert tab.e.shape == tab.stage_c.shape == tab.d.shape == (ns,)
        assert isinstance(tab.gamma, float)


def test_one_registry_of_methods():
    assert solve_mod.METHODS == tuple(TABLEAUS) == ("rk4", "dopri5", "rosw3", "rodas5", "rk4r", "rk4w")
    assert solve_mod.METHOD_ORDER is tableaus.METHOD_ORDER
    assert tableaus.ROSENBROCK_TABLEAUS == {k: TABLEAUS[k] for k in ("rosw3", "rodas5")}
    for name, (order, _) in DECLARED.items():
        kw = {"dt": 1e-3} if name in tableaus.GRID_METHODS else {}
        assert SolverOptions(name, **kw).order == order


def test_order_fit_covers_every_registered_method():
    """tests/test_core_integrators.py fits the convergence slope of every method against
    ``METHOD_ORDER`` (the registry's declared orders): it must cover them all."""
    core = importlib.import_module("test_core_integrators")
    assert core.METHOD_ORDER is tableaus.METHOD_ORDER
    assert set(core.STEPS) == set(TABLEAUS)
    marks = [m for m in core.test_declared_order_on_smooth_contact.pytestmark if m.name == "parametrize"]
    assert sorted(marks[0].args[1]) == sorted(TABLEAUS)


@njit
def _osc_rhs(t, u, args, du):
    du[0] = u[1]
    du[1] = -math.sin(u[0]) + 0.3 * math.cos(t)


def _tableau_step(tab, t, u, h):
    """A textbook explicit Runge-Kutta step from the Butcher tableau (NumPy)."""
    s = tab.b.size
    k = np.zeros((s, u.size))
    for i in range(s):
        ui = u + h * (tab.a[i, :i] @ k[:i])
        _osc_rhs(t + tab.c[i] * h, ui, (), k[i])
    return u + h * (tab.b @ k), (h * (tab.e @ k) if tab.e is not None else None)


def test_explicit_tableaus_are_what_the_kernels_compute():
    """RK4 and DOPRI5 bake their coefficients into steps.py: the compiled steps agree with
    the registered tableaus (to rounding)."""
    t, u, h = 0.3, np.array([0.7, -0.2]), 0.05
    f0 = np.empty(2)
    _osc_rhs(t, u, (), f0)
    B = np.empty((7, 2))
    out, err, f1 = np.empty(2), np.empty(2), np.empty(2)
    no = kernels.no_wprep, kernels.no_wsolve
    work, tab = np.zeros((1, 1, 1)), TABLEAUS["rosw3"]
    for name, code in (("rk4", steps.RK4), ("dopri5", steps.DOPRI5)):
        assert steps._step(code, _osc_rhs, *no, (), work, tab, t, u, f0, h, B, out, err, f1)
        ref, ref_err = _tableau_step(TABLEAUS[name], t, u, h)
        np.testing.assert_allclose(out, ref, rtol=0, atol=1e-15)
        if ref_err is not None:
            np.testing.assert_allclose(err, ref_err, rtol=1e-9, atol=1e-19)


# ----------------------------------------------------------------------------- specialise
def _kernels_of_package():
    """Every njit function of the integrate package with a callable parameter."""
    found = {}
    for info in pkgutil.iter_modules(importlib.import_module("drillwhirl.integrate").__path__):
        mod = importlib.import_module(f"drillwhirl.integrate.{info.name}")
        for name, obj in vars(mod).items():
            if isinstance(obj, CPUDispatcher) and obj.py_func.__module__ == mod.__name__:
                params = inspect.signature(obj.py_func).parameters
                if set(params) & set(specialise.CALLABLES):
                    found[name] = [p for p in params if p not in specialise.CALLABLES]
    return found


def test_specialise_rewrites_every_kernel():
    text = specialise._source("drillwhirl.model.dynamics")
    tree = ast.parse(text)
    defs = {n.name: [a.arg for a in n.args.args] for n in tree.body if isinstance(n, ast.FunctionDef)}
    expected = _kernels_of_package()
    assert {"run_rk4", "run_adaptive", "_step", "_illinois", "_locate", "_land"} <= set(expected)
    clones = {k: v for k, v in defs.items() if "__" in k}
    assert {k: v for k, v in defs.items() if k not in clones} == expected
    # rk4w's W step: the Rosenbrock step bound to the model's contact-frame callables
    # and the RK4 step with the model's inline right-hand side for its stages
    assert clones == {"_rb_step__chart_rhs_chart_wprep_chart_wsolve": expected["_rb_step"],
                      "_rk4_step__rhs_stage": expected["_rk4_step"]}
    def called(name):
        clone = next(n for n in tree.body if isinstance(n, ast.FunctionDef) and n.name == name)
        return {c.func.id for c in ast.walk(clone) if isinstance(c, ast.Call) and isinstance(c.func, ast.Name)}
    w = called("_rb_step__chart_rhs_chart_wprep_chart_wsolve")
    assert {"chart_rhs", "chart_wprep", "chart_wsolve"} <= w and not {"rhs", "wprep", "wsolve"} & w
    assert "rhs_stage" in called("_rk4_step__rhs_stage") and "rhs" not in called("_rk4_step__rhs_stage")
    # every generated function but the solver's entry points is compiled without a CPython wrapper
    for node in tree.body:
        if isinstance(node, ast.FunctionDef):
            wrapperless = any("no_cpython_wrapper=True" in ast.unparse(d) for d in node.decorator_list)
            assert wrapperless == (node.name not in specialise.ENTRY_POINTS), node.name
    for node in tree.body:
        if isinstance(node, ast.FunctionDef):
            assert any("cache=True" in ast.unparse(d) for d in node.decorator_list), node.name
    S = specialise.specialise("drillwhirl.model.dynamics")
    assert set(expected) <= set(vars(S))


def _defs(*sources):
    return {n.name: n for n in (ast.parse(s).body[0] for s in sources)}


def test_specialise_refuses_a_callable_passed_under_another_name():
    kernels = _defs("def f(rhs, x):\n    g(x, my_rhs)\n", "def g(x, rhs):\n    rhs(x)\n")
    with pytest.raises(RuntimeError, match="another name"):
        specialise._Strip(kernels, {}).visit(kernels["f"])
    kernels = _defs("def f(rhs, x):\n    helper(rhs, x)\n")
    with pytest.raises(RuntimeError, match="not a kernel"):
        specialise._Strip(kernels, {}).visit(kernels["f"])


def test_specialise_clones_a_kernel_called_with_other_callables():
    kernels = _defs("def f(rhs, chart_rhs, x):\n    g(chart_rhs, x)\n    g(rhs, x)\n", "def g(rhs, x):\n    rhs(x)\n")
    clones = {}
    f = specialise._Strip(kernels, clones).visit(copy.deepcopy(kernels["f"]))
    assert ast.unparse(f).splitlines()[1:] == ["    g__chart_rhs(x)", "    g(x)"]
    assert list(clones) == ["g__chart_rhs"]
    g = specialise._Strip(kernels, clones).visit(clones["g__chart_rhs"])
    assert ast.unparse(g).splitlines()[1:] == ["    chart_rhs(x)"]
    assert [a.arg for a in g.args.args] == ["x"]


# ----------------------------------------------------------------------------- events
BOUNCE_SOURCE = '''
"""A ball dropped on a stiff floor (test model of tests/test_integrate_internals.py)."""
from numba import njit

G = 9.81       # gravity (m/s^2)
K = 1.0e4      # floor stiffness per unit mass (1/s^2)


@njit
def rhs(t, u, args, du):
    mode = args[0]
    du[0] = u[1]
    du[1] = -G - (K * u[0] if mode[0] > 0.0 else 0.0)


@njit
def switch(t, u, args, g):
    g[0] = -u[0]          # > 0 while the ball is below the floor


@njit
def freeze(t, u, g, args):
    mode, log = args
    mode[0] = 1.0 if g[0] > 0.0 else 0.0
    n = int(log[0, 0]) + 1            # row 0 counts the calls; row n: (t, x, v)
    if n < log.shape[0]:
        log[n, 0], log[n, 1], log[n, 2] = t, u[0], u[1]
        log[0, 0] = n


@njit
def guard(t, u, args):
    return -1


@njit
def wprep(t, u, f, hg, args, work, dfdt):
    k = K if args[0][0] > 0.0 else 0.0     # J = [[0, 1], [-k, 0]]; work[0] = (I - hg J)^-1
    det = 1.0 + hg * hg * k
    M = work[0]
    M[0, 0], M[0, 1], M[1, 0], M[1, 1] = 1.0 / det, hg / det, -hg * k / det, 1.0 / det
    dfdt[0] = 0.0
    dfdt[1] = 0.0
    return True


@njit
def wsolve(work, r, out, args):
    M = work[0]
    out[0] = M[0, 0] * r[0] + M[0, 1] * r[1]
    out[1] = M[1, 0] * r[0] + M[1, 1] * r[1]


# rk4w: the identity chart, and W steps of 50 ms in free flight (exact there: a parabola)
@njit
def chart(t, u, f, args, v, fv, direction):
    v[0], v[1] = u[0], u[1]
    if direction > 0:
        fv[0], fv[1] = f[0], f[1]


@njit
def chart_step(t, u, f, args):
    return 0.05 if args[0][0] <= 0.0 else 0.0


chart_rhs = rhs
chart_wprep = wprep
chart_wsolve = wsolve
'''
BOUNCE_MODULE = "drillwhirl_test_bounce_" + hashlib.sha256(BOUNCE_SOURCE.encode()).hexdigest()[:8]
X0 = 1.0


@pytest.fixture(scope="module")
def bounce(tmp_path_factory):
    d = tmp_path_factory.mktemp("bounce")
    (d / f"{BOUNCE_MODULE}.py").write_text(textwrap.dedent(BOUNCE_SOURCE))
    sys.path.insert(0, str(d))
    try:
        yield importlib.import_module(BOUNCE_MODULE)
    finally:
        sys.path.remove(str(d))


def _bounce_problem(m, module):
    args = (np.zeros(1), np.zeros((8, 3)))
    return Problem(rhs=m.rhs, switch=m.switch, guard=m.guard, freeze=m.freeze, args=args, n_switch=1,
                   scale=np.ones(2), wprep=m.wprep, wsolve=m.wsolve, work=np.zeros((1, 2, 2)), module=module,
                   chart=m.chart, chart_step=m.chart_step, chart_rhs=m.chart_rhs, chart_wprep=m.chart_wprep,
                   chart_wsolve=m.chart_wsolve)


def _exact_events(m):
    """Onset t1 = sqrt(2 x0 / G) at speed v1 = -G t1; in contact x'' = -G - K x, so
    x(τ) = x_e (1 - cos ωτ) + (v1/ω) sin ωτ with x_e = -G/K, which is zero again at
    tan(ωτ/2) = -v1 / (ω x_e)."""
    t1 = math.sqrt(2 * X0 / m.G)
    v1 = -m.G * t1
    w = math.sqrt(m.K)
    tau = 2 / w * (math.pi + math.atan(-v1 / (w * (-m.G / m.K))))
    return t1, v1, t1 + tau


@pytest.mark.parametrize("path", ["generic", "specialised"])
@pytest.mark.parametrize("options", [SolverOptions("rk4", dt=1e-3), SolverOptions("dopri5", rtol=1e-10, atol=1e-10),
                                     SolverOptions("rodas5", rtol=1e-10, atol=1e-10), SolverOptions("rk4w", dt=1e-3)],
                         ids=lambda o: o.method)
def test_events_land_on_a_known_crossing(bounce, path, options):
    prob = _bounce_problem(bounce, None if path == "generic" else BOUNCE_MODULE)
    t1, v1, t2 = _exact_events(bounce)
    tr = solve(prob, 0.0, np.array([X0, 0.0]), 0.6, 50.0, options)
    assert tr.status == 0 and tr.n_done == 30
    log = prob.args[1]
    assert int(log[0, 0]) == 3 and tr.stats["located_events"] == 2     # start, onset, release
    (t_on, x_on, v_on), (t_off, x_off, v_off) = log[2], log[3]
    # the redone step ends on the crossing of its own solution (x = 0) ...
    assert abs(x_on) < 1e-12 and abs(x_off) < 1e-12
    # ... which for free fall is the exact one (every method here is exact for a parabola)
    assert abs(t_on - t1) < 1e-12 and abs(v_on - v1) < 1e-10
    # the release follows the numerical oscillation in contact (rk4 at ωh = 0.1: ~3e-8 s)
    assert abs(t_off - t2) < (1e-7 if options.method in ("rk4", "rk4w") else 1e-10)
    assert v_off > 0.0
    if options.method == "rk4w":
        # its W steps (free flight) were taken, the one across the onset discarded and redone by RK4
        assert tr.stats["rejected_steps"] >= 1
        assert tr.stats["accepted_steps"] < 0.3 * 0.6 / 1e-3


def test_a_model_without_rhs_stage_gets_its_rhs_for_the_rk4_stages(bounce):
    """rhs_stage is optional (specialise.SAME_AS): the bounce model defines none, so its
    rhs is bound under that name, and the generic path passes rhs (the rk4 runs above
    land on the exact crossing through both)."""
    assert not hasattr(bounce, "rhs_stage")
    text = specialise._source(BOUNCE_MODULE)
    assert f"from {BOUNCE_MODULE} import rhs as rhs_stage" in text.splitlines()
    defaults = next(line for line in text.splitlines() if line.startswith("from drillwhirl.integrate.kernels"))
    assert "rhs_stage" not in defaults
    assert _bounce_problem(bounce, None).rhs_stage is None


def test_specialised_module_is_rewritten_for_a_new_model_source(bounce, tmp_path):
    """The generated file embeds a fingerprint of the model source, so editing the model
    rewrites it (and Numba, which checks only that file's stamp, recompiles)."""
    name = BOUNCE_MODULE + "_edited"
    src = tmp_path / f"{name}.py"
    src.write_text(BOUNCE_SOURCE)
    sys.path.insert(0, str(tmp_path))
    try:
        first = specialise._specialise.__wrapped__(name).__file__
        text = open(first).read()
        assert text == specialise._source(name)
        assert hashlib.sha256(BOUNCE_SOURCE.encode()).hexdigest()[:16] in text
        src.write_text(BOUNCE_SOURCE + "# edited\n")
        second = specialise._specialise.__wrapped__(name).__file__
        assert second == first and open(second).read() != text
    finally:
        sys.path.remove(str(tmp_path))
