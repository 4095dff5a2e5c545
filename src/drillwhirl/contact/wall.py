"""The wall's parameters: penalty stiffness and dashpot, friction coefficient and its
regularisation (the values the compiled laws of :mod:`drillwhirl.contact.laws` take)."""
from __future__ import annotations

from dataclasses import dataclass

from ..schema import Validated, option

__all__ = ["ContactLaw"]


@dataclass(frozen=True)
class ContactLaw(Validated):
    """Penalty wall with smoothed Coulomb friction (paper Eq. 12-17, corrected).

    F_n = max(0, k_s (ρ - δ) + c_s ρ̇) for ρ > δ, else 0            [N]
    F_t = -μ_d tanh(V_rel / V_0) F_n   along t̂ = (-sin α, cos α)      [N]
    V_rel = (Ψ̇ + θ̇) R + (x ẏ - y ẋ)/ρ                                [m/s]

    Each attribute is declared once (case-file key in brackets, ``[contact]`` table);
    string and BHA cases, whose lumped masses are tonnes, declare their own defaults of
    k_s, c_s and V_0 here too (``kind_defaults``; see docs/reduce.md and
    docs/inclination.md).

    Attributes
    ----------
    stiffness : float
        k_s [N/m] (``stiffness_n_per_m``).
    damping : float
        c_s [N s/m] (``damping_n_s_per_m``).
    friction : float
        μ_d [-] (``friction_coefficient``); not given in the paper.
    slip_velocity : float
        V_0 [m/s] (``slip_velocity_m_per_s``), the tanh regularisation speed; not given in
        the paper (see docs/physics.md).
    enabled : bool
        False switches the wall off (the linear limit).
    """

    TABLE = "contact"

    stiffness: float = option("float", "N/m", "wall penalty stiffness k_s", default=1e5, key="stiffness_n_per_m",
                              lo=0, lo_open=True,
                              kind_defaults=(("string", 1e8),    # penetration < 1 % of delta in rolling whirl
                                             ("bha", 1e9)))      # a station lying on the wall (<= 20 kN) sinks <= 20 um
    #                                                              (<= 5 % of a near-gauge stabiliser's 0.4 mm gap)
    damping: float = option("float", "N s/m", "wall dashpot c_s", default=0.1, key="damping_n_s_per_m", lo=0,
                            kind_defaults=(("string", 1e5),        # restitution ~ 0.9 for 15-65 t lumped masses
                                           ("bha", 1e5)))          # wall-mode damping ratio 0.02-0.09 for 0.3-6 t stations
    friction: float = option("float", "1", "dynamic friction coefficient μ_d", default=0.3,
                             key="friction_coefficient", lo=0, hi=5)
    slip_velocity: float = option("float", "m/s", "tanh regularisation speed V_0", default=1e-2,
                                  key="slip_velocity_m_per_s", lo=0, lo_open=True,
                                  kind_defaults=(("string", 1e-3),     # small against R Omega = 3.6-29 mm/s
                                                 ("bha", 2e-2)))       # <= 7.4 % of R Omega >= 0.27 m/s (40 rpm)
    enabled: bool = option("bool", doc="false: no wall (the linear limit)", default=True)

    def dataset_attrs(self) -> dict:
        """The law as Dataset attributes: the case-file keys, prefixed ``contact_`` where the
        key alone would not say it belongs to the wall."""
        return {"contact_stiffness_n_per_m": self.stiffness, "contact_damping_n_s_per_m": self.damping,
                "friction_coefficient": self.friction, "slip_velocity_m_per_s": self.slip_velocity,
                "contact_enabled": int(self.enabled)}
