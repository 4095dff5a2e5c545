r"""Drill-string description: sections from top to bottom, validated at the edge.

A :class:`DrillString` is a frozen tuple of :class:`Section` objects with SI fields plus
the global settings (element count, gravity, drilling-fluid density, lateral boundary
conditions).  :func:`string_from_table` turns a TOML ``[string]`` table into one,
raising a one-line :class:`~drillwhirl.errors.InputError` that names the offending field;
:func:`string_to_table` is its inverse; :func:`load_string` reads a preset name or a
TOML path and looks only at the ``[string]`` table.

TOML layout (every number SI, the unit is in the key name)::

    [string]
    elements = 20              # total elements, distributed over sections by length
    gravity_m_s2 = 9.81
    fluid_density_kg_m3 = 0.0  # 0 = no buoyancy (the paper)
    top = "pinned"             # pinned | clamped | free
    bottom = "pinned"

    [[string.sections]]        # first = top
    name = "drill pipe"
    length_m = 150.0
    outer_diameter_m = 0.2286
    inner_diameter_m = 0.0762
    density_kg_m3 = 8050.0
    youngs_modulus_pa = 210e9
    shear_modulus_pa = 77e9
    # elements = 10            # optional: give it for every section or for none
"""
from __future__ import annotations

import difflib
import math
import tomllib
from dataclasses import dataclass, fields, replace
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import InputError

__all__ = [
    "BOUNDARY_CONDITIONS",
    "DEFAULT_ELEMENTS",
    "Section",
    "DrillString",
    "string_from_table",
    "string_to_table",
    "load_string",
    "read_case_table",
    "preset_names",
    "with_elements",
]

#: Lateral boundary conditions: pinned (w = 0), clamped (w = 0, θ = 0), free (none).
BOUNDARY_CONDITIONS = ("pinned", "clamped", "free")
#: Total number of elements when none is given (the paper's 20).
DEFAULT_ELEMENTS = 20

_SECTION_NUMBERS = {
    # key: (strictly positive?, unit)
    "length_m": (True, "m"),
    "outer_diameter_m": (True, "m"),
    "inner_diameter_m": (False, "m"),
    "density_kg_m3": (True, "kg/m^3"),
    "youngs_modulus_pa": (True, "Pa"),
    "shear_modulus_pa": (True, "Pa"),
}
_SECTION_KEYS = ("name", *_SECTION_NUMBERS, "elements")
_STRING_KEYS = ("sections", "elements", "gravity_m_s2", "fluid_density_kg_m3", "top", "bottom")


# --------------------------------------------------------------------------- checks
def _check_keys(table: dict, allowed: tuple[str, ...], where: str) -> None:
    for key in table:
        if key not in allowed:
            close = difflib.get_close_matches(str(key), allowed, n=1)
            hint = f"did you mean {close[0]!r}? " if close else ""
            raise InputError(f"{where}.{key}", table[key],
                             f"unknown key; {hint}allowed keys: {', '.join(allowed)}")


def _number(value: Any, field_: str, unit: str, *, positive: bool = True,
            minimum: float | None = None) -> float:
    bound = "> 0" if positive else ">= 0"
    if minimum is not None:
        bound = f">= {minimum:g}"
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, float, np.number)):
        raise InputError(field_, value, f"a finite number {bound} {unit}")
    v = float(value)
    if not math.isfinite(v):
        raise InputError(field_, value, f"a finite number {bound} {unit}")
    if minimum is not None:
        if v < minimum:
            raise InputError(field_, value, f"a finite number {bound} {unit}")
    elif (positive and not v > 0.0) or (not positive and v < 0.0):
        raise InputError(field_, value, f"a finite number {bound} {unit}")
    return v


def _integer(value: Any, field_: str, minimum: int = 1) -> int:
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)) \
            or value < minimum:
        raise InputError(field_, value, f"an integer >= {minimum}")
    return int(value)


def _boundary(value: Any, field_: str) -> str:
    if value not in BOUNDARY_CONDITIONS:
        close = difflib.get_close_matches(str(value), BOUNDARY_CONDITIONS, n=1)
        hint = f"did you mean {close[0]!r}? " if close else ""
        raise InputError(field_, value, f"{hint}one of {', '.join(BOUNDARY_CONDITIONS)}")
    return str(value)


def _check_section_values(values: dict, where: str) -> dict:
    """Validate raw section values; return them converted (floats, int or None)."""
    out: dict[str, Any] = {}
    name = values.get("name")
    if not isinstance(name, str) or not name.strip():
        raise InputError(f"{where}.name", name, "a non-empty string")
    out["name"] = name
    for key, (positive, unit) in _SECTION_NUMBERS.items():
        if key not in values:
            raise InputError(f"{where}.{key}", None, f"required: a finite number "
                                                     f"{'> 0' if positive else '>= 0'} {unit}")
        out[key] = _number(values[key], f"{where}.{key}", unit, positive=positive)
    if not out["inner_diameter_m"] < out["outer_diameter_m"]:
        raise InputError(f"{where}.inner_diameter_m", values["inner_diameter_m"],
                         f"0 <= inner diameter < outer diameter = {out['outer_diameter_m']:g} m")
    el = values.get("elements")
    out["elements"] = None if el is None else _integer(el, f"{where}.elements")
    return out


# --------------------------------------------------------------------------- data
@dataclass(frozen=True)
class Section:
    r"""One uniform tubular section of the string (SI units).

    Attributes
    ----------
    name : str
        Label, e.g. ``"drill pipe"``.
    length_m : float
        Length :math:`L` (m), > 0.
    outer_diameter_m, inner_diameter_m : float
        :math:`d_o > d_i \ge 0` (m).
    density_kg_m3 : float
        Steel (material) density :math:`\rho_s` (kg/m³).
    youngs_modulus_pa, shear_modulus_pa : float
        :math:`E`, :math:`G` (Pa).  :math:`G` is not used by the bending model; it is
        carried for the torsional stiffness :math:`GJ` of the lumped reduction.
    elements : int or None
        Elements in this section; ``None`` = share of the string total by length.
    """

    name: str
    length_m: float
    outer_diameter_m: float
    inner_diameter_m: float
    density_kg_m3: float
    youngs_modulus_pa: float
    shear_modulus_pa: float
    elements: int | None = None

    def __post_init__(self) -> None:
        vals = _check_section_values({f.name: getattr(self, f.name) for f in fields(self)},
                                     f"Section({self.name!r})")
        for key, v in vals.items():
            object.__setattr__(self, key, v)

    @property
    def area_m2(self) -> float:
        r""":math:`A = \pi (d_o^2 - d_i^2)/4` (m²)."""
        return math.pi / 4.0 * (self.outer_diameter_m**2 - self.inner_diameter_m**2)

    @property
    def second_moment_m4(self) -> float:
        r""":math:`I = \pi (d_o^4 - d_i^4)/64` (m⁴)."""
        return math.pi / 64.0 * (self.outer_diameter_m**4 - self.inner_diameter_m**4)

    @property
    def polar_moment_m4(self) -> float:
        r""":math:`J = 2I` (m⁴)."""
        return 2.0 * self.second_moment_m4

    @property
    def bending_stiffness_n_m2(self) -> float:
        """:math:`EI` (N m²)."""
        return self.youngs_modulus_pa * self.second_moment_m4

    @property
    def torsional_stiffness_n_m2(self) -> float:
        """:math:`GJ` (N m²)."""
        return self.shear_modulus_pa * self.polar_moment_m4

    @property
    def mass_per_length_kg_m(self) -> float:
        r""":math:`\rho_s A` (kg/m)."""
        return self.density_kg_m3 * self.area_m2


@dataclass(frozen=True)
class DrillString:
    """A drill string: sections from top to bottom plus global settings (SI).

    Attributes
    ----------
    sections : tuple of Section
        Top first.  At least one.
    elements : int or None
        Total number of elements.  ``None``: the sum of the per-section counts when
        every section has one, else :data:`DEFAULT_ELEMENTS` (20, as in the paper).
    gravity_m_s2 : float
        :math:`g` (m/s²), >= 0 (0 gives a uniform axial force equal to the hook load).
    fluid_density_kg_m3 : float
        Drilling-fluid density :math:`\\rho_f` (kg/m³), 0 = no buoyancy (the paper).
        Must be below every section density.
    top, bottom : str
        Lateral boundary condition, one of :data:`BOUNDARY_CONDITIONS`.
    """

    sections: tuple[Section, ...]
    elements: int | None = None
    gravity_m_s2: float = 9.81
    fluid_density_kg_m3: float = 0.0
    top: str = "pinned"
    bottom: str = "pinned"

    def __post_init__(self) -> None:
        where = "DrillString"
        secs = tuple(self.sections)
        if not secs or not all(isinstance(s, Section) for s in secs):
            raise InputError(f"{where}.sections", self.sections, "a non-empty sequence of Section")
        object.__setattr__(self, "sections", secs)
        _check_string_settings(self, where)

    # derived ---------------------------------------------------------------
    @property
    def length_m(self) -> float:
        """Total length (m)."""
        return float(sum(s.length_m for s in self.sections))

    @property
    def section_tops_m(self) -> tuple[float, ...]:
        """Depth of the top of each section (m), measured down from the top."""
        out, z = [], 0.0
        for s in self.sections:
            out.append(z)
            z += s.length_m
        return tuple(out)

    @property
    def element_counts(self) -> tuple[int, ...]:
        """Elements per section (before any extra nodes are inserted).

        Per-section counts when every section has one; otherwise the total
        (``elements`` or 20) shared out in proportion to length by largest remainders
        (Hamilton's method; quota :math:`q_k = n L_k / L`, at least one element per
        section, ties to the upper section).  Two equal 150 m sections, 20 elements:
        10 + 10; 100 m over 200 m: 7 + 13.
        """
        given = [s.elements for s in self.sections]
        if all(g is not None for g in given):
            return tuple(int(g) for g in given)  # type: ignore[arg-type]
        total = DEFAULT_ELEMENTS if self.elements is None else self.elements
        lengths = [sec.length_m for sec in self.sections]
        quota = [total * x / sum(lengths) for x in lengths]
        counts = [max(1, math.floor(q)) for q in quota]
        idx = range(len(counts))
        while sum(counts) < total:
            k = max(idx, key=lambda i: (quota[i] - counts[i], -i))
            counts[k] += 1
        while sum(counts) > total:  # only after the one-per-section minimum
            k = max((i for i in idx if counts[i] > 1), key=lambda i: (counts[i] - quota[i], i))
            counts[k] -= 1
        return tuple(counts)

    @property
    def n_elements(self) -> int:
        """Total number of elements (before extra nodes)."""
        return int(sum(self.element_counts))


def _check_string_settings(s: Any, where: str) -> None:
    """Validate the global settings of a DrillString-like object (attributes)."""
    secs = s.sections
    names = [x.name for x in secs]
    for i, n in enumerate(names):
        if n in names[:i]:
            raise InputError(f"{where}.sections[{i}].name", n, "a name not used by another section")
    given = [x.elements for x in secs]
    n_given = sum(g is not None for g in given)
    if 0 < n_given < len(secs):
        i = given.index(None)
        raise InputError(f"{where}.sections[{i}].elements", None,
                         "give elements for every section or for none")
    if s.elements is not None:
        n_el = _integer(s.elements, f"{where}.elements", minimum=len(secs))
        if isinstance(s, DrillString):
            object.__setattr__(s, "elements", n_el)
        if n_given == len(secs) and sum(given) != s.elements:
            raise InputError(f"{where}.elements", s.elements,
                             f"equal to the sum of the per-section elements ({sum(given)})")
    elif n_given == 0 and DEFAULT_ELEMENTS < len(secs):
        raise InputError(f"{where}.elements", None,
                         f"an integer >= {len(secs)} (one element per section at least)")
    g = _number(s.gravity_m_s2, f"{where}.gravity_m_s2", "m/s^2", positive=False)
    rho_min = min(x.density_kg_m3 for x in secs)
    rf = s.fluid_density_kg_m3
    rf = _number(rf, f"{where}.fluid_density_kg_m3", "kg/m^3", positive=False)
    if not rf < rho_min:
        raise InputError(f"{where}.fluid_density_kg_m3", s.fluid_density_kg_m3,
                         f"0 <= fluid density < lightest section density = {rho_min:g} kg/m^3")
    top = _boundary(s.top, f"{where}.top")
    bottom = _boundary(s.bottom, f"{where}.bottom")
    if isinstance(s, DrillString):
        object.__setattr__(s, "gravity_m_s2", g)
        object.__setattr__(s, "fluid_density_kg_m3", rf)
        object.__setattr__(s, "top", top)
        object.__setattr__(s, "bottom", bottom)


def with_elements(string: DrillString, elements: int, field_: str = "elements") -> DrillString:
    """Copy of ``string`` with ``elements`` in all, shared by length (per-section counts dropped)."""
    n = _integer(elements, field_, minimum=len(string.sections))
    secs = tuple(replace(s, elements=None) for s in string.sections)
    return replace(string, sections=secs, elements=n)


# --------------------------------------------------------------------------- TOML
def string_from_table(table: dict, where: str = "string") -> DrillString:
    """Build a :class:`DrillString` from a TOML ``[string]`` table.

    Parameters
    ----------
    table : dict
        The parsed ``[string]`` table (see the module docstring for its keys).
    where : str
        Dotted prefix for error messages (``"string"``).

    Raises
    ------
    InputError
        On an unknown or misspelt key (with a "did you mean" suggestion), a missing
        required key, a non-finite or out-of-range number, ``inner >= outer`` diameter,
        a non-integer or < 1 element count, or an unknown boundary condition.  The
        message names the field (``string.sections[1].inner_diameter_m``), its value and
        the allowed range with units.
    """
    if not isinstance(table, dict):
        raise InputError(where, table, "a table with keys " + ", ".join(_STRING_KEYS))
    _check_keys(table, _STRING_KEYS, where)
    raw = table.get("sections")
    if not isinstance(raw, list) or not raw:
        raise InputError(f"{where}.sections", raw,
                         "a non-empty array of tables [[string.sections]], top first")
    sections = []
    for i, st in enumerate(raw):
        w = f"{where}.sections[{i}]"
        if not isinstance(st, dict):
            raise InputError(w, st, "a table with keys " + ", ".join(_SECTION_KEYS))
        _check_keys(st, _SECTION_KEYS, w)
        sections.append(Section(**_check_section_values(st, w)))

    class _Raw:  # validate settings with TOML paths before building the dataclass
        pass

    r = _Raw()
    r.sections = sections
    r.elements = table.get("elements")
    r.gravity_m_s2 = table.get("gravity_m_s2", 9.81)
    r.fluid_density_kg_m3 = table.get("fluid_density_kg_m3", 0.0)
    r.top = table.get("top", "pinned")
    r.bottom = table.get("bottom", "pinned")
    _check_string_settings(r, where)
    return DrillString(
        sections=tuple(sections),
        elements=r.elements,
        gravity_m_s2=float(r.gravity_m_s2),
        fluid_density_kg_m3=float(r.fluid_density_kg_m3),
        top=r.top,
        bottom=r.bottom,
    )


def string_to_table(string: DrillString) -> dict:
    """Inverse of :func:`string_from_table` (``None`` fields are left out)."""
    secs = []
    for s in string.sections:
        d = {k: getattr(s, k) for k in _SECTION_KEYS}
        if d["elements"] is None:
            del d["elements"]
        secs.append(d)
    out: dict[str, Any] = {}
    if string.elements is not None:
        out["elements"] = string.elements
    out.update(
        gravity_m_s2=string.gravity_m_s2,
        fluid_density_kg_m3=string.fluid_density_kg_m3,
        top=string.top,
        bottom=string.bottom,
        sections=secs,
    )
    return out


def _preset_dir() -> Path:
    return Path(str(resources.files("drillwhirl.case").joinpath("presets")))


def preset_names() -> list[str]:
    """Names of the case presets shipped in ``drillwhirl/case/presets``."""
    d = _preset_dir()
    return sorted(p.stem for p in d.glob("*.toml")) if d.is_dir() else []


def read_case_table(name_or_path: str | Path, field_: str = "case") -> tuple[dict, Path]:
    """Read a whole case TOML file given a preset name or a path.

    Returns the parsed document and the resolved path.  Raises :class:`InputError`
    naming ``field_`` if neither a file nor a preset of that name exists, or the TOML
    does not parse.
    """
    p = Path(name_or_path)
    if not p.is_file():
        cand = _preset_dir() / f"{name_or_path}.toml"
        if cand.is_file():
            p = cand
        else:
            names = preset_names()
            close = difflib.get_close_matches(str(name_or_path), names, n=1)
            hint = f"did you mean {close[0]!r}? " if close else ""
            raise InputError(field_, str(name_or_path),
                             f"{hint}a preset name ({', '.join(names) or 'none installed'}) "
                             f"or a path to a TOML file")
    try:
        with open(p, "rb") as fh:
            doc = tomllib.load(fh)
    except tomllib.TOMLDecodeError as exc:
        raise InputError(field_, str(p), f"valid TOML ({' '.join(str(exc).split())})") from None
    except OSError as exc:
        raise InputError(field_, str(p), f"a readable file ({exc.strerror})") from None
    return doc, p


def load_string(name_or_path: str | Path) -> DrillString:
    """Read the ``[string]`` table of a preset (by name) or of a TOML file (by path).

    Other top-level tables (``[stabilisers]``, ``[contact]``, ``[sweep]``, ...) belong
    to other modules and are ignored here.
    """
    doc, p = read_case_table(name_or_path)
    if "string" not in doc:
        raise InputError("string", None, f"a [string] table in {p}")
    return string_from_table(doc["string"], "string")
