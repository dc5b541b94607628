"""The theory's Delta = 0 line: interpolation against the exact root, per grid size."""

from __future__ import annotations

import numpy as np
import pytest

from loosejam.theory.closures import Closure
from loosejam.theory.contour import contour_cost, valley_boundary

FITTED = Closure("bmcsl_modified", 0.40, 0.85)


def test_valley_boundary_interpolates_linear_rows_exactly_and_skips_the_mono_ends():
    x = np.array([0.0, 0.1, 0.2, 0.4, 1.0])
    delta = np.array([
        [0.0, -0.3, -0.1, 0.1, 0.0],   # edge between 0.2 and 0.4 at 0.3 (linear)
        [0.0, -0.2, -0.1, -0.05, 0.0],  # valley up to the mono end: no edge
        [0.0, 0.1, 0.2, 0.3, 0.0],      # no valley
    ])
    x_star, bracket = valley_boundary(x, delta)
    assert x_star[0] == pytest.approx(0.3, abs=1e-15) and bracket[0] == 2
    assert np.isnan(x_star[1:]).all() and list(bracket[1:]) == [-1, -1]
    with pytest.raises(ValueError, match="does not match"):
        valley_boundary(x, delta[:, :3])


def test_contour_error_falls_at_second_order_once_the_grid_resolves_the_edges():
    cost = contour_cost(FITTED, [41, 81, 161], repeats=1)
    error = cost["max_error"]
    assert np.all(cost["rows"] == 40)  # the R_r < 1 rows of the 41 x 41 grid
    # linear interpolation: error ~ h^2, so halving h divides it by ~4 (2.5 allows for
    # the log-spaced X_s nodes, which are not nested between grids)
    assert error[0] / error[1] > 2.5 and error[1] / error[2] > 2.5
    assert error[2] < 2e-3
    assert np.all(cost["solve_seconds"] > 0)


def test_coarse_grids_miss_the_edge_near_r_r_09_and_say_so():
    # On 11 x 11 the valley at R_r = 0.9 seems to reach X_s = 1: the full distance
    # to the true edge (~0.65) is the error, not a silently dropped row.
    cost = contour_cost(FITTED, [11, 41], repeats=1)
    assert cost["max_error"][0] > 0.3 > cost["max_error"][1]


def test_contour_cost_rejects_grids_that_do_not_share_rows():
    with pytest.raises(ValueError, match="multiple"):
        contour_cost(FITTED, [11, 16])
    with pytest.raises(ValueError, match="repeats"):
        contour_cost(FITTED, [11, 21], repeats=0)
