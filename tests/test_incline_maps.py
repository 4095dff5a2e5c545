"""Issue 12 maps: the two-disc speed × inclination trend against the static bound, and a
BHA map in the driller's units with the critical speeds (tiny grids; the full study is
benchmarks/inclination_study.py)."""
from __future__ import annotations

import numpy as np
import pytest

from drillwhirl.case import load_case
from drillwhirl.map import MapSpec, run_map
from drillwhirl.plots.map import _param_axis, _speed_axis, plot_map
from drillwhirl.regime.classify import LOW_SIDE
from drillwhirl.report.claims import REPRODUCED
from drillwhirl.report.claims_incline import inclination_claims, inclination_edges
from drillwhirl.theory import static_gravity_bound_deg


@pytest.mark.slow
def test_backward_whirl_region_shrinks_with_inclination_below_the_static_bound():
    """From backward whirl: at 0° every speed whirls backward; the region shrinks
    monotonically with the inclination; the measured edge lies below the static bound (an
    upper limit); and where backward whirl is lost the discs lie on the low side."""
    case = load_case("paper-two-disc")
    speeds, inc = (0.1, 0.3), (0.0, 0.25, 0.5, 1.0, 2.0)
    ds = run_map(MapSpec(case=case, speeds_hz=speeds, parameter="inclination", values=inc, initial="backward-whirl"),
                 serial=True)
    bound = static_gravity_bound_deg(case.chain, speeds, case.weights_n)
    st = {c.key: c.status for c in inclination_claims(ds, bound)}
    assert st == {"incline_trend": REPRODUCED, "incline_bound": REPRODUCED}, st
    e = inclination_edges(ds)
    assert e["backward_cells_per_inclination"][0] == len(speeds)
    assert (ds["worst_regime"].sel(inclination=2.0).values == LOW_SIDE).all()
    assert "lateral_force_n" in ds and float(ds["lateral_force_n"].sel(inclination=0.0).max()) == 0.0


@pytest.mark.slow
def test_bha_map_in_drillers_units_with_critical_speeds(tmp_path):
    """A BHA case over inclination: one station layout for every value, the critical-speed
    lines of the critical-speed analysis, Datasets in SI, figures in rpm."""
    case = load_case("bha-12.25in-tangent")
    ds = run_map(MapSpec(case=case, speeds_hz=(2.0,), parameter="inclination", values=(20.0, 30.0), dwell_s=1.0),
                 serial=True)
    assert ds.attrs["case_kind"] == "bha" and ds["speed"].attrs["units"] == "Hz"
    assert ds["inclination"].attrs["units"] == "deg" and ds["status"].values.min() == 0
    assert "critical_speed_hz" in ds and np.isfinite(ds["critical_speed_hz"].values).any()
    ratio = ds["lateral_force_n"].sel(inclination=20.0) / ds["lateral_force_n"].sel(inclination=30.0)
    np.testing.assert_allclose(ratio, np.sin(np.radians(20)) / np.sin(np.radians(30)), rtol=0.05)
    assert _speed_axis(ds) == (60.0, "rotary speed (rpm)")
    assert _param_axis(ds)[3] == "inclination (deg)"
    paths = plot_map(ds, tmp_path)
    assert all(p.stat().st_size > 10000 for p in paths)
