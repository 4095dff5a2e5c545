"""String cases: the preset, the [stabilisers]/[whirl] tables, reduced_chain and its attrs."""
from __future__ import annotations

import copy
import json
import tomllib

import numpy as np
import pytest

from drillwhirl.case import load_case
from drillwhirl.case import case_from_table, preset_text
from drillwhirl.errors import InputError
from drillwhirl.model.modes import modal_participation
from drillwhirl.model.stability import stability_report
from drillwhirl import ContactLaw
from drillwhirl.schema import options
from drillwhirl.study import reduced_chain
from drillwhirl.study import case_chain

BASE = tomllib.loads(preset_text("paper-drillstring"))
STRING_CONTACT_DEFAULTS = {o.file_key: o.default_for("string") for o in options(ContactLaw)}


def make(**changes):
    """The preset's table with top-level tables/keys replaced (None deletes)."""
    t = copy.deepcopy(BASE)
    for k, v in changes.items():
        if v is None:
            t.pop(k, None)
        else:
            t[k] = v
    return case_from_table(t, "test")


def stab(**kv):
    s = copy.deepcopy(BASE["stabilisers"])
    s.update(kv)
    return s


def _no_count(**kv):
    s = stab(**kv)
    s.pop("count")
    return s


def test_preset_validates_and_reduces():
    c = load_case("paper-drillstring")
    assert c.kind == "string" and c.hook_load_n == 2.1e6 and c.excite_mode == 1
    assert (c.sweep.start_hz, c.sweep.stop_hz, c.sweep.step_hz, c.sweep.dwell_s) == (0.005, 0.04, 0.005, 500.0)
    assert len(c.sweep.steps()) == 8
    chain, attrs = reduced_chain(c)
    assert chain.n == 5
    np.testing.assert_allclose(attrs["stabiliser_depths_m"], [50, 100, 150, 200, 250])
    np.testing.assert_allclose(chain.radius, 0.2286 / 2)
    np.testing.assert_allclose(chain.clearance, 0.01)
    np.testing.assert_allclose(chain.lateral_damping, 0.1)
    np.testing.assert_allclose(chain.torsional_damping, 0.08)
    assert chain.contact.stiffness == 1e8 and chain.contact.slip_velocity == 1e-3
    # tuned to mode 1 by the case
    assert modal_participation(chain)[0] == pytest.approx(1.0)
    # f_1 inside the sweep range, between the 0.025 and 0.030 Hz steps
    assert 0.025 < attrs["lumped_hz"][0] < 0.03 and 0.025 < attrs["fe_hz"][0] < 0.03
    assert attrs["hook_load_n"] > attrs["min_hook_load_n"] and attrs["neutral_point_m"] < 300.0


def test_attrs_are_plain_and_record_the_choices():
    _, attrs = reduced_chain(load_case("paper-drillstring"))
    for k, v in attrs.items():
        assert isinstance(v, (str, int, float, np.ndarray, np.number)) and not isinstance(v, (bool, np.bool_)), k
        if isinstance(v, np.ndarray):
            assert v.ndim == 1 and v.dtype.kind in "fi", k
    info = json.loads(attrs["reduction_json"])
    assert info["form"] == "condensed" and len(info["stiffness_n_per_m"]) == 5
    for word in ("equally spaced", "Guyan", "tributary", "bit end free", "k_s = 1e+08"):
        assert word in attrs["modelling_choices"]
    assert attrs["case_kind"] == "string"
    # the estimated penetration in rolling whirl at the top speed is a small fraction of delta
    assert attrs["rolling_penetration_estimate_over_clearance"] < 0.01


def test_time_step_resolves_the_wall_mode_of_the_lightest_disc():
    c = load_case("paper-drillstring")
    chain, _ = case_chain(c)
    rep = stability_report(chain, c.sweep.stop_hz)
    wall = np.sqrt((chain.contact.stiffness + np.diag(chain.lateral_stiffness)) / chain.lateral_mass)
    assert rep.contact_rad_s == pytest.approx(float(wall.max()))
    assert rep.auto_dt_s <= 2 * np.pi / wall.max() / 5 and rep.auto_dt_s < rep.rk4_limit_s
    assert 5e-3 < rep.auto_dt_s < 2e-2


def test_overrides_hook_load_and_count():
    c = load_case("paper-drillstring")
    chain, attrs = reduced_chain(c, hook_load_n=3.5e6, stabilisers=8)
    assert chain.n == 8 and attrs["hook_load_n"] == 3.5e6 and attrs["hook_load_source"] == "--hook-load"
    np.testing.assert_allclose(attrs["stabiliser_depths_m"], 300 * np.arange(1, 9) / 9)
    with pytest.raises(InputError) as exc:
        reduced_chain(c, hook_load_n=1.9e6)
    assert exc.value.field == "--hook-load" and "minimum hook load 2.05" in str(exc.value)
    with pytest.raises(InputError, match="--stabilisers"):
        reduced_chain(c, stabilisers=0)


def test_string_contact_defaults_apply_only_to_missing_keys():
    chain, attrs = reduced_chain(make(contact={"friction_coefficient": 0.2}))
    assert chain.contact.stiffness == STRING_CONTACT_DEFAULTS["stiffness_n_per_m"]
    assert chain.contact.damping == STRING_CONTACT_DEFAULTS["damping_n_s_per_m"]
    assert chain.contact.friction == 0.2
    assert attrs["wall_stiffness_source"] == "string default"
    chain, attrs = reduced_chain(make(contact={"stiffness_n_per_m": 3e8}))
    assert chain.contact.stiffness == 3e8 and attrs["wall_stiffness_source"] == "case"


def test_given_depths_lists_and_nearest_neighbour():
    c = make(stabilisers=_no_count(depths_m=[60.0, 160.0, 240.0], eccentric_mass_kg=[100.0, 200.0, 300.0],
                                   mass_kg=[500.0, 0.0, 500.0], form="nearest-neighbour"))
    chain, attrs = reduced_chain(c)
    assert chain.n == 3 and attrs["reduction_form"] == "nearest-neighbour"
    assert attrs["stabiliser_depths_rule"] == "given"
    K = chain.lateral_stiffness
    assert K[0, 2] == 0.0 and K[0, 1] < 0                                # nearest neighbours only
    np.testing.assert_allclose(np.sum(chain.unbalance), (100 + 200 + 300) * 0.05)
    assert attrs["lumped_mass_kg"][0] == pytest.approx(float(chain.mass[0] + chain.eccentric_mass[0]))


@pytest.mark.parametrize("stabilisers, field, text", [
    (stab(cuont=5), "stabilisers.cuont", "did you mean 'count'"),
    (stab(count=0), "stabilisers.count", ">= 1"),
    (stab(count=2.5), "stabilisers.count", "integer"),
    (stab(depths_m=[50.0, 100.0]), "stabilisers.count", "number of stabilisers.depths_m"),
    (_no_count(depths_m=[100.0, 50.0]), "stabilisers.depths_m[1]", "increasing"),
    (_no_count(depths_m=[0.0, 50.0]), "stabilisers.depths_m[0]", "> 0 m"),
    (_no_count(depths_m=[50.0, 300.0]), "stabilisers.depths_m[1]", "strictly inside"),
    (_no_count(depths_m="50"), "stabilisers.depths_m", "list"),
    (stab(form="tridiagonal"), "stabilisers.form", "'condensed'"),
    (stab(geometric="midpoint"), "stabilisers.geometric", "'exact'"),
    (stab(clearance_m=-0.01), "stabilisers.clearance_m[0]", "> 0 m"),
    (stab(clearance_m=[0.01, 0.01]), "stabilisers.clearance_m", "a list of 5 numbers"),
    (stab(eccentric_mass_kg=-1.0), "stabilisers.eccentric_mass_kg[0]", ">= 0 kg"),
    (stab(eccentric_mass_kg=20000.0), "stabilisers.eccentric_mass_kg[0]", "lumped mass"),
    (stab(mass_kg=[1.0, "x", 1.0, 1.0, 1.0]), "stabilisers.mass_kg[1]", ">= 0 kg"),
    (stab(radius_m=0.0), "stabilisers.radius_m[0]", "> 0 m"),
    (stab(names=["a", "b"]), "stabilisers.names", "list of 5 strings"),
])
def test_bad_stabilisers_table(stabilisers, field, text):
    with pytest.raises(InputError) as exc:
        reduced_chain(make(stabilisers=stabilisers))
    assert exc.value.field == field, str(exc.value)
    assert text in str(exc.value)


@pytest.mark.parametrize("whirl, field", [
    ({"lateral_damping": 0.1}, "whirl.lateral_damping"),
    ({"lateral_damping_n_s_per_m": -0.1}, "whirl.lateral_damping_n_s_per_m[0]"),
    ({"torsional_damping_n_m_s_per_rad": [0.1, 0.1]}, "whirl.torsional_damping_n_m_s_per_rad"),
])
def test_bad_whirl_table(whirl, field):
    with pytest.raises(InputError) as exc:
        reduced_chain(make(whirl=whirl))
    assert exc.value.field == field


def test_missing_hook_load_and_count_override_conflicting_with_depths():
    with pytest.raises(InputError, match="required for a string case"):
        reduced_chain(make(hook_load_n=None))
    c = make(stabilisers=_no_count(depths_m=[100.0, 200.0]))
    with pytest.raises(InputError) as exc:
        reduced_chain(c, stabilisers=5)
    assert exc.value.field == "--stabilisers" and "depths_m" in str(exc.value)
    assert reduced_chain(c, stabilisers=2)[0].n == 2
