"""Claims that can fail: every claim of the report, fed data that agree with its criterion
and data that contradict it (a shifted onset, a forward whirl, a window that does not
follow f1(H), ...), turns reproduced and differing accordingly.  The whole reporting path
(claims.json with the criteria, report.md) runs on small synthetic Datasets, and no status
or report number is typed into the source.

Synthetic data: ``claims_data.py`` (the variables and attrs the claims read, with the values
a faithful run gives).
"""
from __future__ import annotations

import ast
import json
import re
from pathlib import Path

import numpy as np
import pytest

import claims_data as D
from drillwhirl.netcdf import write_dataset
from drillwhirl.report import claims as C
from drillwhirl.report.claims_incline import BOUND_VAR, inclination_claims
from drillwhirl.report.criteria import Allowed, Claim, Criterion
from drillwhirl.report.write import write_report

REPORT_SRC = Path(__file__).resolve().parents[1] / "src" / "drillwhirl" / "report"


@pytest.fixture(scope="module")
def beam():
    return D.beam()


@pytest.fixture(scope="module")
def maps():
    rest, back = D.two_disc_maps()
    return {"map_string": D.string_map(), "map_two_disc_rest": rest, "map_two_disc_backward": back}


def _two_disc(mode1=None, mode2=None, low=None):
    mode1 = mode1 if mode1 is not None else D.two_disc_sweep(1)
    mode2 = mode2 if mode2 is not None else D.two_disc_sweep(2)
    low = low if low is not None else D.two_disc_sweep(2, start=0.096, stop=0.4, direction="up", no_contact=True)
    return {c.key: c for c in C.two_disc_claims(mode1, mode2, low)}


def _claim(key, **data):
    """The claim ``key`` computed from the given Datasets (defaults: faithful synthetic runs)."""
    if key in ("weight", "hmin", "h35", "f1_hook", "antinode"):
        return {c.key: c for c in C.beam_claims(data["beam"])}[key]
    if key.startswith("fig11"):
        return {c.key: c for c in C.string_claims(data["strings"], data.get("beam"))}[key]
    if key.startswith("incline_"):
        inc = data.get("incline", D.inclination_map())
        return {c.key: c for c in inclination_claims(inc, inc[BOUND_VAR].values)}[key]
    if key.startswith("map_"):
        m = data["maps"]
        return {c.key: c for c in C.map_claims(m["map_string"], m["map_two_disc_rest"], m["map_two_disc_backward"])}[key]
    return _two_disc(data.get("mode1"), data.get("mode2"), data.get("low"))[key]


def _scaled_chain(target_f2_hz: float):
    ch = D.two_disc_chain(1)
    from_f = C.table2_claims(D.two_disc_sweep(1))[1].values["lateral_hz_2"]
    return ch.with_(lateral_stiffness=np.asarray(ch.lateral_stiffness) * (target_f2_hz / from_f) ** 2)


def _beam_with(beam, **changes):
    b = beam.copy(deep=True)
    for k, fn in changes.items():
        b[k] = fn(b[k])
    return b


def _strings(per_mode: dict | None = None):
    per_mode = per_mode or {}
    return {f"string_mode{m}": per_mode.get(m, D.string_sweep(m)) for m in (1, 2, 3)}


def _rising_then_falling(da):
    v = da.values.copy()
    v[3, 2] = v[2, 2] * 0.9
    return da.copy(data=v)


# claim key -> (data that agree, data that contradict); each a function of the fixtures
CASES = {
    "f1": (lambda b, m: {}, lambda b, m: {"mode1": D.two_disc_sweep(1, chain=D.two_disc_chain(1).with_(
        lateral_stiffness=np.asarray(D.two_disc_chain(1).lateral_stiffness) * 1.1))}),
    "f2": (lambda b, m: {"mode1": D.two_disc_sweep(1, chain=_scaled_chain(0.72))}, lambda b, m: {}),
    "m1_onset": (lambda b, m: {}, lambda b, m: {"mode1": D.two_disc_sweep(1, jump_shift=2)}),
    "m1_forward": (lambda b, m: {}, lambda b, m: {"mode1": D.two_disc_sweep(1, forward_peak_hz=0.155)}),
    "m1_backward": (lambda b, m: {}, lambda b, m: {"mode1": D.two_disc_sweep(1, backward_sign=+1.0)}),
    "m1_hysteresis": (lambda b, m: {}, lambda b, m: {"mode1": D.two_disc_sweep(1, down_low_hz=0.15)}),
    "m2_low": (lambda b, m: {}, lambda b, m: {"low": D.two_disc_sweep(2, start=0.096, stop=0.4, direction="up",
                                                                       jump_hz=0.3)}),
    "m2_onset": (lambda b, m: {}, lambda b, m: {"mode2": D.two_disc_sweep(2, jump_shift=-5)}),
    "m2_backward": (lambda b, m: {}, lambda b, m: {"mode2": D.two_disc_sweep(2, backward_sign=+1.0)}),
    "m2_hysteresis": (lambda b, m: {}, lambda b, m: {"mode2": D.two_disc_sweep(2, down_low_hz=0.7)}),
    "weight": (lambda b, m: {"beam": b}, lambda b, m: {"beam": _beam_with(b, weight_n=lambda w: w * 0.87)}),
    "hmin": (lambda b, m: {"beam": b}, lambda b, m: {"beam": _beam_with(b, min_hook_load_n=lambda h: h * 1.01)}),
    "h35": (lambda b, m: {"beam": _beam_with(b, axial_force_n=lambda a: a - 1.5e6)}, lambda b, m: {"beam": b}),
    "f1_hook": (lambda b, m: {"beam": b}, lambda b, m: {"beam": _beam_with(b, frequency_hz=_rising_then_falling)}),
    "antinode": (lambda b, m: {"beam": b}, lambda b, m: {"beam": _beam_with(
        b, mode_shape=lambda s: s.copy(data=s.values[::-1]))}),
    "fig11_mode1": (lambda b, m: {"strings": _strings(), "beam": b},
                    lambda b, m: {"strings": _strings({1: D.string_sweep(1, first=2)}), "beam": b}),
    "fig11_mode2": (lambda b, m: {"strings": _strings(), "beam": b},
                    lambda b, m: {"strings": _strings({2: D.string_sweep(2, together=True)}), "beam": b}),
    "fig11_mode3": (lambda b, m: {"strings": _strings(), "beam": b},
                    lambda b, m: {"strings": _strings({3: D.string_sweep(3, first=4)}), "beam": b}),
    "fig11_collar": (lambda b, m: {"strings": _strings(), "beam": b},
                     lambda b, m: {"strings": _strings({1: D.string_sweep(1, first=0)}), "beam": b}),
    "map_onset": (lambda b, m: {"maps": m}, lambda b, m: {"maps": dict(m, **dict(zip(
        ("map_two_disc_rest", "map_two_disc_backward"), D.two_disc_maps(shift_steps=2))))}),
    "map_hysteresis": (lambda b, m: {"maps": m}, lambda b, m: {"maps": dict(m, **dict(zip(
        ("map_two_disc_rest", "map_two_disc_backward"), D.two_disc_maps(backward_from_hz=None))))}),
    "map_window": (lambda b, m: {"maps": m}, lambda b, m: {"maps": dict(m, map_string=D.string_map(fixed_hz=0.04))}),
    # backward whirl that comes back at a larger inclination; an edge above the static bound
    "incline_trend": (lambda b, m: {}, lambda b, m: {"incline": D.inclination_map(
        backward=[[1, 0, 0, 1], [1, 1, 0, 0], [1, 1, 1, 0]])}),
    "incline_bound": (lambda b, m: {}, lambda b, m: {"incline": D.inclination_map(bound_deg=(0.1, 0.2, 0.3))}),
}


@pytest.mark.parametrize("key", sorted(CASES))
def test_claim_turns_differing_on_wrong_data(key, beam, maps):
    good, bad = CASES[key]
    right = _claim(key, **good(beam, maps))
    assert right.status == C.REPRODUCED, [c.line() for c in right.failed]
    wrong = _claim(key, **bad(beam, maps))
    assert wrong.status == C.DIFFERING
    assert wrong.failed and all(not c.holds for c in wrong.failed)


@pytest.mark.parametrize("wrong", [
    {"mode1": D.two_disc_sweep(1, spread_s=30.0)},          # discs touch 30 s apart: not "the same instant"
    {"mode1": D.two_disc_sweep(1, jump_shift=-3)},          # jump before the linear orbit can reach the wall
])
def test_more_ways_the_mode1_onset_fails(wrong):
    c = _claim("m1_onset", **wrong)
    assert c.status == C.DIFFERING


def test_more_ways_the_map_claims_fail(beam, maps):
    c = _claim("map_window", maps=dict(maps, map_string=D.string_map(unsafe_low=True)))
    assert "unsafe cells below the speed where twice the linear orbit reaches the wall" in [cr.text for cr in c.failed]
    rest, back = D.two_disc_maps(shift_steps=-3)
    assert _claim("map_onset", maps=dict(maps, map_two_disc_rest=rest, map_two_disc_backward=back)).status == C.DIFFERING


def test_beam_claims_fail_for_a_string_in_tension_at_its_minimum(beam):
    b = _beam_with(beam, weight_on_bit_n=lambda w: w - 1e6)
    assert _claim("hmin", beam=b).status == C.DIFFERING


def test_the_status_is_computed_from_the_criteria():
    yes = Criterion("x", 1.0, Allowed(0.0, 2.0), "test")
    no = Criterion("y", 3.0, Allowed.at_most(2.0), "test")
    nan = Criterion("z", float("nan"), Allowed(), "test")
    assert Claim("a", "", "", "", (yes,)).status == C.REPRODUCED
    assert Claim("a", "", "", "", (yes, no)).status == C.DIFFERING
    assert Claim("a", "", "", "", (nan,)).status == C.DIFFERING          # nothing measured is not a pass
    assert Claim("a", "", "", "", (), reason="not run").status == C.NOT_CHECKABLE
    assert "status" not in Claim.__dataclass_fields__                   # it cannot be given


# ----------------------------------------------------------------------------- full path
def _write_all(data: Path, beam, maps, **replace) -> None:
    runs = {"two_disc_mode1": D.two_disc_sweep(1), "two_disc_mode2": D.two_disc_sweep(2),
            "two_disc_mode2_low": D.two_disc_sweep(2, start=0.096, stop=0.4, direction="up", no_contact=True),
            **{f"string_mode{m}": D.string_sweep(m) for m in (1, 2, 3)}, "beam": beam, **maps,
            "map_two_disc_inclination": D.inclination_map()}
    runs.update(replace)
    for name, ds in runs.items():
        write_dataset(ds, data / f"{name}.nc")
    (data / "table2_modes.json").write_text(json.dumps({"lateral_hz": [0.155, 0.712], "lateral_shapes": [[1, 1], [1, -1]],
                                                        "torsional_hz": [0.1, 0.2], "torsional_shapes": [[1, 0], [0, 1]]}))


def test_full_report_path_on_synthetic_datasets(tmp_path, beam, maps):
    """write_report reads data/ (two-disc sweeps, string modes 1-3, beam, maps), writes
    claims.json with every criterion next to its verdict, and the report shows both."""
    _write_all(tmp_path / "data", beam, maps, string_mode2=D.string_sweep(2, first=0))
    claims = write_report(tmp_path)
    rep = json.loads((tmp_path / "claims.json").read_text())
    keys = [c["key"] for c in rep["claims"]]
    assert set(keys) == set(CASES), "every claim of the report has a wrong-data case above"
    by = {c["key"]: c for c in rep["claims"]}
    for c in rep["claims"]:
        assert c["criteria"], c["key"]
        for cr in c["criteria"]:
            assert {"text", "measured", "allowed", "derivation", "holds"} <= set(cr)
        assert c["status"] == (C.REPRODUCED if all(cr["holds"] for cr in c["criteria"]) else C.DIFFERING)
    differing = {k for k, c in by.items() if c["status"] == C.DIFFERING}
    assert differing == {"f2", "h35", "fig11_mode2"}, differing     # the paper's two slips and the planted one
    md = (tmp_path / "report.md").read_text()
    assert "Criteria behind each status" in md
    for c in claims:
        for cr in c.criteria:
            assert cr.line() in md
    assert "0.712" in md or "0.7118" in md                         # the Table 2 note is computed from the chain
    html = (tmp_path / "report.html").read_text()
    assert "Criteria behind each status" in html


# ----------------------------------------------------------------------------- no literals
STATUS_WORDS = {"reproduced", "differing", "not checkable"}
UNIT_NUMBER = re.compile(r"\d(?:\.\d+)?\s*(?:Hz|MN|kN|N|kg|m/s|mm|m|s|%)(?![\w/])")


def _strings_outside_docstrings(tree: ast.AST):
    docs = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.FormattedValue) and node.format_spec is not None:
            docs.update(id(v) for v in ast.walk(node.format_spec))      # ':+.2%' is a format, not a number
        if isinstance(node, ast.Assign) and any(getattr(t, "id", "") == "CSS" for t in node.targets):
            docs.update(id(v) for v in ast.walk(node.value))            # page layout, not results
    for node in ast.walk(tree):
        if isinstance(node, (ast.Module, ast.ClassDef, ast.FunctionDef)) and node.body and isinstance(
                node.body[0], ast.Expr) and isinstance(node.body[0].value, ast.Constant):
            docs.add(id(node.body[0].value))
    for node in ast.walk(tree):
        if isinstance(node, ast.Constant) and isinstance(node.value, str) and id(node) not in docs:
            yield node


def test_no_status_or_report_number_is_a_literal_in_the_report_source():
    files = sorted(REPORT_SRC.glob("*.py"))
    assert len(files) >= 8
    for f in files:
        tree = ast.parse(f.read_text())
        for node in _strings_outside_docstrings(tree):
            if node.value in STATUS_WORDS:
                assert f.name == "criteria.py", f"{f.name}:{node.lineno}: status {node.value!r} typed by hand"
            m = UNIT_NUMBER.search(node.value)
            assert m is None, f"{f.name}:{node.lineno}: number with a unit typed into the report: {node.value!r}"
        for node in ast.walk(tree):
            if isinstance(node, ast.Call) and getattr(node.func, "id", getattr(node.func, "attr", "")) == "Claim":
                assert not any(k.arg == "status" for k in node.keywords), f"{f.name}:{node.lineno}"
