"""``drillwhirl beam`` command, the beam dataset / netCDF round trip, and the plots."""
import json
import math

import numpy as np
import pytest
import xarray as xr
from click.testing import CliRunner

from drillwhirl import load_string, open_dataset, write_dataset
from drillwhirl.beam import (
    assemble,
    beam_dataset,
    min_hook_load,
    string_from_dataset,
    string_weight,
)


def _target():
    """The full CLI if it imports (other commands may not exist yet), else the command."""
    try:
        from drillwhirl.cli.main import main

        if "beam" in main.commands:
            return main, ["beam"]
    except ImportError:
        pass
    from drillwhirl.cli.beam import beam

    return beam, []


def run(*args):
    cmd, prefix = _target()
    try:
        runner = CliRunner(mix_stderr=False)
    except TypeError:  # click >= 8.2 keeps stderr apart by itself
        runner = CliRunner()
    return runner.invoke(cmd, [*prefix, *map(str, args)])


@pytest.fixture(scope="module")
def paper():
    return load_string("paper-drillstring")


# ----------------------------------------------------------------- CLI
def test_json_keys_and_values(paper):
    r = run("paper-drillstring", "--hook-load", "3.5MN", "--json")
    assert r.exit_code == 0, r.output
    d = json.loads(r.stdout)
    for key in ("weight_n", "frequencies_hz", "min_hook_load_n", "neutral_point_m",
                "axial_force_top_n", "axial_force_bottom_n", "weight_on_bit_n", "n_elements",
                "geometric_stiffness", "hook_load_n"):
        assert key in d
    w = string_weight(paper)
    assert d["hook_load_n"] == 3.5e6
    assert d["weight_n"] == pytest.approx(w, rel=1e-12)
    assert d["axial_force_top_n"] == pytest.approx(3.5e6)
    assert d["axial_force_bottom_n"] == pytest.approx(3.5e6 - w, rel=1e-12)
    assert d["weight_on_bit_n"] == pytest.approx(w - 3.5e6, rel=1e-12)
    assert d["neutral_point_m"] is None  # all in tension at 3.5 MN
    f = d["frequencies_hz"]
    assert len(f) == 5 and f == sorted(f) and f[0] > 0
    assert d["min_hook_load_n"] == pytest.approx(min_hook_load(paper), rel=1e-12)
    assert (d["n_elements"], d["geometric_stiffness"]) == (20, "exact")


def test_json_options(paper):
    r = run("paper-drillstring", "--hook-load", "2000kN", "--json", "--modes", "3",
            "--geometric", "averaged", "--elements", "40")
    assert r.exit_code == 0, r.output
    d = json.loads(r.stdout)
    assert len(d["frequencies_hz"]) == 3
    assert (d["n_elements"], d["geometric_stiffness"]) == (40, "averaged")
    assert d["frequencies_hz"][0] < 0  # 2 MN is below the minimum hook load: buckled
    w_pipe, w_collar = _hand_weights_per_metre()
    assert d["neutral_point_m"] == pytest.approx(150 + (2.0e6 - 150 * w_pipe) / w_collar,
                                                 rel=1e-12)


def _hand_weights_per_metre():
    """Table 3: pi/4 (do^2 - di^2) rho g for the drill pipe and the drill collar (N/m)."""
    area = [math.pi / 4 * (0.2286**2 - di**2) for di in (0.0762, 0.0381)]
    return area[0] * 8050 * 9.81, area[1] * 4 * 8050 * 9.81


def test_human_table():
    r = run("paper-drillstring", "--hook-load", "3.5MN")
    assert r.exit_code == 0, r.output
    assert "minimum hook load" in r.stdout and "MN" in r.stdout


def test_hook_loads_out_writes_reopenable_dataset(tmp_path, paper):
    out = tmp_path / "beam.nc"
    r = run("paper-drillstring", "--hook-loads", "1.5MN:4MN:11", "--out", out)
    assert r.exit_code == 0, r.output
    assert out.is_file()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["beam.nc"]  # no temp files left
    ds = open_dataset(out, "beam")
    assert ds.attrs["drillwhirl_kind"] == "beam"
    assert ds.sizes["hook_load"] == 11 and ds.sizes["mode"] == 5
    np.testing.assert_allclose(ds["hook_load"], np.linspace(1.5e6, 4e6, 11))
    assert string_from_dataset(ds) == paper


@pytest.mark.parametrize(
    "args,pattern",
    [
        (["--hook-load", "3.5XN"], r"--hook-load = '3\.5XN': unknown unit 'XN'"),
        (["--hook-load", "lots"], r"--hook-load = 'lots'"),
        (["--hook-loads", "1MN:2MN"], r"--hook-loads = '1MN:2MN': START:STOP:COUNT"),
        (["--hook-loads", "2MN:1MN:5"], r"--hook-loads .*STOP must be greater"),
        ([], r"--hook-load = None: give exactly one of"),
        (["--hook-load", "1MN", "--hook-loads", "1MN:2MN:3"], r"give exactly one of"),
        (["--hook-load", "1MN", "--modes", "0"], r"--modes = '0': an integer >= 1"),
        (["--hook-load", "1MN", "--modes", "999"], r"--modes = 999: an integer 1 <= n <= 40"),
        (["--hook-load", "1MN", "--elements", "0"], r"--elements = '0': an integer >= 1"),
        (["--hook-load", "1MN", "--elements", "1"], r"--elements = 1: an integer >= 2"),
        (["--hook-load", "1MN", "--geometric", "avg"], r"--geometric = 'avg': one of exact, averaged"),
    ],
)
def test_cli_bad_input_one_line_exit_2_no_file(tmp_path, args, pattern):
    import re

    out = tmp_path / "x.nc"
    r = run("paper-drillstring", *args, "--out", out)
    assert r.exit_code == 2, r.output
    err = r.stderr.strip()
    assert err.startswith("error: ") and "\n" not in err and "Traceback" not in r.output
    assert re.search(pattern, err), err
    assert list(tmp_path.iterdir()) == []


def test_cli_bad_case_file(tmp_path):
    case = tmp_path / "case.toml"
    case.write_text(
        '[string]\ntop = "pinned"\n[[string.sections]]\nname = "p"\nlength_m = -5.0\n'
        'outer_diameter_m = 0.2\ninner_diameter_m = 0.1\ndensity_kg_m3 = 8000.0\n'
        'youngs_modulus_pa = 2e11\nshear_modulus_pa = 8e10\n[contact]\nk = 1\n')
    r = run(case, "--hook-load", "1MN", "--out", tmp_path / "x.nc")
    assert r.exit_code == 2
    assert r.stderr.strip() == ("error: string.sections[0].length_m = -5.0: "
                                "a finite number > 0 m")
    assert not (tmp_path / "x.nc").exists()
    case.write_text(case.read_text().replace("length_m = -5.0", "length_m = 5.0")
                    .replace('top = "pinned"', 'top = "pined"'))
    r = run(case, "--hook-load", "1MN")
    assert r.exit_code == 2 and "did you mean 'pinned'" in r.stderr
    r = run(tmp_path / "nope.toml", "--hook-load", "1MN")
    assert r.exit_code == 2 and r.stderr.startswith("error: case = ")


# ----------------------------------------------------------------- dataset
@pytest.fixture(scope="module")
def ds(paper):
    return beam_dataset(paper, np.linspace(1.5e6, 4.0e6, 11), 5, case="paper-drillstring")


def test_dataset_contents(ds, paper):
    assert dict(ds.sizes) == {"hook_load": 11, "mode": 5, "z": 20 * 4 + 1}
    for name in ("frequency_hz", "mode_shape", "axial_force_n", "z_m", "weight_n",
                 "min_hook_load_n", "neutral_point_m", "weight_on_bit_n", "hook_load", "mode"):
        assert name in ds.variables
        assert ds[name].attrs["units"] and ds[name].attrs["long_name"]
    assert ds["frequency_hz"].dims == ("hook_load", "mode")
    assert ds["mode_shape"].dims == ("hook_load", "mode", "z")
    assert ds["axial_force_n"].dims == ("hook_load", "z")
    assert ds["z_m"].dims == ("z",) and ds["z_m"].attrs["units"] == "m"
    for v in ds.attrs.values():
        assert isinstance(v, (str, int, float, np.ndarray, np.number)) and not isinstance(v, bool)
    assert ds.attrs["drillwhirl_kind"] == "beam"
    z = ds["z_m"].values
    assert z[0] == 0.0 and z[-1] == pytest.approx(300.0) and np.all(np.diff(z) > 0)
    # mode shapes: max |w| = 1 with the largest-magnitude entry positive; zero at pins
    w = ds["mode_shape"].values
    np.testing.assert_allclose(np.abs(w).max(axis=-1), 1.0, rtol=1e-14)
    np.testing.assert_allclose(w.max(axis=-1), 1.0, rtol=1e-14)
    np.testing.assert_allclose(w[..., [0, -1]], 0.0, atol=1e-12)
    # neutral point NaN when the whole string is in tension
    h = ds["hook_load"].values
    npm = ds["neutral_point_m"].values
    w_tot = float(ds["weight_n"])
    assert np.all(np.isnan(npm[h > w_tot])) and np.all(np.isfinite(npm[h < w_tot]))
    np.testing.assert_allclose(ds["axial_force_n"].values[:, 0], h)
    assert float(ds["min_hook_load_n"]) == pytest.approx(min_hook_load(paper), rel=1e-12)


def test_first_mode_antinode_moves_up_with_hook_load(ds):
    # the paper's Fig. 10: more hook load moves the buckling-mode antinode to the centre
    h = ds["hook_load"].values
    stable = h > float(ds["min_hook_load_n"])
    w = ds["mode_shape"].sel(mode=1).values[stable]
    z_peak = ds["z_m"].values[np.argmax(w, axis=-1)]
    assert np.all(np.diff(z_peak) <= 1e-9) and z_peak[0] > z_peak[-1]


def test_netcdf_round_trip_is_lossless(ds, tmp_path):
    p = write_dataset(ds, tmp_path / "b.nc")
    back = open_dataset(p, "beam")
    xr.testing.assert_identical(ds, back)
    with xr.open_dataset(p) as raw:  # plain xarray reads it too
        assert raw.attrs["drillwhirl_kind"] == "beam"


def test_write_netcdf_is_atomic(ds, tmp_path, monkeypatch):
    final = tmp_path / "b.nc"
    final.write_bytes(b"old")

    def boom(self, *a, **k):
        raise RuntimeError("disk full")

    monkeypatch.setattr(xr.Dataset, "to_netcdf", boom)
    with pytest.raises(RuntimeError):
        write_dataset(ds, final)
    assert final.read_bytes() == b"old"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["b.nc"]


# ----------------------------------------------------------------- assemble contract
def test_assemble_contract_and_static_condensation(paper):
    stab = [75.0, 150.0, 212.3, 262.5]
    a = assemble(paper, 3.5e6, extra_nodes_m=stab)
    np.testing.assert_allclose(a.K, a.Ke + a.Kg, rtol=0, atol=0)
    np.testing.assert_allclose(a.Kg, a.Kg0 + 3.5e6 * a.Kg1, rtol=1e-14, atol=1e-14 * abs(a.Kg).max())
    assert a.K.shape == a.M.shape == (a.free_dofs.size,) * 2
    assert a.dof_index.shape == (a.z_nodes.size, 2)
    # pinned ends: the end deflections are not free, the rotations are
    assert a.translation_rows([0, a.z_nodes.size - 1]).tolist() == [-1, -1]
    assert np.all(a.free_position(a.dof_index[[0, -1], 1]) >= 0)
    nodes = [a.mesh.node_at(z) for z in stab]
    master = a.translation_rows(nodes)
    assert np.all(master >= 0)
    np.testing.assert_allclose(a.z_nodes[nodes], stab, atol=1e-12)
    w_pipe, w_collar = _hand_weights_per_metre()
    hand = [3.5e6 - w_pipe * min(z, 150) - w_collar * max(z - 150, 0) for z in stab]
    np.testing.assert_allclose(a.axial_force_n[nodes], hand, rtol=1e-12)
    # static condensation onto the stabiliser translations is exact for loads there
    slave = np.setdiff1d(np.arange(a.K.shape[0]), master)
    k = a.K
    kr = k[np.ix_(master, master)] - k[np.ix_(master, slave)] @ np.linalg.solve(
        k[np.ix_(slave, slave)], k[np.ix_(slave, master)])
    f = np.array([1.0, -2.0, 0.5, 3.0]) * 1e3
    full = np.zeros(k.shape[0])
    full[master] = f
    np.testing.assert_allclose(np.linalg.solve(kr, f), np.linalg.solve(k, full)[master], rtol=1e-9)
    q = a.expand(np.linalg.solve(k, full))
    assert q.shape == (a.mesh.n_dofs,) and q[a.dof_index[0, 0]] == 0.0


# ----------------------------------------------------------------- plots
def test_plot_beam_writes_three_pngs(ds, tmp_path):
    from drillwhirl.plots.beam import plot_beam

    paths = plot_beam(ds, tmp_path / "figs")
    assert len(paths) == 3
    for p in paths:
        assert p.is_file() and p.suffix == ".png" and p.stat().st_size > 10_000
        assert p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
