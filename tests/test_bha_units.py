"""BHA case files: field units and SI give identical results; buoyancy, weights and the
neutral point equal their closed forms; the presets load and show."""
import json
import math
import tomllib
from decimal import Decimal

import numpy as np
import pytest
from click.testing import CliRunner

from drillwhirl.bha import bha_from_table, bha_summary, linear_mass, quantity
from drillwhirl.case import case_from_table, load_case, preset_names
from drillwhirl.cli.main import main
from drillwhirl.critical import critical_speeds
from drillwhirl.statics import solve_statics

IN, FT, LBM, GAL, LBF = (Decimal(x) for x in ("0.0254", "0.3048", "0.45359237", "0.003785411784", "4.4482216152605"))
G_N = 9.80665


def _runner():
    try:
        return CliRunner(mix_stderr=False)
    except TypeError:  # click >= 8.2 keeps stderr apart by itself
        return CliRunner()


def field_units_bha(inclination="30 deg", wob="25 klbf"):
    return {
        "name": "field",
        "well": {"hole_diameter": "12.25 in", "inclination": inclination, "mud_density": "11 ppg"},
        "operation": {"weight_on_bit": wob},
        "model": {"max_element_length": "3.28084 ft"},
        "components": [
            {"kind": "bit", "length": "1.2 ft", "od": "8 in", "id": "2.5 in", "blade_od": "12.25 in", "blades": 6},
            {"kind": "stabiliser", "length": "7 ft", "od": "8 in", "id": "2.8125 in", "blade_od": "12.1875 in",
             "blades": 3},
            {"kind": "collar", "length": "31 ft", "od": "8 in", "id": "2.8125 in", "linear_weight": "150 lbm/ft"},
            {"kind": "stabiliser", "length": "7 ft", "od": "8 in", "id": "2.8125 in", "blade_od": "12.1875 in",
             "blades": 3},
            {"kind": "collar", "length": "31 ft", "od": "8 in", "id": "2.8125 in", "linear_weight": "150 lbm/ft",
             "count": 4},
            {"kind": "hwdp", "length": "31 ft", "od": "5 in", "id": "3 in", "linear_weight": "49.3 lbf/ft", "count": 3,
             "youngs_modulus": "30e6 psi"},
        ],
    }


def si_bha(inclination=30, wob=None):
    """The same BHA written in SI, with exact decimal conversions (as a user would compute them)."""
    s = lambda d: float(d)  # noqa: E731
    wob = s(Decimal(25000) * LBF) if wob is None else wob
    col = {"od": s(8 * IN), "id": s(Decimal("2.8125") * IN), "linear_weight": s(150 * LBM / FT)}
    stab = {"kind": "stabiliser", "length": s(7 * FT), "od": s(8 * IN), "id": s(Decimal("2.8125") * IN),
            "blade_od": s(Decimal("12.1875") * IN), "blades": 3}
    return {
        "name": "si",
        "well": {"hole_diameter": s(Decimal("12.25") * IN), "inclination": inclination,
                 "mud_density": s(11 * LBM / GAL)},
        "operation": {"weight_on_bit": wob},
        "model": {"max_element_length": s(Decimal("3.28084") * FT)},
        "components": [
            {"kind": "bit", "length": s(Decimal("1.2") * FT), "od": s(8 * IN), "id": s(Decimal("2.5") * IN),
             "blade_od": s(Decimal("12.25") * IN), "blades": 6},
            stab, {"kind": "collar", "length": s(31 * FT), **col}, dict(stab),
            {"kind": "collar", "length": s(31 * FT), **col, "count": 4},
            {"kind": "hwdp", "length": s(31 * FT), "od": s(5 * IN), "id": s(3 * IN),
             "linear_weight": s(Decimal("49.3") * LBM / FT), "count": 3,
             "youngs_modulus": s(Decimal("30e6") * LBF / IN / IN)},
        ],
    }


def _close(a, b, path="", rel=1e-12):
    if isinstance(a, dict):
        assert set(a) == set(b), path
        for k in a:
            if k != "name":
                _close(a[k], b[k], f"{path}.{k}", rel)
    elif isinstance(a, (list, tuple)):
        assert len(a) == len(b), path
        for i, (x, y) in enumerate(zip(a, b)):
            _close(x, y, f"{path}[{i}]", rel)
    elif isinstance(a, float):
        assert math.isclose(a, b, rel_tol=rel, abs_tol=1e-300), (path, a, b)
    else:
        assert a == b, (path, a, b)


def test_field_units_and_si_give_identical_results():
    field, si = bha_from_table(field_units_bha()), bha_from_table(si_bha())
    _close(bha_summary(field), bha_summary(si))
    sf, ss = solve_statics(field), solve_statics(si)
    assert len(sf.contacts()) > 3                      # the inclined BHA lies on the wall
    _close(sf.to_dict(), ss.to_dict())
    cf = critical_speeds(field, rpm=(20, 250))
    cs = critical_speeds(si, rpm=(20, 250))
    _close(cf.to_dict(), cs.to_dict())
    assert len(cf.critical) > 3 and cf.safe_rpm


def test_units_are_converted_exactly():
    assert quantity("8.5 in", "m", "x") == 0.2159
    assert quantity("30ft", "m", "x") == 9.144
    assert quantity("10 ppg", "kg/m^3", "x") == pytest.approx(float(10 * LBM / GAL), rel=1e-14)
    assert quantity("1.2 sg", "kg/m^3", "x") == 1200.0
    assert quantity("25 klbf", "N", "x") == pytest.approx(25 * 4448.2216152605, rel=1e-14)
    assert quantity("5000 ft*lbf", "N m", "x") == pytest.approx(5000 * 0.3048 * 4.4482216152605, rel=1e-14)
    assert quantity("2.5deg", "deg", "x") == 2.5
    assert quantity("120 rpm", "Hz", "x") == 2.0
    assert linear_mass("102 lbm/ft", "x") == pytest.approx(102 * 1.488164, rel=1e-6)
    # a weight per length is accepted by its dimension: lbf/ft is lbm/ft times g_n
    assert linear_mass("102 lbf/ft", "x") == linear_mass("102 ppf", "x") == linear_mass("102 lbm/ft", "x")
    assert linear_mass("1000 N/m", "x") == pytest.approx(1000 / G_N, rel=1e-14)


def _collar_string(mud, wob, inclination=0.0, n=6, density=7850.0):
    return {"well": {"hole_diameter": 0.2159, "inclination": inclination, "mud_density": mud},
            "operation": {"weight_on_bit": wob},
            "components": [{"kind": "collar", "length": 9.0, "od": 0.1651, "id": 0.0714375, "count": n,
                            "density": density}]}


def test_buoyancy_factor_buoyed_weight_and_neutral_point_closed_forms():
    rho_m, rho_s = 1198.26427, 7850.0
    area = math.pi / 4 * (0.1651**2 - 0.0714375**2)
    w_b = (rho_s - rho_m) * area * G_N                          # buoyed weight per length
    for inc in (0.0, 30.0):
        wob = 20e3
        s = bha_summary(bha_from_table(_collar_string(rho_m, wob, inc)))
        assert s["buoyancy_factor"] == pytest.approx(1 - rho_m / rho_s, rel=1e-14)
        assert s["air_weight_n"] == pytest.approx(rho_s * area * G_N * 54.0, rel=1e-14)
        assert s["buoyed_weight_n"] == pytest.approx(w_b * 54.0, rel=1e-14)
        cos_a = math.cos(math.radians(inc))
        assert s["neutral_point_m"] == pytest.approx(wob / (w_b * cos_a), rel=1e-12)
        assert s["hook_load_n"] == pytest.approx(w_b * 54.0 * cos_a - wob, rel=1e-12)
        assert s["weight_on_bit_n"] == wob
        c = s["components"]
        assert len(c) == 6 and c[0]["bottom_m"] == 0.0 and c[-1]["top_m"] == pytest.approx(54.0)
        assert c[2]["clearance_m"] == pytest.approx((0.2159 - 0.1651) / 2, rel=1e-14)
        assert c[2]["linear_weight_n_per_m"] == pytest.approx(w_b, rel=1e-14)
    # the field form of the buoyancy factor, 1 - MW[ppg]/65.5 for steel
    s = bha_summary(bha_from_table(_collar_string("10 ppg", 0.0)))
    assert s["buoyancy_factor"] == pytest.approx(1 - 10 / 65.5, abs=2e-4)
    assert s["neutral_point_m"] == 0.0                           # no weight on bit: zero force at the bit
    # a hook load gives the same operating point
    t = _collar_string(rho_m, None)
    t["operation"] = {"hook_load": w_b * 54.0 - 20e3}
    assert bha_summary(bha_from_table(t))["weight_on_bit_n"] == pytest.approx(20e3, rel=1e-10)
    # horizontal: no axial weight, so no neutral point with a weight on bit
    assert bha_summary(bha_from_table(_collar_string(rho_m, 1e3, 90.0)))["neutral_point_m"] is None


def test_presets_load_validate_and_show_with_comments():
    names = [n for n in preset_names() if n.startswith("bha-")]
    assert len(names) >= 2
    runner = _runner()
    for name in names:
        c = load_case(name)
        assert c.kind == "bha"
        kinds = {x.kind for x in c.bha.components}
        assert {"bit", "stabiliser", "collar", "mwd", "jar", "hwdp", "pipe"} <= kinds
        r = runner.invoke(main, ["case", "show", name])
        assert r.exit_code == 0 and "# " in r.stdout and "[[components]]" in r.stdout
        again = case_from_table(tomllib.loads(r.stdout), "shown")
        assert again.bha.buoyed_weight == c.bha.buoyed_weight
        r = runner.invoke(main, ["bha", name, "--json"])
        assert r.exit_code == 0, r.output
        d = json.loads(r.stdout)
        for key in ("length_m", "air_weight_n", "buoyed_weight_n", "buoyancy_factor", "weight_on_bit_n",
                    "hook_load_n", "neutral_point_m", "components"):
            assert key in d
        for j in d["components"]:
            for key in ("kind", "bottom_m", "top_m", "od_m", "id_m", "clearance_m", "linear_weight_n_per_m"):
                assert key in j
        assert d["components"][0]["kind"] == "bit" and np.all(np.diff([j["bottom_m"] for j in d["components"]]) > 0)
    vertical = load_case("bha-8.5in-vertical").bha
    tangent = load_case("bha-12.25in-tangent").bha
    assert vertical.well.inclination == 0 and vertical.well.hole_diameter == 0.2159
    assert tangent.well.inclination == 30 and tangent.well.hole_diameter == pytest.approx(0.31115)


def test_display_factors_agree_with_the_unit_registry():
    """The plain-number factors used for printing (units.INCH_M, units.KLBF_N) are the
    registry's own conversions, so a printed klbf or inch is what the input would read."""
    from drillwhirl.units import INCH_M, KLBF_N, to_si

    assert to_si("1 in", "m", "x") == pytest.approx(INCH_M, rel=1e-15)
    assert to_si("1 klbf", "N", "x") == pytest.approx(KLBF_N, rel=1e-15)
