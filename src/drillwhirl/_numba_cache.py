"""Where Numba keeps compiled kernels: a folder keyed by a hash of the package source.

Numba invalidates a cached function only when *its own* source file changes, not when a
function it calls (in another file) changes.  drillwhirl's integrators call the model's
right-hand side across files, so a stale kernel could otherwise survive an edit.  Keying
the cache folder by the hash of every source file of the package makes that impossible.
A user's own ``NUMBA_CACHE_DIR`` is respected.
"""
from __future__ import annotations

import hashlib
import os
from pathlib import Path


def configure() -> None:
    if "NUMBA_CACHE_DIR" in os.environ:
        return
    root = Path(__file__).resolve().parent
    h = hashlib.sha256()
    for p in sorted(root.rglob("*.py")):
        h.update(str(p.relative_to(root)).encode())
        h.update(p.read_bytes())
    base = Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache")) / "drillwhirl" / "numba"
    d = base / h.hexdigest()[:16]
    try:
        d.mkdir(parents=True, exist_ok=True)
    except OSError:
        return
    os.environ["NUMBA_CACHE_DIR"] = str(d)
