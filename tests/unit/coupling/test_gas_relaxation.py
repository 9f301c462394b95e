"""The CFL control of the quasi-steady gas updates (:class:`UpdateCfl`): steady residuals
leave the CFL alone, a residual growing as the unstable free-jet mode of the paper mesh did
(×1.35 per update) is cut within a few updates, and the CFL comes back after a quiet spell."""

import numpy as np

from aajet.coupling.gas_relaxation import UpdateCfl


def test_steady_residuals_keep_the_configured_cfl():
    control = UpdateCfl(20.0)
    rng = np.random.default_rng(1)
    for r in 1.0 + 0.3 * rng.random(200):  # ±30 % scatter, as in the stable phase (0.83–0.98)
        assert control.update(float(r)) == 20.0
    assert control.cuts == 0 and control.lowest == 20.0


def test_growing_residual_is_cut_and_recovers():
    control = UpdateCfl(20.0, window=10, recover=50)
    for _ in range(20):
        control.update(1.0)
    cfls = [control.update(1.35**k) for k in range(1, 6)]
    # 1.35² = 1.82, 1.35³ = 2.46 > 2 × 1.0: the third growing update cuts
    assert cfls[:2] == [20.0, 20.0] and cfls[2] == 10.0 and control.cuts == 1
    # growth goes on from the new level: cut again, not before window // 2 updates
    level = 1.35**5
    for k in range(1, 10):
        control.update(level * 1.35**k)
    assert control.cuts == 2 and control.cfl == 5.0 and control.lowest == 5.0
    # quiet again: the ceiling rises by 2 after 50 updates without a cut, up to 20
    trace = [control.update(1.0) for _ in range(200)]
    assert trace[0] == 5.0 and trace[-1] == 20.0
    assert max(trace[:44]) == 5.0  # held at the ceiling: 50 updates since the last cut
    assert control.cuts == 2


def test_state_round_trip_and_floor():
    control = UpdateCfl(4.0, cfl_min=1.0)
    for k in range(40):
        control.update(2.0**k)  # doubling every update: cut to the floor, never below
    assert control.cfl == 1.0 and control.lowest == 1.0
    copy = UpdateCfl(4.0)
    copy.set_state(control.state())
    assert [copy.update(1.0) for _ in range(60)] == [control.update(1.0) for _ in range(60)]
    assert control.update(float("nan")) == control.cfl  # a non-finite residual is not stored
