"""Standard wall functions for k–ε (log law with a y⁺ switch).

OpenFOAM-2.3.x ``nutkWallFunctionFvPatchScalarField.C`` and ``epsilonWallFunctionFvPatch-
ScalarField.C`` (constants physics.md §1.4): κ = 0.41, E = 9.8, y⁺_lam the root of
y⁺ = ln(E y⁺)/κ (11.53). For every wall face of a wall cell P at normal distance y:

    y⁺ = C_μ^¼ k_P^½ y / ν_P,
    ν_t,w = ν (y⁺ κ / ln(E y⁺) − 1) for y⁺ > y⁺_lam, else 0,
    ε_P = C_μ^¾ k_P^{3/2} / (κ y)            (fixed in wall cells, averaged over its wall faces)
    G_P = (μ + μ_t,w) |∂U/∂n|_w C_μ^¼ k_P^½ / (κ y), |∂U/∂n|_w = |u_t,P| / y.

The wall shear follows from μ + μ_t,w at the wall face in the viscous flux.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numba as nb
import numpy as np

from aajet.gas.turbulence.k_epsilon import C_MU

KAPPA = 0.41
E_LOG = 9.8


def laminar_yplus(kappa: float = KAPPA, e: float = E_LOG) -> float:
    """y⁺_lam from the fixed-point iteration y⁺ = ln(E y⁺)/κ (OpenFOAM's yPlusLam)."""
    y = 11.0
    for _ in range(100):
        y = math.log(max(e * y, 1.0)) / kappa
    return y


YPLUS_LAM = laminar_yplus()
_C_MU_25 = C_MU**0.25
_C_MU_75 = C_MU**0.75


@nb.njit(cache=True, parallel=True, error_model="numpy")
def wall_function_update(
    w: np.ndarray,
    mu: np.ndarray,
    wall_cells: np.ndarray,
    wall_offsets: np.ndarray,
    wall_bfaces: np.ndarray,
    wall_y: np.ndarray,
    normal: np.ndarray,
    n_internal: int,
    mu_t_wall: np.ndarray,
    y_plus_wall: np.ndarray,
    production_wall: np.ndarray,
) -> None:
    """Fill μ_t,w and y⁺ of wall faces (indexed by boundary face) and G of wall cells.

    Parameters
    ----------
    wall_cells : (n_wc,) cells with at least one wall face
    wall_offsets, wall_bfaces : CSR wall cell → its wall boundary faces (boundary face index b)
    wall_y : (len(wall_bfaces),) normal distance of the cell centre to each wall face [m]
    production_wall : (n_cells,) written for wall cells only
    """
    for i in nb.prange(wall_cells.shape[0]):
        c = wall_cells[i]
        rho = w[c, 0]
        k = w[c, 5]
        nu = mu[c] / rho
        sqk = math.sqrt(k)
        g_sum = 0.0
        n_f = wall_offsets[i + 1] - wall_offsets[i]
        for j in range(wall_offsets[i], wall_offsets[i + 1]):
            b = wall_bfaces[j]
            y = wall_y[j]
            f = n_internal + b
            yp = _C_MU_25 * sqk * y / nu
            if yp > YPLUS_LAM:
                nut = nu * (yp * KAPPA / math.log(E_LOG * yp) - 1.0)
            else:
                nut = 0.0
            mu_t_wall[b] = rho * nut
            y_plus_wall[b] = yp
            # |u_t| / y
            un = w[c, 1] * normal[f, 0] + w[c, 2] * normal[f, 1] + w[c, 3] * normal[f, 2]
            tx = w[c, 1] - un * normal[f, 0]
            ty = w[c, 2] - un * normal[f, 1]
            tz = w[c, 3] - un * normal[f, 2]
            mag_grad = math.sqrt(tx * tx + ty * ty + tz * tz) / y
            g_sum += (mu[c] + rho * nut) * mag_grad * _C_MU_25 * sqk / (KAPPA * y)
        production_wall[c] = g_sum / n_f


def wall_epsilon_coefficient(wall_y: np.ndarray, wall_offsets: np.ndarray) -> np.ndarray:
    """Per wall cell the mean over its wall faces of C_μ^¾/(κ y), so ε_P = coef · k_P^{3/2}."""
    counts = np.diff(wall_offsets)
    owner = np.repeat(np.arange(counts.size), counts)
    coef = np.zeros(counts.size)
    np.add.at(coef, owner, _C_MU_75 / (KAPPA * wall_y))
    return coef / np.maximum(counts, 1)


@dataclass(frozen=True, eq=False)
class WallCells:
    """Cells with wall faces and their CSR list of wall boundary faces.

    Attributes
    ----------
    cells : (n_wc,) int64
    offsets : (n_wc + 1,) int64
    bfaces : (offsets[-1],) int64 boundary face index b of each wall face
    y : (offsets[-1],) normal distance of the cell centre to each wall face [m]
    eps_coef : (n_cells,) mean of C_μ^¾/(κ y) over the cell's wall faces (0 elsewhere)
    """

    cells: np.ndarray
    offsets: np.ndarray
    bfaces: np.ndarray
    y: np.ndarray
    eps_coef: np.ndarray


def wall_cells(
    bface_cell: np.ndarray, wall_face_distance: np.ndarray, is_wall: np.ndarray, n_cells: int
) -> WallCells:
    """Wall-cell tables from the owner cell, the centre-to-face normal distance and a wall
    flag of every boundary face."""
    wall_b = np.flatnonzero(is_wall)
    cells = bface_cell[wall_b]
    order = np.argsort(cells, kind="stable")
    wall_b, cells = wall_b[order], cells[order]
    unique, counts = np.unique(cells, return_counts=True)
    offsets = np.concatenate([[0], np.cumsum(counts)]).astype(np.int64)
    y = np.ascontiguousarray(wall_face_distance[wall_b])
    eps_coef = np.zeros(n_cells)
    if wall_b.size:
        eps_coef[unique] = wall_epsilon_coefficient(y, offsets)
    return WallCells(unique.astype(np.int64), offsets, wall_b.astype(np.int64), y, eps_coef)
