"""The sweep Dataset contract: dissipation signs, netCDF round trip, units, the CLI path.

Uses the session's coarse mode-1 run-up/run-down (conftest ``mode1_updown``), which has
impacts (the jump) and sustained rolling contact.
"""

import numpy as np
import xarray as xr
from click.testing import CliRunner

from drillwhirl.netcdf import open_dataset, write_dataset


def test_friction_never_supplies_power(mode1_updown):
    ds = mode1_updown
    assert ds.contact_fraction.values.max() > 0.99 and ds.contact_fraction.values.min() == 0.0
    # over every step and disc the largest friction power F_t·V_rel is <= 0 ...
    assert np.all(ds.friction_power_max_w.values <= 0.0)
    # ... and the friction work of every step is <= 0, strictly negative in contact
    assert np.all(ds.friction_work_j.values <= 0.0)
    in_contact = ds.contact_fraction.values.min(axis=1) > 0.99
    assert np.all(ds.friction_work_j.values[in_contact] < 0.0)
    assert np.all(ds.friction_work_j.values[ds.contact_fraction.values.max(axis=1) == 0] == 0.0)


def test_dataset_units_and_long_names(mode1_updown):
    ds = mode1_updown
    for name, var in ds.data_vars.items():
        assert var.attrs.get("long_name"), name
        if var.dtype.kind in "OUS":                 # string variables (direction) carry no unit
            continue
        assert "units" in var.attrs and var.attrs["units"], name
    for name, c in ds.coords.items():
        assert c.attrs.get("long_name"), name
    for key in ("speed_hz", "direction", "contact_fraction", "peak_hz", "peak_onesided_hz", "whirl_hz",
                "friction_power_max_w", "x", "y", "theta", "rho_over_clearance", "drive_speed_hz"):
        assert key in ds, key
    assert ds.peak_hz.attrs["units"] == "Hz" and ds.x.attrs["units"] == "m" and ds.theta.attrs["units"] == "rad"
    # the drive speed time series is the programme: constant within a step
    for k in (0, ds.sizes["step"] - 1):
        sel = ds.step_of_time.values == k
        np.testing.assert_allclose(ds.drive_speed_hz.values[sel], ds.speed_hz.values[k], rtol=1e-12)


def test_netcdf_round_trip_is_lossless(mode1_updown, tmp_path):
    ds = mode1_updown
    path = write_dataset(ds, tmp_path / "sub" / "sweep.nc")
    assert path.is_file()
    assert sorted(p.name for p in path.parent.iterdir()) == ["sweep.nc"]    # no temporary left behind
    back = open_dataset(path)
    xr.testing.assert_identical(back, ds)          # values, dims, coords, attrs of every variable
    for name in ds.variables:
        assert back[name].dtype == ds[name].dtype or ds[name].dtype.kind == "O", name
        if ds[name].dtype.kind == "f":
            np.testing.assert_array_equal(back[name].values, ds[name].values)


def test_cli_sweep_and_plot(tmp_path):
    """The CLI path end to end on a tiny programme: the file it writes is a sweep Dataset
    of the case, readable, and plots."""
    from drillwhirl.cli.main import main

    out = tmp_path / "s.nc"
    runner = CliRunner()
    res = runner.invoke(main, ["sweep", "paper-two-disc", "--start", "0.2", "--stop", "0.21", "--step", "0.01",
                               "--dwell", "40", "--direction", "up", "--no-progress", "--out", str(out)])
    assert res.exit_code == 0, res.output + str(res.exception)
    ds = open_dataset(out)
    assert ds.attrs["case"] == "paper-two-disc" and ds.sizes["step"] == 2
    np.testing.assert_allclose(ds.speed_hz.values, [0.2, 0.21])
    assert not (tmp_path / "s.nc.ckpt").exists()
    res = runner.invoke(main, ["plot", str(out), "--out", str(tmp_path / "fig")])
    assert res.exit_code == 0, res.output + str(res.exception)
    pngs = list((tmp_path / "fig").glob("*.png"))
    assert pngs and all(p.stat().st_size > 1000 for p in pngs)
