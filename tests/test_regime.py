"""Regime classification: constructed per-step Datasets and short real simulations."""
from __future__ import annotations

import math

import numpy as np
import pytest
import xarray as xr

from drillwhirl.errors import InputError
from drillwhirl.regime import (CODES, NAMES, RegimeThresholds, add_regimes, classify, regime_counts, regimes,
                               worst_regime)
from drillwhirl.regime.classify import (BACKWARD_ROLLING, BACKWARD_SLIPPING, FORWARD_RUB, IMPACTS, NO_CONTACT,
                                        STICK_SLIP, UNDETERMINED)

R, DELTA = 0.05, 0.01          # Table 1 disc: R/δ = 5


def step_dataset(rows: list[dict], speed_hz: list[float]) -> xr.Dataset:
    """A per-step Dataset shaped like a sweep's: one disc, one row of reductions per step."""
    keys = ("contact_fraction", "whirl_hz", "peak_hz", "peak_amplitude_m", "slip_mean_m_per_s", "spin_mean_hz",
            "spin_min_hz", "spin_max_hz", "contact_onsets", "max_normal_force_n")
    data = {k: (("step", "disc"), np.array([[r.get(k, np.nan)] for r in rows], dtype=float)) for k in keys}
    data["speed_hz"] = (("step",), np.asarray(speed_hz, dtype=float))
    data["radius_m"] = (("disc",), np.array([R]))
    data["clearance_m"] = (("disc",), np.array([DELTA]))
    return xr.Dataset(data, coords={"step": np.arange(len(rows)), "disc": [0]})


def forward_synchronous(f=0.1):
    """Unbalance orbit inside the clearance: whirl = spin, no wall force."""
    return {"contact_fraction": 0.0, "whirl_hz": f, "peak_hz": f, "peak_amplitude_m": 0.3 * DELTA,
            "slip_mean_m_per_s": np.nan, "spin_mean_hz": f, "spin_min_hz": f, "spin_max_hz": f, "contact_onsets": 0}


def rolling_backward(f=0.2):
    """On the wall, whirl = −(R/δ)·spin = −5 f, slip 2 % of R Ω."""
    return {"contact_fraction": 1.0, "whirl_hz": -5.0 * f * 0.998, "peak_hz": -5.0 * f, "peak_amplitude_m": DELTA,
            "slip_mean_m_per_s": 0.02 * 2 * math.pi * R * f, "spin_mean_hz": f, "spin_min_hz": 0.93 * f,
            "spin_max_hz": 1.05 * f, "contact_onsets": 0}


def impacting(f=0.15):
    """A few short impacts per second: low contact fraction, many onsets."""
    return {"contact_fraction": 0.04, "whirl_hz": 0.3 * f, "peak_hz": 0.155, "peak_amplitude_m": 0.8 * DELTA,
            "slip_mean_m_per_s": 0.02, "spin_mean_hz": f, "spin_min_hz": 0.8 * f, "spin_max_hz": 1.2 * f,
            "contact_onsets": 60}


def stick_slip(f=0.3):
    """The spin history stalls to zero (and reverses a little) while the drive turns at f."""
    t = np.linspace(0, 100, 4001)
    spin = f * (1.0 + 1.05 * np.sin(2 * np.pi * 0.08 * t))      # dips below 0 periodically
    return {"contact_fraction": 0.6, "whirl_hz": -4.5 * f, "peak_hz": -4.5 * f, "peak_amplitude_m": DELTA,
            "slip_mean_m_per_s": 0.05, "spin_mean_hz": float(spin.mean()), "spin_min_hz": float(spin.min()),
            "spin_max_hz": float(spin.max()), "contact_onsets": 300}


def slipping_backward(f=0.2):
    """Backward on the wall but well below the rolling speed (slip 25 % of R Ω)."""
    return {"contact_fraction": 1.0, "whirl_hz": -0.8 * 5 * f, "peak_hz": -0.8 * 5 * f, "peak_amplitude_m": DELTA,
            "slip_mean_m_per_s": 0.25 * 2 * math.pi * R * f, "spin_mean_hz": f, "spin_min_hz": 0.7 * f,
            "spin_max_hz": 1.2 * f, "contact_onsets": 0}


def forward_rub(f=0.3):
    """Full annular rub with the unbalance: on the wall, whirl = +spin."""
    return {"contact_fraction": 1.0, "whirl_hz": f, "peak_hz": f, "peak_amplitude_m": DELTA,
            "slip_mean_m_per_s": 2 * math.pi * (R + DELTA) * f, "spin_mean_hz": f, "spin_min_hz": 0.99 * f,
            "spin_max_hz": f, "contact_onsets": 0}


def test_constructed_cases_each_get_their_regime():
    rows = [forward_synchronous(), rolling_backward(), impacting(), stick_slip(), slipping_backward(), forward_rub()]
    speeds = [0.1, 0.2, 0.15, 0.3, 0.2, 0.3]
    ds = add_regimes(step_dataset(rows, speeds))
    assert ds["regime"].dims == ("step", "disc")
    assert ds["regime"].dtype == np.int8
    assert ds["regime"].values[:, 0].tolist() == [NO_CONTACT, BACKWARD_ROLLING, IMPACTS, STICK_SLIP,
                                                  BACKWARD_SLIPPING, FORWARD_RUB]


def test_rolling_whirl_at_minus_five_times_spin_and_its_bending_reversals():
    f = 0.2
    ds = add_regimes(step_dataset([rolling_backward(f), forward_synchronous(f)], [f, f]))
    assert ds["regime"].values[0, 0] == BACKWARD_ROLLING
    # backward whirl reverses the bending stress (R/δ + 1) f = 6 f times a second at amplitude δ
    assert ds["bending_reversal_hz"].values[0, 0] == pytest.approx(6 * f)
    assert ds["bending_severity_m_per_s"].values[0, 0] == pytest.approx(2 * math.pi * DELTA * 6 * f)
    # forward synchronous whirl bends the shaft statically: no reversal at all
    assert ds["bending_reversal_hz"].values[1, 0] == pytest.approx(0.0, abs=1e-12)
    assert ds["bending_severity_m_per_s"].values[1, 0] == pytest.approx(0.0, abs=1e-12)


def test_thresholds_are_named_and_move_the_boundaries():
    row = dict(rolling_backward(), slip_mean_m_per_s=0.15 * 2 * math.pi * R * 0.2)   # 15 % slip
    ds = step_dataset([row], [0.2])
    assert regimes(ds).values[0, 0] == BACKWARD_SLIPPING
    assert regimes(ds, RegimeThresholds(rolling_slip_ratio=0.2)).values[0, 0] == BACKWARD_ROLLING
    imp = step_dataset([dict(impacting(), contact_fraction=0.95)], [0.15])
    assert regimes(imp).values[0, 0] == FORWARD_RUB                      # sustained: 0.95 ≥ 0.9
    assert regimes(imp, RegimeThresholds(sustained_contact_fraction=0.99)).values[0, 0] == IMPACTS
    ss = step_dataset([dict(rolling_backward(), spin_min_hz=0.15 * 0.2)], [0.2])
    assert regimes(ss).values[0, 0] == BACKWARD_ROLLING                  # dip to 15 %: not a stall
    assert regimes(ss, RegimeThresholds(stall_spin_ratio=0.2)).values[0, 0] == STICK_SLIP


@pytest.mark.parametrize("kw", [{"no_contact_fraction": -0.1}, {"sustained_contact_fraction": 1.5},
                                {"no_contact_fraction": 0.5, "sustained_contact_fraction": 0.4},
                                {"stall_spin_ratio": float("nan")}, {"rolling_slip_ratio": True}])
def test_bad_thresholds_raise_input_error(kw):
    with pytest.raises(InputError):
        RegimeThresholds(**kw)


def test_missing_values_are_undetermined_and_flags_follow_cf():
    ds = step_dataset([dict(forward_synchronous(), contact_fraction=np.nan)], [0.1])
    reg = regimes(ds)
    assert reg.values[0, 0] == UNDETERMINED
    a = reg.attrs
    assert list(a["flag_values"]) == list(CODES)
    assert a["flag_meanings"].split() == [NAMES[c] for c in CODES]
    assert a["units"] == "1" and a["long_name"]
    for v in a.values():               # netCDF-safe attributes only
        assert isinstance(v, (str, float, int, np.ndarray)) and not isinstance(v, bool)


def test_classify_broadcasts_and_worst_regime_orders_by_harm():
    codes = classify([[0.0, 1.0]], [[0.1, -1.0]], [[np.nan, 0.001]], [[0.1, 0.2]], [[0.1, 0.19]], [[0.1], [0.2]],
                     R, DELTA)
    assert codes.shape == (2, 2)
    assert worst_regime(np.array([[NO_CONTACT, BACKWARD_ROLLING], [IMPACTS, FORWARD_RUB]])).tolist() == \
        [BACKWARD_ROLLING, IMPACTS]
    assert regime_counts([0, 0, 3])["no_contact"] == 2


# ------------------------------------------------------------- real short simulations
def _hold(chain, speed, dwell, initial="quiescent", offset=1e-4):
    from drillwhirl import hold, load_case, run_programme
    from drillwhirl.model.stability import auto_time_step

    opts = load_case("paper-two-disc").run.override(dt_s=auto_time_step(chain, speed), initial=initial,
                                                     initial_offset_m=offset)
    return run_programme(chain, hold(speed, dwell), opts)


def test_simulated_forward_synchronous_orbit_without_contact(paper_chain):
    ds = _hold(paper_chain, 0.1, 200.0)
    assert ds["regime"].values[0].tolist() == [NO_CONTACT, NO_CONTACT]
    assert ds["whirl_hz"].values[0] == pytest.approx([0.1, 0.1], rel=0.02)
    assert np.all(ds["bending_reversal_hz"].values[0] < 0.01)


def test_simulated_rolling_backward_whirl_at_minus_five_times_spin(paper_chain):
    ds = _hold(paper_chain, 0.2, 200.0, initial="backward-whirl")
    assert ds["regime"].values[0].tolist() == [BACKWARD_ROLLING, BACKWARD_ROLLING]
    assert ds["whirl_hz"].values[0] == pytest.approx([-1.0, -1.0], rel=0.02)
    assert ds["peak_hz"].values[0] == pytest.approx([-1.0, -1.0], rel=0.02)
    assert ds["bending_reversal_hz"].values[0] == pytest.approx([1.2, 1.2], rel=0.03)


def test_simulated_forward_rub_impacts_and_stick_slip(paper_chain):
    """20× the unbalance at 0.3 Hz: with μ = 0.05 full annular forward rub; with μ = 0.3
    the discs bounce (contact ~ 50-60 %, hundreds of impacts) and the top disc's spin
    stalls and reverses (spin_min < 0): stick-slip."""
    big = paper_chain.with_(eccentric_mass=paper_chain.eccentric_mass * 20)
    rub = _hold(big.with_contact(friction=0.05), 0.3, 400.0)
    assert rub["regime"].values[0].tolist() == [FORWARD_RUB, FORWARD_RUB]
    assert rub["whirl_hz"].values[0] == pytest.approx([0.3, 0.3], rel=0.02)
    ss = _hold(big, 0.3, 400.0)
    cf = ss["contact_fraction"].values[0]
    assert np.all((cf > 0.1) & (cf < 0.9)) and np.all(ss["contact_onsets"].values[0] > 50)
    assert ss["spin_min_hz"].values[0, 0] < 0.0
    assert ss["regime"].values[0, 0] == STICK_SLIP
    assert ss["regime"].values[0, 1] in (IMPACTS, STICK_SLIP)


def test_sweep_dataset_carries_regime_through_netcdf(tmp_path, paper_case):
    from drillwhirl.sweep.programme import SweepSpec
    from drillwhirl.netcdf import open_dataset, write_dataset
    from drillwhirl.study import run_case_sweep

    ds = run_case_sweep(paper_case, spec=SweepSpec(start_hz=0.1, stop_hz=0.18, step_hz=0.08, dwell_s=200.0,
                                                   direction="up"))
    assert ds["regime"].dims == ("step", "disc")
    assert ds["regime"].values[:, 0].tolist() == [NO_CONTACT, BACKWARD_ROLLING]
    back = open_dataset(write_dataset(ds, tmp_path / "s.nc"))
    assert back["regime"].dtype == np.int8
    np.testing.assert_array_equal(back["regime"].values, ds["regime"].values)
    assert back["regime"].attrs["flag_meanings"] == ds["regime"].attrs["flag_meanings"]
    for k in ("regime", "bending_reversal_hz", "bending_severity_m_per_s"):
        assert back[k].attrs["units"] and back[k].attrs["long_name"]
