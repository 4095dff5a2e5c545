"""Speed programmes: what the drive does, step by step.

A programme is a tuple of :class:`SpeedStep` (speed in Hz, dwell in s, direction
'up'/'down'/'hold', and an optional ramp to the next speed).  The drive angle is always
the integral of the speed, so it is continuous across steps (the paper's "phase
correction" is automatic).

**Transitions.**  The paper changes the speed in steps: the drive acceleration is an
impulse, which throws every disc's spin off by the step (its absolute spin is continuous).
With Table 3's damping (ratios ~1e-6) the five-stabiliser string then rings in torsion for
ever: spin swings of ±60 % that reach ``spin_min``, V_rel and the stall rule.  A step's
``transition_s`` (``[sweep] transition_s``, ``--transition``) instead brings the drive from
the previous speed to the step's speed linearly over its first ``transition_s`` seconds —
a departure from the paper, off (0) by default.  All steps of a programme have one dwell
(the spectra of every step share one frequency grid, :func:`check_programme`).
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
    transition_s : float
        Time [s] over which the drive goes linearly from the previous step's end speed to
        ``speed_hz`` at the start of the dwell (0: an impulsive step, as in the paper).
        Only for constant-speed steps; the first step of a programme has none.
    """

    speed_hz: float = option("float", "Hz", "drive speed at the start of the dwell", lo=0, lo_open=True)
    dwell_s: float = option("float", "s", "duration of the dwell", lo=0, lo_open=True)
    direction: str = option("choice", doc="label of the step", default="hold", choices=STEP_DIRECTIONS)
    ramp_to_hz: float | None = option("float", "Hz", "speed at the end of a ramp (None: constant)", default=None,
                                      lo=0, lo_open=True)
    transition_s: float = option("float", "s", "linear transition from the previous speed at the start of the "
                                 "dwell (0: an impulsive step, as in the paper)", default=0.0, lo=0)

    def _check(self, where: str) -> None:
        if self.transition_s > 0 and self.ramp_to_hz is not None:
            raise InputError(f"{where}.transition_s", self.transition_s, "0 for a ramp step (ramp_to_hz given)")
        if not self.transition_s < self.dwell_s:
            raise InputError(f"{where}.transition_s", self.transition_s,
                             f"< the dwell ({self.dwell_s:g} s): the step must reach its speed")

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
    transition_s: float = option("float", "s", "linear speed transition at the start of each step, a departure "
                                 "from the paper's impulsive steps (0: impulsive)", default=0.0, lo=0)

    def _check(self, where: str) -> None:
        if self.start_hz > self.stop_hz:
            raise InputError(f"{where}.start_hz", self.start_hz, f"<= {where}.stop_hz ({self.stop_hz:g} Hz): a "
                             "run-up's start must not exceed its stop")
        if not self.transition_s < self.dwell_s:
            raise InputError(f"{where}.transition_s", self.transition_s,
                             f"< {where}.dwell_s ({self.dwell_s:g} s): each step must reach its speed")

    def steps(self) -> tuple["SpeedStep", ...]:
        """The speed steps: start, start+step, ... <= stop (each held ``dwell_s``);
        ``up-down`` runs up then back down through the same speeds.  The speeds are
        ``start + k*step`` computed without accumulation, the last one not above ``stop``
        (+1e-9 relative)."""
        n = int(math.floor((self.stop_hz - self.start_hz) / self.step_hz * (1 + 1e-9) + 1e-9)) + 1
        speeds = self.start_hz + self.step_hz * np.arange(n)
        tr = float(self.transition_s)
        up = tuple(SpeedStep(float(s), self.dwell_s, "up", transition_s=tr if k else 0.0) for k, s in enumerate(speeds))
        down = tuple(SpeedStep(float(s), self.dwell_s, "down", transition_s=tr if (k or self.direction != "down")
                               else 0.0) for k, s in enumerate(speeds[::-1]))
        if self.direction == "up":
            return up
        if self.direction == "down":
            return down
        return up + down


def stepped(start_hz: float, stop_hz: float, step_hz: float, dwell_s: float, direction: str = "up",
            transition_s: float = 0.0) -> tuple[SpeedStep, ...]:
    """Stepped run-up / run-down (see :meth:`SweepSpec.steps`)."""
    return SweepSpec(start_hz, stop_hz, step_hz, dwell_s, direction, transition_s).steps()


def check_programme(steps: tuple[SpeedStep, ...]) -> None:
    """Refuse, before anything is integrated, a programme the runner cannot store: no steps,
    or steps of different dwells (the spectra of every step share one frequency grid)."""
    if not steps:
        raise InputError("sweep", "[]", "at least one speed step")
    d0 = steps[0].dwell_s
    for k, st in enumerate(steps):
        if st.dwell_s != d0:
            raise InputError(f"sweep.steps[{k}].dwell_s", st.dwell_s,
                             f"{d0:g} s, the dwell of the first step: every step of a programme has one dwell (the "
                             "spectra of all steps share one frequency grid); run steps of other lengths as separate "
                             "programmes")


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
