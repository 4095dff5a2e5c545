"""Claims that can fail: a written criterion per measured quantity, the verdict computed.

A :class:`Criterion` states what is measured, the value measured, the values allowed
(:class:`Allowed`: an interval or a finite set) and how the allowed values were derived
(from the physics, the grid of the run, the resolution of the analysis, the precision the
paper prints).  A :class:`Claim` holds the paper's statement and its criteria; its status
is *computed*: ``reproduced`` when every criterion holds, ``differing`` when one does not,
``not checkable`` when there is nothing to measure (the run was not made).  No status is
ever passed in.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

__all__ = ["DIFFERING", "NOT_CHECKABLE", "REPRODUCED", "STATUSES", "Allowed", "Claim", "Criterion", "fmt"]

REPRODUCED, DIFFERING, NOT_CHECKABLE = "reproduced", "differing", "not checkable"
STATUSES = (REPRODUCED, DIFFERING, NOT_CHECKABLE)


def fmt(x, nd: int = 4) -> str:
    """A number for the report (``n/a`` for None/NaN, ``∞`` for infinity)."""
    if x is None:
        return "n/a"
    if isinstance(x, (bool, np.bool_)):
        return "yes" if x else "no"
    if isinstance(x, (int, np.integer)):
        return str(int(x))
    x = float(x)
    if math.isnan(x):
        return "n/a"
    if math.isinf(x):
        return "∞" if x > 0 else "−∞"
    return f"{x:.{nd}g}"


def _num(x) -> float:
    try:
        return float(x)
    except (TypeError, ValueError):
        return math.nan


@dataclass(frozen=True)
class Allowed:
    """The values a measured quantity may take: the interval ``[lo, hi]`` (ends may be
    infinite or open) or, if ``values`` is given, exactly those values.  NaN is never
    allowed."""

    lo: float = -math.inf
    hi: float = math.inf
    lo_open: bool = False
    hi_open: bool = False
    values: tuple | None = None

    @classmethod
    def at_most(cls, hi: float, open_: bool = False) -> "Allowed":
        return cls(hi=float(hi), hi_open=open_)

    @classmethod
    def at_least(cls, lo: float, open_: bool = False) -> "Allowed":
        return cls(lo=float(lo), lo_open=open_)

    @classmethod
    def one_of(cls, *values) -> "Allowed":
        return cls(values=tuple(values))

    def admits(self, x) -> bool:
        if self.values is not None:
            return any(_same(x, v) for v in self.values)
        v = _num(x)
        if math.isnan(v) or math.isnan(self.lo) or math.isnan(self.hi):
            return False
        above = v > self.lo if self.lo_open else v >= self.lo
        below = v < self.hi if self.hi_open else v <= self.hi
        return bool(above and below)

    def text(self, nd: int = 4) -> str:
        if self.values is not None:
            return "one of {" + ", ".join(fmt(v, nd) for v in self.values) + "}"
        if math.isinf(self.lo) and math.isinf(self.hi):
            return "any number"
        if math.isinf(self.lo):
            return ("< " if self.hi_open else "≤ ") + fmt(self.hi, nd)
        if math.isinf(self.hi):
            return ("> " if self.lo_open else "≥ ") + fmt(self.lo, nd)
        return ("(" if self.lo_open else "[") + f"{fmt(self.lo, nd)}, {fmt(self.hi, nd)}" + (")" if self.hi_open
                                                                                              else "]")

    def as_dict(self) -> dict:
        if self.values is not None:
            return {"values": [_plain(v) for v in self.values]}
        return {"lo": _plain(self.lo), "hi": _plain(self.hi), "lo_open": self.lo_open, "hi_open": self.hi_open}


def _same(a, b) -> bool:
    if isinstance(a, (str, bool, np.bool_)) or isinstance(b, (str, bool, np.bool_)):
        return a == b
    x, y = _num(a), _num(b)
    return not math.isnan(x) and x == y


def _plain(v):
    """JSON-friendly: numpy scalars to Python, non-finite floats to strings."""
    if isinstance(v, (bool, np.bool_)):
        return bool(v)
    if isinstance(v, (int, np.integer)):
        return int(v)
    if isinstance(v, (float, np.floating)):
        v = float(v)
        return v if math.isfinite(v) else str(v)
    if isinstance(v, (list, tuple, np.ndarray)):
        return [_plain(x) for x in np.asarray(v, dtype=object).tolist()]
    return v


@dataclass(frozen=True)
class Criterion:
    """One measured quantity against the values the claim allows.

    Attributes
    ----------
    text : str
        What is measured and compared ("speed of the jump", "onset-time spread").
    measured : float, int or bool
        The value measured from the result files.
    allowed : Allowed
        What the claim allows.
    derivation : str
        Where ``allowed`` comes from (physics, grid, resolution), with its numbers.
    unit : str
        Unit of ``measured`` and ``allowed`` ('' if none).
    """

    text: str
    measured: object
    allowed: Allowed
    derivation: str
    unit: str = ""

    @property
    def holds(self) -> bool:
        return self.allowed.admits(self.measured)

    def line(self) -> str:
        """One line for the report: measured against allowed, and the verdict."""
        u = f" {self.unit}" if self.unit else ""
        return (f"{self.text}: {fmt(self.measured, 5)}{u}, allowed {self.allowed.text(5)}{u} "
                f"({self.derivation}) — {'holds' if self.holds else 'fails'}")

    def as_dict(self) -> dict:
        return {"text": self.text, "measured": _plain(self.measured), "allowed": self.allowed.as_dict(),
                "allowed_text": self.allowed.text(6), "unit": self.unit, "derivation": self.derivation,
                "holds": self.holds}


@dataclass(frozen=True)
class Claim:
    """A statement of the paper, what we measured, and the criteria that decide it.

    ``status`` is computed from ``criteria`` (see the module docstring); ``reason`` says
    why a claim without criteria cannot be checked.
    """

    key: str
    section: str
    paper: str
    measured: str
    criteria: tuple[Criterion, ...] = ()
    values: dict = field(default_factory=dict)
    reason: str = ""

    @property
    def status(self) -> str:
        if not self.criteria:
            return NOT_CHECKABLE
        return REPRODUCED if all(c.holds for c in self.criteria) else DIFFERING

    @property
    def failed(self) -> list[Criterion]:
        return [c for c in self.criteria if not c.holds]

    def as_dict(self) -> dict:
        return {"key": self.key, "section": self.section, "paper": self.paper, "measured": self.measured,
                "status": self.status, "criteria": [c.as_dict() for c in self.criteria],
                "values": {k: _plain(v) for k, v in self.values.items()}, "reason": self.reason}
