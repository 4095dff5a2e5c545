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

from ..contact.wall import ContactLaw
from ..errors import InputError
from ..schema import Validated, option
from ..schema.checks import check_stiffness_matrix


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


@dataclass(frozen=True, kw_only=True)
class DiscChain(Validated):
    """Parameters of an N-disc chain (arrays of length N, matrices N×N; SI units).

    Every field is declared once (case-file key of the ``[discs]`` table in brackets);
    the lateral and torsional stiffness matrices come from the ``[lateral_stiffness]``
    and ``[torsional_stiffness]`` tables (:mod:`drillwhirl.case.tables`).
    """

    TABLE = "discs"

    mass: np.ndarray = option("floats", "kg", "disc mass M_i", key="mass_kg", lo=0, lo_open=True)
    eccentric_mass: np.ndarray = option("floats", "kg", "eccentric mass m_i", key="eccentric_mass_kg", lo=0)
    eccentricity: np.ndarray = option("floats", "m", "radius e_i of the eccentric mass", key="eccentricity_m", lo=0)
    phase: np.ndarray = option("floats", "rad", "angular position φ_i of the eccentric mass (default 0)",
                               key="phase_rad", default=None)
    polar_inertia: np.ndarray = option("floats", "kg m^2", "polar moment of inertia J_i", key="polar_inertia_kg_m2",
                                       lo=0, lo_open=True)
    lateral_damping: np.ndarray = option("floats", "N s/m", "lateral damping c_i", key="lateral_damping_n_s_per_m",
                                         lo=0)
    torsional_damping: np.ndarray = option("floats", "N m s/rad", "torsional damping c_t,i",
                                           key="torsional_damping_n_m_s_per_rad", lo=0)
    radius: np.ndarray = option("floats", "m", "disc radius R_i", key="radius_m", lo=0, lo_open=True)
    clearance: np.ndarray = option("floats", "m", "radial clearance δ_i to the wall", key="clearance_m", lo=0,
                                   lo_open=True)
    lateral_stiffness: np.ndarray = option("symmetric", "N/m", "lateral stiffness matrix K (same in x and y; "
                                           "positive semi-definite unless wall_held)")
    torsional_stiffness: np.ndarray = option("matrix", "N m/rad", "torsional stiffness matrix K_t (on θ)")
    contact: ContactLaw = field(default_factory=ContactLaw)
    names: tuple[str, ...] = option("names", doc="disc names (default 'disc 1', 'disc 2', ...)", default=())
    force_x: np.ndarray = option("floats", "N", "constant lateral force on disc i along x (in an inclined hole: "
                                 "its weight component toward the low side, +x; default 0)", default=None,
                                 key="force_x_n", in_files=False)
    force_y: np.ndarray = option("floats", "N", "constant lateral force on disc i along y (default 0)", default=None,
                                 key="force_y_n", in_files=False)
    wall_held: bool = option("bool", doc="the lateral stiffness may be indefinite: an assembly buckled without "
                             "the wall, reduced about a static state that the wall holds (a BHA)", default=False,
                             in_files=False)

    def _count(self) -> int:
        n = int(np.asarray(self.mass).size)
        if n < 1:
            raise InputError(f"{self._where()}.mass_kg", self.mass, "a list of disc masses > 0 kg (one per disc, top first)")
        return n

    def _check(self, where: str) -> None:
        if not self.wall_held:
            check_stiffness_matrix(self.lateral_stiffness, f"{where}.lateral_stiffness" if where else
                                   "lateral_stiffness", "N/m")
        for name in ("phase", "force_x", "force_y"):
            if getattr(self, name) is None:
                object.__setattr__(self, name, np.zeros(self.n))

    @property
    def has_lateral_force(self) -> bool:
        """True when some disc carries a constant lateral force (gravity in an inclined hole)."""
        return bool(np.any(self.force_x != 0.0) or np.any(self.force_y != 0.0))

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
