"""Contact values and closures against the spec's independently computed references."""

import numpy as np
import pytest

from loosejam.theory import Closure, bmcsl_compressibility, contact_values

PHI, RR, XS = 0.5, 0.5, 0.5
REFERENCE_TOL = 1e-10


@pytest.mark.parametrize(
    ("closure", "expected"),
    [
        (Closure("bmcsl"), (3.975308641975, 6.567901234568, 4.770919067215)),
        (Closure("bmcsl_modified", 1.0, 1.0), (4.006172839506, 6.629629629630, 4.812071330590)),
    ],
)
def test_contact_values_match_spec_reference(closure, expected):
    got = contact_values(closure, PHI, RR, XS)
    np.testing.assert_allclose(got, expected, rtol=0, atol=REFERENCE_TOL)


def test_bmcsl_virial_compressibility_matches_reference():
    assert abs(float(bmcsl_compressibility(PHI, RR, XS)) - 10.858024691358) < REFERENCE_TOL


def test_bmcsl_virial_route_equals_bmcsl_equation_of_state():
    # The BMCSL equation of state written with xi_n (Boublik 1970; Mansoori 1971).
    rng = np.random.default_rng(7)
    phi, rr, xs = rng.uniform(0.05, 0.6, 50), rng.uniform(0.2, 1, 50), rng.uniform(0, 1, 50)
    m1, m2, m3 = (xs * rr**n + (1 - xs) for n in (1, 2, 3))
    xi0, xi1, xi2, xi3 = phi / m3, phi * m1 / m3, phi * m2 / m3, phi
    pressure = (
        xi0 / (1 - xi3)
        + 3 * xi1 * xi2 / (1 - xi3) ** 2
        + (3 - xi3) * xi2**3 / (1 - xi3) ** 3
    ) / xi0
    np.testing.assert_allclose(bmcsl_compressibility(phi, rr, xs), pressure, rtol=1e-13)


@pytest.mark.parametrize(
    ("kind", "mono"),
    [
        ("bmcsl", lambda p: (1 - p / 2) / (1 - p) ** 3),
        ("bmcsl_modified", lambda p: (1 - p / 2) / (1 - p) ** 3),
        ("percus_yevick", lambda p: (1 + p / 2) / (1 - p) ** 2),
    ],
)
def test_one_species_limit_is_carnahan_starling_or_percus_yevick(kind, mono):
    phi = np.linspace(0.01, 0.9, 17)
    for rr, xs in [(0.7, 0.0), (1.0, 0.4)]:
        _, g_ll, _ = contact_values(Closure(kind, 0.4, 0.85), phi, rr, xs)
        np.testing.assert_allclose(g_ll, mono(phi), rtol=1e-14)
    g_ss, _, _ = contact_values(Closure(kind, 0.4, 0.85), phi, 0.6, 1.0)
    np.testing.assert_allclose(g_ss, mono(phi), rtol=1e-14)


def test_contact_values_invariant_under_scaling_all_diameters():
    phi, rr, xs = np.meshgrid([0.3, 0.6, 0.7], [0.3, 0.8], [0.1, 0.5, 0.9], indexing="ij")
    for closure in (Closure("bmcsl"), Closure("bmcsl_modified", 0.4, 0.85),
                    Closure("percus_yevick")):
        np.testing.assert_allclose(
            contact_values(closure, phi, rr, xs, d_large=3.7),
            contact_values(closure, phi, rr, xs),
            rtol=1e-13,
        )


def test_modified_terms_vanish_exactly_for_equal_sizes():
    phi = np.linspace(0.1, 0.8, 9)
    plain = contact_values(Closure("bmcsl"), phi, 1.0, 0.3)
    modified = contact_values(Closure("bmcsl_modified", 0.4, 0.85), phi, 1.0, 0.3)
    np.testing.assert_array_equal(plain, modified)


@pytest.mark.parametrize(("kind", "n_l"), [("nope", 1.0), ("bmcsl", 0.0), ("bmcsl", -1.0)])
def test_invalid_closure_raises_naming_the_argument(kind, n_l):
    with pytest.raises(ValueError, match=r"kind|n_l"):
        Closure(kind, n_l, 1.0)
