"""Time-step safety for the explicit integrators.

The fastest linearised dynamics of the chain in contact are

* the wall mode of each disc, ω_c = sqrt((k_s + K_ii) / M̃_i)  (imaginary axis);
* the free lateral and torsional modes (imaginary axis);
* the friction "damper" in rolling contact, a real eigenvalue
  λ_f = μ_d F_n / V_0 · (1/M̃ + R²/J_eff), J_eff = J + m e² M/M̃, with F_n estimated as
  the centripetal force of rolling backward whirl at the top speed plus the constant
  lateral force of the disc (gravity in an inclined hole), F_n ≈ M̃ ρ (R/ρ · 2π f_max)² + |F_c|,
  with the rolling radius ρ = δ unless the penalty wall cannot hold the orbit within a
  clearance (:func:`rolling_radius`).

RK4 is stable for |h ω| < 2√2 on the imaginary axis and h λ < 2.785 on the negative
real axis.  :func:`auto_time_step` takes the smallest of 0.7 × that limit, 1/6 of the
wall period (RK4's phase error is then (ωh)⁴/120 ≈ 1 % per wall period, so impacts are
resolved) and 1/40 of the fastest whirl period (R/δ times the top speed).  For the paper's
two-disc model this is 3.4 ms; halving it changes the whirl frequencies by < 2e-4
relative and the contact-onset speeds not at all (benchmarks/bench_sweep.py).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.linalg

from ..errors import StabilityError
from .chain import DiscChain

RK4_IMAG = 2.0 * math.sqrt(2.0)
RK4_REAL = 2.785
WALL_STEPS = 6.0   # steps per wall-mode period in the automatic step


@dataclass(frozen=True)
class StabilityReport:
    contact_rad_s: float
    lateral_rad_s: float
    torsional_rad_s: float
    friction_rate_per_s: float
    rk4_limit_s: float
    auto_dt_s: float

    def as_dict(self) -> dict:
        return {k: float(getattr(self, k)) for k in self.__dataclass_fields__}


def _fastest_free_rates(chain: DiscChain) -> tuple[float, float]:
    """The largest free (wall-less) lateral and torsional angular frequencies [rad/s]
    (0 for a chain whose stiffest direction is unstable)."""
    K = np.asarray(chain.lateral_stiffness, float)
    Kt = np.asarray(chain.torsional_stiffness, float)
    lat = float(np.sqrt(max(0.0, scipy.linalg.eigh(K, np.diag(chain.lateral_mass), eigvals_only=True).max())))
    tor = float(np.sqrt(max(0.0, scipy.linalg.eigh(Kt, np.diag(chain.torsional_inertia), eigvals_only=True).max())))
    return lat, tor


def stability_report(chain: DiscChain, max_speed_hz: float) -> StabilityReport:
    mt = chain.lateral_mass
    K = np.asarray(chain.lateral_stiffness, float)
    lat, tor = _fastest_free_rates(chain)
    R = np.asarray(chain.radius, float)
    rho = rolling_radius(chain, max_speed_hz)
    whirl_hz = max_speed_hz * float(np.max(R / rho))
    if chain.contact.enabled:
        wc = float(np.max(np.sqrt(np.abs(chain.contact.stiffness + np.diag(K)) / mt)))
        fn = mt * rho * (R / rho * 2 * math.pi * max_speed_hz) ** 2
        if chain.has_lateral_force:        # the wall also carries the constant lateral force
            fn = fn + np.hypot(chain.force_x, chain.force_y)
        jeff = np.asarray(chain.polar_inertia) + chain.unbalance * np.asarray(chain.eccentricity) * np.asarray(chain.mass) / mt
        lam = float(np.max(chain.contact.friction * fn / chain.contact.slip_velocity * (1 / mt + R**2 / jeff)))
    else:
        wc, lam = 0.0, 0.0
    wmax = max(wc, lat, tor, 1e-12)
    limit = RK4_IMAG / wmax
    if lam > 0:
        limit = min(limit, RK4_REAL / lam)
    auto = 0.7 * limit
    if wc > 0:
        auto = min(auto, 2 * math.pi / wc / WALL_STEPS)
    if whirl_hz > 0:
        auto = min(auto, 1.0 / (40.0 * whirl_hz))
    return StabilityReport(wc, lat, tor, lam, limit, auto)


def rolling_radius(chain: DiscChain, speed_hz: float) -> np.ndarray:
    r"""Orbit radius [m] of rolling backward whirl at ``speed_hz`` in the step estimate.

    The rolling orbit needs the centripetal force :math:`\tilde M (R\Omega)^2/\rho`; the
    penalty wall gives it by a penetration, :math:`k_s(\rho - \delta)`, so
    :math:`\rho(\rho - \delta) = A = \tilde M R^2\Omega^2/k_s`.  Where the wall holds the
    orbit within a clearance (:math:`A \le \delta^2`: every paper case, penetration below
    62 % of δ) the estimate keeps :math:`\rho = \delta` (so their steps are unchanged);
    beyond, the sunk radius :math:`\rho = (\delta + \sqrt{\delta^2 + 4A})/2` (a near-gauge
    stabiliser of a BHA, R/δ ≈ 300, where ρ = δ would ask for a whirl at 300 × the spin
    and mega-newton wall forces that the penalty wall cannot give).
    """
    d = np.asarray(chain.clearance, float)
    if not chain.contact.enabled:
        return d
    a = chain.lateral_mass * (np.asarray(chain.radius, float) * 2 * math.pi * speed_hz) ** 2 / chain.contact.stiffness
    return np.where(a > d * d, 0.5 * (d + np.sqrt(d * d + 4.0 * a)), d)


def auto_time_step(chain: DiscChain, max_speed_hz: float) -> float:
    """The default RK4 step [s] for a run up to ``max_speed_hz`` (see module docstring)."""
    return stability_report(chain, max_speed_hz).auto_dt_s


def check_time_step(chain: DiscChain, dt: float, max_speed_hz: float) -> StabilityReport:
    """Refuse an explicit step above the stability limit, naming the step to use."""
    rep = stability_report(chain, max_speed_hz)
    if dt > rep.rk4_limit_s:
        raise StabilityError(
            f"run.dt_s = {dt:g} s is above the RK4 stability limit {rep.rk4_limit_s:.3g} s of this case "
            f"(wall mode {rep.contact_rad_s / (2 * math.pi):.3g} Hz, friction rate {rep.friction_rate_per_s:.3g} 1/s); "
            f"use dt_s <= {rep.auto_dt_s:.3g} s (or 'auto'), or an implicit method (rodas5)")
    return rep


FREE_SAFETY = 0.7     # fraction of RK4's stability limit of the free modes in rk4r's free flight
FREE_STEPS = 20.0     # rk4r: steps per period of the fastest free mode at least


def free_step(chain: DiscChain) -> float:
    """rk4r's largest step in free flight [s]: 0.7 × RK4's stability limit of the free
    (wall-less) lateral and torsional modes and at most 1/20 of the fastest one's period;
    :func:`drillwhirl.model.dynamics.step_limit` adds 1/40 of the spin period."""
    lat, tor = _fastest_free_rates(chain)
    w = max(lat, tor, 1e-12)
    return float(min(FREE_SAFETY * RK4_IMAG / w, 2 * math.pi / (FREE_STEPS * w)))


def free_rate(chain: DiscChain) -> float:
    """The fastest free (wall-less) lateral or torsional angular frequency [rad/s]
    (``rk4w``'s step rule, :func:`drillwhirl.model.chart.chart_step`)."""
    return float(max(_fastest_free_rates(chain)))
