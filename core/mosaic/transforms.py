"""2-D transform models between frames: similarity, affine, projective; one registry (`MODELS`)
drives the user-facing choice and the RANSAC fit."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Optional, Tuple

import cv2
import numpy as np

from ..registry import Registry


def _similarity(src, dst, thresh):
    m, inl = cv2.estimateAffinePartial2D(src, dst, method=cv2.RANSAC, ransacReprojThreshold=thresh,
                                         maxIters=2000, confidence=0.995)
    return (None, None) if m is None else (np.vstack([m, [0, 0, 1]]), inl)


def _affine(src, dst, thresh):
    m, inl = cv2.estimateAffine2D(src, dst, method=cv2.RANSAC, ransacReprojThreshold=thresh,
                                  maxIters=2000, confidence=0.995)
    return (None, None) if m is None else (np.vstack([m, [0, 0, 1]]), inl)


def _projective(src, dst, thresh):
    """Homography by USAC's accurate variant (GC-RANSAC local optimisation, OpenCV >= 4.5): plain RANSAC
    kept different inliers on OpenCV 4.6 and 5, and the tilted GCP-only flight's checkpoints came out
    2.63 and 2.06 GSD; with USAC_ACCURATE 1.98 and 1.88, at the same cost (0.3-0.6 ms for 600 matches)."""
    h, inl = cv2.findHomography(src, dst, cv2.USAC_ACCURATE, thresh, maxIters=2000, confidence=0.995)
    return h, inl


@dataclass(frozen=True)
class Model:
    """A transform model: the fewest correspondences it needs and its RANSAC fit."""

    name: str
    min_points: int
    fit: Callable[[np.ndarray, np.ndarray, float], Tuple[Optional[np.ndarray], Optional[np.ndarray]]]


MODELS: Registry[Model] = Registry("transform model", "similarity")
MODELS.add("similarity", Model("similarity", 2, _similarity), help="similarity: keeps distances over long strips")
MODELS.add("affine", Model("affine", 3, _affine), help="affine: adds shear")
MODELS.add("projective", Model("projective", 4, _projective), help="projective: models tilt, drifts when chained")


def apply(h: np.ndarray, pts: np.ndarray) -> np.ndarray:
    """Apply a 3x3 transform to (N, 2) points."""
    pts = np.asarray(pts, dtype=np.float64).reshape(-1, 2)
    q = np.c_[pts, np.ones(len(pts))] @ np.asarray(h, dtype=np.float64).T
    return q[:, :2] / q[:, 2:3]


def fit(model: str, src: np.ndarray, dst: np.ndarray, thresh: float):
    """RANSAC fit of `model` mapping src -> dst; returns (3x3 or None, boolean inlier mask)."""
    m = MODELS.get(model)
    if len(src) < max(m.min_points, 4):
        return None, np.zeros(len(src), bool)
    h, inl = m.fit(np.float32(src), np.float32(dst), thresh)
    if h is None or not np.isfinite(h).all():
        return None, np.zeros(len(src), bool)
    return h, inl.ravel().astype(bool)


def similarity_lsq(src: np.ndarray, dst: np.ndarray) -> np.ndarray:
    """Least-squares similarity (Umeyama, no reflection) mapping src -> dst, as 3x3."""
    src, dst = np.asarray(src, float), np.asarray(dst, float)
    ms, md = src.mean(0), dst.mean(0)
    a, b = src - ms, dst - md
    u, s, vt = np.linalg.svd(b.T @ a / len(src))
    d = np.diag([1.0, np.sign(np.linalg.det(u @ vt))])
    r = u @ d @ vt
    scale = np.trace(np.diag(s) @ d) / max(1e-12, (a ** 2).sum() / len(src))
    h = np.eye(3)
    h[:2, :2] = scale * r
    h[:2, 2] = md - scale * r @ ms
    return h
