r"""Settings of a string reduction: the ``[stabilisers]`` and ``[whirl]`` tables.

Every key SI, unit in the name; per-stabiliser keys take one number for all stabilisers
or a list, top first::

    [stabilisers]
    count = 5                           # default 5; equally spaced z_i = i L/(N+1)
    # depths_m = [50.0, 100.0, 150.0, 200.0, 250.0]   # instead of count
    form = "condensed"                  # | "nearest-neighbour" (paper Eq. 19)
    geometric = "exact"                 # | "averaged" (FE geometric stiffness)
    mass_kg = 0.0                       # added stabiliser mass
    polar_inertia_kg_m2 = 0.0           # added stabiliser polar inertia
    # radius_m = 0.1143                 # default: outer radius of the string there
    clearance_m = 0.01                  # Table 3: delta
    eccentric_mass_kg = 1000.0          # not in the paper (see docs/reduce.md)
    eccentricity_m = 0.05               # Table 3: e
    phase_rad = 0.0
    # names = ["...", ...]

    [whirl]
    lateral_damping_n_s_per_m = 0.1         # Table 3: c
    torsional_damping_n_m_s_per_rad = 0.08  # Table 3: c_t
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..beam.elements import GEOMETRIC_CHOICES
from ..errors import InputError
from ..schema import Validated, option, options
from .condense import FORMS
from .stations import DEFAULT_COUNT

__all__ = ["DEFAULT_ECCENTRIC_MASS_KG", "StabiliserSettings", "WhirlSettings"]

#: Eccentric mass per stabiliser (kg) when the case gives none (see docs/reduce.md).
DEFAULT_ECCENTRIC_MASS_KG = 1000.0


def _count(v, field: str) -> int:
    if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < 1:
        raise InputError(field, v, "an integer >= 1 (number of stabilisers)")
    return int(v)


class _PerStabiliser(Validated):
    """Per-stabiliser ``floats``/``names`` options keep the form they were given in (one
    number for all, or a list) and are checked against the stabiliser count; :meth:`values`
    broadcasts them to any count (a ``--stabilisers`` override)."""

    def __post_init__(self) -> None:
        where = self._where()
        for o in options(self):
            if o.kind not in ("floats", "names"):
                object.__setattr__(self, o.name, o.convert(getattr(self, o.name), f"{where}.{o.file_key}"))
        self._check(where)

    def check(self, n: int, where: str | None = None) -> None:
        """Validate the per-stabiliser values for ``n`` stabilisers (errors name the
        element, ``clearance_m[0]``) and keep them in the form given (number or list)."""
        where = self.TABLE if where is None else where
        for o in options(self):
            if o.kind in ("floats", "names"):
                v = getattr(self, o.name)
                o.convert(v, f"{where}.{o.file_key}", n)
                object.__setattr__(self, o.name, o.convert(v, f"{where}.{o.file_key}"))

    def values(self, n: int, where: str | None = None) -> dict:
        """Every per-stabiliser option as an array (names: tuple) of length ``n``."""
        where = self.TABLE if where is None else where
        out = {}
        for o in options(self):
            v = getattr(self, o.name)
            out[o.file_key] = o.convert(v, f"{where}.{o.file_key}", n) if o.kind in ("floats", "names") else v
        return out


@dataclass(frozen=True)
class StabiliserSettings(_PerStabiliser):
    """``[stabilisers]``: where the stabilisers sit and what each one carries (SI)."""

    TABLE = "stabilisers"

    count: int | None = option("int", "1", "number of stabilisers (equally spaced, z_i = i L/(N+1))", default=None,
                               lo=1)
    depths_m: np.ndarray | None = option("floats", "m", "stabiliser depths below the top, strictly increasing",
                                         default=None, lo=0, lo_open=True)
    form: str = option("choice", doc="lateral stiffness: static condensation or the paper's nearest-neighbour Eq. 19",
                       default="condensed", choices=FORMS)
    geometric: str = option("choice", doc="FE geometric stiffness formulation", default="exact",
                            choices=GEOMETRIC_CHOICES)
    mass_kg: float | np.ndarray = option("floats", "kg", "added stabiliser mass", default=0.0, lo=0)
    polar_inertia_kg_m2: float | np.ndarray = option("floats", "kg m^2", "added stabiliser polar inertia",
                                                     default=0.0, lo=0)
    radius_m: float | np.ndarray | None = option("floats", "m", "contact radius R (default: string outer radius)",
                                                 default=None, lo=0, lo_open=True)
    clearance_m: float | np.ndarray = option("floats", "m", "radial clearance to the borehole wall", default=0.01,
                                             lo=0, lo_open=True)
    eccentric_mass_kg: float | np.ndarray = option("floats", "kg", "eccentric mass m (part of the lumped mass)",
                                                   default=DEFAULT_ECCENTRIC_MASS_KG, lo=0)
    eccentricity_m: float | np.ndarray = option("floats", "m", "radius e of the eccentric mass", default=0.05, lo=0)
    phase_rad: float | np.ndarray = option("floats", "rad", "angular position of the eccentric mass", default=0.0)
    names: tuple[str, ...] | None = option("names", doc="stabiliser names", default=None)

    def _check(self, where: str) -> None:
        if self.depths_m is not None:
            o = options(self)[1]
            if not isinstance(self.depths_m, (list, tuple, np.ndarray)):
                raise InputError(f"{where}.depths_m", self.depths_m, o.allowed())
            object.__setattr__(self, "depths_m", o.convert(self.depths_m, f"{where}.depths_m"))
        if self.depths_m is not None and self.count is not None and self.count != np.size(self.depths_m):
            raise InputError(f"{where}.count", self.count, f"{np.size(self.depths_m)}, the number of "
                             f"stabilisers.depths_m (or leave count out)")
        self.check(self.n, where)

    @property
    def n(self) -> int:
        """The number of stabilisers the table gives (depths, count, or the default 5)."""
        if self.depths_m is not None:
            return int(np.size(self.depths_m))
        return self.count if self.count is not None else DEFAULT_COUNT

    def resolved(self, stabilisers: int | None = None) -> dict:
        """The settings for the reduction: ``count``, ``depths_m`` (list or None), ``form``,
        ``geometric`` and every per-stabiliser value as an array of length ``count``
        (``radius_m`` may be None, ``names`` None or a tuple).  ``stabilisers`` overrides
        the count (``--stabilisers``)."""
        n = self.n
        if stabilisers is not None:
            k = _count(stabilisers, "--stabilisers")
            if self.depths_m is not None and k != np.size(self.depths_m):
                raise InputError("--stabilisers", stabilisers,
                                 f"{np.size(self.depths_m)} (the case gives stabilisers.depths_m); remove depths_m "
                                 f"from the case to place {k} stabilisers equally spaced")
            n = k
        out = self.values(n)
        out["count"] = int(n)
        out["depths_m"] = None if self.depths_m is None else np.asarray(self.depths_m, float).tolist()
        return out


@dataclass(frozen=True)
class WhirlSettings(_PerStabiliser):
    """``[whirl]``: damping of the reduced chain per stabiliser."""

    TABLE = "whirl"

    lateral_damping_n_s_per_m: float | np.ndarray = option("floats", "N s/m", "lateral damping c per stabiliser",
                                                           default=0.1, lo=0)
    torsional_damping_n_m_s_per_rad: float | np.ndarray = option("floats", "N m s/rad",
                                                                 "torsional damping c_t per stabiliser", default=0.08,
                                                                 lo=0)
