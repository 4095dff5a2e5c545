"""Run a speed programme on a disc chain: state hand-over, spectra per step, checkpoints.

The runner integrates one :class:`~drillwhirl.sweep.programme.SpeedStep` at a time with
the generic integrators, carrying the state from step to step (and from the run-up into
the run-down).  At a step change of the drive speed by ΔΩ the drive acceleration is an
impulse ΔΩ δ(t); integrating the equations of motion across it leaves x, y, ẋ, ẏ and the
*absolute* spin Ψ̇+θ̇ of every disc unchanged, so θ̇ jumps by −ΔΩ (the discs are
connected to the drive by springs, not rigidly).  Ψ itself is continuous.  A step with
``transition_s`` > 0 instead starts with a linear ramp of the drive from the previous
speed over that time (a separate drive segment, no impulse); its samples continue the
step's output grid.

Before anything is integrated, the programme is checked (:func:`check_programme`: one
dwell for every step) and its memory and result file estimated
(:mod:`drillwhirl.sweep.budget`): a run that cannot fit is refused.

After each step the runner reduces the samples of the analysed part (after the settling
fraction) to per-step quantities and keeps a decimated copy of the time series; with a
checkpoint path it writes everything done so far atomically, so an interrupted run can
resume from its last completed step.
"""
from __future__ import annotations

import math
import os
import time as _time
from dataclasses import replace

import numpy as np
from tqdm import tqdm

from ..errors import DivergenceError
from ..integrate.solver import FIXED_STEP, STATUS_TEXT, solve
from ..model import dynamics as dyn
from ..model.chain import DiscChain
from ..model.initial import initial_state
from ..model.layout import read_diagnostics, reset_diagnostics, split_state
from ..model.observe import observe
from ..model.stability import auto_time_step
from ..spectrum.averaged import frequency_grids
from .budget import check_run, estimate_run
from .checkpoint import SweepState, config_hash
from .options import RunOptions
from .dataset import build_dataset
from .reductions import reduce_step, saved_series
from .programme import SpeedStep, check_programme

TWO_PI = 2.0 * math.pi
COUNTED_STATS = ("accepted_steps", "rejected_steps", "rhs_evaluations", "located_events")


def _drive_at(t, t0, psi0, om0, alpha):
    tau = t - t0
    return psi0 + om0 * tau + 0.5 * alpha * tau * tau, om0 + alpha * tau


def run_programme(chain: DiscChain, steps: tuple[SpeedStep, ...], options: RunOptions | None = None,
                  progress: bool | object = False, checkpoint: str | None = None, resume: bool = False,
                  u0: np.ndarray | None = None, case_name: str = "", case_attrs: dict | None = None):
    """Run ``steps`` on ``chain`` and return the sweep Dataset (see :mod:`drillwhirl.sweep.dataset`).

    Parameters
    ----------
    progress : bool or callable
        True shows a progress bar (speed, step k of n, contact state); a callable is
        called as ``progress(k, n, step, contact_fraction)`` after each step.
    checkpoint : str, optional
        Folder of the checkpoint written after every completed step.
    resume : bool
        Continue from ``checkpoint`` if it exists (and belongs to the same inputs).
    u0 : ndarray, optional
        Initial state (default from ``options.initial``).

    Raises
    ------
    DivergenceError
        With ``.partial`` holding the Dataset of the steps finished before it.
    """
    options = options or RunOptions()
    check_programme(steps)
    n = chain.n
    if options.solver.method in FIXED_STEP and options.solver.dt is None:   # 'auto': the model's safe step
        f_top = max(max(s.speed_hz, s.end_speed_hz) for s in steps)
        options = replace(options, solver=replace(options.solver, dt=auto_time_step(chain, f_top)))
    check_run(estimate_run(chain, steps, options))
    f_scale = max(max(abs(s.speed_hz), abs(s.end_speed_hz)) for s in steps)
    f_scale *= max(1.0, float(np.max(np.asarray(chain.radius) / np.asarray(chain.clearance))))
    prob = dyn.make_problem(chain, frequency_hz=f_scale, max_radius_factor=options.max_radius_factor)
    if u0 is None:
        u0 = initial_state(chain, steps[0].speed_hz, options.initial, options.initial_offset)
    u0 = np.asarray(u0, dtype=float)
    chash = config_hash(chain, steps, options, u0)
    state = None
    if resume and checkpoint and os.path.isdir(checkpoint):
        state = SweepState.load(checkpoint, n, u0.size, chash)
    if state is None:
        state = SweepState(n, u0.size)
        state.u = u0.copy()

    fs = options.samples_per_s
    decim = max(1, int(round(fs / options.save_samples_per_s)))
    clearance = np.asarray(chain.clearance, dtype=float)
    bar = None
    if progress is True:
        bar = tqdm(total=len(steps), initial=state.next_step, unit="step", dynamic_ncols=True, leave=False)
    callback = progress if callable(progress) else None

    prev_end_omega = None
    if state.next_step > 0:
        prev_end_omega = TWO_PI * steps[state.next_step - 1].end_speed_hz
    try:
        for k in range(state.next_step, len(steps)):
            st = steps[k]
            om = TWO_PI * st.speed_hz
            u = state.u.copy()
            segments, impulse = _segments(st, prev_end_omega, fs)
            if impulse:
                split_state(u).theta_rate[:] -= om - prev_end_omega    # impulse: absolute spin continuous
            settle_s = options.spectrum.settle_fraction * st.dwell_s      # the analysed window's start
            reset_diagnostics(prob.args, state.t + settle_s)
            w0 = _time.perf_counter()
            tr, psi_s, psid_s, psi_end = _integrate(prob, state.t, state.psi, u, segments, fs, options, chain, st)
            wall = _time.perf_counter() - w0
            t0 = state.t
            # ---- per-step reductions --------------------------------------------------
            obs = observe(tr.u, psi_s, psid_s, prob.args)
            row, ax, az = reduce_step(tr.t, tr.u, obs, fs, options.spectrum, clearance, read_diagnostics(prob.args),
                                      st.dwell_s - settle_s)
            for key, v in row.items():
                state.rows[key].append(np.asarray(v, dtype=float))
            state.spec_x.append(ax)
            state.spec_z.append(az)
            for key, v in saved_series(tr.t, tr.u, obs, psid_s, decim, clearance, k).items():
                state.ts[key].append(v)
            for key in COUNTED_STATS:
                state.stats[key] += tr.stats[key]
            state.stats["wall_time_s"] += wall
            state.step_wall.append(wall)
            uf = tr.final
            end, begin = split_state(uf), split_state(u)
            state.friction_work.append(float(end.friction_work - begin.friction_work))
            state.other_work.append(float(end.other_work - begin.other_work))
            # ---- hand-over ------------------------------------------------------------
            state.psi = math.fmod(psi_end, TWO_PI * 1e6)
            state.t = t0 + st.dwell_s
            state.u = uf.copy()
            state.next_step = k + 1
            prev_end_omega = TWO_PI * st.end_speed_hz
            if checkpoint:
                state.save(checkpoint, chash)
            if bar is not None:
                cf = row["contact_fraction"]
                bar.set_postfix_str(f"{st.speed_hz:.4f} Hz {st.direction} contact "
                                    + " ".join(f"{c:.0%}" for c in cf))
                bar.update(1)
            if callback is not None:
                callback(k, len(steps), st, row["contact_fraction"])
    except DivergenceError as exc:
        exc.partial = build_dataset(chain, steps, options, state, f1_f2(state, options, steps), case_name,
                                    case_attrs) if state.next_step > 0 else None
        raise
    finally:
        if bar is not None:
            bar.close()
    return build_dataset(chain, steps, options, state, f1_f2(state, options, steps), case_name, case_attrs)


def _segments(st: SpeedStep, prev_omega: float | None, fs: float) -> tuple[list[tuple[float, float, float]], bool]:
    """The drive segments (duration [s], start speed [rad/s], acceleration [rad/s²]) of a
    step, and whether it starts with an impulsive speed change: with ``transition_s`` a
    ramp from ``prev_omega`` (rounded to whole output intervals, at least one) comes first."""
    om, alpha = TWO_PI * st.speed_hz, TWO_PI * st.acceleration_hz_per_s
    if prev_omega is None or prev_omega == om:
        return [(st.dwell_s, om, alpha)], False
    if st.transition_s <= 0:
        return [(st.dwell_s, om, alpha)], True
    tau = max(1, round(st.transition_s * fs)) / fs
    return [(tau, prev_omega, (om - prev_omega) / tau), (st.dwell_s - tau, om, alpha)], False


def _integrate(prob, t0: float, psi0: float, u: np.ndarray, segments, fs: float, options: RunOptions,
               chain: DiscChain, st: SpeedStep):
    """Integrate the drive segments one after the other; returns the joined trajectory (as
    one :class:`~drillwhirl.integrate.solver.Trajectory`), the drive angle and rate at its
    samples and the drive angle at the end."""
    ts, us, psis, psids = [], [], [], []
    stats: dict = {}
    t, psi, tr = t0, psi0, None
    for duration, om, alpha in segments:
        dyn.set_drive(prob.args, t, psi, om, alpha)
        tr = solve(prob, t, u, duration, fs, options.solver)
        if tr.status != 0:
            raise _divergence(tr, chain, st, t)
        p, w = _drive_at(tr.t, t, psi, om, alpha)
        ts.append(tr.t)
        us.append(tr.u)
        psis.append(p)
        psids.append(w)
        for key, v in tr.stats.items():
            stats[key] = stats.get(key, 0) + v if key in COUNTED_STATS else v
        psi, _ = _drive_at(t + duration, t, psi, om, alpha)
        t, u = t + duration, tr.final
    if len(segments) > 1:
        tr = replace(tr, t=np.concatenate(ts), u=np.concatenate(us), stats=stats, n_done=sum(x.size for x in ts))
    return tr, np.concatenate(psis), np.concatenate(psids), psi


def f1_f2(state: SweepState, options: RunOptions, steps) -> tuple[np.ndarray, np.ndarray]:
    """Frequency grids of the stored spectra (all steps share them when dwells are equal)."""
    dw = steps[0].dwell_s
    n_samples, _ = divmod(int(round(dw * options.samples_per_s)), 1)
    i0 = min(int(math.ceil(options.spectrum.settle_fraction * n_samples)), n_samples - 8)
    return frequency_grids(n_samples - max(i0, 0), options.samples_per_s, options.spectrum)


def _divergence(tr, chain: DiscChain, st: SpeedStep, t_start: float) -> DivergenceError:
    p = split_state(tr.final)
    t = tr.stats.get("t_reached_s", t_start)
    hint = f"at {st.speed_hz:g} Hz; {STATUS_TEXT.get(tr.status, 'failure')}; try a smaller time step or tolerance"
    for part, name in ((p.x, "x"), (p.y, "y"), (p.theta, "theta"), (p.vx, "x velocity"), (p.vy, "y velocity"),
                       (p.theta_rate, "theta velocity")):
        bad = ~np.isfinite(part)
        if bad.any():
            i = int(np.flatnonzero(bad)[0])
            return DivergenceError(t, i + 1, name, float(part[i]), hint)
    rho = np.hypot(p.x, p.y) / np.asarray(chain.clearance)
    i = int(np.argmax(rho))
    return DivergenceError(t, i + 1, "radius/clearance", float(rho[i]), hint)
