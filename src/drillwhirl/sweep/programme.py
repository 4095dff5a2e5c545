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
from ..schema import Validated, option

DIRECTIONS = ("up", "down", "up-down")
STEP_DIRECTIONS = ("up", "down", "hold")


@dataclass(frozen=True)
class SpeedStep(Validated):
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

    speed_hz: float = option("float", "Hz", "drive speed at the start of the dwell", lo=0, lo_open=True)
    dwell_s: float = option("float", "s", "duration of the dwell", lo=0, lo_open=True)
    direction: str = option("choice", doc="label of the step", default="hold", choices=STEP_DIRECTIONS)
    ramp_to_hz: float | None = option("float", "Hz", "speed at the end of a ramp (None: constant)", default=None,
                                      lo=0, lo_open=True)

    @property
    def end_speed_hz(self) -> float:
        return self.speed_hz if self.ramp_to_hz is None else self.ramp_to_hz

    @property
    def acceleration_hz_per_s(self) -> float:
        return 0.0 if self.ramp_to_hz is None else (self.ramp_to_hz - self.speed_hz) / self.dwell_s


@dataclass(frozen=True)
class SweepSpec(Validated):
    """The stepped programme of a case (``[sweep]``) [Hz, s]."""

    TABLE = "sweep"

    start_hz: float = option("float", "Hz", "first drive speed", default=0.096, lo=0, lo_open=True)
    stop_hz: float = option("float", "Hz", "last drive speed", default=0.4, lo=0, lo_open=True)
    step_hz: float = option("float", "Hz", "speed increment", default=0.0016, lo=0, lo_open=True)
    dwell_s: float = option("float", "s", "time at each speed", default=500.0, lo=0, lo_open=True)
    direction: str = option("choice", doc="run-up, run-down or both (state carried over)", default="up-down",
                            choices=DIRECTIONS)

    def _check(self, where: str) -> None:
        if self.start_hz > self.stop_hz:
            raise InputError(f"{where}.start_hz", self.start_hz, f"<= {where}.stop_hz ({self.stop_hz:g} Hz): a "
                             "run-up's start must not exceed its stop")

    def steps(self) -> tuple["SpeedStep", ...]:
        """The speed steps: start, start+step, ... <= stop (each held ``dwell_s``);
        ``up-down`` runs up then back down through the same speeds.  The speeds are
        ``start + k*step`` computed without accumulation, the last one not above ``stop``
        (+1e-9 relative)."""
        n = int(math.floor((self.stop_hz - self.start_hz) / self.step_hz * (1 + 1e-9) + 1e-9)) + 1
        speeds = self.start_hz + self.step_hz * np.arange(n)
        up = tuple(SpeedStep(float(s), self.dwell_s, "up") for s in speeds)
        down = tuple(SpeedStep(float(s), self.dwell_s, "down") for s in speeds[::-1])
        if self.direction == "up":
            return up
        if self.direction == "down":
            return down
        return up + down


def stepped(start_hz: float, stop_hz: float, step_hz: float, dwell_s: float, direction: str = "up") -> tuple[SpeedStep, ...]:
    """Stepped run-up / run-down (see :meth:`SweepSpec.steps`)."""
    return SweepSpec(start_hz, stop_hz, step_hz, dwell_s, direction).steps()


def _check_positive(field: str, value: float, units: str) -> float:
    if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
        raise InputError(field, value, f"a finite number > 0 {units}")
    return float(value)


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
    return (SpeedStep(speed_hz, dwell_s, "hold"),)
