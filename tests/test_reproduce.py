"""``drillwhirl reproduce --quick``: every product exists and the report tells the data's truth."""
from __future__ import annotations

import json
import subprocess
import sys

import matplotlib.image as mpimg
import numpy as np
import pytest

from drillwhirl.report import claims as C
from drillwhirl.netcdf import open_dataset

EXPECTED_FIGURES = [
    "two_disc_mode1/rho_time.png", "two_disc_mode1/waterfall_up.png", "two_disc_mode1/waterfall_down.png",
    "two_disc_mode1/waterfall_full.png", "two_disc_mode2/rho_time.png", "two_disc_mode2/waterfall_up.png",
    "two_disc_mode2/waterfall_down.png", "two_disc_mode2/waterfall_full.png",
    "beam/beam_frequencies.png", "beam/beam_axial_force.png", "beam/beam_mode1.png",
]


@pytest.fixture(scope="module")
def quick(tmp_path_factory):
    out = tmp_path_factory.mktemp("reproduce")
    r = subprocess.run([sys.executable, "-m", "drillwhirl.cli.main", "reproduce", "--quick", "--no-progress",
                        "--out", str(out)], capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr[-3000:]
    return out


@pytest.mark.slow
def test_every_figure_is_a_valid_nonempty_image(quick):
    for rel in EXPECTED_FIGURES:
        p = quick / "figures" / rel
        assert p.is_file(), rel
        assert p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", rel
        img = mpimg.imread(p)
        assert img.shape[0] > 200 and img.shape[1] > 300, rel
        assert np.std(img[..., :3]) > 0.01, f"{rel} is blank"


@pytest.mark.slow
def test_report_files_exist_and_html_is_self_contained(quick):
    md = (quick / "report.md").read_text()
    html = (quick / "report.html").read_text()
    assert "Claims of the paper" in md and "Table 2" in md
    assert html.count("data:image/png;base64,") >= len(EXPECTED_FIGURES)
    assert "<img" in html and 'src="figures' not in html and "src='figures" not in html


@pytest.mark.slow
def test_report_numbers_equal_the_datasets(quick):
    rep = json.loads((quick / "claims.json").read_text())
    md = (quick / "report.md").read_text()
    data = quick / "data"
    # recompute every summary from the data files and compare with what the report used
    for name in ("two_disc_mode1", "two_disc_mode2", "two_disc_mode2_low"):
        fresh = C.sweep_summary(open_dataset(data / f"{name}.nc"))
        used = rep["summaries"][name]
        for k, v in fresh.items():
            if isinstance(v, float) and np.isnan(v):
                assert np.isnan(used[k]), (name, k)
            else:
                assert np.array_equal(np.asarray(used[k], float), np.asarray(v, float), equal_nan=True), (name, k)
    claims = {c["key"]: c for c in rep["claims"]}
    s1 = rep["summaries"]["two_disc_mode1"]
    assert claims["m1_onset"]["values"]["onset_speed_hz"] == s1["onset_speed_hz"]
    assert f"{s1['onset_speed_hz']:.4g} Hz" in md
    modes = json.loads((data / "table2_modes.json").read_text())
    assert f"{modes['lateral_hz'][0]:.4f}" in md
    beam = open_dataset(data / "beam.nc")
    assert claims["hmin"]["values"]["min_hook_load_n"] == float(beam.min_hook_load_n.values)
    assert f"{float(beam.min_hook_load_n.values) / 1e6:.4f} MN" in md
    for c in rep["claims"]:
        assert c["status"] in (C.REPRODUCED, C.DIFFERING, C.NOT_CHECKABLE)
