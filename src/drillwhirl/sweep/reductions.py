"""Per-step reductions of a speed step: what the runner keeps of each dwell (name, units,
long_name), one value per disc."""
from __future__ import annotations

__all__ = ["STEP_VARS"]

# per-step scalar quantities (name -> (units, long_name)); each has dims (step, disc)
STEP_VARS = {
    "contact_fraction": ("1", "fraction of analysed samples with the wall pushing (F_n > 0)"),
    "peak_hz": ("Hz", "frequency of the full-spectrum peak of z = x + i y (negative: backward whirl)"),
    "peak_onesided_hz": ("Hz", "frequency of the one-sided spectrum peak of x"),
    "peak_amplitude_m": ("m", "amplitude of the full-spectrum peak"),
    "whirl_hz": ("Hz", "mean orbital angular speed of the disc centre / 2π (negative: backward)"),
    "rho_mean_over_clearance": ("1", "mean radial position / clearance"),
    "rho_max_over_clearance": ("1", "largest radial position / clearance"),
    "rho_min_over_clearance": ("1", "smallest radial position / clearance"),
    "max_normal_force_n": ("N", "largest wall normal force"),
    "mean_normal_force_n": ("N", "mean wall normal force"),
    "slip_mean_m_per_s": ("m/s", "mean |V_rel| while in contact (NaN without contact)"),
    "spin_mean_hz": ("Hz", "mean absolute spin (Ψ̇ + θ̇)/2π"),
    "spin_min_hz": ("Hz", "smallest absolute spin / 2π"),
    "spin_max_hz": ("Hz", "largest absolute spin / 2π"),
    "friction_power_max_w": ("W", "largest friction power F_t·V_rel over the step (never > 0)"),
    "contact_onsets": ("1", "number of contact onsets (impacts) in the analysed part"),
}
