"""Bad input is refused at the edge, naming the field: through the API (an InputError whose
message starts with the dotted field) and through the CLI (exit status 2, one line
``error: <field> = ...`` on stderr, no traceback, no result file left behind).

Each bad case is the paper preset with one line changed, so everything else is valid and
the error can only come from that line.
"""
import math
import re
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest
from click.testing import CliRunner

from drillwhirl.case import case_from_table, load_case, preset_text
from drillwhirl.errors import InputError

BASE = preset_text("paper-two-disc")


def edited(pattern: str, replacement: str) -> str:
    text, n = re.subn(pattern, replacement, BASE, flags=re.M)
    assert n == 1, pattern
    return text


GROUND_AND_COUPLING = r"^ground_n_per_m = .*\n^coupling_n_per_m = .*$"
T_GROUND_AND_COUPLING = r"^ground_n_m_per_rad = .*\n^coupling_n_m_per_rad = .*$"

# id: (pattern, replacement, field named in the message, extra text expected)
BAD = {
    "zero mass": (r"^mass_kg = .*$", "mass_kg = [0.0, 1.0]", "discs.mass_kg[0]", "> 0 kg"),
    "negative mass": (r"^mass_kg = .*$", "mass_kg = [1.0, -1.0]", "discs.mass_kg[1]", "> 0 kg"),
    "negative eccentric mass": (r"^eccentric_mass_kg = .*$", "eccentric_mass_kg = [-0.05, 0.05]",
                                "discs.eccentric_mass_kg[0]", ">= 0 kg"),
    "zero inertia": (r"^polar_inertia_kg_m2 = .*$", "polar_inertia_kg_m2 = [0.0025, 0.0]",
                     "discs.polar_inertia_kg_m2[1]", "> 0"),
    "zero clearance": (r"^clearance_m = .*$", "clearance_m = [0.0, 0.01]", "discs.clearance_m[0]", "> 0 m"),
    "negative clearance": (r"^clearance_m = .*$", "clearance_m = [0.01, -0.01]", "discs.clearance_m[1]", "> 0 m"),
    "nan mass": (r"^mass_kg = .*$", "mass_kg = [nan, 1.0]", "discs.mass_kg[0]", "finite"),
    "inf wall stiffness": (r"^stiffness_n_per_m = .*$", "stiffness_n_per_m = inf", "contact.stiffness_n_per_m",
                           "finite"),
    "nan dwell": (r"^dwell_s = .*$", "dwell_s = nan", "sweep.dwell_s", "finite"),
    "inf ground spring": (r"^ground_n_per_m = .*$", "ground_n_per_m = [inf, 1.0]",
                          "lateral_stiffness.ground_n_per_m[0]", "finite"),
    "nan matrix entry": (GROUND_AND_COUPLING, "matrix_n_per_m = [[11.0, nan], [-10.0, 11.0]]",
                         "lateral_stiffness.matrix_n_per_m[0][1]", "finite"),
    "non-symmetric lateral K": (GROUND_AND_COUPLING, "matrix_n_per_m = [[11.0, -10.0], [-9.0, 11.0]]",
                                "lateral_stiffness.matrix_n_per_m", "symmetric"),
    "non-symmetric torsional K": (T_GROUND_AND_COUPLING, "matrix_n_m_per_rad = [[1.0, -0.5], [-0.4, 0.5]]",
                                  "torsional_stiffness.matrix_n_m_per_rad", "symmetric"),
    "indefinite lateral K": (GROUND_AND_COUPLING, "matrix_n_per_m = [[1.0, -10.0], [-10.0, 1.0]]",
                             "lateral_stiffness.matrix_n_per_m", "positive semi-definite"),
    "misspelt disc key": (r"^mass_kg = ", "mas_kg = ", "discs.mas_kg", "did you mean 'mass_kg'"),
    "misspelt contact key": (r"^stiffness_n_per_m = ", "stifness_n_per_m = ", "contact.stifness_n_per_m",
                             "did you mean 'stiffness_n_per_m'"),
    "misspelt table": (r"^\[sweep\]", "[sweeep]", "case.sweeep", "did you mean 'sweep'"),
    "unknown key": (r"^\[run\]", "[run]\nfoo_bar = 3", "run.foo_bar", "unknown key"),
    "start above stop": (r"^start_hz = .*$", "start_hz = 0.5", "sweep.start_hz", "must not exceed"),
    "zero V_0": (r"^slip_velocity_m_per_s = .*$", "slip_velocity_m_per_s = 0.0", "contact.slip_velocity_m_per_s",
                 "> 0 m/s"),
    "missing mode": (r"^excite_mode = .*$", "excite_mode = 3", "excitation.excite_mode", "from 1 to 2"),
    "wrong length": (r"^radius_m = .*$", "radius_m = [0.05]", "discs.radius_m", "2 numbers"),
}


@pytest.mark.parametrize("name", list(BAD))
def test_api_rejects_bad_case(name):
    pattern, repl, field, extra = BAD[name]
    table = tomllib.loads(edited(pattern, repl))
    with pytest.raises(InputError, match="^" + re.escape(field)) as info:
        case_from_table(table, "bad.toml")
    assert extra in str(info.value)
    assert info.value.field == field or info.value.field.startswith(field)


def test_api_rejects_bad_programmes_and_options(paper_case):
    from drillwhirl.integrate.solver import SolverOptions
    from drillwhirl.model.initial import initial_state
    from drillwhirl.sweep.programme import hold, stepped
    from drillwhirl.sweep.runner import RunOptions
    from drillwhirl.study import sweep_spec

    with pytest.raises(InputError, match=r"^sweep\.start_hz"):
        stepped(0.5, 0.4, 0.01, 100.0)
    with pytest.raises(InputError, match=r"^--start"):
        sweep_spec(paper_case, start_hz=0.5, stop_hz=0.4)
    with pytest.raises(InputError, match=r"^sweep\.step_hz"):
        stepped(0.1, 0.4, math.nan, 100.0)
    with pytest.raises(InputError, match=r"^sweep\.dwell_s"):
        stepped(0.1, 0.4, 0.01, math.inf)
    with pytest.raises(InputError, match=r"^speed_hz"):
        hold(-0.2, 100.0)
    with pytest.raises(InputError, match=r"^run\.method"):
        SolverOptions("rk5")
    with pytest.raises(InputError, match=r"^run\.dt"):
        SolverOptions("rk4", dt=math.nan)
    with pytest.raises(InputError, match=r"^run\.samples_per_s"):
        RunOptions(samples_per_s=0.0)
    with pytest.raises(InputError, match=r"^initial\.offset"):
        initial_state(paper_case.chain, 0.2, "quiescent", offset=paper_case.chain.clearance[0])
    with pytest.raises(InputError, match=r"^initial"):
        initial_state(paper_case.chain, 0.2, "forward-whirl")


def test_load_case_names_the_preset():
    with pytest.raises(InputError, match=r"^CASE.*did you mean 'paper-two-disc'"):
        load_case("paper-two-disk")


# ----------------------------------------------------------------------------- CLI
def _cli():
    from drillwhirl.cli.main import main

    return main


def check_cli_error(res, field, out_dir, out_name="x.nc"):
    assert res.exit_code == 2, (res.exit_code, res.output)
    err = res.stderr.strip().splitlines()
    assert len(err) == 1, res.stderr
    assert err[0].startswith("error: ")
    assert field in err[0]
    assert "Traceback" not in res.output and "Traceback" not in res.stderr
    leftovers = [p.name for p in out_dir.iterdir()] if out_dir.exists() else []
    assert not [n for n in leftovers if n.startswith(out_name) or n.startswith("." + out_name)], leftovers


@pytest.mark.parametrize("name", list(BAD))
def test_cli_sweep_rejects_bad_case_file(tmp_path, name):
    pattern, repl, field, _ = BAD[name]
    bad = tmp_path / "bad.toml"
    bad.write_text(edited(pattern, repl))
    out_dir = tmp_path / "out"
    res = CliRunner().invoke(_cli(), ["sweep", str(bad), "--no-progress", "--out", str(out_dir / "x.nc")])
    check_cli_error(res, field, out_dir)


@pytest.mark.parametrize("args, field", [
    (["--start", "0.5", "--stop", "0.4"], "--start"),
    (["--dt", "-1"], "--dt"),
    (["--rtol", "2"], "--rtol"),
    (["--dwell", "nan"], "--dwell"),
    (["--step", "0"], "step_hz"),
])
def test_cli_sweep_rejects_bad_options(tmp_path, args, field):
    out_dir = tmp_path / "out"
    res = CliRunner().invoke(_cli(), ["sweep", "paper-two-disc", *args, "--no-progress", "--out", str(out_dir / "x.nc")])
    check_cli_error(res, field, out_dir)


def test_cli_modes_rejects_bad_case_file(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text(edited(*BAD["misspelt disc key"][:2]))
    res = CliRunner().invoke(_cli(), ["modes", str(bad), "--json"])
    assert res.exit_code == 2 and res.stderr.startswith("error: discs.mas_kg")
    assert "did you mean 'mass_kg'" in res.stderr


def test_cli_error_in_a_real_process(tmp_path):
    """The installed entry point, as a user runs it: status 2, one stderr line, no traceback."""
    bad = tmp_path / "bad.toml"
    bad.write_text(edited(*BAD["zero clearance"][:2]))
    script = Path(sys.executable).with_name("drillwhirl")
    exe = [str(script)] if script.exists() else [sys.executable, "-m", "drillwhirl.cli.main"]
    proc = subprocess.run([*exe, "sweep", str(bad), "--out", str(tmp_path / "x.nc")], capture_output=True, text=True,
                          timeout=120)
    assert proc.returncode == 2, proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: discs.clearance_m[0]"), proc.stderr
    assert "Traceback" not in proc.stderr and proc.stdout == ""
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bad.toml"]
