"""The named kernel interface (model/layout.py) and the one copy of the contact laws.

* The state layout helper names the same components in Python (one state, a sample
  array) and in compiled code; the argument bundle is named after the model's
  quantities; the drive is rewritten in place.
* The right-hand side, its exact Jacobian and the diagnostics call the compiled laws of
  contact/laws.py: the Jacobian written by ``wprep``'s blocks matches a central finite
  difference of ``rhs`` in sliding and in rolling contact, for the default law
  parameters and after changing V_0 and μ_d -- the two move together, and the check is
  sharp enough to tell the two parameter sets apart.  The rhs has no tanh of its own.
* A second process loads the compiled rhs from the disk cache (the named tuples are
  module-level classes, so Numba finds their signature again).
"""
import inspect
import math
import os
import subprocess
import sys

import numpy as np
import pytest

from drillwhirl.contact import laws
from drillwhirl.model import dynamics as dyn
from drillwhirl.model import jacobian, observe
from drillwhirl.model.layout import (DiscTable, Drive, KernelArgs, StateOffsets, StateParts, StepRule, disc_count,
                                     split_state, state_offsets, state_size)

N = 2
OMEGA = 2 * math.pi * 0.25
ALPHA = 2 * math.pi * 0.01
T = 3.0
DISC_PARTS = ("x", "y", "theta", "vx", "vy", "theta_rate")


# ----------------------------------------------------------------------------- layout
def test_split_state_names_the_layout_of_one_state_and_of_samples():
    u = np.arange(state_size(3), dtype=float)
    p = split_state(u)
    assert isinstance(p, StateParts) and disc_count(u.size) == 3
    for k, name in enumerate(DISC_PARTS):
        np.testing.assert_array_equal(getattr(p, name), u[3 * k:3 * k + 3])
    assert float(p.friction_work) == 18.0 and float(p.other_work) == 19.0
    p.theta_rate[:] -= 1.0                       # views: writes go to the state
    p.other_work[...] = -1.0
    assert u[15] == 14.0 and u[19] == -1.0
    U = np.arange(4 * state_size(3), dtype=float).reshape(4, -1)
    P = split_state(U)
    assert P.vy.shape == (4, 3) and P.friction_work.shape == (4,)
    np.testing.assert_array_equal(P.vy, U[:, 12:15])
    np.testing.assert_array_equal(P.friction_work, U[:, 18])
    with pytest.raises(ValueError):
        disc_count(13)


def test_compiled_state_offsets_match_split_state():
    n = 3
    u = np.arange(state_size(n), dtype=float)
    o, p = state_offsets(n), split_state(u)         # the compiled twin, called from Python
    assert isinstance(o, StateOffsets) and o._fields == StateParts._fields
    for name in DISC_PARTS:
        np.testing.assert_array_equal(u[getattr(o, name):getattr(o, name) + n], getattr(p, name))
    assert u[o.friction_work] == p.friction_work and u[o.other_work] == p.other_work


def test_args_are_named_after_the_model(paper_chain):
    args = dyn.pack(paper_chain)
    assert isinstance(args, KernelArgs)
    # the parameters are records with one named field per quantity (a kernel reads tab[i].clearance)
    for rec, fields, n in ((args.table, DiscTable, N), (args.drive, Drive, 1), (args.steps, StepRule, 1)):
        assert rec.dtype.names == fields._fields and rec.shape == (n,) and rec.dtype.isalignedstruct
        assert all(rec.dtype[f] == np.float64 for f in fields._fields)
    tab, ch, c = args.table, paper_chain, paper_chain.contact
    for name in ("lateral_mass", "unbalance", "torsional_inertia", "phase", "lateral_damping", "torsional_damping",
                 "radius", "clearance"):
        np.testing.assert_array_equal(getattr(tab, name), getattr(ch, name))
    for name, law in (("contact_stiffness", "stiffness"), ("contact_damping", "damping"), ("friction", "friction"),
                      ("slip_velocity", "slip_velocity")):
        np.testing.assert_array_equal(getattr(tab, name), np.full(N, getattr(c, law)))
    np.testing.assert_array_equal(tab.inv_slip_velocity, 1.0 / tab.slip_velocity)
    np.testing.assert_allclose(1.0 / tab.inv_effective_inertia,
                               ch.polar_inertia + ch.unbalance * ch.eccentricity * ch.mass / ch.lateral_mass)
    for a in (args.table, args.lateral_stiffness, args.torsional_stiffness, args.contact_mode, args.drive):
        assert a.flags.c_contiguous and a.flags.writeable
    assert not any(n.startswith(("P_", "D_")) for n in vars(dyn))      # no positional columns left
    drive = args.drive
    dyn.set_drive(args, 1.0, 2.0, 3.0, 4.0)
    assert args.drive is drive and [float(drive[0][f]) for f in Drive._fields] == [1.0, 2.0, 3.0, 4.0]


# ----------------------------------------------------------------------------- one law
def test_rhs_has_no_friction_law_of_its_own():
    src = inspect.getsource(dyn.rhs.py_func)
    assert "tanh" not in src and "cosh" not in src
    assert "friction_force(" in src and "pushing_normal_force(" in src
    jac = inspect.getsource(jacobian._blocks.py_func)
    assert "tanh" not in jac and "cosh" not in jac
    assert all(f"{f}(" in jac for f in ("friction_force", "friction_slope", "pushing_normal_force"))
    obs = inspect.getsource(observe._observe.py_func)
    assert "tanh" not in obs and "friction_force(" in obs and "normal_force(" in obs
    assert "tanh" in inspect.getsource(laws.friction_force.py_func)


def contact_state(chain, rolling):
    """Both discs pushing into the wall along x, with a radial velocity; sliding: a
    tangential velocity far from rolling (|V_rel| > 3 V_0); rolling: V_rel = ±0.2 V_0,
    where friction is stiffest (slope μ_d F_n / V_0)."""
    d, R, v0 = chain.clearance, chain.radius, chain.contact.slip_velocity
    u = np.zeros(state_size(N))
    p = split_state(u)
    p.x[:] = d + np.array([2e-6, 5e-6])
    p.y[:] = 1e-4 * d                            # slightly off the x axis: every term of J is nonzero
    p.theta[:] = 0.01, -0.02
    p.vx[:] = 0.01, -0.002
    p.theta_rate[:] = 0.2, -0.1
    spin = OMEGA + ALPHA * T + p.theta_rate
    vrel = np.array([0.2, -0.2]) * v0 if rolling else np.array([0.15, -0.12])
    rho = np.hypot(p.x, p.y)
    p.vy[:] = (rho * (vrel - spin * R) + p.y * p.vx) / p.x      # V_rel = spin R + (x ẏ − y ẋ)/ρ
    return u


def problem(chain):
    prob = dyn.make_problem(chain, 1.0)
    dyn.set_drive(prob.args, 0.0, 0.4, OMEGA, ALPHA)
    prob.args.contact_mode[:] = 1.0              # frozen: the wall pushes both discs
    return prob


def finite_difference_jacobian(prob, u):
    m = 6 * N
    J = np.zeros((m, m))
    fp, fm = np.empty_like(u), np.empty_like(u)
    for j in range(m):
        h = 1e-6 * prob.scale[j]
        up, um = u.copy(), u.copy()
        up[j] += h
        um[j] -= h
        dyn.rhs(T, up, prob.args, fp)
        dyn.rhs(T, um, prob.args, fm)
        J[:, j] = (fp[:m] - fm[:m]) / (2 * h)
    return J


def exact_jacobian(prob, u):
    f = np.empty_like(u)
    dyn.rhs(T, u, prob.args, f)
    return jacobian.dense_jacobian(T, u, f, prob.args)[:6 * N, :6 * N], f


def scaled_error(prob, A, B):
    """max |A − B| in units of the state scale (J scaled as D⁻¹ J D), against max |J|."""
    s = prob.scale[:6 * N]
    a, b = A * s[None, :] / s[:, None], B * s[None, :] / s[:, None]
    return np.abs(a - b).max() / np.abs(b).max()


@pytest.mark.parametrize("rolling", [False, True], ids=["sliding", "rolling"])
def test_jacobian_and_rhs_move_together_when_the_law_changes(paper_chain, rolling):
    changed = paper_chain.with_contact(slip_velocity=3 * paper_chain.contact.slip_velocity, friction=0.5)
    u = contact_state(paper_chain, rolling)
    res = {}
    for label, chain in (("default", paper_chain), ("changed", changed)):
        prob = problem(chain)
        J, f = exact_jacobian(prob, u)
        obs = observe.observe(u[None], np.array([0.4 + OMEGA * T + 0.5 * ALPHA * T**2]), np.array([OMEGA + ALPHA * T]),
                              prob.args)
        vrel, fn = obs["vrel"][0], obs["fn"][0]
        v0 = chain.contact.slip_velocity
        assert np.all(fn > 0)
        assert np.all(np.abs(vrel) < 0.3 * v0) if rolling else np.all(np.abs(vrel) > 3 * v0)
        res[label] = (prob, J, finite_difference_jacobian(prob, u), f)
    for label, (prob, J, Jfd, f) in res.items():
        assert scaled_error(prob, Jfd, J) < 1e-8, label
    (pa, Ja, Jfa, fa), (pb, Jb, Jfb, fb) = res["default"], res["changed"]
    # the change moves the rhs and the Jacobian, and the check above tells them apart
    assert np.abs(fb[:6 * N] - fa[:6 * N]).max() > 1e-3 * np.abs(fa[:6 * N]).max()
    assert scaled_error(pb, Jfb, Ja) > 1e-3
    assert scaled_error(pa, Jfa, Jb) > 1e-3


def test_wprep_factorises_the_dense_jacobian(paper_chain):
    """wsolve applies (I − hg J)⁻¹ for the J of dense_jacobian (so the finite-difference
    check above is a check of what the Rosenbrock methods use); the work accumulators
    pass through."""
    prob = problem(paper_chain)
    u = contact_state(paper_chain, rolling=True)
    J, f = exact_jacobian(prob, u)
    hg = 1e-3
    dfdt = np.empty_like(u)
    assert dyn.wprep(T, u, f, hg, prob.args, prob.work, dfdt)
    r = np.random.default_rng(1).normal(size=u.size) * np.where(np.isfinite(prob.scale), prob.scale, 1.0)
    out = np.empty_like(u)
    dyn.wsolve(prob.work, r, out, prob.args)
    m = 6 * N
    np.testing.assert_allclose(out[:m] - hg * J @ out[:m], r[:m], rtol=1e-10, atol=1e-12 * np.abs(r).max())
    np.testing.assert_array_equal(out[m:], r[m:])


# ----------------------------------------------------------------------------- caching
def test_a_new_process_loads_the_rhs_from_the_disk_cache(paper_chain):
    du = np.empty(state_size(N))
    dyn.rhs(0.0, np.zeros(state_size(N)), dyn.pack(paper_chain), du)     # compiled or loaded, and saved
    code = ("import numpy as np\n"
            "from drillwhirl.case import load_case\n"
            "from drillwhirl.model import dynamics as dyn\n"
            "a = dyn.pack(load_case('paper-two-disc').chain)\n"
            "dyn.rhs(0.0, np.zeros(14), a, np.empty(14))\n")
    out = _cache_use_in_new_process(code, "dyn.rhs")
    assert out == ["1", "0"], out


def _cache_use_in_new_process(code: str, dispatcher: str) -> list[str]:
    """Run ``code`` in a new Python process and return [cache hits, cache misses] of the
    Numba dispatcher the expression ``dispatcher`` names there, as strings."""
    code += (f"s = {dispatcher}.stats\n"
             "print(sum(s.cache_hits.values()), sum(s.cache_misses.values()))\n")
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=dict(os.environ),
                          timeout=300, check=True).stdout.split()


def test_kernels_compiled_by_the_driver_are_loaded_by_a_new_process():
    """``compile_kernels`` (run by ``reproduce`` and by a map before local workers start)
    leaves the integrator in the disk cache: a new process, as a worker is, loads it
    (cache hit, no miss) for another case's chain (the string's reduced stabilisers)."""
    from drillwhirl.study.jobs import compile_kernels

    assert compile_kernels() > 0.0
    code = ("import math, sys\n"
            "from drillwhirl.case import load_case\n"
            "from drillwhirl.integrate.solver import SolverOptions, solve\n"
            "from drillwhirl.model import dynamics as dyn\n"
            "from drillwhirl.model.initial import initial_state\n"
            "from drillwhirl.study import case_chain\n"
            "ch, _ = case_chain(load_case('paper-drillstring'))\n"
            "p = dyn.make_problem(ch)\n"
            "dyn.set_drive(p.args, 0.0, 0.0, 2 * math.pi * 0.05, 0.0)\n"
            "solve(p, 0.0, initial_state(ch, 0.05), 0.5, 20, SolverOptions('rk4', dt=1e-3))\n")
    out = _cache_use_in_new_process(code, "sys.modules['drillwhirl_kernels_drillwhirl_model_dynamics'].run_rk4")
    assert out == ["1", "0"], out
