"""Run a speed programme on a disc chain: state hand-over, spectra per step, checkpoints.

The runner integrates one :class:`~drillwhirl.sweep.programme.SpeedStep` at a time with
the generic integrators, carrying the state from step to step (and from the run-up into
the run-down).  At a step change of the drive speed by ΔΩ the drive acceleration is an
impulse ΔΩ δ(t); integrating the equations of motion across it leaves x, y, ẋ, ẏ and the
*absolute* spin Ψ̇+θ̇ of every disc unchanged, so θ̇ jumps by −ΔΩ (the discs are
connected to the drive by springs, not rigidly).  Ψ itself is continuous.

After each step the runner reduces the samples of the analysed part (after the settling
fraction) to per-step quantities and keeps a decimated copy of the time series; with a
checkpoint path it writes everything done so far atomically, so an interrupted run can
resume from its last completed step.
"""
from __future__ import annotations

import hashlib
import json
import math
import os
import time as _time
from dataclasses import asdict, replace

import numpy as np

from ..errors import DivergenceError, InputError
from ..integrate.solver import STATUS_TEXT, solve
from ..model import dynamics as dyn
from ..model.chain import DiscChain
from ..model.initial import initial_state
from ..model.layout import split_state
from ..model.observe import observe
from ..model.stability import auto_time_step
from ..spectrum.averaged import averaged_spectra, frequency_grids, peak_frequency
from .options import RunOptions
from .reductions import STEP_VARS
from .programme import SpeedStep

TWO_PI = 2.0 * math.pi


def _config_hash(chain: DiscChain, steps, options: RunOptions, u0: np.ndarray) -> str:
    h = hashlib.sha256()
    for k in ("mass", "eccentric_mass", "eccentricity", "phase", "polar_inertia", "lateral_damping",
              "torsional_damping", "radius", "clearance", "lateral_stiffness", "torsional_stiffness"):
        h.update(np.ascontiguousarray(getattr(chain, k), dtype=np.float64).tobytes())
    h.update(json.dumps(asdict(chain.contact), sort_keys=True).encode())
    h.update(json.dumps([asdict(s) for s in steps], sort_keys=True).encode())
    h.update(json.dumps(options.to_dict(), sort_keys=True, default=str).encode())
    h.update(np.ascontiguousarray(u0).tobytes())
    return h.hexdigest()


class SweepState:
    """Everything a sweep has produced so far; serialisable for checkpoints."""

    def __init__(self, n_disc: int, n_state: int):
        self.next_step = 0
        self.t = 0.0
        self.psi = 0.0
        self.u: np.ndarray | None = None
        self.rows: dict[str, list] = {k: [] for k in STEP_VARS}
        self.spec_x: list[np.ndarray] = []
        self.spec_z: list[np.ndarray] = []
        self.ts: dict[str, list] = {k: [] for k in ("time", "x", "y", "theta", "rho", "speed", "step")}
        self.stats = {"accepted_steps": 0, "rejected_steps": 0, "rhs_evaluations": 0, "located_events": 0,
                      "wall_time_s": 0.0}
        self.step_wall: list[float] = []
        self.friction_work: list[float] = []
        self.other_work: list[float] = []

    # -- checkpoint I/O ---------------------------------------------------------------
    # A checkpoint is a folder: one small file per completed step (its reductions,
    # spectra and decimated series) and ``state.npz`` (where to continue).  Both are
    # written under a temporary name and renamed, so the folder is always consistent;
    # the cost per step does not grow with the length of the run.
    def _step_payload(self, k: int) -> dict:
        out = {"row_" + key: np.asarray(v[k]) for key, v in self.rows.items()}
        out["spec_x"] = np.asarray(self.spec_x[k])
        out["spec_z"] = np.asarray(self.spec_z[k])
        for key, v in self.ts.items():
            out["ts_" + key] = np.asarray(v[k])
        out["extra"] = np.array([self.step_wall[k], self.friction_work[k], self.other_work[k]])
        return out

    def save(self, path: str, config_hash: str) -> None:
        os.makedirs(path, exist_ok=True)
        k = self.next_step - 1
        if k >= 0:
            _atomic_npz(os.path.join(path, f"step_{k:06d}.npz"), self._step_payload(k))
        meta = json.dumps({"config_hash": config_hash, "stats": self.stats})
        _atomic_npz(os.path.join(path, "state.npz"),
                    {"u": self.u, "scalars": np.array([self.next_step, self.t, self.psi]),
                     "meta": np.frombuffer(meta.encode(), dtype=np.uint8)})

    @classmethod
    def load(cls, path: str, n_disc: int, n_state: int, config_hash: str) -> "SweepState | None":
        sp = os.path.join(path, "state.npz")
        if not os.path.isfile(sp):
            return None
        with np.load(sp) as z:
            meta = json.loads(bytes(z["meta"]).decode())
            if meta["config_hash"] != config_hash:
                raise InputError("--resume", path, "the checkpoint belongs to a different case or options; "
                                 "remove it or run without --resume")
            st = cls(n_disc, n_state)
            st.u = z["u"].copy()
            nxt, st.t, st.psi = z["scalars"]
            st.next_step = int(nxt)
            st.stats = meta["stats"]
        for k in range(st.next_step):
            with np.load(os.path.join(path, f"step_{k:06d}.npz")) as z:
                for key in st.rows:
                    st.rows[key].append(z["row_" + key].copy())
                st.spec_x.append(z["spec_x"].copy())
                st.spec_z.append(z["spec_z"].copy())
                for key in st.ts:
                    st.ts[key].append(z["ts_" + key].copy())
                w, fw, ow = z["extra"]
                st.step_wall.append(float(w))
                st.friction_work.append(float(fw))
                st.other_work.append(float(ow))
        return st


def _atomic_npz(path: str, arrays: dict) -> None:
    tmp = f"{path}.tmp-{os.getpid()}"
    with open(tmp, "wb") as fh:
        np.savez(fh, **arrays)
        fh.flush()
        os.fsync(fh.fileno())
    os.replace(tmp, path)


def _drive_at(t, t0, psi0, om0, alpha):
    tau = t - t0
    return psi0 + om0 * tau + 0.5 * alpha * tau * tau, om0 + alpha * tau


def _count_onsets(fn: np.ndarray) -> np.ndarray:
    on = fn > 0
    return np.sum(on[1:] & ~on[:-1], axis=0)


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
    from .dataset import build_dataset

    options = options or RunOptions()
    if not steps:
        raise InputError("sweep", "[]", "at least one speed step")
    n = chain.n
    if options.solver.method == "rk4" and options.solver.dt is None:   # 'auto': the model's safe step
        f_top = max(max(s.speed_hz, s.end_speed_hz) for s in steps)
        options = replace(options, solver=replace(options.solver, dt=auto_time_step(chain, f_top)))
    f_scale = max(max(abs(s.speed_hz), abs(s.end_speed_hz)) for s in steps)
    f_scale *= max(1.0, float(np.max(np.asarray(chain.radius) / np.asarray(chain.clearance))))
    prob = dyn.make_problem(chain, frequency_hz=f_scale, max_radius_factor=options.max_radius_factor)
    if u0 is None:
        u0 = initial_state(chain, steps[0].speed_hz, options.initial, options.initial_offset)
    u0 = np.asarray(u0, dtype=float)
    chash = _config_hash(chain, steps, options, u0)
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
        from tqdm import tqdm
        bar = tqdm(total=len(steps), initial=state.next_step, unit="step", dynamic_ncols=True, leave=False)
    callback = progress if callable(progress) else None

    prev_end_omega = None
    if state.next_step > 0:
        prev_end_omega = TWO_PI * steps[state.next_step - 1].end_speed_hz
    try:
        for k in range(state.next_step, len(steps)):
            st = steps[k]
            om = TWO_PI * st.speed_hz
            alpha = TWO_PI * st.acceleration_hz_per_s
            u = state.u.copy()
            if prev_end_omega is not None and om != prev_end_omega:
                split_state(u).theta_rate[:] -= om - prev_end_omega    # impulse: absolute spin continuous
            dyn.set_drive(prob.args, state.t, state.psi, om, alpha)
            w0 = _time.perf_counter()
            tr = solve(prob, state.t, u, st.dwell_s, fs, options.solver)
            wall = _time.perf_counter() - w0
            if tr.status != 0:
                raise _divergence(tr, chain, st, state.t)
            t0 = state.t
            # ---- per-step reductions --------------------------------------------------
            psi_s, psid_s = _drive_at(tr.t, t0, state.psi, om, alpha)
            obs = observe(tr.u, psi_s, psid_s, prob.args)
            n_keep = tr.t.size
            i0 = min(int(math.ceil(options.spectrum.settle_fraction * n_keep)), n_keep - 8)
            sl = slice(max(i0, 0), n_keep)
            parts = split_state(tr.u)
            xs, ys = parts.x[sl], parts.y[sl]
            f1, ax, f2, az = averaged_spectra(xs, ys, fs, options.spectrum)
            dmin = 2.0 * (f1[1] - f1[0])
            pk = peak_frequency(f2, az, dmin)
            pk1 = peak_frequency(f1, ax, dmin)
            jz = [int(np.argmin(np.abs(f2 - p))) if np.isfinite(p) else 0 for p in pk]
            rho = obs["rho"][sl]
            fn = obs["fn"][sl]
            incontact = fn > 0
            ang = np.unwrap(np.arctan2(ys, xs), axis=0)
            T_an = tr.t[sl][-1] - tr.t[sl][0]
            whirl = (ang[-1] - ang[0]) / (TWO_PI * T_an) if T_an > 0 else np.full(n, np.nan)
            n_in = incontact.sum(axis=0)
            slip_sum = np.where(incontact, np.abs(obs["vrel"][sl]), 0.0).sum(axis=0)
            slip_mean = np.where(n_in > 0, slip_sum / np.maximum(n_in, 1), np.nan)
            spin = obs["spin"][sl] / TWO_PI
            fpow = obs["ft"] * obs["vrel"]
            row = {
                "contact_fraction": incontact.mean(axis=0),
                "peak_hz": pk,
                "peak_onesided_hz": pk1,
                "peak_amplitude_m": az[np.arange(n), jz],
                "whirl_hz": whirl,
                "rho_mean_over_clearance": rho.mean(axis=0) / clearance,
                "rho_max_over_clearance": rho.max(axis=0) / clearance,
                "rho_min_over_clearance": rho.min(axis=0) / clearance,
                "max_normal_force_n": fn.max(axis=0),
                "mean_normal_force_n": fn.mean(axis=0),
                "slip_mean_m_per_s": slip_mean,
                "spin_mean_hz": spin.mean(axis=0),
                "spin_min_hz": spin.min(axis=0),
                "spin_max_hz": spin.max(axis=0),
                "friction_power_max_w": fpow.max(axis=0),
                "contact_onsets": _count_onsets(fn).astype(float),
            }
            for key, v in row.items():
                state.rows[key].append(np.asarray(v, dtype=float))
            state.spec_x.append(ax)
            state.spec_z.append(az)
            sel = slice(decim - 1, n_keep, decim)
            state.ts["time"].append(tr.t[sel])
            state.ts["x"].append(parts.x[sel])
            state.ts["y"].append(parts.y[sel])
            state.ts["theta"].append(parts.theta[sel])
            state.ts["rho"].append(obs["rho"][sel] / clearance)
            state.ts["speed"].append(psid_s[sel] / TWO_PI)
            state.ts["step"].append(np.full(tr.t[sel].size, k, dtype=np.int64))
            for key in ("accepted_steps", "rejected_steps", "rhs_evaluations", "located_events"):
                state.stats[key] += tr.stats[key]
            state.stats["wall_time_s"] += wall
            state.step_wall.append(wall)
            uf = tr.final
            end, begin = split_state(uf), split_state(u)
            state.friction_work.append(float(end.friction_work - begin.friction_work))
            state.other_work.append(float(end.other_work - begin.other_work))
            # ---- hand-over ------------------------------------------------------------
            state.psi, _ = _drive_at(t0 + st.dwell_s, t0, state.psi, om, alpha)
            state.psi = math.fmod(state.psi, TWO_PI * 1e6)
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
