"""A real distributed map, as a user who outgrows one machine runs it: a ``dask scheduler``
and two ``dask worker`` processes started separately on 127.0.0.1 (the CLI of the installed
``distributed`` package), ``drillwhirl map ... --scheduler tcp://127.0.0.1:PORT``.  The map
equals the serial map cell for cell, and a worker killed (SIGKILL) during the map loses
nothing: Dask reschedules its cells on the other worker and the driver stores every cell.
"""
from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from distributed import Client

from drillwhirl.netcdf import open_dataset
from same_map import assert_same_map
from waiting import wait_until

BIN = Path(sys.executable).parent
DASK = str(BIN / "dask")
DRILLWHIRL = str(BIN / "drillwhirl")
GRID = ["paper-two-disc", "--speeds", "0.1:0.22:4", "--param", "unbalance=0.5:2:3", "--dwell", "600"]
CELLS = 12


def _stop(proc: subprocess.Popen) -> None:
    """End a process this test started, by its id: TERM, then KILL."""
    if proc.poll() is None:
        proc.send_signal(signal.SIGTERM)
        try:
            proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait(timeout=10)


@pytest.fixture(scope="module")
def cluster(tmp_path_factory):
    """A scheduler and two single-threaded workers without nannies (a killed worker stays
    dead), each its own OS process; yields (address, worker processes, start-up seconds)."""
    d = tmp_path_factory.mktemp("dask")
    sched_file = d / "scheduler.json"
    t0 = time.monotonic()
    procs = []
    log = open(d / "cluster.log", "w")
    try:
        sched = subprocess.Popen([DASK, "scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
                                  "--scheduler-file", str(sched_file)], stdout=log, stderr=subprocess.STDOUT, cwd=d,
                                 start_new_session=True)
        procs.append(sched)
        info = wait_until(lambda: sched_file.is_file() and json.loads(sched_file.read_text() or "{}"),
                          "the scheduler file", timeout_s=60, proc=sched)
        address = info["address"]
        assert address.startswith("tcp://127.0.0.1:")
        workers = []
        for k in range(2):
            w = subprocess.Popen([DASK, "worker", address, "--nthreads", "1", "--no-nanny", "--no-dashboard",
                                  "--name", f"w{k}", "--local-directory", str(d / f"w{k}")], stdout=log,
                                 stderr=subprocess.STDOUT, cwd=d, start_new_session=True)
            procs.append(w)
            workers.append(w)
        with Client(address, timeout=60) as c:
            c.wait_for_workers(2, timeout=60)
            pids = set(c.run(os.getpid).values())
        assert pids == {w.pid for w in workers}              # the workers are the processes started here
        yield address, workers, time.monotonic() - t0
    finally:
        for p in reversed(procs):
            _stop(p)
        log.close()


@pytest.fixture(scope="module")
def serial(tmp_path_factory):
    out = tmp_path_factory.mktemp("serial") / "serial.nc"
    t0 = time.monotonic()
    r = subprocess.run([DRILLWHIRL, "map", *GRID, "--serial", "--no-progress", "--out", str(out)],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr[-3000:]
    return open_dataset(out), time.monotonic() - t0


def test_map_on_a_separately_started_cluster_equals_the_serial_map(cluster, serial, tmp_path, record_property):
    address, workers, startup = cluster
    out = tmp_path / "dist.nc"
    t0 = time.monotonic()
    r = subprocess.run([DRILLWHIRL, "map", *GRID, "--scheduler", address, "--no-progress", "--out", str(out)],
                       capture_output=True, text=True, timeout=300)
    wall = time.monotonic() - t0
    assert r.returncode == 0, r.stderr[-3000:]
    assert f"({CELLS} computed, 0 reused, 2 worker(s))" in r.stdout, r.stdout
    ds = open_dataset(out)
    assert json.loads(ds.attrs["provenance_json"])["scheduler"] == address
    assert_same_map(ds, serial[0])
    record_property("timings_s", {"cluster_startup": round(startup, 1), "serial_map": round(serial[1], 1),
                                  "distributed_map": round(wall, 1)})


def test_a_worker_killed_during_the_map_loses_nothing(cluster, serial, tmp_path, record_property):
    address, workers, _ = cluster
    out = tmp_path / "killed.nc"
    cells = Path(str(out) + ".cells")
    t0 = time.monotonic()
    driver = subprocess.Popen([DRILLWHIRL, "map", *GRID, "--scheduler", address, "--no-progress", "--out", str(out)],
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True)
    try:
        wait_until(lambda: cells.is_dir() and len(list(cells.glob("*.npz"))) >= 3, "three stored cells",
                   timeout_s=240, proc=driver)
        stored_at_kill = len(list(cells.glob("*.npz")))
        os.kill(workers[0].pid, signal.SIGKILL)               # a worker this test started
        workers[0].wait(timeout=30)
        t_kill = time.monotonic() - t0
        stdout, stderr = driver.communicate(timeout=300)
    finally:
        _stop(driver)
    assert driver.returncode == 0, stderr[-3000:]
    assert stored_at_kill < CELLS, "the kill must land during the map"
    assert len(list(cells.glob("*.npz"))) == CELLS
    ds = open_dataset(out)
    assert (ds["status"] == 0).all()
    assert_same_map(ds, serial[0])
    with Client(address, timeout=30) as c:
        assert len(c.scheduler_info()["workers"]) == 1       # the other worker finished the map
    record_property("timings_s", {"killed_after": round(t_kill, 1), "cells_stored_at_kill": stored_at_kill,
                                  "map_with_kill": round(time.monotonic() - t0, 1)})
