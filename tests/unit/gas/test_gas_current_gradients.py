"""The gradients the coupling reads for lift and Magnus (``GasModel.primitive_gradients``) are
those of the current gas state: right before the first step (where the Runge–Kutta work array
still held zeros) and right after the state changed (where it held the previous stage's)."""

import numpy as np

from aajet.gas import GasModel, GasParams
from aajet.mesh.box import box_mesh


def _shear(model: GasModel, rate: float) -> None:
    """u_x = rate · z at uniform ρ, p (set in the conserved variables)."""
    z = model.stencil.cell_centre[:, 2]
    rho, p, g = 1.2, 1.0e5, model.params.gamma
    u = rate * z
    model.q[:, 0] = rho
    model.q[:, 1] = rho * u
    model.q[:, 2:4] = 0.0
    model.q[:, 4] = p / (g - 1.0) + 0.5 * rho * u**2
    model._update_primitives()


def _interior(model: GasModel) -> np.ndarray:
    """Cells of the central 2 × 2 × 2 block, whose least-squares stencil sees no boundary."""
    c = model.stencil.cell_centre
    return np.all((c > 2.0e-3) & (c < 4.0e-3), axis=1)


def test_lift_gradients_are_those_of_the_current_state():
    mesh = box_mesh([0.0, 0.0, 0.0], [6e-3, 6e-3, 6e-3], (6, 6, 6))
    model = GasModel(mesh, GasParams(viscous=False, turbulence="laminar"))
    inner = _interior(model)
    assert inner.sum() == 8
    _shear(model, 1.0e4)  # 1e4 1/s
    grad = model.primitive_gradients()
    # least squares is exact for a linear field away from the boundaries (1e-9 relative)
    np.testing.assert_allclose(grad[inner, 1, 2], 1.0e4, rtol=1e-9)
    np.testing.assert_allclose(grad[inner, 1, :2], 0.0, atol=1e-9 * 1.0e4)
    _shear(model, -3.0e4)  # the state changes: the gradients follow without a step
    np.testing.assert_allclose(model.primitive_gradients()[inner, 1, 2], -3.0e4, rtol=1e-9)
