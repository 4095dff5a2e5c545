"""Case files: the validated description of one study (TOML in, typed frozen values out).

A case has a model and study settings:

* a **disc chain** (tables ``[discs]``, ``[lateral_stiffness]``,
  ``[torsional_stiffness]``, :mod:`drillwhirl.case.tables`) -- the two-disc paper model is
  the preset ``paper-two-disc``; or a **drill string** (``[string]``, reduced onto
  stabilisers with ``[stabilisers]``, ``[whirl]`` and ``hook_load_n``) -- the preset
  ``paper-drillstring``; or a **bottom-hole assembly** in its hole (``[well]``,
  ``[operation]``, ``[model]``, ``[[components]]``, :mod:`drillwhirl.bha`; values with
  units) -- the presets ``bha-*``;
* ``[contact]``: wall stiffness, dashpot, friction μ_d and regularisation V_0
  (:class:`~drillwhirl.contact.wall.ContactLaw`);
* ``[excitation]``: optional ``excite_mode`` (mode tuning);
* ``[sweep]``: the stepped speed programme (:class:`~drillwhirl.sweep.programme.SweepSpec`);
* ``[run]``: integrator and analysis options (:class:`~drillwhirl.sweep.options.RunOptions`).

Every option is declared once, in the class that uses it (:mod:`drillwhirl.schema`); this
module only composes them.  Every key carries its unit in its name; all numbers are SI;
speeds are Hz.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..beam.string import DrillString, string_from_table
from ..bha.bha import BHA_KEYS, Bha, bha_from_table
from ..bha.loads import sin_deg
from ..bha.settings import HoleInclination
from ..bha.whirl import BhaWhirlSettings
from ..contact.wall import ContactLaw
from ..errors import InputError
from ..model.chain import DiscChain
from ..model.modes import tune_to_mode
from ..reduce.settings import StabiliserSettings, WhirlSettings
from ..schema import Option, check_keys, options
from ..sweep.options import RunOptions
from ..sweep.programme import SweepSpec
from .presets import read_case_table
from .tables import chain_from_tables, disc_weights

__all__ = ["Case", "CASE_KINDS", "EXCITE_MODE", "HOOK_LOAD", "TOP_KEYS", "case_from_table", "load_case",
           "load_string"]

#: ``[excitation] excite_mode``: the lateral mode the unbalance excites alone.
EXCITE_MODE = Option("int", "1", "lateral mode excited alone by the unbalance", default=None, key="excite_mode",
                     lo=1)
#: top-level ``hook_load_n`` of a string case.
HOOK_LOAD = Option("float", "N", "hook load of the string study (--hook-load overrides)", default=None,
                   key="hook_load_n")
TOP_KEYS = ("name", "description", "discs", "lateral_stiffness", "torsional_stiffness", "contact", "excitation",
            "sweep", "run", "string", "stabilisers", "whirl", "map", "hook_load_n",
            "well", "operation", "model", "components")
CASE_KINDS = ("chain", "string", "bha")
#: Tables that make a case a BHA case (``[well]`` alone is the inclination of a chain or
#: string case).
BHA_TABLES = tuple(k for k in BHA_KEYS if k not in ("name", "description", "well"))
#: The whirl tables a BHA case may add to its BHA tables.
BHA_WHIRL_TABLES = ("contact", "whirl", "excitation", "sweep", "run", "map")


@dataclass(frozen=True)
class Case:
    """A validated case: typed values only (the raw TOML is kept in ``table`` for
    provenance and for patches).

    ``chain`` is the disc chain of a chain case (tuned to ``excite_mode``, with the lateral
    force ``weights_n × sin(inclination)`` along +x, the low side) and None for a string
    or BHA case until it is reduced (:func:`drillwhirl.study.case_chain`; ``bha``:
    :class:`~drillwhirl.bha.bha.Bha`, its whirl settings ``bha_whirl``).
    ``inclination`` [deg] is ``[well] inclination`` of every kind; ``weights_n`` the disc
    weights of a chain case (``[discs] weight_n``, default (M + m) g).
    """

    name: str
    description: str
    chain: DiscChain | None
    contact: ContactLaw
    excite_mode: int | None
    sweep: SweepSpec
    run: RunOptions
    string: DrillString | None = None
    stabilisers: StabiliserSettings | None = None
    whirl: WhirlSettings | None = None
    hook_load_n: float | None = None
    bha: Bha | None = None
    bha_whirl: BhaWhirlSettings | None = None
    inclination: float = 0.0
    weights_n: np.ndarray | None = None
    source: str = ""
    table: dict = field(default_factory=dict, repr=False)

    @property
    def kind(self) -> str:
        if self.bha is not None:
            return "bha"
        return "string" if self.string is not None else "chain"

    def contact_source(self) -> dict[str, str]:
        """Where each wall parameter came from: ``case``, ``string default`` or ``default``."""
        given = self.table.get("contact", {}) if isinstance(self.table, dict) else {}
        out = {}
        for o in options(ContactLaw):
            kind_default = self.kind in dict(o.kind_defaults)
            out[o.file_key] = "case" if o.file_key in given else (f"{self.kind} default" if kind_default else "default")
        return out


def load_case(name_or_path: str) -> Case:
    """Read and validate a case (preset name or path)."""
    table, source = read_case_table(name_or_path)
    return case_from_table(table, source)


def load_string(name_or_path: str | Path) -> DrillString:
    """The drill string (``[string]`` table) of a preset or case file; other tables are
    not read."""
    doc, source = read_case_table(name_or_path, "case")
    if "string" not in doc:
        raise InputError("string", None, f"a [string] table in {source}")
    return string_from_table(doc["string"], "string")


def case_from_table(table: dict, source: str = "") -> Case:
    """Validate a parsed TOML case."""
    check_keys(table, TOP_KEYS, "case")
    bha_case = any(k in table for k in BHA_TABLES)
    kind = "bha" if bha_case else ("string" if "string" in table else "chain")
    contact = ContactLaw.from_table(table.get("contact", {}), case_kind=kind)
    ex = table.get("excitation", {})
    check_keys(ex, (EXCITE_MODE.file_key,), "excitation")
    mode = EXCITE_MODE.convert(ex.get(EXCITE_MODE.file_key), "excitation.excite_mode")
    sweep = SweepSpec.from_table(table.get("sweep", {}))
    run = RunOptions.from_table(table.get("run", {}))
    if bha_case:
        check_keys(table, BHA_KEYS + BHA_WHIRL_TABLES, "")
        default = source.removeprefix("preset ") if source.startswith("preset ") else Path(source).stem or "bha"
        bha = bha_from_table({"name": default, **{k: v for k, v in table.items() if k in BHA_KEYS}}, source)
        whirl = BhaWhirlSettings.from_table(table.get("whirl", {}))
        return Case(name=bha.name, description=bha.description, chain=None, contact=contact, excite_mode=mode,
                    sweep=sweep, run=run, bha=bha, bha_whirl=whirl, inclination=bha.well.inclination,
                    source=source, table=table)
    name = table.get("name", Path(source).stem if source else "case")
    if not isinstance(name, str):
        raise InputError("name", name, "a string")
    desc = table.get("description", "")
    incl = HoleInclination.from_table(table.get("well", {})).inclination
    hook = HOOK_LOAD.convert(table.get(HOOK_LOAD.file_key), HOOK_LOAD.file_key)
    common = dict(name=name, description=desc, contact=contact, excite_mode=mode, sweep=sweep, run=run,
                  source=source, table=table)
    if kind == "string":
        if "discs" in table:
            raise InputError("discs", "...", "a case has either [discs] (a disc chain) or [string] (a drill string)")
        string = string_from_table(table["string"])
        stab = StabiliserSettings.from_table(table.get("stabilisers", {}))
        whirl = WhirlSettings.from_table(table.get("whirl", {}))
        whirl.check(stab.n)
        return Case(chain=None, string=string, stabilisers=stab, whirl=whirl, hook_load_n=hook, inclination=incl,
                    **common)
    chain = chain_from_tables(table, contact)
    weights = disc_weights(table, chain)
    if incl != 0.0:
        chain = chain.with_(force_x=weights * sin_deg(incl))
    if mode is not None:
        chain = tune_to_mode(chain, mode)
    return Case(chain=chain, inclination=incl, weights_n=weights, **common)
