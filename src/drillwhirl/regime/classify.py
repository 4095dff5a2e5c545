"""Whirl regimes of a disc from the per-step reductions of a run.

The classification uses only quantities the sweep runner already reduces per speed step
and disc (:data:`drillwhirl.sweep.reductions.STEP_VARS`): the contact fraction, the mean
orbital rate ``whirl_hz`` (signed), the mean slip speed in contact, the mean and minimum
absolute spin, plus the drive speed and the disc's radius R and clearance δ.

Decision order (the first rule that matches wins):

1. **undetermined** (−1): the contact fraction is missing (NaN), e.g. a diverged cell.
2. **stick-slip** (5): the disc's spin stalls while the drive turns,
   ``spin_min ≤ stall_spin_ratio · speed`` (``speed > 0``), *and* the wall touches the
   chain somewhere in that step (the largest contact fraction of the chain's discs is
   above ``no_contact_fraction``).  Torsional stick-slip is checked first because it
   overrides whatever the disc does laterally: the spin, and with it the rolling relation,
   is no longer steady.  Without wall friction nothing can stall the spin: a dip of a
   contact-free chain is free torsional vibration, e.g. the undamped ringing that an
   impulsive speed step leaves in a string with Table 3's damping (ratios ~1e-6), which
   swings the spin by ±60 % for ever; it is not stick-slip.
3. **no contact** (0): ``contact_fraction ≤ no_contact_fraction`` and no located contact
   onset (``contact_onsets`` = 0, where the Dataset has it: a step with sparse impacts
   is never "no contact").  Without a wall force the steady unbalance response is
   forward synchronous whirl.
4. **impacts** (1): ``contact_fraction < sustained_contact_fraction``: the disc leaves
   the wall again (bouncing, partial rub).
5. sustained contact, ``whirl_hz ≤ −backward_whirl_ratio · speed``: backward whirl,
   **rolling** (3) when both the slip ratio ``s = slip_mean / (2π R spin_mean)`` is
   ``≤ rolling_slip_ratio`` and the kinematic ratio ``κ = −whirl_hz δ / (R spin_mean)``
   (= 1 for rolling without slip, whirl = −(R/δ)·spin) is within
   ``rolling_whirl_tolerance`` of 1; otherwise **slipping** (4).
6. sustained, not backward, on a disc that carries a lateral force (gravity in an inclined
   hole, ``lateral_force_n > 0``) and whose centre barely moves round the hole,
   ``|whirl_hz| ≤ resting_whirl_ratio · speed``: **lying on the low side** (6) -- steady
   contact without whirl (friction drags the disc a little up the wall, to where the
   weight's tangential part balances it), which is neither forward rub nor backward whirl.
   Without a lateral force (a vertical hole) this rule never applies, so vertical results
   are classified as before.
7. otherwise sustained **forward rub** (2).

Bending severity (:func:`bending`): for a whirling shaft the bending stress at a material
fibre follows the deflection seen in the frame that spins with the shaft,
z_r = z e^{−iΨ}.  A circular orbit z = a e^{2πi f_w t} on a shaft spinning at f_s gives
z_r = a e^{2πi (f_w − f_s) t}: forward synchronous whirl (f_w = f_s) bends the shaft
statically (no stress reversal at all), while rolling backward whirl (f_w = −(R/δ) f_s)
reverses the bending stress |f_w − f_s| = (R/δ + 1) f_s times a second, at full
amplitude a.  The indicator is the mean rate of change of that rotating-frame deflection,
``bending_severity = 2π a |f_w − f_s|`` [m/s] (proportional to the bending stress rate,
hence to cycles per second × stress amplitude), with the dominant component of the full
spectrum: ``a = peak_amplitude_m``, ``f_w = peak_hz``, ``f_s = spin_mean_hz``.  The
reversal rate ``bending_reversal_hz = |f_w − f_s|`` and the amplitude are kept so that a
user can apply any S-N exponent.  (A static side load, absent in this model, would add a
reversal at the spin rate that the indicator does not see.)
"""
from __future__ import annotations

import json
import math
from dataclasses import asdict, dataclass

import numpy as np
import xarray as xr

from ..errors import InputError

#: (code, short name, description) of every regime.
REGIMES: tuple[tuple[int, str, str], ...] = (
    (-1, "undetermined", "not determined (missing data or a diverged run)"),
    (0, "no_contact", "no contact (forward synchronous whirl)"),
    (1, "impacts", "intermittent impacts (bouncing, partial rub)"),
    (2, "forward_rub", "sustained forward rub"),
    (3, "backward_rolling", "backward whirl, rolling on the wall (whirl ≈ −(R/δ)·spin)"),
    (4, "backward_slipping", "backward whirl with slip"),
    (5, "stick_slip", "torsional stick-slip (the disc's spin stalls)"),
    (6, "low_side", "lying on the low side (steady wall contact without whirl, pressed by gravity)"),
)
UNDETERMINED, NO_CONTACT, IMPACTS, FORWARD_RUB, BACKWARD_ROLLING, BACKWARD_SLIPPING, STICK_SLIP, LOW_SIDE = range(-1, 7)
CODES = tuple(c for c, _, _ in REGIMES)
NAMES = {c: n for c, n, _ in REGIMES}
DESCRIPTIONS = {c: d for c, _, d in REGIMES}
BACKWARD = (BACKWARD_ROLLING, BACKWARD_SLIPPING)
#: Regimes from the most to the least harmful (for "worst regime over the discs").
SEVERITY_ORDER = (BACKWARD_ROLLING, BACKWARD_SLIPPING, STICK_SLIP, IMPACTS, FORWARD_RUB, LOW_SIDE, NO_CONTACT,
                  UNDETERMINED)


@dataclass(frozen=True)
class RegimeThresholds:
    """Named thresholds of the classifier (see the module docstring for the rules).

    Attributes
    ----------
    no_contact_fraction : float
        Contact fraction at or below which the disc counts as free of the wall [-].
        Default 1e-3: fewer than one analysed sample in a thousand in contact.
    sustained_contact_fraction : float
        Contact fraction at or above which contact is sustained (rub or whirl on the
        wall); below it the disc bounces [-].  Default 0.9.  Rolling backward whirl
        and full annular rub sit at 1.0; impacting orbits spend a small fraction of the
        time on the wall.
    backward_whirl_ratio : float
        The orbit is backward when ``whirl_hz ≤ −ratio · speed_hz`` [-].  Default 0.1:
        a mean orbital rate opposite to the spin and not negligible against it.
    rolling_slip_ratio : float
        Largest mean slip speed in contact, relative to the surface speed 2π R spin, of
        a rolling disc [-].  Default 0.1.  The tanh friction law always lets a rolling
        disc slip a little (V_rel ~ V_0); in the paper's two-disc model rolling backward
        whirl shows 0.2-5 %, slipping whirl (large unbalance, low friction) 15-25 %.
    rolling_whirl_tolerance : float
        Largest |κ − 1| of rolling, with κ = −whirl δ / (R spin) the kinematic ratio
        [-].  Default 0.1 (rolling: κ = 0.95-1.0; slipping: 0.83-0.89).
    stall_spin_ratio : float
        Stick-slip when the smallest spin of the step is at or below this fraction of
        the drive speed [-], with the wall touching the chain.  Default 0.1: the spin falls
        by 90 % or reverses.  Steady whirl regimes of the two-disc model dip by at most ~45 %.
    resting_whirl_ratio : float
        A disc with a lateral force in sustained contact lies on the low side when
        ``|whirl_hz| ≤ ratio · speed_hz`` [-].  Default 0.1: forward rub whirls at +1 ×
        the speed and backward whirl at −R/δ ×; a disc lying on the wall (two-disc model at
        5-60°, BHA stations at 30°) turns round the hole at |whirl| < 0.01 × the speed.
    """

    no_contact_fraction: float = 1e-3
    sustained_contact_fraction: float = 0.9
    backward_whirl_ratio: float = 0.1
    rolling_slip_ratio: float = 0.1
    rolling_whirl_tolerance: float = 0.1
    stall_spin_ratio: float = 0.1
    resting_whirl_ratio: float = 0.1

    def __post_init__(self):
        for name in ("no_contact_fraction", "sustained_contact_fraction", "backward_whirl_ratio",
                     "rolling_slip_ratio", "rolling_whirl_tolerance", "stall_spin_ratio", "resting_whirl_ratio"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) and v >= 0):
                raise InputError(f"regime.{name}", v, "a finite number >= 0")
        if not self.no_contact_fraction < self.sustained_contact_fraction <= 1.0:
            raise InputError("regime.sustained_contact_fraction", self.sustained_contact_fraction,
                             f"in ({self.no_contact_fraction:g}, 1] (above regime.no_contact_fraction)")

    def to_dict(self) -> dict:
        return asdict(self)


def classify(contact_fraction, whirl_hz, slip_mean_m_per_s, spin_mean_hz, spin_min_hz, speed_hz, radius_m,
             clearance_m, thresholds: RegimeThresholds | None = None, contact_onsets=None,
             chain_contact_fraction=None, lateral_force_n=None) -> np.ndarray:
    """Regime codes (int8) of broadcastable arrays of per-step quantities.

    Parameters
    ----------
    contact_fraction : array_like
        Fraction of the analysed samples in contact [-].
    whirl_hz : array_like
        Mean orbital rate of the disc centre [Hz], negative for backward whirl.
    slip_mean_m_per_s : array_like
        Mean |V_rel| in contact [m/s] (NaN without contact).
    spin_mean_hz, spin_min_hz : array_like
        Mean and smallest absolute spin (Ψ̇ + θ̇)/2π [Hz].
    speed_hz : array_like
        Drive speed [Hz].
    radius_m, clearance_m : array_like
        Disc radius R and radial clearance δ [m].
    thresholds : RegimeThresholds, optional
    contact_onsets : array_like, optional
        Located contact onsets in the analysed part [-]; a step with any is never
        "no contact" (None: not known, the contact fraction alone decides).
    chain_contact_fraction : array_like, optional
        The largest contact fraction over the chain's discs in the same step or cell [-]
        (default: the disc's own); stick-slip needs it above ``no_contact_fraction``.
    lateral_force_n : array_like, optional
        Magnitude of the disc's constant lateral force [N] (gravity; default 0: the
        low-side rule does not apply).

    Returns
    -------
    ndarray of int8, the broadcast shape; codes as in :data:`REGIMES`.
    """
    th = thresholds or RegimeThresholds()
    cc = contact_fraction if chain_contact_fraction is None else chain_contact_fraction
    cf, w, slip, smean, smin, sp, R, d, cc = np.broadcast_arrays(
        *(np.asarray(a, dtype=float) for a in (contact_fraction, whirl_hz, slip_mean_m_per_s, spin_mean_hz,
                                               spin_min_hz, speed_hz, radius_m, clearance_m, cc)))
    out = np.full(cf.shape, FORWARD_RUB, dtype=np.int8)
    with np.errstate(invalid="ignore", divide="ignore"):
        surface = 2.0 * math.pi * R * np.abs(smean)
        slip_ratio = np.where(np.isfinite(slip), slip / surface, np.inf)
        kin = -w * d / (R * smean)
        backward = w <= -th.backward_whirl_ratio * np.abs(sp)
        rolling = (slip_ratio <= th.rolling_slip_ratio) & (np.abs(kin - 1.0) <= th.rolling_whirl_tolerance)
        stall = (sp > 0) & (smin <= th.stall_spin_ratio * sp) & (cc > th.no_contact_fraction)
    if lateral_force_n is not None:
        lf = np.broadcast_to(np.asarray(lateral_force_n, dtype=float), cf.shape)
        with np.errstate(invalid="ignore"):
            out[(lf > 0) & ~backward & (np.abs(w) <= th.resting_whirl_ratio * np.abs(sp))] = LOW_SIDE
    out[backward & rolling] = BACKWARD_ROLLING
    out[backward & ~rolling] = BACKWARD_SLIPPING
    out[cf < th.sustained_contact_fraction] = IMPACTS
    quiet = cf <= th.no_contact_fraction
    if contact_onsets is not None:
        quiet &= ~(np.broadcast_to(np.asarray(contact_onsets, dtype=float), cf.shape) > 0)
    out[quiet] = NO_CONTACT
    out[stall] = STICK_SLIP
    out[~np.isfinite(cf)] = UNDETERMINED
    return out


def bending(peak_hz, peak_amplitude_m, spin_mean_hz) -> tuple[np.ndarray, np.ndarray]:
    """Bending-stress reversal rate |f_w − f_s| [Hz] and severity 2π a |f_w − f_s| [m/s]
    of the dominant whirl component (see the module docstring)."""
    f = np.asarray(peak_hz, dtype=float)
    a = np.asarray(peak_amplitude_m, dtype=float)
    s = np.asarray(spin_mean_hz, dtype=float)
    rev = np.abs(f - s)
    return rev, 2.0 * math.pi * a * rev


def regime_attrs(thresholds: RegimeThresholds | None = None) -> dict:
    """CF flag attributes of a regime variable (flag_values, flag_meanings) plus the
    descriptions and the thresholds (str/number only, for netCDF)."""
    th = thresholds or RegimeThresholds()
    attrs = {
        "long_name": "whirl regime of the disc",
        "units": "1",
        "flag_values": np.array(CODES, dtype=np.int8),
        "flag_meanings": " ".join(NAMES[c] for c in CODES),
        "regime_names": "; ".join(f"{c}: {NAMES[c]} = {DESCRIPTIONS[c]}" for c in CODES),
        "thresholds_json": json.dumps(th.to_dict(), sort_keys=True),
    }
    for k, v in th.to_dict().items():
        attrs["threshold_" + k] = float(v)
    return attrs


def _speed(ds: xr.Dataset) -> xr.DataArray:
    if "speed_hz" in ds and "step" in ds["speed_hz"].dims:
        sp = ds["speed_hz"]
        if "end_speed_hz" in ds:                 # ramps: the mean drive speed of the step
            sp = 0.5 * (sp + ds["end_speed_hz"])
        return sp
    if "speed" in ds.coords or "speed" in ds:
        return ds["speed"]
    raise InputError("dataset", sorted(ds.data_vars), "a Dataset with speed_hz(step) or a speed coordinate")


REQUIRED = ("contact_fraction", "whirl_hz", "slip_mean_m_per_s", "spin_mean_hz", "spin_min_hz", "radius_m",
            "clearance_m")


def _aligned(da: xr.DataArray, dims: tuple[str, ...]) -> np.ndarray:
    """``da`` as a numpy array broadcastable against ``dims`` (its own dims reordered,
    length-1 axes for the others); cheaper than :func:`xarray.broadcast` per step."""
    extra = [d for d in da.dims if d not in dims]
    if extra:
        raise InputError("dataset", da.name, f"a variable over a subset of {dims} (it has {da.dims})")
    own = [d for d in dims if d in da.dims]
    v = np.asarray(da.transpose(*own).values)
    shape = [da.sizes[d] if d in da.dims else 1 for d in dims]
    return v.reshape(shape)


def regimes(ds: xr.Dataset, thresholds: RegimeThresholds | None = None) -> xr.DataArray:
    """The regime (int8, CF flags) of every disc of a sweep or map Dataset.

    ``ds`` needs the variables of :data:`REQUIRED` and ``speed_hz(step)`` (sweep) or a
    ``speed`` coordinate [Hz] (map), and uses ``lateral_force_n`` (per disc) where present;
    the result has the dims of ``contact_fraction``.
    """
    missing = [k for k in REQUIRED if k not in ds]
    if missing:
        raise InputError("dataset", ", ".join(missing), "the per-step reductions of a drillwhirl run")
    dims = ds["contact_fraction"].dims
    arrs = [_aligned(ds[k], dims) for k in REQUIRED[:5]]
    arrs += [_aligned(_speed(ds), dims), _aligned(ds["radius_m"], dims), _aligned(ds["clearance_m"], dims)]
    onsets = _aligned(ds["contact_onsets"], dims) if "contact_onsets" in ds else None
    cf = ds["contact_fraction"]
    chain_cf = _aligned(cf.max("disc"), dims) if "disc" in cf.dims else None
    lf = _aligned(ds["lateral_force_n"], dims) if "lateral_force_n" in ds else None
    codes = classify(*arrs, thresholds=thresholds, contact_onsets=onsets, chain_contact_fraction=chain_cf,
                     lateral_force_n=lf)
    codes = np.broadcast_to(codes, tuple(ds["contact_fraction"].shape)).astype(np.int8)
    return xr.DataArray(codes, dims=dims, coords={k: v for k, v in ds["contact_fraction"].coords.items()},
                        attrs=regime_attrs(thresholds))


def add_regimes(ds: xr.Dataset, thresholds: RegimeThresholds | None = None) -> xr.Dataset:
    """``ds`` with ``regime`` and the bending indicators ``bending_reversal_hz`` and
    ``bending_severity_m_per_s`` added (same dims as ``contact_fraction``).

    A Dataset without the per-step reductions is returned unchanged.
    """
    if any(k not in ds for k in REQUIRED):
        return ds
    new = {"regime": regimes(ds, thresholds)}
    if all(k in ds for k in ("peak_hz", "peak_amplitude_m", "spin_mean_hz")):
        dims = ds["contact_fraction"].dims
        p, a, s = (_aligned(ds[k], dims) for k in ("peak_hz", "peak_amplitude_m", "spin_mean_hz"))
        rev, sev = bending(p, a, s)
        new["bending_reversal_hz"] = (dims, rev, {
            "units": "Hz", "long_name": "bending-stress reversals per second in the shaft frame, |peak_hz - spin_mean_hz| "
            "(0 for forward synchronous whirl)"})
        new["bending_severity_m_per_s"] = (dims, sev, {
            "units": "m/s", "long_name": "bending severity 2 pi a |f_whirl - f_spin|: rate of change of the deflection "
            "seen by the rotating shaft (a = full-spectrum peak amplitude)"})
    return ds.assign(new)


def regime_counts(codes) -> dict[str, int]:
    """How many entries of ``codes`` fall in each regime (by short name)."""
    c = np.asarray(codes).ravel()
    return {NAMES[k]: int(np.sum(c == k)) for k in CODES}


def worst_regime(codes, axis: int = -1) -> np.ndarray:
    """The most harmful regime along ``axis`` (order :data:`SEVERITY_ORDER`)."""
    c = np.asarray(codes, dtype=np.int64)
    rank_of = np.empty(len(CODES), dtype=np.int64)
    for r, code in enumerate(SEVERITY_ORDER):
        rank_of[code - CODES[0]] = r
    ranks = rank_of[np.clip(c, CODES[0], CODES[-1]) - CODES[0]]
    order = np.array(SEVERITY_ORDER, dtype=np.int8)
    return order[ranks.min(axis=axis)]
