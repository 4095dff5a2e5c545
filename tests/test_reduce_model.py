"""Reduction of the FE string to a stabiliser chain: condensation, lumping, torsion, checks."""
from __future__ import annotations

import math

import numpy as np
import pytest

from drillwhirl.beam import DrillString, Section, assemble, build_parts, min_hook_load
from drillwhirl.case import load_string
from drillwhirl.errors import InputError
from drillwhirl.model.chain import DiscChain
from drillwhirl.model.modes import lateral_modes, modal_participation, tune_to_mode
from drillwhirl.reduce import (
    chain_from_reduction,
    default_depths,
    reduce_string,
    static_condensation,
)
from drillwhirl.reduce.condense import mean_axial_force
from drillwhirl.reduce.lumping import mass_between, polar_inertia_between, torsional_stiffness_between
from drillwhirl.reduce.stations import lateral_edges, torsional_edges

PAPER = load_string("paper-drillstring")
H = 2.1e6


def uniform(length=300.0, elements=20, gravity=0.0, top="pinned", bottom="pinned") -> DrillString:
    sec = Section(name="pipe", length_m=length, outer_diameter_m=0.2286, inner_diameter_m=0.0762,
                  density_kg_m3=8050.0, youngs_modulus_pa=210e9, shear_modulus_pa=77e9)
    return DrillString(sections=(sec,), elements=elements, gravity_m_s2=gravity, top=top, bottom=bottom)


@pytest.fixture(scope="module")
def red5():
    return reduce_string(PAPER, H)


# --------------------------------------------------------------------------- stiffness
def test_condensed_stiffness_symmetric_positive_definite(red5):
    K = red5.stiffness_n_per_m
    assert K.shape == (5, 5)
    np.testing.assert_array_equal(K, K.T)
    assert np.linalg.eigvalsh(K)[0] > 0
    # a full matrix: the string couples every stabiliser with every other one
    assert abs(K[0, 4]) > 1e-6 * abs(K[0, 0])


def test_midspan_condensation_of_simply_supported_beam_is_48EI_over_L3():
    s = uniform(gravity=0.0)
    L = s.length_m
    ei = s.sections[0].bending_stiffness_n_m2
    red = reduce_string(s, 0.0, count=1)          # default depth L/2, no axial force (g = 0, H = 0)
    assert red.depths_m[0] == pytest.approx(L / 2)
    k = float(red.stiffness_n_per_m[0, 0])
    assert k == pytest.approx(48 * ei / L**3, rel=1e-10)
    # the same from the generic condensation on the assembled matrices (off-centre too)
    a = assemble(s, 0.0, extra_nodes_m=[L / 3])
    rows = a.translation_rows([a.mesh.node_at(L / 3)])
    b, x = L / 3, 2 * L / 3                        # point load at a: k = 3 EI L / (a² b²)
    assert static_condensation(a.K, rows)[0, 0] == pytest.approx(3 * ei * L / (b**2 * x**2), rel=1e-10)


def test_condensation_reproduces_static_deflections_at_the_masters(red5):
    a = assemble(PAPER, H, extra_nodes_m=red5.depths_m)
    nodes = [a.mesh.node_at(z) for z in red5.depths_m]
    rows = a.translation_rows(nodes)
    f = np.zeros(a.K.shape[0])
    load = np.array([1.0, -2.0, 0.5, 3.0, 1.5])
    f[rows] = load
    q = np.linalg.solve(a.K, f)
    np.testing.assert_allclose(red5.stiffness_n_per_m @ q[rows], load, rtol=1e-8, atol=1e-10)


def test_reduced_chain_buckles_at_the_fe_minimum_hook_load():
    z = default_depths(PAPER, 5)
    hmin = min_hook_load(parts=build_parts(PAPER, extra_nodes_m=z))
    above = reduce_string(PAPER, hmin * (1 + 1e-3), check=False)
    below = reduce_string(PAPER, hmin * (1 - 1e-3), check=False)
    assert np.linalg.eigvalsh(above.stiffness_n_per_m)[0] > 0 > np.linalg.eigvalsh(below.stiffness_n_per_m)[0]
    assert above.min_hook_load_n == pytest.approx(hmin)
    assert above.lumped_hz[0] > 0 > below.lumped_hz[0]


def test_buckled_hook_load_is_an_input_error_naming_the_minimum():
    with pytest.raises(InputError) as exc:
        reduce_string(PAPER, 2.0e6)
    msg = str(exc.value)
    assert exc.value.field == "hook_load_n" and "2.05094e+06" in msg and "buckled" in msg
    with pytest.raises(InputError) as exc:
        reduce_string(PAPER, 0.8e6, field_="--hook-load")
    assert exc.value.field == "--hook-load" and "minimum hook load" in str(exc.value)


def test_nearest_neighbour_compressed_span_is_an_input_error():
    # above H_min, but the span below a stabiliser at 290 m is in compression (taut string)
    with pytest.raises(InputError, match="compression"):
        reduce_string(PAPER, H, depths_m=[100.0, 200.0, 290.0], form="nearest-neighbour")
    red = reduce_string(PAPER, H, depths_m=[100.0, 200.0, 290.0])          # condensed: fine
    assert np.linalg.eigvalsh(red.stiffness_n_per_m)[0] > 0


def test_nearest_neighbour_is_a_taut_string_with_closed_form_frequencies():
    # g = 0: uniform tension T; N equal masses m = rho A l on equal spans l: taut string
    s = uniform(gravity=0.0)
    T, n = 2.0e6, 5
    red = reduce_string(s, T, count=n, form="nearest-neighbour")
    l = s.length_m / (n + 1)
    m = s.sections[0].mass_per_length_kg_m * l
    k = np.arange(1, n + 1)
    exact = 2 * np.sqrt(T / (m * l)) * np.sin(k * math.pi / (2 * (n + 1))) / (2 * math.pi)
    np.testing.assert_allclose(red.lumped_hz, exact, rtol=1e-12)
    np.testing.assert_allclose(np.diag(red.stiffness_n_per_m), 2 * T / l, rtol=1e-12)


def test_mean_axial_force_is_exact_over_section_joints():
    a, b = np.array([120.0, 0.0, 140.0]), np.array([180.0, 300.0, 150.0])
    z = [np.linspace(x, y, 200001) for x, y in zip(a, b)]
    from drillwhirl.beam.axial import axial_force

    num = [np.trapezoid(axial_force(PAPER, H, zz), zz) / (zz[-1] - zz[0]) for zz in z]
    np.testing.assert_allclose(mean_axial_force(PAPER, H, a, b), num, rtol=1e-9)


# --------------------------------------------------------------------------- masses, torsion
def test_tributary_masses_and_inertias_integrate_the_string(red5):
    L = PAPER.length_m
    le, te = lateral_edges(PAPER, red5.depths_m), torsional_edges(PAPER, red5.depths_m)
    np.testing.assert_allclose(le, [25, 75, 125, 175, 225, 275])
    np.testing.assert_allclose(te, [25, 75, 125, 175, 225, 300])
    pipe, collar = (s.mass_per_length_kg_m for s in PAPER.sections)
    np.testing.assert_allclose(red5.lateral_mass_kg, [50 * pipe, 50 * pipe, 25 * (pipe + collar),
                                                     50 * collar, 50 * collar], rtol=1e-12)
    total = mass_between(PAPER, 0.0, L)
    ends = mass_between(PAPER, 0.0, 25.0) + mass_between(PAPER, 275.0, L)   # carried by the pins
    assert red5.lateral_mass_kg.sum() + ends == pytest.approx(total, rel=1e-12)
    # polar inertia: rho J_p with J_p = pi/32 (do^4 - di^4); drive carries [0, 25 m]
    jp = [s.density_kg_m3 * math.pi / 32 * (s.outer_diameter_m**4 - s.inner_diameter_m**4) for s in PAPER.sections]
    assert red5.polar_inertia_kg_m2[-1] == pytest.approx(75 * jp[1], rel=1e-12)
    assert red5.polar_inertia_kg_m2.sum() == pytest.approx(polar_inertia_between(PAPER, 25.0, L), rel=1e-12)


def test_torsional_chain_drive_at_top_bit_free(red5):
    gj = [s.torsional_stiffness_n_m2 for s in PAPER.sections]
    seg = red5.torsional_segments_n_m_per_rad
    np.testing.assert_allclose(seg[:3], gj[0] / 50.0, rtol=1e-12)          # pipe spans
    np.testing.assert_allclose(seg[3:], gj[1] / 50.0, rtol=1e-12)
    # series across the joint: 140 m -> 160 m
    k = torsional_stiffness_between(PAPER, 140.0, 160.0)
    assert 1 / k == pytest.approx(10 / gj[0] + 10 / gj[1], rel=1e-12)
    Kt = red5.torsional_stiffness_n_m_per_rad
    np.testing.assert_array_equal(Kt, Kt.T)
    assert Kt[0, 0] == pytest.approx(seg[0] + seg[1])                        # drive spring + coupling
    assert Kt[-1, -1] == pytest.approx(seg[-1])                              # free bit end: no ground
    rows = Kt.sum(axis=1)                                                    # ground springs
    assert rows[0] == pytest.approx(seg[0], rel=1e-9)                        # only to the drive
    np.testing.assert_allclose(rows[1:], 0.0, atol=1e-9 * seg[0])


# --------------------------------------------------------------------------- frequencies, tuning
def test_lumped_frequencies_converge_to_the_fe_frequencies():
    errs = []
    for n in (5, 10, 20, 40):
        red = reduce_string(PAPER, 3.5e6, count=n)
        errs.append(float(np.max(np.abs(red.lumped_hz[:3] / red.fe_hz[:3] - 1))))
    assert all(b < a for a, b in zip(errs, errs[1:])), errs
    assert errs[0] > 0.05 and errs[-1] < 1e-3, errs


def test_eccentric_mass_is_part_of_the_lumped_mass(red5):
    c1 = chain_from_reduction(red5, eccentric_mass_kg=200.0, eccentricity_m=0.05)
    c2 = chain_from_reduction(red5, eccentric_mass_kg=2500.0, eccentricity_m=0.05)
    np.testing.assert_allclose(c1.lateral_mass, red5.lateral_mass_kg)
    np.testing.assert_allclose(lateral_modes(c1).frequency_hz, lateral_modes(c2).frequency_hz, rtol=1e-12)
    np.testing.assert_allclose(lateral_modes(c1).frequency_hz, red5.lumped_hz, rtol=1e-12)
    with pytest.raises(InputError, match=r"stabilisers\.eccentric_mass_kg\[0\]"):
        chain_from_reduction(red5, eccentric_mass_kg=20000.0, eccentricity_m=0.05)


@pytest.mark.parametrize("mode", [1, 2, 3, 4, 5])
def test_mode_tuning_on_five_discs_excites_one_mode(red5, mode):
    chain = tune_to_mode(chain_from_reduction(red5, eccentric_mass_kg=1000.0, eccentricity_m=0.05), mode)
    p = modal_participation(chain)
    assert p[mode - 1] == pytest.approx(1.0, abs=1e-12)
    assert np.max(np.delete(p, mode - 1)) < 1e-12
    phi = lateral_modes(chain).shapes[:, mode - 1]
    # mass-weighted pattern: m e_i ∝ |M_i phi_i|, phase 0 / pi by the sign of phi_i
    u = chain.unbalance
    np.testing.assert_allclose(u / u.sum(), np.abs(chain.lateral_mass * phi) / np.abs(chain.lateral_mass * phi).sum(),
                               rtol=1e-9, atol=1e-12)
    flip = np.isclose(np.mod(chain.phase - chain.phase[0], 2 * math.pi), math.pi)
    np.testing.assert_array_equal(flip, np.sign(phi) != np.sign(phi[0]))
    assert sum(chain.unbalance) == pytest.approx(5 * 1000.0 * 0.05)


def test_mode_one_antinode_is_in_the_collar(red5):
    chain = chain_from_reduction(red5, eccentric_mass_kg=1000.0, eccentricity_m=0.05)
    shape = lateral_modes(chain).shapes[:, 0]
    assert int(np.argmax(np.abs(shape))) == 4 and np.all(shape > 0)          # 250 m, same sign everywhere


def test_bad_reduction_arguments():
    with pytest.raises(InputError, match="stabilisers.form"):
        reduce_string(PAPER, H, form="tridiagonal")
    with pytest.raises(InputError, match="stabilisers.geometric"):
        reduce_string(PAPER, H, geometric="midpoint")
    with pytest.raises(InputError, match=r"stabilisers.depths_m\[1\]"):
        reduce_string(PAPER, H, depths_m=[100.0, 100.0])
    with pytest.raises(InputError, match=r"stabilisers.depths_m\[0\]"):
        reduce_string(PAPER, H, depths_m=[300.0])
    with pytest.raises(InputError, match="stabilisers.count"):
        reduce_string(PAPER, H, count=0)
    with pytest.raises(InputError, match="stabilisers.mass_kg"):
        reduce_string(PAPER, H, stabiliser_mass_kg=[1.0, 2.0])
    assert isinstance(chain_from_reduction(reduce_string(PAPER, H, count=2), eccentric_mass_kg=1.0,
                                           eccentricity_m=0.05), DiscChain)
