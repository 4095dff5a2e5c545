"""Switching events of the integrators (Numba): records, location and landing.

After every step the drivers (:mod:`.kernels`) compare the signs of the switching
functions at the two ends.  If one changed, :func:`_locate` finds the earliest crossing
on the cubic Hermite interpolant of the step, and :func:`_land` redoes the step with the
method's own step, iterating its length until it ends on that crossing.  Both are the
same root iteration, :func:`_illinois`, on a different target (:func:`_evaluate`): the
interpolant at a fraction θ of the step, or a step of length c.

The record ``g0`` of the switching functions never holds an exact zero (a zero would hide
every later crossing of that function): :func:`_start_record`, :func:`_record` and
:func:`_force_sign` keep a sign.
"""
from __future__ import annotations

from .._jit import njit

from .steps import _step

# what the root iteration evaluates: ``on`` is INTERPOLANT (the step's interpolant) or
# STEP (the step of ``method``, a method code of :func:`.steps._step`, is redone).  STEP
# is None: Numba decides ``on is None`` at compile time, so location on the interpolant
# does not compile any method's step, and landing not the interpolant
INTERPOLANT = True
STEP = None

# splitting a step at a crossing
THETA_EPS = 1e-9          # crossings closer than this (fraction of the step) to an end are not split
MAX_SPLITS = 16           # located events per fixed (RK4) step at most
# location on the interpolant (in θ, the fraction of the step)
LOCATE_ITERATIONS = 80    # Illinois iterations at most
LOCATE_TOL = 1e-12        # stop when the bracket is narrower than this (strictly)
# landing of the redone step (in its length)
LANDING_ITERATIONS = 16   # Illinois iterations at most (one redone step each)
LANDING_RTOL = 1e-13      # stop when the bracket is at most this fraction of the step
# records
SIDE_TINY = 1e-300        # magnitude recorded for a switching function that is exactly zero


# ----------------------------------------------------------------------------- records
@njit(cache=True)
def _record(g0, g1):
    """Record the switching functions of an accepted step without a crossing.  An exact
    zero keeps the previous side (a sign is never lost: a zero in the record would hide
    every later crossing of that function)."""
    for j in range(g0.size):
        if g1[j] != 0.0:
            g0[j] = g1[j]


@njit(cache=True)
def _force_sign(g0, g1, k, gprev_k):
    """After landing on crossing k, record the post-crossing side for function k (and for
    any other function that is exactly zero there: it crossed at the same instant)."""
    for j in range(g0.size):
        if j == k or g1[j] == 0.0:
            mag = max(abs(g1[j]), SIDE_TINY)
            old = gprev_k if j == k else g0[j]
            g0[j] = -mag if old > 0.0 else mag
        else:
            g0[j] = g1[j]


@njit(cache=True)
def _start_record(g0):
    """A switching function exactly zero at the start counts as negative (inactive)."""
    for j in range(g0.size):
        if g0[j] == 0.0:
            g0[j] = -SIDE_TINY


@njit(cache=True)
def _crossed(g0, g1):
    """Whether any switching function has opposite signs in the records ``g0`` (step
    start) and ``g1`` (step end): the test :func:`_locate` starts from."""
    for k in range(g0.size):
        if g0[k] * g1[k] < 0.0:
            return True
    return False


@njit(cache=True)
def _interior(th):
    """Whether a crossing at fraction ``th`` of the step is far enough from both ends to
    split the step there."""
    return th > THETA_EPS and th < 1.0 - THETA_EPS


# ----------------------------------------------------------------------------- root iteration
@njit(cache=True)
def _hermite(u0, f0, u1, f1, h, th, out):
    """Cubic Hermite interpolant of the step at fraction ``th`` (4th-order accurate)."""
    th2 = th * th
    th3 = th2 * th
    h00 = 2.0 * th3 - 3.0 * th2 + 1.0
    h10 = th3 - 2.0 * th2 + th
    h01 = -2.0 * th3 + 3.0 * th2
    h11 = th3 - th2
    for i in range(u0.size):
        out[i] = h00 * u0[i] + h10 * h * f0[i] + h01 * u1[i] + h11 * h * f1[i]


@njit(cache=True)
def _secant(a, fa, b, fb):
    """The regula-falsi point of the bracket [a, b]."""
    return (a * fb - b * fa) / (fb - fa)


@njit(cache=True)
def _illinois_next(a, fa, b, fb, c, fc, side):
    """One Illinois update of the bracket [a, b] with the new point (c, fc): the end on
    the side of c moves to c; the other end's value is halved when the same side moved
    twice in a row (``side``: -1 b moved, 1 a moved, 0 neither yet)."""
    if fc * fb > 0.0:
        b, fb = c, fc
        if side == -1:
            fa *= 0.5
        side = -1
    else:
        a, fa = c, fc
        if side == 1:
            fb *= 0.5
        side = 1
    return a, fa, b, fb, side


@njit
def _evaluate(on, method, rhs, wprep, wsolve, switch, args, work, tab, t, h, u0, f0, u1, f1, c, B, ui, fi, err, gi):
    """The switching functions at the trial point ``c`` of the root iteration, into ``gi``.

    ``on`` is INTERPOLANT: ``c`` is a fraction of the step [t, t+h] from (u0, f0) to
    (u1, f1); the state there (the Hermite interpolant) goes to ``ui``.  ``on`` is STEP:
    ``c`` is a step length and the step of ``method`` from (t, u0) goes to ``ui`` (with
    ``err`` and ``fi`` = f(t+c, ui) for the adaptive methods; ``B`` is its stage scratch).
    Returns the step's success flag (False: singular W-operator)."""
    if on is STEP:
        ok = _step(method, rhs, wprep, wsolve, args, work, tab, t, u0, f0, c, B, ui, err, fi)
        switch(t + c, ui, args, gi)
    else:
        _hermite(u0, f0, u1, f1, h, c, ui)
        switch(t + c * h, ui, args, gi)
        ok = True
    return ok


@njit
def _illinois(on, method, rhs, wprep, wsolve, switch, args, work, tab, t, h, u0, f0, u1, f1, k, fa, fb, x, B, ui, fi,
              err, gi):
    """Root of switching function ``k`` by Illinois (modified regula falsi) iteration.

    The bracket is [0, 1] (fraction of the step) on the interpolant, [0, h] (length of the
    redone step) otherwise; ``fa``, ``fb`` are the function at its ends and ``x`` the first
    trial point.  Returns ``(c, n)``: the last point evaluated (``ui``, ``gi`` hold its
    state and switching functions) and the number of evaluations; ``n`` is negative
    (−evaluations) when a redone step failed (singular W-operator): ``ui``, ``gi`` then
    hold nothing usable and the caller must not advance.

    The two targets keep their own stopping rules: on the interpolant the iteration stops
    when f(c) has no sign against the bracket (an exact zero, or NaN) or the bracket is
    narrower than LOCATE_TOL; a redone step stops on an exact zero or a bracket of at most
    LANDING_RTOL·h.  When the iterations run out, ``c`` is still the last point evaluated,
    so a caller that advances by ``c`` advances by the step that produced ``ui``.
    """
    a = 0.0
    if on is STEP:
        b, n_iter = h, LANDING_ITERATIONS
    else:
        b, n_iter = 1.0, LOCATE_ITERATIONS
    side = 0
    c = x
    for it in range(n_iter):
        c = x
        if not _evaluate(on, method, rhs, wprep, wsolve, switch, args, work, tab, t, h, u0, f0, u1, f1, c, B, ui, fi,
                         err, gi):
            return c, -(it + 1)
        fc = gi[k]
        if on is STEP:
            hit = fc == 0.0
        else:
            hit = not (fc * fb > 0.0 or fc * fa > 0.0)
        if hit:
            return c, it + 1
        a, fa, b, fb, side = _illinois_next(a, fa, b, fb, c, fc, side)
        if on is STEP:
            narrow = b - a <= LANDING_RTOL * h
        else:
            narrow = b - a < LOCATE_TOL
        if narrow:
            return c, it + 1
        x = _secant(a, fa, b, fb)
    return c, n_iter


# ----------------------------------------------------------------------------- location, landing
@njit
def _locate(rhs, wprep, wsolve, switch, args, work, tab, t, h, u0, f0, u1, f1, g0, g1, B, err, ui, gi):
    """Earliest sign change of any switching function inside the step [t, t+h] from
    (u0, f0) to (u1, f1) (records ``g0`` at the start, ``g1`` at the end).

    Returns (theta, k): the crossing as a fraction of the step and the index of the
    switching function, or (-1.0, -1) when no function changes sign.  ``ui``, ``gi`` are
    scratch; the stepping arguments are only passed through (unused on the interpolant).
    """
    best = 2.0
    kbest = -1
    for k in range(g0.size):
        if g0[k] * g1[k] < 0.0:
            c, _ = _illinois(INTERPOLANT, None, rhs, wprep, wsolve, switch, args, work, tab, t, h, u0, f0, u1, f1, k,
                                g0[k], g1[k], _secant(0.0, g0[k], 1.0, g1[k]), B, ui, ui, err, gi)
            if c < best:
                best = c
                kbest = k
    if kbest < 0:
        return -1.0, -1
    return best, kbest


@njit
def _land(method, rhs, wprep, wsolve, switch, args, work, tab, t, h, th, k, u, f0, g0, B, un, f1, err, g1):
    """Land on the crossing of switching function ``k`` located at fraction ``th`` of the
    step [t, t+h]: redo the step from (t, u) with ``method``'s own step, iterating its
    length (first guess th·h) until it ends on the crossing.

    Returns ``(hs, n)``: the length of the redone step that produced ``un`` (advance t by
    exactly this) and the number of redone steps.  On return ``un`` and ``g1`` (and
    ``err``, ``f1`` for the adaptive methods) hold that step, and ``g0`` records the
    post-crossing side of function k.  ``n < 0`` (−redone steps) when a redone step failed
    (singular W-operator): nothing is recorded and the caller must reject the step.
    """
    hs, n = _illinois(STEP, method, rhs, wprep, wsolve, switch, args, work, tab, t, h, u, f0, un, f1, k, g0[k], g1[k],
                      th * h, B, un, f1, err, g1)
    if n > 0:
        _force_sign(g0, g1, k, g0[k])
    return hs, n
