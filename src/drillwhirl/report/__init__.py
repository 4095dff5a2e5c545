"""The reproduction of the reference study: every table and figure regenerated from the
presets, and a report whose claims are read from the result files."""
from .reproduce import reproduce

__all__ = ["reproduce"]
