"""Particle state: positions, diameters, periodic box and (only if needed) velocities.

Units: lengths in d_l (the large diameter), so the box sides and diameters are
dimensionless numbers of order 1-100. Masses are not stored: the scene's ``mass`` key
sets them from the diameters (``unit``: m = 1; ``density``: m = d^3), with the moment
of inertia of a solid sphere I = m d^2 / 10.

Only a scene that needs them fills ``velocities``, ``angular_velocities`` (a scene
with friction) and ``pair_state`` (per-contact state of its effects, by particle ids:
:class:`PairState`; it survives box and diameter changes, as a contact does).

The box is orthorhombic with origin 0 and sides ``box = (L_x, L_y, L_z)``; a cube is
given by a single float. Positions may lie anywhere: every kernel uses the minimum
image and wraps into ``[0, L)`` where it needs to.

A :class:`State` also carries a private neighbour-list cache (``_neighbours``) so that
consecutive calls of :func:`loosejam.dem.minimise` reuse the Verlet list while it is
provably valid (see :mod:`loosejam.dem.neighbours` for the rule).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, NamedTuple

import numpy as np

__all__ = ["PairState", "State", "as_box", "as_diameters", "as_positions", "random_state"]


class PairState(NamedTuple):
    """Per-contact state by particle ids: row q belongs to the pair (i[q], j[q]) and is
    i's against j (e.g. friction's tangential spring, d_l); int64 (M,), int64 (M,),
    float64 (M, K)."""

    i: np.ndarray
    j: np.ndarray
    values: np.ndarray

    @classmethod
    def carried(cls, state: State, size: int) -> PairState:
        """``state.pair_state`` if it holds ``size`` doubles per contact, else an empty
        record of that width (a scene whose effects keep no or other state)."""
        carry = state.pair_state
        if carry is None or carry.values.shape[1] != size:
            return cls(np.empty(0, np.int64), np.empty(0, np.int64), np.empty((0, size)))
        return carry


def as_box(box: Any) -> np.ndarray:
    """Return the box sides as a float64 array of shape (3,).

    Units: d_l. A scalar is a cube side.
    Raises ValueError (naming ``box``) if the sides are not 3 finite positive numbers.
    """
    b = np.asarray(box, dtype=np.float64)
    if b.ndim == 0:
        b = np.full(3, float(b))
    if b.shape != (3,):
        raise ValueError(f"box must be a float or 3 side lengths, got shape {b.shape}")
    if not np.all(np.isfinite(b)) or np.any(b <= 0.0):
        raise ValueError(f"box sides must be finite and > 0, got {b.tolist()}")
    return np.ascontiguousarray(b)


def as_positions(positions: Any) -> np.ndarray:
    """Return positions as a C-contiguous float64 (N, 3) array (a copy).

    Raises ValueError (naming ``positions``) for a wrong shape or non-finite entries.
    """
    x = np.array(positions, dtype=np.float64, order="C", copy=True)
    if x.ndim != 2 or x.shape[1] != 3:
        raise ValueError(f"positions must have shape (N, 3), got {x.shape}")
    if not np.all(np.isfinite(x)):
        raise ValueError("positions must be finite")
    return x


def as_diameters(diameters: Any, n: int) -> np.ndarray:
    """Return diameters as a float64 (N,) array (a copy).

    Units: d_l. Raises ValueError (naming ``diameters``) for a wrong length or for
    non-finite or non-positive entries.
    """
    d = np.array(diameters, dtype=np.float64, copy=True).reshape(-1)
    if d.shape != (n,):
        raise ValueError(f"diameters must have shape ({n},), got {d.shape}")
    if not np.all(np.isfinite(d)) or np.any(d <= 0.0):
        raise ValueError("diameters must be finite and > 0")
    return d


def check_box_fits(box: np.ndarray, max_diameter: float) -> None:
    """Raise ValueError if a box side is not larger than twice the largest diameter.

    Why: below that a pair could touch through two periodic images at once, and the
    minimum-image convention (one image per pair) would be wrong.
    """
    if np.min(box) <= 2.0 * max_diameter:
        raise ValueError(
            f"box sides {box.tolist()} must exceed twice the largest diameter "
            f"({max_diameter:g}) for the minimum-image convention"
        )


@dataclass(eq=False)
class State:
    """Positions (N, 3), diameters (N,), box sides (3,), optional velocities (N, 3),
    angular velocities (N, 3) and per-contact state (:class:`PairState`).

    Units: d_l for lengths, velocities in d_l / t0 with t0 = sqrt(m d_l^2 / eps),
    angular velocities in 1 / t0. ``velocities`` stays None unless a scene that needs
    them is run (:func:`loosejam.dem.run_dynamics` creates them), and so do
    ``angular_velocities`` and ``pair_state`` (a scene with friction). Arrays are
    copied to float64. Raises ValueError (naming the argument) for wrong shapes,
    non-positive diameters or box sides.
    """

    positions: np.ndarray
    diameters: np.ndarray
    box: np.ndarray
    velocities: np.ndarray | None = None
    angular_velocities: np.ndarray | None = None
    pair_state: PairState | None = None
    _neighbours: Any = field(default=None, init=False, repr=False)

    def __post_init__(self) -> None:
        self.positions = as_positions(self.positions)
        self.diameters = as_diameters(self.diameters, self.positions.shape[0])
        self.box = as_box(self.box)
        for name in ("velocities", "angular_velocities"):
            value = getattr(self, name)
            if value is not None:
                v = np.array(value, dtype=np.float64, order="C", copy=True)
                if v.shape != self.positions.shape:
                    raise ValueError(f"{name} must have shape {self.positions.shape}")
                setattr(self, name, v)
        if self.pair_state is not None:
            i, j, values = self.pair_state
            self.pair_state = PairState(np.array(i, dtype=np.int64),
                                        np.array(j, dtype=np.int64),
                                        np.array(values, dtype=np.float64, ndmin=2))

    @property
    def n(self) -> int:
        """Number of particles."""
        return int(self.positions.shape[0])

    @property
    def volume(self) -> float:
        """Box volume, d_l^3."""
        return float(np.prod(self.box))

    @property
    def phi(self) -> float:
        """Packing fraction sum(pi d^3 / 6) / V (overlaps not subtracted)."""
        return float(np.pi / 6.0 * np.sum(self.diameters**3) / self.volume)

    def scale_diameters(self, factor: float) -> None:
        """Multiply all diameters by ``factor`` in place (phi scales by factor^3).

        The cached neighbour list stays valid only while the growth fits in the skin;
        the next run checks that and rebuilds if needed.
        Raises ValueError (naming ``factor``) unless factor is finite and > 0.
        """
        if not np.isfinite(factor) or factor <= 0.0:
            raise ValueError(f"factor must be finite and > 0, got {factor}")
        self.diameters *= factor

    def set_box(self, box: Any, *, affine: bool = True) -> None:
        """Change the box sides; with ``affine`` the positions are scaled with it.

        Units: d_l. Uniaxial compression: change one side only. Forces a neighbour
        list rebuild at the next run. Raises ValueError (naming ``box``) for bad sides.
        """
        new = as_box(box)
        if affine:
            self.positions *= new / self.box
        self.box = new
        self._neighbours = None

    def copy(self) -> State:
        """Deep copy (without the neighbour cache; with the per-contact state)."""
        return State(self.positions, self.diameters, self.box, self.velocities,
                     self.angular_velocities, self.pair_state)


def random_state(diameters: Any, phi: float, seed: int | np.random.Generator) -> State:
    """Uniform random positions in a cube sized so that sum(pi d^3/6) / L^3 = phi.

    Positions are ``rng.random((N, 3)) * L``, the first draw of
    ``numpy.random.default_rng(seed)``. Overlapping starts (any phi > 0) are allowed.
    Raises ValueError (naming ``phi``) unless phi is finite and > 0.
    """
    d = np.asarray(diameters, dtype=np.float64).reshape(-1)
    if not np.isfinite(phi) or phi <= 0.0:
        raise ValueError(f"phi must be finite and > 0, got {phi}")
    rng = seed if isinstance(seed, np.random.Generator) else np.random.default_rng(seed)
    side = (np.pi / 6.0 * np.sum(d**3) / phi) ** (1.0 / 3.0)
    x = rng.random((d.shape[0], 3)) * side
    return State(x, d, side)
