"""Checkpoints of a sweep: everything a run has produced so far, written after every
completed speed step so that an interrupted run resumes from its last step.

A checkpoint is a folder: one small file per completed step (its reductions, spectra and
decimated series) and ``state.npz`` (where to continue).  Both are written under a
temporary name and renamed, so the folder is always consistent; the cost per step does not
grow with the length of the run.  A checkpoint belongs to one set of inputs
(:func:`config_hash`); resuming with other inputs is refused.
"""
from __future__ import annotations

import hashlib
import json
import os
from dataclasses import asdict

import numpy as np

from ..errors import InputError
from ..model.chain import DiscChain
from .options import RunOptions
from .reductions import SERIES, STEP_VARS

__all__ = ["SweepState", "config_hash"]


def config_hash(chain: DiscChain, steps, options: RunOptions, u0: np.ndarray) -> str:
    """SHA-256 of everything that decides a run's result (chain, steps, options, u0)."""
    h = hashlib.sha256()
    for k in ("mass", "eccentric_mass", "eccentricity", "phase", "polar_inertia", "lateral_damping",
              "torsional_damping", "radius", "clearance", "lateral_stiffness", "torsional_stiffness", "force_x",
              "force_y"):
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
        self.ts: dict[str, list] = {k: [] for k in SERIES}
        self.stats = {"accepted_steps": 0, "rejected_steps": 0, "rhs_evaluations": 0, "located_events": 0,
                      "wall_time_s": 0.0}
        self.step_wall: list[float] = []
        self.friction_work: list[float] = []
        self.other_work: list[float] = []

    # -- checkpoint I/O (see the module docstring) ----------------------------------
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
