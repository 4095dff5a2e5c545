"""Case files and presets: TOML in, a validated :class:`Case` of typed values out.

The options themselves are declared where they are used (:mod:`drillwhirl.schema`); this
package composes them into case files and knows the presets.
"""
from .case import CASE_KINDS, Case, case_from_table, load_case, load_string
from .presets import preset_names, preset_text, read_case_table, read_case_text

__all__ = ["CASE_KINDS", "Case", "case_from_table", "load_case", "load_string", "preset_names", "preset_text",
           "read_case_table", "read_case_text"]
