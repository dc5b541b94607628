"""Test-wide settings: numba's cache lives in the workflow's git-ignored folder and
numba stays single-threaded (the machine has 2 cores; tests must not oversubscribe)."""

import hashlib
import os
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
# Keyed by the source hash: numba checks only each kernel's own file for staleness.
_digest = hashlib.sha256()
for _path in sorted((ROOT / "src" / "loosejam").rglob("*.py")):
    _digest.update(_path.read_bytes())
os.environ.setdefault("NUMBA_CACHE_DIR", str(ROOT / ".numba_cache" / _digest.hexdigest()[:16]))
os.environ.setdefault("NUMBA_NUM_THREADS", "1")
