"""Averaged (Welch) spectra of the lateral response: one-sided of x and full (two-sided,
signed) of z = x + i y, whose negative peak marks backward whirl."""
from .averaged import SpectrumOptions, averaged_spectra, frequency_grids, peak_frequency

__all__ = ["SpectrumOptions", "averaged_spectra", "frequency_grids", "peak_frequency"]
