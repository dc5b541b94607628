"""What every study's aggregate does with its packing files: place records on axes.

A *record* is one packing's per-seed values, {name: value, "status": flag,
"status_reason": text}, read from its file. ``fill_axes`` lays records out on the
study's axes; a cell no record fills is NaN with status "missing" ("never ran").
"""

from __future__ import annotations

import itertools
from collections.abc import Callable, Hashable, Mapping, Sequence
from typing import Any

import numpy as np
import xarray as xr

from ..status import STATUS_FLAGS, status_attrs


def fill_axes(axes: Mapping[str, Sequence], records: Mapping[Hashable, Mapping[str, Any]],
              lookup: Callable[..., Hashable], names: Sequence[str]) -> xr.Dataset:
    """A Dataset of ``names``, ``status`` and ``status_reason`` on ``axes``.

    ``axes``: {dimension: coordinate values}, in dimension order; ``lookup(*values)``:
    the key in ``records`` of the cell at those coordinate values (mono-equivalent
    cells may share one record). Values dimensionless as in the records.
    """
    dims = tuple(axes)
    shape = tuple(len(v) for v in axes.values())
    data = {name: np.full(shape, np.nan) for name in names}
    status = np.full(shape, STATUS_FLAGS["missing"], dtype=np.int8)
    reason = np.full(shape, "never ran", dtype=object)
    for index in itertools.product(*(range(n) for n in shape)):
        values = [axes[d][i] for d, i in zip(dims, index, strict=True)]
        found = records.get(lookup(*values))
        if found is None:
            continue
        for name in names:
            data[name][index] = found[name]
        status[index] = found["status"]
        reason[index] = found["status_reason"]
    ds = xr.Dataset({name: (dims, values) for name, values in data.items()},
                    coords={d: list(v) for d, v in axes.items()})
    ds["status"] = (dims, status)
    ds["status"].attrs.update(status_attrs())
    ds["status_reason"] = (dims, reason)
    return ds
