r"""The finite-element string reduced to an N-stabiliser disc chain at one hook load.

:func:`reduce_string` meshes the string with the stabiliser depths as exact nodes
(``extra_nodes_m``), assembles :math:`K = K_e + K_g(H)` and :math:`M` there
(:func:`drillwhirl.beam.assemble`) and builds, per stabiliser :math:`i`:

* lateral mass :math:`M_i + m_i = \int_{\text{trib}_i} \rho_s A\,\mathrm{d}z + M_{s,i}`
  (kg): the string's steel over the lateral tributary interval
  (:mod:`~drillwhirl.reduce.stations`) plus the stabiliser's own mass.  The eccentric
  mass :math:`m_i` is *part of* that mass (an off-axis part of the string, not an added
  body), so :func:`chain_from_reduction` sets :math:`M_i = (\text{lumped}) - m_i` and the
  natural frequencies do not depend on the choice of :math:`m_i`;
* the lateral stiffness matrix (N/m), condensed or nearest-neighbour
  (:mod:`~drillwhirl.reduce.condense`);
* the torsional chain :math:`K_t` (N m/rad) and polar inertia :math:`J_i` (kg m²)
  (:mod:`~drillwhirl.reduce.torsion`);
* the disc radius :math:`R_i` = outer radius of the string at the stabiliser (m).

It also returns the FE frequencies at the same hook load on the same mesh and the FE
minimum hook load, and refuses a buckled hook load
(:func:`~drillwhirl.reduce.checks.check_not_buckled`).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Iterable

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..beam.analysis import build_parts, min_hook_load, natural_frequencies
from ..beam.assembly import assemble, check_geometric
from ..beam.axial import axial_force, neutral_point, string_weight
from ..beam.string import DrillString
from ..errors import InputError
from ..model.chain import ContactLaw, DiscChain
from .checks import chain_frequencies_hz, check_not_buckled
from .condense import FORMS, condensed_stiffness, nearest_neighbour_stiffness
from .lumping import mass_between, outer_radius_at
from .stations import DEFAULT_COUNT, check_depths, default_depths, lateral_edges, torsional_edges
from .torsion import polar_inertias, torsional_segments, torsional_stiffness
from .unbalance import check_inside

__all__ = ["StringReduction", "reduce_string", "chain_from_reduction"]


@dataclass(frozen=True, eq=False)
class StringReduction:
    """An N-stabiliser reduction of a string at one hook load (SI units).

    Attributes
    ----------
    hook_load_n, min_hook_load_n : float
        Hook load :math:`H` and the FE minimum hook load (same mesh) (N).
    form, geometric : str
        Lateral stiffness form (``condensed`` / ``nearest-neighbour``) and FE geometric
        stiffness (``exact`` / ``averaged``).
    depths_m : ndarray (N,)
        Stabiliser depths (m), top first; exact FE nodes.
    depths_rule : str
        ``"equally spaced"`` (default :math:`z_i = iL/(N+1)`) or ``"given"``.
    lateral_edges_m, torsional_edges_m : ndarray (N+1,)
        Tributary interval edges (m).
    string_mass_kg, stabiliser_mass_kg, lateral_mass_kg : ndarray (N,)
        :math:`\\int \\rho_s A`, the stabiliser masses and their sum (kg).
    stiffness_n_per_m : ndarray (N, N)
        Lateral stiffness (N/m), symmetric positive definite.
    torsional_segments_n_m_per_rad : ndarray (N,)
        Shaft springs drive→1, 1→2, ..., (N-1)→N (N m/rad).
    torsional_stiffness_n_m_per_rad : ndarray (N, N)
    polar_inertia_kg_m2 : ndarray (N,)
        String plus stabiliser polar inertia (kg m²).
    outer_radius_m : ndarray (N,)
        String outer radius at each stabiliser (m).
    axial_force_n : ndarray (N,)
        Axial force at each stabiliser (N, tension positive).
    lumped_hz, fe_hz, torsional_hz : ndarray
        Lateral frequencies of the chain (N), of the FE string (first ``len(fe_hz)``),
        torsional frequencies of the chain without eccentric masses (Hz, signed).
    n_elements : int
        FE elements after the stabiliser nodes were inserted.
    string_weight_n, neutral_point_m : float
        Weight and neutral point (NaN when the whole string is in tension).
    spans : dict
        Nearest-neighbour span data (see
        :func:`~drillwhirl.reduce.condense.nearest_neighbour_stiffness`), for both forms.
    """

    hook_load_n: float
    min_hook_load_n: float
    form: str
    geometric: str
    depths_m: NDArray[np.float64]
    depths_rule: str
    lateral_edges_m: NDArray[np.float64]
    torsional_edges_m: NDArray[np.float64]
    string_mass_kg: NDArray[np.float64]
    stabiliser_mass_kg: NDArray[np.float64]
    lateral_mass_kg: NDArray[np.float64]
    stiffness_n_per_m: NDArray[np.float64]
    torsional_segments_n_m_per_rad: NDArray[np.float64]
    torsional_stiffness_n_m_per_rad: NDArray[np.float64]
    polar_inertia_kg_m2: NDArray[np.float64]
    outer_radius_m: NDArray[np.float64]
    axial_force_n: NDArray[np.float64]
    lumped_hz: NDArray[np.float64]
    fe_hz: NDArray[np.float64]
    torsional_hz: NDArray[np.float64]
    n_elements: int
    string_weight_n: float
    neutral_point_m: float
    spans: dict = field(default_factory=dict)

    @property
    def n(self) -> int:
        return int(self.depths_m.size)

    def as_dict(self) -> dict:
        """JSON-able summary (lists of floats; NaN becomes None)."""
        def conv(v):
            if isinstance(v, np.ndarray):
                return [conv(x) for x in v.tolist()] if v.ndim else conv(float(v))
            if isinstance(v, list):
                return [conv(x) for x in v]
            if isinstance(v, (float, np.floating)):
                return None if not math.isfinite(float(v)) else float(v)
            if isinstance(v, dict):
                return {k: conv(x) for k, x in v.items()}
            return v

        out = {k: conv(getattr(self, k)) for k in self.__dataclass_fields__ if k != "spans"}
        out["spans"] = conv(self.spans)
        return out


def _per_station(v: ArrayLike, n: int, field_: str) -> NDArray[np.float64]:
    a = np.broadcast_to(np.asarray(v, dtype=float), (n,)).copy() if np.ndim(v) == 0 else \
        np.asarray(v, dtype=float)
    if a.shape != (n,):
        raise InputError(field_, np.asarray(v).tolist(), f"a number or a list of {n} numbers (one per stabiliser)")
    if not np.all(np.isfinite(a)) or np.any(a < 0):
        raise InputError(field_, a.tolist(), "finite numbers >= 0")
    return a


def reduce_string(
    string: DrillString,
    hook_load_n: float,
    *,
    depths_m: Iterable[float] | None = None,
    count: int = DEFAULT_COUNT,
    form: str = "condensed",
    geometric: str = "exact",
    stabiliser_mass_kg: ArrayLike = 0.0,
    stabiliser_polar_inertia_kg_m2: ArrayLike = 0.0,
    fe_modes: int | None = None,
    check: bool = True,
    field_: str = "hook_load_n",
) -> StringReduction:
    r"""Reduce ``string`` at hook load ``hook_load_n`` (N) onto stabilisers.

    Parameters
    ----------
    string : DrillString
    hook_load_n : float
        Hook load :math:`H` (N).
    depths_m : iterable of float, optional
        Stabiliser depths (m), strictly inside and increasing.  Default: ``count``
        equally spaced interior stations :math:`z_i = iL/(N+1)`.
    count : int
        Number of stabilisers when ``depths_m`` is not given (default 5).
    form : {"condensed", "nearest-neighbour"}
        Lateral stiffness (see :mod:`~drillwhirl.reduce.condense`).
    geometric : {"exact", "averaged"}
        FE geometric stiffness (see :mod:`drillwhirl.beam.elements`).
    stabiliser_mass_kg, stabiliser_polar_inertia_kg_m2 : float or array (N,)
        Added stabiliser mass (kg) and polar inertia (kg m²).
    fe_modes : int, optional
        FE frequencies to compute (default ``max(N, 5)``, at most the free DOFs).
    check : bool
        Raise :class:`InputError` if the string is buckled (default True).
    field_ : str
        Field named in the buckling error (``hook_load_n`` or ``--hook-load``).

    Returns
    -------
    StringReduction
    """
    if form not in FORMS:
        raise InputError("stabilisers.form", form, f"one of {', '.join(repr(f) for f in FORMS)}")
    check_geometric(geometric, "stabilisers.geometric")
    h = float(hook_load_n)
    if not math.isfinite(h):
        raise InputError(field_, hook_load_n, "a finite hook load in N")
    if depths_m is None:
        z = default_depths(string, count)
        rule = "equally spaced"
    else:
        z = check_depths(string, depths_m)
        rule = "given"
    n = z.size
    ms = _per_station(stabiliser_mass_kg, n, "stabilisers.mass_kg")
    js = _per_station(stabiliser_polar_inertia_kg_m2, n, "stabilisers.polar_inertia_kg_m2")
    parts = build_parts(string, geometric=geometric, extra_nodes_m=z)
    asm = assemble(string, h, parts=parts)
    hmin = min_hook_load(parts=parts)
    if form == "condensed":
        K = condensed_stiffness(asm, z)
        _, spans = nearest_neighbour_stiffness(string, h, z)
    else:
        K, spans = nearest_neighbour_stiffness(string, h, z)
    if check:
        check_not_buckled(K, h, hmin, field_, form)
    le = lateral_edges(string, z)
    te = torsional_edges(string, z)
    m_string = mass_between(string, le[:-1], le[1:])
    m_lat = m_string + ms
    Kt = torsional_stiffness(string, z)
    J = polar_inertias(string, z, js)
    nfree = asm.K.shape[0]
    nfe = min(max(n, 5) if fe_modes is None else int(fe_modes), nfree)
    fe = natural_frequencies(None, h, nfe, parts=parts).frequency_hz
    npnt = neutral_point(string, h)
    return StringReduction(
        hook_load_n=h, min_hook_load_n=float(hmin), form=form, geometric=geometric, depths_m=z, depths_rule=rule,
        lateral_edges_m=le, torsional_edges_m=te, string_mass_kg=m_string, stabiliser_mass_kg=ms,
        lateral_mass_kg=m_lat, stiffness_n_per_m=K, torsional_segments_n_m_per_rad=torsional_segments(string, z),
        torsional_stiffness_n_m_per_rad=Kt, polar_inertia_kg_m2=J, outer_radius_m=outer_radius_at(string, z),
        axial_force_n=np.asarray(axial_force(string, h, z), dtype=float),
        lumped_hz=chain_frequencies_hz(K, m_lat), fe_hz=np.asarray(fe, dtype=float),
        torsional_hz=chain_frequencies_hz(Kt, J), n_elements=int(parts.mesh.n_elements),
        string_weight_n=string_weight(string), neutral_point_m=float("nan") if npnt is None else float(npnt),
        spans=spans)


def chain_from_reduction(
    red: StringReduction,
    *,
    eccentric_mass_kg: ArrayLike,
    eccentricity_m: ArrayLike,
    phase_rad: ArrayLike = 0.0,
    clearance_m: ArrayLike = 0.01,
    radius_m: ArrayLike | None = None,
    lateral_damping_n_s_per_m: ArrayLike = 0.1,
    torsional_damping_n_m_s_per_rad: ArrayLike = 0.08,
    contact: ContactLaw | None = None,
    names: tuple[str, ...] | None = None,
) -> DiscChain:
    r"""The :class:`~drillwhirl.model.chain.DiscChain` of a reduction.

    The eccentric mass is part of the string's steel: :math:`M_i = M_{\text{lumped},i} - m_i`,
    so the lateral mass :math:`M_i + m_i` is the lumped mass, and
    :math:`J_i = J_{\text{lumped},i} - m_i e_i^2`, so the spinning inertia
    :math:`J_i + m_i e_i^2` is the steel's polar inertia.  Scalars broadcast to every
    stabiliser.  Defaults: Table 3 damping (c = 0.1 N s/m, c_t = 0.08 N m s/rad) and
    clearance δ = 0.01 m; ``radius_m`` defaults to the string's outer radius.

    Raises
    ------
    InputError
        If an eccentric mass is not below its stabiliser's lumped mass, or its ``m e²``
        not below the lumped polar inertia.

    Warns (:class:`~drillwhirl.errors.DrillwhirlWarning`) when an eccentric mass sits
    outside its stabiliser (e > R).
    """
    n = red.n
    m = _per_station(eccentric_mass_kg, n, "stabilisers.eccentric_mass_kg")
    e = _per_station(eccentricity_m, n, "stabilisers.eccentricity_m")
    ph = np.broadcast_to(np.asarray(phase_rad, dtype=float), (n,)).copy()
    d = _per_station(clearance_m, n, "stabilisers.clearance_m")
    R = red.outer_radius_m.copy() if radius_m is None else _per_station(radius_m, n, "stabilisers.radius_m")
    c = _per_station(lateral_damping_n_s_per_m, n, "whirl.lateral_damping_n_s_per_m")
    ct = _per_station(torsional_damping_n_m_s_per_rad, n, "whirl.torsional_damping_n_m_s_per_rad")
    for i in range(n):
        if not m[i] < red.lateral_mass_kg[i]:
            raise InputError(f"stabilisers.eccentric_mass_kg[{i}]", float(m[i]),
                             f"< the lumped mass of stabiliser {i + 1} ({red.lateral_mass_kg[i]:.6g} kg): the "
                             f"eccentric mass is part of the string's mass")
        if not m[i] * e[i] ** 2 < red.polar_inertia_kg_m2[i]:
            raise InputError(f"stabilisers.eccentricity_m[{i}]", float(e[i]),
                             f"m e^2 below the polar inertia {red.polar_inertia_kg_m2[i]:.6g} kg m^2 of stabiliser "
                             f"{i + 1}: the eccentric mass is part of the string's steel")
        if not d[i] > 0:
            raise InputError(f"stabilisers.clearance_m[{i}]", float(d[i]), "a clearance > 0 m")
        if not R[i] > 0:
            raise InputError(f"stabilisers.radius_m[{i}]", float(R[i]), "a radius > 0 m")
    check_inside(e, R)
    if names is None:
        names = tuple(f"stab {i + 1} ({z:g} m)" for i, z in enumerate(red.depths_m))
    return DiscChain(
        mass=red.lateral_mass_kg - m, eccentric_mass=m, eccentricity=e, phase=ph,
        polar_inertia=red.polar_inertia_kg_m2 - m * e**2, lateral_damping=c, torsional_damping=ct, radius=R,
        clearance=d, lateral_stiffness=red.stiffness_n_per_m.copy(),
        torsional_stiffness=red.torsional_stiffness_n_m_per_rad.copy(),
        contact=contact if contact is not None else ContactLaw(), names=tuple(names))

