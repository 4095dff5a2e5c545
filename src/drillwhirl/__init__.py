"""drillwhirl: drillstring-borehole whirl simulation.

Lumped multi-disc rotor with mass unbalance, penalty contact and smoothed Coulomb
friction at the stabilisers, speed run-up/run-down with waterfall spectra, and a
finite-element drillstring whose bending stiffness depends on hook load and self-weight.
"""
__version__ = "0.1.0"

from ._numba_cache import configure as _configure_numba_cache

_configure_numba_cache()
