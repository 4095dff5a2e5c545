"""String description, TOML parsing/validation, and the static axial force."""
import copy
import math

import numpy as np
import pytest

from drillwhirl import load_string
from drillwhirl.beam import (
    DrillString,
    Section,
    axial_force,
    mesh,
    neutral_point,
    string_from_table,
    string_to_table,
    string_weight,
    weight_on_bit,
    with_elements,
)
from drillwhirl.errors import InputError

G0 = 9.81
# Table 3, typed in independently of the preset
DO = 0.2286
PIPE = dict(L=150.0, di=0.0762, rho=8050.0)
COLLAR = dict(L=150.0, di=0.0381, rho=4 * 8050.0)


def hand_weight(sec, rho_f=0.0):
    return math.pi / 4 * (DO**2 - sec["di"] ** 2) * (sec["rho"] - rho_f) * G0 * sec["L"]


@pytest.fixture
def paper():
    return load_string("paper-drillstring")


@pytest.fixture
def table(paper):
    return string_to_table(paper)


# ----------------------------------------------------------------- preset and round trip
def test_preset_is_table_3(paper):
    assert [s.name for s in paper.sections] == ["drill pipe", "drill collar"]
    p, c = paper.sections
    assert (p.length_m, p.outer_diameter_m, p.inner_diameter_m, p.density_kg_m3) == \
        (150.0, DO, 0.0762, 8050.0)
    assert (c.length_m, c.outer_diameter_m, c.inner_diameter_m, c.density_kg_m3) == \
        (150.0, DO, 0.0381, 4 * 8050.0)
    for s in paper.sections:
        assert (s.youngs_modulus_pa, s.shear_modulus_pa) == (210e9, 77e9)
    assert (paper.top, paper.bottom, paper.n_elements) == ("pinned", "pinned", 20)
    assert paper.element_counts == (10, 10)
    assert paper.fluid_density_kg_m3 == 0.0 and paper.gravity_m_s2 == G0


def test_round_trip(paper, table):
    assert string_from_table(table) == paper
    assert string_to_table(string_from_table(table)) == table


def test_defaults():
    t = {"sections": [dict(name="a", length_m=10.0, outer_diameter_m=0.1, inner_diameter_m=0.05,
                           density_kg_m3=7800.0, youngs_modulus_pa=2e11, shear_modulus_pa=8e10)]}
    s = string_from_table(t)
    assert (s.n_elements, s.gravity_m_s2, s.fluid_density_kg_m3, s.top, s.bottom) == \
        (20, 9.81, 0.0, "pinned", "pinned")


def test_load_string_reads_only_the_string_table(tmp_path, table):
    import tomli_w

    doc = {"name": "x", "string": table, "stabilisers": {"depth_m": [1.0]},
           "contact": {"anything": "goes"}, "sweep": {}, "run": {}, "whirl": {}, "map": {}}
    p = tmp_path / "case.toml"
    p.write_text(tomli_w.dumps(doc))
    assert load_string(p) == string_from_table(table)
    assert load_string(str(p)) == string_from_table(table)


def test_elements_shared_by_length():
    def s(lengths, n):
        secs = tuple(Section(f"s{i}", L, 0.2, 0.1, 8000.0, 2e11, 8e10) for i, L in enumerate(lengths))
        return DrillString(secs, elements=n)

    assert s([150, 150], 20).element_counts == (10, 10)
    assert s([100, 200], 20).element_counts == (7, 13)
    assert s([10, 290], 20).element_counts == (1, 19)
    assert s([50, 100, 150], 12).element_counts == (2, 4, 6)
    assert sum(s([13, 71, 29], 17).element_counts) == 17
    m = mesh(s([100, 200], 20))
    assert m.n_elements == 20 and 100.0 in m.z_nodes  # section boundary is a node
    assert with_elements(s([100, 200], 20), 40).element_counts == (13, 27)


def test_per_section_elements(table):
    t = copy.deepcopy(table)
    del t["elements"]
    t["sections"][0]["elements"] = 4
    t["sections"][1]["elements"] = 6
    s = string_from_table(t)
    assert s.element_counts == (4, 6)
    assert mesh(s).n_elements == 10


# ----------------------------------------------------------------- bad input
def _set(t, path, value):
    keys = path.split(".")
    d = t
    for k in keys[:-1]:
        d = d[int(k)] if k.isdigit() else d[k]
    if value is _DELETE:
        del d[keys[-1]]
    else:
        d[keys[-1]] = value


_DELETE = object()


@pytest.mark.parametrize(
    "path,value,pattern",
    [
        ("sections.0.length_m", -150.0, r"string\.sections\[0\]\.length_m = -150\.0: .*> 0 m"),
        ("sections.1.outer_diameter_m", -0.2, r"string\.sections\[1\]\.outer_diameter_m .*> 0 m"),
        ("sections.0.inner_diameter_m", -0.01, r"sections\[0\]\.inner_diameter_m .*>= 0 m"),
        ("sections.0.inner_diameter_m", 0.2286, r"sections\[0\]\.inner_diameter_m .*< outer"),
        ("sections.1.inner_diameter_m", 0.3, r"sections\[1\]\.inner_diameter_m .*0\.2286 m"),
        ("sections.0.density_kg_m3", 0.0, r"density_kg_m3 = 0\.0: .*> 0 kg/m\^3"),
        ("sections.0.youngs_modulus_pa", float("nan"), r"youngs_modulus_pa .*finite.* Pa"),
        ("sections.0.shear_modulus_pa", float("inf"), r"shear_modulus_pa .*finite.* Pa"),
        ("sections.0.length_m", "150 m", r"length_m = '150 m': a finite number > 0 m"),
        ("sections.0.length_m", True, r"length_m = True"),
        ("sections.0.length_m", _DELETE, r"sections\[0\]\.length_m = None: required"),
        ("sections.0.name", "", r"sections\[0\]\.name"),
        ("sections.1.name", "drill pipe", r"sections\[1\]\.name = 'drill pipe'.*not used"),
        ("elements", 0, r"string\.elements = 0: an integer >= 2"),
        ("elements", 1, r"string\.elements = 1: an integer >= 2"),
        ("elements", 20.5, r"string\.elements = 20\.5: an integer"),
        ("elements", "20", r"string\.elements = '20': an integer"),
        ("sections.0.elements", 0, r"sections\[0\]\.elements = 0: an integer >= 1"),
        ("sections.0.elements", 5, r"sections\[1\]\.elements = None: give elements for every"),
        ("top", "hinged", r"string\.top = 'hinged': .*one of pinned, clamped, free"),
        ("bottom", "clamp", r"string\.bottom = 'clamp': did you mean 'clamped'\?"),
        ("gravity_m_s2", -9.81, r"gravity_m_s2 = -9\.81: .*>= 0 m/s\^2"),
        ("fluid_density_kg_m3", -1.0, r"fluid_density_kg_m3 = -1\.0: .*>= 0 kg/m\^3"),
        ("fluid_density_kg_m3", 9000.0, r"fluid_density_kg_m3 = 9000\.0: .*< lightest .*8050"),
        ("sections", [], r"string\.sections = \[\]: a non-empty array"),
        ("lenght", 3, r"string\.lenght = 3: unknown key; .*allowed keys"),
        ("element", 3, r"string\.element = 3: unknown key; did you mean 'elements'\?"),
        ("sections.0.outer_diameter", 0.2, r"sections\[0\]\.outer_diameter = 0\.2: unknown key; "
                                           r"did you mean 'outer_diameter_m'\?"),
        ("sections.1.density", 1.0, r"sections\[1\]\.density = 1\.0: unknown key; "
                                    r"did you mean 'density_kg_m3'\?"),
    ],
)
def test_bad_table_names_the_field(table, path, value, pattern):
    t = copy.deepcopy(table)
    _set(t, path, value)
    with pytest.raises(InputError, match=pattern) as info:
        string_from_table(t)
    assert "\n" not in str(info.value)


def test_bad_dataclass_values():
    with pytest.raises(InputError, match=r"length_m = -1\.0"):
        Section("a", -1.0, 0.2, 0.1, 8000.0, 2e11, 8e10)
    with pytest.raises(InputError, match=r"inner_diameter_m = 0\.3"):
        Section("a", 1.0, 0.2, 0.3, 8000.0, 2e11, 8e10)
    sec = Section("a", 1.0, 0.2, 0.1, 8000.0, 2e11, 8e10)
    with pytest.raises(InputError, match=r"DrillString\.top = 'fixed'"):
        DrillString((sec,), top="fixed")
    with pytest.raises(InputError, match=r"DrillString\.elements = 0"):
        DrillString((sec,), elements=0)
    with pytest.raises(InputError, match=r"extra_nodes_m\[1\] = 5\.0: a depth 0 <= z <= 1 m"):
        mesh(DrillString((sec,)), extra_nodes_m=[0.5, 5.0])


def test_unknown_case_name():
    with pytest.raises(InputError, match=r"case = 'paper-drilstring': did you mean 'paper-drillstring'"):
        load_string("paper-drilstring")


def test_bad_toml_file(tmp_path):
    p = tmp_path / "bad.toml"
    p.write_text("[string\nx = 1\n")
    with pytest.raises(InputError, match=r"case = .*valid TOML"):
        load_string(p)
    p.write_text("[contact]\nx = 1\n")
    with pytest.raises(InputError, match=r"string = None: a \[string\] table"):
        load_string(p)


# ----------------------------------------------------------------- axial force
def test_weight_and_axial_force_match_hand_calculation(paper):
    wp, wc = hand_weight(PIPE), hand_weight(COLLAR)
    w = wp + wc
    assert string_weight(paper) == pytest.approx(w, rel=1e-12)
    assert w == pytest.approx(2.32e6, rel=5e-3)  # the PHYSICS.md figure
    for h in (0.0, 1.0e6, 2.0e6, 3.5e6):
        n = axial_force(paper, h, [0.0, 150.0, 300.0])
        np.testing.assert_allclose(n, [h, h - wp, h - w], rtol=1e-12, atol=1e-6)
        assert weight_on_bit(paper, h) == pytest.approx(w - h, rel=1e-12, abs=1e-6)
    # the paper's 3.5 MN leaves the whole string in tension
    assert axial_force(paper, 3.5e6, [300.0])[0] > 0
    assert neutral_point(paper, 3.5e6) is None


def test_axial_force_is_linear_in_each_section(paper):
    z = np.linspace(0.0, 300.0, 301)
    n = axial_force(paper, 2.0e6, z)
    slope = np.diff(n) / np.diff(z)
    w1 = hand_weight(PIPE) / 150.0
    w2 = hand_weight(COLLAR) / 150.0
    np.testing.assert_allclose(slope[:150], -w1, rtol=1e-9)
    np.testing.assert_allclose(slope[150:], -w2, rtol=1e-9)
    # vectorised over hook loads
    nn = axial_force(paper, np.array([1.0e6, 2.0e6]), z)
    assert nn.shape == (2, z.size)
    np.testing.assert_allclose(nn[1], n)


def test_neutral_point(paper):
    wp, wc = hand_weight(PIPE), hand_weight(COLLAR)
    assert neutral_point(paper, 0.5 * wp) == pytest.approx(75.0, rel=1e-12)
    h = wp + 0.25 * wc
    assert neutral_point(paper, h) == pytest.approx(150.0 + 37.5, rel=1e-12)
    assert axial_force(paper, h, [neutral_point(paper, h)])[0] == pytest.approx(0.0, abs=1e-6)
    assert neutral_point(paper, -1.0) is None
    assert neutral_point(paper, wp + wc + 1.0) is None


def test_buoyancy_uses_buoyed_weight(table):
    t = copy.deepcopy(table)
    t["fluid_density_kg_m3"] = 1200.0
    s = string_from_table(t)
    w = hand_weight(PIPE, 1200.0) + hand_weight(COLLAR, 1200.0)
    assert string_weight(s) == pytest.approx(w, rel=1e-12)
