"""Theory beside the simulations: regime boundaries of a disc chain without time integration.

* :func:`predict` — forward contact onset per disc, backward-whirl speed intervals, drop
  and jump speeds, kinematic floors, the method and its assumptions;
* :func:`branches` — the steady branches (forward synchronous with and without the wall,
  rolling backward whirl) with their stability, as an xarray Dataset;
* :func:`predicted_regime`, :func:`predict_map` — vectorised predicted regimes over a
  (speed × parameter) grid in the codes of :mod:`drillwhirl.regime.classify`;
* :func:`static_gravity_bound_deg` — the inclination above which the static force
  balance lets a rolling backward whirl leave the wall (an upper bound).

Layering: this package imports only numpy, scipy, xarray, :mod:`drillwhirl.errors` and
:mod:`drillwhirl.model` (chain, modes); map and CLI layers sit above it.  See
docs/theory.md for the derivation.
"""
from .branches import branches
from .gravity import friction_gravity_bound_deg, rolling_wall_force_n, static_gravity_bound_deg
from .predict import METHOD, kinematic_floor_hz, predict
from .screen import ScreenCriteria, agreement, predict_map, predicted_regime

__all__ = ["predict", "branches", "predicted_regime", "predict_map", "ScreenCriteria", "agreement", "METHOD",
           "kinematic_floor_hz", "rolling_wall_force_n", "static_gravity_bound_deg",
           "friction_gravity_bound_deg"]
