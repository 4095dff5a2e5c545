"""The reproduction of the reference study: every table and figure regenerated from the
presets, and a report whose claims are decided by written criteria on the result files
(the paper's numbers in :mod:`.paper`, predictions in :mod:`.predict`, criteria in
:mod:`.criteria`, the report written from ``data/`` by :mod:`.write`)."""
from .reproduce import reproduce
from .write import write_report

__all__ = ["reproduce", "write_report"]
