"""Averaged (Welch) spectra of the lateral response, one-sided and full (two-sided).

For a speed step the samples after the settling fraction are cut into ``n_segments``
overlapping segments, each detrended (mean removed), Hann-windowed and zero-padded; the
periodograms are averaged (Welch's method, ``scipy.signal.welch``, one two-sided call
for x and z together).

* One-sided amplitude spectrum of x, as in the paper:  A_x(f) = sqrt(2 P_xx(f))  [m]
  (a sinusoid of amplitude a gives a peak of height a).
* Full spectrum of the complex orbit z = x + i y:  A_z(f) = sqrt(P_zz(f)), f ∈ (−fs/2, fs/2)
  [m].  A circular orbit z = a e^{iωt} gives one peak of height a at f = ω/2π: positive
  for forward whirl (with the spin), negative for backward whirl.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import signal

from ..schema import Validated, option


@dataclass(frozen=True)
class SpectrumOptions(Validated):
    """How a step's spectrum is estimated; the spectrum part of ``[run]``.

    Attributes
    ----------
    settle_fraction : float
        Fraction of each dwell discarded as transient before analysis (0 ≤ s < 1).
    n_segments : int
        Number of averaged segments (≥ 1) (``segments`` in case files).
    overlap : float
        Overlap of consecutive segments (0 ≤ overlap < 1).
    pad : int
        Zero-padding factor of each segment (≥ 1): finer frequency grid, same resolution.
    max_hz : float, optional
        Highest |f| kept in the stored spectra (default: Nyquist).
    """

    TABLE = "run"

    settle_fraction: float = option("float", "1", "part of each dwell discarded before analysis", default=0.5,
                                    lo=0, hi=1, hi_open=True)
    n_segments: int = option("int", "1", "averaged spectrum segments", default=4, key="segments", lo=1)
    overlap: float = option("float", "1", "segment overlap", default=0.5, lo=0, hi=1, hi_open=True)
    pad: int = option("int", "1", "zero-padding factor of each segment", default=2, lo=1, in_files=False)
    max_hz: float | None = option("float", "Hz", "highest |f| kept in the stored spectra (default: Nyquist)",
                                  default=None, lo=0, lo_open=True, in_files=False)

    def segment_length(self, n_samples: int) -> int:
        """Samples per segment so that ``n_segments`` overlapping segments fill the window."""
        return max(8, int(n_samples / (1 + (self.n_segments - 1) * (1 - self.overlap))))

    def resolution_hz(self, dwell_s: float) -> float:
        """Frequency resolution 1/T_segment [Hz] for a dwell of ``dwell_s`` seconds."""
        window = dwell_s * (1 - self.settle_fraction)
        return (1 + (self.n_segments - 1) * (1 - self.overlap)) / window


def frequency_grids(n_samples: int, fs: float, opts: SpectrumOptions) -> tuple[np.ndarray, np.ndarray]:
    """One-sided and full (ascending, signed) frequency grids [Hz] for a window of
    ``n_samples`` samples at ``fs`` Hz, truncated to ``opts.max_hz``."""
    nper = opts.segment_length(n_samples)
    nfft = nper * opts.pad
    f1 = np.fft.rfftfreq(nfft, 1.0 / fs)
    f2 = np.fft.fftshift(np.fft.fftfreq(nfft, 1.0 / fs))
    if opts.max_hz is not None:
        f1 = f1[f1 <= opts.max_hz]
        f2 = f2[np.abs(f2) <= opts.max_hz]
    return f1, f2


def averaged_spectra(x: np.ndarray, y: np.ndarray, fs: float, opts: SpectrumOptions):
    """Welch-averaged amplitude spectra of each column (disc) of ``x`` and ``z = x + i y``.

    Parameters
    ----------
    x, y : ndarray, shape (n_samples, n_disc)
        Lateral displacements [m] in the analysis window (already past settling).
    fs : float
        Sampling rate [Hz].

    Returns
    -------
    f1, ax : one-sided grid [Hz] and amplitude of x [m], shape (n_disc, n_f1)
    f2, az : full signed grid [Hz] and amplitude of z [m], shape (n_disc, n_f2)
    """
    n = x.shape[0]
    nper = opts.segment_length(n)
    nper = min(nper, n)
    nover = int(nper * opts.overlap)
    nfft = nper * opts.pad
    # one two-sided Welch estimate of the columns [x, z]: for the real x, P_xx(−f) = P_xx(f),
    # and the one-sided spectrum is the two-sided one at f ≥ 0 with every bin but f = 0 (and
    # f = fs/2 for an even nfft) doubled -- what welch(return_onesided=True) computes.  One
    # call instead of two: its fixed cost (~3 ms) was a third of a two-disc speed step's
    nd = x.shape[1]
    both = np.concatenate([x.astype(np.complex128), x + 1j * y], axis=1)
    f2, pb = signal.welch(both, fs=fs, window="hann", nperseg=nper, noverlap=nover, nfft=nfft,
                          detrend="constant", scaling="spectrum", axis=0, return_onesided=False)
    n1 = nfft // 2 + 1
    f1 = np.abs(f2[:n1])            # (the bin fs/2 of an even nfft is listed as −fs/2)
    px = pb[:n1, :nd].copy()
    px[1:n1 - 1 if nfft % 2 == 0 else n1] *= 2.0
    f2 = np.fft.fftshift(f2)
    pz = np.fft.fftshift(pb[:, nd:], axes=0)
    ax = np.sqrt(2.0 * px)
    ax[0] = np.sqrt(px[0])
    az = np.sqrt(pz)
    if opts.max_hz is not None:
        k1 = f1 <= opts.max_hz
        k2 = np.abs(f2) <= opts.max_hz
        f1, ax, f2, az = f1[k1], ax[k1], f2[k2], az[k2]
    return f1, ax.T, f2, az.T


def peak(freq: np.ndarray, amp: np.ndarray, min_abs_hz: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """Frequency [Hz] and amplitude of the largest peak of each row of ``amp``, both refined
    by the parabola through the log-amplitudes of the three bins around the maximum.

    A Hann-windowed line between two bins is read up to ~4 % low at the nearest bin
    (scalloping; 2x zero-padding); the vertex of the log-parabola (exact for a Gaussian
    window, within ~0.3 % for Hann) recovers both its frequency and its height.  Bins with
    |f| < ``min_abs_hz`` are ignored (removes the static offset).  Rows without a positive
    bin give NaN."""
    amp = np.atleast_2d(amp)
    f_out = np.full(amp.shape[0], np.nan)
    a_out = np.full(amp.shape[0], np.nan)
    mask = np.abs(freq) >= min_abs_hz
    idx_all = np.flatnonzero(mask)
    df = freq[1] - freq[0] if freq.size > 1 else 0.0
    for r in range(amp.shape[0]):
        a = amp[r, idx_all]
        if a.size == 0 or not np.any(a > 0):
            continue
        j = idx_all[int(np.argmax(a))]
        f, height = freq[j], amp[r, j]
        if 0 < j < freq.size - 1 and amp[r, j - 1] > 0 and amp[r, j + 1] > 0:
            la, lb, lc = np.log(amp[r, j - 1]), np.log(amp[r, j]), np.log(amp[r, j + 1])
            den = la - 2 * lb + lc
            if den < 0:
                shift = 0.5 * (la - lc) / den
                f = f + shift * df
                height = float(np.exp(lb - 0.25 * (la - lc) * shift))
        f_out[r], a_out[r] = f, height
    return f_out, a_out


def peak_frequency(freq: np.ndarray, amp: np.ndarray, min_abs_hz: float = 0.0) -> np.ndarray:
    """Frequency of the largest peak of each row of ``amp`` [Hz] (see :func:`peak`)."""
    return peak(freq, amp, min_abs_hz)[0]
