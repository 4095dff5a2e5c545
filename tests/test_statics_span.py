"""Statics with one-sided wall contact: closed forms of a sagging span, equilibrium and
complementarity of the contact forces, stability of the state found."""
import dataclasses
import math

import numpy as np
import pytest
from scipy.optimize import minimize

from drillwhirl.beam.band_eigen import positive_definite
from drillwhirl.beam.banded import band_fix, band_matvec, band_to_dense, dense_to_band
from drillwhirl.bha import bha_from_table
from drillwhirl.case import load_case
from drillwhirl.statics import solve_box_qp, solve_state, solve_statics, statics_model, statics_sweep

E, RHO, G_N = 207e9, 7850.0, 9.80665
OD, ID = 0.2, 0.1
I = math.pi / 64 * (OD**4 - ID**4)
Q = RHO * math.pi / 4 * (OD**2 - ID**2) * G_N          # weight per length in air (N/m)


def span(length, hole, inclination=90.0, wob=0.0, mud=0.0, top="pinned", element=0.5):
    return bha_from_table({
        "well": {"hole_diameter": hole, "mud_density": mud, "inclination": inclination},
        "operation": {"weight_on_bit": wob},
        "model": {"top": top, "max_element_length": element},
        "components": [{"kind": "collar", "length": length, "od": OD, "id": ID}],
    })


def _complementary(st):
    gap = st.beam.node_gap
    free = ~st.fixed[0::2]
    w, f = st.deflection, st.node_force
    assert np.all(np.abs(w[free]) <= gap[free] * (1 + 1e-12))                 # inside the hole
    on = st.side != 0
    assert np.allclose(np.abs(w[on]), gap[on], rtol=1e-12, atol=0)            # on the wall
    assert np.all(np.sign(w[on]) == st.side[on])
    assert np.all(f[on] * st.side[on] >= 0)                                   # the wall only pushes
    assert np.all(f[free & ~on] == 0)


def test_horizontal_span_sags_5qL4_over_384EI():
    L = 10.0
    st = solve_statics(span(L, 0.3))
    sag = 5 * Q * L**4 / (384 * E * I)
    assert sag < (0.3 - OD) / 2 and st.contacts() == []
    mid = int(np.argmin(np.abs(st.z_nodes - L / 2)))
    assert st.deflection[mid] == pytest.approx(sag, rel=1e-9)
    assert st.max_deflection == pytest.approx(sag, rel=1e-9)
    assert st.bit_side_force == pytest.approx(Q * L / 2, rel=1e-9)
    assert st.top_side_force == pytest.approx(Q * L / 2, rel=1e-9)
    assert np.all(st.axial_force == 0.0)                                      # 90 deg, no WOB: no axial load


@pytest.mark.parametrize("length", [8.0, 30.0])
def test_span_beyond_the_clearance_lies_on_the_low_side_and_balances_its_weight(length):
    hole = 0.21                                                               # 5 mm radial clearance
    st = solve_statics(span(length, hole))
    assert 5 * Q * length**4 / (384 * E * I) > 0.005
    c = st.contacts()
    assert c and all(x["side"] == "low" and x["side_force_n"] > 0 for x in c)
    mid = int(np.argmin(np.abs(st.z_nodes - length / 2)))
    assert st.deflection[mid] == pytest.approx(0.005, rel=1e-12)              # mid-span touches
    total = st.bit_side_force + st.top_side_force + sum(x["side_force_n"] for x in c)
    assert total == pytest.approx(Q * length, rel=1e-9)
    assert st.lateral_weight == pytest.approx(Q * length, rel=1e-12)
    _complementary(st)
    if length == 8.0:                                                          # just touching: one node
        assert len(c) == 1 and c[0]["position_m"] == pytest.approx(length / 2)


def test_vertical_straight_below_buckling_and_buckled_into_the_wall_above():
    b = span(30.0, 0.21, inclination=0.0, wob=0.0, element=1.0)
    m = statics_model(b)
    st = solve_state(m, 0.0, 0.0)
    assert st.max_deflection == 0.0 and st.contacts() == []
    p_e = math.pi**2 * E * I / 30.0**2                                        # Euler load of the span
    st = solve_state(m, 1.5 * p_e, 0.0)                                       # pushed from above
    assert st.contacts() and st.method.endswith("negative curvature")
    _complementary(st)
    assert sum(st.node_force) == pytest.approx(0.0, abs=1e-9 * p_e)           # no lateral load
    fixed = st.fixed.copy()
    fixed[2 * st.contact_nodes] = True
    k = band_fix(st.stiffness.K, fixed[st.stiffness.free])
    assert positive_definite(k) is not None                                   # a stable state


def test_inclined_bha_equilibrium_complementarity_and_stability():
    b = load_case("bha-12.25in-tangent").bha
    st = solve_statics(b)
    _complementary(st)
    total = st.bit_side_force + st.top_side_force + sum(x["side_force_n"] for x in st.contacts())
    assert total == pytest.approx(st.lateral_weight, rel=1e-9)
    assert st.lateral_weight == pytest.approx(b.buoyed_weight * 0.5, rel=1e-12)   # sin 30 deg
    fixed = st.fixed.copy()
    fixed[2 * st.contact_nodes] = True
    assert positive_definite(band_fix(st.stiffness.K, fixed[st.stiffness.free])) is not None
    d = st.to_dict()
    for key in ("contacts", "bit_side_force_n", "max_deflection_m", "deflection"):
        assert key in d
    assert len(d["deflection"]["position_m"]) == len(d["deflection"]["lateral_m"]) == st.beam.n_nodes
    assert {"position_m", "side_force_n", "kind"} <= set(d["contacts"][0])


def test_warm_started_sweep_finds_the_same_states():
    b = load_case("bha-12.25in-tangent").bha
    wobs = np.linspace(0.2, 0.9, 4) * b.buoyed_weight
    for warm, w in zip(statics_sweep(b, wobs), wobs):
        cold = solve_statics(b, w)
        assert np.array_equal(warm.side, cold.side)
        assert np.allclose(warm.deflection, cold.deflection, rtol=1e-9, atol=1e-12)


def test_box_qp_matches_a_general_bounded_minimiser():
    rng = np.random.default_rng(3)
    n, kd = 24, 3
    a = np.zeros((n, n))
    for off in range(kd + 1):
        v = rng.normal(size=n - off)
        a += np.diag(v, off) + (np.diag(v, -off) if off else 0)
    a += np.eye(n) * (np.abs(a).sum(1).max() * 0.6)                         # SPD, banded
    f = rng.normal(size=n) * 5
    lo, hi = np.full(n, -0.3), np.full(n, 0.3)
    lo[::4], hi[::4] = -np.inf, np.inf                                        # some unbounded DOFs
    sol = solve_box_qp(dense_to_band(a, kd), f, lo, hi)
    ref = minimize(lambda u: 0.5 * u @ a @ u - f @ u, np.zeros(n), jac=lambda u: a @ u - f,
                   bounds=list(zip(lo, hi)), method="L-BFGS-B", options={"ftol": 1e-15, "gtol": 1e-12})
    assert np.allclose(sol.u, ref.x, atol=1e-6)
    r = band_matvec(dense_to_band(a, kd), sol.u) - f
    assert np.allclose(r, sol.reaction, atol=1e-10)
    assert np.all(sol.reaction[sol.side > 0] <= 1e-12) and np.all(sol.reaction[sol.side < 0] >= -1e-12)
    assert np.allclose(band_to_dense(dense_to_band(a, kd)), a)
    # an indefinite problem: the solver still ends at a stable bounded minimum
    b = a - np.eye(n) * (np.linalg.eigvalsh(a)[2] + 0.1)
    sol = solve_box_qp(dense_to_band(b, kd), f * 0, np.full(n, -0.3), np.full(n, 0.3))
    free = sol.side == 0
    assert np.all(np.linalg.eigvalsh(b[np.ix_(free, free)]) > 0) if free.any() else True
    assert 0.5 * sol.u @ b @ sol.u < 0
    assert dataclasses.is_dataclass(sol)
