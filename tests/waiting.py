"""Waiting on real events in process tests (a checkpoint written, a worker up), never a fixed sleep."""
from __future__ import annotations

import time


def wait_until(condition, what: str, timeout_s: float = 120.0, proc=None, poll_s: float = 0.02):
    """Return the first truthy value of ``condition()``; fail if ``timeout_s`` passes or
    ``proc`` (a Popen) exits first, naming ``what`` was awaited."""
    deadline = time.monotonic() + timeout_s
    while True:
        value = condition()
        if value:
            return value
        if proc is not None and proc.poll() is not None:
            raise AssertionError(f"the process exited (status {proc.returncode}) before {what}")
        if time.monotonic() > deadline:
            raise AssertionError(f"timed out after {timeout_s:g} s waiting for {what}")
        time.sleep(poll_s)
