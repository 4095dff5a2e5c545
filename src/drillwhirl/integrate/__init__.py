"""Generic integrators of du/dt = f(t, u) with located switching events (they know nothing
about drillstrings): fixed-step RK4, adaptive DOPRI5 and Rosenbrock methods, with declared
orders; :func:`solve` returns samples at a fixed rate."""
from .solver import METHODS, Problem, SolverOptions, Trajectory, solve

__all__ = ["METHODS", "Problem", "SolverOptions", "Trajectory", "solve"]
