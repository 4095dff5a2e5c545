r"""A user's BHA, at its weight on bit and inclination, reduced to a disc chain at its
contact stations (the whirl model of an inclined hole).

1. **Statics** (:func:`drillwhirl.statics.solve_state`): the beam-column with wall contact
   at the weight on bit, in the inclined hole, with the axial-force profile
   :math:`N(z) = -\mathrm{WOB} + \cos\alpha\,W_b(z)` of the buoyed weight.
2. **Stations** (:func:`bha_stations`): the middle node of every stabiliser (which also
   stands for its blades' end nodes on the wall), plus every node above the bit that the
   statics put on the wall (at any of the operating points of a
   map, so that all cells of a map share one chain layout); nodes closer than
   :data:`MERGE_M` (1 m) to a neighbour are merged into one station (a stabiliser wins,
   else the node with the largest wall force).  Chain order: top first (disc 1 nearest the
   rotary).
3. **Lateral stiffness**: static (Guyan) condensation of the banded :math:`K_e + K_g(N)` of
   the static state (bit and top conditions applied) onto the station deflections, every
   other DOF a slave,

   .. math:: K_r = K_{mm} - K_{ms} K_{ss}^{-1} K_{sm}\quad(\mathrm{N/m}),

   the same in both lateral directions (the planar model's stiffness about the state).
   A buckled vertical assembly gives an indefinite :math:`K_r`: the wall holds it.
4. **Masses and weights** by tributary length (half-way to the neighbouring stations; the
   half-span next to a pinned or clamped end goes to that support, a free top is carried
   by the topmost station): lateral mass per length = steel + inner mud +
   :math:`C_a` × displaced mud (as in the critical-speed analysis), buoyed weight per
   length :math:`w_b` → the station's lateral force :math:`F_{x,i} = \sin\alpha\int w_b`
   toward the low side (+x).
5. **Torsion**: :math:`GJ` segments in series, the rotary holds the top of the listed
   components (:math:`k_{t}` from the top station to the drive), couplings between
   stations, the bit free (nothing below the bottom station); polar inertia of the steel
   over torsional tributary intervals (the bottom station carries down to the bit, the
   half-span under the rotary goes to the drive).
6. **Wall**: contact radius = blade OD/2 at stabilisers, body OD/2 elsewhere; clearance =
   (hole − contact diameter)/2 of the station's joint (:attr:`BhaBeam.node_gap`).

The eccentric masses and damping come from the case's ``[whirl]`` table
(:class:`~drillwhirl.bha.whirl.BhaWhirlSettings`).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

import numpy as np
from numpy.typing import NDArray

from ..beam.analysis import signed_frequency_hz
from ..beam.band_eigen import banded_lowest
from ..beam.banded import band_to_dense
from ..beam.profile import lateral_bands
from ..bha.bha import Bha
from ..bha.loads import sin_deg
from ..contact.wall import ContactLaw
from ..errors import InputError
from ..model.chain import DiscChain, chain_stiffness
from ..reduce.checks import chain_frequencies_hz
from ..reduce.condense import static_condensation
from ..statics.solve import StaticsModel, solve_state, statics_model
from ..statics.state import StaticState
from ..bha.whirl import BhaWhirlSettings

__all__ = ["MERGE_M", "BhaReduction", "bha_stations", "reduce_bha", "bha_chain", "fe_lateral_hz"]

#: Stations closer than this (m) are merged into one.
MERGE_M = 1.0


@dataclass(frozen=True, eq=False)
class BhaReduction:
    """A BHA reduced onto its stations at one operating point (SI; z above the bit).

    Arrays over stations are **top first** (the chain's order).

    Attributes
    ----------
    state : StaticState
    nodes : ndarray of int (N,)
        Mesh node of each station.
    z_m : ndarray (N,)
        Height above the bit (m).
    kind : tuple of str
        ``"stabiliser"``, ``"wall contact"`` (a body point the statics put on the wall in
        this state) or ``"body"`` (a contact of another state of a map, or a span filler).
    lateral_mass_kg, weight_n, polar_inertia_kg_m2 : ndarray (N,)
        Tributary lateral mass (steel, mud inside, C_a × displaced mud), buoyed weight and
        steel polar inertia.
    stiffness_n_per_m : ndarray (N, N)
        Condensed lateral stiffness about the static state.
    torsional_stiffness_n_m_per_rad : ndarray (N, N)
    radius_m, clearance_m : ndarray (N,)
        Contact radius and radial clearance.
    static_deflection_m, static_wall_force_n : ndarray (N,)
        Deflection (+ low side) and wall force of the statics at the stations.
    lateral_edges_m, torsional_edges_m : ndarray (N + 1,)
        Tributary edges, top first.
    names : tuple of str
    """

    state: StaticState
    nodes: NDArray[np.int64]
    z_m: NDArray[np.float64]
    kind: tuple[str, ...]
    lateral_mass_kg: NDArray[np.float64]
    weight_n: NDArray[np.float64]
    polar_inertia_kg_m2: NDArray[np.float64]
    stiffness_n_per_m: NDArray[np.float64]
    torsional_stiffness_n_m_per_rad: NDArray[np.float64]
    radius_m: NDArray[np.float64]
    clearance_m: NDArray[np.float64]
    static_deflection_m: NDArray[np.float64]
    static_wall_force_n: NDArray[np.float64]
    lateral_edges_m: NDArray[np.float64]
    torsional_edges_m: NDArray[np.float64]
    names: tuple[str, ...]

    @property
    def n(self) -> int:
        return int(self.nodes.size)

    @property
    def weight_on_bit_n(self) -> float:
        return self.state.weight_on_bit

    @property
    def inclination_deg(self) -> float:
        return self.state.inclination

    @property
    def lateral_force_n(self) -> NDArray[np.float64]:
        r""":math:`W_i \sin\alpha` toward the low side (N)."""
        return self.weight_n * sin_deg(self.state.inclination)

    @property
    def kind_on_wall(self) -> NDArray[np.bool_]:
        """Stations on the wall in this state's statics."""
        return np.isin(self.nodes, self.state.contact_nodes)

    @property
    def lumped_hz(self) -> NDArray[np.float64]:
        """Signed lateral frequencies of the chain without wall contact (Hz)."""
        return chain_frequencies_hz(self.stiffness_n_per_m, self.lateral_mass_kg)

    def as_dict(self) -> dict:
        """JSON-able summary."""
        out = {"weight_on_bit_n": self.weight_on_bit_n, "inclination_deg": self.inclination_deg,
               "kind": list(self.kind), "names": list(self.names)}
        for k in ("z_m", "lateral_mass_kg", "weight_n", "polar_inertia_kg_m2", "radius_m", "clearance_m",
                  "static_deflection_m", "static_wall_force_n", "lateral_edges_m", "torsional_edges_m",
                  "stiffness_n_per_m", "torsional_stiffness_n_m_per_rad"):
            out[k] = np.asarray(getattr(self, k), float).tolist()
        out["lateral_force_n"] = self.lateral_force_n.tolist()
        out["lumped_hz"] = self.lumped_hz.tolist()
        return out


def bha_stations(states: Sequence[StaticState], merge_m: float = MERGE_M,
                 max_spacing_m: float | None = None) -> NDArray[np.int64]:
    """Station nodes (ascending z) of the states of one mesh: stabiliser middles and wall
    contacts above the bit in any state, merged within ``merge_m``; with ``max_spacing_m``,
    every span (between stations, the bit and the top) longer than it gets equally spaced
    body stations (the nearest nodes) so that none is longer (see the module doc)."""
    beam = states[0].beam
    stab = set(beam.stabiliser_nodes.tolist())
    force = np.zeros(beam.n_nodes)
    cand = set(stab)
    for s in states:
        wall = s.wall_contact_nodes
        cand |= set(wall.tolist())
        force[wall] = np.maximum(force[wall], np.abs(s.node_force[wall]))
    # a stabiliser touches the wall over its blades: its end nodes are the stabiliser's station
    mid = {int(beam.node_joint[i]): int(i) for i in beam.stabiliser_nodes}
    for i in list(cand):
        j = int(beam.node_joint[i])
        if j in mid and i != mid[j]:
            cand.discard(i)
            cand.add(mid[j])
            force[mid[j]] = max(force[mid[j]], force[i])
    top = beam.n_nodes - 1
    cand -= set(beam.bit_nodes.tolist())
    if beam.bha.model.top != "free":
        cand.discard(top)
    z = beam.z_nodes
    groups: list[list[int]] = []
    for i in sorted(cand):
        if groups and z[i] - z[groups[-1][-1]] < merge_m:
            groups[-1].append(i)
        else:
            groups.append([i])
    out = []
    for g in groups:
        st = [i for i in g if i in stab]
        out.append(st[0] if st else max(g, key=lambda i: (force[i], -i)))
    if max_spacing_m is not None:
        out = _fill(z, out, float(max_spacing_m), set(cand))
    if not out:
        raise InputError("components", "...", "a BHA with at least one stabiliser or one wall contact (the "
                                              "stations of the whirl chain)")
    return np.asarray(out, dtype=np.int64)


def _fill(z: NDArray[np.float64], nodes: list[int], spacing: float, taken: set[int]) -> list[int]:
    """``nodes`` plus equally spaced nodes in every span longer than ``spacing``."""
    ends = [0] + list(nodes) + [z.size - 1]
    out = set(nodes)
    for a, b in zip(ends[:-1], ends[1:]):
        k = int(np.ceil((z[b] - z[a]) / spacing - 1e-9))
        for q in range(1, k):
            i = int(np.argmin(np.abs(z - (z[a] + (z[b] - z[a]) * q / k))))
            if a < i < b:
                out.add(i)
    return sorted(out)


def _edges(z: NDArray[np.float64], length: float, bottom_fixed: bool, top_fixed: bool) -> NDArray[np.float64]:
    """Tributary edges of ascending stations ``z`` (bottom first)."""
    mid = 0.5 * (z[:-1] + z[1:])
    lo = 0.5 * z[0] if bottom_fixed else 0.0
    hi = 0.5 * (z[-1] + length) if top_fixed else length
    return np.concatenate([[lo], mid, [hi]])


def _integrate(zn: NDArray[np.float64], per_length: NDArray[np.float64], a, b) -> NDArray[np.float64]:
    """:math:`\\int_a^b q` of a per-element constant ``q`` on nodes ``zn``."""
    lo = np.clip(np.asarray(a, float)[:, None], zn[:-1], zn[1:])
    hi = np.clip(np.asarray(b, float)[:, None], zn[:-1], zn[1:])
    return np.sum(np.clip(hi - lo, 0.0, None) * per_length, axis=1)


def _condensed(state: StaticState, nodes: NDArray[np.int64]) -> NDArray[np.float64]:
    bands = state.stiffness
    rows = bands.numbering[2 * nodes]
    if np.any(rows < 0):  # pragma: no cover - stations are never boundary nodes
        raise InputError("stations", nodes.tolist(), "nodes free of boundary conditions")
    return static_condensation(band_to_dense(bands.K), rows)


def reduce_bha(bha: Bha, weight_on_bit: float | None = None, inclination: float | None = None, *,
               nodes: Sequence[int] | None = None, max_spacing_m: float | None = None,
               model: StaticsModel | None = None, start: StaticState | None = None) -> BhaReduction:
    """Reduce ``bha`` at ``weight_on_bit`` (N) and ``inclination`` (deg) (default: the
    case's) onto its stations (``nodes``, default :func:`bha_stations` of this state with
    ``max_spacing_m``)."""
    b = bha.at(weight_on_bit, inclination)
    model = model or statics_model(b)
    state = solve_state(model, b.weight_on_bit, b.well.inclination, start)
    beam = state.beam
    nd = bha_stations([state], max_spacing_m=max_spacing_m) if nodes is None else \
        np.asarray(sorted(nodes), dtype=np.int64)
    zn = beam.z_nodes
    z = zn[nd]
    top_fixed = b.model.top != "free"
    le = _edges(z, float(zn[-1]), True, top_fixed)
    te = _edges(z, float(zn[-1]), False, True)
    mass = _integrate(zn, beam.lateral_mass, le[:-1], le[1:])
    weight = _integrate(zn, beam.buoyed_weight, le[:-1], le[1:])
    jp = _integrate(zn, beam.polar_inertia, te[:-1], te[1:])
    # shaft between each station and the next one above it (the rotary for the top one)
    seg = 1.0 / _integrate(zn, 1.0 / beam.gj, z, np.r_[z[1:], zn[-1]])
    K = _condensed(state, nd)
    stab = set(beam.stabiliser_nodes.tolist())
    wall = set(state.wall_contact_nodes.tolist())
    kinds, radius, names = [], [], []
    for i in nd:
        j = beam.joints[beam.node_joint[i]]
        is_stab = int(i) in stab
        kinds.append("stabiliser" if is_stab else ("wall contact" if int(i) in wall else "body"))
        radius.append(0.5 * j.spec.contact_diameter)
        names.append(f"{j.spec.label} @ {zn[i]:.1f} m" if is_stab else f"{j.kind} body @ {zn[i]:.1f} m")
    # torsion, bottom first: ground spring of the top station to the rotary, couplings below
    n = nd.size
    ground = np.zeros(n)
    ground[-1] = seg[-1]
    kt_bottom_first = chain_stiffness(ground, seg[:-1])
    rev = slice(None, None, -1)
    return BhaReduction(
        state=state, nodes=nd[rev].copy(), z_m=z[rev].copy(), kind=tuple(kinds[::-1]),
        lateral_mass_kg=mass[rev].copy(), weight_n=weight[rev].copy(), polar_inertia_kg_m2=jp[rev].copy(),
        stiffness_n_per_m=K[rev, rev].copy(), torsional_stiffness_n_m_per_rad=kt_bottom_first[rev, rev].copy(),
        radius_m=np.asarray(radius)[rev].copy(), clearance_m=beam.node_gap[nd][rev].copy(),
        static_deflection_m=state.deflection[nd][rev].copy(), static_wall_force_n=state.node_force[nd][rev].copy(),
        lateral_edges_m=le[rev].copy(), torsional_edges_m=te[rev].copy(), names=tuple(names[::-1]))


def bha_chain(red: BhaReduction, whirl: BhaWhirlSettings, contact: ContactLaw) -> DiscChain:
    """The disc chain of a reduction: masses, stiffnesses, the lateral force
    :math:`W_i\\sin\\alpha` (+x, low side), the wall per station, and the eccentric masses
    and damping of ``whirl`` (see :class:`~drillwhirl.bha.whirl.BhaWhirlSettings`)."""
    v = whirl.station_values(red.lateral_mass_kg, red.stiffness_n_per_m, red.polar_inertia_kg_m2,
                             red.torsional_stiffness_n_m_per_rad, red.names)
    m = v["eccentric_mass_kg"]
    return DiscChain(
        mass=red.lateral_mass_kg - m, eccentric_mass=m, eccentricity=v["eccentricity_m"], phase=v["phase_rad"],
        polar_inertia=red.polar_inertia_kg_m2.copy(), lateral_damping=v["lateral_damping_n_s_per_m"],
        torsional_damping=v["torsional_damping_n_m_s_per_rad"], radius=red.radius_m.copy(),
        clearance=red.clearance_m.copy(), lateral_stiffness=red.stiffness_n_per_m.copy(),
        torsional_stiffness=red.torsional_stiffness_n_m_per_rad.copy(), contact=contact, names=red.names,
        force_x=red.lateral_force_n.copy() if red.inclination_deg != 0.0 else None,
        wall_held=bool(np.linalg.eigvalsh(red.stiffness_n_per_m)[0] < 0.0))


def fe_lateral_hz(red: BhaReduction, count: int) -> NDArray[np.float64]:
    """The lowest ``count`` lateral frequencies (Hz, signed) of the finite-element BHA about
    the same static state, with its end conditions and no other support: the model the
    chain (wall off) approximates."""
    st = red.state
    bands = lateral_bands(st.parts, st.axial_force, st.fixed, element_stiffness=st.element_stiffness)
    w2, _ = banded_lowest(bands.K, bands.M, min(int(count), bands.K.shape[1]))
    return signed_frequency_hz(w2)
