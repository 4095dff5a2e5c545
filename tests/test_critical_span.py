"""Lateral frequencies about the static state: closed forms of a pinned span, the fall with
weight on bit to zero at buckling, wall contact raising the frequencies, the handbook's
critical speed, and the fixed--free bars of the axial and torsional analyses."""
import dataclasses
import math

import numpy as np
import pytest

from drillwhirl.bha import bha_from_table
from drillwhirl.case import load_case
from drillwhirl.critical import bha_axial_modes, critical_speeds, bha_lateral_modes, bha_torsional_modes
from drillwhirl.critical.modes import buckling_weight_on_bit
from drillwhirl.statics import solve_state, solve_statics, statics_model

E, G, RHO, G_N = 207e9, 79.3e9, 7850.0, 9.80665


def span(length, od=0.2, id_=0.1, hole=0.4, inclination=0.0, wob=0.0, element=0.5, top="pinned"):
    return bha_from_table({
        "well": {"hole_diameter": hole, "mud_density": 0.0, "inclination": inclination},
        "operation": {"weight_on_bit": wob},
        "model": {"top": top, "max_element_length": element, "stabilisers": "contact"},
        "components": [{"kind": "collar", "length": length, "od": od, "id": id_}],
    })


def f1_pinned(length, od=0.2, id_=0.1):
    ei = E * math.pi / 64 * (od**4 - id_**4)
    m = RHO * math.pi / 4 * (od**2 - id_**2)
    return math.pi / (2 * length**2) * math.sqrt(ei / m), ei, m


def test_no_axial_load_gives_the_pinned_span_frequency():
    L = 10.0
    f0, ei, m = f1_pinned(L)
    # horizontal, wall out of reach: no axial force at all
    st = solve_statics(span(L, inclination=90.0))
    assert not st.contacts() and np.all(st.axial_force == 0)
    f = bha_lateral_modes(st, "contact", 3).frequency_hz
    assert f[0] == pytest.approx(f0, rel=1e-6)                    # Hermite error with 20 elements: 4e-7
    assert f[1] == pytest.approx(4 * f0, rel=1e-5) and f[2] == pytest.approx(9 * f0, rel=1e-4)
    # vertical: the axial force from self-weight and WOB = W/2 has zero mean over the span,
    # so the first-order (Rayleigh) change of f1 vanishes; what is left is second order
    b = span(L)
    st = solve_statics(b, b.buoyed_weight / 2)
    assert bha_lateral_modes(st, "contact", 1).frequency_hz[0] == pytest.approx(f0, rel=1e-5)


def test_frequency_falls_like_sqrt_1_minus_P_over_PE_and_vanishes_at_buckling():
    """Between the bounds the self-weight explains: with N(z) = -P + w z,
    f0^2 (1 - P/P_E) <= f1^2 (monotonicity of K in N) <= f0^2 (1 - (P - wL/2)/P_E) (Rayleigh
    quotient of the sine), and P_E <= P_cr <= P_E + wL/2."""
    L = 10.0
    f0, ei, m = f1_pinned(L)
    p_e = math.pi**2 * ei / L**2
    w = m * G_N
    model = statics_model(span(L))
    ratios: list[float] = []
    for frac in (0.0, 0.2, 0.5, 0.8, 0.95):
        p = frac * p_e                                            # beyond the span's own weight: pushed from above
        st = solve_state(model, p, 0.0)
        f = bha_lateral_modes(st, "contact", 1).frequency_hz[0]
        lo = f0**2 * (1 - p / p_e)
        hi = f0**2 * (1 - (p - w * L / 2) / p_e)
        assert lo * (1 - 1e-7) <= f**2 <= hi * (1 + 1e-6), (frac, lo, f**2, hi)
        # so f / (f0 sqrt(1 - P/P_E)) departs from 1 by at most the self-weight's share
        ratios.append((f / (f0 * math.sqrt(1 - p / p_e))) ** 2 - 1)
        assert 0 <= ratios[-1] * (1 - 1e-6) <= (w * L / 2) / (p_e - p)
    st = solve_state(model, 0.0, 0.0)
    p_cr = buckling_weight_on_bit(st, "contact")
    assert p_e <= p_cr <= p_e + w * L / 2
    assert p_cr == pytest.approx(p_e + w * L / 2, rel=2e-3)       # Rayleigh's estimate, nearly exact here
    f_just_below = bha_lateral_modes(solve_state(model, p_cr * (1 - 1e-6), 0.0), "contact", 1).frequency_hz[0]
    assert 0 < f_just_below < 2e-3 * f0                           # f ~ sqrt(P_cr - P): zero at buckling
    above = solve_state(model, p_cr * 1.01, 0.0)                  # the straight span is unstable: it
    assert above.contacts() and above.method.endswith("curvature")   # buckles into the wall, which holds it
    assert bha_lateral_modes(above, "contact", 1).omega2[0] > 0


def test_an_inclined_bha_lying_on_the_wall_is_stiffer_than_the_same_bha_free():
    b = load_case("bha-12.25in-tangent").bha
    b = dataclasses.replace(b, model=dataclasses.replace(b.model, stabilisers="contact"))
    st = solve_statics(b)
    assert len(st.contacts()) > 10
    on_wall = bha_lateral_modes(st, "contact", 8).frequency_hz
    free = bha_lateral_modes(dataclasses.replace(st, side=np.zeros_like(st.side)), "contact", 8).frequency_hz
    assert np.all(on_wall > free)                                 # constraints raise every frequency
    assert on_wall[0] > 2 * free[0]
    # the default convention adds the stabilisers that are off the wall
    sup = bha_lateral_modes(st, "supports", 8).frequency_hz
    assert np.all(sup >= on_wall * (1 - 1e-12))


def test_handbook_single_span_critical_speed():
    """Pinned steel span in air: rpm = 33,055 sqrt(OD^2 + ID^2)/L^2 (L ft, OD/ID in).  The
    constant is 60 pi/8 sqrt(E/rho) in field units: 33,080 for E = 207 GPa and
    rho = 7850 kg/m^3, so the FE (discretisation error 4e-7) is 0.076 % above the handbook's
    33,055 (which corresponds to E/rho = 2.633e7 m^2/s^2: 30e6 psi with 490.4 lb/ft^3)."""
    out = []
    for od, id_, l_ft in ((6.5, 2.8125, 30.0), (8.0, 2.8125, 40.0), (5.0, 4.276, 31.0), (2.375, 1.995, 31.0),
                          (5.5, 4.778, 31.0)):
        L = l_ft * 0.3048
        st = solve_statics(span(L, od * 0.0254, id_ * 0.0254, hole=(od + 12) * 0.0254, inclination=90.0))
        assert not st.contacts()                                  # in air, off the wall, no axial load
        rpm_fe = 60 * bha_lateral_modes(st, "contact", 1).frequency_hz[0]
        rpm_hb = 33055 * math.sqrt(od**2 + id_**2) / l_ft**2
        out.append(rpm_fe / rpm_hb - 1)
        exact = 60 * math.pi / 8 * math.sqrt(E / RHO) * 0.0254 / 0.3048**2 * math.sqrt(od**2 + id_**2) / l_ft**2
        assert rpm_fe == pytest.approx(exact, rel=1e-6)
    assert all(abs(d - 7.56e-4) < 5e-6 for d in out), out
    # drill-pipe joint tables (31 ft span): 2-3/8 in -> 110 rpm, 5-1/2 in -> 260 rpm, +-15 %
    assert 33055 * math.sqrt(2.375**2 + 1.995**2) / 31**2 == pytest.approx(110, rel=0.15)
    assert 33055 * math.sqrt(5.5**2 + 4.778**2) / 31**2 == pytest.approx(260, rel=0.15)


@pytest.mark.parametrize("length,element", [(60.0, 0.5), (200.0, 1.0)])
def test_uniform_bar_axial_and_torsional_fixed_free(length, element):
    b = span(length, element=element)
    st = solve_statics(b)
    k = np.arange(1, 5)
    c_ax = math.sqrt(E / RHO)
    c_to = math.sqrt(G / RHO)
    ax = bha_axial_modes(st.beam, 4).frequency_hz
    to = bha_torsional_modes(st.beam, 4).frequency_hz
    exact_ax = (2 * k - 1) * c_ax / (4 * length)
    exact_to = (2 * k - 1) * c_to / (4 * length)
    h = element
    bound = ((2 * k - 1) * math.pi * h / (2 * length)) ** 2 / 24 * 1.01    # linear elements, consistent mass
    assert np.all(ax >= exact_ax) and np.all(ax / exact_ax - 1 <= bound)
    assert np.all(to >= exact_to) and np.all(to / exact_to - 1 <= bound)
    assert ax[0] == pytest.approx(exact_ax[0], rel=1e-4) and to[0] == pytest.approx(exact_to[0], rel=1e-4)


def test_critical_speeds_follow_the_excitation_orders():
    r = critical_speeds(load_case("bha-12.25in-tangent").bha, rpm=(10, 400), margin=0.05)
    f = r.frequencies
    for c in r.critical:
        assert c["rpm"] == pytest.approx(60 * f[c["kind"]][c["mode"] - 1] / c["order"], rel=1e-14)
        assert 10 <= c["rpm"] <= 400
    kinds = {(c["kind"], c["order"]) for c in r.critical}
    assert ("lateral", 1) in kinds and ("lateral", 6) in kinds and ("lateral", 3) in kinds
    assert ("torsional", 1) in kinds and not any(k == "axial" for k, _ in kinds)
    assert any(k == "axial" for k, _ in {(c["kind"], c["order"]) for c in
                                         critical_speeds(r.bha, rpm=(10, 400), tricone=True).critical})
    for lo, hi in r.safe_rpm:
        assert 10 <= lo < hi <= 400
        for c in r.all_critical_rpm:
            assert abs(lo - c) >= 0.05 * c * (1 - 1e-12) or lo >= c * 1.05 * (1 - 1e-12)
            assert not (c * 0.95 < 0.5 * (lo + hi) < c * 1.05)
    for key in ("lateral_hz", "axial_hz", "torsional_hz"):
        v = r.to_dict()[key]
        assert v == sorted(v) and len(v) >= 5
