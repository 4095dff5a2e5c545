"""What a run will cost, estimated from its programme, rates and step before it starts.

A speed step keeps the integrator's output (``dwell × samples_per_s`` samples of the whole
state), the observers and the spectra of that step in memory at once; the run keeps the
decimated series and the spectra of every step.  Measured on the presets (tracemalloc, one
hold of 2000 and 8000 s at 20 samples/s, two and five discs), a step's working set is
:data:`STEP_BYTES_PER_SAMPLE_DISC` = 180 bytes per output sample and disc; the kept series
are 8 bytes per value.  :func:`estimate_run` adds them up, and :func:`check_run` refuses a
run whose memory exceeds what the machine has free (or whose result file exceeds the free
disk) *before* anything is integrated, in one line naming the option to change and the
largest value that fits.  The integrator steps and a wall-time estimate at
:data:`NOMINAL_STEPS_PER_S` say up front what a very large job will cost
(:meth:`RunBudget.describe`).
"""
from __future__ import annotations

import math
import os
import shutil
from dataclasses import dataclass
from pathlib import Path

from ..errors import InputError
from ..integrate.tableaus import GRID_METHODS
from ..model.chain import DiscChain
from ..schema import get_option
from .options import RunOptions
from .programme import SpeedStep, SweepSpec

__all__ = ["NOMINAL_STEPS_PER_S", "STEP_BYTES_PER_SAMPLE_DISC", "RunBudget", "available_memory_bytes", "check_run",
           "estimate_run", "human_bytes", "human_seconds"]

#: Working memory of one speed step per integrator output sample and disc [bytes] (measured).
STEP_BYTES_PER_SAMPLE_DISC = 180.0
#: RK4 steps per second of one process on the development machine under load (measured
#: 1.4e5-2.2e5 for two and five discs; quiet: ~1e6); the wall-time estimate uses it.
NOMINAL_STEPS_PER_S = 2.0e5
DEFAULT_RATE = float(get_option(RunOptions, "samples_per_s").default)
DEFAULT_DWELL = float(get_option(SweepSpec, "dwell_s").default)
DEFAULT_SAVE_RATE = float(get_option(RunOptions, "save_samples_per_s").default)
#: A job is "large" (its cost is printed before it starts) above these.
LARGE_WALL_S = 60.0
LARGE_BYTES = 1e9


def human_bytes(b: float) -> str:
    for unit, scale in (("TB", 1e12), ("GB", 1e9), ("MB", 1e6), ("kB", 1e3)):
        if b >= scale:
            return f"{b / scale:.3g} {unit}"
    return f"{b:.0f} B"


def human_seconds(s: float) -> str:
    if not math.isfinite(s):
        return "unknown"
    for unit, scale in (("days", 86400.0), ("h", 3600.0), ("min", 60.0)):
        if s >= scale:
            return f"{s / scale:.3g} {unit}"
    return f"{s:.2g} s"


def available_memory_bytes() -> float:
    """Memory the system can give this process now [bytes] (inf if unknown)."""
    try:
        return float(os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE"))
    except (ValueError, OSError, AttributeError):
        return math.inf


def free_disk_bytes(path: str | os.PathLike | None) -> float:
    """Free space where ``path`` will be written [bytes] (inf if unknown or no path)."""
    if path is None:
        return math.inf
    p = Path(path).resolve()
    while not p.exists() and p != p.parent:
        p = p.parent
    try:
        return float(shutil.disk_usage(p).free)
    except OSError:
        return math.inf


@dataclass(frozen=True)
class RunBudget:
    """The estimated cost of a programme on a chain (bytes, seconds)."""

    n_disc: int
    n_steps: int
    simulated_s: float
    step_bytes: float              # working memory of the longest step (integrator output, observers)
    spectra_bytes: float           # the stored spectra of every step (they grow with dwell x rate)
    series_bytes: float            # the decimated series of every step (they grow with dwell x save rate)
    file_bytes: float              # the result file
    integrator_steps: float        # NaN for adaptive methods; an upper bound for rk4r and rk4w
    longest_dwell_s: float
    samples_per_s: float
    save_samples_per_s: float

    @property
    def memory_bytes(self) -> float:
        return self.step_bytes + self.spectra_bytes + self.series_bytes

    @property
    def wall_s(self) -> float:
        return self.integrator_steps / NOMINAL_STEPS_PER_S

    @property
    def large(self) -> bool:
        return self.memory_bytes > LARGE_BYTES or (math.isfinite(self.wall_s) and self.wall_s > LARGE_WALL_S)

    def describe(self) -> str:
        """One line: what the run will cost."""
        steps = f"{self.integrator_steps:.3g} integrator steps (~{human_seconds(self.wall_s)} at " \
                f"{NOMINAL_STEPS_PER_S:.0e} steps/s)" if math.isfinite(self.integrator_steps) else "adaptive steps"
        return (f"{self.n_steps} speed step(s), {self.simulated_s:.4g} s simulated, {steps}, ~"
                f"{human_bytes(self.memory_bytes)} of memory, a ~{human_bytes(self.file_bytes)} result file")


def _spectrum_bins(samples: float, options: RunOptions) -> float:
    sp = options.spectrum
    analysed = samples * (1.0 - sp.settle_fraction)
    nper = analysed / (1 + (sp.n_segments - 1) * (1 - sp.overlap))
    nfft = nper * sp.pad
    if sp.max_hz is not None:
        nfft = min(nfft, 2 * sp.max_hz * nfft / options.samples_per_s + 1)
    return 1.5 * nfft                                  # one-sided + full grids


def estimate_run(chain: DiscChain, steps: tuple[SpeedStep, ...], options: RunOptions) -> RunBudget:
    """The :class:`RunBudget` of ``steps`` on ``chain`` with ``options`` (nothing is run)."""
    n = chain.n
    fs, save = float(options.samples_per_s), float(options.save_samples_per_s)
    dwells = [float(s.dwell_s) for s in steps]
    total = float(sum(dwells))
    longest = max(dwells) if dwells else 0.0
    saved = total * save
    bins = sum(_spectrum_bins(d * fs, options) for d in dwells) * n
    series = saved * (4 * n + 3) * 8.0 * 2                 # the per-step lists and their concatenation
    spectra = bins * 8.0 * 1.5                              # float64 per step, float32 in the Dataset
    file_ = saved * (4 * n + 3) * 8.0 + bins * 4.0
    dt = options.solver.dt
    # rk4: exactly; rk4r and rk4w: an upper bound (their steps are 1-16 base steps long)
    integ = total / dt if (options.solver.method in GRID_METHODS and dt) else math.nan
    return RunBudget(n, len(steps), total, longest * fs * n * STEP_BYTES_PER_SAMPLE_DISC, spectra, series, file_,
                     integ, longest, fs, save)


#: Option names of the budget, library form (the CLI passes its own, e.g. ``--dwell``).
FIELDS = {"dwell_s": "sweep.dwell_s", "samples_per_s": "run.samples_per_s",
          "save_samples_per_s": "run.save_samples_per_s"}


def check_run(budget: RunBudget, fields: dict | None = None, out: str | os.PathLike | None = None,
              available: float | None = None) -> None:
    """Refuse a run that cannot fit: :class:`InputError` naming the option that makes it too
    large, the estimate and the largest value that fits.

    ``fields`` maps ``dwell_s``, ``samples_per_s`` and ``save_samples_per_s`` to the names
    the user knows (default :data:`FIELDS`); ``out`` is where the result file goes (its free
    disk is checked); ``available`` overrides the free memory [bytes].
    """
    names = {**FIELDS, **(fields or {})}
    avail = available_memory_bytes() if available is None else float(available)
    b = budget
    need = b.memory_bytes
    if need > avail:
        what = (f"{b.n_steps} step(s) of up to {b.longest_dwell_s:g} s at {b.samples_per_s:g} samples/s "
                f"(saving {b.save_samples_per_s:g}/s) need ~{human_bytes(need)}, {human_bytes(avail)} are free")
        # every term grows with the dwell; the step and the spectra with the rate, the series with
        # the saved rate: name the option the user pushed furthest above its default
        ratio = {"dwell_s": b.longest_dwell_s / DEFAULT_DWELL, "samples_per_s": b.samples_per_s / DEFAULT_RATE,
                 "save_samples_per_s": b.save_samples_per_s / DEFAULT_SAVE_RATE}
        key = max(ratio, key=ratio.get)
        if key == "samples_per_s":
            fit = b.samples_per_s * (avail - b.series_bytes) / (b.step_bytes + b.spectra_bytes)
            unit = "samples/s"
        elif key == "save_samples_per_s":
            fit = b.save_samples_per_s * (avail - b.step_bytes - b.spectra_bytes) / b.series_bytes
            unit = "saved samples/s"
        else:
            fit = b.longest_dwell_s * avail / need
            unit = "s per step"
        value = {"dwell_s": b.longest_dwell_s, "samples_per_s": b.samples_per_s,
                 "save_samples_per_s": b.save_samples_per_s}[key]
        hint = f"at most {fit:.3g} {unit}" if fit > 0 else "no value fits with the other options as they are"
        raise InputError(names[key], value, f"a value that fits in memory: {what}; {hint}")
    disk = free_disk_bytes(out)
    if b.file_bytes > disk:
        raise InputError(names["save_samples_per_s"], b.save_samples_per_s,
                         f"a result file that fits on the disk: ~{human_bytes(b.file_bytes)} needed at {out}, "
                         f"{human_bytes(disk)} free")
