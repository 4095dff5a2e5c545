"""Operating maps run serially: contract, parameters, resume, CLI errors, figures."""
from __future__ import annotations

import json

import numpy as np
import pytest
import xarray as xr
from click.testing import CliRunner

from drillwhirl.cli.main import main
from drillwhirl.errors import InputError
from drillwhirl.map import (PARAMETERS, CellStore, MapSpec, backward_speed_range, build_tasks, coexistence,
                            default_dwell_s, parse_param_option, parse_speeds, run_map, safe_intervals)
from drillwhirl.regime.classify import BACKWARD_ROLLING, NO_CONTACT

SPEEDS = (0.1, 0.18)
VALUES = (1.0, 2.0)


@pytest.fixture(scope="module")
def small_map(tmp_path_factory):
    from drillwhirl.case import load_case

    spec = MapSpec(case=load_case("paper-two-disc"), speeds_hz=SPEEDS, parameter="unbalance", values=VALUES,
                   dwell_s=200.0)
    cells = tmp_path_factory.mktemp("m") / "m.nc.cells"
    return spec, cells, run_map(spec, cells, serial=True)


def test_map_dataset_contract(small_map):
    spec, _, ds = small_map
    assert ds.attrs["drillwhirl_kind"] == "map"
    assert ds.attrs["parameter"] == "unbalance"
    assert ds["regime"].dims == ("speed", "unbalance", "disc")
    assert ds.sizes == {"speed": 2, "unbalance": 2, "disc": 2, "mode": 2}
    for name in ("regime", "whirl_hz", "contact_fraction", "max_normal_force_n", "bending_severity_m_per_s",
                 "safe", "worst_regime", "status", "lateral_mode_hz"):
        assert name in ds
    for name, v in {**ds.data_vars, **ds.coords}.items():
        if name != "disc_name":
            assert "units" in v.attrs and "long_name" in v.attrs, name
    for k, v in ds.attrs.items():
        assert isinstance(v, (str, int, float, np.integer, np.floating)) and not isinstance(v, bool), k
    assert (ds["status"] == 0).all()
    # 0.1 Hz: free forward whirl everywhere; 0.18 Hz (above f_1 = 0.155 Hz): rolling backward whirl
    assert (ds["regime"].sel(speed=0.1) == NO_CONTACT).all()
    assert (ds["regime"].sel(speed=0.18) == BACKWARD_ROLLING).all()
    np.testing.assert_array_equal(ds["safe"].values, [[1, 1], [0, 0]])
    assert ds["whirl_hz"].sel(speed=0.18).values == pytest.approx(-0.9, rel=0.02)
    assert ds["lateral_mode_hz"].values[0, 0] == pytest.approx(0.155, abs=0.002)


def test_cells_are_stored_and_reused(small_map):
    spec, cells, ds = small_map
    store = CellStore(cells)
    tasks = build_tasks(spec)[0]
    assert store.keys() == {t.key for t in tasks}
    stamps = {p: p.stat().st_mtime_ns for p in cells.glob("*.npz")}
    again = run_map(spec, cells, serial=True)
    assert json.loads(again.attrs["provenance_json"])["computed"] == 0
    assert json.loads(again.attrs["provenance_json"])["reused"] == 4
    assert {p: p.stat().st_mtime_ns for p in cells.glob("*.npz")} == stamps
    xr.testing.assert_identical(again.drop_attrs(), ds.drop_attrs())


def test_a_different_cell_is_not_mistaken_for_a_stored_one(small_map):
    spec, _, _ = small_map
    from dataclasses import replace

    k1 = {t.key for t in build_tasks(spec)[0]}
    k2 = {t.key for t in build_tasks(replace(spec, dwell_s=201.0))[0]}
    k3 = {t.key for t in build_tasks(replace(spec, initial="backward-whirl"))[0]}
    assert not (k1 & k2) and not (k1 & k3)


def test_analysis_helpers(small_map):
    _, _, ds = small_map
    rng = backward_speed_range(ds)
    assert rng["backward_lowest_speed_hz"].values.tolist() == [0.18, 0.18]
    assert safe_intervals(ds) == {1.0: [(0.1, 0.1)], 2.0: [(0.1, 0.1)]}
    c = coexistence(ds, ds)
    assert int(c["differs"].sum()) == 0 and int(c["hysteresis"].sum()) == 0


def test_default_dwell_resolves_the_slowest_synchronous_line():
    from drillwhirl.spectrum.averaged import SpectrumOptions

    assert default_dwell_s([0.05, 0.3]) == 1000.0
    d = default_dwell_s([0.005, 0.04])
    assert d == pytest.approx(4000.0)
    assert SpectrumOptions().resolution_hz(d) <= 0.005 / 4 + 1e-12


def test_parameter_registry_and_parsing():
    p, v = parse_param_option("friction=0.1:0.5:5")
    assert p.name == "friction" and v.tolist() == pytest.approx([0.1, 0.2, 0.3, 0.4, 0.5])
    assert parse_speeds("6rpm:12rpm:2").tolist() == pytest.approx([0.1, 0.2])
    assert set(PARAMETERS) >= {"hook_load", "unbalance", "friction", "contact_stiffness", "clearance"}
    from drillwhirl.case import load_case

    chain = load_case("paper-two-disc").chain
    assert PARAMETERS["unbalance"].apply(chain, 2.0).eccentric_mass.tolist() == [0.1, 0.1]
    assert PARAMETERS["friction"].apply(chain, 0.7).contact.friction == 0.7
    assert PARAMETERS["clearance"].apply(chain, 0.02).clearance.tolist() == [0.02, 0.02]
    assert PARAMETERS["contact_stiffness"].apply(chain, 2e5).contact.stiffness == 2e5
    for bad in ("friction", "friction=1:2", "friction=-1:1:3", "friction=1:0.5:3", "nosuch=1:2:3",
                "friction=a:b:3", "friction=0.1:0.5:0", "clearance=0:0.01:2"):
        with pytest.raises(InputError):
            parse_param_option(bad)


def test_hook_load_needs_a_string_case():
    from drillwhirl.case import load_case

    spec = MapSpec(case=load_case("paper-two-disc"), speeds_hz=(0.1,), parameter="hook_load", values=(2e6,),
                   dwell_s=100.0)
    with pytest.raises(InputError):
        build_tasks(spec)


@pytest.mark.parametrize("args", [
    ["--speeds", "0.1:0.2:2"],                                                    # neither axis
    ["--speeds", "0.1:0.2:2", "--param", "friction=0.1:0.3:2", "--hook-loads", "2MN:3MN:2"],
    ["--speeds", "0.1:0.2", "--param", "friction=0.1:0.3:2"],
    ["--speeds", "0:0.2:2", "--param", "friction=0.1:0.3:2"],
    ["--speeds", "0.1:0.2:2kN", "--param", "friction=0.1:0.3:2"],
    ["--speeds", "0.1:0.2:2", "--param", "nosuch=0.1:0.3:2"],
    ["--speeds", "0.1:0.2:2", "--param", "friction=0.1:0.3:2", "--initial", "sideways"],
    ["--speeds", "0.1:0.2:2", "--param", "friction=0.1:0.3:2", "--workers", "0"],
    ["--speeds", "0.1:0.2:2", "--param", "friction=0.1:0.3:2", "--workers", "two"],
    ["--speeds", "0.1:0.2:2", "--param", "friction=0.1:0.3:2", "--serial", "--workers", "2"],
    ["--speeds", "0.1:0.2:2", "--param", "friction=0.1:0.3:2", "--dwell", "-5"],
    ["--speeds", "0.1:0.2:2", "--param", "friction=0.1:0.3:2", "--dt", "1"],       # above the RK4 limit
    ["--speeds", "0.1:0.2:2", "--hook-loads", "2MN:3MN:2"],                         # not a string case
])
def test_cli_bad_input_exits_2_with_one_line_and_no_output(tmp_path, args):
    out = tmp_path / "m.nc"
    r = CliRunner().invoke(main, ["map", "paper-two-disc", *args, "--serial" if "--workers" not in args and
                                  "--serial" not in args else "--no-progress", "--out", str(out)])
    assert r.exit_code == 2, r.output
    assert r.output.strip().startswith("error:") and len(r.output.strip().splitlines()) == 1, r.output
    assert not out.exists() and not (tmp_path / "m.nc.cells").exists()


def test_cli_bad_out_path(tmp_path):
    r = CliRunner().invoke(main, ["map", "paper-two-disc", "--speeds", "0.1:0.2:2", "--param", "friction=0.1:0.3:2",
                                  "--serial", "--out", str(tmp_path / "m.txt")])
    assert r.exit_code == 2 and "error:" in r.output


def test_cli_map_then_plot(tmp_path):
    out = tmp_path / "m.nc"
    r = CliRunner().invoke(main, ["map", "paper-two-disc", "--speeds", "6rpm:10.8rpm:2", "--param",
                                  "friction=0.3:0.6:2", "--dwell", "150", "--serial", "--no-progress",
                                  "--out", str(out)])
    assert r.exit_code == 0, r.output
    assert "4 cells (4 computed, 0 reused" in r.output
    assert (tmp_path / "m.nc.cells").is_dir()
    r2 = CliRunner().invoke(main, ["plot", str(out), "--out", str(tmp_path / "figs")])
    assert r2.exit_code == 0, r2.output
    names = sorted(p.name for p in (tmp_path / "figs").iterdir())
    assert names == ["map_quantities.png", "map_regimes.png"]
    from drillwhirl.netcdf import open_dataset

    ds = open_dataset(out)
    assert ds.attrs["drillwhirl_kind"] == "map" and ds["regime"].dtype == np.int8
    assert ds["friction"].values.tolist() == [0.3, 0.6]


def test_plot_map_pair(small_map, tmp_path):
    from drillwhirl.plots.map import plot_map, plot_map_pair

    _, _, ds = small_map
    assert [p.name for p in plot_map(ds, tmp_path)] == ["map_regimes.png", "map_quantities.png"]
    assert plot_map_pair(ds, ds, tmp_path).is_file()


def test_cli_unreachable_scheduler_is_an_input_error(tmp_path):
    import dask

    out = tmp_path / "m.nc"
    with dask.config.set({"distributed.comm.timeouts.connect": "1s"}):
        r = CliRunner().invoke(main, ["map", "paper-two-disc", "--speeds", "0.1:0.2:2", "--param",
                                      "friction=0.1:0.3:2", "--dwell", "100", "--scheduler", "tcp://127.0.0.1:9",
                                      "--no-progress", "--out", str(out)])
    assert r.exit_code == 2, r.output
    assert r.output.startswith("error: --scheduler") and len(r.output.strip().splitlines()) == 1, r.output
    assert not out.exists() and not (tmp_path / "m.nc.cells").exists()
