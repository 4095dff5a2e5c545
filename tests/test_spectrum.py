"""The averaged spectra (``spectrum.averaged``): Welch's estimate as SciPy defines it, and
the amplitudes and signs the module docstring promises.

``averaged_spectra`` takes one two-sided Welch estimate of [x, z] and folds the real x's
half; the reference here is the definition, SciPy's ``welch`` of x (one-sided) and of
z = x + i y (two-sided) called separately.  The fold must agree to round-off for even and
odd FFT lengths (the bin fs/2 exists only for an even one and is not doubled)."""
from __future__ import annotations

import numpy as np
import pytest
from scipy import signal

from drillwhirl.spectrum.averaged import SpectrumOptions, averaged_spectra, peak

FS = 20.0


def _reference(x, y, opts):
    n = x.shape[0]
    nper = min(opts.segment_length(n), n)
    kw = dict(fs=FS, window="hann", nperseg=nper, noverlap=int(nper * opts.overlap), nfft=nper * opts.pad,
              detrend="constant", scaling="spectrum", axis=0)
    f1, px = signal.welch(x, return_onesided=True, **kw)
    f2, pz = signal.welch(x + 1j * y, return_onesided=False, **kw)
    ax = np.sqrt(2.0 * px)
    ax[0] = np.sqrt(px[0])
    return f1, ax.T, np.fft.fftshift(f2), np.sqrt(np.fft.fftshift(pz, axes=0)).T, nper * opts.pad


@pytest.mark.parametrize("n, opts", [(5000, SpectrumOptions()), (5001, SpectrumOptions(pad=3, n_segments=3)),
                                     (777, SpectrumOptions(pad=1, n_segments=1)),
                                     (777, SpectrumOptions(pad=1, n_segments=3, overlap=0.3))])
def test_averaged_spectra_are_scipys_welch(n, opts):
    rng = np.random.default_rng(n)
    t = np.arange(n) / FS
    x = np.c_[np.cos(2 * np.pi * 1.3 * t) + 0.1 * rng.standard_normal(n), rng.standard_normal(n) + 0.01]
    y = np.c_[np.sin(2 * np.pi * 1.3 * t), rng.standard_normal(n)]
    f1, ax, f2, az = averaged_spectra(x, y, FS, opts)
    g1, bx, g2, bz, nfft = _reference(x, y, opts)
    assert f1.shape == g1.shape and f2.shape == g2.shape
    np.testing.assert_array_equal(f1, g1)
    np.testing.assert_array_equal(f2, g2)
    np.testing.assert_allclose(ax, bx, rtol=0, atol=1e-14 * bx.max())
    np.testing.assert_allclose(az, bz, rtol=0, atol=1e-14 * bz.max())


def test_odd_and_even_fft_lengths_are_both_covered():
    cases = test_averaged_spectra_are_scipys_welch.pytestmark[0].args[1]
    parities = {min(o.segment_length(n), n) * o.pad % 2 for n, o in cases}
    assert parities == {0, 1}


@pytest.mark.parametrize("sense", [1.0, -1.0])
def test_circular_orbit_peaks_at_its_amplitude_with_the_sign_of_its_whirl(sense):
    """z = a e^{±iωt}: one peak of height a at ±f in the full spectrum, and x = a cos ωt a
    one-sided peak of height a (within the log-parabola's 0.3 % for a Hann window)."""
    a, f = 2.5e-3, 1.2345
    t = np.arange(10000) / FS
    x = a * np.cos(2 * np.pi * f * t)
    y = sense * a * np.sin(2 * np.pi * f * t)
    f1, ax, f2, az = averaged_spectra(x[:, None], y[:, None], FS, SpectrumOptions())
    fz, hz = peak(f2, az)
    fx, hx = peak(f1, ax, min_abs_hz=0.05)
    assert fz[0] == pytest.approx(sense * f, abs=1e-3 * f)
    assert hz[0] == pytest.approx(a, rel=3e-3)
    assert fx[0] == pytest.approx(f, abs=1e-3 * f)
    assert hx[0] == pytest.approx(a, rel=3e-3)
