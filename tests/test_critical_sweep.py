"""``drillwhirl critical-speeds`` and ``statics``: JSON keys, the weight-on-bit sweep Dataset
(lossless netCDF, units on every variable), the drillers' chart; one beam code for the paper
string and the BHA."""
import json

import numpy as np
import pytest
import xarray as xr
from click.testing import CliRunner

from drillwhirl import load_string, open_dataset
from drillwhirl.beam import assemble, frequency_sweep
from drillwhirl.beam.banded import band_to_dense
from drillwhirl.beam.profile import ElementBeam, lateral_bands, lateral_fixed_dofs
from drillwhirl.case import load_case
from drillwhirl.cli.main import main
from drillwhirl.critical import critical_sweep
from drillwhirl.critical.dataset import critical_dataset

CASE = "bha-12.25in-tangent"


def run(*args):
    try:
        r = CliRunner(mix_stderr=False)
    except TypeError:  # click >= 8.2 keeps stderr apart by itself
        r = CliRunner()
    return r.invoke(main, [str(a) for a in args])


def test_critical_speeds_json():
    r = run("critical-speeds", CASE, "--rpm", "40:220", "--margin", "0.1", "--json")
    assert r.exit_code == 0, r.stderr
    d = json.loads(r.stdout)
    for key in ("lateral_hz", "axial_hz", "torsional_hz"):
        assert d[key] == sorted(d[key]) and d[key][0] > 0
    assert d["critical_rpm"] and d["safe_rpm"]
    for c in d["critical_rpm"]:
        assert {"rpm", "kind", "mode", "order"} <= set(c) and 40 <= c["rpm"] <= 220
    crit = [c["rpm"] for c in d["critical_rpm"]]
    for lo, hi in d["safe_rpm"]:
        assert 40 <= lo < hi <= 220
        assert all(min(abs(lo - c), abs(hi - c)) >= 0.1 * c * (1 - 1e-9) or not lo < c < hi for c in crit)
        assert not any(lo < c < hi for c in crit)
    assert d["weight_on_bit_n"] == pytest.approx(25e3 * 4.4482216152605)
    assert d["buckling_weight_on_bit_n"] > d["weight_on_bit_n"] and not d["buckled"]


def test_statics_json_and_overrides():
    r = run("statics", CASE, "--weight-on-bit", "30 klbf", "--inclination", "45", "--json")
    assert r.exit_code == 0, r.stderr
    d = json.loads(r.stdout)
    assert d["weight_on_bit_n"] == pytest.approx(30e3 * 4.4482216152605) and d["inclination_deg"] == 45
    for key in ("contacts", "bit_side_force_n", "max_deflection_m", "deflection"):
        assert key in d
    assert {"position_m", "lateral_m"} == set(d["deflection"])
    assert all({"position_m", "side_force_n", "kind"} <= set(c) for c in d["contacts"])
    r = run("statics", CASE)                                   # the human-readable table
    assert r.exit_code == 0 and "bit side force" in r.stdout


def test_weight_on_bit_sweep_dataset_chart_and_round_trip(tmp_path):
    out = tmp_path / "crit.nc"
    r = run("critical-speeds", CASE, "--weight-on-bit", "5klbf:35klbf:7", "--rpm", "30:240", "--out", out)
    assert r.exit_code == 0, r.stderr
    ds = open_dataset(out, "critical")
    assert ds.sizes["weight_on_bit"] == 7 and "mode" in ds.dims
    for name, v in {**ds.data_vars, **ds.coords}.items():
        assert "units" in v.attrs and "long_name" in v.attrs, name
    wob = ds["weight_on_bit"].values
    assert wob[0] == pytest.approx(5e3 * 4.4482216152605) and np.all(np.diff(wob) > 0)
    lat = ds["lateral_hz"].values
    for j in range(ds.sizes["excitation"]):
        if ds["excitation_kind"].values[j] == "lateral":
            order = int(ds["excitation_order"].values[j])
            assert np.allclose(ds["critical_rpm"].values[:, j], 60 * lat / order, equal_nan=True)
    assert set(np.unique(ds["safe"].values)) <= {0, 1}
    assert ds.attrs["rpm_min"] == 30 and ds.attrs["rpm_max"] == 240 and ds.attrs["margin"] == 0.1
    again = xr.open_dataset(out).load()
    xr.testing.assert_identical(again, ds)
    figs = tmp_path / "figs"
    r = run("plot", out, "--out", figs)
    assert r.exit_code == 0, r.stderr
    assert (figs / "critical_chart.png").stat().st_size > 10000 and (figs / "critical_statics.png").exists()


def test_dataset_from_the_api_matches_the_single_analyses():
    bha = load_case(CASE).bha
    res = critical_sweep(bha, [50e3, 100e3], rpm=(20, 250))
    ds = critical_dataset(res)
    for i, r in enumerate(res):
        n = r.lateral.frequency_hz.size
        assert np.array_equal(ds["lateral_hz"].values[i, :n], r.lateral.frequency_hz)
        assert ds["n_contacts"].values[i] == len(r.state.contacts())
        assert ds["bit_side_force_n"].values[i] == r.state.bit_side_force
        assert np.array_equal(ds["support"].values[i].nonzero()[0][1:-1], r.lateral.supports)


def test_one_beam_code_for_the_paper_string_and_the_bha():
    """The paper string's matrices come out the same from the banded assembly of its
    per-element data, and the banded eigen-solver agrees with the dense one."""
    s = load_string("paper-drillstring")
    a = assemble(s, 2.5e6)
    m = a.mesh
    z = m.z_nodes
    beam = ElementBeam(z_nodes=z, ei=m.ei, lateral_mass=m.rho_a)
    fixed = lateral_fixed_dofs(m.n_nodes, [0, m.n_nodes - 1])
    band = lateral_bands(beam, a.axial_force_n, fixed)
    assert np.allclose(band_to_dense(band.K), a.K, rtol=0, atol=1e-9 * np.abs(a.K).max())
    assert np.array_equal(band_to_dense(band.M), a.M)
    dense = frequency_sweep(s, [2.1e6, 3.5e6], 5)
    banded = frequency_sweep(s, [2.1e6, 3.5e6], 5, solver="banded")
    assert np.allclose(banded.frequency_hz, dense.frequency_hz, rtol=1e-9)
    fine = frequency_sweep(s, [3.5e6], 8, elements=200)
    fine_b = frequency_sweep(s, [3.5e6], 8, elements=200, solver="banded")
    assert np.allclose(fine_b.frequency_hz, fine.frequency_hz, rtol=1e-8)
