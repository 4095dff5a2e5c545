"""Per-step reductions of a speed step: what the runner keeps of each dwell, one value per
disc (:data:`STEP_VARS`: name, units, long_name), its spectra and its decimated series."""
from __future__ import annotations

import math

import numpy as np

from ..model.layout import split_state
from ..spectrum.averaged import SpectrumOptions, averaged_spectra, peak, peak_frequency

__all__ = ["SERIES", "STEP_VARS", "count_onsets", "reduce_step", "saved_series"]

TWO_PI = 2.0 * math.pi

# per-step scalar quantities (name -> (units, long_name)); each has dims (step, disc)
STEP_VARS = {
    "contact_fraction": ("1", "fraction of the analysed time with the wall pushing (F_n > 0), from every "
                         "integrator step"),
    "peak_hz": ("Hz", "frequency of the full-spectrum peak of z = x + i y (negative: backward whirl)"),
    "peak_onesided_hz": ("Hz", "frequency of the one-sided spectrum peak of x"),
    "peak_amplitude_m": ("m", "amplitude of the full-spectrum peak (refined between bins like its frequency)"),
    "whirl_hz": ("Hz", "mean orbital angular speed of the disc centre / 2π (negative: backward)"),
    "rho_mean_over_clearance": ("1", "mean radial position / clearance"),
    "rho_max_over_clearance": ("1", "largest radial position / clearance (over every integrator step)"),
    "rho_min_over_clearance": ("1", "smallest radial position / clearance"),
    "max_normal_force_n": ("N", "largest wall normal force (over every integrator step)"),
    "mean_normal_force_n": ("N", "mean wall normal force"),
    "slip_mean_m_per_s": ("m/s", "mean |V_rel| while in contact (NaN without contact)"),
    "spin_mean_hz": ("Hz", "mean absolute spin (Ψ̇ + θ̇)/2π"),
    "spin_min_hz": ("Hz", "smallest absolute spin / 2π"),
    "spin_max_hz": ("Hz", "largest absolute spin / 2π"),
    "friction_power_max_w": ("W", "largest friction power F_t·V_rel over the step (never > 0)"),
    "contact_onsets": ("1", "number of contact onsets (impacts) in the analysed part, located by the integrator"),
}

#: The decimated time series a run keeps (per sample: time, x, y, θ, ρ/δ, drive speed, step).
SERIES = ("time", "x", "y", "theta", "rho", "speed", "step")


def count_onsets(fn: np.ndarray) -> np.ndarray:
    """Contact onsets per disc seen in samples: samples where the wall force becomes
    positive (only a lower bound of the located onsets: an impact of 10 ms falls between
    samples at 20 Hz; the per-step reductions use the located ones)."""
    on = fn > 0
    return np.sum(on[1:] & ~on[:-1], axis=0)


def reduce_step(t: np.ndarray, U: np.ndarray, obs: dict, fs: float, spectrum: SpectrumOptions,
                clearance: np.ndarray, diagnostics: dict, analysed_s: float) -> tuple[dict, np.ndarray, np.ndarray]:
    """The per-step reductions of one dwell (:data:`STEP_VARS`, one value per disc) and its
    averaged spectra (one-sided of x, full of z), from the output samples ``t``, ``U`` and
    their observations ``obs`` (:func:`drillwhirl.model.observe.observe`).  The first
    ``spectrum.settle_fraction`` of the samples is transient and left out, except for the
    friction power, which is checked over the whole step.

    The contact diagnostics come from the integrator itself, not from the samples:
    ``diagnostics`` (:func:`drillwhirl.model.layout.read_diagnostics`, accumulated after
    every step over the last ``analysed_s`` seconds of the dwell) gives
    ``contact_onsets`` (located onsets), ``contact_fraction`` = time in contact /
    ``analysed_s``, ``max_normal_force_n`` and ``rho_max_over_clearance``, so they do not
    depend on the output rate and see impacts shorter than the sampling interval."""
    n = clearance.size
    n_keep = t.size
    i0 = min(int(math.ceil(spectrum.settle_fraction * n_keep)), n_keep - 8)
    sl = slice(max(i0, 0), n_keep)
    parts = split_state(U)
    xs, ys = parts.x[sl], parts.y[sl]
    f1, ax, f2, az = averaged_spectra(xs, ys, fs, spectrum)
    dmin = 2.0 * (f1[1] - f1[0])
    pk, pa = peak(f2, az, dmin)              # frequency and height refined between the bins
    pk1 = peak_frequency(f1, ax, dmin)
    rho = obs["rho"][sl]
    fn = obs["fn"][sl]
    incontact = fn > 0
    ang = np.unwrap(np.arctan2(ys, xs), axis=0)
    T_an = t[sl][-1] - t[sl][0]
    whirl = (ang[-1] - ang[0]) / (TWO_PI * T_an) if T_an > 0 else np.full(n, np.nan)
    n_in = incontact.sum(axis=0)
    slip_sum = np.where(incontact, np.abs(obs["vrel"][sl]), 0.0).sum(axis=0)
    slip_mean = np.where(n_in > 0, slip_sum / np.maximum(n_in, 1), np.nan)
    spin = obs["spin"][sl] / TWO_PI
    fpow = obs["ft"] * obs["vrel"]
    row = {
        "contact_fraction": np.minimum(diagnostics["contact_time_s"] / analysed_s, 1.0),
        "peak_hz": pk,
        "peak_onesided_hz": pk1,
        "peak_amplitude_m": pa,
        "whirl_hz": whirl,
        "rho_mean_over_clearance": rho.mean(axis=0) / clearance,
        "rho_max_over_clearance": diagnostics["max_rho_m"] / clearance,
        "rho_min_over_clearance": rho.min(axis=0) / clearance,
        "max_normal_force_n": diagnostics["max_normal_force_n"],
        "mean_normal_force_n": fn.mean(axis=0),
        "slip_mean_m_per_s": slip_mean,
        "spin_mean_hz": spin.mean(axis=0),
        "spin_min_hz": spin.min(axis=0),
        "spin_max_hz": spin.max(axis=0),
        "friction_power_max_w": fpow.max(axis=0),
        "contact_onsets": diagnostics["onsets"].astype(float),
    }
    return row, ax, az


def saved_series(t: np.ndarray, U: np.ndarray, obs: dict, drive_rate: np.ndarray, decimation: int,
                 clearance: np.ndarray, step: int) -> dict[str, np.ndarray]:
    """Every ``decimation``-th output sample of the :data:`SERIES` kept in the result."""
    sel = slice(decimation - 1, t.size, decimation)
    parts = split_state(U)
    return {"time": t[sel], "x": parts.x[sel], "y": parts.y[sel], "theta": parts.theta[sel],
            "rho": obs["rho"][sel] / clearance, "speed": drive_rate[sel] / TWO_PI,
            "step": np.full(t[sel].size, step, dtype=np.int64)}
