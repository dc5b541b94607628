"""`describe`: the per-protocol facts the verdict quotes, checked on a hand-made dataset."""

from __future__ import annotations

import numpy as np
import xarray as xr

from loosejam.analysis.robustness import PER_PACKING, describe, summarise


def _dataset() -> xr.Dataset:
    # 2 points (mono first) x 2 protocols x 3 seeds. Protocol "a": mono phi_J rises
    # exactly linearly with the crystal-like fraction (slope 0.1, correlation +1);
    # protocol "b": phi_J on a grid of two values, fraction constant (no correlation).
    shape = (2, 2, 3)
    data = {name: np.ones(shape) for name in PER_PACKING}
    data["status"] = np.zeros(shape)
    cf = np.array([0.01, 0.02, 0.03])
    data["crystal_fraction"][:, 0] = [cf, cf / 2]
    data["crystal_fraction"][:, 1] = 0.004
    data["phi_j"][:, 0] = [0.64 + 0.1 * cf, 0.6415 + 0.1 * cf]
    data["phi_j"][:, 1] = [[0.63, 0.63025, 0.63], [0.63025, 0.63, 0.63]]
    data["max_overlap"][:, 0] = [[1e-4, 2e-4, 3e-4], [4e-4, 5e-4, 6e-4]]
    data["cpu_seconds"][:, 1] = [[10, 20, 30], [40, 50, 60]]
    ds = xr.Dataset({name: (("point", "protocol", "seed"), v) for name, v in data.items()},
                    coords={"protocol": ["a", "b"]})
    for name, v in summarise(data["phi_j"], data["status"]).items():
        ds[name] = (("point", "protocol"), v)
    return ds


def test_describe_reports_the_mono_order_phi_relation_and_ranges():
    a = describe(_dataset())[0]
    assert a.startswith("a: status 0;")
    assert "mono corr(fraction, phi_J) +1.00, slope +0.100" in a
    assert "crystal-like fraction max 3.00 %, mean mono 2.00 % binary 1.00 %" in a
    assert "max_overlap 0.0001 to 0.0006" in a
    assert "6 distinct phi_J of 6" in a and "mono mean +0.00000 from a" in a


def test_describe_counts_grid_values_and_costs_and_refuses_a_flat_fit():
    ds = _dataset()
    b = describe(ds)[1]
    assert "mono corr(fraction, phi_J) +nan, slope +nan" in b  # no spread: no line fitted
    assert "2 distinct phi_J of 6" in b
    assert "cpu 210 s (10 to 60 per packing)" in b
    offset = float(ds.phi_j_mean[0, 1] - ds.phi_j_mean[0, 0])
    assert f"mono mean {offset:+.5f} from a" in b
