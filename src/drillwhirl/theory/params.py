"""Disc-chain parameters as batched arrays, and the optional constant lateral force.

Every computation of :mod:`drillwhirl.theory` works on a *batch* of B chains with the
same number of discs N at once (one chain per map parameter value, or the same chain
repeated for every speed), so that a screening grid is a handful of numpy operations.

:class:`ChainArrays` holds, with a leading batch axis (SI units):

=========  =========  ================================================================
name       shape      meaning
=========  =========  ================================================================
Mt         (B, N)     lateral mass M̃ = M + m [kg]
mu         (B, N)     unbalance μ = m e [kg m]
Jt         (B, N)     spinning inertia J̃ = J + m e² [kg m²]
phi        (B, N)     unbalance phase φ [rad]
c, ct      (B, N)     lateral [N s/m] and torsional [N m s/rad] damping
R, delta   (B, N)     disc radius R and radial clearance δ [m]
K, Kt      (B, N, N)  lateral [N/m] and torsional [N m/rad] stiffness
ks, cs     (B,)       wall stiffness k_s [N/m] and dashpot c_s [N s/m]
mud, V0    (B,)       friction coefficient μ_d [-] and tanh slip speed V_0 [m/s]
wall       (B,)       True where the wall is enabled
F          (B, N, 2)  constant lateral force per disc (x, y) [N] (default 0)
=========  =========  ================================================================

**Lateral force.**  Every public function accepts ``lateral_force_n`` of shape (N, 2)
(x and y components per disc), (N,) (along x) or None (zero), the same for every chain of
the batch; a later issue adds the weight component of an inclined hole through it.
"""
from __future__ import annotations

from dataclasses import dataclass, fields, replace
from typing import Sequence

import numpy as np

from ..errors import InputError
from ..model.chain import DiscChain


def lateral_force_array(lateral_force_n, n: int, field: str = "lateral_force_n") -> np.ndarray:
    """The constant lateral force per disc as an (N, 2) array [N].

    Parameters
    ----------
    lateral_force_n : None, array_like of shape (N,) or (N, 2)
        None: zero; (N,): force along x; (N, 2): x and y components.
    n : int
        Number of discs N.

    Raises
    ------
    InputError
        For a wrong shape or a non-finite value.
    """
    if lateral_force_n is None:
        return np.zeros((n, 2))
    try:
        f = np.array(lateral_force_n, dtype=float)
    except (TypeError, ValueError):
        raise InputError(field, lateral_force_n, f"numbers in N, shape ({n},) or ({n}, 2)") from None
    if f.shape == (n,):
        f = np.stack([f, np.zeros(n)], axis=-1)
    if f.shape != (n, 2) or not np.all(np.isfinite(f)):
        raise InputError(field, np.asarray(lateral_force_n).tolist(), f"finite forces in N, shape ({n},) or ({n}, 2)")
    return f


@dataclass(frozen=True)
class ChainArrays:
    """A batch of B disc chains with N discs each (see the module docstring)."""

    Mt: np.ndarray
    mu: np.ndarray
    Jt: np.ndarray
    phi: np.ndarray
    c: np.ndarray
    ct: np.ndarray
    R: np.ndarray
    delta: np.ndarray
    K: np.ndarray
    Kt: np.ndarray
    ks: np.ndarray
    cs: np.ndarray
    mud: np.ndarray
    V0: np.ndarray
    wall: np.ndarray
    F: np.ndarray

    @property
    def B(self) -> int:
        """Batch size."""
        return int(self.Mt.shape[0])

    @property
    def n(self) -> int:
        """Number of discs N."""
        return int(self.Mt.shape[1])

    def take(self, index) -> "ChainArrays":
        """The chains ``index`` (integer array, may repeat) as a new batch."""
        idx = np.asarray(index, dtype=np.int64)
        return replace(self, **{f.name: getattr(self, f.name)[idx] for f in fields(self)})

    def without_unbalance(self) -> "ChainArrays":
        """The same batch with μ = 0 (M̃ and J̃ keep their eccentric-mass parts)."""
        return replace(self, mu=np.zeros_like(self.mu))

    def without_lateral_force(self) -> "ChainArrays":
        """The same batch with F = 0."""
        return replace(self, F=np.zeros_like(self.F))


def stack(chains: Sequence[DiscChain] | DiscChain, lateral_force_n=None) -> ChainArrays:
    """The :class:`ChainArrays` of one chain or a sequence of chains with equal N.

    Raises
    ------
    InputError
        If the chains differ in their number of discs, or the lateral force is malformed.
    """
    if isinstance(chains, DiscChain):
        chains = [chains]
    chains = list(chains)
    if not chains:
        raise InputError("chains", "[]", "at least one DiscChain")
    for ch in chains:
        if not isinstance(ch, DiscChain):
            raise InputError("chains", type(ch).__name__, "drillwhirl.model.chain.DiscChain objects")
    n = chains[0].n
    if any(ch.n != n for ch in chains):
        raise InputError("chains", [ch.n for ch in chains], "chains with the same number of discs")
    if lateral_force_n is None:       # the chains' own constant forces (gravity in an inclined hole)
        F = np.array([np.stack([np.asarray(ch.force_x, float), np.asarray(ch.force_y, float)], axis=-1)
                      for ch in chains])
    else:
        F = np.broadcast_to(lateral_force_array(lateral_force_n, n), (len(chains), n, 2)).copy()

    def per_disc(get):
        return np.array([np.asarray(get(ch), dtype=float) for ch in chains])

    def per_chain(get):
        return np.array([float(get(ch)) for ch in chains])

    return ChainArrays(
        Mt=per_disc(lambda ch: ch.lateral_mass),
        mu=per_disc(lambda ch: ch.unbalance),
        Jt=per_disc(lambda ch: ch.torsional_inertia),
        phi=per_disc(lambda ch: ch.phase),
        c=per_disc(lambda ch: ch.lateral_damping),
        ct=per_disc(lambda ch: ch.torsional_damping),
        R=per_disc(lambda ch: ch.radius),
        delta=per_disc(lambda ch: ch.clearance),
        K=np.array([np.asarray(ch.lateral_stiffness, float) for ch in chains]),
        Kt=np.array([np.asarray(ch.torsional_stiffness, float) for ch in chains]),
        ks=per_chain(lambda ch: ch.contact.stiffness),
        cs=per_chain(lambda ch: ch.contact.damping),
        mud=per_chain(lambda ch: ch.contact.friction),
        V0=per_chain(lambda ch: ch.contact.slip_velocity),
        wall=np.array([bool(ch.contact.enabled) for ch in chains]),
        F=F,
    )


def static_offset(p: ChainArrays) -> np.ndarray:
    """Static deflection z_s = K⁻¹ (F_x + i F_y) of the free chain under the lateral force
    [m], complex (B, N).

    A chain whose K is singular (a lateral rigid-body mode) has no static equilibrium under
    a force with a component along that mode; the least-squares solution is returned and
    :func:`check_static` refuses such a force.
    """
    fc = p.F[..., 0] + 1j * p.F[..., 1]
    if not np.any(fc):
        return np.zeros_like(fc)
    out = np.empty_like(fc)
    for b in range(p.B):
        out[b] = np.linalg.lstsq(p.K[b].astype(complex), fc[b], rcond=None)[0]
    return out


def check_static(p: ChainArrays, field: str = "lateral_force_n") -> None:
    """Refuse a lateral force that a chain with a singular K cannot carry statically."""
    zs = static_offset(p)
    fc = p.F[..., 0] + 1j * p.F[..., 1]
    res = np.abs(np.einsum("bij,bj->bi", p.K, zs) - fc).max(axis=-1)
    scale = np.abs(fc).max(axis=-1) + 1e-300
    if np.any(res > 1e-8 * scale):
        raise InputError(field, p.F[0].tolist(), "a force the lateral stiffness can balance statically "
                                                 "(this chain has a lateral rigid-body mode)")
