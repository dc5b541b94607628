"""The paper's stopping rule as a DEM runs it: damped uniaxial compression at a constant rate.

The paper: "All packings are uniaxially compressed using a quasi-static protocol until
reaching the jamming point where the average coordination number Z_c increases to six
and the increment rate of Z_c starts to demonstrate a sharp decay." This module runs
that compression with the engine's own damped dynamics (:func:`loosejam.dem.run_dynamics`,
velocity Verlet, Hertz, frictionless, the ``viscous_damping`` effect): L_z shrinks as
L_z(t) = L_z(0) exp(-rate t), applied affinely in chunks of at most ``md_chunk_strain``
(``State.set_box``), with the particles integrated in between. No new physics.

What a contact is decides the answer. In the moving state every pair with any overlap
is a *naive* contact; a compressed fluid carries its viscous stress through such
rate-made overlaps, so the naive Z is ~4.5 from the first percent of strain and
reaches 6 below jamming at every rate (docs/jamming.md, "The unconverged settings").
The *converged* count used for the stopping values is that of a relaxed
probe: at a sample (every ``md_sample_dphi`` of phi) a copy of the moving state is
relaxed at fixed box (FIRE, :func:`loosejam.jamming.protocols.paper_md.fire_relaxer`,
at most ``md_relax_max_steps``
iterations, force tolerance ``md_relax_force_tol``; :func:`relax` is the same with
damped dynamics, too slow near phi_J because the last Hertz overlaps decay only as a
power of time) and its contacts are the pairs with h = 1 - r/sigma_ij > ``md_h_min``
(1e-5: the overlap of a contact carrying a force h^(3/2) ~ 3e-8, i.e. a packing at a
pressure of order 1e-8; a capped probe of an unjammed state keeps only smaller
overlaps, a jammed one at the pressures of the stops, 1e-6 to 1e-4, overlaps of 1e-4 to
1e-3). The compression itself goes on from the moving state, so the protocol stays a
constant-rate compression and the probes only measure it. Below jamming the probes
are spaced ``md_probe_every`` samples apart; once one keeps a network (Z >= 3) the
skipped samples are probed too, and every later one.

Z over *all* particles (the paper's Z_c, rattlers included) is sampled at each probe.
Two stopping values come from one compression:

* ``paper_md_z6``: the first crossing of Z_relaxed = ``paper_z_target`` (6), interpolated
  linearly in phi between the two samples around it.
* ``paper_md_knee``: the knee of Z_relaxed(phi). With slopes s_k = (Z_{k+1} - Z_k) /
  (phi_{k+1} - phi_k) between consecutive samples, let k* be the interval of the
  largest slope (the peak of dZ/dphi); the knee is phi_m, the start of the first later
  interval m > k* whose slope has fallen below ``md_knee_fraction`` x s_{k*} (default
  0.1: the increment rate has decayed by an order of magnitude). Justification: the
  paper's words name two events, Z_c "increases to six" and its "increment rate starts
  to demonstrate a sharp decay"; the second is the end of the steep rise of Z_c, i.e.
  the first point where dZ/dphi has dropped far below its peak.
  Its dependence on its own parameter is measured by :func:`knee_phi` on the stored
  curve for several fractions (``CompressionTrace.knee_sensitivity``).

Units: d_l, eps, m = 1, t0 = sqrt(m d_l^2 / eps); rate in 1/t0; pressure eps/d_l^3.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np

from ..dem import Scene, State, contacts, evaluate, run_dynamics

__all__ = [
    "CompressionSettings",
    "CompressionTrace",
    "Sample",
    "compress",
    "contact_threshold",
    "crossing_phi",
    "knee_phi",
    "overlaps",
    "relax",
]

class CompressionSettings(Protocol):
    """The knobs :func:`compress` reads, by name (the ``paper_md_*`` protocols' settings
    record, :class:`loosejam.jamming.protocols.paper_md.PaperMDSettings`, has them; their
    ranges and defaults are the config schema's). Units: rate 1/t0, dt t0, gamma m/t0,
    skin d_l, energy eps."""

    law: str
    skin: float
    energy_tol: float
    max_force_evaluations: int
    paper_z_target: float
    md_strain_rate: float
    md_dt: float
    md_gamma: float
    md_chunk_strain: float
    md_sample_dphi: float
    md_probe_z: float
    md_probe_every: int
    md_relax_force_tol: float
    md_relax_max_steps: int
    md_h_min: float
    md_knee_fraction: float
    md_phi_max: float


#: knee fractions at which ``CompressionTrace.knee_sensitivity`` evaluates the detector.
KNEE_FRACTIONS = (0.02, 0.05, 0.1, 0.2, 0.3)


def contact_threshold(energy_tol: float, law: str = "hertz") -> float:
    """h_min: the overlap of one pair holding the pair energy ``energy_tol`` (eps).

    Hertz V = (2/5) h^(5/2) -> h_min = (5 E / 2)^(2/5); harmonic V = h^2 / 2 ->
    h_min = (2 E)^(1/2). energy_tol = 1e-16 gives 5.7e-7 (Hertz). 0 for energy_tol = 0.
    Raises ValueError for a negative energy or an unknown law.
    """
    if not (math.isfinite(energy_tol) and energy_tol >= 0.0):
        raise ValueError(f"energy_tol={energy_tol!r}: must be a finite number >= 0")
    if law == "hertz":
        return (2.5 * energy_tol) ** 0.4
    if law == "harmonic":
        return math.sqrt(2.0 * energy_tol)
    raise ValueError(f"law={law!r}: must be 'hertz' or 'harmonic'")


def overlaps(state: State) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Overlapping pairs (i, j) and their h = 1 - r/sigma_ij > 0 (minimum image).

    Units: h dimensionless (relative to sigma_ij = (d_i + d_j)/2). Raises ValueError as
    :func:`loosejam.dem.contacts`.
    """
    i, j = contacts(state.positions, state.diameters, state.box)
    dx = state.positions[j] - state.positions[i]
    dx -= state.box * np.round(dx / state.box)
    r = np.sqrt(np.einsum("ij,ij->i", dx, dx))
    sigma = 0.5 * (state.diameters[i] + state.diameters[j])
    return i, j, 1.0 - r / sigma


def _z(h: np.ndarray, n: int, h_min: float) -> float:
    return 2.0 * float(np.count_nonzero(h > h_min)) / n


@dataclass
class Relaxation:
    """A relaxed probe: its state, pressure (eps/d_l^3), energy (eps), steps, and how it
    ended ("unjammed", "balanced" or "max_steps")."""

    state: State
    pressure: float
    energy: float
    steps: int
    reason: str


def relax(state: State, scene: Scene, *, dt: float, energy_tol: float, force_tol: float,
          max_steps: int, chunk: int = 200) -> Relaxation:
    """Relax ``state`` in place at fixed box with the scene's damped dynamics.

    Runs chunks of ``chunk`` steps until the energy per particle is below
    ``energy_tol`` (eps; "unjammed"), or the largest net contact force is below
    ``force_tol`` x the mean contact force ("balanced"), or ``max_steps``. The
    criteria are FIRE's (:func:`loosejam.dem.minimise`), met here by damped Newtonian
    dynamics. Raises ValueError for dt <= 0 or max_steps < 1.
    """
    if max_steps < 1:
        raise ValueError(f"max_steps={max_steps!r}: must be >= 1")
    steps = 0
    reason = "max_steps"
    while True:
        res = run_dynamics(state, scene, n_steps=min(chunk, max_steps - steps) or 1, dt=dt)
        steps += res.steps
        if res.potential_energy / state.n < energy_tol:
            reason = "unjammed"
            break
        ev = evaluate(state.positions, state.diameters, state.box, scene.law, eps=scene.eps)
        if ev.n_contacts and np.max(np.linalg.norm(ev.forces, axis=1)) < (
            force_tol * ev.mean_contact_force
        ):
            reason = "balanced"
            break
        if steps >= max_steps:
            break
    return Relaxation(state, res.pressure, res.potential_energy, steps, reason)


@dataclass
class Sample:
    """One sample of the compression: phi, Z of the moving state (pairs with any overlap)
    and its pressure; and, where probed, Z of the relaxed probe (pairs with h > h_min),
    its pressure, largest overlap h, steps and end reason."""

    phi: float
    z_naive: float
    pressure_moving: float
    z_relaxed: float = math.nan
    pressure_relaxed: float = math.nan
    max_overlap_relaxed: float = math.nan
    relax_steps: int = 0
    relax_reason: str = ""


@dataclass
class CompressionTrace:
    """All samples of one compression, the relaxed probe states (by sample index),
    the dynamics steps (force evaluations), and the settings used."""

    samples: list[Sample] = field(default_factory=list)
    probes: dict[int, State] = field(default_factory=dict)
    force_evaluations: int = 0
    z_target: float = 6.0
    knee_fraction: float = 0.1

    def arrays(self, which: str = "relaxed") -> tuple[np.ndarray, np.ndarray]:
        """(phi, Z) of the probed samples ("relaxed") or of all samples ("naive")."""
        if which == "naive":
            return (np.array([s.phi for s in self.samples]),
                    np.array([s.z_naive for s in self.samples]))
        if which != "relaxed":
            raise ValueError(f"which={which!r}: must be 'relaxed' or 'naive'")
        keep = [s for s in self.samples if math.isfinite(s.z_relaxed)]
        return np.array([s.phi for s in keep]), np.array([s.z_relaxed for s in keep])

    def z6(self, which: str = "relaxed") -> float:
        """phi where Z first reaches ``z_target`` (NaN if never)."""
        return crossing_phi(*self.arrays(which), self.z_target)

    def knee(self, which: str = "relaxed", fraction: float | None = None) -> float:
        """phi of the knee of Z(phi) (see :func:`knee_phi`; NaN if not found)."""
        frac = self.knee_fraction if fraction is None else fraction
        return knee_phi(*self.arrays(which), frac)

    def knee_sensitivity(self, which: str = "relaxed") -> dict[float, float]:
        """Knee phi for each of ``KNEE_FRACTIONS``."""
        return {f: self.knee(which, f) for f in KNEE_FRACTIONS}

    def sample_at(self, phi: float) -> int:
        """Index of the first probed sample at or above ``phi`` (the state a stop uses)."""
        for k, s in enumerate(self.samples):
            if math.isfinite(s.z_relaxed) and s.phi >= phi - 1e-12:
                return k
        raise ValueError(f"no probed sample at or above phi={phi}")


def crossing_phi(phi: np.ndarray, z: np.ndarray, target: float) -> float:
    """First phi where the sampled Z(phi) reaches ``target``, linear between samples.

    If the first sample is already at or above target, its phi. NaN if Z never reaches
    it. Dimensionless. Raises ValueError for unequal lengths.
    """
    phi, z = np.asarray(phi, float), np.asarray(z, float)
    if phi.shape != z.shape:
        raise ValueError(f"phi and z must have equal shapes, got {phi.shape}, {z.shape}")
    above = np.nonzero(z >= target)[0]
    if above.size == 0:
        return math.nan
    k = int(above[0])
    if k == 0:
        return float(phi[0])
    frac = (target - z[k - 1]) / (z[k] - z[k - 1])
    return float(phi[k - 1] + frac * (phi[k] - phi[k - 1]))


def knee_phi(phi: np.ndarray, z: np.ndarray, fraction: float = 0.1) -> float:
    """Knee of Z(phi): where dZ/dphi, after its peak, first falls below ``fraction`` x peak.

    Slopes s_k = (z_{k+1} - z_k)/(phi_{k+1} - phi_k); k* = argmax s; the knee is
    phi_m for the first m > k* with s_m < fraction * s_{k*} (the start of the first slow
    interval: the end of the steep rise). NaN if there are fewer than 3 samples, no
    positive peak, or no such m yet. Raises ValueError for a fraction outside (0, 1)
    or unequal lengths.
    """
    if not 0.0 < fraction < 1.0:
        raise ValueError(f"fraction={fraction!r}: must lie in (0, 1)")
    phi, z = np.asarray(phi, float), np.asarray(z, float)
    if phi.shape != z.shape:
        raise ValueError(f"phi and z must have equal shapes, got {phi.shape}, {z.shape}")
    if phi.size < 3:
        return math.nan
    slope = np.diff(z) / np.diff(phi)
    peak = int(np.argmax(slope))
    if not slope[peak] > 0.0:
        return math.nan
    later = np.nonzero(slope[peak + 1:] < fraction * slope[peak])[0]
    if later.size == 0:
        return math.nan
    return float(phi[peak + 1 + int(later[0])])


def compress(state: State, settings: CompressionSettings, *, relaxer=None, progress=None,
             extra_samples: int = 4, naive_only: bool = False) -> CompressionTrace:
    """Compress ``state`` (in place) uniaxially along z at the strain rate ``md_strain_rate``.

    ``settings``: the damped compression's knobs (:class:`CompressionSettings`; the
    ``paper_md_*`` protocols' record has them). Damped velocity Verlet (``md_dt`` in
    t0, viscous damping ``md_gamma`` in m/t0, the contact ``law``, Verlet ``skin``);
    L_z is multiplied by exp(-rate dt n) every n steps, n chosen so that one affine
    step compresses by at most ``md_chunk_strain``. Every ``md_sample_dphi`` of phi the
    naive Z (any overlap) is taken. Probes (a relaxed copy, counting pairs with h >
    ``md_h_min``): once the naive Z has reached ``md_probe_z``, every
    ``md_probe_every``-th sample is probed while the probes relax to unjammed states
    (their Z is ~0); at the first probe that stays jammed, the stored samples since the
    previous probe are probed too, and from then on every sample. So the relaxed Z(phi)
    is known at every sample around and above jamming, where both stops lie, and
    coarsely below. Stops ``extra_samples`` samples after both the Z =
    ``paper_z_target`` crossing and the knee (``md_knee_fraction``) of the relaxed
    curve are found, at ``md_phi_max``, or past ``max_force_evaluations`` dynamics
    steps (then a stop may be NaN). ``progress``: a text stream for one line per sample
    (None: silent). ``relaxer``: a callable ``relaxer(state) -> Relaxation`` that
    relaxes a probe in place at fixed box; None uses :func:`relax` (damped dynamics to
    ``energy_tol``, ``md_relax_force_tol``, at most ``md_relax_max_steps`` steps, whose
    last overlaps decay only as a power law of time under Hertz: dh/dt ~
    -h^(3/2)/gamma; the protocol's FIRE relaxer,
    :func:`loosejam.jamming.protocols.paper_md.fire_relaxer`, is the fast one).
    A probe counts as jammed when its Z reaches paper_z_target / 2 (a jammed network
    has Z ~ 6 less the rattlers; an unjammed probe, even one capped before E/N fell
    below energy_tol, has almost no pairs above h_min). ``naive_only``: no probes at
    all; the compression stops once the naive curve's two stops are found (the
    unconverged settings of the issue).
    Raises ValueError for a non-positive rate, dt, chunk strain or sample spacing, or a
    probe spacing below 1.
    """
    s = settings
    law, skin, energy_tol = s.law, s.skin, s.energy_tol
    rate, dt, gamma = s.md_strain_rate, s.md_dt, s.md_gamma
    chunk_strain, sample_dphi = s.md_chunk_strain, s.md_sample_dphi
    probe_z, probe_every, h_min = s.md_probe_z, s.md_probe_every, s.md_h_min
    relax_force_tol, relax_max_steps = s.md_relax_force_tol, s.md_relax_max_steps
    z_target, knee_fraction, phi_max = s.paper_z_target, s.md_knee_fraction, s.md_phi_max
    max_force_evaluations = s.max_force_evaluations
    for name, value in (("md_strain_rate", rate), ("md_dt", dt),
                        ("md_chunk_strain", chunk_strain), ("md_sample_dphi", sample_dphi)):
        if not (math.isfinite(value) and value > 0.0):
            raise ValueError(f"{name}={value!r}: must be a finite number > 0")
    if int(probe_every) != probe_every or probe_every < 1:
        raise ValueError(f"md_probe_every={probe_every!r}: must be an integer >= 1")
    scene = Scene.from_config({"law": law, "skin": skin,
                               "effects": [{"name": "viscous_damping", "gamma": gamma}]})
    n_chunk = max(10, round(chunk_strain / (rate * dt)))
    factor = math.exp(-rate * dt * n_chunk)
    trace = CompressionTrace(z_target=z_target, knee_fraction=knee_fraction)

    def probe(k: int, moving: State) -> bool:
        copy = moving.copy()
        if relaxer is None:
            rel = relax(copy, scene, dt=dt, energy_tol=energy_tol, force_tol=relax_force_tol,
                        max_steps=relax_max_steps)
        else:
            rel = relaxer(copy)
        trace.force_evaluations += rel.steps
        _, _, hp = overlaps(copy)
        smp = trace.samples[k]
        smp.z_relaxed = _z(hp, copy.n, h_min)
        smp.pressure_relaxed = rel.pressure
        smp.max_overlap_relaxed = float(hp.max()) if hp.size else 0.0
        smp.relax_steps, smp.relax_reason = rel.steps, rel.reason
        copy.velocities = None
        trace.probes[k] = copy
        # jammed: the probe kept a contact network (a capped probe of an unjammed state
        # may end above energy_tol, but without contacts above h_min)
        return smp.z_relaxed >= 0.5 * z_target

    gate = False
    jammed = False
    last_probe = -probe_every
    pending: dict[int, State] = {}
    next_phi = state.phi
    done_at = None
    while state.phi < phi_max and trace.force_evaluations < max_force_evaluations:
        if state.phi >= next_phi:
            next_phi = state.phi + sample_dphi
            _, _, h = overlaps(state)
            moving = evaluate(state.positions, state.diameters, state.box, law)
            k = len(trace.samples)
            trace.samples.append(Sample(state.phi, _z(h, state.n, 0.0), moving.pressure))
            gate = not naive_only and (gate or trace.samples[k].z_naive >= probe_z)
            if jammed:
                probe(k, state)
            elif gate and k - last_probe >= probe_every:
                if probe(k, state):
                    jammed = True
                    for kk, snap in pending.items():
                        probe(kk, snap)
                last_probe = k
                pending.clear()
            elif gate:
                pending[k] = state.copy()
            if progress is not None:
                smp = trace.samples[k]
                print(f"[md] phi={smp.phi:.5f} z_naive={smp.z_naive:.3f} "
                      f"p={smp.pressure_moving:.2e} z_relaxed={smp.z_relaxed:.3f} "
                      f"relax={smp.relax_steps} {smp.relax_reason} "
                      f"evals={trace.force_evaluations}", file=progress, flush=True)
            which = "naive" if naive_only else "relaxed"
            if done_at is None and math.isfinite(trace.z6(which)) and math.isfinite(
                    trace.knee(which)):
                done_at = k
            if done_at is not None and k >= done_at + extra_samples:
                break
        box = state.box.copy()
        box[2] *= factor
        state.set_box(box)
        run_dynamics(state, scene, n_steps=n_chunk, dt=dt)
        trace.force_evaluations += n_chunk
    return trace
