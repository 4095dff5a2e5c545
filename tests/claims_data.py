"""Small synthetic result Datasets for the claim tests: the variables, dims and attrs the
claims read, with the values a faithful run would give (so every claim is reproduced) and
keyword arguments that spoil exactly one aspect (so its claim must turn differing).

The synthetic runs follow the predictions the criteria are built from: the jump at the
first programme speed where the linear orbit of the run's chain reaches the wall, rolling
at −(R/ρ̄)·spin, forward synchronous whirl before, the run-down staying on the wall.
"""
from __future__ import annotations

import functools
import json
import math

import numpy as np
import xarray as xr

from drillwhirl.beam import beam_dataset, min_hook_load
from drillwhirl.case import load_case, load_string
from drillwhirl.map import MapSpec
from drillwhirl.map.spec import map_chains
from drillwhirl.model.modes import lateral_modes, tune_to_mode
from drillwhirl.theory.wall import wall_band_hz, wall_speed_hz
from drillwhirl.regime.classify import BACKWARD_ROLLING, NO_CONTACT, regime_attrs, worst_regime
from drillwhirl.report.predict import first_at_or_above, jump_window
from drillwhirl.sweep.dataset import chain_parameters

DWELL = 500.0
SAVED_DT = 0.5
PEN = 0.005                      # penetration of the synthetic rolling whirl, δ(1 + PEN)


@functools.lru_cache(maxsize=None)
def two_disc_chain(mode: int):
    return tune_to_mode(load_case("paper-two-disc").chain, mode)


def two_disc_sweep(mode: int = 1, *, start=None, stop=None, step: float = 0.0128, direction: str = "up-down",
                   chain=None, jump_shift: int = 0, spread_s: float = 1.0, forward_peak_hz=None,
                   backward_sign: float = -1.0, down_low_hz=None, no_contact: bool = False,
                   jump_hz=None) -> xr.Dataset:
    """A two-disc run-up (and run-down) as the claims read it.

    jump_shift: move the jump by this many speed steps; spread_s: time between the two
    discs' first contacts; forward_peak_hz: peak before the jump (default: the spin);
    backward_sign: +1 puts the whirl forward after the jump; down_low_hz: the run-down
    leaves the wall below this speed (default: never); no_contact: the whole run stays
    off the wall; jump_hz: jump at this speed instead of the predicted one."""
    chain = chain if chain is not None else two_disc_chain(mode)
    a, b = (0.096, 0.4) if mode == 1 else (0.57, 0.96)
    a, b = start if start is not None else a, stop if stop is not None else b
    up = a + step * np.arange(int(math.floor((b - a) / step + 1e-9)) + 1)
    speeds = np.r_[up, up[::-1]] if direction == "up-down" else up
    dirs = np.array(["up"] * up.size + (["down"] * up.size if direction == "up-down" else []), dtype=object)
    n_steps, n = speeds.size, chain.n
    win = jump_window(chain, up, step)
    jump_hz = win.grid_hz + jump_shift * step if jump_hz is None else jump_hz
    on = np.zeros(n_steps, bool)
    if not no_contact:
        on = (speeds >= jump_hz * (1 - 1e-9)) & (dirs == "up")
        k_jump = int(np.argmax(on)) if on.any() else n_steps
        down = (dirs == "down") & (np.arange(n_steps) > k_jump)
        if down_low_hz is None:
            on |= down
        else:
            on |= down & (speeds >= down_low_hz)
    R, d = np.asarray(chain.radius), np.asarray(chain.clearance)
    per = lambda free, wall: np.where(on[:, None], wall, free) * np.ones((1, n))  # noqa: E731
    peak_free = speeds[:, None] if forward_peak_hz is None else np.full((n_steps, 1), float(forward_peak_hz))
    peak = np.where(on[:, None], backward_sign * (R / d) * speeds[:, None] / (1 + PEN), peak_free * np.ones((1, n)))
    rho_free = 0.1 if no_contact else 0.5
    data = {
        "speed_hz": (("step",), speeds), "direction": (("step",), dirs),
        "contact_fraction": (("step", "disc"), per(0.0, 1.0)),
        "max_normal_force_n": (("step", "disc"), per(0.0, 50.0)),
        "contact_onsets": (("step", "disc"), per(0.0, 0.0)),
        "peak_hz": (("step", "disc"), peak),
        "spin_mean_hz": (("step", "disc"), speeds[:, None] * np.ones((1, n))),
        "rho_mean_over_clearance": (("step", "disc"), per(rho_free, 1 + PEN)),
        "rho_max_over_clearance": (("step", "disc"), per(rho_free, 1 + 2 * PEN)),
        "regime": (("step", "disc"), per(NO_CONTACT, BACKWARD_ROLLING).astype(np.int8), regime_attrs()),
        "radius_m": (("disc",), R), "clearance_m": (("disc",), d),
        "step_start_s": (("step",), DWELL * np.arange(n_steps)),
    }
    t = np.arange(0, n_steps * DWELL, SAVED_DT)
    k_of_t = (t // DWELL).astype(np.int64)
    rho = np.full((t.size, n), rho_free)
    if on.any():
        k0 = int(np.argmax(on))
        for i in range(n):
            t_i = k0 * DWELL + 100.0 + (spread_s if i == 1 else 0.0)
            rho[(t >= t_i) & on[k_of_t], i] = 1 + PEN
    data.update({"rho_over_clearance": (("time", "disc"), rho), "drive_speed_hz": (("time",), speeds[k_of_t]),
                 "step_of_time": (("time",), k_of_t)})
    ds = xr.Dataset(data, coords={"step": np.arange(n_steps), "disc": np.arange(n), "time": t})
    ds.attrs.update({"drillwhirl_kind": "sweep", "parameters_json": json.dumps(chain_parameters(chain)),
                     "sweep_step_hz": step, "spectrum_resolution_hz": 0.01, "excite_mode": mode,
                     "friction_coefficient": 0.3, "slip_velocity_m_per_s": 0.01})
    return ds


# --------------------------------------------------------------------------- string sweeps
#: Shapes of the five-stabiliser chain at 2.1 MN (docs/reduce.md) and depths.
STRING_SHAPES = {1: [0.158, 0.325, 0.502, 0.710, 1.0], 2: [0.39, 0.75, 1.0, 0.728, -0.895],
                 3: [0.637, 1.0, 0.813, -0.763, 0.193]}
DEPTHS = np.array([50.0, 100.0, 150.0, 200.0, 250.0])


def string_sweep(mode: int = 1, *, first=None, together: bool = False, gap_s: float = 400.0) -> xr.Dataset:
    """A five-stabiliser sweep's contact onsets: the largest-amplitude stabiliser first
    (or ``first``, 0-based), the others ``gap_s`` later within a few seconds of each other
    (or all within one second: ``together``)."""
    shape = np.array(STRING_SHAPES[mode])
    amp_order = np.argsort(-np.abs(shape), kind="stable")
    lead = int(amp_order[0] if first is None else first)
    speed = {1: 0.025, 2: 0.095, 3: 0.165}[mode]
    t0 = 2000.0 * mode
    t = np.full(5, np.nan)
    t[lead] = t0
    rest = [i for i in amp_order if i != lead]
    for k, i in enumerate(rest):
        t[i] = t0 + (0.2 * (k + 1) if together else gap_s + 0.5 * k)
    speeds = 0.005 + 0.005 * np.arange(int(round(speed / 0.005)) + 2)
    f = np.full(5, speed)
    shapes = np.zeros((5, 5))
    shapes[mode - 1] = shape
    reg = np.full((speeds.size, 5), BACKWARD_ROLLING, dtype=np.int8)
    tt = np.arange(0.0, speeds.size * DWELL, SAVED_DT)
    ds = xr.Dataset({
        "speed_hz": (("step",), speeds),
        "contact_onset_time_s": (("disc",), t), "contact_onset_speed_hz": (("disc",), f),
        "lateral_mode_shape": (("mode", "disc"), shapes), "clearance_m": (("disc",), np.full(5, 0.01)),
        "regime": (("step", "disc"), reg, regime_attrs()),
    }, coords={"disc": np.arange(5), "mode": np.arange(1, 6), "step": np.arange(speeds.size), "time": tt})
    ds.attrs.update({"excite_mode": mode, "stabiliser_depths_m": DEPTHS, "hook_load_n": 2.1e6, "case_kind": "string"})
    return ds


# --------------------------------------------------------------------------- beam
def beam(count: int = 8) -> xr.Dataset:
    st = load_string("paper-drillstring")
    h = min_hook_load(st)
    return beam_dataset(st, np.unique(np.r_[np.linspace(h, 3.6e6, count), h, 3.5e6]), 5).load()


# --------------------------------------------------------------------------- maps
@functools.lru_cache(maxsize=None)
def _setup(kind: str):
    """(speeds, values, parameter, chains, linear speeds per chain: (2X = δ, X = δ from, to))."""
    if kind == "two_disc":
        case, speeds, pname, values = load_case("paper-two-disc"), np.round(np.linspace(0.05, 0.30, 14), 4), \
            "unbalance", (0.5, 1.0, 1.5, 2.0)
    else:
        case, speeds, pname, values = load_case("paper-drillstring"), np.round(np.linspace(0.005, 0.1, 16), 4), \
            "hook_load", (2.2e6, 2.6e6, 3.0e6, 3.5e6)
    chains, _, _ = map_chains(MapSpec(case=case, speeds_hz=tuple(speeds), parameter=pname, values=values))
    lin = [(wall_speed_hz(c, 2.0), *wall_band_hz(c)) for c in chains]
    return speeds, values, pname, chains, lin


def _map(kind: str, backward, initial: str) -> xr.Dataset:
    """A map Dataset over (speed, parameter, disc) with backward whirl where ``backward[i, j]``."""
    speeds, values, pname, chains, lin = _setup(kind)
    n = chains[0].n
    S, P = len(speeds), len(values)
    reg = (np.where(backward[:, :, None], BACKWARD_ROLLING, NO_CONTACT) * np.ones((1, 1, n))).astype(np.int8)
    modes = np.array([np.sort(np.abs(lateral_modes(c).frequency_hz)) for c in chains])
    lin = np.array(lin)
    ds = xr.Dataset({
        "regime": (("speed", pname, "disc"), reg, regime_attrs()),
        "worst_regime": (("speed", pname), worst_regime(reg, axis=-1), regime_attrs()),
        "backward_whirl_discs": (("speed", pname), (reg == BACKWARD_ROLLING).sum(axis=-1).astype(np.int8)),
        "safe": (("speed", pname), (~backward).astype(np.int8)),
        "status": (("speed", pname), np.zeros((S, P), np.int8)),
        "lateral_mode_hz": ((pname, "mode"), modes),
        "radius_m": ((pname, "disc"), np.array([np.asarray(c.radius) for c in chains])),
        "clearance_m": ((pname, "disc"), np.array([np.asarray(c.clearance) for c in chains])),
        "linear_contact_from_rest_hz": ((pname,), lin[:, 0]),
        "linear_contact_hz": ((pname,), lin[:, 1]),
        "linear_contact_end_hz": ((pname,), lin[:, 2]),
    }, coords={"speed": np.asarray(speeds, float), pname: np.asarray(values, float), "disc": np.arange(n),
               "mode": np.arange(1, n + 1)})
    ds.attrs.update({"drillwhirl_kind": "map", "parameter": pname, "initial": initial})
    return ds


def _band(kind: str, shift_steps: int = 0, fixed_hz=None):
    """backward[i, j]: from the first grid speed where the linear orbit reaches the wall
    (shifted by ``shift_steps`` grid steps, or from ``fixed_hz`` for every value) up to the
    end of the linear contact band."""
    speeds, values, _, chains, lin = _setup(kind)
    sp = np.asarray(speeds, float)
    step = float(np.max(np.diff(sp)))
    out = np.zeros((sp.size, len(chains)), bool)
    for j, (_, lo, hi) in enumerate(lin):
        start = first_at_or_above(sp, lo) + shift_steps * step if fixed_hz is None else fixed_hz
        if math.isfinite(start):
            out[:, j] = (sp >= start * (1 - 1e-9)) & (sp <= max(hi, start))
    return out


def two_disc_maps(*, shift_steps: int = 0, backward_from_hz: float | None = 0.05):
    """(rest, backward) two-disc maps, speed × unbalance: from rest the band starts where the
    linear orbit reaches the wall (shifted by ``shift_steps``); from backward whirl every
    speed from ``backward_from_hz`` whirls backward (None: like the rest map)."""
    speeds, values = _setup("two_disc")[:2]
    rest = _band("two_disc", shift_steps)
    back = rest.copy() if backward_from_hz is None else (speeds[:, None] >= backward_from_hz) * np.ones(
        (1, len(values)), bool)
    return _map("two_disc", rest, "quiescent"), _map("two_disc", back, "backward-whirl")


def string_map(*, fixed_hz: float | None = None, unsafe_low: bool = False) -> xr.Dataset:
    """The string's speed × hook-load map from rest: the backward band follows each hook
    load's linear contact speed (or starts at ``fixed_hz`` for every hook load);
    ``unsafe_low`` adds backward whirl at the lowest speed everywhere."""
    bw = _band("string", 0, fixed_hz)
    if unsafe_low:
        bw[0, :] = True
    return _map("string", bw, "quiescent")


def inclination_map(*, backward=None, bound_deg=(0.6, 1.2, 2.0)) -> xr.Dataset:
    """A speed × inclination map from backward whirl (3 speeds × 0-1.5°): backward whirl at
    the lower inclinations, its edge rising with the speed, with the static bound per speed
    (the variable reproduce writes)."""
    from drillwhirl.report.claims_incline import BOUND_VAR
    bw = np.array([[1, 0, 0, 0], [1, 1, 0, 0], [1, 1, 1, 0]]) if backward is None else np.asarray(backward)
    return xr.Dataset({"backward_whirl_discs": (("speed", "inclination"), bw.astype(np.int8)),
                       BOUND_VAR: ("speed", np.asarray(bound_deg, float), {"units": "deg"})},
                      coords={"speed": np.linspace(0.1, 0.3, bw.shape[0]), "inclination": [0.0, 0.5, 1.0, 1.5]},
                      attrs={"drillwhirl_kind": "map", "parameter": "inclination"})


__all__ = ["beam", "inclination_map", "string_map", "string_sweep", "two_disc_chain", "two_disc_maps", "two_disc_sweep"]
