"""``drillwhirl reduce``."""
from __future__ import annotations

import json

import numpy as np
import pytest
from click.testing import CliRunner

from drillwhirl.cli.main import main


def invoke(*args):
    return CliRunner().invoke(main, list(args))


def test_reduce_json():
    r = invoke("reduce", "paper-drillstring", "--hook-load", "2.1MN", "--json")
    assert r.exit_code == 0, r.output
    out = json.loads(r.output)
    for key in ("positions_m", "masses_kg", "stiffness_n_per_m", "lumped_hz", "fe_hz", "torsional_hz",
                "polar_inertia_kg_m2", "min_hook_load_n", "modal_participation", "lumped_over_fe"):
        assert key in out, key
    K = np.array(out["stiffness_n_per_m"])
    assert K.shape == (5, 5) and np.allclose(K, K.T) and np.linalg.eigvalsh(K)[0] > 0
    assert out["positions_m"] == [50.0, 100.0, 150.0, 200.0, 250.0]
    assert out["hook_load_n"] == 2.1e6 and out["min_hook_load_n"] == pytest.approx(2.0509e6, rel=1e-4)
    assert len(out["lumped_hz"]) == 5 and len(out["fe_hz"]) >= 5
    assert abs(out["lumped_hz"][0] / out["fe_hz"][0] - 1) < 0.1
    assert out["modal_participation"][0] == pytest.approx(1.0)                 # case: excite_mode = 1


def test_reduce_options_and_units():
    r = invoke("reduce", "paper-drillstring", "--hook-load", "3500kN", "--stabilisers", "7",
               "--form", "nearest-neighbour", "--excite-mode", "2", "--json")
    assert r.exit_code == 0, r.output
    out = json.loads(r.output)
    assert out["n_stabilisers"] == 7 and out["form"] == "nearest-neighbour" and out["hook_load_n"] == 3.5e6
    assert np.argmax(out["modal_participation"]) == 1
    assert out["neutral_point_m"] is None                                       # all in tension at 3.5 MN
    r = invoke("reduce", "paper-drillstring")                                    # text table, case hook load
    assert r.exit_code == 0 and "lumped/FE" in r.output


@pytest.mark.parametrize("args, text", [
    (("--hook-load", "800kN"), "minimum hook load"),
    (("--hook-load", "2.1XN"), "unknown unit"),
    (("--stabilisers", "0"), "--stabilisers"),
])
def test_reduce_errors_are_one_line_exit_2(args, text):
    r = invoke("reduce", "paper-drillstring", *args, "--json")
    assert r.exit_code == 2
    lines = [ln for ln in r.output.splitlines() if ln.strip()]
    assert len(lines) == 1 and lines[0].startswith("error:") and text in lines[0], r.output


def test_reduce_rejects_a_chain_case():
    r = invoke("reduce", "paper-two-disc", "--json")
    assert r.exit_code == 2 and "drill-string case" in r.output
