"""Whirl physics of the two-disc model (paper §2.2): rolling backward whirl, the mode-1
run-up/run-down with its jump and hysteresis, mode 2, and insensitivity to V_0.

Spectral tolerances come from the analysis itself: each step keeps the second half of
its dwell (settle_fraction 0.5) and averages 4 Hann segments with 50 % overlap, so the
frequency resolution is 2.5 / (dwell/2) (``spectrum_resolution_hz``: 0.01 Hz for 500 s,
0.0125 Hz for 400 s); the peak is interpolated between bins, so a peak is located to
better than one resolution cell.  Rolling without slip on a wall at ρ = δ gives
Ω_whirl = −(R/δ)Ω exactly; the departures are the penetration (ρ̄−δ)/δ and the slip
|V_rel|/(δ Ω_whirl), both measured in the same step, and they are added to the bound.
The slip allowance is capped at SLIP_CAP = 2 % of the rolling whirl frequency: the tanh
law lets a rolling disc slip by a V_0-sized amount (0.2–5 % of RΩ measured, median ~1 %,
docs/maps.md), but a bound that grew with whatever slip the run shows would pass a disc
that slips instead of rolling; more slip than the cap must fail these tests.
"""
import math

import numpy as np
import pytest

from drillwhirl.sweep.programme import SweepSpec
from drillwhirl.integrate.solver import SolverOptions
from drillwhirl.model.stability import auto_time_step
from drillwhirl.sweep.programme import hold
from drillwhirl.sweep.runner import RunOptions, run_programme
from drillwhirl.study import run_case_sweep

R_OVER_DELTA = 0.05 / 0.01           # Table 1
FULL = 0.99                          # "continuous contact": wall pushing in >= 99 % of the analysed samples


SLIP_CAP = 0.02                      # largest slip allowance, relative to the rolling whirl (module doc)


def kinematic_bound(ds, k, i):
    """|Ω_whirl − (−(R/δ)Ω)|/2π allowed by the measured penetration and slip [Hz], the slip
    part capped at SLIP_CAP of the rolling whirl frequency."""
    speed = float(ds.speed_hz[k])
    pen = float(ds.rho_mean_over_clearance[k, i]) - 1.0
    slip = float(ds.slip_mean_m_per_s[k, i])
    delta = float(ds.clearance_m[i])
    return R_OVER_DELTA * speed * abs(pen) + min(slip / (2 * math.pi * delta), SLIP_CAP * R_OVER_DELTA * speed)


def onset_index(ds, steps):
    """First of ``steps`` with continuous contact on every disc (None if never)."""
    for k in steps:
        if np.all(ds.contact_fraction.values[k] >= FULL):
            return k
    return None


def check_forward_synchronous(ds, steps):
    res = ds.attrs["spectrum_resolution_hz"]
    for k in steps:
        assert np.all(ds.contact_fraction.values[k] == 0), k
        assert np.all(ds.rho_max_over_clearance.values[k] < 1.0), k
        np.testing.assert_allclose(ds.peak_hz.values[k], ds.speed_hz.values[k], atol=res)
        np.testing.assert_allclose(ds.whirl_hz.values[k], ds.speed_hz.values[k], rtol=1e-3)


def check_backward_rolling(ds, steps):
    res = ds.attrs["spectrum_resolution_hz"]
    for k in steps:
        assert np.all(ds.contact_fraction.values[k] >= FULL), k
        for i in range(ds.sizes["disc"]):
            target = -R_OVER_DELTA * float(ds.speed_hz[k])
            assert ds.peak_hz.values[k, i] < 0
            assert abs(ds.peak_hz.values[k, i] - target) <= res + kinematic_bound(ds, k, i), (k, i)


def disc_correlation(ds, k):
    """Correlation of x1 and x2 over step k (in-phase mode +1, out-of-phase −1)."""
    sel = ds.step_of_time.values == k
    x = ds.x.values[sel]
    return float(np.corrcoef(x[:, 0], x[:, 1])[0, 1])


# ----------------------------------------------------------------------------- rolling
def test_rolling_backward_whirl(paper_chain):
    """Paper chain at a fixed 0.25 Hz, started on the wall rolling backwards: the rolling
    persists, the full spectrum of z = x + iy peaks at −(R/δ)Ω = −1.25 Hz (within 1 %, the
    resolution cell of a 400 s dwell being 0.0125 Hz = 1 %), and the contact point barely
    slips."""
    f = 0.25
    opts = RunOptions(solver=SolverOptions("rk4", dt=auto_time_step(paper_chain, f)), initial="backward-whirl")
    ds = run_programme(paper_chain, hold(f, 400.0), opts)
    assert ds.attrs["spectrum_resolution_hz"] == pytest.approx(0.0125)
    spin = ds.spin_mean_hz.values[0]
    np.testing.assert_allclose(spin, f, rtol=1e-3)                    # absolute spin ≈ drive speed
    np.testing.assert_array_equal(ds.contact_fraction.values[0], [1.0, 1.0])
    assert np.all(ds.contact_onsets.values[0] == 0)                    # never left the wall
    target = -R_OVER_DELTA * spin
    peak = ds.peak_hz.values[0]
    assert np.all(peak < 0)
    np.testing.assert_allclose(peak, target, rtol=0.01)
    # no-slip kinematics: the mean orbital speed is −(R/δ)Ω up to penetration and slip
    for i in range(2):
        assert abs(ds.whirl_hz.values[0, i] - target[i]) <= kinematic_bound(ds, 0, i)
    R = paper_chain.radius
    slip = ds.slip_mean_m_per_s.values[0]
    assert np.all(slip < 0.05 * R * 2 * math.pi * f)                   # |V_rel| ≪ RΩ (~1 % observed)
    np.testing.assert_allclose(ds.rho_mean_over_clearance.values[0], 1.0, atol=0.01)
    np.testing.assert_allclose(ds.peak_amplitude_m.values[0], paper_chain.clearance, rtol=0.1)
    assert np.all(ds.friction_power_max_w.values <= 0)


# ----------------------------------------------------------------------------- mode 1
@pytest.mark.slow
def test_mode1_runup_jump_and_rundown_hysteresis(mode1_updown):
    """Paper §2.2 / Fig. 3-4, coarse (step 0.0064 Hz = 4x the paper's, 500 s dwell): the
    run-up whirls forward synchronously until both discs reach the wall at the same step,
    between 0.13 and 0.16 Hz (near the first mode, 0.155 Hz); from there the discs roll
    in backward whirl at ≈ −5x the spin; on the run-down the backward whirl persists below
    the run-up jump speed (hysteresis)."""
    ds = mode1_updown
    assert ds.attrs["spectrum_resolution_hz"] == pytest.approx(0.01)
    dirs = ds.direction.values
    up = np.flatnonzero(dirs == "up")
    down = np.flatnonzero(dirs == "down")
    assert up.size == down.size == 48
    k_on = onset_index(ds, up)
    assert k_on is not None
    speed_on = float(ds.speed_hz[k_on])
    assert 0.13 <= speed_on <= 0.16
    # both discs at once: no step with partial contact on the way up
    assert np.all(ds.contact_fraction.values[up[up < k_on]] == 0)
    check_forward_synchronous(ds, up[up < k_on])
    check_backward_rolling(ds, up[up >= k_on])
    # mode 1 is in phase: x1 follows x2 before the jump
    assert disc_correlation(ds, k_on - 1) > 0.99
    # run-down: backward whirl all the way down, well below the jump speed
    check_backward_rolling(ds, down)
    below = down[ds.speed_hz.values[down] < speed_on - ds.attrs["sweep_step_hz"] / 2]
    assert below.size >= 3
    assert float(ds.speed_hz[down[-1]]) == pytest.approx(0.096)


# ----------------------------------------------------------------------------- mode 2
@pytest.mark.slow
def test_mode2_no_contact_in_the_mode1_range(paper_case):
    """Unbalance tuned to mode 2 (phases [0, π]): over the mode-1 range 0.096 -> 0.4 Hz the
    first mode is not forced and the discs never reach the wall (the paper: 'the
    behaviour was as expected for a system with no contact')."""
    spec = SweepSpec(start_hz=0.096, stop_hz=0.4, step_hz=0.0192, dwell_s=500.0, direction="up")
    ds = run_case_sweep(paper_case, excite_mode=2, spec=spec)
    assert ds.attrs["excite_mode"] == 2
    check_forward_synchronous(ds, range(ds.sizes["step"]))
    assert ds.rho_max_over_clearance.values.max() < 0.5
    # the orbit is the out-of-phase shape [1, −1]
    assert disc_correlation(ds, ds.sizes["step"] - 1) < -0.99


@pytest.mark.slow
def test_mode2_runup_reaches_the_wall_near_the_second_mode(paper_case, mode1_updown):
    """Over 0.57 -> 0.96 Hz (coarse step 0.0128 Hz, run-up only) contact starts between
    0.6 and 0.75 Hz (second mode 0.712 Hz, the unbalance force grows as Ω²), later than
    in mode 1, and is then backward rolling whirl."""
    spec = SweepSpec(start_hz=0.57, stop_hz=0.96, step_hz=0.0128, dwell_s=500.0, direction="up")
    ds = run_case_sweep(paper_case, excite_mode=2, spec=spec)
    steps = np.arange(ds.sizes["step"])
    k_on = onset_index(ds, steps)
    assert k_on is not None and k_on > 0
    speed_on = float(ds.speed_hz[k_on])
    assert 0.6 <= speed_on <= 0.75
    check_forward_synchronous(ds, steps[:k_on])
    check_backward_rolling(ds, steps[k_on:])
    assert disc_correlation(ds, k_on - 1) < -0.99
    m1 = mode1_updown
    k1 = onset_index(m1, np.flatnonzero(m1.direction.values == "up"))
    assert speed_on > float(m1.speed_hz[k1])


# ----------------------------------------------------------------------------- V_0
@pytest.mark.slow
def test_halving_slip_velocity_moves_onset_by_at_most_one_step(paper_case, mode1_updown):
    """The tanh regularisation is numerical, not physical (Table 1 gives no V_0): halving
    V_0 must not move the run-up contact onset by more than one speed step, nor the
    backward-whirl peaks by more than the resolution plus the slip bound."""
    chain = paper_case.chain.with_contact(slip_velocity=paper_case.chain.contact.slip_velocity / 2)
    spec = SweepSpec(start_hz=0.096, stop_hz=0.4, step_hz=mode1_updown.attrs["sweep_step_hz"], dwell_s=500.0,
                     direction="up")
    half = run_case_sweep(paper_case, spec=spec, chain=chain)
    assert half.attrs["slip_velocity_m_per_s"] == pytest.approx(paper_case.chain.contact.slip_velocity / 2)
    base = mode1_updown.isel(step=np.flatnonzero(mode1_updown.direction.values == "up"))
    np.testing.assert_allclose(half.speed_hz.values, base.speed_hz.values)
    k_half = onset_index(half, range(half.sizes["step"]))
    k_base = onset_index(base, range(base.sizes["step"]))
    assert k_half is not None and abs(k_half - k_base) <= 1
    res = half.attrs["spectrum_resolution_hz"]
    for k in range(max(k_half, k_base), half.sizes["step"]):
        for i in range(2):
            tol = res + kinematic_bound(half, k, i) + kinematic_bound(base, k, i)
            assert abs(half.peak_hz.values[k, i] - base.peak_hz.values[k, i]) <= tol
    # less slip with the sharper friction law
    assert np.nanmean(half.slip_mean_m_per_s.values) < np.nanmean(base.slip_mean_m_per_s.values)
