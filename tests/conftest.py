"""Test-wide settings: numba's cache lives in the workflow's git-ignored folder and
numba stays single-threaded (the machine has 2 cores; tests must not oversubscribe)."""

import os
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
os.environ.setdefault("NUMBA_CACHE_DIR", str(ROOT / ".numba_cache"))
os.environ.setdefault("NUMBA_NUM_THREADS", "1")
