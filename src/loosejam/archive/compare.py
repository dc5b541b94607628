"""Comparing packing files: bit for bit, to round-off, and by a content digest.

``differences`` is what the drift guard and the migration compare; ``content_digest``
is what the ledger records of a re-jammed packing (a hand-edited record then fails
``loosejam archive verify``).
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Mapping
from pathlib import Path
from typing import Any

#: variables not compared: CPU time is measured, not computed.
NOT_COMPARED = frozenset({"cpu_seconds"})
#: global attributes that are measurements of the run, not results (as ``cpu_seconds``).
MEASURED_ATTRS = ("peak_memory_mb",)
#: global attributes that hold a file's key (the key of the code that made it).
KEY_ATTRS = ("archive_key", "archive_key_inputs")


def differences(archived: Path, fresh: Path, rtol: float = 0.0) -> list[str]:
    """What differs between two packing files: values (bits, NaN = NaN; floats to
    ``rtol``, see ``ROUNDOFF_RTOL``, if it is not 0), dtypes, variable attributes and the
    job's global attributes. Not compared: provenance (who made a file, when), the key
    attributes (the key of the code that made each file: a migrated file keeps its
    own), ``MEASURED_ATTRS`` and, in ``settings_json``, the knobs only one file records
    (a protocol that now reads fewer knobs); the knobs both record must be equal."""
    import numpy as np
    import xarray as xr

    from ..io import provenance_attrs

    # git_commit: the provenance older files carry instead of code_digest
    skip_attrs = set(provenance_attrs("-")) | {"history", "date_created", "settings_json",
                                               "git_commit",
                                               *KEY_ATTRS, *MEASURED_ATTRS}
    out = []
    with xr.open_dataset(archived, mask_and_scale=False) as a, \
            xr.open_dataset(fresh, mask_and_scale=False) as b:
        names = sorted((set(a.variables) | set(b.variables)) - NOT_COMPARED)
        if rtol and all(float(np.max(np.abs(f["realised_polydispersity"].values))) <= rtol
                        for f in (a, b) if "realised_polydispersity" in f.variables):
            # one size up to round-off: its skewness is 0/0 (reads -1, 0 or 1 by CPU)
            names = [n for n in names if n != "realised_skewness"]
        for name in names:
            if name not in a.variables or name not in b.variables:
                out.append(f"{name} only in the {'archived' if name in a.variables else 'new'}"
                           " file")
                continue
            x, y = a[name].values, b[name].values
            same = x.dtype == y.dtype and x.shape == y.shape and (
                _close(x, y, rtol) if x.dtype.kind in "fc" else bool(np.all(x == y)))
            if not same:
                shown = f"{x.ravel()[0]!r} vs {y.ravel()[0]!r}" if x.size == 1 else \
                    f"{int(np.sum(x != y)) if x.shape == y.shape else 'shape'} elements"
                out.append(f"{name} archived/recomputed {shown}")
            elif not _same_attrs(a[name].attrs, b[name].attrs, set()):
                out.append(f"{name} attributes")
        if not _same_attrs(a.attrs, b.attrs, skip_attrs):
            out.append("global attributes")
        if not _same_knobs(a.attrs.get("settings_json"), b.attrs.get("settings_json")):
            out.append("settings_json")
    return out


#: the drift guard's round-off tolerance: absolute for values below 1, relative above (a
#: statistic that is zero up to round-off, like the spread of one size, reads 3e-15 on
#: one CPU and 0 on another, whose numpy reductions take other SIMD paths). A changed
#: trajectory moves phi_J by 1e-7 or more, five orders above it.
ROUNDOFF_RTOL = 1e-12


def _close(x, y, rtol: float) -> bool:
    """Float arrays equal (NaN = NaN): bit for bit for rtol 0, else to ``rtol``."""
    import numpy as np

    if rtol == 0.0:
        return bool(np.array_equal(x, y, equal_nan=True))
    both_nan = np.isnan(x) & np.isnan(y)
    scale = np.maximum(np.maximum(np.abs(x), np.abs(y)), 1.0)
    ok = both_nan | (np.abs(x - y) <= rtol * scale)
    return bool(np.all(ok))


def _same_attrs(x: Mapping[str, Any], y: Mapping[str, Any], skip: set[str]) -> bool:
    """Attribute dicts equal (arrays element-wise and by dtype), ``skip`` left out."""
    import numpy as np

    if set(x) - skip != set(y) - skip:
        return False
    for name in set(x) - skip:
        u, v = np.asarray(x[name]), np.asarray(y[name])
        if u.dtype != v.dtype or u.shape != v.shape or not (
                np.array_equal(u, v, equal_nan=True) if u.dtype.kind in "fc"
                else np.all(u == v)):
            return False
    return True


def _same_knobs(x: str | None, y: str | None) -> bool:
    """Two ``settings_json`` records agree on every knob both hold."""
    if x is None or y is None:
        return x == y
    a, b = json.loads(x), json.loads(y)
    return all(a[k] == b[k] for k in set(a) & set(b))


def content_digest(path: str | Path) -> str:
    """16 hex digits of the SHA-256 of a packing file's values (every variable but
    ``NOT_COMPARED``: name, dtype, shape and bytes, in name order). Raises OSError or
    ValueError for an unreadable file."""
    import numpy as np
    import xarray as xr

    digest = hashlib.sha256()
    with xr.open_dataset(path, mask_and_scale=False) as ds:
        for name in sorted(set(ds.variables) - NOT_COMPARED):
            values = ds[name].values
            digest.update(f"{name}|{values.dtype.str}|{values.shape}|".encode())
            if values.dtype.kind == "O":
                digest.update(json.dumps([str(v) for v in values.ravel()]).encode())
            else:
                digest.update(np.ascontiguousarray(values).tobytes())
    return digest.hexdigest()[:16]
