"""Error types shared by every layer.

Every error a user can cause by bad input is an :class:`InputError` that names the
field, the value it had and what is allowed.  The CLI prints ``str(error)`` on one line
and exits with status 2; the API raises it.  Nothing below the validation layer is
reached with invalid data, so no traceback from a compiled kernel can surface.
"""
from __future__ import annotations


class DrillwhirlError(Exception):
    """Base class of every error drillwhirl raises on purpose."""


class InputError(DrillwhirlError, ValueError):
    """Invalid user input.

    Parameters
    ----------
    field : str
        Dotted path of the offending field (``chain.mass[1]``, ``--hook-load``).
    value : object
        The value that was given.
    allowed : str
        What would have been accepted, with units (``"> 0 kg"``).
    """

    def __init__(self, field: str, value: object, allowed: str):
        self.field = field
        self.value = value
        self.allowed = allowed
        super().__init__(f"{field} = {value!r}: {allowed}")


class DivergenceError(DrillwhirlError, RuntimeError):
    """A simulation left the physically meaningful region (non-finite state or
    runaway radius).  Names the time, disc and quantity."""

    def __init__(self, time_s: float, disc: int, quantity: str, value: float, hint: str = ""):
        self.time_s = time_s
        self.disc = disc
        self.quantity = quantity
        self.value = value
        msg = f"simulation diverged at t = {time_s:.6g} s, disc {disc}: {quantity} = {value:.6g}"
        if hint:
            msg += f" ({hint})"
        super().__init__(msg)


class StabilityError(DrillwhirlError, ValueError):
    """A fixed time step above the explicit stability limit of the model."""


class DrillwhirlWarning(UserWarning):
    """A legal but suspicious input (e.g. a step that barely resolves the wall mode, a
    dwell too short for the spectral resolution).  The CLI prints it as one line."""
