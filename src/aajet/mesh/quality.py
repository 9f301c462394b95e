"""Mesh quality metrics in the manner of OpenFOAM's ``checkMesh``.

Definitions (C_P, C_N owner/neighbour cell centres, C_f face centre, S_f face area vector):

* **closedness** of a cell: |Σ_f ±S_f| / Σ_f |S_f| (0 for a closed cell);
* **non-orthogonality** of an internal face: the angle between S_f and d = C_N − C_P; of a
  boundary face: the angle between S_f and C_f − C_P [deg];
* **skewness**: the skewness vector s_v = C_pf − (S_f·C_pf)/(S_f·d) d, C_pf = C_f − C_P, joins
  the intersection of the line C_P–C_N with the face plane to the face centre (for a boundary
  face d is the normal projection of C_pf). ``skewness`` is |s_v| normalised as in OpenFOAM's
  ``primitiveMeshCheck::checkFaceSkewness`` (by the largest extent of the face along s_v, at
  least 0.2|d| internally and 0.4|d| on the boundary), so that the threshold 4 applies;
  ``skewness_pn`` is the plain ratio |s_v|/|d|;
* **aspect ratio** of a cell: max(max_i A_i / min_i A_i, (1/6) Σ_i A_i / V^(2/3)) with
  A_i = Σ_f |S_f,i|, as in OpenFOAM's ``cellClosedness``.

Thresholds are OpenFOAM's ``primitiveMesh`` defaults (closedness 1e-6, aspect ratio 1000,
non-orthogonality 70°, skewness 4). Source: OpenFOAM ``primitiveMeshCheck.C``.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass

import numpy as np

from aajet.mesh.core import Mesh

logger = logging.getLogger(__name__)

CLOSEDNESS_THRESHOLD = 1.0e-6
ASPECT_RATIO_THRESHOLD = 1000.0
NON_ORTHOGONALITY_THRESHOLD_DEG = 70.0
SKEWNESS_THRESHOLD = 4.0


@dataclass(frozen=True, eq=False)
class QualityReport:
    """Quality metrics of a mesh (arrays are per cell or per face; angles in degrees).

    Attributes
    ----------
    closedness : (n_cells,) float64
        |Σ ±S_f| / Σ |S_f| per cell.
    non_orthogonality : (n_faces,) float64
        Non-orthogonality angle of every face [deg] (internal first, then boundary).
    skewness, skewness_pn : (n_faces,) float64
        OpenFOAM-normalised skewness and |s_v|/|d| of every face.
    aspect_ratio : (n_cells,) float64
        OpenFOAM aspect ratio per cell.
    cell_non_orthogonality, cell_skewness : (n_cells,) float64
        Largest face value over the faces of each cell.
    n_internal_faces : int
        Number of internal faces (the first entries of the face arrays).
    negative_volumes : int
        Cells with volume ≤ 0.
    min_volume, max_volume : float
        Extreme cell volumes [m³].
    """

    closedness: np.ndarray
    non_orthogonality: np.ndarray
    skewness: np.ndarray
    skewness_pn: np.ndarray
    aspect_ratio: np.ndarray
    cell_non_orthogonality: np.ndarray
    cell_skewness: np.ndarray
    n_internal_faces: int
    negative_volumes: int
    min_volume: float
    max_volume: float

    # --------------------------------------------------------------- summaries
    @property
    def max_closedness(self) -> float:
        """Largest cell closedness error."""
        return float(self.closedness.max(initial=0.0))

    @property
    def max_non_orthogonality(self) -> float:
        """Largest internal-face non-orthogonality [deg] (checkMesh's "Max")."""
        return float(self.non_orthogonality[: self.n_internal_faces].max(initial=0.0))

    @property
    def mean_non_orthogonality(self) -> float:
        """Mean internal-face non-orthogonality [deg]."""
        ni = self.n_internal_faces
        return float(self.non_orthogonality[:ni].mean()) if ni else 0.0

    @property
    def max_boundary_non_orthogonality(self) -> float:
        """Largest boundary-face non-orthogonality [deg] (S_f vs C_f − C_P)."""
        return float(self.non_orthogonality[self.n_internal_faces :].max(initial=0.0))

    @property
    def mean_boundary_non_orthogonality(self) -> float:
        """Mean boundary-face non-orthogonality [deg]."""
        b = self.non_orthogonality[self.n_internal_faces :]
        return float(b.mean()) if b.size else 0.0

    @property
    def max_skewness(self) -> float:
        """Largest OpenFOAM-normalised face skewness."""
        return float(self.skewness.max(initial=0.0))

    @property
    def max_skewness_pn(self) -> float:
        """Largest |s_v|/|d| over all faces."""
        return float(self.skewness_pn.max(initial=0.0))

    @property
    def max_aspect_ratio(self) -> float:
        """Largest cell aspect ratio."""
        return float(self.aspect_ratio.max(initial=0.0))

    @property
    def severely_non_orthogonal_faces(self) -> int:
        """Internal faces above the 70° threshold."""
        ni = self.n_internal_faces
        return int(np.count_nonzero(self.non_orthogonality[:ni] > NON_ORTHOGONALITY_THRESHOLD_DEG))

    @property
    def highly_skewed_faces(self) -> int:
        """Faces above the skewness threshold 4."""
        return int(np.count_nonzero(self.skewness > SKEWNESS_THRESHOLD))

    @property
    def ok(self) -> bool:
        """True when every checkMesh threshold is met (closed, positive, orthogonal, unskewed)."""
        return bool(
            self.max_closedness < CLOSEDNESS_THRESHOLD
            and self.negative_volumes == 0
            and self.max_non_orthogonality < NON_ORTHOGONALITY_THRESHOLD_DEG
            and self.max_skewness < SKEWNESS_THRESHOLD
            and self.max_aspect_ratio < ASPECT_RATIO_THRESHOLD
        )

    def summary(self) -> dict[str, float | int | bool]:
        """The scalar metrics as a JSON-ready dict."""
        return {
            "max_closedness_error": self.max_closedness,
            "negative_volumes": self.negative_volumes,
            "min_cell_volume": self.min_volume,
            "max_cell_volume": self.max_volume,
            "max_non_orthogonality_deg": self.max_non_orthogonality,
            "mean_non_orthogonality_deg": self.mean_non_orthogonality,
            "max_boundary_non_orthogonality_deg": self.max_boundary_non_orthogonality,
            "mean_boundary_non_orthogonality_deg": self.mean_boundary_non_orthogonality,
            "severely_non_orthogonal_faces": self.severely_non_orthogonal_faces,
            "max_skewness": self.max_skewness,
            "max_skewness_pn": self.max_skewness_pn,
            "highly_skewed_faces": self.highly_skewed_faces,
            "max_aspect_ratio": self.max_aspect_ratio,
            "ok": self.ok,
        }

    def cell_data(self) -> dict[str, np.ndarray]:
        """Per-cell fields for a .vtu file (closedness, non-orthogonality [deg], skewness, …)."""
        return {
            "closedness": self.closedness,
            "non_orthogonality": self.cell_non_orthogonality,
            "skewness": self.cell_skewness,
            "aspect_ratio": self.aspect_ratio,
        }


def _angle_deg(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Angle between rows of a and b [deg], atan2(|a×b|, a·b) (accurate near 0)."""
    cross = np.linalg.norm(np.cross(a, b), axis=1)
    dot = np.einsum("ij,ij->i", a, b)
    return np.degrees(np.arctan2(cross, dot))


def _per_cell_max(mesh: Mesh, face_values: np.ndarray) -> np.ndarray:
    """max over the faces of each cell (every cell has ≥ 1 face)."""
    if mesh.n_cells == 0:
        return np.zeros(0)
    return np.maximum.reduceat(face_values[mesh.cell_faces], mesh.cell_face_offsets[:-1])


def quality_report(mesh: Mesh) -> QualityReport:
    """Compute the checkMesh-style quality metrics of ``mesh``.

    Parameters
    ----------
    mesh : Mesh

    Returns
    -------
    QualityReport
    """
    nc, ni = mesh.n_cells, mesh.n_internal_faces
    own, nei = mesh.owner, mesh.neighbour
    S, Cf, C = mesh.face_area_vectors, mesh.face_centres, mesh.cell_centres
    mag_s = mesh.face_areas

    # closedness |Σ ±S_f| / Σ |S_f| and the component sums Σ |S_f,i| of the aspect ratio
    closed = np.empty((nc, 3))
    mag_cmpt = np.empty((nc, 3))
    for k in range(3):
        closed[:, k] = np.bincount(own, S[:, k], nc) - np.bincount(nei, S[:ni, k], nc)
        abs_k = np.abs(S[:, k])
        mag_cmpt[:, k] = np.bincount(own, abs_k, nc) + np.bincount(nei, abs_k[:ni], nc)
    sum_mag = np.bincount(own, mag_s, nc) + np.bincount(nei, mag_s[:ni], nc)
    closedness = np.linalg.norm(closed, axis=1) / np.maximum(sum_mag, 1e-300)
    vol = mesh.cell_volumes
    ratio_cmpt = mag_cmpt.max(axis=1) / (mag_cmpt.min(axis=1) + 1e-300)
    # (1/6) Σ_i A_i / V^(2/3): 1 for a cube
    ratio_hyd = mag_cmpt.sum(axis=1) / 6.0 / np.maximum(vol, 1e-300) ** (2.0 / 3.0)
    aspect = np.maximum(ratio_cmpt, ratio_hyd)

    # d: C_N − C_P inside, normal projection of C_f − C_P on the boundary
    cpf = Cf - C[own]
    d = np.empty_like(cpf)
    d[:ni] = C[nei] - C[own[:ni]]
    non_orth = np.empty(mesh.n_faces)
    non_orth[:ni] = _angle_deg(S[:ni], d[:ni])
    non_orth[ni:] = _angle_deg(S[ni:], cpf[ni:])
    normal = S / np.maximum(mag_s, 1e-300)[:, None]
    d[ni:] = normal[ni:] * np.einsum("ij,ij->i", normal[ni:], cpf[ni:])[:, None]

    # skewness vector s_v = C_pf − (S·C_pf)/(S·d) d
    s_dot_d = np.einsum("ij,ij->i", S, d)
    s_dot_d = np.where(np.abs(s_dot_d) > 1e-300, s_dot_d, 1e-300)
    sv = cpf - (np.einsum("ij,ij->i", S, cpf) / s_dot_d)[:, None] * d
    mag_sv = np.linalg.norm(sv, axis=1)
    mag_d = np.linalg.norm(d, axis=1)
    sv_hat = sv / (mag_sv + 1e-300)[:, None]
    counts = np.diff(mesh.face_offsets)
    face_of_entry = np.repeat(np.arange(mesh.n_faces), counts)
    to_point = mesh.points[mesh.face_points] - Cf[face_of_entry]
    extent = np.abs(np.einsum("ij,ij->i", sv_hat[face_of_entry], to_point))
    fd = np.maximum.reduceat(extent, mesh.face_offsets[:-1]) if mesh.n_faces else extent
    floor = np.where(np.arange(mesh.n_faces) < ni, 0.2, 0.4) * mag_d
    skew = mag_sv / (np.maximum(fd, floor) + 1e-300)
    skew_pn = mag_sv / (mag_d + 1e-300)

    report = QualityReport(
        closedness=closedness,
        non_orthogonality=non_orth,
        skewness=skew,
        skewness_pn=skew_pn,
        aspect_ratio=aspect,
        cell_non_orthogonality=_per_cell_max(mesh, non_orth),
        cell_skewness=_per_cell_max(mesh, skew),
        n_internal_faces=ni,
        negative_volumes=int(np.count_nonzero(vol <= 0.0)),
        min_volume=float(vol.min(initial=np.inf)),
        max_volume=float(vol.max(initial=-np.inf)),
    )
    logger.info(
        "quality of %s: max non-orthogonality %.2f°, max skewness %.3f, %s",
        mesh.name, report.max_non_orthogonality, report.max_skewness,
        "OK" if report.ok else "FAILED",
    )  # fmt: skip
    return report
