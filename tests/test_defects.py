"""Issue 15, item 3: each defect with a test that failed before its fix.

* tuned string chains put the eccentric mass outside the stabiliser (e5 = 0.117 m > R);
* the polar inertia counted m e² on top of the string's own steel;
* a contact-free string run was labelled stick-slip (the undamped ringing of impulsive
  speed steps swings the spin past the stall threshold);
* resource guards: ``sweep --dwell 1e9`` / ``--samples-per-s 1e7`` ended in a NumPy
  allocation traceback, a 1e8-cell map sat silent for minutes; a MemoryError reached the
  user as a traceback.
"""
from __future__ import annotations

import subprocess
import sys
import time
import warnings
from dataclasses import replace

import numpy as np
import pytest
from click.testing import CliRunner

from drillwhirl.case import case_from_table, load_case
from drillwhirl.cli import core as cli_core
from drillwhirl.cli.main import main
from drillwhirl.errors import DrillwhirlWarning, InputError
from drillwhirl.map import MapSpec, build_tasks
from drillwhirl.integrate.solver import SolverOptions
from drillwhirl.model.stability import auto_time_step
from drillwhirl.regime.classify import STICK_SLIP, classify
from drillwhirl.study import case_chain, case_reduction
from drillwhirl.sweep.budget import check_run, estimate_run
from drillwhirl.sweep.programme import SpeedStep
from drillwhirl.sweep.options import RunOptions
from drillwhirl.sweep.runner import run_programme
from drillwhirl.theory.linear import steady_response
from drillwhirl.theory.params import stack


@pytest.fixture(scope="module")
def string_case():
    return load_case("paper-drillstring")


@pytest.fixture(scope="module")
def reduction(string_case):
    return case_reduction(string_case)[0]


# ----------------------------------------------------------------------------- the unbalance of a string
@pytest.mark.parametrize("mode", [1, 2, 3])
def test_tuned_string_keeps_the_eccentric_mass_inside_the_stabiliser(string_case, mode):
    with warnings.catch_warnings():
        warnings.simplefilter("error", DrillwhirlWarning)
        chain, _ = case_chain(string_case, mode)
    assert np.all(np.asarray(chain.eccentricity) <= np.asarray(chain.radius))
    # the pattern is in the masses, the total unbalance of the case is kept
    assert float(np.sum(chain.unbalance)) == pytest.approx(5 * 1000.0 * 0.05)
    assert np.all(np.asarray(chain.eccentric_mass) < chain.lateral_mass)


@pytest.mark.parametrize("mode", [None, 1, 2, 3])
def test_string_spins_with_its_own_steel_only(string_case, reduction, mode):
    """The eccentric mass is part of the string: J + m e² is the steel's polar inertia and
    M + m its lumped mass, whatever the tuning."""
    chain, _ = case_chain(string_case, mode)
    np.testing.assert_allclose(chain.torsional_inertia, reduction.polar_inertia_kg_m2, rtol=1e-12)
    np.testing.assert_allclose(chain.lateral_mass, reduction.lateral_mass_kg, rtol=1e-12)


def test_mass_or_radius_split_does_not_change_the_motion(string_case):
    """The equations see the unbalance through M + m, m e and J + m e² only: the same m e
    carried by larger masses at a smaller radius moves the string identically."""
    chain, _ = case_chain(string_case, 1)
    other = chain.with_(eccentric_mass=chain.eccentric_mass * 2.0, eccentricity=chain.eccentricity / 2.0,
                        mass=chain.lateral_mass - chain.eccentric_mass * 2.0,
                        polar_inertia=chain.torsional_inertia - 2.0 * chain.eccentric_mass * (chain.eccentricity / 2) ** 2)
    opts = string_case.run.override()
    opts = replace(opts, solver=replace(opts.solver, dt=auto_time_step(chain, 0.03)))
    steps = (SpeedStep(0.03, 200.0, "hold"),)
    a, b = run_programme(chain, steps, opts), run_programme(other, steps, opts)
    np.testing.assert_allclose(a.x.values, b.x.values, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(a.theta.values, b.theta.values, rtol=1e-9, atol=1e-12)


def test_an_eccentric_mass_given_outside_the_stabiliser_warns(string_case):
    table = {k: (dict(v) if isinstance(v, dict) else v) for k, v in string_case.table.items()}
    table["stabilisers"]["eccentricity_m"] = 0.2
    case = case_from_table(table, "test")
    with pytest.warns(DrillwhirlWarning, match="outside the stabiliser"):
        case_chain(case)


# ----------------------------------------------------------------------------- stick-slip
def test_a_contact_free_string_run_is_never_stick_slip(string_case):
    """Impulsive steps 0.002 -> 0.02 -> 0.012 Hz below the wall: Table 3's damping lets the
    torsional ringing swing the spin of the lower stabilisers through zero, with no wall
    contact anywhere.  That is free torsional vibration, not stick-slip."""
    chain, _ = case_chain(string_case)
    opts = string_case.run.override()
    opts = replace(opts, solver=replace(opts.solver, dt=auto_time_step(chain, 0.02)))
    steps = (SpeedStep(0.002, 400.0, "up"), SpeedStep(0.02, 400.0, "up"), SpeedStep(0.012, 400.0, "down"))
    ds = run_programme(chain, steps, opts)
    assert ds.contact_fraction.values.max() == 0 and ds.rho_max_over_clearance.values.max() < 1
    assert (ds.spin_min_hz.values[1:] <= 0.1 * ds.speed_hz.values[1:, None]).any()   # the ringing is there
    assert not (ds.regime.values == STICK_SLIP).any()


def test_a_stall_with_the_wall_touching_the_chain_is_still_stick_slip():
    kw = dict(whirl_hz=0.1, slip_mean_m_per_s=np.nan, spin_mean_hz=0.3, spin_min_hz=-0.01, speed_hz=0.3,
              radius_m=0.05, clearance_m=0.01)
    assert classify(contact_fraction=0.6, **kw) == STICK_SLIP
    assert classify(contact_fraction=0.0, chain_contact_fraction=0.6, **kw) == STICK_SLIP
    assert classify(contact_fraction=0.0, chain_contact_fraction=0.0, **kw) != STICK_SLIP


# ----------------------------------------------------------------------------- resource guards
def _run_cli(args, timeout=60):
    t0 = time.monotonic()
    r = subprocess.run([sys.executable, "-m", "drillwhirl.cli.main", *args], capture_output=True, text=True,
                       timeout=timeout)
    return r, time.monotonic() - t0


@pytest.mark.parametrize("args,field", [(["--dwell", "1e9"], "--dwell"), (["--samples-per-s", "1e7"],
                                                                        "--samples-per-s")])
def test_a_sweep_that_cannot_fit_is_refused_in_one_line(tmp_path, args, field):
    out = tmp_path / "s.nc"
    r, wall = _run_cli(["sweep", "paper-two-disc", *args, "--no-progress", "--out", str(out)])
    lines = [ln for ln in r.stderr.splitlines() if ln.strip()]
    assert r.returncode == 2, r.stderr[-2000:]
    assert len(lines) == 1 and lines[0].startswith(f"error: {field} = ") and "fits in memory" in lines[0], r.stderr
    assert "Traceback" not in r.stderr and not out.exists()
    assert "at most" in lines[0]


def test_a_map_that_cannot_fit_is_refused_at_once(tmp_path):
    out = tmp_path / "m.nc"
    r, wall = _run_cli(["map", "paper-two-disc", "--speeds", "0.1:0.3:100000", "--param", "unbalance=1:2:1000",
                        "--no-progress", "--out", str(out)], timeout=40)
    lines = [ln for ln in r.stderr.splitlines() if ln.strip()]
    assert r.returncode == 2 and len(lines) == 1 and lines[0].startswith("error: --speeds = 100000"), r.stderr
    assert "100000000 cells" in lines[0] and "at most" in lines[0]
    assert wall < 30, wall                      # refused before any cell is built (was silent for minutes)


def test_the_cost_of_a_large_run_is_said_up_front(tmp_path):
    case = load_case("paper-two-disc")
    spec = MapSpec(case=case, speeds_hz=tuple(np.linspace(0.1, 0.3, 300)), parameter="unbalance",
                   values=tuple(np.linspace(1, 2, 30)))
    lines = []
    tasks, *_ = build_tasks(spec, workers=2, log=lines.append)
    assert len(tasks) == 9000 and len(lines) == 1
    assert lines[0].startswith("this map: 9000 cells") and "integrator steps" in lines[0] and "memory" in lines[0]
    chain = case.chain
    opts = replace(case.run, solver=replace(case.run.solver, dt=auto_time_step(chain, 0.4)))
    b = estimate_run(chain, case.sweep.steps(), opts)
    assert b.large and "integrator steps" in b.describe()
    check_run(b)                                 # the paper's run fits
    with pytest.raises(InputError, match="sweep.dwell_s"):
        check_run(b, available=b.memory_bytes / 2)


def test_a_memory_error_is_one_line_not_a_traceback(monkeypatch, tmp_path):
    def explode(*a, **k):
        raise MemoryError("Unable to allocate 149. GiB for an array with shape (20000000000,) and data type float64")

    monkeypatch.setattr(cli_core, "run_case_sweep", explode)
    r = CliRunner().invoke(main, ["sweep", "paper-two-disc", "--no-progress", "--out", str(tmp_path / "x.nc")],
                           catch_exceptions=False)
    assert r.exit_code == 2
    lines = [ln for ln in r.output.splitlines() if ln.strip()]
    assert len(lines) == 1 and lines[0].startswith("error: out of memory (Unable to allocate 149. GiB"), r.output


# ----------------------------------------------------------------------------- the runner
def test_a_programme_of_unequal_dwells_is_refused_before_integrating(string_case):
    """It used to run every step and then crash building the Dataset (the frequency grid
    of the first step does not fit the others)."""
    chain = load_case("paper-two-disc").chain
    steps = (SpeedStep(0.1, 200.0, "up"), SpeedStep(0.12, 300.0, "up"))
    t0 = time.monotonic()
    with pytest.raises(InputError, match=r"sweep.steps\[1\].dwell_s = 300.0"):
        run_programme(chain, steps)
    assert time.monotonic() - t0 < 5.0          # refused, not integrated for 500 s of simulated time


def test_the_peak_amplitude_is_refined_like_the_frequency(paper_chain):
    """A forward orbit of known radius (the linear unbalance response, contact off) at a
    speed between two spectral bins: the nearest bin reads up to ~4 % low, the refined peak
    within 0.5 %."""
    chain = paper_chain.with_contact(enabled=False)
    f = 0.123                                    # half-way between two bins of the 0.002 Hz grid
    opts = RunOptions(solver=SolverOptions("rk4", dt=auto_time_step(chain, f)))
    ds = run_programme(chain, (SpeedStep(f, 1250.0, "hold"),), opts)
    X = np.abs(steady_response(stack(chain), np.array([2 * np.pi * f]))[0][0])
    bins = ds.frequency_full.values
    j = int(np.argmin(np.abs(bins - f)))
    assert abs(bins[j] - f) > 0.2 * (bins[1] - bins[0])      # really between bins
    np.testing.assert_allclose(ds.peak_amplitude_m.values[0], X, rtol=5e-3)


def test_a_smooth_transition_keeps_the_string_from_ringing(string_case):
    """With impulsive steps the contact-free string's spin swings far below the drive speed;
    a 30 s transition ramp (the torsional modes are 1.4-17 Hz) leaves it within a few %."""
    chain, _ = case_chain(string_case)
    opts = string_case.run.override()
    opts = replace(opts, solver=replace(opts.solver, dt=auto_time_step(chain, 0.02)))
    sharp = run_programme(chain, (SpeedStep(0.01, 400.0, "up"), SpeedStep(0.02, 400.0, "up")), opts)
    smooth = run_programme(chain, (SpeedStep(0.01, 400.0, "up"), SpeedStep(0.02, 400.0, "up", transition_s=30.0)),
                           opts)

    def dip(ds):
        return float(np.min(ds.spin_min_hz.values[1] / ds.speed_hz.values[1]))

    assert dip(sharp) < 0.7
    assert dip(smooth) > 0.97
    assert smooth.drive_speed_hz.values[-1] == pytest.approx(0.02)
    # the drive angle and speed are continuous through the ramp
    t, w = smooth.time.values, smooth.drive_speed_hz.values
    ramp = (t > 400.0) & (t < 430.0)
    assert np.all(np.diff(w[ramp]) > 0) and w[ramp].min() >= 0.01 and w[ramp].max() <= 0.02
