"""One schema, one default: every option's dataclass default, case-file default and CLI
default are one value, and every CLI choice list is the option's own.

The options are found by walking every :class:`~drillwhirl.schema.Validated` dataclass of
the package and every option of every command of the ``drillwhirl`` CLI; a new option or a
new command is covered without editing this file.
"""
from __future__ import annotations

import dataclasses
import importlib
import pkgutil

import click
import numpy as np
import pytest

import drillwhirl
from drillwhirl.cli.main import main
from drillwhirl.cli.options import CaseOption
from drillwhirl.errors import InputError
from drillwhirl.schema import REQUIRED, Validated, options

for _m in pkgutil.walk_packages(drillwhirl.__path__, "drillwhirl."):  # register every declaration
    importlib.import_module(_m.name)


def _classes():
    out, todo = [], list(Validated.__subclasses__())
    while todo:
        c = todo.pop()
        todo.extend(c.__subclasses__())
        if dataclasses.is_dataclass(c) and options(c):
            out.append(c)
    return sorted(out, key=lambda c: c.__qualname__)


CLASSES = _classes()


def _same(a, b) -> bool:
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        return np.array_equal(np.asarray(a, float), np.asarray(b, float))
    return a == b


def test_the_walk_finds_the_options_of_every_layer():
    names = {c.__name__ for c in CLASSES}
    assert {"ContactLaw", "SolverOptions", "SpectrumOptions", "RunOptions", "SweepSpec", "SpeedStep", "DiscChain",
            "Section", "DrillString", "StabiliserSettings", "WhirlSettings"} <= names


@pytest.mark.parametrize("cls", CLASSES, ids=[c.__name__ for c in CLASSES])
def test_dataclass_default_is_the_declared_default(cls):
    by_name = {f.name: f for f in dataclasses.fields(cls)}
    for o in options(cls):
        f = by_name[o.name]
        if o.default is REQUIRED:
            assert f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING, o.name
        else:
            assert f.default is o.default, (cls.__name__, o.name)


@pytest.mark.parametrize("cls", CLASSES, ids=[c.__name__ for c in CLASSES])
def test_case_file_default_is_the_declared_default(cls):
    """An empty table gives every optional option its declared default (or the case
    kind's declared default), through the same conversion as a value in a file."""
    required = [o for o in options(cls) if o.required]
    vals = cls.values_from_table({})
    for o in options(cls):
        if o.required:
            assert vals.get(o.name) is None, o.name     # reported as "required" by the conversion
        else:
            assert o.name not in vals, o.name           # the dataclass default applies
    if required or any(f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING
                       for f in dataclasses.fields(cls)):
        return
    try:
        obj = cls.from_table({})
    except InputError as exc:      # a cross-field rule that an empty table breaks (e.g. exactly one of two)
        assert not vals, (cls.__name__, exc)
        return
    ref = cls()
    for o in options(cls):
        assert _same(getattr(obj, o.name), getattr(ref, o.name)), o.name
        if o.default is not None and o.in_files:
            assert _same(getattr(obj, o.name), o.convert(o.default, o.file_key)), o.name
    for kind, _ in {k for o in options(cls) for k in o.kind_defaults}:
        obj = cls.from_table({}, case_kind=kind)
        for o in options(cls):
            assert _same(getattr(obj, o.name), o.default_for(kind)), (kind, o.name)


def _cli_params():
    out = []
    for cmd_name, cmd in main.commands.items():
        subs = cmd.commands.items() if isinstance(cmd, click.Group) else [(None, cmd)]
        for sub_name, c in subs:
            for p in c.params:
                if isinstance(p, click.Option):
                    out.append((f"{cmd_name}{' ' + sub_name if sub_name else ''} {p.opts[0]}", p))
    return out


CLI = _cli_params()
CASE_CLI = [(n, p) for n, p in CLI if isinstance(p, CaseOption)]
FILE_KEYS = {o.file_key for c in CLASSES for o in options(c)} | {o.name for c in CLASSES for o in options(c)}


def test_cli_options_that_override_case_options_carry_their_declaration():
    """A CLI option named like a case option (``--method``, ``--dt``, ``--dwell`` for
    ``dwell_s`` ...) must be a :class:`CaseOption` linked to the declaration."""
    names = {n for n, _ in CASE_CLI}
    assert {"sweep --method", "sweep --direction", "sweep --dwell", "sweep --dt", "map --initial",
            "map --dt", "reduce --form"} <= names
    for label, p in CLI:
        if isinstance(p, CaseOption) or p.is_flag:
            continue
        stem = p.name
        assert stem not in FILE_KEYS and not any(k.startswith(stem + "_") and k[len(stem) + 1:] in
                                                 ("s", "hz", "m", "n", "kg", "rad") for k in FILE_KEYS) \
            or label.startswith("map --dwell") or label.startswith("beam "), label


@pytest.mark.parametrize("label,param", CASE_CLI, ids=[n for n, _ in CASE_CLI])
def test_cli_default_and_choices_are_the_declared_ones(label, param):
    o = param.declared
    # None: the case's value applies, whose default is the declared one (tested above)
    assert param.default is None or _same(param.default, o.default), (label, param.default, o.default)
    if isinstance(param.type, click.Choice):
        assert tuple(param.type.choices) == o.choices, label
    if o.kind == "choice" and param.default is not None:
        assert param.default in o.choices, label
    assert o.doc.split()[0].lower() in (param.help or "").lower() or param.help, label


def test_one_default_per_quantity_across_api_and_files():
    """The paper preset leaves method and V_0 to nobody: the API default equals the
    case-file default (the drift that 74e7dae had to fix cannot come back)."""
    case = drillwhirl.load_case("paper-two-disc")
    assert drillwhirl.SolverOptions().method == drillwhirl.RunOptions.from_table({}).solver.method == "rk4"
    assert drillwhirl.ContactLaw().slip_velocity == drillwhirl.ContactLaw.from_table({}).slip_velocity
    assert case.run == drillwhirl.RunOptions.from_table(case.table["run"])
