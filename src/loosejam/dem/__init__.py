"""loosejam.dem: an in-house soft-sphere DEM for jamming (numba, serial), frictionless
unless a scene names friction.

Abstractions, one module each:

* :mod:`~loosejam.dem.state`: a :class:`State` holds positions, diameters, the
  periodic orthorhombic box and, only when a scene needs them, velocities, angular
  velocities and per-contact state (:class:`PairState`).
* :mod:`~loosejam.dem.laws`: contact laws (Hertz, harmonic) as typed records.
* :mod:`~loosejam.dem.effects`: optional effects (viscous damping, friction; the
  recipe for gravity, walls) as typed records plus numba hooks.
* :mod:`~loosejam.dem.scene`: a :class:`Scene` (from a config mapping) names the law,
  the skin, FIRE parameters and the effects. The kernels take the law record and the
  tuple of effect records as arguments; numba compiles one specialisation per
  combination of their *types*, into which only the named effects are inlined.
* :mod:`~loosejam.dem.neighbours`: cell grid, spatial sort, half Verlet list (CSR);
  :func:`contacts` and :func:`pairs_within` for analysis.
* :mod:`~loosejam.dem.forces`: :func:`evaluate` (energy, forces, stress, pressure).
* :mod:`~loosejam.dem.fire`: :func:`minimise` (FIRE 2.0, whole loop compiled).
* :mod:`~loosejam.dem.lbfgs`: :func:`~loosejam.dem.lbfgs.polish` (L-BFGS from a nearly
  relaxed state: the last decades of force tolerance near jamming).
* :mod:`~loosejam.dem.common`: what the kernels share (cache preparation, stop test,
  result records).
* :mod:`~loosejam.dem.dynamics`: :func:`run_dynamics` (velocity Verlet + effects).
* :mod:`~loosejam.dem.rotation`: the rigid-body kernel (translation and rotation,
  contact torques, springs carried through rebuilds) of a scene with friction.

The benchmark and its hand-written reference kernel live outside the engine, in
:mod:`loosejam.bench.dem` and :mod:`loosejam.bench.handwritten`.

Units: d_l = 1, eps = 1, m = 1, t0 = sqrt(m d_l^2 / eps); float64 throughout.

Developer pitfall: numba's on-disk cache (``cache=True``) checks only the source file
of the cached function itself. A kernel in ``fire.py`` keeps the machine code of the
``neighbours.py`` / ``forces.py`` functions it called when it was compiled, so after
editing a kernel module clear the cache directory (``NUMBA_CACHE_DIR``).
``NUMBA_DISABLE_JIT=1`` runs everything as plain Python (slow, readable tracebacks).
"""

from loosejam.dem.dynamics import DynamicsResult, run_dynamics
from loosejam.dem.effects import EFFECTS, EffectSpec, register_effect
from loosejam.dem.fire import MinimiseResult, minimise
from loosejam.dem.forces import Evaluation, evaluate
from loosejam.dem.laws import Harmonic, Hertz
from loosejam.dem.neighbours import contacts, pairs_within
from loosejam.dem.scene import FireParams, Scene
from loosejam.dem.state import PairState, State, random_state

__all__ = [
    "EFFECTS",
    "DynamicsResult",
    "EffectSpec",
    "Evaluation",
    "FireParams",
    "Harmonic",
    "Hertz",
    "MinimiseResult",
    "PairState",
    "Scene",
    "State",
    "contacts",
    "evaluate",
    "minimise",
    "pairs_within",
    "random_state",
    "register_effect",
    "run_dynamics",
]
