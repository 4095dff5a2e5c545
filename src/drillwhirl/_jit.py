"""The one compile policy of drillwhirl's kernels: :func:`njit`.

``numba.njit`` with ``error_model="numpy"``: a division by zero gives ±inf or NaN, as in
NumPy, instead of raising ``ZeroDivisionError``.  The kernels check what they produce
(``_all_finite``, the model's ``guard``), so nothing is lost; what is gained is speed.
A compiled function that *can* raise makes every caller keep the reference counts of all
the arrays it holds alive across the call: Numba's reference-count pruning cannot remove
an increment/decrement pair around a call with an error exit.  The model's ``args`` held
about 36 arrays then (10 now, :mod:`drillwhirl.model.layout`), so every call of a step or
of the event location from the drivers paid ~90 atomic increments and decrements: 43 % of
an RK4 run's time was in ``NRT_incref`` and ``NRT_decref`` (measured with ``perf``),
about 0.8 µs of the 1.8 µs of a two-disc step.

And ``no_cfunc_wrapper=True``: Numba otherwise builds, for every compiled signature, a C
wrapper that only serves first-class function use (a dispatcher passed as a
``FunctionType`` value), which drillwhirl never does.  Together with the generated
kernels' missing CPython wrappers (:data:`drillwhirl.integrate.specialise.ENTRY_POINTS`)
this took the first compilation of the two-disc kernels from 25.8 s to 18.2 s.
"""
from __future__ import annotations

import numba


def njit(*args, **kwargs):
    """``numba.njit`` with ``error_model="numpy"`` and ``no_cfunc_wrapper=True`` unless
    given (used as ``@njit`` or ``@njit(cache=True, ...)``)."""
    kwargs.setdefault("error_model", "numpy")
    kwargs.setdefault("no_cfunc_wrapper", True)
    return numba.njit(*args, **kwargs)
