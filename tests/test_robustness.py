"""Robustness (issue 5): bad inputs, step-size safety, divergence, resume, determinism.

Every bad input must give one line naming the field (exit status 2 on the CLI), no
traceback and no output file.  The physics runs here are short: the point is the
machinery, not the numbers.
"""
from __future__ import annotations

import os
import signal
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
from click.testing import CliRunner

from drillwhirl.case import load_case
from drillwhirl.case import case_from_table
from drillwhirl.cli.main import main
from drillwhirl.errors import DivergenceError, InputError, StabilityError
from drillwhirl.netcdf import open_dataset
from drillwhirl.study import run_case_sweep, sweep_spec
from waiting import wait_until

PRESET = (Path(__file__).resolve().parents[1] / "src/drillwhirl/case/presets/paper-two-disc.toml").read_text()


def _edit(old: str, new: str) -> str:
    assert old in PRESET, old
    return PRESET.replace(old, new, 1)


# (TOML text, the field the message must name) -- every entry is a different mistake
BAD_TOML = [
    (_edit("mass_kg = [1.0, 1.0]", "mass_kg = [0.0, 1.0]"), "discs.mass_kg[0]"),
    (_edit("mass_kg = [1.0, 1.0]", "mass_kg = [1.0, -2.0]"), "discs.mass_kg[1]"),
    (_edit("mass_kg = [1.0, 1.0]", "mass_kg = [1.0, nan]"), "discs.mass_kg[1]"),
    (_edit("eccentric_mass_kg = [0.05, 0.05]", "eccentric_mass_kg = [0.05]"), "discs.eccentric_mass_kg"),
    (_edit("eccentricity_m = [0.05, 0.05]", "eccentricity_m = [0.05, 0.5]"), "discs.eccentricity_m[1]"),
    (_edit("polar_inertia_kg_m2 = [0.0025, 0.0025]", "polar_inertia_kg_m2 = [0.0025, inf]"),
     "discs.polar_inertia_kg_m2[1]"),
    (_edit("radius_m = [0.05, 0.05]", "radius_m = [0.05, 0.0]"), "discs.radius_m[1]"),
    (_edit("clearance_m = [0.01, 0.01]", "clearance_m = [0.0, 0.01]"), "discs.clearance_m[0]"),
    (_edit("clearance_m = [0.01, 0.01]", "clearance_m = [0.01, -0.01]"), "discs.clearance_m[1]"),
    (_edit("clearance_m = [0.01, 0.01]", "clearence_m = [0.01, 0.01]"), "discs.clearence_m"),
    (_edit("lateral_damping_n_s_per_m = [0.02, 0.02]", "lateral_damping_n_s_per_m = [0.02, -0.02]"),
     "discs.lateral_damping_n_s_per_m[1]"),
    (_edit('ground_n_per_m = [1.0, 1.0]                # Table 1: k_1, k_2\ncoupling_n_per_m = [10.0]',
           "matrix_n_per_m = [[11.0, -10.0], [-9.0, 11.0]]"), "lateral_stiffness.matrix_n_per_m"),
    (_edit('ground_n_per_m = [1.0, 1.0]                # Table 1: k_1, k_2\ncoupling_n_per_m = [10.0]',
           "matrix_n_per_m = [[1.0, -10.0], [-10.0, 1.0]]"), "lateral_stiffness.matrix_n_per_m"),
    (_edit("coupling_n_per_m = [10.0]", "coupling_n_per_m = [10.0, 3.0]"), "lateral_stiffness.coupling_n_per_m"),
    (_edit("ground_n_m_per_rad = [0.5, 0.0]", "ground_n_m_per_rad = [-0.5, 0.0]"),
     "torsional_stiffness.ground_n_m_per_rad[0]"),
    (_edit("stiffness_n_per_m = 1e5", "stiffness_n_per_m = 0.0"), "contact.stiffness_n_per_m"),
    (_edit("friction_coefficient = 0.3", "friction_coefficent = 0.3"), "contact.friction_coefficent"),
    (_edit("slip_velocity_m_per_s = 1e-2", "slip_velocity_m_per_s = -1e-2"), "contact.slip_velocity_m_per_s"),
    (_edit("enabled = true", 'enabled = "yes"'), "contact.enabled"),
    (_edit("excite_mode = 1", "excite_mode = 3"), "excitation.excite_mode"),
    (_edit("start_hz = 0.096", "start_hz = 0.5"), "sweep.start_hz"),
    (_edit("dwell_s = 500.0", "dwell_s = 0.0"), "sweep.dwell_s"),
    (_edit('direction = "up-down"', 'direction = "sideways"'), "sweep.direction"),
    (_edit('method = "rk4w"', 'method = "euler"'), "run.method"),
    (_edit('dt_s = "auto"', "dt_s = -0.001"), "run.dt_s"),
    (_edit("samples_per_s = 20.0", "samples_per_s = 1.0"), "run.save_samples_per_s"),
    (_edit("settle_fraction = 0.5", "settle_fraction = 1.0"), "run.settle_fraction"),
    (_edit("[sweep]", "[sweeep]"), "case.sweeep"),
]


@pytest.mark.parametrize("text,field", BAD_TOML, ids=[f for _, f in BAD_TOML])
def test_bad_case_api_names_the_field(text, field):
    import tomllib

    with pytest.raises(InputError) as exc:
        case_from_table(tomllib.loads(text))
    msg = str(exc.value)
    assert msg.startswith(field), msg
    assert "\n" not in msg


def test_misspelt_key_suggests_the_right_one():
    import tomllib

    with pytest.raises(InputError, match="did you mean 'clearance_m'"):
        case_from_table(tomllib.loads(_edit("clearance_m = [0.01, 0.01]", "clearence_m = [0.01, 0.01]")))


def _cli(args, tmp_path):
    r = CliRunner().invoke(main, args, catch_exceptions=False)
    return r


@pytest.mark.parametrize("text,field", BAD_TOML[::3], ids=[f for _, f in BAD_TOML[::3]])
def test_bad_case_cli_exit_2_one_line_no_file(text, field, tmp_path):
    case = tmp_path / "bad.toml"
    case.write_text(text)
    out = tmp_path / "out.nc"
    r = subprocess.run([sys.executable, "-m", "drillwhirl.cli.main", "sweep", str(case), "--out", str(out),
                        "--no-progress"], capture_output=True, text=True)
    assert r.returncode == 2, r.stderr
    lines = [ln for ln in r.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1 and lines[0].startswith("error: " + field), r.stderr
    assert "Traceback" not in r.stderr
    assert not out.exists() and not list(tmp_path.glob("*.nc*"))


BAD_OPTIONS = [
    (["sweep", "paper-two-disc", "--start", "0.5", "--stop", "0.2"], "--start"),
    (["sweep", "paper-two-disc", "--start", "0.5parsec"], "--start"),
    (["sweep", "paper-two-disc", "--dt", "-1"], "--dt"),
    (["sweep", "paper-two-disc", "--dwell", "abc"], "--dwell"),
    (["sweep", "paper-two-disc", "--excite-mode", "7"], "excitation.excite_mode"),
    (["sweep", "no-such-preset"], "CASE"),
    (["sweep", "paper-two-disc", "--dt", "0.05"], "run.dt_s"),
    (["beam", "paper-drillstring", "--hook-load", "3.5MNm", "--json"], "--hook-load"),
]


@pytest.mark.parametrize("args,field", BAD_OPTIONS, ids=[a[-1] + ":" + f for a, f in BAD_OPTIONS])
def test_bad_options_cli(args, field, tmp_path):
    out = tmp_path / "o.nc"
    full = args + (["--out", str(out)] if args[0] == "sweep" else [])
    r = CliRunner().invoke(main, full)
    assert r.exit_code == 2, (r.output, r.exception)
    err = r.stderr if hasattr(r, "stderr") else r.output
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert lines and lines[-1].startswith("error: ") and field in lines[-1], err
    assert "Traceback" not in err
    assert not out.exists()


def test_catalogue_has_at_least_twenty_distinct_mistakes():
    assert len({f for _, f in BAD_TOML}) + len(BAD_OPTIONS) >= 20


# ---------------------------------------------------------------------------- step size
def test_unstable_step_is_refused_with_the_step_to_use():
    case = load_case("paper-two-disc")
    spec = sweep_spec(case, start_hz=0.1, stop_hz=0.1, dwell_s=10.0, direction="up")
    with pytest.raises(StabilityError) as exc:
        run_case_sweep(case, spec=spec, run_over={"dt_s": 0.05})
    msg = str(exc.value)
    assert "stability limit" in msg and "use dt_s <=" in msg
    suggested = float(msg.split("use dt_s <= ")[1].split(" s")[0])
    # the suggested step runs
    ds = run_case_sweep(case, spec=spec, run_over={"dt_s": suggested})
    assert ds.sizes["step"] == 1


def test_induced_divergence_stops_with_message_and_keeps_finished_steps():
    case = load_case("paper-two-disc")
    # step 1 (0.1 Hz) never touches the wall; step 2 reaches it and a 0.2 s step explodes
    spec = sweep_spec(case, start_hz=0.1, stop_hz=0.3, step_hz=0.1, dwell_s=500.0, direction="up")
    with pytest.raises(DivergenceError) as exc:
        run_case_sweep(case, spec=spec, run_over={"dt_s": 0.2}, allow_unstable=True)
    e = exc.value
    assert e.disc in (1, 2) and e.time_s > 500.0
    assert "disc" in str(e) and "t =" in str(e)
    assert e.partial is not None and e.partial.sizes["step"] >= 1
    assert np.all(np.isfinite(e.partial.x.values))


# ---------------------------------------------------------------------------- determinism
def test_two_runs_give_identical_data_variables(tmp_path):
    case = load_case("paper-two-disc")
    spec = sweep_spec(case, start_hz=0.13, stop_hz=0.16, step_hz=0.015, dwell_s=200.0, direction="up-down")
    from drillwhirl.netcdf import write_dataset

    a = write_dataset(run_case_sweep(case, spec=spec), tmp_path / "a.nc")
    b = write_dataset(run_case_sweep(case, spec=spec), tmp_path / "b.nc")
    da, db = open_dataset(a), open_dataset(b)
    xr.testing.assert_identical(da.drop_attrs() if hasattr(da, "drop_attrs") else da, db.drop_attrs()
                                if hasattr(db, "drop_attrs") else db)
    for k in da.data_vars:
        assert da[k].values.tobytes() == db[k].values.tobytes(), k
    keep = {k: v for k, v in da.attrs.items() if k != "provenance_json"}
    assert keep == {k: v for k, v in db.attrs.items() if k != "provenance_json"}


# ---------------------------------------------------------------------------- resume
def _sweep_cmd(out: Path, *extra):
    return [sys.executable, "-m", "drillwhirl.cli.main", "sweep", "paper-two-disc", "--start", "0.12",
            "--stop", "0.18", "--step", "0.006", "--dwell", "300", "--direction", "up-down", "--no-progress",
            "--out", str(out), *extra]


def test_sigkill_then_resume_equals_uninterrupted(tmp_path):
    ref = tmp_path / "ref.nc"
    subprocess.run(_sweep_cmd(ref), check=True, capture_output=True)
    out = tmp_path / "run.nc"
    ckpt = Path(str(out) + ".ckpt")
    p = subprocess.Popen(_sweep_cmd(out), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:    # kill as soon as the checkpoint holds five finished steps and where to continue
        wait_until(lambda: (ckpt / "state.npz").is_file() and len(list(ckpt.glob("step_*.npz"))) >= 5,
                   "a checkpoint with five finished steps", timeout_s=120, proc=p)
    finally:
        os.kill(p.pid, signal.SIGKILL)
        p.wait()
    done = len(list(ckpt.glob("step_*.npz")))
    assert 5 <= done < 22, "the kill must land in the middle of the run"
    assert not out.exists()
    r = subprocess.run(_sweep_cmd(out, "--resume"), capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    a, b = open_dataset(ref), open_dataset(out)
    assert a.sizes == b.sizes
    for k in a.data_vars:
        xr.testing.assert_identical(a[k], b[k])  # NaN-aware, exact
        assert a[k].values.tobytes() == b[k].values.tobytes() or a[k].dtype == object, k
    assert not ckpt.exists()
