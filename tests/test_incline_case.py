"""Issue 12: gravity at case level, the vertical limit bit for bit, the BHA reduction, the
low-side regime, the inclination claims and bad input."""
from __future__ import annotations

import copy
import math
import subprocess
import sys

import numpy as np
import pytest
import tomli_w
import xarray as xr

from drillwhirl import RunOptions, SolverOptions, hold, run_programme
from drillwhirl.case import load_case
from drillwhirl.case.case import case_from_table
from drillwhirl.case.presets import read_case_table
from drillwhirl.map import MapSpec, build_tasks
from drillwhirl.model.equilibrium import static_equilibrium
from drillwhirl.model.initial import initial_state
from drillwhirl.model.layout import split_state
from drillwhirl.regime.classify import FORWARD_RUB, LOW_SIDE, classify
from drillwhirl.report.claims import DIFFERING, REPRODUCED
from drillwhirl.report.claims_incline import inclination_claims
from drillwhirl.study import case_chain
from drillwhirl.study.bha import fe_lateral_hz
from drillwhirl.study.bha_case import bha_case_chain
from drillwhirl.sweep.dataset import chain_parameters
from drillwhirl.theory import static_gravity_bound_deg


def _two_disc(**well):
    table, src = read_case_table("paper-two-disc")
    table = copy.deepcopy(table)
    if well:
        table["well"] = well
    return case_from_table(table, src)


def test_vertical_case_is_bit_identical():
    """[well] inclination = 0 (and a map over inclination at 0°) leaves the chain and a run
    unchanged to the last bit."""
    a, b = load_case("paper-two-disc"), _two_disc(inclination=0)
    assert chain_parameters(a.chain) == chain_parameters(b.chain)
    opts = RunOptions(solver=SolverOptions("rk4", dt=3e-3))
    ra = run_programme(a.chain, hold(0.15, 30.0), opts)
    rb = run_programme(b.chain, hold(0.15, 30.0), opts)
    for k in ("x", "y", "contact_fraction", "whirl_hz", "regime"):
        assert np.array_equal(ra[k].values, rb[k].values), k
    spec = MapSpec(case=a, speeds_hz=(0.15,), parameter="inclination", values=(0.0,))
    _, chains, _, _ = build_tasks(spec)
    base = MapSpec(case=a, speeds_hz=(0.15,), parameter="unbalance", values=(1.0,))
    _, chains0, _, _ = build_tasks(base)
    assert chain_parameters(chains[0]) == chain_parameters(chains0[0])
    s = load_case("paper-drillstring")
    ts, _ = case_chain(s)
    assert not ts.has_lateral_force


def test_inclined_chain_case_rests_on_the_low_side():
    """30°: F = (M + m) g sin 30° toward +x; the quiescent start is the static rest state,
    whose wall force is F less the springs (force balance); weight_n overrides g."""
    c = _two_disc(inclination="30 deg")
    F = 1.05 * 9.81 * 0.5
    np.testing.assert_allclose(c.chain.force_x, [F, F], rtol=1e-12)
    eq = static_equilibrium(c.chain)
    u = split_state(initial_state(c.chain, 0.1))
    np.testing.assert_array_equal(u.x, eq.x)
    np.testing.assert_allclose(eq.normal_force, F - c.chain.lateral_stiffness @ eq.x, rtol=1e-10)
    table, src = read_case_table("paper-two-disc")
    table = copy.deepcopy(table)
    table["well"] = {"inclination": 30.0}
    table["discs"]["weight_n"] = [2.0, 4.0]
    np.testing.assert_allclose(case_from_table(table, src).chain.force_x, [1.0, 2.0], rtol=1e-12)


def test_static_bound_of_table_1():
    """M̃(R/δ)²Ω²δ − (Kδ)ᵢ = W sin α at 0.3 Hz: 5.14° (PHYSICS.md: ≈ 5°)."""
    c = load_case("paper-two-disc")
    b = static_gravity_bound_deg(c.chain, [0.3], c.weights_n)[0]
    om = 2 * math.pi * 0.3
    expect = math.degrees(math.asin((1.05 * 25 * om**2 * 0.01 - 0.01) / (1.05 * 9.81)))
    assert b == pytest.approx(expect, rel=1e-12) and 5.0 < b < 5.3


@pytest.mark.parametrize("name", ["bha-8.5in-vertical", "bha-12.25in-tangent"])
def test_bha_reduction_matches_the_finite_element_modes(name):
    """Condensed stations: the lowest lateral frequencies (about the static state, no wall)
    within 3 % of the FE model's; masses add up over the tributary lengths; the lateral
    force is the buoyed tributary weight × sin α."""
    case = load_case(name)
    chain, attrs, red = bha_case_chain(case)
    fe = fe_lateral_hz(red, 4)
    np.testing.assert_allclose(red.lumped_hz[:4], fe, rtol=0.03)
    beam = red.state.beam
    lo, hi = red.lateral_edges_m[-1], red.lateral_edges_m[0]
    zm = 0.5 * (beam.z_nodes[1:] + beam.z_nodes[:-1])
    total = np.sum(beam.lateral_mass * np.diff(beam.z_nodes) * ((zm > lo) & (zm < hi)))
    assert red.lateral_mass_kg.sum() == pytest.approx(total, rel=0.02)
    np.testing.assert_allclose(chain.lateral_mass, red.lateral_mass_kg, rtol=1e-12)
    if case.bha.well.inclination:
        np.testing.assert_allclose(chain.force_x, red.weight_n * math.sin(math.radians(case.bha.well.inclination)))
    kinds = set(red.kind)
    assert "stabiliser" in kinds
    stab = [i for i, k in enumerate(red.kind) if k == "stabiliser"]
    assert np.all(red.radius_m[stab] > 0.1) and np.all(red.clearance_m[stab] < 1e-3)   # blades, near gauge


def test_low_side_regime_needs_a_lateral_force():
    args = dict(contact_fraction=1.0, whirl_hz=0.001, slip_mean_m_per_s=0.3, spin_mean_hz=0.2, spin_min_hz=0.2,
                speed_hz=0.2, radius_m=0.05, clearance_m=0.01)
    assert classify(**args) == FORWARD_RUB
    assert classify(**args, lateral_force_n=1.0) == LOW_SIDE
    assert classify(**{**args, "whirl_hz": 0.2}, lateral_force_n=1.0) == FORWARD_RUB


def _fake_map(backward: np.ndarray, inc) -> xr.Dataset:
    s, p = backward.shape
    return xr.Dataset({"backward_whirl_discs": (("speed", "inclination"), backward.astype(np.int8))},
                      coords={"speed": np.linspace(0.1, 0.3, s), "inclination": np.asarray(inc, float)},
                      attrs={"drillwhirl_kind": "map", "parameter": "inclination"})


def test_inclination_claims_can_fail():
    """Right data: reproduced; backward whirl that comes back at a larger inclination, or an
    edge above the bound: differing."""
    inc = [0.0, 0.5, 1.0, 1.5]
    good = np.array([[1, 0, 0, 0], [1, 1, 0, 0], [1, 1, 1, 0]])
    bound = [0.6, 1.2, 2.0]
    st = {c.key: c.status for c in inclination_claims(_fake_map(good, inc), bound)}
    assert st == {"incline_trend": REPRODUCED, "incline_bound": REPRODUCED}
    back = good.copy()
    back[0, 3] = 1
    assert {c.key: c.status for c in inclination_claims(_fake_map(back, inc), bound)}["incline_trend"] == DIFFERING
    high = {c.key: c.status for c in inclination_claims(_fake_map(good, inc), [0.1, 0.2, 0.3])}
    assert high["incline_bound"] == DIFFERING


@pytest.mark.parametrize("args,field", [
    (["map", "bha-8.5in-vertical", "--speeds", "40rpm:200rpm:3", "--weights-on-bit", "5rpm:45klbf:9"],
     "--weights-on-bit"),
    (["map", "paper-two-disc", "--speeds", "0.1:0.3:3", "--param", "inclination=0:95:3"], "--param"),
    (["map", "paper-two-disc", "--speeds", "0.1:0.3:3", "--param", "inclination=-5:30:3"], "--param"),
    (["map", "paper-two-disc", "--speeds", "0.1:0.3:3", "--weights-on-bit", "5klbf:10klbf:2"], "--weights-on-bit"),
])
def test_bad_map_axes_are_refused(tmp_path, args, field):
    out = tmp_path / "m.nc"
    r = subprocess.run([sys.executable, "-m", "drillwhirl.cli.main", *args, "--out", str(out)], capture_output=True,
                       text=True)
    assert r.returncode == 2, r.stderr
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"error: {field}"), r.stderr
    assert not out.exists()


def test_inclination_outside_0_90_in_a_case_file(tmp_path):
    table, _ = read_case_table("paper-two-disc")
    table = copy.deepcopy(table)
    table["well"] = {"inclination": 120.0}
    p = tmp_path / "inc.toml"
    p.write_text(tomli_w.dumps(table))
    r = subprocess.run([sys.executable, "-m", "drillwhirl.cli.main", "modes", str(p)], capture_output=True, text=True)
    assert r.returncode == 2 and r.stderr.count("\n") == 1 and "well.inclination" in r.stderr, r.stderr
