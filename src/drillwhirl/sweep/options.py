"""Run options: how a programme is integrated, sampled and analysed (separate from the
model).  The ``[run]`` table of a case file is the union of the options declared here and
in :class:`~drillwhirl.integrate.solver.SolverOptions` and
:class:`~drillwhirl.spectrum.averaged.SpectrumOptions`, flat."""
from __future__ import annotations

from dataclasses import asdict, dataclass, field, replace

from ..errors import InputError
from ..integrate.solver import SolverOptions
from ..model.initial import KINDS as INITIAL_KINDS
from ..schema import Validated, check_keys, option
from ..spectrum.averaged import SpectrumOptions

__all__ = ["RunOptions"]


@dataclass(frozen=True)
class RunOptions(Validated):
    """Run options, separate from the model.

    Attributes
    ----------
    solver : SolverOptions
        Integrator, tolerances, step.
    samples_per_s : float
        Output rate of the integrator [Hz]; every analysis (spectra, contact fraction)
        uses these samples.  Must exceed twice the highest whirl frequency of interest.
    save_samples_per_s : float
        Rate of the time series kept in the result [Hz] (a decimation of the above).
    spectrum : SpectrumOptions
        Settling fraction, segments, padding.
    initial : str
        'quiescent' or 'backward-whirl' start (see :mod:`drillwhirl.model.initial`).
    initial_offset : float
        Radial offset of a quiescent start [m] (``initial_offset_m``).
    max_radius_factor : float, optional
        A disc farther than this many clearances from the axis stops the run as diverged
        (default 10 with contact, 1e4 without).
    """

    TABLE = "run"

    solver: SolverOptions = field(default_factory=SolverOptions)
    samples_per_s: float = option("float", "Hz", "output rate of the integrator", default=20.0, lo=0, lo_open=True)
    save_samples_per_s: float = option("float", "Hz", "rate of the saved time series", default=2.0, lo=0,
                                       lo_open=True)
    spectrum: SpectrumOptions = field(default_factory=SpectrumOptions)
    initial: str = option("choice", doc="initial state", default="quiescent", choices=INITIAL_KINDS)
    initial_offset: float = option("float", "m", "radial offset of a quiescent start", default=0.0,
                                   key="initial_offset_m", lo=0)
    max_radius_factor: float | None = option("float", "1", "runaway radius in clearances (default 10, 1e4 "
                                             "without wall)", default=None, lo=0, lo_open=True, in_files=False)

    def _check(self, where: str) -> None:
        if self.save_samples_per_s > self.samples_per_s:
            raise InputError(f"{where}.save_samples_per_s", self.save_samples_per_s,
                             f"<= {where}.samples_per_s ({self.samples_per_s:g} Hz)")

    @classmethod
    def table_keys(cls) -> tuple[str, ...]:
        """Every key of the flat ``[run]`` table."""
        return SolverOptions.file_keys() + cls.file_keys() + SpectrumOptions.file_keys()

    @classmethod
    def from_table(cls, table, where: str | None = None, case_kind: str | None = None, **extra) -> "RunOptions":
        """RunOptions from the flat ``[run]`` table (keys of the three option classes)."""
        where = cls.TABLE if where is None else where
        table = {} if table is None else table
        check_keys(table, cls.table_keys(), where)
        part = lambda c: {k: v for k, v in table.items() if k in c.file_keys()}  # noqa: E731
        solver = SolverOptions.from_table(part(SolverOptions), where)
        spectrum = SpectrumOptions.from_table(part(SpectrumOptions), where)
        return super().from_table(part(cls), where, solver=solver, spectrum=spectrum, **extra)

    def to_table(self) -> dict:
        """The flat ``[run]`` table (inverse of :meth:`from_table`)."""
        return {**self.solver.to_table(), **super().to_table(), **self.spectrum.to_table()}

    def override(self, **changes) -> "RunOptions":
        """A copy with ``[run]`` keys replaced (None keeps a value; ``dt_s="auto"`` clears
        the step), validated like a case file."""
        table = self.to_table()
        table.update({k: v for k, v in changes.items() if v is not None})
        api = {"h_max": self.solver.h_max, "max_steps": self.solver.max_steps}
        out = type(self).from_table(table, max_radius_factor=self.max_radius_factor)
        return replace(out, solver=replace(out.solver, **api),
                       spectrum=replace(out.spectrum, pad=self.spectrum.pad, max_hz=self.spectrum.max_hz))

    def to_dict(self) -> dict:
        return asdict(self)
