"""ParticleModel: effective mass, buoyancy, sub-stepping, checkpoints, threads."""

import math

import numba
import numpy as np
import pytest

from aajet.dem import MassFlowInjector, ParticleModel, ParticleParams, ids_to_index
from aajet.dem.wall_shapes import box_walls, tube_walls

P = ParticleParams(diameter=1e-3, density=2500.0, youngs_modulus=1e7, wall_youngs_modulus=1e7,
                   time_step=5e-6, max_impact_velocity=1.0)  # fmt: skip


def test_effective_mass_and_buoyancy_of_eq3():
    """du/dt = [(ρp-ρg) V g + F] / ((ρp + C_A ρg) V), exact for constant forces (1e-12)."""
    model = ParticleModel(P)
    model.insert_particles([[0, 0, 0], [1, 0, 0]])
    rho_g = np.array([0.0, 300.0])
    f = np.array([[1e-5, 0, 0], [1e-5, 0, 0]])
    model.set_coupling(force=f, gas_density=rho_g)
    n_steps = 100
    model.run(n_steps)
    vol = math.pi / 6 * 1e-9
    a = ((2500.0 - rho_g[:, None]) * vol * np.array(P.gravity) + f) / (
        (2500.0 + 2.0 * rho_g[:, None]) * vol
    )
    t = n_steps * P.time_step
    assert model.state.velocity[:2] == pytest.approx(a * t, rel=1e-12)
    assert model.state.position[:2] - [[0, 0, 0], [1, 0, 0]] == pytest.approx(
        0.5 * a * t * t, rel=1e-9
    )


def test_advance_sub_steps_and_refuses_non_multiples():
    model = ParticleModel(P)
    model.insert_particles([[0, 0, 0]])
    assert model.advance(5e-5) == 10 and model.step_count == 10
    assert model.time == pytest.approx(5e-5)
    with pytest.raises(ValueError, match="integer multiple"):
        model.advance(2.2e-5)


def test_unknown_model_names_list_the_known_ones():
    with pytest.raises(ValueError, match="hertz_mindlin, linear_spring_dashpot"):
        ParticleModel(ParticleParams(contact_model="hertz"))
    with pytest.raises(ValueError, match="cdt, epsd2, none"):
        ParticleModel(ParticleParams(rolling_model="sds2"))


def _nozzle_run(seed=5):
    p = ParticleParams(mass_flow_rate=2e-3, injection_velocity=100.0, seed=seed)
    walls = tube_walls(0.14e-3, 0.5e-3, n_facets=16, n_axial=4)
    model = ParticleModel(p, walls)
    model.add_injector(MassFlowInjector.from_params(p, walls))
    return model


def test_injected_equals_present_plus_removed_and_checkpoint_reproduces():
    a = _nozzle_run()
    for _ in range(20):
        a.run(50)
        assert a.n_injected == a.n + a.n_removed == a.n + len(a.removed)
    assert a.n_removed > 0 and a.n > 0
    state = a.state_dict()
    a.run(300)
    b = _nozzle_run()
    b.load_state_dict(state)
    b.run(300)
    assert b.n == a.n and np.array_equal(b.state.ids[: b.n], a.state.ids[: a.n])
    assert np.array_equal(b.state.position[: b.n], a.state.position[: a.n])
    assert np.array_equal(b.removed.to_dict()["time"], a.removed.to_dict()["time"])


def test_same_seed_same_run_other_seed_other_run():
    a, b, c = _nozzle_run(1), _nozzle_run(1), _nozzle_run(2)
    for m in (a, b, c):
        m.run(600)
    assert np.array_equal(a.state.position[: a.n], b.state.position[: b.n])
    assert not np.array_equal(a.state.position[: a.n], c.state.position[: c.n])


def test_ids_are_unique_and_never_reused():
    m = _nozzle_run()
    m.run(1500)
    ids = np.concatenate([m.state.ids[: m.n], m.removed.column("id")])
    assert np.array_equal(np.sort(ids), np.arange(m.next_id))
    idx = ids_to_index(m, [m.state.ids[3], 10**9])
    assert list(idx) == [3, -1]


def test_results_independent_of_thread_count():
    """Parallel kernels: bit-identical results on 1 and 2 Numba threads (600 particles)."""
    if numba.config.NUMBA_NUM_THREADS < 2:
        pytest.skip("needs 2 Numba threads")

    def run(threads):
        numba.set_num_threads(threads)
        rng = np.random.default_rng(0)
        p = ParticleParams(
            diameter=1e-3,
            density=2500.0,
            youngs_modulus=3e7,
            wall_youngs_modulus=3e7,
            time_step=4e-6,
            max_impact_velocity=1.0,
        )
        model = ParticleModel(p, box_walls([0, 0, 0], [10e-3, 10e-3, 20e-3]))
        model.parallel_min_particles = 0
        g = (np.arange(10) + 0.5) * 1e-3
        x = np.stack(np.meshgrid(g, g, g[:6] * 1.5), -1).reshape(-1, 3)
        model.insert_particles(x, velocity=rng.normal(0, 0.1, x.shape))
        model.run(300)
        return model.state.position[: model.n].copy(), model.state.angular_velocity[: model.n]

    x1, w1 = run(1)
    x2, w2 = run(2)
    assert np.array_equal(x1, x2) and np.array_equal(w1, w2)
