"""Predictions the claims are judged against, computed from the result files alone.

* the chain of a sweep (``attrs["parameters_json"]``) and its linear unbalance response
  (:mod:`drillwhirl.theory.wall`): the speed where the forward orbit reaches the wall, in
  steady state (``X = δ``) and at most from rest or after impulsive steps below the
  resonance (``2X = δ``);
* the window of the jump on a speed grid (:func:`jump_window`);
* the simultaneity tolerance of two contact onsets (:func:`simultaneity_s`);
* the per-step phases of a sweep (contact-free, sustained backward whirl) from the regime
  classifier and the contact diagnostics ``contact_onsets``, ``max_normal_force_n``,
  ``contact_fraction`` (whatever computes them, their meaning is fixed).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import xarray as xr

from ..model.chain import DiscChain
from ..theory.wall import wall_band_hz, wall_speed_hz
from ..reduce.outputs import chain_from_parameters
from ..regime.classify import BACKWARD
from .criteria import fmt

__all__ = ["JumpWindow", "backward_all", "contact_free", "first_at_or_above", "first_in_band", "grid_step",
           "jump_window", "window",
           "saved_interval_s", "simultaneity_s", "sweep_chain"]


def sweep_chain(ds: xr.Dataset) -> DiscChain:
    """The disc chain a sweep ran (from its ``parameters_json``)."""
    return chain_from_parameters(ds)


def grid_step(speeds) -> float:
    """The spacing of a speed grid [Hz] (the largest gap between neighbouring speeds)."""
    s = np.unique(np.asarray(speeds, dtype=float))
    return float(np.max(np.diff(s))) if s.size > 1 else math.nan


def first_at_or_above(speeds, f: float) -> float:
    """The lowest grid speed ≥ ``f`` (NaN if none; 1e-9 relative slack for rounding)."""
    s = np.asarray(speeds, dtype=float)
    s = s[s >= f * (1 - 1e-9)] if math.isfinite(f) else s[:0]
    return float(s.min()) if s.size else math.nan


def first_in_band(speeds, lo: float, hi: float) -> float:
    """The lowest grid speed in the band [lo, hi] (NaN if the grid has none there)."""
    g = first_at_or_above(speeds, lo)
    return g if math.isfinite(g) and g <= hi * (1 + 1e-9) else math.nan


@dataclass(frozen=True)
class JumpWindow:
    """Where a run-up (or a map from rest) can first whirl on the wall, from the linear
    unbalance response (:mod:`drillwhirl.theory.wall`) and the speed grid [Hz].

    ``latest_hz`` is infinite when no grid speed falls inside the band where the steady
    orbit reaches the wall (the grid steps over the resonance: nothing forces contact)."""

    earliest_hz: float        # 2X = δ: below it even a doubled orbit misses the wall
    steady_hz: float          # X = δ: the steady forward orbit touches the wall
    steady_end_hz: float      # ... and leaves it again above the resonance
    grid_hz: float            # the first grid speed inside [steady_hz, steady_end_hz]
    step_hz: float            # grid spacing
    latest_hz: float          # grid_hz + step_hz: one step to settle into whirl on the wall

    def admits(self, onset_hz: float) -> bool:
        """Whether an onset (NaN: none on the grid) agrees with the window: none is allowed
        only when nothing forces contact (``latest_hz`` infinite)."""
        if math.isnan(onset_hz):
            return math.isinf(self.latest_hz) or math.isnan(self.steady_hz)
        return bool(math.isfinite(self.earliest_hz) and self.earliest_hz * (1 - 1e-9) <= onset_hz
                    <= self.latest_hz * (1 + 1e-9))

    def derivation(self) -> str:
        late = (f"first grid speed in that band {fmt(self.grid_hz)} Hz plus one grid step {fmt(self.step_hz)} Hz "
                "to settle on the wall" if math.isfinite(self.latest_hz) else
                "no grid speed falls in that band, so nothing forces contact")
        return (f"linear unbalance response: 2X = δ at {fmt(self.earliest_hz)} Hz (below the resonance a start from "
                f"rest or the ringing of impulsive steps at most doubles the orbit), X ≥ δ from "
                f"{fmt(self.steady_hz)} to {fmt(self.steady_end_hz)} Hz, {late}")


def jump_window(chain: DiscChain, speeds, step_hz: float | None = None) -> JumpWindow:
    """The :class:`JumpWindow` of ``chain`` on the grid ``speeds`` [Hz]."""
    step = grid_step(speeds) if step_hz is None else float(step_hz)
    early = wall_speed_hz(chain, 2.0)
    lo, hi = wall_band_hz(chain)
    return window(early, lo, hi, speeds, step)


def window(early: float, lo: float, hi: float, speeds, step: float) -> JumpWindow:
    """The :class:`JumpWindow` of given linear speeds on the grid ``speeds``."""
    g = first_in_band(speeds, lo, hi)
    return JumpWindow(early, lo, hi, g, step, g + step if math.isfinite(g) else math.inf)

def saved_interval_s(ds: xr.Dataset) -> float:
    """Interval of the saved time series [s] (the resolution of onset times)."""
    t = ds["time"].values
    return float(np.median(np.diff(t))) if t.size > 1 else math.nan


def simultaneity_s(speed_hz: float, interval_s: float) -> float:
    """Two contact onsets count as simultaneous within half a period of the forward
    synchronous orbit at ``speed_hz`` (the same half-turn of the orbit), plus one interval
    of the saved series that measures them [s]."""
    return 0.5 / float(speed_hz) + float(interval_s)


def contact_free(ds: xr.Dataset) -> np.ndarray:
    """Per step: no disc touched the wall in the analysed part (``max_normal_force_n`` and
    ``contact_onsets`` zero at every disc)."""
    fn = ds["max_normal_force_n"].values
    on = ds["contact_onsets"].values if "contact_onsets" in ds else np.zeros_like(fn)
    return np.all((fn <= 0) & (on <= 0), axis=1)


def backward_all(ds: xr.Dataset) -> np.ndarray:
    """Per step: every disc whirls backward on the wall (regime rolling or slipping)."""
    return np.all(np.isin(ds["regime"].values, BACKWARD), axis=1)
