"""Statics of the BHA in its hole: a beam-column with one-sided wall contact.

* :mod:`~drillwhirl.statics.contact` -- the complementarity solver (active set, negative
  curvature) on banded stiffness matrices;
* :mod:`~drillwhirl.statics.solve` -- the BHA problem (axial force, lateral weight, gaps,
  boundary conditions) and sweeps over weight on bit;
* :mod:`~drillwhirl.statics.state` -- :class:`StaticState`, the result.
"""
from .contact import BoxSolution, StaticsError, solve_box_qp
from .solve import StaticsModel, solve_state, solve_statics, statics_model, statics_sweep
from .state import StaticState

__all__ = ["BoxSolution", "StaticState", "StaticsError", "StaticsModel", "solve_box_qp", "solve_state",
           "solve_statics", "statics_model", "statics_sweep"]
