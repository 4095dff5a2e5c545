r"""The critical-speed analysis of a BHA: statics with wall contact, then modes about it.

For one weight on bit: (1) the static state in the inclined hole
(:func:`drillwhirl.statics.solve_state`); (2) lateral modes about it with the support
convention of ``[model] stabilisers`` (:func:`~drillwhirl.critical.modes.bha_lateral_modes`),
axial and torsional modes of the same assembly; (3) critical speeds for every excitation
(:mod:`~drillwhirl.critical.orders`) and the safe windows of the rpm range
(:mod:`~drillwhirl.critical.speeds`).

Which modes: at least ``[model] modes`` of each motion, and every mode that can give a
critical speed inside the range -- up to :math:`k_{\max} N_{hi} / (60 (1 - m))` Hz for the
highest order :math:`k_{\max}` of that motion (blade pass for lateral modes), margin
:math:`m`.  So no critical speed of the range is missed, however many modes that takes.

A sweep over weight on bit (:func:`critical_sweep`) reuses the mesh, the axial and
torsional modes (they do not depend on the weight on bit in this linear model) and
warm-starts each static solve from the previous contact set.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import Any, Sequence

import numpy as np

from ..bha.bha import Bha
from ..errors import InputError
from ..statics.solve import StaticsModel, solve_state, statics_model
from ..statics.state import StaticState
from .modes import BhaModes, bha_axial_modes, buckling_weight_on_bit, bha_lateral_modes, bha_torsional_modes
from .orders import Excitation, excitations
from .speeds import critical_rpm_table, safe_windows

__all__ = ["DEFAULT_RPM", "CriticalSpeeds", "check_rpm_range", "critical_speeds", "critical_sweep"]

#: Default rotary-speed range (rpm).
DEFAULT_RPM = (20.0, 250.0)


@dataclass(frozen=True, eq=False)
class CriticalSpeeds:
    """Critical-speed analysis at one weight on bit (frequencies in Hz, speeds in rpm)."""

    bha: Bha
    state: StaticState
    convention: str
    lateral: BhaModes
    axial: BhaModes
    torsional: BhaModes
    excitations: tuple[Excitation, ...]
    rpm_range: tuple[float, float]
    margin: float

    @property
    def frequencies(self) -> dict[str, np.ndarray]:
        return {"lateral": self.lateral.frequency_hz, "axial": self.axial.frequency_hz,
                "torsional": self.torsional.frequency_hz}

    @property
    def critical(self) -> list[dict]:
        """Critical speeds inside the rpm range (see :func:`critical_rpm_table`)."""
        return critical_rpm_table(self.frequencies, self.excitations, self.rpm_range)

    @property
    def all_critical_rpm(self) -> list[float]:
        """Every critical speed, inside the range or not (rpm)."""
        return [d["rpm"] for d in critical_rpm_table(self.frequencies, self.excitations)]

    @property
    def safe_rpm(self) -> list[list[float]]:
        """Windows of the range at least ``margin`` away from every critical speed."""
        return safe_windows(self.all_critical_rpm, self.rpm_range, self.margin)

    @property
    def buckled(self) -> bool:
        """A lateral mode with :math:`\\omega^2 \\le 0` (buckled with these supports)."""
        return bool(np.any(self.lateral.omega2 <= 0))

    @cached_property
    def buckling_weight_on_bit(self) -> float:
        """Weight on bit (N) at which the BHA buckles with this state's supports."""
        return buckling_weight_on_bit(self.state, self.convention)

    def to_dict(self) -> dict:
        """What ``drillwhirl critical-speeds --json`` prints."""
        z = self.state.z_nodes
        return {
            "weight_on_bit_n": self.state.weight_on_bit,
            "inclination_deg": self.state.inclination,
            "hook_load_n": float(self.state.axial_force[-1]),
            "stabilisers": self.convention,
            "supports_m": [0.0] + z[self.lateral.supports].tolist()
                          + ([float(z[-1])] if self.bha.model.top != "free" else []),
            "lateral_hz": self.lateral.frequency_hz.tolist(),
            "axial_hz": self.axial.frequency_hz.tolist(),
            "torsional_hz": self.torsional.frequency_hz.tolist(),
            "buckled": self.buckled,
            "buckling_weight_on_bit_n": self.buckling_weight_on_bit,
            "excitations": [{"kind": e.motion, "order": e.order, "source": e.source} for e in self.excitations],
            "rpm_range": list(self.rpm_range),
            "margin": self.margin,
            "critical_rpm": self.critical,
            "safe_rpm": self.safe_rpm,
            "contacts": self.state.contacts(),
            "bit_side_force_n": self.state.bit_side_force,
        }


def check_rpm_range(rpm: Sequence[float], margin: float, field: str = "rpm",
                    margin_field: str = "margin") -> tuple[tuple[float, float], float]:
    """Validated (rpm range, margin)."""
    lo, hi = (float(x) for x in rpm)
    if not (np.isfinite(lo) and np.isfinite(hi) and 0.0 <= lo < hi):
        raise InputError(field, f"{lo:g}:{hi:g}", "LO:HI with 0 <= LO < HI rpm (e.g. 40:220)")
    m = float(margin)
    if not (np.isfinite(m) and 0.0 <= m < 1.0):
        raise InputError(margin_field, margin, "a relative margin 0 <= m < 1 (e.g. 0.1 for 10 %)")
    return (lo, hi), m


def _cover_hz(exc: Sequence[Excitation], motion: str, hi: float, margin: float) -> float | None:
    orders = [e.order for e in exc if e.motion == motion]
    return max(orders) * hi / (60.0 * (1.0 - margin)) if orders else None


class _Analyser:
    """Everything of a BHA that does not change with the weight on bit."""

    def __init__(self, bha: Bha, rpm, margin, tricone, convention, modes):
        self.bha = bha
        self.rpm, self.margin = check_rpm_range(rpm, margin)
        self.exc = excitations(bha, tricone)
        self.convention = convention or bha.model.stabilisers
        if self.convention not in ("supports", "contact"):
            raise InputError("stabilisers", self.convention, "one of supports, contact")
        self.n_min = int(modes or bha.model.modes)
        self.model: StaticsModel = statics_model(bha)
        hi = self.rpm[1]
        self.axial = bha_axial_modes(self.model.beam, self.n_min, _cover_hz(self.exc, "axial", hi, self.margin))
        self.torsional = bha_torsional_modes(self.model.beam, self.n_min,
                                         _cover_hz(self.exc, "torsional", hi, self.margin))
        self.lat_cover = _cover_hz(self.exc, "lateral", hi, self.margin)

    def at(self, wob: float, start: CriticalSpeeds | None = None, shapes: bool = False) -> CriticalSpeeds:
        state = solve_state(self.model, wob, self.bha.well.inclination, None if start is None else start.state)
        k0 = None if start is None else start.lateral.omega2.size + 2
        lat = bha_lateral_modes(state, self.convention, self.n_min, self.lat_cover, vectors=shapes, k0=k0)
        return CriticalSpeeds(bha=self.bha, state=state, convention=self.convention, lateral=lat, axial=self.axial,
                              torsional=self.torsional, excitations=self.exc, rpm_range=self.rpm,
                              margin=self.margin)


def critical_speeds(bha: Bha, weight_on_bit: Any = None, *, inclination: Any = None,
                    rpm: Sequence[float] = DEFAULT_RPM, margin: float = 0.1, tricone: bool | None = None,
                    convention: str | None = None, modes: int | None = None, shapes: bool = False) -> CriticalSpeeds:
    """Critical-speed analysis of ``bha`` at its weight on bit (or ``weight_on_bit``, N or
    a string with a unit) and inclination (or ``inclination``, degrees).

    Parameters
    ----------
    rpm : (lo, hi)
        Rotary-speed range (rpm).
    margin : float
        Relative distance of a safe speed from every critical speed (0.1 = 10 %).
    tricone : bool, optional
        Add the axial 3x excitation (default ``[model] tricone``).
    convention : {"supports", "contact"}, optional
        Default ``[model] stabilisers``.
    modes : int, optional
        BhaModes computed at least per motion (default ``[model] modes``).
    shapes : bool
        Keep the lateral mode shapes.
    """
    b = bha.at(weight_on_bit, inclination)
    return _Analyser(b, rpm, margin, tricone, convention, modes).at(b.weight_on_bit, shapes=shapes)


def critical_sweep(bha: Bha, weights_on_bit: Sequence[float], *, inclination: Any = None,
                   rpm: Sequence[float] = DEFAULT_RPM, margin: float = 0.1, tricone: bool | None = None,
                   convention: str | None = None, modes: int | None = None,
                   field: str = "weight_on_bit") -> list[CriticalSpeeds]:
    """:func:`critical_speeds` at several weights on bit (N), each checked against the
    buoyed weight (errors name ``field``)."""
    b = bha.at(None, inclination)
    an = _Analyser(b, rpm, margin, tricone, convention, modes)
    out: list[CriticalSpeeds] = []
    for w in weights_on_bit:
        wob = b.check_weight_on_bit(float(w), field)
        out.append(an.at(wob, out[-1] if out else None))
    return out
