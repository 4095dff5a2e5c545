"""Speed programmes: what the drive does, step by step.

A programme is a tuple of :class:`SpeedStep` (speed in Hz, dwell in s, direction
'up'/'down'/'hold', and an optional ramp to the next speed).  The drive angle is always
the integral of the speed, so it is continuous across steps (the paper's "phase
correction" is automatic).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import InputError

DIRECTIONS = ("up", "down", "up-down")


@dataclass(frozen=True)
class SpeedStep:
    """One dwell of the programme.

    Attributes
    ----------
    speed_hz : float
        Drive speed at the start of the dwell [Hz].
    dwell_s : float
        Duration [s].
    direction : str
        'up', 'down' or 'hold' (labels the step; spectra and regimes are per step).
    ramp_to_hz : float, optional
        If given, the speed changes linearly from ``speed_hz`` to ``ramp_to_hz`` over
        the dwell (Ψ̈ constant); else it is constant.
    """

    speed_hz: float
    dwell_s: float
    direction: str = "hold"
    ramp_to_hz: float | None = None

    @property
    def end_speed_hz(self) -> float:
        return self.speed_hz if self.ramp_to_hz is None else self.ramp_to_hz

    @property
    def acceleration_hz_per_s(self) -> float:
        return 0.0 if self.ramp_to_hz is None else (self.ramp_to_hz - self.speed_hz) / self.dwell_s


def _check_positive(field: str, value: float, units: str) -> float:
    if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
        raise InputError(field, value, f"a finite number > 0 {units}")
    return float(value)


def stepped(start_hz: float, stop_hz: float, step_hz: float, dwell_s: float, direction: str = "up") -> tuple[SpeedStep, ...]:
    """Stepped run-up / run-down: start, start+step, ... ≤ stop (each held ``dwell_s``).

    ``direction='up-down'`` runs up then back down through the same speeds (the state is
    carried from the run-up into the run-down).  The speeds are ``start + k*step``
    computed without accumulation, the last one not above ``stop`` (+1e-9 relative).
    """
    _check_positive("sweep.start_hz", start_hz, "Hz")
    _check_positive("sweep.stop_hz", stop_hz, "Hz")
    _check_positive("sweep.step_hz", step_hz, "Hz")
    _check_positive("sweep.dwell_s", dwell_s, "s")
    if direction not in DIRECTIONS:
        raise InputError("sweep.direction", direction, f"one of {', '.join(DIRECTIONS)}")
    if start_hz > stop_hz:
        raise InputError("sweep.start_hz", start_hz, f"the run-up start must not exceed its stop ({stop_hz} Hz)")
    n = int(math.floor((stop_hz - start_hz) / step_hz * (1 + 1e-9) + 1e-9)) + 1
    speeds = start_hz + step_hz * np.arange(n)
    up = tuple(SpeedStep(float(s), float(dwell_s), "up") for s in speeds)
    down = tuple(SpeedStep(float(s), float(dwell_s), "down") for s in speeds[::-1])
    if direction == "up":
        return up
    if direction == "down":
        return down
    return up + down


def ramp(start_hz: float, stop_hz: float, duration_s: float, segment_s: float = 500.0) -> tuple[SpeedStep, ...]:
    """Linear ramp from ``start_hz`` to ``stop_hz`` in ``duration_s`` (Ψ̈ constant), cut
    into analysis segments of ``segment_s`` (spectra are taken per segment)."""
    _check_positive("sweep.start_hz", start_hz, "Hz")
    _check_positive("sweep.stop_hz", stop_hz, "Hz")
    _check_positive("sweep.duration_s", duration_s, "s")
    _check_positive("sweep.segment_s", segment_s, "s")
    n = max(1, int(round(duration_s / segment_s)))
    edges = np.linspace(start_hz, stop_hz, n + 1)
    d = "up" if stop_hz >= start_hz else "down"
    return tuple(SpeedStep(float(edges[k]), duration_s / n, d, float(edges[k + 1])) for k in range(n))


def hold(speed_hz: float, dwell_s: float) -> tuple[SpeedStep, ...]:
    """A single constant-speed dwell."""
    _check_positive("speed_hz", speed_hz, "Hz")
    _check_positive("dwell_s", dwell_s, "s")
    return (SpeedStep(float(speed_hz), float(dwell_s), "hold"),)
