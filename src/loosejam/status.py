"""Status flags of a packing and of an aggregate's grid point (netCDF flag variables).

Its own module, beside the dataset writer in ``loosejam.io``, so that the packing job
imports no more of the writer than the archive's key (``loosejam.archive``) hashes.
"""

from __future__ import annotations

from typing import Any

import numpy as np

#: status flags of a packing file and of the aggregate (netCDF flag_values /
#: flag_meanings), the one table: a packing file holds ok, not converged or failed;
#: "missing" is the aggregate's point whose file never ran or was unreadable.
STATUS_FLAGS: dict[str, int] = {"ok": 0, "not converged": 1, "failed": 2, "missing": 3}


def status_attrs() -> dict[str, Any]:
    """CF ``flag_values`` (int8) and ``flag_meanings`` of ``STATUS_FLAGS``."""
    return {"flag_values": np.array(list(STATUS_FLAGS.values()), dtype=np.int8),
            "flag_meanings": " ".join(k.replace(" ", "_") for k in STATUS_FLAGS)}
