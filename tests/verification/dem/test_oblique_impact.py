"""Oblique impacts on a wall in the gross-sliding regime against the rigid-body result.

For a solid sphere (I = 2/5 m R²) hitting a wall with normal speed |v_n| and no spin, Coulomb
friction acting throughout the contact gives (e.g. Maw, Barber & Fawcett 1976; Thornton &
Ning 1998)::

    Δv_t = -μ (1 + e) |v_n|,     Δω = (5/2) μ (1 + e) |v_n| / R,

valid while the contact point slides through the whole contact, i.e. for
tan θ > (7/2) μ (1 + e), θ the incidence angle from the normal.

Two honest caveats of the LIGGGHTS-type model are covered separately:

* the friction bound uses |F_n|, and without force clipping F_n turns slightly attractive at
  the end of a damped contact; the tangential impulse is then μ∫|F_n| > μ m (1+e)|v_n|. For
  e = 0.9 this is 0.2 % (ODE reference), so e = 0.9 is compared with the input e;
* with ``limit_normal_force`` the normal impulse is m(1 + e')|v_n| with the measured rebound e'
  (≠ e input, since clipping changes the restitution); the result is compared with e'.

The lever arm is R - δ/2 (LIGGGHTS), so the spin falls short of the rigid-body value by about
δ/2R ≈ 0.4 % here (Y = 1 GPa, 1 m/s).
"""

import math

import numpy as np
import pytest

from aajet.dem import ParticleModel, ParticleParams
from aajet.dem.contact import hertz_contact_time
from aajet.dem.materials import Y_STAR, ContactTable
from aajet.dem.wall_shapes import rectangle_walls

R = 13.5e-6
MASS = 3950.0 * 4.0 / 3.0 * math.pi * R**3
MU = 0.1
VN = 1.0


def _oblique(theta_deg, e, limit):
    base = ParticleParams(restitution=e, wall_restitution=e, friction=MU, wall_friction=MU,
                          youngs_modulus=1e9, wall_youngs_modulus=1e9, wall_poisson_ratio=0.25,
                          gravity=(0, 0, 0), max_impact_velocity=VN, rolling_model="none",
                          limit_normal_force=limit)  # fmt: skip
    y_star = ContactTable.from_params(base).props[0, 1, Y_STAR]
    t_c = hertz_contact_time(MASS, R, y_star, VN)
    p = ParticleParams(**{**base.__dict__, "time_step": t_c / 1000})
    sim = ParticleModel(p, rectangle_walls([-1e-3, -1e-3, 0], [2e-3, 0, 0], [0, 2e-3, 0]))
    vt = VN * math.tan(math.radians(theta_deg))
    sim.insert_particles([[0.3e-4, 0.1e-4, R * 1.0001]], velocity=[[vt, 0, -VN]])
    worst_ratio = 0.0
    for _ in range(3000):
        sim.step()
        if sim.state.wall_count[0]:
            f = sim.state.force[0]
            n = sim.state.wall_normal[0, 0]
            fn = f @ n
            ft = np.linalg.norm(f - fn * n)
            if ft > 0.0:
                worst_ratio = max(worst_ratio, ft / (MU * abs(fn)))
    v = sim.state.velocity[0]
    return v[0] - vt, sim.state.angular_velocity[0, 1], v[2] / VN, worst_ratio


ANGLES = [40.0, 55.0, 70.0, 85.0]  # all above the sliding threshold for e ≤ 0.9, μ = 0.1


@pytest.mark.parametrize("theta", ANGLES)
def test_gross_sliding_e09(theta):
    """Δv_t and Δω within 2 % of the rigid-body result; |F_t| ≤ μ|F_n| at every step."""
    e = 0.9
    assert math.tan(math.radians(theta)) > 3.5 * MU * (1 + e)
    dvt, dw, e_rebound, worst = _oblique(theta, e, limit=False)
    assert dvt == pytest.approx(-MU * (1 + e) * VN, rel=0.02)
    assert dw == pytest.approx(2.5 * MU * (1 + e) * VN / R, rel=0.02)
    assert worst <= 1.0 + 1e-12


@pytest.mark.parametrize("theta", ANGLES)
def test_gross_sliding_clipped_normal_force(theta):
    """e = 0.5 with F_n ≥ 0: same checks against the measured normal rebound e'."""
    dvt, dw, e_rebound, worst = _oblique(theta, 0.5, limit=True)
    assert dvt == pytest.approx(-MU * (1 + e_rebound) * VN, rel=0.02)
    assert dw == pytest.approx(2.5 * MU * (1 + e_rebound) * VN / R, rel=0.02)
    assert worst <= 1.0 + 1e-12
