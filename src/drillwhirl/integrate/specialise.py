"""Cacheable integrators for a model: the generic kernels with the callables bound.

The kernels in :mod:`.kernels` take the model's compiled callables (rhs, switch, guard,
freeze, wprep, wsolve) as arguments.  Numba can run that, but cannot cache it across processes:
a cache entry keyed on a dispatcher type never matches the dispatcher of a later process,
and re-saving such an index fails ("underlying object has vanished").  So for a model
that lives in an importable module, :func:`specialise` writes the *same* kernel source
with those parameters removed and the callables imported as globals from the model
module, into a real file in the Numba cache folder, and imports it.  Its functions are
cached on disk like any other (the file is rewritten only when its text changes: the
kernels or the model module's source), and
there is still one source of truth: :mod:`.kernels` and the modules it is split into.

The kernels are *discovered*: every njit function of the modules of this package that has
a parameter named like a callable (:data:`CALLABLES`) is rewritten; every other global
those functions use is imported from the module of the function.  A kernel that passes a
callable under another name, or a global that two modules define differently, stops the
generation with an error instead of producing a module that silently differs.
"""
from __future__ import annotations

import ast
import builtins
import copy
import functools
import hashlib
import importlib
import importlib.util
import inspect
import os
import pkgutil
import sys
import tempfile
import threading
from pathlib import Path

CALLABLES = ("rhs", "rhs_stage", "switch", "guard", "freeze", "monitor", "step_limit", "chart", "chart_step",
             "chart_rhs", "chart_wprep", "chart_wsolve", "wprep", "wsolve")
ENTRY_POINTS = ("run_rk4", "run_adaptive")
"""The kernels the solver calls from Python.  Every other function of a generated module
is reached only from these and is compiled without a CPython wrapper
(``no_cpython_wrapper=True``): the wrapper unboxes the model's ``args`` (then ~36 arrays) from
Python objects, and building the wrappers of the event and step kernels took about a
third of the cold compilation (25.8 s against 18.2 s for the first two-disc hold,
``numba:compile`` events).  Such a function cannot be called from Python (it would crash
the interpreter), which is why only a generated module, private to the solver, does this."""

OPTIONAL = {"freeze": "no_freeze", "monitor": "no_monitor", "step_limit": "no_step_limit", "chart": "no_chart",
            "chart_step": "no_chart_step", "chart_rhs": "no_chart_rhs", "chart_wprep": "no_wprep",
            "chart_wsolve": "no_wsolve", "wprep": "no_wprep", "wsolve": "no_wsolve"}
"""Callables a model module may leave out: the kernels' do-nothing defaults are bound instead."""

SAME_AS = {"rhs_stage": "rhs"}
"""Callables a model module may leave out: its own callable of the other name is bound instead."""


def _is_njit(d) -> bool:
    f = d.func if isinstance(d, ast.Call) else d
    return isinstance(f, ast.Name) and f.id == "njit"


def _params(node) -> list[str]:
    return [a.arg for a in node.args.args]


def _kernel_defs(module) -> list[ast.FunctionDef]:
    """The njit functions of ``module`` that take a callable parameter."""
    tree = ast.parse(inspect.getsource(module))
    return [n for n in tree.body if isinstance(n, ast.FunctionDef) and any(_is_njit(d) for d in n.decorator_list)
            and set(_params(n)) & set(CALLABLES)]


def _modules():
    """The modules of this package that define kernels, in import order of their names."""
    pkg = importlib.import_module(__package__)
    mods = []
    for info in sorted(pkgutil.iter_modules(pkg.__path__), key=lambda m: m.name):
        if info.name == "specialise":
            continue
        mod = importlib.import_module(f"{__package__}.{info.name}")
        if _kernel_defs(mod):
            mods.append(mod)
    return mods


class _Strip(ast.NodeTransformer):
    """Drop the callable parameters from kernel definitions and from calls between kernels.

    A kernel called with callables under other names than its parameters (e.g. the
    Rosenbrock step called with the model's ``chart_rhs`` as its ``rhs``) is *cloned*:
    a copy of it with those names bound instead (``_rb_step__chart_rhs_chart_wprep_chart_wsolve``),
    added to ``clones`` and called instead."""

    def __init__(self, kernels: dict[str, ast.FunctionDef], clones: dict[str, ast.FunctionDef]):
        self.kernels = kernels      # name -> definition (callable parameters not yet removed)
        self.clones = clones        # clone name -> its (unstripped) definition, filled on demand

    def visit_FunctionDef(self, node):
        self.generic_visit(node)
        node.args.args = [a for a in node.args.args if a.arg not in CALLABLES]
        node.decorator_list = [ast.parse("njit(cache=True)").body[0].value if _is_plain(d) else
                               _with_cache(d) for d in node.decorator_list]
        if node.name not in ENTRY_POINTS:
            node.decorator_list = [_without_wrapper(d) for d in node.decorator_list]
        return node

    def visit_Call(self, node):
        self.generic_visit(node)
        if isinstance(node.func, ast.Name) and node.func.id in self.kernels:
            if node.keywords:
                raise RuntimeError(f"specialise: call of kernel {node.func.id} with keyword arguments")
            params = _params(self.kernels[node.func.id])
            if len(node.args) != len(params):
                raise RuntimeError(f"specialise: a call of kernel {node.func.id} passes {len(node.args)} arguments "
                                   f"for {len(params)} (line {node.lineno})")
            binding = {}
            for p, a in zip(params, node.args):
                if p in CALLABLES:
                    if not (isinstance(a, ast.Name) and a.id in CALLABLES):
                        raise RuntimeError(f"specialise: a call of kernel {node.func.id} passes a callable under "
                                           f"another name than {CALLABLES}: {ast.unparse(a)} as its {p} "
                                           f"(line {node.lineno})")
                    if a.id != p:
                        binding[p] = a.id
                elif isinstance(a, ast.Name) and a.id in CALLABLES:
                    raise RuntimeError(f"specialise: a call of kernel {node.func.id} passes the callable {a.id} "
                                       f"as its parameter {p} (line {node.lineno})")
            node.args = [a for p, a in zip(params, node.args) if p not in CALLABLES]
            if binding:
                node.func.id = self._clone(node.func.id, binding)
        elif any(isinstance(a, ast.Name) and a.id in CALLABLES for a in node.args):
            raise RuntimeError(f"specialise: {ast.unparse(node.func)} is passed a callable but is not a kernel "
                               f"(an njit function with a callable parameter; line {node.lineno})")
        return node

    def _clone(self, name: str, binding: dict[str, str]) -> str:
        new = name + "__" + "_".join(binding[p] for p in _params(self.kernels[name]) if p in binding)
        if new not in self.clones and new not in self.kernels:
            node = copy.deepcopy(self.kernels[name])
            node.name = new
            for n in ast.walk(node):
                if isinstance(n, ast.Name) and n.id in binding:
                    n.id = binding[n.id]
                elif isinstance(n, ast.arg) and n.arg in binding:
                    n.arg = binding[n.arg]
            self.clones[new] = node
        return new


def _is_plain(d) -> bool:
    return isinstance(d, ast.Name) and d.id == "njit"


def _with_cache(d):
    if isinstance(d, ast.Call) and not any(k.arg == "cache" for k in d.keywords):
        d.keywords.append(ast.keyword(arg="cache", value=ast.Constant(True)))
    return d


def _without_wrapper(d):
    if isinstance(d, ast.Call) and _is_njit(d):
        d.keywords.append(ast.keyword(arg="no_cpython_wrapper", value=ast.Constant(True)))
    return d


def _source(model_module: str) -> str:
    defs = [(mod, node) for mod in _modules() for node in _kernel_defs(mod)]
    kernels = {node.name: copy.deepcopy(node) for _, node in defs}
    if len(kernels) != len(defs):
        raise RuntimeError("specialise: two kernels share a name")
    imports: dict[str, tuple[str, object]] = {}     # global name -> (home module, object)
    keep = []
    clones: dict[str, ast.FunctionDef] = {}
    for mod, node in defs:
        used = {n.id for n in ast.walk(node) if isinstance(n, ast.Name) and isinstance(n.ctx, ast.Load)}
        local = set(_params(node)) | {n.id for n in ast.walk(node) if isinstance(n, ast.Name)
                                      and isinstance(n.ctx, ast.Store)}
        for name in sorted(used - local - set(kernels) - set(CALLABLES) - {"np", "njit"}):
            if not hasattr(mod, name):
                if hasattr(builtins, name):
                    continue
                raise RuntimeError(f"specialise: {mod.__name__}.{node.name} uses an unknown global {name}")
            obj = getattr(mod, name)
            if inspect.ismodule(obj):
                raise RuntimeError(f"specialise: {mod.__name__}.{node.name} uses module {name} (only np is imported)")
            if name in imports and imports[name][1] is not obj:
                raise RuntimeError(f"specialise: global {name} differs between {imports[name][0]} and {mod.__name__}")
            imports.setdefault(name, (mod.__name__, obj))
        keep.append(_Strip(kernels, clones).visit(node))
    done: set[str] = set()
    while set(clones) - done:                  # clones may call kernels that need clones in turn
        for name in sorted(set(clones) - done):
            done.add(name)
            keep.append(_Strip(kernels, clones).visit(clones[name]))
    by_home: dict[str, list[str]] = {}
    for name, (home, _) in imports.items():
        by_home.setdefault(home, []).append(name)
    head = [
        f'"""Generated by drillwhirl.integrate.specialise from the kernels of drillwhirl.integrate for {model_module}.',
        'Do not edit: it is rewritten when the kernels change."""',
        f"# model source sha256 {_fingerprint(model_module)} (a new model source rewrites this file, so that",
        "# Numba recompiles the kernels: it checks only the stamp of this file)",
        "import numpy as np",
        "from drillwhirl._jit import njit",
    ]
    model = importlib.import_module(model_module)
    own = [c for c in CALLABLES if hasattr(model, c)]
    aliased = [c for c in CALLABLES if c not in own and SAME_AS.get(c) in own]
    missing = [c for c in CALLABLES if c not in own and c not in aliased]
    for c in missing:
        if c not in OPTIONAL:
            raise RuntimeError(f"specialise: {model_module} defines no {c}")
    head.append(f"from {model_module} import {', '.join(own)}")
    head += [f"from {model_module} import {SAME_AS[c]} as {c}" for c in aliased]
    if missing:
        head.append(f"from {__package__}.kernels import "
                    + ", ".join(f"{OPTIONAL[c]} as {c}" for c in missing))
    head += [f"from {home} import {', '.join(sorted(names))}" for home, names in sorted(by_home.items())]
    body = "\n\n\n".join(ast.unparse(n) for n in keep)
    return "\n".join(head) + "\n\n\n" + body + "\n"


def _fingerprint(model_module: str) -> str:
    spec = importlib.util.find_spec(model_module)
    if spec is None or not spec.origin or not os.path.isfile(spec.origin):
        return "unknown"
    return hashlib.sha256(Path(spec.origin).read_bytes()).hexdigest()[:16]


_LOCK = threading.Lock()  # one thread at a time: CPython 3.11's ast is not thread-safe


def specialise(model_module: str):
    """The kernels of :mod:`.kernels` bound to ``model_module``'s callables (a module
    whose functions ``run_rk4`` and ``run_adaptive`` take the same arguments as the
    generic kernels minus the callables).  Thread-safe."""
    with _LOCK:
        return _specialise(model_module)


@functools.lru_cache(maxsize=None)
def _specialise(model_module: str):
    text = _source(model_module)
    base = Path(os.environ.get("NUMBA_CACHE_DIR") or Path(tempfile.gettempdir()) / "drillwhirl-numba")
    base.mkdir(parents=True, exist_ok=True)
    name = "drillwhirl_kernels_" + model_module.replace(".", "_")
    path = base / f"{name}.py"
    if not path.is_file() or path.read_text() != text:
        tmp = path.with_name(f".{path.name}.{os.getpid()}")
        tmp.write_text(text)
        os.replace(tmp, path)
    if not any(base.rglob(f"{name}.run_*.nbi")):
        # a cold cache (first run after an install or an update): say what the pause is
        print(f"drillwhirl: compiling the integration kernels for {model_module} (first run after an install or "
              f"update; cached in {base})", file=sys.stderr, flush=True)
    spec = importlib.util.spec_from_file_location(name, path)
    mod = importlib.util.module_from_spec(spec)
    sys.modules[name] = mod
    spec.loader.exec_module(mod)
    return mod
