"""Frictional observables (loosejam.analysis.friction) on hand-built contacts."""

from __future__ import annotations

import numpy as np
import pytest

from loosejam.analysis.friction import frictional_contacts
from loosejam.dem import PairState
from loosejam.dem.effects.friction import Friction

BOX = np.full(3, 10.0)


def _chain(h):
    # spheres 0-1-2 on a line with overlap h per contact, and a loose sphere 3 far away
    r = 1.0 - h
    x = np.array([[1.0, 5, 5], [1 + r, 5, 5], [1 + 2 * r, 5, 5], [6.0, 8, 8]])
    return x, np.ones(4), np.array([1, 1, 1, 0])


def _spring_at(ratio, h, mu, kt_ratio=2 / 7):
    # the spring length whose tangential force is ratio x mu F_n at overlap h
    fn = h ** 1.5
    kt = kt_ratio * 1.5 * np.sqrt(h)
    return ratio * mu * fn / kt


def test_sliding_fraction_counts_contacts_at_the_coulomb_limit():
    h, mu = 1e-3, 0.5
    x, d, species = _chain(h)
    springs = np.array([[0.0, _spring_at(1.0, h, mu), 0.0],
                        [0.0, 0.0, _spring_at(0.5, h, mu)]])
    fc = frictional_contacts(x, d, BOX, species, PairState([0, 2], [1, 1], springs), Friction(mu))
    assert fc.sliding_fraction == pytest.approx(0.5)
    assert fc.mobilisation == pytest.approx(0.75, rel=1e-9)
    # within the stated tolerance (1e-3) of the limit still counts as sliding
    springs[1, 2] = _spring_at(0.9995, h, mu)
    fc = frictional_contacts(x, d, BOX, species, PairState([0, 2], [1, 1], springs), Friction(mu))
    assert fc.sliding_fraction == 1.0


def test_two_loaded_contacts_hold_a_frictional_sphere_but_not_a_frictionless_one():
    x, d, species = _chain(1e-3)
    frictional = frictional_contacts(x, d, BOX, species, None, Friction(0.5))
    # the middle sphere has 2 contacts; the end spheres 1 each: all three are removed
    # one after the other (the rule is iterative), and the loose sphere too
    assert frictional.n_backbone == 0 and frictional.n_rattlers == 4
    frictionless = frictional_contacts(x, d, BOX, species, None, Friction(0.0))
    assert frictionless.n_backbone == 0
    assert frictional.sliding_fraction == 0.0 == frictionless.mobilisation


def test_a_ring_of_two_contact_spheres_is_a_frictional_backbone():
    # six spheres on a hexagon in a plane, each touching two neighbours: stable with
    # friction (2 contacts each), rattlers without it (fewer than 4)
    h = 1e-3
    radius = (1.0 - h)  # side of the hexagon = centre distance
    angles = np.arange(6) * np.pi / 3
    x = 5.0 + np.column_stack([radius * np.cos(angles), radius * np.sin(angles), np.zeros(6)])
    d, species = np.ones(6), np.ones(6, np.int64)
    fc = frictional_contacts(x, d, BOX, species, None, Friction(0.5))
    assert fc.n_backbone == 6 and fc.z_backbone == pytest.approx(2.0)
    assert frictional_contacts(x, d, BOX, species, None, Friction(0.0)).n_backbone == 0


def test_unloaded_contacts_do_not_hold_a_sphere():
    # the ring with sphere 0 moved outward until its two contacts overlap by 1e-9 only
    # (a load ~1e-5 of the others'): it is a rattler, and then, iteratively, every
    # sphere of the ring (each left with one loaded contact)
    h = 1e-3
    radius = 1.0 - h
    angles = np.arange(6) * np.pi / 3
    x = 5.0 + np.column_stack([radius * np.cos(angles), radius * np.sin(angles), np.zeros(6)])
    target = 1.0 - 1e-9
    # |p0 + s e_x - p1| = target with p1 at 60 degrees: s^2 + R s + R^2 - target^2 = 0
    s = 0.5 * (-radius + np.sqrt(radius**2 - 4 * (radius**2 - target**2)))
    x[0, 0] += s
    args = (np.ones(6), BOX, np.ones(6, np.int64), None, Friction(0.5))
    assert frictional_contacts(x, *args).n_backbone == 0
    # without the load threshold the touching sphere would count
    assert frictional_contacts(x, *args, force_fraction=0.0).n_backbone == 6
    with pytest.raises(ValueError, match="force_fraction"):
        frictional_contacts(x, *args, force_fraction=1.0)


def test_bad_input_raises_naming_it():
    x, d, species = _chain(1e-3)
    with pytest.raises(ValueError, match="mu"):
        frictional_contacts(x, d, BOX, species, None, Friction(-0.1))
    with pytest.raises(ValueError, match="one row per stored contact"):
        frictional_contacts(x, d, BOX, species, PairState([0], [1], np.empty((0, 3))),
                            Friction(0.5))
