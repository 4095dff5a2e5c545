"""Modal analysis of the linearised chain without contact, and mode tuning.

Lateral (same in x and y):    K φ = ω² diag(M + m) φ
Torsional:                    K_t φ = ω² diag(J + m e²) φ

(the inertial lateral-torsional coupling through the eccentric mass vanishes when the
chain is linearised about the centred, non-rotating state; this is the paper's Table 2).

Mode tuning (:func:`tune_to_mode`): the unbalance force on disc i at speed Ω is
m_i e_i Ω² e^{i(Ωt + φ_i)}.  Its modal force on mass-normalised mode r is
f_r = Σ_i φ_{r,i} m_i e_i e^{iφ_i}; by M-orthogonality a force pattern proportional
to M φ_n excites mode n alone.  So m_i e_i ∝ |M_i φ_{n,i}| and φ_i = 0 or π by the
sign of φ_{n,i}, with the total unbalance Σ m_i e_i kept.  The eccentric masses m_i stay
as given (so the mass matrix and the mode shapes do not move) and the eccentricities e_i
carry the pattern.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.linalg

from ..errors import InputError
from .chain import DiscChain


@dataclass(frozen=True)
class ChainModes:
    """Natural frequencies [Hz] (ascending) and shapes (columns, max |φ| = 1, largest
    entry positive) of one family of modes."""

    frequency_hz: np.ndarray
    shapes: np.ndarray
    mass_normalised: np.ndarray


def _modes(K: np.ndarray, m: np.ndarray) -> ChainModes:
    w2, v = scipy.linalg.eigh(K, np.diag(m))
    w2 = np.where(np.abs(w2) < 1e-12 * max(1.0, np.abs(w2).max()), 0.0, w2)
    f = np.sign(w2) * np.sqrt(np.abs(w2)) / (2 * math.pi)
    shapes = v.copy()
    for j in range(v.shape[1]):
        k = int(np.argmax(np.abs(v[:, j]) - 1e-9 * np.arange(v.shape[0])))  # first largest
        s = v[k, j]
        shapes[:, j] = v[:, j] / s
        v[:, j] = v[:, j] * np.sign(s)
    return ChainModes(frequency_hz=f, shapes=shapes, mass_normalised=v)


def lateral_modes(chain: DiscChain) -> ChainModes:
    """Lateral modes of the chain (contact off)."""
    return _modes(np.asarray(chain.lateral_stiffness, float), chain.lateral_mass)


def torsional_modes(chain: DiscChain) -> ChainModes:
    """Torsional modes of the chain (θ relative to the drive; drive held)."""
    return _modes(np.asarray(chain.torsional_stiffness, float), chain.torsional_inertia)


def modal_participation(chain: DiscChain) -> np.ndarray:
    """Share of each lateral mode in the unbalance forcing, |f_r| / Σ_s |f_s|."""
    v = lateral_modes(chain).mass_normalised
    force = chain.unbalance * np.exp(1j * np.asarray(chain.phase, float))
    fr = np.abs(v.T @ force)
    tot = fr.sum()
    return fr / tot if tot > 0 else fr


def tune_to_mode(chain: DiscChain, mode: int) -> DiscChain:
    """Chain whose unbalance pattern excites lateral mode ``mode`` (1-based) alone.

    Raises :class:`InputError` when the mode does not exist or a disc that must carry
    unbalance has no eccentric mass.
    """
    n = chain.n
    if not (isinstance(mode, (int, np.integer)) and 1 <= mode <= n):
        raise InputError("excitation.excite_mode", mode, f"an integer mode number from 1 to {n}")
    modes = lateral_modes(chain)
    phi = modes.shapes[:, mode - 1]
    pattern = chain.lateral_mass * phi
    mag = np.abs(pattern)
    mag[mag < 1e-9 * mag.max()] = 0.0
    total = float(np.sum(chain.unbalance))
    if total <= 0:
        raise InputError("discs.eccentric_mass_kg", chain.eccentric_mass.tolist(),
                         "mode tuning needs a total unbalance Σ m e > 0 kg m")
    u = total * mag / mag.sum()
    m = np.asarray(chain.eccentric_mass, float)
    bad = (u > 0) & (m <= 0)
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        raise InputError(f"discs.eccentric_mass_kg[{i}]", float(m[i]),
                         f"> 0 kg: mode {mode} needs unbalance on disc {i + 1}")
    e = np.where(m > 0, u / np.where(m > 0, m, 1.0), 0.0)
    base = float(np.asarray(chain.phase, float)[0])
    ph = np.where(phi >= 0, base, base + math.pi)
    ph = np.where(mag > 0, ph, base)
    return chain.with_(eccentricity=e, phase=np.mod(ph, 2 * math.pi))
