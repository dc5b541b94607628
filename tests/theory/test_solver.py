"""phi_RCP solver: reference values, consistency conditions, hard cases, brentq."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import brentq

from loosejam.theory import (
    Closure,
    coordination_number,
    relative_excess,
    solve_rcp,
    solve_rcp_mono,
    volume_fraction_small,
)

PHI_CP_FCC = np.pi / np.sqrt(18.0)
CLOSURES = [
    Closure("bmcsl"),
    Closure("percus_yevick"),
    Closure("bmcsl_modified", 1.0, 1.0),
    Closure("bmcsl_modified", 0.40, 0.85),
    Closure("bmcsl_modified", 0.85, 0.40),
    Closure("bmcsl_modified", 2.5, 0.1),
]
EXACT = 1e-12


@pytest.mark.parametrize(
    ("closure", "phi_cp", "expected"),
    [
        (Closure("bmcsl"), 0.74, 0.6767954977554),
        (Closure("bmcsl"), PHI_CP_FCC, 0.6773765273542),
        (Closure("percus_yevick"), PHI_CP_FCC, 0.6589629962259),  # Zaccone's 0.659
    ],
)
def test_mono_phi_rcp_matches_reference(closure, phi_cp, expected):
    assert abs(solve_rcp_mono(closure, phi_cp=phi_cp) - expected) < 1e-10


def test_mono_z_is_twelve_at_close_packing():
    for closure in CLOSURES:
        assert abs(float(coordination_number(closure, 0.74, 1.0, 0.0)) - 12.0) < 1e-12


@pytest.mark.parametrize("closure", CLOSURES, ids=lambda c: f"{c.kind}-{c.n_l}-{c.n_s}")
def test_consistency_conditions_give_mono_value(closure):
    mono = solve_rcp_mono(closure)
    rr = np.array([0.05, 0.3, 0.5, 0.75, 0.9, 0.99, 1.0])
    np.testing.assert_allclose(solve_rcp(closure, rr, 0.0), mono, rtol=0, atol=EXACT)
    np.testing.assert_allclose(solve_rcp(closure, rr, 1.0), mono, rtol=0, atol=EXACT)
    xs = np.array([0.0, 1e-6, 0.1, 0.5, 0.9, 1.0])
    np.testing.assert_allclose(solve_rcp(closure, 1.0, xs), mono, rtol=0, atol=EXACT)


@pytest.mark.parametrize("closure", CLOSURES, ids=lambda c: f"{c.kind}-{c.n_l}-{c.n_s}")
def test_phi_rcp_invariant_under_scaling_all_diameters(closure):
    rr, xs = np.meshgrid([0.2, 0.6, 0.95], [0.01, 0.3, 0.8], indexing="ij")
    np.testing.assert_allclose(
        solve_rcp(closure, rr, xs, d_large=3.7), solve_rcp(closure, rr, xs), rtol=0, atol=EXACT
    )


@pytest.mark.parametrize("closure", CLOSURES, ids=lambda c: f"{c.kind}-{c.n_l}-{c.n_s}")
def test_hard_cases_stay_finite_and_warning_free(closure):
    # pyproject turns every warning into an error, so a divide/overflow/invalid fails.
    xs = np.array([0.0, 1e-12, 1 - 1e-12, 1.0])
    rr = np.array([1e-3, 1 - 1e-12, 1.0])
    grid_rr, grid_xs = np.meshgrid(rr, xs, indexing="ij")
    phi = solve_rcp(closure, grid_rr, grid_xs)
    assert np.all(np.isfinite(phi)) and np.all((phi > 0) & (phi < 1))
    z_near_one = coordination_number(closure, 1 - 1e-12, grid_rr, grid_xs)
    assert np.all(np.isfinite(z_near_one)) and np.all(z_near_one > 1e20)  # (1-phi)^-2 at least
    # R_r -> 1 approaches the mono value continuously; a small exponent n makes the
    # approach slow ((1e-24)^0.1 ~ 4e-3 at 1 - R_r = X_l = 1e-12), so only for n >= 0.4.
    if min(closure.n_l, closure.n_s) >= 0.4:
        np.testing.assert_allclose(phi[1:], solve_rcp_mono(closure), atol=1e-9)


@settings(max_examples=60, deadline=None)
@given(
    rr=st.floats(1e-3, 1.0),
    xs=st.floats(0.0, 1.0),
    n_l=st.floats(0.05, 3.0),
    n_s=st.floats(0.05, 3.0),
)
def test_z_increases_with_phi_and_has_a_root_in_the_unit_interval(rr, xs, n_l, n_s):
    closure = Closure("bmcsl_modified", n_l, n_s)
    phi = np.linspace(1e-6, 1 - 1e-9, 2001)
    z = coordination_number(closure, phi, rr, xs)
    assert np.all(np.diff(z) > 0)
    root = float(solve_rcp(closure, rr, xs))
    assert 0.0 < root < 1.0
    assert abs(float(coordination_number(closure, root, rr, xs)) - 6.0) < 1e-9


@pytest.mark.parametrize("closure", CLOSURES[:4], ids=lambda c: f"{c.kind}-{c.n_l}-{c.n_s}")
def test_vectorised_solver_agrees_with_brentq_pointwise(closure):
    rng = np.random.default_rng(2025)
    rr = rng.uniform(0.05, 1.0, 40)
    xs = np.concatenate([rng.uniform(0.0, 1.0, 30), 10 ** rng.uniform(-8, -1, 10)])
    phi = solve_rcp(closure, rr, xs)
    for r, x, p in zip(rr, xs, phi, strict=True):
        ref = brentq(
            lambda f, r=r, x=x: float(coordination_number(closure, f, r, x)) - 6.0,
            1e-9, 1 - 1e-12, xtol=1e-15, rtol=4 * np.finfo(float).eps,
        )
        assert abs(p - ref) < 1e-12


def test_fitted_set_has_valley_near_equal_sizes_and_few_small_spheres():
    fitted = Closure("bmcsl_modified", 0.40, 0.85)
    rr, xs = np.meshgrid(np.linspace(0.85, 0.999, 30), np.geomspace(1e-3, 0.1, 30),
                         indexing="ij")
    delta = relative_excess(fitted, rr, xs)
    assert delta.min() < -5e-4
    # Far from the boundary a mixture packs denser (no valley at R_r = 0.5, X_s = 0.5).
    assert float(relative_excess(fitted, 0.5, 0.5)) > 1e-2


def test_swapped_exponents_move_the_valley_to_large_x_small():
    # The paper's results text (n_s = 0.40, n_l = 0.85): valley at X_s -> 1 instead.
    swapped = Closure("bmcsl_modified", 0.85, 0.40)
    assert float(relative_excess(swapped, 0.95, 0.98)) < 0
    assert float(relative_excess(swapped, 0.95, 0.02)) > float(
        relative_excess(Closure("bmcsl_modified", 0.40, 0.85), 0.95, 0.02)
    )


@pytest.mark.parametrize(
    ("rr", "xs", "match"),
    [(0.0, 0.5, "size_ratio"), (1.2, 0.5, "size_ratio"), (0.5, -0.1, "x_small"),
     (0.5, 1.5, "x_small"), (np.nan, 0.5, "size_ratio")],
)
def test_out_of_range_inputs_raise_naming_the_value(rr, xs, match):
    with pytest.raises(ValueError, match=match):
        solve_rcp(Closure("bmcsl"), rr, xs)


def test_volume_fraction_small_limits():
    assert float(volume_fraction_small(0.5, 0.0)) == 0.0
    assert float(volume_fraction_small(0.5, 1.0)) == 1.0
    assert abs(float(volume_fraction_small(0.5, 0.5)) - 1 / 9) < 1e-15
