"""Summary statistics of a mesh as a JSON-ready dict (sizes, patches, volumes, quality)."""

from __future__ import annotations

from typing import Any

import numpy as np

from aajet.mesh.core import Mesh
from aajet.mesh.quality import QualityReport, quality_report


def mesh_statistics(mesh: Mesh, quality: QualityReport | None = None) -> dict[str, Any]:
    """Sizes, patches, volumes and quality of a mesh.

    Parameters
    ----------
    mesh : Mesh
        The mesh.
    quality : QualityReport, optional
        A report already computed for ``mesh`` (computed here otherwise).

    Returns
    -------
    dict
        ``name``, ``cells``, ``faces``, ``points``, ``internal_faces``, ``boundary_faces``,
        ``patches`` (name → {"type", "faces", "area" [m²]}), ``volume`` [m³],
        ``min_cell_volume``, ``max_cell_volume`` [m³], ``bounding_box`` ([min xyz], [max xyz]
        [m]), then the scalar metrics of :meth:`QualityReport.summary`
        (``max_closedness_error``, ``max_non_orthogonality_deg``,
        ``mean_non_orthogonality_deg``, ``max_skewness``, ``negative_volumes``, …, ``ok``).
        Only built-in Python types (JSON-serialisable).
    """
    quality = quality if quality is not None else quality_report(mesh)
    patches = {
        p.name: {"type": p.type, "faces": int(p.size), "area": mesh.patch_area(p.name)}
        for p in mesh.patches
    }
    if mesh.n_points:
        box = [mesh.points.min(axis=0).tolist(), mesh.points.max(axis=0).tolist()]
    else:
        box = [[0.0, 0.0, 0.0], [0.0, 0.0, 0.0]]
    stats: dict[str, Any] = {
        "name": mesh.name,
        "cells": int(mesh.n_cells),
        "faces": int(mesh.n_faces),
        "points": int(mesh.n_points),
        "internal_faces": int(mesh.n_internal_faces),
        "boundary_faces": int(mesh.n_faces - mesh.n_internal_faces),
        "patches": patches,
        "volume": float(np.sum(mesh.cell_volumes)),
        "bounding_box": box,
    }
    stats.update(quality.summary())
    return stats
