"""The one rounding rule: n_small = floor(X_s N + 1/2), shared by jamming and the verdict."""

import numpy as np
import xarray as xr

from loosejam.analysis import mono_equivalent
from loosejam.analysis.composition import is_mono_equivalent, small_count
from loosejam.jamming import composition


def test_small_count_rounds_half_up_and_caps_at_n():
    assert small_count(5000, 1e-4) == 1  # 0.5 -> 1
    assert small_count(5000, 1e-5) == 0  # 0.05 -> 0 (mono)
    assert small_count(2, 0.25) == 1 and small_count(4, 0.125) == 1  # exact halves round up
    assert small_count(10, 1.0) == 10
    xs = np.array([0.0, 0.02, 0.05, 0.1, 0.5, 0.9999, 1.0])
    assert small_count(256, xs).tolist() == [int(np.floor(x * 256 + 0.5)) for x in xs]


def test_jamming_and_the_verdict_agree_on_mono_equivalent_points():
    rr = [0.75, 0.9, 0.999, 1.0]
    xs = [0.0, 1e-4, 0.001, 0.002, 0.5, 0.998, 0.999, 1.0]
    n = 1000
    expected = np.array([[composition(n, r, x).is_mono for x in xs] for r in rr])
    assert expected.any() and not expected.all()
    ds = xr.Dataset(coords={"Rr": rr, "Xs": xs}, attrs={"n_particles": n})
    assert (mono_equivalent(ds).values == expected).all()
    assert (is_mono_equivalent(n, np.array(rr)[:, None], np.array(xs)[None, :]) == expected).all()
