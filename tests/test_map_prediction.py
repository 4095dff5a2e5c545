"""Theory on the maps: the simulated map carries the predicted regime and the agreement,
``map --predict-only`` gives the predicted map alone, and the figures draw both."""
from __future__ import annotations

import json

import numpy as np
import pytest
from click.testing import CliRunner

from drillwhirl import load_case, open_dataset
from drillwhirl.cli.main import main
from drillwhirl.map import MapSpec, predicted_map, run_map
from drillwhirl.regime.classify import BACKWARD
from drillwhirl.theory import predict


@pytest.fixture(scope="module")
def small_map():
    case = load_case("paper-two-disc")
    spec = MapSpec(case=case, speeds_hz=(0.08, 0.16, 0.24), parameter="unbalance", values=(0.5, 1.5), dwell_s=600.0)
    return spec, run_map(spec, serial=True)


def test_simulated_map_carries_the_prediction_and_the_agreement(small_map):
    spec, ds = small_map
    for k in ("predicted_regime", "predicted_worst_regime", "predicted_drop_hz", "prediction_agrees"):
        assert k in ds and "long_name" in ds[k].attrs, k
    assert ds["predicted_regime"].dims == ds["regime"].dims
    summary = json.loads(ds.attrs["prediction_agreement_json"])
    agrees = ds["prediction_agrees"].values
    assert summary["cells"] == agrees.size and summary["agree"] == int(agrees.sum())
    assert ds.attrs["prediction_agree_fraction"] == pytest.approx(agrees.mean())
    # a cell agrees exactly when the two most harmful regimes are equal (rolling and
    # slipping backward whirl as one)
    merge = lambda c: np.where(np.isin(c, BACKWARD), BACKWARD[0], c)  # noqa: E731
    np.testing.assert_array_equal(agrees == 1, merge(ds["worst_regime"].values) ==
                                  merge(ds["predicted_worst_regime"].values))


def test_predicted_map_alone_matches_the_simulated_maps_prediction(small_map):
    spec, ds = small_map
    alone = predicted_map(spec)
    np.testing.assert_array_equal(alone["predicted_regime"].values, ds["predicted_regime"].values)
    assert alone.attrs["drillwhirl_kind"] == "predicted_map"
    # the predicted drop speed is the drop of predict() for each chain's unbalance, to the
    # resolution of the screen's whirl grid (128 points clustered at the floor, against
    # predict's 200: a few 1e-4 relative)
    chain = spec.case.chain
    for j, v in enumerate(spec.values):
        drop = predict(chain.with_(eccentric_mass=chain.eccentric_mass * v))["drop_hz"]
        assert alone["predicted_drop_hz"].values[j] == pytest.approx(drop, rel=2e-3)


def test_predict_only_cli_writes_a_map_and_its_figure(tmp_path):
    out = tmp_path / "pred.nc"
    r = CliRunner().invoke(main, ["map", "paper-two-disc", "--speeds", "6rpm:18rpm:40", "--param",
                                  "unbalance=0.5:2:25", "--predict-only", "--out", str(out)])
    assert r.exit_code == 0, r.output
    ds = open_dataset(out, "predicted_map")
    assert ds["predicted_worst_regime"].shape == (40, 25)
    assert not (tmp_path / "pred.nc.cells").exists()
    r = CliRunner().invoke(main, ["plot", str(out), "--out", str(tmp_path / "fig")])
    assert r.exit_code == 0, r.output
    assert (tmp_path / "fig" / "map_predicted.png").stat().st_size > 10_000


def test_branches_diagram_with_a_sweep_on_top(tmp_path, mode1_updown):
    b = tmp_path / "branches.nc"
    r = CliRunner().invoke(main, ["predict", "paper-two-disc", "--speeds", "0.05:0.4:30", "--out", str(b)])
    assert r.exit_code == 0, r.output
    sweep = tmp_path / "sweep.nc"
    from drillwhirl import write_dataset

    write_dataset(mode1_updown, sweep)
    r = CliRunner().invoke(main, ["plot", str(b), "--with", str(sweep), "--out", str(tmp_path / "fig")])
    assert r.exit_code == 0, r.output
    assert (tmp_path / "fig" / "branches.png").stat().st_size > 10_000
    r = CliRunner().invoke(main, ["plot", str(sweep), "--with", str(sweep), "--out", str(tmp_path / "fig2")])
    assert r.exit_code == 2 and "--with" in r.output
