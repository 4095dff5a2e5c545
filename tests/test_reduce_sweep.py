"""The §3.1 five-stabiliser sweep end to end, contact onsets and the Fig. 11 plot."""
from __future__ import annotations

import warnings

import numpy as np
import pytest
import xarray as xr

from drillwhirl.case import load_case
from drillwhirl.plots import plot_dataset
from drillwhirl.reduce.onset import contact_onsets
from drillwhirl.netcdf import open_dataset, write_dataset
from drillwhirl.study import run_case_sweep


@pytest.fixture(scope="module")
def ds():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return run_case_sweep(load_case("paper-drillstring"), progress=False)


def test_string_sweep_has_the_sweep_contract_plus_onsets(ds):
    assert ds.attrs["drillwhirl_kind"] == "sweep" and ds.attrs["case_kind"] == "string"
    assert ds.sizes["step"] == 8 and ds.sizes["disc"] == 5
    for name in ("contact_fraction", "peak_hz", "whirl_hz", "spectrum_x", "spectrum_full", "rho_over_clearance",
                 "drive_speed_hz", "contact_onset_time_s", "contact_onset_speed_hz", "contact_order",
                 "sustained_contact_speed_hz", "max_penetration_over_clearance", "modal_participation",
                 "lateral_mode_shape"):
        assert name in ds, name
        assert ds[name].attrs.get("units") is not None and ds[name].attrs.get("long_name"), name
    for k, v in ds.attrs.items():
        assert isinstance(v, (str, int, float, np.ndarray, np.number)) and not isinstance(v, (bool, np.bool_)), k


def test_mode_one_sweep_contact_starts_at_the_mode_shape_antinode(ds):
    shape = ds.lateral_mode_shape.sel(mode=1).values
    first = int(np.flatnonzero(ds.contact_order.values == 1)[0])
    assert first == int(np.argmax(np.abs(shape))) == 4                # 250 m, in the collar
    assert ds.modal_participation.sel(mode=1).item() == pytest.approx(1.0)
    assert np.all(ds.contact_order.values >= 1)                       # every stabiliser touches
    on = ds.contact_onset_speed_hz.values
    assert on[first] <= 0.03 and np.all(on >= on[first])
    assert np.nanmax(ds.sustained_contact_speed_hz.values) <= 0.04
    # no contact during the first steps, far below f_1
    assert np.all(ds.contact_fraction.values[:3] == 0.0)


def test_rolling_backward_whirl_at_the_top_speed_with_small_penetration(ds):
    last = ds.isel(step=-1)
    assert np.all(last.contact_fraction.values == 1.0)
    R_over_d = ds.radius_m.values / ds.clearance_m.values
    ratio = last.whirl_hz.values / last.spin_mean_hz.values
    np.testing.assert_allclose(ratio, -R_over_d, rtol=0.015)           # V_rel ~ 0: rolls on the wall
    np.testing.assert_allclose(last.peak_hz.values, last.whirl_hz.values, rtol=0.02)
    assert float(ds.max_penetration_over_clearance.max()) < 0.02


def test_string_sweep_file_round_trip_and_fig11(ds, tmp_path):
    p = write_dataset(ds, tmp_path / "s.nc")
    back = open_dataset(p)
    np.testing.assert_array_equal(back.contact_order.values, ds.contact_order.values)
    assert back.attrs["contact_order_text"] == ds.attrs["contact_order_text"]
    paths = plot_dataset(back, tmp_path / "figs")
    names = {x.name for x in paths}
    assert {"fig11.png", "rho_time.png", "waterfall_full.png"} <= names
    assert (tmp_path / "figs" / "fig11.png").stat().st_size > 10_000


def _synthetic(rho: np.ndarray, dt: float = 0.5) -> xr.Dataset:
    nt, nd = rho.shape
    t = dt * np.arange(nt)
    step = (t // 10).astype(np.int64)
    ns = int(step.max()) + 1
    cf = np.array([[float(np.mean(rho[step == k, i] > 1)) for i in range(nd)] for k in range(ns)])
    rmax = np.array([[rho[step == k, i].max() for i in range(nd)] for k in range(ns)])
    return xr.Dataset(
        {"rho_over_clearance": (("time", "disc"), rho), "drive_speed_hz": (("time",), 0.01 * (1 + step)),
         "step_of_time": (("time",), step), "contact_fraction": (("step", "disc"), cf),
         "rho_max_over_clearance": (("step", "disc"), rmax), "speed_hz": (("step",), 0.01 * (1 + np.arange(ns))),
         "step_start_s": (("step",), 10.0 * np.arange(ns)), "dwell_s": (("step",), np.full(ns, 10.0))},
        coords={"time": t, "disc": np.arange(nd), "step": np.arange(ns),
                "disc_name": ("disc", np.array(["a", "b", "c", "d"], dtype=object))})


def test_contact_onset_order_ties_and_never():
    rho = np.full((60, 4), 0.5)
    rho[25:, 2] = 1.01          # c first (t = 12.5 s, step 1)
    rho[41:, 0] = 1.02          # a and b together at t = 20.5 s
    rho[41:, 1] = 1.005
    on = contact_onsets(_synthetic(rho))
    np.testing.assert_array_equal(on.contact_order.values, [2, 2, 1, 0])
    np.testing.assert_allclose(on.contact_onset_time_s.values[:3], [20.5, 20.5, 12.5])
    assert np.isnan(on.contact_onset_time_s.values[3]) and on.contact_onset_step.values[3] == -1
    np.testing.assert_allclose(on.contact_onset_speed_hz.values[:3], [0.03, 0.03, 0.02])
    np.testing.assert_allclose(on.sustained_contact_speed_hz.values[:3], [0.03, 0.03, 0.03])
    np.testing.assert_allclose(on.max_penetration_over_clearance.values, [0.02, 0.005, 0.01, 0.0], atol=1e-12)
    assert on.attrs["contact_order_text"].startswith("1: c at 12.5 s")
    assert on.attrs["contact_onset_resolution_s"] == 0.5
