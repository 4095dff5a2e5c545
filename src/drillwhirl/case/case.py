"""Case files: the validated description of one study (TOML in, frozen dataclasses out).

A case has a model and study settings:

* a **disc chain** (tables ``[discs]``, ``[lateral_stiffness]``,
  ``[torsional_stiffness]``) — the two-disc paper model is the preset
  ``paper-two-disc``; or a **drill string** (``[string]``, reduced onto stabilisers by
  :mod:`drillwhirl.reduce`) — the preset ``paper-drillstring``;
* ``[contact]``: wall stiffness, dashpot, friction μ_d and regularisation V_0;
* ``[excitation]``: optional ``excite_mode`` (mode tuning);
* ``[sweep]``: the stepped speed programme;
* ``[run]``: integrator and analysis options.

Every key carries its unit in its name; all numbers are SI; speeds are Hz.
"""
from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path

import numpy as np

from ..errors import InputError
from ..integrate.solve import METHODS, SolverOptions
from ..model.chain import ContactLaw, DiscChain, chain_stiffness
from ..spectrum.averaged import SpectrumOptions
from ..sweep.programme import DIRECTIONS, stepped
from ..sweep.runner import RunOptions
from .schema import Field, check_keys, value

TOP_KEYS = ("name", "description", "discs", "lateral_stiffness", "torsional_stiffness", "contact", "excitation",
            "sweep", "run", "string", "stabilisers", "whirl", "map", "hook_load_n")

DISC_FIELDS = (
    Field("mass_kg", "floats", "kg", "disc mass M_i", lo=0, lo_open=True, required=True),
    Field("eccentric_mass_kg", "floats", "kg", "eccentric mass m_i", lo=0, required=True),
    Field("eccentricity_m", "floats", "m", "radius e_i of the eccentric mass", lo=0, required=True),
    Field("phase_rad", "floats", "rad", "angular position φ_i of the eccentric mass", default=None),
    Field("polar_inertia_kg_m2", "floats", "kg m^2", "polar moment of inertia J_i", lo=0, lo_open=True, required=True),
    Field("lateral_damping_n_s_per_m", "floats", "N s/m", "lateral damping c_i", lo=0, required=True),
    Field("torsional_damping_n_m_s_per_rad", "floats", "N m s/rad", "torsional damping c_t,i", lo=0, required=True),
    Field("radius_m", "floats", "m", "disc radius R_i", lo=0, lo_open=True, required=True),
    Field("clearance_m", "floats", "m", "radial clearance δ_i to the wall", lo=0, lo_open=True, required=True),
    Field("names", "names"),
)
LATERAL_FIELDS = (
    Field("ground_n_per_m", "floats", "N/m", "spring of disc i to ground k_i", lo=0),
    Field("coupling_n_per_m", "floats", "N/m", "spring between discs i and i+1 (k_c)", lo=0),
    Field("matrix_n_per_m", "matrix", "N/m", "full symmetric lateral stiffness matrix"),
)
TORSION_FIELDS = (
    Field("ground_n_m_per_rad", "floats", "N m/rad", "spring of disc i to the drive frame (paper k_t1, k_t2)", lo=0),
    Field("coupling_n_m_per_rad", "floats", "N m/rad", "spring between discs i and i+1 (k_tc)", lo=0),
    Field("matrix_n_m_per_rad", "matrix", "N m/rad", "full symmetric torsional stiffness matrix"),
)
CONTACT_FIELDS = (
    Field("enabled", "bool", default=True, doc="false: no wall (linear limit)"),
    Field("stiffness_n_per_m", "float", "N/m", "wall penalty stiffness k_s", lo=0, lo_open=True, default=1e5),
    Field("damping_n_s_per_m", "float", "N s/m", "wall dashpot c_s", lo=0, default=0.1),
    Field("friction_coefficient", "float", "1", "dynamic friction coefficient μ_d", lo=0, hi=5, default=0.3),
    Field("slip_velocity_m_per_s", "float", "m/s", "tanh regularisation speed V_0", lo=0, lo_open=True, default=1e-2),
)
EXCITATION_FIELDS = (Field("excite_mode", "int", "1", "lateral mode excited alone by the unbalance", lo=1),)
SWEEP_FIELDS = (
    Field("start_hz", "float", "Hz", "first drive speed", lo=0, lo_open=True, default=0.096),
    Field("stop_hz", "float", "Hz", "last drive speed", lo=0, lo_open=True, default=0.4),
    Field("step_hz", "float", "Hz", "speed increment", lo=0, lo_open=True, default=0.0016),
    Field("dwell_s", "float", "s", "time at each speed", lo=0, lo_open=True, default=500.0),
    Field("direction", "str", choices=DIRECTIONS, default="up-down"),
)
RUN_FIELDS = (
    Field("method", "str", choices=METHODS, default="rk4"),
    Field("dt_s", "float_or_auto", "s", "time step of rk4 (initial step of adaptive methods)", lo=0, lo_open=True,
          default=None),
    Field("rtol", "float", "1", "relative tolerance (adaptive methods)", lo=0, hi=1, lo_open=True, hi_open=True,
          default=1e-6),
    Field("atol", "float", "1", "absolute tolerance in units of the state scale", lo=0, lo_open=True, default=1e-6),
    Field("samples_per_s", "float", "Hz", "output rate of the integrator", lo=0, lo_open=True, default=20.0),
    Field("save_samples_per_s", "float", "Hz", "rate of the saved time series", lo=0, lo_open=True, default=2.0),
    Field("settle_fraction", "float", "1", "part of each dwell discarded before analysis", lo=0, hi=1, hi_open=True,
          default=0.5),
    Field("segments", "int", "1", "averaged spectrum segments", lo=1, default=4),
    Field("overlap", "float", "1", "segment overlap", lo=0, hi=1, hi_open=True, default=0.5),
    Field("initial", "str", choices=("quiescent", "backward-whirl"), default="quiescent"),
    Field("initial_offset_m", "float", "m", "radial offset of a quiescent start", lo=0, default=0.0),
)


@dataclass(frozen=True)
class SweepSpec:
    """The stepped programme of a case [Hz, s]."""

    start_hz: float = 0.096
    stop_hz: float = 0.4
    step_hz: float = 0.0016
    dwell_s: float = 500.0
    direction: str = "up-down"

    def steps(self):
        return stepped(self.start_hz, self.stop_hz, self.step_hz, self.dwell_s, self.direction)


@dataclass(frozen=True)
class Case:
    """A validated case.  ``chain`` is None for string cases until reduced."""

    name: str
    description: str
    chain: DiscChain | None
    contact: ContactLaw
    excite_mode: int | None
    sweep: SweepSpec
    run: dict
    string: object | None = None
    stabilisers: dict | None = None
    whirl: dict | None = None
    hook_load_n: float | None = None
    source: str = ""
    table: dict = field(default_factory=dict, repr=False)

    @property
    def kind(self) -> str:
        return "string" if self.string is not None else "chain"


def preset_dir():
    return resources.files("drillwhirl.case") / "presets"


def preset_names() -> list[str]:
    return sorted(p.name[:-5] for p in preset_dir().iterdir() if p.name.endswith(".toml"))


def preset_text(name: str) -> str:
    p = preset_dir() / f"{name}.toml"
    if not p.is_file():
        import difflib

        close = difflib.get_close_matches(name, preset_names(), n=1)
        hint = f"did you mean {close[0]!r}? " if close else ""
        raise InputError("CASE", name, f"{hint}a preset ({', '.join(preset_names())}) or a path to a .toml case file")
    return p.read_text()


def read_case_text(name_or_path: str) -> tuple[str, str]:
    """(TOML text, source description) of a preset name or a file path."""
    path = Path(str(name_or_path))
    if path.suffix == ".toml" or path.exists():
        if not path.is_file():
            raise InputError("CASE", str(name_or_path), "an existing .toml case file or a preset name")
        return path.read_text(), str(path)
    return preset_text(str(name_or_path)), f"preset {name_or_path}"


def load_case(name_or_path: str) -> Case:
    """Read and validate a case (preset name or path)."""
    text, source = read_case_text(name_or_path)
    try:
        table = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise InputError("CASE", source, f"valid TOML ({exc})") from None
    return case_from_table(table, source)


def _names(table: dict, n: int, where: str):
    v = table.get("names")
    if v is None:
        return ()
    if not isinstance(v, list) or len(v) != n or not all(isinstance(s, str) for s in v):
        raise InputError(f"{where}.names", v, f"a list of {n} strings")
    return tuple(v)


def chain_from_tables(table: dict, contact: ContactLaw) -> DiscChain:
    """Build the disc chain from ``[discs]``, ``[lateral_stiffness]``, ``[torsional_stiffness]``."""
    discs = table.get("discs")
    if discs is None:
        raise InputError("discs", None, "required: a [discs] table (or a [string] table for a drill string)")
    check_keys(discs, DISC_FIELDS, "discs")
    m = discs.get("mass_kg")
    if not isinstance(m, list) or len(m) < 1:
        raise InputError("discs.mass_kg", m, "a list of disc masses > 0 kg (one per disc, top first)")
    n = len(m)
    vals = {f.name: value(discs, f, "discs", n) for f in DISC_FIELDS if f.name != "names"}
    phase = vals["phase_rad"] if vals["phase_rad"] is not None else np.zeros(n)
    e, R = vals["eccentricity_m"], vals["radius_m"]
    for i in range(n):
        if e[i] > R[i]:
            raise InputError(f"discs.eccentricity_m[{i}]", float(e[i]),
                             f"<= the disc radius radius_m[{i}] = {R[i]:g} m (the eccentric mass sits on the disc)")
    K = _stiffness(table, "lateral_stiffness", LATERAL_FIELDS, n, "n_per_m", "N/m")
    Kt = _stiffness(table, "torsional_stiffness", TORSION_FIELDS, n, "n_m_per_rad", "N m/rad")
    return DiscChain(mass=vals["mass_kg"], eccentric_mass=vals["eccentric_mass_kg"], eccentricity=e, phase=phase,
                     polar_inertia=vals["polar_inertia_kg_m2"], lateral_damping=vals["lateral_damping_n_s_per_m"],
                     torsional_damping=vals["torsional_damping_n_m_s_per_rad"], radius=R,
                     clearance=vals["clearance_m"], lateral_stiffness=K, torsional_stiffness=Kt, contact=contact,
                     names=_names(discs, n, "discs"))


def _stiffness(table, key, fields, n, suffix, units) -> np.ndarray:
    t = table.get(key)
    if t is None:
        raise InputError(key, None, f"required: a [{key}] table with ground_{suffix} and coupling_{suffix}, "
                                    f"or matrix_{suffix}")
    check_keys(t, fields, key)
    if f"matrix_{suffix}" in t:
        if f"ground_{suffix}" in t or f"coupling_{suffix}" in t:
            raise InputError(f"{key}.matrix_{suffix}", "...", f"either matrix_{suffix} or ground/coupling, not both")
        return value(t, fields[2], key, n)
    g = value(t, fields[0], key, n)
    c = value(t, fields[1], key, n - 1) if n > 1 else np.zeros(0)
    g = np.zeros(n) if g is None else g
    c = np.zeros(max(n - 1, 0)) if c is None else c
    return chain_stiffness(g, c)


def contact_from_table(table: dict) -> ContactLaw:
    t = table.get("contact", {})
    check_keys(t, CONTACT_FIELDS, "contact")
    v = {f.name: value(t, f, "contact") for f in CONTACT_FIELDS}
    return ContactLaw(stiffness=v["stiffness_n_per_m"], damping=v["damping_n_s_per_m"],
                      friction=v["friction_coefficient"], slip_velocity=v["slip_velocity_m_per_s"],
                      enabled=v["enabled"])


def sweep_from_table(table: dict) -> SweepSpec:
    t = table.get("sweep", {})
    check_keys(t, SWEEP_FIELDS, "sweep")
    v = {f.name: value(t, f, "sweep") for f in SWEEP_FIELDS}
    if v["start_hz"] > v["stop_hz"]:
        raise InputError("sweep.start_hz", v["start_hz"], f"<= sweep.stop_hz ({v['stop_hz']:g} Hz): a run-up's start must not exceed its stop")
    return SweepSpec(**v)


def run_table(table: dict) -> dict:
    t = table.get("run", {})
    check_keys(t, RUN_FIELDS, "run")
    v = {f.name: value(t, f, "run") for f in RUN_FIELDS}
    if v["save_samples_per_s"] > v["samples_per_s"]:
        raise InputError("run.save_samples_per_s", v["save_samples_per_s"],
                         f"<= run.samples_per_s ({v['samples_per_s']:g} Hz)")
    return v


def run_options(run: dict, dt: float | None = None, spectrum_max_hz: float | None = None, **over) -> RunOptions:
    """RunOptions from a validated ``[run]`` dict; ``dt`` replaces 'auto'; spectra are
    kept up to ``spectrum_max_hz`` (default: Nyquist)."""
    r = dict(run)
    r.update({k: v for k, v in over.items() if v is not None})
    solver = SolverOptions(method=r["method"], dt=r["dt_s"] if r["dt_s"] is not None else dt,
                           rtol=r["rtol"], atol=r["atol"])
    spec = SpectrumOptions(settle_fraction=r["settle_fraction"], n_segments=r["segments"], overlap=r["overlap"],
                           max_hz=spectrum_max_hz)
    return RunOptions(solver=solver, samples_per_s=r["samples_per_s"], save_samples_per_s=r["save_samples_per_s"],
                      spectrum=spec, initial=r["initial"], initial_offset=r["initial_offset_m"])


def case_from_table(table: dict, source: str = "") -> Case:
    """Validate a parsed TOML case."""
    check_keys(table, TOP_KEYS, "case")
    name = table.get("name", Path(source).stem if source else "case")
    if not isinstance(name, str):
        raise InputError("name", name, "a string")
    desc = table.get("description", "")
    contact = contact_from_table(table)
    ex = table.get("excitation", {})
    check_keys(ex, EXCITATION_FIELDS, "excitation")
    mode = value(ex, EXCITATION_FIELDS[0], "excitation")
    sweep = sweep_from_table(table)
    run = run_table(table)
    hook = table.get("hook_load_n")
    if hook is not None and not (isinstance(hook, (int, float)) and not isinstance(hook, bool) and math.isfinite(hook)):
        raise InputError("hook_load_n", hook, "a finite hook load in N")
    if "string" in table:
        if "discs" in table:
            raise InputError("discs", "...", "a case has either [discs] (a disc chain) or [string] (a drill string)")
        from ..beam.string import string_from_table

        s = string_from_table(table["string"])
        return Case(name=name, description=desc, chain=None, contact=contact, excite_mode=mode, sweep=sweep, run=run,
                    string=s, stabilisers=table.get("stabilisers", {}), whirl=table.get("whirl", {}),
                    hook_load_n=None if hook is None else float(hook), source=source, table=table)
    chain = chain_from_tables(table, contact)
    if mode is not None:
        from ..model.modes import tune_to_mode

        chain = tune_to_mode(chain, mode)
    return Case(name=name, description=desc, chain=chain, contact=contact, excite_mode=mode, sweep=sweep, run=run,
                source=source, table=table)
