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

import math
from dataclasses import dataclass, replace

from ..errors import InputError
from ..schema import Validated, check_keys, option

__all__ = [
    "BOUNDARY_CONDITIONS",
    "DEFAULT_ELEMENTS",
    "Section",
    "DrillString",
    "string_from_table",
    "string_to_table",
    "with_elements",
]

#: Lateral boundary conditions: pinned (w = 0), clamped (w = 0, θ = 0), free (none).
BOUNDARY_CONDITIONS = ("pinned", "clamped", "free")
#: Total number of elements when none is given (the paper's 20).
DEFAULT_ELEMENTS = 20


# --------------------------------------------------------------------------- data
@dataclass(frozen=True)
class Section(Validated):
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

    name: str = option("str", doc="section label")
    length_m: float = option("float", "m", "section length", lo=0, lo_open=True)
    outer_diameter_m: float = option("float", "m", "outer diameter", lo=0, lo_open=True)
    inner_diameter_m: float = option("float", "m", "inner diameter (< outer)", lo=0)
    density_kg_m3: float = option("float", "kg/m^3", "steel density", lo=0, lo_open=True)
    youngs_modulus_pa: float = option("float", "Pa", "Young's modulus E", lo=0, lo_open=True)
    shear_modulus_pa: float = option("float", "Pa", "shear modulus G (torsion of the reduction)", lo=0,
                                     lo_open=True)
    elements: int | None = option("int", "1", "elements in this section (default: share of the total)",
                                  default=None, lo=1)

    def _api_where(self) -> str:
        return f"Section({self.name!r})"

    def _check(self, where: str) -> None:
        if not self.name.strip():
            raise InputError(f"{where}.name", self.name, "a non-empty string")
        if not self.inner_diameter_m < self.outer_diameter_m:
            raise InputError(f"{where}.inner_diameter_m", self.inner_diameter_m,
                             f"0 <= inner diameter < outer diameter = {self.outer_diameter_m:g} m")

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
class DrillString(Validated):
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

    TABLE = "string"

    sections: tuple[Section, ...]
    elements: int | None = option("int", "1", "total number of elements, shared by length (>= number of "
                                  "sections)", default=None)
    gravity_m_s2: float = option("float", "m/s^2", "gravitational acceleration g", default=9.81, lo=0)
    fluid_density_kg_m3: float = option("float", "kg/m^3", "drilling-fluid density (0: no buoyancy)",
                                        default=0.0, lo=0)
    top: str = option("choice", doc="lateral boundary condition at the top", default="pinned",
                      choices=BOUNDARY_CONDITIONS)
    bottom: str = option("choice", doc="lateral boundary condition at the bottom", default="pinned",
                         choices=BOUNDARY_CONDITIONS)

    def _api_where(self) -> str:
        return "DrillString"

    def _check(self, where: str) -> None:
        secs = tuple(self.sections) if isinstance(self.sections, (list, tuple)) else ()
        if not secs or not all(isinstance(s, Section) for s in secs):
            raise InputError(f"{where}.sections", self.sections, "a non-empty sequence of Section")
        object.__setattr__(self, "sections", secs)
        names = [x.name for x in secs]
        for i, n in enumerate(names):
            if n in names[:i]:
                raise InputError(f"{where}.sections[{i}].name", n, "a name not used by another section")
        given = [x.elements for x in secs]
        n_given = sum(g is not None for g in given)
        if 0 < n_given < len(secs):
            i = given.index(None)
            raise InputError(f"{where}.sections[{i}].elements", None, "give elements for every section or for none")
        if self.elements is not None:
            if self.elements < len(secs):
                raise InputError(f"{where}.elements", self.elements, f"an integer >= {len(secs)}")
            if n_given == len(secs) and sum(given) != self.elements:
                raise InputError(f"{where}.elements", self.elements,
                                 f"equal to the sum of the per-section elements ({sum(given)})")
        elif n_given == 0 and DEFAULT_ELEMENTS < len(secs):
            raise InputError(f"{where}.elements", None, f"an integer >= {len(secs)} (one element per section at least)")
        rho_min = min(x.density_kg_m3 for x in secs)
        if not self.fluid_density_kg_m3 < rho_min:
            raise InputError(f"{where}.fluid_density_kg_m3", self.fluid_density_kg_m3,
                             f"0 <= fluid density < lightest section density = {rho_min:g} kg/m^3")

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


def with_elements(string: DrillString, elements: int, field_: str = "elements") -> DrillString:
    """Copy of ``string`` with ``elements`` in all, shared by length (per-section counts dropped)."""
    if isinstance(elements, bool) or not isinstance(elements, int) or elements < len(string.sections):
        raise InputError(field_, elements, f"an integer >= {len(string.sections)}")
    n = int(elements)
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
        raise InputError(where, table, "a table with keys " + ", ".join(("sections",) + DrillString.file_keys()))
    check_keys(table, ("sections",) + DrillString.file_keys(), where)
    raw = table.get("sections")
    if not isinstance(raw, list) or not raw:
        raise InputError(f"{where}.sections", raw, "a non-empty array of tables [[string.sections]], top first")
    sections = []
    for i, st in enumerate(raw):
        w = f"{where}.sections[{i}]"
        if not isinstance(st, dict):
            raise InputError(w, st, "a table with keys " + ", ".join(Section.file_keys()))
        sections.append(Section.from_table(st, w))
    return DrillString.from_table({k: table[k] for k in DrillString.file_keys() if k in table}, where,
                                  sections=tuple(sections))


def string_to_table(string: DrillString) -> dict:
    """Inverse of :func:`string_from_table` (``None`` fields are left out)."""
    out = string.to_table()
    out["sections"] = [s.to_table() for s in string.sections]
    return out
