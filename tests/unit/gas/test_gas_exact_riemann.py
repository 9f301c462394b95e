"""The reference exact Riemann solver against Toro's published star values (Toro 2009,
Table 4.3, tests 1–5; γ = 1.4)."""

import numpy as np
import pytest

from aajet.gas.reference.exact_riemann import RiemannState, sample, star_state

# (left, right, p*, u*) — Toro (2009) Table 4.3
TORO = [
    ((1.0, 0.0, 1.0), (0.125, 0.0, 0.1), 0.30313, 0.92745),
    ((1.0, -2.0, 0.4), (1.0, 2.0, 0.4), 0.00189, 0.00000),
    ((1.0, 0.0, 1000.0), (1.0, 0.0, 0.01), 460.894, 19.5975),
    ((1.0, 0.0, 0.01), (1.0, 0.0, 100.0), 46.0950, -6.19633),
    ((5.99924, 19.5975, 460.894), (5.99242, -6.19633, 46.0950), 1691.64, 8.68975),
]


@pytest.mark.parametrize(("left", "right", "p_star", "u_star"), TORO)
def test_star_state_matches_toro_table_4_3(left, right, p_star, u_star):
    p, u = star_state(RiemannState(*left), RiemannState(*right), 1.4)
    # the table gives 5–6 significant digits
    assert p == pytest.approx(p_star, rel=2e-5, abs=1e-5)
    assert u == pytest.approx(u_star, rel=2e-5, abs=1e-5)


def test_sod_sampled_plateaus():
    # Sod: ρ*_L = 0.42632, ρ*_R = 0.26557, shock speed 1.75216 (Toro 2009, §4.3.3)
    rho, u, p = sample(RiemannState(1, 0, 1), RiemannState(0.125, 0, 0.1), 1.4,
                       np.array([0.5, 1.5, 1.7521, 1.7523]))  # fmt: skip
    np.testing.assert_allclose(rho[:2], [0.42632, 0.26557], rtol=2e-5)
    assert rho[2] == pytest.approx(0.26557, rel=2e-5) and rho[3] == 0.125
