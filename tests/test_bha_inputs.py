"""Bad BHA input through the CLI: one line naming the field and what is allowed, exit 2, no
traceback, nothing written."""
import copy

import pytest
import tomli_w
from click.testing import CliRunner

from drillwhirl.cli.main import main

GOOD = {
    "name": "t",
    "well": {"hole_diameter": "8.5 in", "inclination": 0, "mud_density": "10 ppg"},
    "operation": {"weight_on_bit": "10 klbf"},
    "components": [
        {"kind": "bit", "length": "1 ft", "od": "6.5 in", "id": "2 in", "blade_od": "8.5 in", "blades": 6},
        {"kind": "stabiliser", "length": "6 ft", "od": "6.5 in", "id": "2.8125 in", "blade_od": "8.46875 in",
         "blades": 3},
        {"kind": "collar", "length": "31 ft", "od": "6.5 in", "id": "2.8125 in", "count": 6,
         "linear_weight": "91 lbm/ft"},
    ],
}


def _set(path, value):
    t = copy.deepcopy(GOOD)
    node = t
    keys = path.split(".")
    for k in keys[:-1]:
        node = node[int(k)] if isinstance(node, list) else node.setdefault(k, {})
    if value is _DEL:
        del node[keys[-1]]
    else:
        node[keys[-1]] = value
    return t


_DEL = object()

# (modification, field named in the message, words that must appear)
BAD_FILES = [
    (("well.hole_diameter", "8.5 inch2"), "well.hole_diameter", ["unknown unit", "in"]),
    (("well.hole_diameter", "8.5 ppg"), "well.hole_diameter", ["another dimension", "length"]),
    (("well.mud_density", "10 in"), "well.mud_density", ["density"]),
    (("components.2.id", "6.5 in"), "components[2].id", ["id < od"]),
    (("components.2.id", "7 in"), "components[2].id", ["id < od"]),
    (("components.2.od", "9 in"), "components[2].od", ["hole diameter"]),
    (("components.1.blade_od", "8.75 in"), "components[1].blade_od", ["hole diameter"]),
    (("components.2.length", 0), "components[2].length", ["> 0 m"]),
    (("components.2.length", "-3 ft"), "components[2].length", ["> 0 m"]),
    (("components.2.count", 0), "components[2].count", [">= 1"]),
    (("well.inclination", 95), "well.inclination", ["<= 90"]),
    (("well.inclination", "-1 deg"), "well.inclination", [">= 0"]),
    (("operation.hook_load", "50 klbf"), "operation", ["exactly one of weight_on_bit", "hook_load"]),
    (("operation.weight_on_bit", _DEL), "operation", ["exactly one of weight_on_bit", "hook_load"]),
    (("operation.weight_on_bit", "60 klbf"), "operation.weight_on_bit", ["buoyed weight"]),
    (("components.2.kind", "colar"), "components[2].kind", ["did you mean 'collar'"]),
    (("components.2.lenght", "31 ft"), "components[2].lenght", ["did you mean 'length'", "unknown key"]),
    (("wel", {"hole_diameter": 0.2}), "wel", ["did you mean 'well'"]),
    (("model.stabilisers", "contacts"), "model.stabilisers", ["did you mean 'contact'"]),
    (("components.2.blade_od", "7 in"), "components[2].blade_od", ["only for kind = 'bit' or 'stabiliser'"]),
    (("components.2.linear_weight", "91 psi"), "components[2].linear_weight", ["mass per length",
                                                                               "weight per length"]),
]

BAD_OPTIONS = [
    (["statics", "--weight-on-bit", "8 ppg"], "--weight-on-bit", ["another dimension"]),
    (["statics", "--weight-on-bit", "80 klbf"], "--weight-on-bit", ["buoyed weight"]),
    (["statics", "--inclination", "100"], "--inclination", ["between 0 and 90"]),
    (["critical-speeds", "--rpm", "200:100", "--json"], "--rpm", ["LO < HI"]),
    (["critical-speeds", "--margin", "1.5", "--json"], "--margin", ["0 <= m < 1"]),
    (["critical-speeds", "--weight-on-bit", "10klbf:5klbf:4", "--json"], "--weight-on-bit", ["STOP greater"]),
    (["critical-speeds", "--weight-on-bit", "1klbf:90klbf:4", "--json"], "--weight-on-bit", ["buoyed weight"]),
    (["critical-speeds", "--modes", "0", "--json"], "--modes", [">= 1"]),
]


def _runner():
    try:
        return CliRunner(mix_stderr=False)
    except TypeError:  # click >= 8.2 keeps stderr apart by itself
        return CliRunner()


def _check(r, field, words, out):
    assert r.exit_code == 2, (r.exit_code, r.stdout, r.stderr)
    err = r.stderr.strip()
    assert err.startswith("error: ") and "\n" not in err and "Traceback" not in err, err
    assert field in err, err
    for w in words:
        assert w in err, (w, err)
    assert r.stdout == ""
    assert not out.exists()


@pytest.mark.parametrize("change,field,words", BAD_FILES, ids=[f"{c[0]}={c[1]}" for c, _, _ in BAD_FILES])
def test_bad_case_files(tmp_path, change, field, words):
    case = tmp_path / "bad.toml"
    case.write_text(tomli_w.dumps(_set(*change)))
    out = tmp_path / "crit.nc"
    for cmd in (["bha", str(case), "--json"], ["critical-speeds", str(case), "--out", str(out)]):
        _check(_runner().invoke(main, cmd), field, words, out)


@pytest.mark.parametrize("args,field,words", BAD_OPTIONS, ids=[" ".join(a) for a, _, _ in BAD_OPTIONS])
def test_bad_options(tmp_path, args, field, words):
    case = tmp_path / "good.toml"
    case.write_text(tomli_w.dumps(GOOD))
    out = tmp_path / "crit.nc"
    extra = ["--out", str(out)] if args[0] == "critical-speeds" else []
    r = _runner().invoke(main, [args[0], str(case), *args[1:], *extra])
    _check(r, field, words, out)


def test_good_case_and_other_kinds(tmp_path):
    case = tmp_path / "good.toml"
    case.write_text(tomli_w.dumps(GOOD))
    r = _runner().invoke(main, ["statics", str(case), "--json"])
    assert r.exit_code == 0, r.stderr
    r = _runner().invoke(main, ["bha", "paper-two-disc"])
    assert r.exit_code == 2 and "a BHA case" in r.stderr
    r = _runner().invoke(main, ["critical-speeds", str(case), "--out", str(tmp_path)])
    assert r.exit_code == 2 and "--out" in r.stderr
