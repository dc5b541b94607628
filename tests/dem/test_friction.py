"""Friction as a scene effect: the sliding limit, springs across rebuilds and periodic
images, conservation laws, the frictionless limit bit for bit, the numpy twin, errors."""

from __future__ import annotations

import numpy as np
import pytest
from numba import types

from loosejam.dem import Scene, State, minimise, random_state, run_dynamics
from loosejam.dem.lbfgs import polish
from tests.dem import naive
from tests.dem.conftest import binary

MU = 0.5


def _scene(mu=MU, **extra):
    effects = [{"name": "viscous_damping", "gamma": extra.pop("gamma", 0.2)},
               {"name": "friction", "mu": mu, **extra.pop("friction", {})}]
    return Scene.from_config({"effects": effects, **extra})


def _sheared_packing(n=200, seed=4):
    """A minimised binary packing at phi = 0.66 with random v and w: many contacts,
    sliding and sticking ones."""
    st = random_state(binary(n, 0.8), 0.66, seed)
    minimise(st, Scene(), max_steps=4000, force_tol=1e-4)
    rng = np.random.default_rng(seed)
    st.velocities = rng.normal(size=(n, 3)) * 0.02
    st.angular_velocities = rng.normal(size=(n, 3)) * 0.05
    return st


def test_sliding_impact_transfers_mu_times_the_normal_impulse():
    # Spheres d = 1 and 0.8 (m = d^3, I = m d^2 / 10) meet head on along x, spinning
    # about z: the contact slips by ~0.2 d_l/t0 and friction removes only 7e-3 of it, so
    # it slides throughout. Stiff contacts (eps = 1e12) keep the overlap (h ~ 3e-7)
    # and the turn of the normal during the contact (~1e-7 rad) below the tolerance.
    d = np.array([1.0, 0.8])
    m, radius = d**3, d / 2
    inertia = m * d**2 / 10
    mu, vn = 0.1, 0.01
    x = np.array([[5.0, 5.0, 5.0], [5.0 + radius.sum() + 1e-8, 5.0, 5.0]])
    v0 = np.array([[vn * m[1] / m.sum(), 0, 0], [-vn * m[0] / m.sum(), 0, 0]])
    w0 = np.array([[0, 0, 0.3], [0, 0, 0.1]])
    st = State(x, d, 10.0, velocities=v0, angular_velocities=w0)
    scene = Scene.from_config({"eps": 1e12, "mass": "density",
                               "effects": [{"name": "friction", "mu": mu}]})
    res = run_dynamics(st, scene, n_steps=3000, dt=1e-7)
    assert res.n_contacts == 0  # apart again
    impulse = m[0] * (st.velocities[0] - v0[0])  # on sphere 0; n = +x
    j_n, j_t = -impulse[0], -impulse[1]
    assert j_n > 0.9 * 2 * vn * m.prod() / m.sum()  # nearly elastic
    assert abs(j_t / (mu * j_n) - 1.0) < 1e-6
    # slip of 0 against 1 at the contact point: u = v0 + w0 x R0 n - (v1 + w1 x (-R1 n));
    # a tangential impulse J on 0 (-J on 1) changes it by J (1/m0 + 1/m1 + R0^2/I0 +
    # R1^2/I1) (rigid spheres, arm R: the overlap is gone before and after)
    n = np.array([1.0, 0.0, 0.0])

    def slip(v, w):
        return (v[0] + np.cross(w[0], radius[0] * n)) - (v[1] + np.cross(w[1], -radius[1] * n))

    change = slip(st.velocities, st.angular_velocities)[1] - slip(v0, w0)[1]
    expected = impulse[1] * (1 / m[0] + 1 / m[1] + radius[0]**2 / inertia[0]
                             + radius[1]**2 / inertia[1])
    assert abs(change / expected - 1.0) < 1e-6
    assert np.allclose(m @ st.velocities, m @ v0, rtol=0, atol=1e-17)


def test_springs_survive_verlet_rebuilds():
    # The same frictional run with skin 0.3 and with skin 0.01 (a rebuild every few
    # steps): if a rebuild lost or misplaced a spring, the tangential forces would
    # differ at O(mu F_n) and the states at O(1e-4); they agree to round-off.
    st = _sheared_packing()
    a, b = st.copy(), st.copy()
    ra = run_dynamics(a, _scene(skin=0.3), n_steps=400, dt=0.02)
    rb = run_dynamics(b, _scene(skin=0.01), n_steps=400, dt=0.02)
    assert rb.n_rebuilds >= 40 and ra.n_rebuilds <= 2
    assert 0.02 < ra.sliding_fraction < 0.98  # both sliding and sticking contacts
    assert np.max(np.abs(naive.min_image(a.positions - b.positions, a.box))) < 1e-9
    assert np.max(np.abs(a.angular_velocities - b.angular_velocities)) < 1e-9
    # and the history matters: dropping it (a fresh copy per call) changes the state
    c = st.copy()
    for _ in range(4):
        c.pair_state = None
        run_dynamics(c, _scene(skin=0.3), n_steps=100, dt=0.02)
    assert np.max(np.abs(naive.min_image(a.positions - c.positions, a.box))) > 1e-6


def test_springs_survive_a_box_rescale_between_calls():
    # A call split in two with an identity rescale between (set_box drops the list)
    # continues from the springs kept on the state by particle ids.
    st = _sheared_packing(120)
    scene = _scene()
    one = st.copy()
    run_dynamics(one, scene, n_steps=200, dt=0.02)
    assert one.pair_state is not None and len(one.pair_state.i) > 100
    two = st.copy()
    run_dynamics(two, scene, n_steps=100, dt=0.02)
    springs = two.pair_state
    two.set_box(two.box * 1.0)
    assert two._neighbours is None
    run_dynamics(two, scene, n_steps=100, dt=0.02)
    # the split run repeats the opening pass (no spring update) at step 100 with
    # full-step velocities: close, not identical; without the springs it is far off
    three = st.copy()
    run_dynamics(three, scene, n_steps=100, dt=0.02)
    three.pair_state = None
    three.set_box(three.box * 1.0)
    run_dynamics(three, scene, n_steps=100, dt=0.02)
    err_two = np.max(np.abs(naive.min_image(one.positions - two.positions, one.box)))
    err_three = np.max(np.abs(naive.min_image(one.positions - three.positions, one.box)))
    assert err_two < 1e-3 * err_three
    assert springs.values.shape == (len(springs.i), 3)


def test_contact_across_the_periodic_boundary_matches_the_same_contact_inside():
    d = np.array([1.0, 0.9])
    v = np.array([[0.0, 0.01, 0.0], [0.0, -0.02, 0.01]])
    w = np.array([[0.1, 0.0, 0.3], [0.0, -0.2, 0.1]])
    inside = np.array([[3.0, 3.0, 3.0], [3.9, 3.1, 3.05]])
    shift = np.array([6.0 - 3.45, 0.0, 0.0])  # the contact point onto x = L = 6
    out = []
    for x in (inside, (inside + shift) % 6.0):
        st = State(x, d, 6.0, velocities=v, angular_velocities=w)
        out.append(run_dynamics(st, _scene(gamma=0.0), n_steps=30, dt=0.01))
        assert st.pair_state is not None and len(st.pair_state.i) == 1
    assert out[0].n_contacts == out[1].n_contacts == 1
    assert np.allclose(out[0].forces, out[1].forces, rtol=0, atol=1e-13)
    assert np.allclose(out[0].torques, out[1].torques, rtol=0, atol=1e-13)
    assert np.allclose(out[0].stress, out[1].stress, rtol=0, atol=1e-13)
    assert np.linalg.norm(out[0].torques) > 1e-5


def test_mu_zero_with_rotation_reproduces_the_frictionless_trajectory_bit_for_bit():
    st = _sheared_packing()
    st.angular_velocities = None
    a, b = st.copy(), st.copy()
    damp = {"name": "viscous_damping", "gamma": 0.3}
    ra = run_dynamics(a, Scene.from_config({"effects": [damp]}), n_steps=500, dt=0.03)
    rb = run_dynamics(b, Scene.from_config({"effects": [damp, {"name": "friction", "mu": 0}]}),
                      n_steps=500, dt=0.03)
    assert a.positions.tobytes() == b.positions.tobytes()
    assert a.velocities.tobytes() == b.velocities.tobytes()
    assert ra.kinetic_energy == rb.kinetic_energy and ra.n_rebuilds == rb.n_rebuilds
    assert rb.rotational_kinetic_energy == 0.0 and np.all(b.angular_velocities == 0.0)


def test_frictionless_dynamics_compiles_without_per_contact_state():
    # The damped frictionless scene runs dynamics_kernel, whose arguments hold no
    # angular velocity, torque or per-contact array; the rigid-body kernel is not used.
    from loosejam.dem.dynamics import dynamics_kernel
    from loosejam.dem.rotation import rigid_dynamics_kernel

    st = _sheared_packing(60)
    st.angular_velocities = None
    before = len(rigid_dynamics_kernel.signatures)
    damped = Scene.from_config({"effects": [{"name": "viscous_damping", "gamma": 0.5}]})
    run_dynamics(st, damped, n_steps=10, dt=0.02)
    assert len(rigid_dynamics_kernel.signatures) == before
    assert st.angular_velocities is None and st.pair_state is None
    sig = next(s for s in dynamics_kernel.signatures if "ViscousDamping" in str(s))
    # (nl, v, f, law, effects, dt, n_steps, rebuild_first): the list record and v, f
    assert len(sig) == 8 and str(sig[0]).startswith("VerletArrays(")
    assert [isinstance(a, types.Array) for a in sig[1:]] == [True, True] + [False] * 5


def test_free_frictional_cluster_conserves_momentum_and_angular_momentum():
    # 27 spheres in a compressed cube cluster, mu = 0.5, no damping, in a large box:
    # linear momentum and angular momentum (orbital + spin about the origin) are
    # conserved to round-off, the latter because the branch vectors a_i - a_j = r_ij
    # put the contact forces' moments in balance (docs/dem.md, "Friction").
    rng = np.random.default_rng(1)
    g = np.stack(np.meshgrid(*[np.arange(3)] * 3, indexing="ij"), -1).reshape(-1, 3)
    x = 10.0 + 0.9 * g + rng.normal(size=(27, 3)) * 0.01
    d = rng.uniform(0.9, 1.0, 27)
    v = rng.normal(size=(27, 3)) * 0.02
    v -= v.mean(axis=0)
    w = rng.normal(size=(27, 3)) * 0.1
    st = State(x, d, 24.0, velocities=v, angular_velocities=w)
    scene = Scene.from_config({"mass": "density", "effects": [{"name": "friction", "mu": 0.5}]})
    m = d**3
    inertia = m * d**2 / 10

    def momenta(s):
        p = m @ s.velocities
        ang = np.sum(m[:, None] * np.cross(s.positions, s.velocities), axis=0)
        return p, ang + inertia @ s.angular_velocities

    p0, l0 = momenta(st)
    spin0 = inertia @ st.angular_velocities
    res = run_dynamics(st, scene, n_steps=300, dt=0.01)
    p1, l1 = momenta(st)
    # the cluster has no cohesion and opens up; its contacts did exchange spin
    assert np.max(np.abs(inertia @ st.angular_velocities - spin0)) > 1e-3
    assert res.steps == 300
    assert np.max(np.abs(p1 - p0)) < 1e-15
    assert np.max(np.abs(l1 - l0)) < 1e-13 * np.max(np.abs(l0)) + 1e-14


def test_rigid_kernel_matches_its_numpy_twin():
    # 20 spheres compressed in a small periodic box, friction with tangential damping, translational
    # and rotational damping, density masses: kernel and twin to 1e-11 after 150 steps,
    # with the final contact forces, torques and the virial of the full contact force.
    rng = np.random.default_rng(3)
    d = rng.uniform(0.7, 1.0, 20)
    start = State(rng.uniform(0, 2.1, (20, 3)), d, 2.1)  # phi ~ 0.7, periodic
    minimise(start, Scene(), max_steps=2000, force_tol=1e-3)
    x = start.positions
    v = rng.normal(size=(20, 3)) * 0.01
    w = rng.normal(size=(20, 3)) * 0.1
    st = State(x, d, 2.1, velocities=v, angular_velocities=w)
    scene = Scene.from_config({"mass": "density", "skin": 0.05, "effects": [
        {"name": "viscous_damping", "gamma": 0.1, "gamma_rot": 0.02},
        {"name": "friction", "mu": 0.3, "stiffness_ratio": 0.4, "gamma_t": 0.05}]})
    res = run_dynamics(st, scene, n_steps=150, dt=0.02)
    tx, tv, tw, tf, tt, ts, springs = naive.frictional_run(
        x, d, 2.1, v, w, mu=0.3, ratio=0.4, gamma_t=0.05, gamma=0.1, gamma_rot=0.02,
        dt=0.02, steps=150, density=True)
    assert res.n_rebuilds >= 2 and len(springs) >= 5
    assert np.allclose(naive.min_image(st.positions - tx, st.box), 0.0, rtol=0, atol=1e-11)
    assert np.allclose(st.velocities, tv, rtol=0, atol=1e-11)
    assert np.allclose(st.angular_velocities, tw, rtol=0, atol=1e-11)
    assert np.allclose(res.forces, tf, rtol=0, atol=1e-11)
    assert np.allclose(res.torques, tt, rtol=0, atol=1e-11)
    assert np.allclose(res.stress, ts, rtol=0, atol=1e-12)
    assert abs(res.stress[0, 1] - res.stress[1, 0]) > 1e-9  # tangential forces: asymmetric
    got = {(min(i, j), max(i, j)): (val if i < j else -val)
           for i, j, val in zip(*st.pair_state, strict=True)}
    assert got.keys() == springs.keys()
    for key, val in springs.items():
        assert np.allclose(got[key], val, rtol=0, atol=1e-11)
    assert res.rotational_kinetic_energy == pytest.approx(
        0.5 * np.sum(d**5 / 10 * np.sum(tw**2, axis=1)), rel=1e-10)


@pytest.mark.parametrize(("config", "key"), [
    ({"effects": [{"name": "friction", "mu": -0.1}]}, "friction: mu"),
    ({"effects": [{"name": "friction", "stiffness_ratio": 0.0}]}, "friction: stiffness_ratio"),
    ({"effects": [{"name": "friction", "gamma_t": -1}]}, "friction: gamma_t"),
    ({"effects": [{"name": "friction", "muu": 0.1}]}, "friction: unknown keys"),
    ({"effects": [{"name": "viscous_damping", "gamma_rot": -1}]}, "viscous_damping: gamma_rot"),
    ({"mass": "heavy"}, "mass must be one of"),
])
def test_bad_friction_keys_raise_one_line_naming_the_key(config, key):
    with pytest.raises(ValueError, match=key) as err:
        Scene.from_config(config)
    assert "\n" not in str(err.value)


def test_minimisers_refuse_a_frictional_scene():
    st = random_state(binary(20), 0.3, 1)
    for run in (minimise, polish):
        with pytest.raises(ValueError, match=r"effects: .* refuses the non-conservative "
                                             r"effect 'friction'"):
            run(st, _scene())


def test_damped_frictional_packing_comes_to_rest_in_mechanical_balance():
    # What the frictional protocol needs: damped dynamics relaxes a compressed
    # frictional packing, and forces and torques are there to test its balance.
    # (Measured: after 3000 and 6000 steps, max |T_i|/d_i = 1.4e-4 and 8.5e-5, max |F_i|
    # = 1.9e-5 and 6.9e-6, in a packing at p = 1.6e-3 with mean contact force ~ 1e-2.)
    st = _sheared_packing(150)
    first = run_dynamics(st, _scene(gamma=1.0), n_steps=3000, dt=0.05)
    res = run_dynamics(st, _scene(gamma=1.0), n_steps=3000, dt=0.05)
    assert res.kinetic_energy < 1e-9 and res.rotational_kinetic_energy < 3e-9
    torque = np.max(np.linalg.norm(res.torques, axis=1) / st.diameters)
    assert torque < 1e-4 < np.max(np.linalg.norm(first.torques, axis=1) / st.diameters)
    assert np.max(np.linalg.norm(res.forces, axis=1)) < 1e-5
    assert res.pressure > 1e-3 and res.n_contacts > 400 and 0.0 < res.sliding_fraction < 0.2


def test_schema_scene_defaults_are_the_engines():
    import yaml

    from loosejam.config import schema_path
    from loosejam.dem.effects.friction import Friction
    from loosejam.dem.effects.viscous_damping import ViscousDamping

    defs = yaml.safe_load(schema_path().read_text())["$defs"]
    scene = Scene()
    for key, rule in defs["scene"]["properties"].items():
        if key != "effects":
            assert getattr(scene, key) == rule["default"], key
    for key, rule in defs["friction"]["properties"].items():
        if key != "name":
            assert Friction._field_defaults[key] == pytest.approx(rule["default"], rel=1e-15)
    assert defs["viscous_damping"]["properties"]["gamma"]["default"] == \
        ViscousDamping._field_defaults["gamma"]
    assert set(defs["scene"]["properties"]["effects"]["items"]["anyOf"][0]["enum"]) == \
        {"viscous_damping", "friction"}
