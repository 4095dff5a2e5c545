r"""Natural frequencies of the BHA about its static state: lateral, axial and torsional.

**Lateral** (the plane of the statics): :math:`(K_e + K_g(N))\,v = \omega^2 M v` with the
effective axial force :math:`N(z)` of the static state (tension stiffens, compression
softens) and the consistent mass of the lateral mass per length (steel, the mud inside and
:math:`C_a` times the displaced mud; :mod:`drillwhirl.bha.loads`).  Supports (:math:`w = 0`):

* the bit at :math:`z = 0` (``[model] bit``: pinned, or clamped) and the top
  (``[model] top``);
* ``stabilisers = "supports"`` (default, the industry convention): every stabiliser, at the
  middle of its length, and every node the statics puts on the wall;
* ``stabilisers = "contact"``: only the nodes the statics puts on the wall.

A node pressed on the wall keeps touching it in a small vibration: linearised, the
one-sided contact is a support (the bit's body included, should it touch).  A negative
:math:`\omega^2` (reported as a negative frequency) means the assembly is buckled with those
supports.

**Axial** (bars, :math:`EA`, steel plus the mud inside): the bit stands on the rock
(:math:`u = 0` at :math:`z = 0`) and the top hangs from the hook, a constant force: free.
**Torsional** (bars, :math:`GJ`, the steel's polar inertia): the bit is free (a constant
torque on bit) and the top is held by the rotary at constant speed (:math:`\phi = 0`).  A
uniform bar then has :math:`f_k = (2k - 1)\,c/4L` both ways, :math:`c = \sqrt{EA/\mu}`,
:math:`\sqrt{GJ/\rho J}`.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..beam.analysis import signed_frequency_hz
from ..beam.band_eigen import banded_lowest
from ..beam.banded import assemble_banded, free_numbering
from ..beam.profile import bar_bands, lateral_bands
from ..bha.mesh import BhaBeam
from ..statics.state import StaticState

__all__ = ["BhaModes", "lateral_supports", "bha_lateral_modes", "buckling_weight_on_bit", "bha_axial_modes", "bha_torsional_modes"]


@dataclass(frozen=True, eq=False)
class BhaModes:
    """Eigen-solution of one kind of motion.

    ``omega2`` (rad²/s²) and ``frequency_hz`` (signed) ascending; ``shapes`` (n_nodes,
    n_modes): lateral deflection, axial displacement or twist at the nodes, largest entry
    +1 (None unless asked for); ``supports``: the lateral support nodes (empty for bars).
    """

    kind: str
    omega2: NDArray[np.float64]
    frequency_hz: NDArray[np.float64]
    shapes: NDArray[np.float64] | None
    supports: NDArray[np.int64]


def _normalised(v: NDArray[np.float64]) -> NDArray[np.float64]:
    idx = np.argmax(np.abs(v), axis=0)
    peak = v[idx, np.arange(v.shape[1])]
    return v / np.where(peak == 0, 1.0, peak)


def lateral_supports(state: StaticState, convention: str) -> NDArray[np.int64]:
    """Interior support nodes: the nodes on the wall, plus every stabiliser's middle node with
    ``convention == "supports"``."""
    nodes = set(state.contact_nodes.tolist())
    if convention == "supports":
        nodes |= set(state.beam.stabiliser_nodes.tolist())
    return np.array(sorted(nodes), dtype=np.int64)


def _lowest(k_band, m_band, n_min: int, lam_cover: float | None, vectors: bool, k0: int | None = None):
    r"""Lowest eigenpairs: at least ``n_min``, and all up to ``lam_cover`` (rad²/s²).

    ``k0`` is a first guess of how many that is (e.g. the count at the previous weight on
    bit); if the highest eigenvalue found is still below ``lam_cover``, the count is
    extrapolated between the laws of a string (:math:`\lambda_k \propto k^2`) and a beam
    (:math:`\lambda_k \propto k^4`), :math:`k' = 1.2\,k\,(\lambda_c/\lambda_k)^{0.35}`, and the
    solve repeated."""
    n = k_band.shape[1]
    k = min(max(1, n_min, k0 or 0), n)
    while True:
        w, v = banded_lowest(k_band, m_band, k, vectors=vectors)
        if lam_cover is None or k >= n or w[-1] > lam_cover:
            break
        top = w[-1]
        guess = int(np.ceil(1.2 * k * (lam_cover / top) ** 0.35)) if top > 0 else 2 * k
        k = min(max(2 * k, guess), n)
    if lam_cover is not None and w.size > n_min:
        keep = max(n_min, int(np.searchsorted(w, lam_cover, side="right")))
        w, v = w[:keep], (None if v is None else v[:, :keep])
    return w, v


def bha_lateral_modes(state: StaticState, convention: str = "supports", n_min: int = 10,
                  f_cover_hz: float | None = None, vectors: bool = False, k0: int | None = None) -> BhaModes:
    """Lateral modes about ``state`` (see the module docstring).

    Parameters
    ----------
    state : StaticState
    convention : {"supports", "contact"}
    n_min : int
        BhaModes computed at least.
    f_cover_hz : float, optional
        Also every mode up to this frequency (Hz).
    vectors : bool
        Return mode shapes (lateral deflection at the nodes).
    k0 : int, optional
        Guess of the number of modes up to ``f_cover_hz`` (a sweep passes the last count).
    """
    sup = lateral_supports(state, convention)
    fixed = state.fixed.copy()
    fixed[2 * sup] = True
    bands = lateral_bands(state.parts, state.axial_force, fixed, element_stiffness=state.element_stiffness)
    lam = None if f_cover_hz is None else (2.0 * np.pi * f_cover_hz) ** 2
    w, v = _lowest(bands.K, bands.M, n_min, lam, vectors, k0)
    shapes = None
    if v is not None:
        shapes = _normalised(bands.expand(v, 2 * state.beam.n_nodes)[0::2])
    return BhaModes(kind="lateral", omega2=w, frequency_hz=signed_frequency_hz(w), shapes=shapes, supports=sup)


def buckling_weight_on_bit(state: StaticState, convention: str = "supports") -> float:
    r"""The weight on bit (N) at which the BHA, with the supports of ``state``, buckles.

    The axial force is :math:`N = N_w - \mathrm{WOB}` with :math:`N_w = \coslpha\,W_b(z)`,
    so :math:`K(\mathrm{WOB}) = A - \mathrm{WOB}\,B` with :math:`A = K_e + K_g(N_w)` and
    :math:`B = K_g(1)` (positive definite once a support fixes a deflection), and the
    buckling weight on bit is the lowest eigenvalue of :math:`A v = \mu B v`.  Negative
    means buckled under its own weight alone.
    """
    sup = lateral_supports(state, convention)
    fixed = state.fixed.copy()
    fixed[2 * sup] = True
    parts = state.parts
    nw = state.axial_force + state.weight_on_bit
    num = free_numbering(~fixed)
    dofs = parts.beam.element_dofs
    a = assemble_banded(parts.ke + nw[:-1, None, None] * parts.g1 + nw[1:, None, None] * parts.g2, dofs, num)
    b = assemble_banded(parts.g1 + parts.g2, dofs, num)
    return float(banded_lowest(a, b, 1)[0][0])


def _bar(kind: str, beam: BhaBeam, stiffness, inertia, fixed_node: int, n_min: int, f_cover_hz, vectors) -> BhaModes:
    k, m, num = bar_bands(beam.z_nodes, stiffness, inertia, [fixed_node])
    lam = None if f_cover_hz is None else (2.0 * np.pi * f_cover_hz) ** 2
    w, v = _lowest(k, m, n_min, lam, vectors)
    shapes = None
    if v is not None:
        full = np.zeros((beam.n_nodes, v.shape[1]))
        full[num >= 0] = v
        shapes = _normalised(full)
    return BhaModes(kind=kind, omega2=w, frequency_hz=signed_frequency_hz(w), shapes=shapes,
                 supports=np.empty(0, dtype=np.int64))


def bha_axial_modes(beam: BhaBeam, n_min: int = 10, f_cover_hz: float | None = None, vectors: bool = False) -> BhaModes:
    """Axial modes: bit on the rock (fixed), top hanging from the hook (free)."""
    return _bar("axial", beam, beam.ea, beam.axial_mass, 0, n_min, f_cover_hz, vectors)


def bha_torsional_modes(beam: BhaBeam, n_min: int = 10, f_cover_hz: float | None = None,
                    vectors: bool = False) -> BhaModes:
    """Torsional modes: bit free, top held by the rotary (fixed)."""
    return _bar("torsional", beam, beam.gj, beam.polar_inertia, beam.n_nodes - 1, n_min, f_cover_hz, vectors)
