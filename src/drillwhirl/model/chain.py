"""The disc chain: N discs on a massless shaft, each with an eccentric mass.

Per disc i (SI units): mass M_i [kg], eccentric mass m_i [kg] at radius e_i [m] and
phase φ_i [rad], polar inertia J_i [kg m²], lateral damping c_i [N s/m] (to ground),
torsional damping c_t,i [N m s/rad] (on θ_i, relative to the drive), radius R_i [m] and
radial clearance δ_i [m].  Lateral stiffness: a symmetric N×N matrix K (same in x and y);
torsional stiffness: a symmetric N×N matrix K_t acting on the torsion angles θ_i measured
relative to the drive angle Ψ(t).

The paper's two-disc model (Eq. 4) is the chain form built by :func:`chain_stiffness`:
ground springs k_i plus neighbour couplings k_c; in torsion a spring k_t,1 from the top
disc to the drive, a spring k_t,N on the bottom disc (the paper's k_t2, 0 = free bit
end) and couplings k_tc.
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np


def chain_stiffness(ground, coupling) -> np.ndarray:
    """Symmetric chain matrix: ``K_ii = g_i + c_{i-1} + c_i``, ``K_{i,i+1} = -c_i``.

    Parameters
    ----------
    ground : array_like, shape (N,)
        Spring of each disc to the reference (ground laterally; drive frame in torsion).
    coupling : array_like, shape (N-1,)
        Spring between disc i and disc i+1.
    """
    g = np.asarray(ground, dtype=float)
    c = np.asarray(coupling, dtype=float)
    n = g.size
    k = np.diag(g.copy())
    for i in range(n - 1):
        k[i, i] += c[i]
        k[i + 1, i + 1] += c[i]
        k[i, i + 1] -= c[i]
        k[i + 1, i] -= c[i]
    return k


@dataclass(frozen=True)
class ContactLaw:
    """Penalty wall with smoothed Coulomb friction (paper Eq. 12-17, corrected).

    F_n = max(0, k_s (ρ - δ) + c_s ρ̇) for ρ > δ, else 0            [N]
    F_t = -μ_d tanh(V_rel / V_0) F_n   along t̂ = (-sin α, cos α)      [N]
    V_rel = (Ψ̇ + θ̇) R + (x ẏ - y ẋ)/ρ                                [m/s]

    Attributes
    ----------
    stiffness : float
        k_s [N/m].
    damping : float
        c_s [N s/m].
    friction : float
        μ_d [-]; default 0.3 (not given in the paper).
    slip_velocity : float
        V_0 [m/s], the tanh regularisation speed; default 1e-2 m/s (not given in the
        paper; see docs/physics.md).
    enabled : bool
        False switches the wall off (the linear limit).
    """

    stiffness: float = 1e5
    damping: float = 0.1
    friction: float = 0.3
    slip_velocity: float = 1e-2
    enabled: bool = True

    def __post_init__(self):
        from ..errors import InputError

        for name, lo_open in (("stiffness", True), ("damping", False), ("friction", False), ("slip_velocity", True)):
            v = getattr(self, name)
            ok = isinstance(v, (int, float, np.floating, np.integer)) and np.isfinite(v) and (v > 0 if lo_open else v >= 0)
            if not ok:
                raise InputError(f"contact.{name}", v, f"a finite number {'>' if lo_open else '>='} 0")


@dataclass(frozen=True)
class DiscChain:
    """Parameters of an N-disc chain (arrays of length N, matrices N×N; SI units)."""

    mass: np.ndarray
    eccentric_mass: np.ndarray
    eccentricity: np.ndarray
    phase: np.ndarray
    polar_inertia: np.ndarray
    lateral_damping: np.ndarray
    torsional_damping: np.ndarray
    radius: np.ndarray
    clearance: np.ndarray
    lateral_stiffness: np.ndarray
    torsional_stiffness: np.ndarray
    contact: ContactLaw = field(default_factory=ContactLaw)
    names: tuple[str, ...] = ()

    def __post_init__(self):
        """Validate API input the way case files are validated (field-level errors)."""
        from ..case.schema import check_stiffness_matrix
        from ..errors import InputError

        n = np.asarray(self.mass).size
        if n < 1:
            raise InputError("chain.mass", self.mass, "at least one disc mass > 0 kg")
        rules = {  # field: (strictly positive, units)
            "mass": (True, "kg"), "eccentric_mass": (False, "kg"), "eccentricity": (False, "m"),
            "phase": (None, "rad"), "polar_inertia": (True, "kg m^2"), "lateral_damping": (False, "N s/m"),
            "torsional_damping": (False, "N m s/rad"), "radius": (True, "m"), "clearance": (True, "m"),
        }
        for name, (pos, units) in rules.items():
            a = np.array(getattr(self, name), dtype=float).reshape(-1)
            if a.size != n:
                raise InputError(f"chain.{name}", getattr(self, name), f"{n} values (one per disc), in {units}")
            for i, v in enumerate(a):
                bad = not np.isfinite(v) or (pos is True and v <= 0) or (pos is False and v < 0)
                if bad:
                    allowed = "finite" if pos is None else ("> 0" if pos else ">= 0")
                    raise InputError(f"chain.{name}[{i}]", float(v), f"a {allowed} number in {units}")
            object.__setattr__(self, name, a)
        for name, units in (("lateral_stiffness", "N/m"), ("torsional_stiffness", "N m/rad")):
            k = np.array(getattr(self, name), dtype=float)
            if k.shape != (n, n):
                raise InputError(f"chain.{name}", k.tolist(), f"a {n}×{n} matrix in {units}")
            check_stiffness_matrix(k, f"chain.{name}", units)
            object.__setattr__(self, name, k)

    @property
    def n(self) -> int:
        return int(np.asarray(self.mass).size)

    @property
    def lateral_mass(self) -> np.ndarray:
        """M_i + m_i [kg]: the mass that moves laterally."""
        return np.asarray(self.mass) + np.asarray(self.eccentric_mass)

    @property
    def torsional_inertia(self) -> np.ndarray:
        """J_i + m_i e_i² [kg m²]: the inertia that spins."""
        return np.asarray(self.polar_inertia) + np.asarray(self.eccentric_mass) * np.asarray(self.eccentricity) ** 2

    @property
    def unbalance(self) -> np.ndarray:
        """m_i e_i [kg m]."""
        return np.asarray(self.eccentric_mass) * np.asarray(self.eccentricity)

    def disc_names(self) -> list[str]:
        return list(self.names) if self.names else [f"disc {i + 1}" for i in range(self.n)]

    def with_(self, **changes) -> "DiscChain":
        """A copy with some fields replaced (arrays are copied to float)."""
        return replace(self, **changes)

    def with_contact(self, **changes) -> "DiscChain":
        return replace(self, contact=replace(self.contact, **changes))
