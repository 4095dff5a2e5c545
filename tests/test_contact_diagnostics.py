"""Exact contact diagnostics (issue 15, item 2): onsets, time in contact, largest wall
force and radius are accumulated inside the kernels after every step and at every located
crossing (``dynamics.monitor``), not read from the output samples.

* the same run at 5 Hz and at 200 Hz output gives identical diagnostics;
* they bound the sampled ones (a 10 ms impact falls between 20 Hz samples);
* a step with sparse impacts is never labelled ``no_contact``.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from drillwhirl.integrate.solver import SolverOptions, solve
from drillwhirl.model import dynamics as dyn
from drillwhirl.model.layout import DIAG_COLUMNS, read_diagnostics, reset_diagnostics
from drillwhirl.model.observe import observe
from drillwhirl.regime.classify import IMPACTS, NO_CONTACT, classify
from drillwhirl.sweep.options import RunOptions
from drillwhirl.sweep.programme import stepped
from drillwhirl.sweep.reductions import count_onsets
from drillwhirl.sweep.runner import run_programme

DIAG_VARS = ("contact_onsets", "contact_fraction", "max_normal_force_n", "rho_max_over_clearance")
# a programme across the mode-1 contact onset: free flight, sparse impacts, bouncing, rolling
SPEEDS = (0.1356, 0.1404, 0.1436)


@pytest.fixture(scope="module")
def onset_runs(paper_chain):
    steps = stepped(SPEEDS[0], SPEEDS[-1], 0.0016, 80.0, "up")
    out = {}
    for fs in (5.0, 200.0):
        # dt = 2.5 ms divides both output intervals: the step sequence is the same
        opts = RunOptions(solver=SolverOptions("rk4", dt=2.5e-3), samples_per_s=fs, save_samples_per_s=1.0)
        out[fs] = run_programme(paper_chain, steps, opts)
    return out


def test_diagnostics_do_not_depend_on_the_output_rate(onset_runs):
    a, b = onset_runs[5.0], onset_runs[200.0]
    for k in DIAG_VARS:
        np.testing.assert_array_equal(a[k].values, b[k].values, err_msg=k)
    # the run crosses the onset: some step has impacts and some rolls
    assert a["contact_onsets"].values.max() > 0
    assert a["contact_fraction"].values.max() > 0.5


def test_monitor_bounds_the_sampled_values(paper_chain):
    """On a bouncing step the located onsets and the largest force are at least the
    sampled ones (the kernels land on every output time, so the samples are step ends)."""
    f = 0.1404
    prob = dyn.make_problem(paper_chain, frequency_hz=5 * f)
    dyn.set_drive(prob.args, 0.0, 0.0, 2 * math.pi * f, 0.0)
    u0 = np.zeros(prob.scale.size)
    u0[:2] = 0.9 * paper_chain.clearance[0]             # x of both discs near the wall
    reset_diagnostics(prob.args, 0.0)
    tr = solve(prob, 0.0, u0, 40.0, 20.0, SolverOptions("rk4", dt=2.5e-3))
    assert tr.status == 0
    d = read_diagnostics(prob.args)
    assert set(d) == set(DIAG_COLUMNS)
    psid = np.full(tr.t.size, 2 * math.pi * f)
    obs = observe(tr.u, 2 * math.pi * f * tr.t, psid, prob.args)
    sampled = count_onsets(obs["fn"])
    assert np.all(d["onsets"] >= sampled) and d["onsets"].sum() > sampled.sum()
    assert np.all(d["max_normal_force_n"] >= obs["fn"].max(axis=0))
    assert np.all(d["max_rho_m"] >= obs["rho"].max(axis=0))
    assert d["onsets"].sum() <= tr.stats["located_events"]     # every onset is a located crossing
    assert np.all(d["contact_time_s"] >= 0) and np.all(d["contact_time_s"] <= 40.0)


def test_window_start_excludes_earlier_steps(paper_chain):
    f = 0.1404
    prob = dyn.make_problem(paper_chain, frequency_hz=5 * f)
    dyn.set_drive(prob.args, 0.0, 0.0, 2 * math.pi * f, 0.0)
    u0 = np.zeros(prob.scale.size)
    u0[:2] = 0.9 * paper_chain.clearance[0]
    reset_diagnostics(prob.args, 1e9)                   # window after the run: nothing accumulates
    solve(prob, 0.0, u0, 10.0, 20.0, SolverOptions("rk4", dt=2.5e-3))
    assert not np.any(prob.args.diagnostics)


def test_sparse_impacts_are_never_no_contact():
    f = 0.14
    kw = dict(whirl_hz=f, slip_mean_m_per_s=np.nan, spin_mean_hz=f, spin_min_hz=f, speed_hz=f, radius_m=0.05,
              clearance_m=0.01)
    # one 10 ms impact in 250 s: a contact fraction of 4e-5, below the no-contact threshold
    assert classify(4e-5, **kw, contact_onsets=1) == IMPACTS
    assert classify(0.0, **kw, contact_onsets=0) == NO_CONTACT
    assert classify(4e-5, **kw) == NO_CONTACT          # without onsets only the fraction decides


def test_sparse_impact_step_of_a_run_is_labelled_impacts(onset_runs):
    from drillwhirl.regime.classify import regimes

    ds = onset_runs[5.0]
    codes = regimes(ds).values
    on = ds["contact_onsets"].values
    assert np.all(codes[on > 0] != NO_CONTACT)
