"""The report of a reproduction, from the result files alone.

:func:`write_report` reads ``OUT/data`` (the sweeps, the beam and the maps that
:func:`drillwhirl.report.reproduce.reproduce` wrote), builds every claim with its criteria
(:mod:`drillwhirl.report.claims`) and writes ``report.md``, ``report.html`` and
``claims.json`` (each claim with its criteria, measured values, allowed values, how they
were derived and the computed status).  It runs no dynamics, so the whole reporting path
can be driven by small synthetic Datasets.

Files read (absent ones leave their claims out, or mark them not checkable):
``two_disc_mode1.nc``, ``two_disc_mode2.nc``, ``two_disc_mode2_low.nc``, ``string_mode*.nc``,
``beam.nc``, ``map_string.nc``, ``map_two_disc_rest.nc``, ``map_two_disc_backward.nc``,
``map_two_disc_inclination.nc`` (with its static bound) and
``table2_modes.json``.
"""
from __future__ import annotations

import json
import time
from pathlib import Path

import numpy as np

from ..netcdf import open_dataset
from . import claims as C
from .claims_incline import BOUND_VAR, inclination_claims
from .notes import data_notes
from .render import html_page, markdown

__all__ = ["ERRATA", "TITLE", "write_report"]

TITLE = "drillwhirl — reproduction of the reference study"

#: The paper's errata that are read off the equations (no numbers of ours in them).
ERRATA = (
    "Eq. 3 lacks the factor 1/2 on the polar-inertia term; Eq. 11 lacks the drive-acceleration term (J+me²)Ψ̈ and "
    "prints (Ψ̈+θ̇₂)² for (Ψ̇+θ̇₂)²; Eq. 13 has the wrong sign in the orbit term; Eq. 15–17 push the disc along "
    "+t̂ — friction must oppose slip (F_t = −μ_d tanh(V_rel/V_0) F_n) or backward whirl never develops; "
    "Eq. 14 lets the wall pull (F_n is clipped at 0 here).",
    "Table 3: G is printed in N/m (read as Pa); k_c = 10 k_1n and the disc masses are not given — the five-"
    "stabiliser model is reduced from the finite-element string instead.",
)


def _open(path: Path):
    return open_dataset(path) if path.is_file() else None


def build_claims(data: Path) -> tuple[list, dict]:
    """Every claim from the files in ``data``, and the two-disc sweep summaries."""
    sw = {k: _open(data / f"{k}.nc") for k in ("two_disc_mode1", "two_disc_mode2", "two_disc_mode2_low")}
    claims, summaries = [], {}
    if sw["two_disc_mode1"] is not None:
        claims += C.two_disc_claims(sw["two_disc_mode1"], sw["two_disc_mode2"], sw["two_disc_mode2_low"])
        summaries = {k: C.sweep_summary(v) for k, v in sw.items() if v is not None}
    bds = _open(data / "beam.nc")
    if bds is not None:
        claims += C.beam_claims(bds)
    strings = {p.stem: open_dataset(p) for p in sorted(data.glob("string_mode*.nc"))}
    claims += C.string_claims(strings, bds)
    maps = {k: _open(data / f"{k}.nc") for k in ("map_string", "map_two_disc_rest", "map_two_disc_backward")}
    if all(v is not None for v in maps.values()):
        claims += C.map_claims(maps["map_string"], maps["map_two_disc_rest"], maps["map_two_disc_backward"])
    inc = _open(data / "map_two_disc_inclination.nc")
    if inc is not None and BOUND_VAR in inc:
        claims += inclination_claims(inc, inc[BOUND_VAR].values)
    return claims, summaries


def _table2(data: Path) -> list:
    f = data / "table2_modes.json"
    if not f.is_file():
        return []
    modes = json.loads(f.read_text())
    return [("Table 2 — natural frequencies (no contact)",
             ["mode", "lateral (Hz)", "lateral shape", "torsional (Hz)", "torsional shape"],
             [[str(k + 1), f"{modes['lateral_hz'][k]:.4f}", str(np.round(modes["lateral_shapes"][k], 4).tolist()),
               f"{modes['torsional_hz'][k]:.4f}", str(np.round(modes["torsional_shapes"][k], 4).tolist())]
              for k in range(len(modes["lateral_hz"]))])]


def _defaults_text(data: Path) -> str:
    ds = _open(data / "two_disc_mode1.nc")
    if ds is None:
        return ""
    return (f" Friction μ_d = {float(ds.attrs['friction_coefficient']):g} and V_0 = "
            f"{float(ds.attrs['slip_velocity_m_per_s']):g} m/s are our defaults (the paper gives neither).")


def write_report(out: str | Path, *, quick: bool = False, runs: list[dict] | None = None,
                 run_warnings: list[str] | None = None, figures: list | None = None,
                 started: float | None = None) -> list:
    """Write ``report.md``, ``report.html`` and ``claims.json`` into ``out`` from ``out/data``.

    Parameters
    ----------
    runs : list of dict, optional
        One row per run for the "Runs" table (``label``, ``steps``, ``wall_s``, ``integrator_steps``).
    run_warnings : list of str, optional
        Warnings of the runs, listed among the notes.
    figures : list of (caption, path), optional
        Figures to show (paths under ``out``).
    started : float, optional
        ``time.perf_counter()`` at the start of the reproduction (for the wall time).

    Returns
    -------
    list of Claim
    """
    out = Path(out)
    data = out / "data"
    claims, summaries = build_claims(data)
    tables = _table2(data)
    if runs:
        tables.append(("Runs", ["run", "speed steps", "wall (s)", "integrator steps"],
                       [[r["label"], str(r["steps"]), f"{r['wall_s']:.1f}", str(r["integrator_steps"])] for r in runs]))
    wall = time.perf_counter() - started if started is not None else float("nan")
    intro = [f"Generated by drillwhirl reproduce{' --quick (coarse speed steps)' if quick else ''} in {wall:.0f} s. "
             "Every number below is read from the result files in data/; every status follows from the criteria "
             "listed under it." + _defaults_text(data)]
    notes = list(ERRATA) + data_notes(claims) + [f"Warning raised by the run {w}" for w in (run_warnings or [])]
    figs = list(figures or [])
    (out / "report.md").write_text(markdown(TITLE, intro, tables, claims, figs, notes, out))
    (out / "report.html").write_text(html_page(TITLE, intro, tables, claims, figs, notes))
    (out / "claims.json").write_text(json.dumps({"claims": [c.as_dict() for c in claims], "summaries": summaries,
                                                 "quick": quick}, indent=2, default=float))
    return claims
