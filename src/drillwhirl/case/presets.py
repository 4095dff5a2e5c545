"""Presets and case files on disk: names, text, parsed tables.

A case is named by a preset (``paper-two-disc``) or by the path of a TOML file; the
presets live in ``drillwhirl/case/presets``.
"""
from __future__ import annotations

import tomllib
from importlib import resources
from pathlib import Path

from ..errors import InputError
from ..schema import did_you_mean

__all__ = ["preset_dir", "preset_names", "preset_text", "read_case_text", "read_case_table"]


def preset_dir():
    return resources.files("drillwhirl.case") / "presets"


def preset_names() -> list[str]:
    """Names of the shipped presets, sorted."""
    return sorted(p.name[:-5] for p in preset_dir().iterdir() if p.name.endswith(".toml"))


def preset_text(name: str, field: str = "CASE") -> str:
    """The TOML text of preset ``name`` (InputError with a suggestion otherwise)."""
    p = preset_dir() / f"{name}.toml"
    if not p.is_file():
        names = preset_names()
        raise InputError(field, name, f"{did_you_mean(name, names)}a preset ({', '.join(names)}) or a path to a "
                                      f".toml case file")
    return p.read_text()


def read_case_text(name_or_path: str, field: str = "CASE") -> tuple[str, str]:
    """(TOML text, source description) of a preset name or a file path."""
    path = Path(str(name_or_path))
    if path.suffix == ".toml" or path.exists():
        if not path.is_file():
            raise InputError(field, str(name_or_path), "an existing .toml case file or a preset name")
        try:
            return path.read_text(), str(path)
        except OSError as exc:
            raise InputError(field, str(path), f"a readable file ({exc.strerror})") from None
    return preset_text(str(name_or_path), field), f"preset {name_or_path}"


def read_case_table(name_or_path: str | Path, field: str = "CASE") -> tuple[dict, str]:
    """The parsed TOML document of a case and its source description."""
    text, source = read_case_text(str(name_or_path), field)
    try:
        return tomllib.loads(text), source
    except tomllib.TOMLDecodeError as exc:
        raise InputError(field, source, f"valid TOML ({' '.join(str(exc).split())})") from None
