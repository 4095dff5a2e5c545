"""Theory, screening: predicted regime maps against simulated map cells, the comparison
criterion itself, the codes shared with the classifier and the map Dataset.

The simulated grid is small (6 speeds × 3 unbalance scales from rest, 3 low-friction
cells started rolling; 1000 s per cell, the map's default dwell) and chosen across the
boundaries of docs/maps.md; the full maps are compared in benchmarks/theory_study.py.
"""
import json

import numpy as np
import pytest
import xarray as xr

from drillwhirl.case import load_case
from drillwhirl.errors import InputError
from drillwhirl.map.params import get_parameter
from drillwhirl.map import MapSpec, run_map
from drillwhirl.regime.classify import REGIMES, RegimeThresholds
from drillwhirl.theory import ScreenCriteria, agreement, predict_map, predicted_regime


def test_codes_and_thresholds_are_the_classifiers():
    """The screen calls rolling and slipping with the classifier's thresholds and codes."""
    th = RegimeThresholds()
    crit = ScreenCriteria()
    assert (crit.rolling_slip_ratio, crit.rolling_whirl_tolerance) == (th.rolling_slip_ratio,
                                                                      th.rolling_whirl_tolerance)
    codes = {c for c, _, _ in REGIMES}
    pred = predicted_regime(load_case("paper-two-disc").chain, np.linspace(0.05, 0.3, 6), "quiescent")["regime"]
    assert set(np.unique(pred)) <= codes


def test_agreement_criterion_can_fail():
    """agreement() counts a boundary shifted by one grid step as 'on a boundary' (also at
    the edge of the grid) and a wrong block as off it; merging rolling/slipping is explicit."""
    sim = np.zeros((6, 3), dtype=int)
    sim[2:5, :] = 3
    shifted = np.zeros_like(sim)
    shifted[3:6, :] = 3
    a = agreement(sim, shifted)
    assert a["agree"] == 12 and a["off_boundary"] == 0
    assert a["off_predicted_boundary"] == 3          # the edge row: the predicted boundary is off the grid
    wrong = np.full_like(sim, 3)
    wrong[2:5, :] = 0
    b = agreement(sim, wrong)
    assert b["agree_fraction"] == 0.0 and b["off_boundary"] > 0
    slip = sim.copy()
    slip[3, 1] = 4
    assert agreement(sim, slip)["agree"] == 18
    assert agreement(sim, slip, merge_backward=False)["agree"] == 17
    with pytest.raises(InputError):
        agreement(sim, sim[:5])


def _simulated(spec):
    ds = run_map(spec, serial=True)
    return ds["worst_regime"].transpose("speed", spec.parameter).values


def test_predicted_map_from_rest_matches_simulation(paper_case):
    """Speed × unbalance from rest across the lower (capture below the resonance), upper
    (transient capture above it) and no-contact boundaries: ≥ 90 % of the cells agree and
    every disagreement is on a boundary (one grid step)."""
    speeds = (0.12, 0.14, 0.17, 0.20, 0.23, 0.30)
    values = (0.5, 1.0, 2.0)
    spec = MapSpec(case=paper_case, speeds_hz=speeds, parameter="unbalance", values=values, dwell_s=1000.0)
    sim = _simulated(spec)
    p = get_parameter("unbalance")
    chains = [p.apply(paper_case.chain, v) for v in values]
    pred = predict_map(chains, speeds, "quiescent", "unbalance", values)
    q = pred["predicted_worst_regime"].transpose("speed", "unbalance").values
    a = agreement(sim, q)
    assert a["agree_fraction"] >= 0.9 and a["off_boundary"] == 0, (sim.tolist(), q.tolist(), a)
    assert (sim == 3).any() and (sim == 0).any()          # the grid does cross boundaries


def test_predicted_slipping_and_drop_from_backward_whirl(paper_case):
    """Started rolling on a slippery wall (μ_d = 0.05): below the predicted drop the disc
    leaves the wall, just above it the whirl slips (slip ratio > 0.1, the classifier's
    rule), well above it rolls — predicted from the steady slip of the rolling state."""
    ch = paper_case.chain.with_contact(friction=0.05)
    r = predicted_regime(ch, [0.06, 0.07, 0.09], "backward-whirl")
    pred = r["regime"][:, 0, :].max(axis=1)
    spec = MapSpec(case=paper_case, speeds_hz=(0.06, 0.07, 0.09), parameter="friction", values=(0.05,),
                   initial="backward-whirl", dwell_s=1000.0)
    sim = _simulated(spec)[:, 0]
    assert pred.tolist() == [0, 4, 3]
    assert sim.tolist() == pred.tolist()


def test_predict_map_dataset(tmp_path, paper_chain):
    """The predicted map is a Dataset over (speed, parameter, disc): every variable has
    units and long_name, the regime carries CF flags, the criteria and assumptions are in
    the attrs, and it round-trips through netCDF."""
    chains = [paper_chain.with_contact(friction=m) for m in (0.1, 0.3)]
    ds = predict_map(chains, np.linspace(0.05, 0.3, 6), "quiescent", "friction", [0.1, 0.3], units="1",
                     long_name="wall friction coefficient mu_d")
    for k, v in ds.data_vars.items():
        assert "units" in v.attrs and "long_name" in v.attrs, k
    assert ds["predicted_regime"].dims == ("speed", "friction", "disc")
    assert list(ds["predicted_regime"].attrs["flag_values"]) == [c for c, _, _ in REGIMES]
    assert json.loads(ds.attrs["criteria_json"])["capture_overshoot"] == ScreenCriteria().capture_overshoot
    path = tmp_path / "pred.nc"
    ds.to_netcdf(path)
    back = xr.load_dataset(path)
    np.testing.assert_array_equal(back["predicted_regime"].values, ds["predicted_regime"].values)


def test_screen_input_errors(paper_chain):
    """Bad input is refused with a field-level InputError, never a traceback from numpy."""
    with pytest.raises(InputError, match="initial"):
        predicted_regime(paper_chain, [0.1], "sideways")
    with pytest.raises(InputError, match="speeds_hz"):
        predicted_regime(paper_chain, [0.1, -1.0])
    with pytest.raises(InputError, match="chains"):
        predicted_regime([paper_chain, load_case("paper-drillstring").chain if False else paper_chain.with_(
            mass=np.ones(3), eccentric_mass=np.zeros(3), eccentricity=np.zeros(3), phase=np.zeros(3),
            polar_inertia=np.ones(3), lateral_damping=np.ones(3), torsional_damping=np.ones(3), radius=np.ones(3),
            clearance=np.ones(3), lateral_stiffness=np.eye(3), torsional_stiffness=np.eye(3), names=(),
            force_x=np.zeros(3), force_y=np.zeros(3))], [0.1])
    with pytest.raises(InputError, match="criteria.capture_overshoot"):
        ScreenCriteria(capture_overshoot=-1)
    with pytest.raises(InputError, match="values"):
        predict_map([paper_chain], [0.1], values=[1.0, 2.0])
