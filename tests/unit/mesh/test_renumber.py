"""Cell renumbering: valid OpenFOAM ordering, identical geometry, better locality."""

from __future__ import annotations

import numpy as np
import pytest

from aajet.mesh import MeshError, box_mesh
from aajet.mesh.renumber import cell_permutation, renumber_cells


@pytest.fixture(scope="module")
def mesh():
    try:
        from aajet.mesh.nozzle import NozzleMeshSpec, nozzle_mesh
        from aajet.mesh.profiles import RadiusProfile

        prof = RadiusProfile(
            kind="converging", length=0.16e-3, exit_diameter=0.28e-3, inlet_diameter=0.4e-3
        )
        return nozzle_mesh(
            NozzleMeshSpec(profile=prof, free_jet_length=0.08e-3, free_jet_width=0.4e-3)
        )
    except Exception:  # the nozzle mesher is developed separately
        sides = {"z_min": ("inlet", "inlet"), "z_max": ("outlet", "outlet")}
        return box_mesh([0, 0, 0], [3e-4, 2e-4, 4e-4], [12, 8, 10], sides=sides)


def scrambled(mesh, seed=0):
    perm = np.random.default_rng(seed).permutation(mesh.n_cells)
    return renumber_cells(mesh, perm), perm


def check_same_geometry(a, b, new_to_old):
    """b is a renumbered copy of a: cell i of b is cell new_to_old[i] of a."""
    ni = b.n_internal_faces
    o, n = b.owner[:ni], b.neighbour
    assert np.all(o < n)
    assert np.all(np.lexsort((n, o)) == np.arange(ni))  # upper-triangular order
    assert b.patches == a.patches
    for p in a.patches:
        assert b.patch_area(p.name) == pytest.approx(a.patch_area(p.name), rel=1e-13)
    assert b.volume == pytest.approx(a.volume, rel=1e-13)
    np.testing.assert_allclose(np.sort(b.cell_volumes), np.sort(a.cell_volumes), rtol=1e-12)
    np.testing.assert_allclose(b.cell_volumes, a.cell_volumes[new_to_old], rtol=1e-12)
    scale = np.abs(a.points).max()
    np.testing.assert_allclose(
        b.cell_centres, a.cell_centres[new_to_old], rtol=0, atol=1e-12 * scale
    )
    # every internal face points from its owner to its neighbour
    d = b.cell_centres[n] - b.cell_centres[o]
    assert np.all(np.einsum("ij,ij->i", b.face_area_vectors[:ni], d) > 0)

    # same faces (as point sets), same boundary owners (as cells of the old mesh)
    def face_keys(m):
        return sorted(tuple(sorted(m.face_point_list(f).tolist())) for f in range(m.n_faces))

    assert face_keys(a) == face_keys(b)
    for p in a.patches:
        old = sorted(a.owner[p.start : p.start + p.size].tolist())
        new = sorted(new_to_old[b.owner[p.start : p.start + p.size]].tolist())
        assert old == new


@pytest.mark.parametrize("order", ["hilbert", "rcm"])
def test_renumber_keeps_geometry(mesh, order):
    bad, perm = scrambled(mesh)
    check_same_geometry(mesh, bad, perm)
    good = renumber_cells(bad, order)
    check_same_geometry(bad, good, cell_permutation(bad, order))
    # locality: face neighbours end up close in memory (typical, i.e. median, index distance)
    bw_bad = np.median(np.abs(bad.neighbour - bad.owner[: bad.n_internal_faces]))
    bw_good = np.median(np.abs(good.neighbour - good.owner[: good.n_internal_faces]))
    assert bw_good < 0.2 * bw_bad
    if order == "hilbert":
        jump = np.linalg.norm(np.diff(good.cell_centres, axis=0), axis=1).mean()
        jump_bad = np.linalg.norm(np.diff(bad.cell_centres, axis=0), axis=1).mean()
        assert jump < 0.25 * jump_bad
        assert jump < 2.0 * np.cbrt(good.cell_volumes.mean())  # about one cell per step


def test_identity_is_exact(mesh):
    same = renumber_cells(mesh, "identity")
    for key in ("points", "face_offsets", "face_points", "owner", "neighbour"):
        assert np.array_equal(getattr(same, key), getattr(mesh, key)), key


def test_bad_order(mesh):
    with pytest.raises(ValueError, match="known"):
        renumber_cells(mesh, "metis")
    with pytest.raises(MeshError, match="permutation"):
        renumber_cells(mesh, np.zeros(mesh.n_cells, dtype=int))


def test_cell_owning_no_face():
    """A cell whose neighbours are all numbered lower and that touches no boundary owns no face."""
    m = box_mesh([0, 0, 0], [1, 1, 1], [3, 3, 3])
    perm = np.r_[np.arange(13), np.arange(14, 27), 13]  # the centre cell last
    r = renumber_cells(m, perm)
    assert r.n_cells == 27 and 26 not in r.owner
    assert r.volume == pytest.approx(1.0)
    assert r.cell_volumes[26] == pytest.approx(1 / 27)
