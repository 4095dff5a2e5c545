"""``drillwhirl predict`` and the branches Dataset: the JSON contract, the netCDF file,
the bifurcation diagram's consistency with the closed forms, and bad input (one line
naming the option, exit status 2, nothing written)."""
import json

import numpy as np
import pytest
import xarray as xr
from click.testing import CliRunner

from drillwhirl.cli.main import main
from drillwhirl.theory import branches
from drillwhirl.theory.linear import steady_response
from drillwhirl.theory.params import stack


def run(*args):
    return CliRunner().invoke(main, list(args))


def test_predict_json_contract():
    """JSON keys are exactly the five of the issue; onsets per disc with null where the
    orbit never reaches the wall in the examined range; intervals are [lo, hi] pairs."""
    r = run("predict", "paper-two-disc", "--speeds", "0.02:0.4:5", "--json")
    assert r.exit_code == 0, r.output
    d = json.loads(r.output)
    assert list(d) == ["forward_contact_onset_hz", "backward_whirl_hz", "drop_hz", "kinematic_floor_hz", "method"]
    assert len(d["forward_contact_onset_hz"]) == 2 and all(0.13 < v < 0.15 for v in d["forward_contact_onset_hz"])
    assert all(len(iv) == 2 and iv[0] < iv[1] for iv in d["backward_whirl_hz"])
    assert d["backward_whirl_hz"][0][0] == pytest.approx(d["drop_hz"])
    assert len(d["kinematic_floor_hz"]) == 2 and d["kinematic_floor_hz"][0] == pytest.approx(0.15532 * 0.2, rel=1e-3)
    assert d["method"]["name"] and len(d["method"]["assumptions"]) >= 5
    low = json.loads(run("predict", "paper-two-disc", "--speeds", "0.02:0.1:3", "--json").output)
    assert low["forward_contact_onset_hz"] == [None, None]


def test_predict_out_writes_branches(tmp_path):
    """--out writes the branches Dataset atomically (no temporary file left) and says so."""
    out = tmp_path / "br.nc"
    r = run("predict", "paper-two-disc", "--speeds", "0.02:0.3:4", "--out", str(out))
    assert r.exit_code == 0, r.output
    assert out.is_file() and sorted(p.name for p in tmp_path.iterdir()) == ["br.nc"]
    ds = xr.load_dataset(out)
    assert {"forward_free", "forward_rub", "backward_rolling_mode1"} <= set(ds["branch"].values)
    assert "wrote" in r.output and "backward whirl" in r.output


@pytest.mark.parametrize("args, field", [
    (["--speeds", "0.3:0.1:5"], "--speeds"),
    (["--speeds", "0:1:5"], "--speeds"),
    (["--speeds", "0.1:1"], "--speeds"),
    (["--speeds", "0.1:1:1"], "--speeds"),
    (["--excite-mode", "0"], "--excite-mode"),
    (["--excite-mode", "3"], "excite_mode"),
    (["--hook-load", "3MN"], "--hook-load"),
    (["--out", "x.txt"], "--out"),
    (["--json", "--out", "x.nc"], "--out"),
])
def test_predict_bad_input(tmp_path, monkeypatch, args, field):
    """One line on stderr that names the option, exit status 2, no traceback, no file."""
    monkeypatch.chdir(tmp_path)
    r = run("predict", "paper-two-disc", *args)
    assert r.exit_code == 2, r.output
    err = r.stderr if hasattr(r, "stderr") and r.stderr else r.output
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert len(lines) == 1 and lines[0].startswith("error: ") and field in lines[0], err
    assert "Traceback" not in r.output
    assert not list(tmp_path.glob("**/*.nc"))


def test_branches_dataset(paper_chain, tmp_path):
    """The bifurcation diagram: units and long_name on every variable; the free forward
    branch is the closed form and exists exactly where its orbit stays inside the
    clearance; the rub starts where the free orbit reaches the wall; the rolling branch of
    the in-phase family is stable down to its lowest admissible speed and whirls
    backward at −(R/ρ)(Ω − V/R); netCDF round trip."""
    ds = branches(paper_chain, speeds_hz=(0.02, 0.4), whirl_points=150)
    for k, v in ds.data_vars.items():
        assert "units" in v.attrs and "long_name" in v.attrs, k
    assert "assumptions" in ds.attrs and "method" in ds.attrs
    names = list(ds["branch"].values)
    sel = lambda name: ds.where(ds["branch_id"] == names.index(name), drop=True)
    free = sel("forward_free")
    p = stack(paper_chain).take(np.zeros(free.sizes["branch_point"], dtype=int))
    Z, _ = steady_response(p, 2 * np.pi * free["speed_hz"].values)
    np.testing.assert_allclose(free["amplitude_m"].values, np.abs(Z), rtol=1e-12)
    inside = (free["amplitude_m"].values < paper_chain.clearance).all(axis=1)
    np.testing.assert_array_equal(free["exists"].values.astype(bool), inside)
    rub = sel("forward_rub")
    assert rub["speed_hz"].values[0] == pytest.approx(free["speed_hz"].values[~inside].min(), rel=1e-2)
    roll = sel("backward_rolling_mode1")
    w, f = roll["whirl_hz"].values, roll["speed_hz"].values
    rho, V = roll["amplitude_m"].values[:, 0], roll["slip_m_per_s"].values[:, 0]
    np.testing.assert_allclose(w, -(f * 2 * np.pi * paper_chain.radius[0] - V) / rho / (2 * np.pi), rtol=1e-9)
    good = (roll["exists"].values == 1) & (roll["stable"].values == 1)
    assert good.sum() > 50 and np.all(w[good] < 0)
    path = tmp_path / "b.nc"
    ds.to_netcdf(path)
    back = xr.load_dataset(path)
    assert list(back["branch"].values) == names
    np.testing.assert_array_equal(back["stable"].values, ds["stable"].values)
