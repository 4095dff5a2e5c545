r"""Excitation orders: which multiples of the rotary speed drive which modes.

A mode of frequency :math:`f_n` (Hz) excited at ``order`` times the rotary speed is
critical at

.. math::

    N_c = \frac{60\,f_n}{\text{order}} \quad\text{rpm}.

The orders of the critical-speed analysis:

* **lateral 1x** -- mass unbalance (bent or eccentric components) and forward synchronous
  whirl;
* **lateral** :math:`n_b` **x** -- blade pass: a bit or stabiliser with :math:`n_b` blades
  (each distinct blade count of the assembly, ``blades`` of the bit and the stabilisers);
* **axial 3x** -- a roller-cone (tricone) bit's three cones (``[model] tricone = true`` or
  ``--tricone``);
* **torsional 1x** -- once per revolution.
"""
from __future__ import annotations

from dataclasses import dataclass

from ..bha.bha import Bha

__all__ = ["MOTIONS", "Excitation", "excitations"]

#: Kinds of motion, in the order of the outputs.
MOTIONS = ("lateral", "axial", "torsional")


@dataclass(frozen=True)
class Excitation:
    """An excitation: the ``motion`` it drives, its ``order`` (multiple of the rotary
    speed) and where it comes from."""

    motion: str
    order: int
    source: str

    @property
    def label(self) -> str:
        return f"{self.motion} {self.order}x ({self.source})"


def excitations(bha: Bha, tricone: bool | None = None) -> tuple[Excitation, ...]:
    """The excitations of ``bha`` (see the module docstring); ``tricone`` overrides
    ``[model] tricone``."""
    out = [Excitation("lateral", 1, "mass unbalance")]
    by_count: dict[int, list[str]] = {}
    for c in bha.components:
        if c.blades is not None and c.blades > 1:
            names = by_count.setdefault(int(c.blades), [])
            what = "bit" if c.kind == "bit" else "stabilisers"
            if what not in names:
                names.append(what)
    for n in sorted(by_count):
        out.append(Excitation("lateral", n, f"blade pass: {', '.join(by_count[n])}"))
    if bha.model.tricone if tricone is None else tricone:
        out.append(Excitation("axial", 3, "tricone bit"))
    out.append(Excitation("torsional", 1, "once per revolution"))
    return tuple(out)
