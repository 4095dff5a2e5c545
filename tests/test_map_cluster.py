"""Maps on a real Dask LocalCluster: equal to the serial map cell for cell, robust to a
killed worker, and resumable after the driver is killed (SIGKILL)."""
from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from drillwhirl.map import MapSpec, build_tasks, run_cell, run_map
from same_map import assert_same_map
from waiting import wait_until

SPEEDS = (0.1, 0.14, 0.18, 0.22)
VALUES = (0.5, 1.0, 2.0)


@pytest.fixture(scope="module")
def spec():
    from drillwhirl.case import load_case

    return MapSpec(case=load_case("paper-two-disc"), speeds_hz=SPEEDS, parameter="unbalance", values=VALUES,
                   dwell_s=200.0)


@pytest.fixture(scope="module")
def serial_map(spec):
    return run_map(spec, serial=True)


@pytest.fixture(scope="module")
def client():
    from drillwhirl.cluster import open_client

    c, cluster = open_client(workers=2)
    yield c
    c.close()
    cluster.close()


def test_two_worker_cluster_equals_serial(spec, serial_map, client, tmp_path):
    pids = set(client.run(os.getpid).values())
    assert len(pids) == 2 and os.getpid() not in pids          # two separate worker processes
    ds = run_map(spec, tmp_path / "c", client=client)
    assert json.loads(ds.attrs["provenance_json"])["workers"] == 2
    assert_same_map(ds, serial_map)
    assert int((ds["safe"] == 0).sum()) > 0 and int((ds["safe"] == 1).sum()) > 0


def test_a_killed_worker_does_not_change_the_map(spec, serial_map, client, tmp_path):
    killed = []

    def kill_one(task, res):
        if not killed:
            pid = sorted(client.run(os.getpid).values())[0]
            os.kill(pid, signal.SIGKILL)                      # a worker this test's cluster started
            killed.append(pid)

    ds = run_map(spec, tmp_path / "c", client=client, on_cell=kill_one)
    assert killed
    assert_same_map(ds, serial_map)
    client.wait_for_workers(2, timeout=30)                     # the nanny restarts the worker
    assert killed[0] not in set(client.run(os.getpid).values())


def test_killed_driver_resumes_computing_only_missing_cells(tmp_path, spec):
    out = tmp_path / "m.nc"
    cells = tmp_path / "m.nc.cells"
    exe = Path(sys.executable).with_name("drillwhirl")
    cmd = [str(exe), "map", "paper-two-disc", "--speeds", "0.1:0.22:4", "--param", "unbalance=0.5:2:3",
           "--dwell", "1500", "--workers", "2", "--no-progress", "--out", str(out)]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, start_new_session=True)
    try:    # kill the driver as soon as three cells are stored
        wait_until(lambda: cells.is_dir() and len(list(cells.glob("*.npz"))) >= 3, "three stored cells",
                   timeout_s=90, proc=proc)
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait(timeout=30)
    finally:
        if proc.poll() is None:
            os.kill(proc.pid, signal.SIGKILL)
            proc.wait(timeout=30)
        _end_group(proc.pid)                               # worker processes of the killed driver
    assert not out.exists()
    before = {p.name: p.stat().st_mtime_ns for p in cells.glob("*.npz")}
    assert 3 <= len(before) < 12
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=180)
    assert r.returncode == 0, r.stderr
    assert f"({12 - len(before)} computed, {len(before)} reused" in r.stdout, r.stdout
    after = {p.name: p.stat().st_mtime_ns for p in cells.glob("*.npz")}
    assert len(after) == 12
    assert {k: after[k] for k in before} == before          # finished cells were not rewritten
    from drillwhirl.netcdf import open_dataset

    ds = open_dataset(out)
    assert (ds["status"] == 0).all()
    # spot check: one cell recomputed here equals the file
    from dataclasses import replace

    task = build_tasks(replace(spec, dwell_s=1500.0))[0][-1]
    res = run_cell(task)
    np.testing.assert_array_equal(ds["whirl_hz"].values[task.i, task.j], res["whirl_hz"])
    np.testing.assert_array_equal(ds["contact_fraction"].values[task.i, task.j], res["contact_fraction"])


def _end_group(pgid: int) -> None:
    """Wait for the process group of the killed driver to empty (its worker processes exit
    when their parent dies); end what is left of it by its id."""
    deadline = time.time() + 20
    while time.time() < deadline:
        try:
            os.killpg(pgid, 0)
        except ProcessLookupError:
            return
        time.sleep(0.2)
    try:
        os.killpg(pgid, signal.SIGKILL)
    except ProcessLookupError:
        pass
