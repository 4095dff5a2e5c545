r"""Checks on a reduction: buckling (definiteness) and frequencies against the FE model.

A reduced lateral stiffness that is not positive definite means a static equilibrium
that is unstable: the string is buckled at that hook load (or, for the
nearest-neighbour form, a span is in compression).  No dynamic run makes sense then, so
:func:`check_not_buckled` raises an :class:`~drillwhirl.errors.InputError` that names
the hook load and the minimum hook load of the FE string.
"""
from __future__ import annotations

import numpy as np
import scipy.linalg as sla
from numpy.typing import ArrayLike, NDArray

from ..beam.analysis import signed_frequency_hz
from ..errors import InputError

__all__ = ["smallest_eigenvalue", "check_not_buckled", "chain_frequencies_hz"]


def smallest_eigenvalue(K: NDArray[np.float64]) -> float:
    """Smallest eigenvalue of the symmetric matrix ``K`` (same units as ``K``)."""
    return float(np.linalg.eigvalsh(0.5 * (K + K.T))[0])


def check_not_buckled(K: NDArray[np.float64], hook_load_n: float, min_hook_load_n: float,
                      field: str = "hook_load_n", form: str = "condensed") -> None:
    """Raise :class:`InputError` if the string is buckled at ``hook_load_n`` (N).

    Buckled means: the hook load is not above the FE minimum hook load, or the reduced
    stiffness ``K`` (N/m) is not positive definite (smallest eigenvalue <= 1e-12 of the
    largest).
    """
    lam = np.linalg.eigvalsh(0.5 * (K + K.T))
    scale = max(float(np.max(np.abs(lam))), 1e-300)
    h, hmin = float(hook_load_n), float(min_hook_load_n)
    if not h > hmin:
        raise InputError(field, h, f"a hook load above the minimum hook load {hmin:.6g} N of this string: "
                         f"at {h:.6g} N it is buckled (first bending frequency <= 0); the reduced "
                         f"lateral stiffness has smallest eigenvalue {lam[0]:.4g} N/m")
    if not lam[0] > 1e-12 * scale:
        why = ("a span between stabilisers is in compression (taut-string form, no bending stiffness)"
               if form == "nearest-neighbour" else "the string between the stabilisers buckles")
        raise InputError(field, h, f"a hook load at which the reduced lateral stiffness is positive definite "
                         f"(smallest eigenvalue {lam[0]:.4g} N/m: {why}); the minimum hook load of the "
                         f"FE string is {hmin:.6g} N")


def chain_frequencies_hz(K: ArrayLike, mass: ArrayLike) -> NDArray[np.float64]:
    r"""Signed natural frequencies (Hz) of :math:`K\phi = \omega^2\,\mathrm{diag}(M)\phi`."""
    w2 = sla.eigh(np.asarray(K, dtype=float), np.diag(np.asarray(mass, dtype=float)), eigvals_only=True)
    return signed_frequency_hz(w2)
