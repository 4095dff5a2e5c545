"""Predictions the claims are judged against, computed from the result files alone.

* the chain of a sweep (``attrs["parameters_json"]``) and its linear unbalance response
  (:mod:`drillwhirl.model.response`): the speed band where the forward orbit reaches the
  wall, in steady state (``X = δ``) and at most from rest or after impulsive steps
  (``2X = δ``);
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
from ..model.response import contact_band
from ..reduce.outputs import chain_from_parameters
from ..regime.classify import BACKWARD

__all__ = ["JumpWindow", "backward_all", "contact_free", "first_at_or_above", "grid_step", "jump_window",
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


@dataclass(frozen=True)
class JumpWindow:
    """Where a run-up (or a map from rest) can first whirl on the wall, from the linear
    unbalance response (:mod:`drillwhirl.model.response`) and the speed grid [Hz]."""

    earliest_hz: float        # 2X = δ: below it even a doubled orbit misses the wall
    steady_hz: float          # X = δ: the steady forward orbit touches the wall
    grid_hz: float            # the first grid speed at or above steady_hz
    step_hz: float            # grid spacing
    latest_hz: float          # grid_hz + step_hz: one step to settle into whirl on the wall

    def derivation(self) -> str:
        return (f"linear unbalance response: 2X = δ at {self.earliest_hz:.4g} Hz (a start from rest or the "
                f"undamped ringing of impulsive steps at most doubles the orbit), X = δ at {self.steady_hz:.4g} Hz, "
                f"first grid speed above it {self.grid_hz:.4g} Hz, plus one grid step {self.step_hz:.4g} Hz to "
                "settle on the wall")


def jump_window(chain: DiscChain, speeds, step_hz: float | None = None) -> JumpWindow:
    """The :class:`JumpWindow` of ``chain`` on the grid ``speeds`` [Hz]."""
    step = grid_step(speeds) if step_hz is None else float(step_hz)
    early, _ = contact_band(chain, 2.0)
    steady, _ = contact_band(chain, 1.0)
    g = first_at_or_above(speeds, steady)
    return JumpWindow(early, steady, g, step, g + step)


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
