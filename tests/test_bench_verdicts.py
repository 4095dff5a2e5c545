"""The verdicts the benchmarks print turn when fed data that fails them."""
from __future__ import annotations

import importlib.util
from pathlib import Path

import pytest

BENCH = Path(__file__).resolve().parents[1] / "benchmarks"


def _load(name):
    spec = importlib.util.spec_from_file_location(name, BENCH / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_cold_start_verdict_turns_on_slow_compilation_or_a_warm_compile():
    b = _load("bench_compile")
    runs = lambda *s: [{"compile_s": x} for x in s]      # noqa: E731
    assert b.verdict(runs(16.0, 14.9), runs(0.0, 0.0))              # the fastest cold run counts
    assert not b.verdict(runs(15.1, 16.0), runs(0.0, 0.0))          # every cold run too slow
    assert not b.verdict(runs(10.0), runs(0.4))                     # a warm run compiled: no cache hit
    assert b.verdict(runs(b.MAX_COMPILE_S), runs(0.0))
    with pytest.raises(ValueError, match="one warm run per cold run"):
        b.verdict(runs(10.0), [])
