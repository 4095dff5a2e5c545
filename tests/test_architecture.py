"""One-way layers: the import-linter contract holds, names every package, turns on an
upward import, and docs/architecture.md is the contract's picture."""
from __future__ import annotations

import importlib.util
import pkgutil
import shutil
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

import drillwhirl

ROOT = Path(__file__).resolve().parents[1]
LINT = shutil.which("lint-imports") or str(Path(sys.executable).with_name("lint-imports"))


def _contract():
    cfg = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["importlinter"]
    return next(c for c in cfg["contracts"] if c["type"] == "layers")


def _lint(cwd: Path, pythonpath: Path) -> subprocess.CompletedProcess:
    env = {"PYTHONPATH": str(pythonpath), "PATH": str(Path(sys.executable).parent)}
    return subprocess.run([LINT, "--no-cache"], cwd=cwd, capture_output=True, text=True, env=env)


def test_contract_names_every_package_and_module():
    listed = {n.strip() for layer in _contract()["layers"] for n in layer.replace("|", ":").split(":")}
    present = {m.name for m in pkgutil.iter_modules(drillwhirl.__path__)}
    assert listed == present


def test_layers_hold():
    r = _lint(ROOT, ROOT / "src")
    assert r.returncode == 0, r.stdout + r.stderr
    assert "BROKEN" not in r.stdout and "KEPT" in r.stdout


@pytest.mark.parametrize("module,upward", [("errors.py", "from .cli import main"),
                                           ("model/modes.py", "from ..sweep import runner"),
                                           ("beam/axial.py", "from ..model import chain")])
def test_an_upward_import_breaks_the_contract(tmp_path, module, upward):
    """Copy the package, add one import against the layers, and see lint-imports fail."""
    src = tmp_path / "src"
    shutil.copytree(ROOT / "src" / "drillwhirl", src / "drillwhirl", ignore=shutil.ignore_patterns("__pycache__"))
    shutil.copy(ROOT / "pyproject.toml", tmp_path / "pyproject.toml")
    target = src / "drillwhirl" / module
    target.write_text(target.read_text() + f"\n{upward}  # noqa: F401 (deliberate violation)\n")
    r = _lint(tmp_path, src)
    layers = _contract()["name"]
    assert r.returncode != 0 and f"{layers} BROKEN" in r.stdout, r.stdout


def test_architecture_doc_is_generated_from_the_contract():
    spec = importlib.util.spec_from_file_location("gen_architecture", ROOT / "docs" / "gen_architecture.py")
    gen = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(gen)
    assert (ROOT / "docs" / "architecture.md").read_text() == gen.render(), \
        "docs/architecture.md is stale: run python docs/gen_architecture.py"


def test_the_public_face_is_doctested():
    """The example in drillwhirl/__init__.py runs and gives what it shows."""
    import doctest

    res = doctest.testmod(drillwhirl, verbose=False)
    assert res.attempted >= 8 and res.failed == 0, res


def test_public_api_is_exported_and_resolves():
    for name in drillwhirl.__all__:
        assert getattr(drillwhirl, name) is not None, name
    for pkg in ("case", "model", "sweep", "map", "beam", "reduce", "study", "theory", "integrate", "contact",
                "spectrum", "regime", "bha", "statics", "critical"):
        mod = __import__(f"drillwhirl.{pkg}", fromlist=["__all__"])
        assert mod.__doc__ and getattr(mod, "__all__", None), pkg
        for name in mod.__all__:
            assert hasattr(mod, name), (pkg, name)
