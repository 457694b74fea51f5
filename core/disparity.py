"""Depth-disparity filtering of matches (paper 002 §IV-A): after a first fit, residual vectors
d = T·x − x' larger than a threshold come from off-plane objects; drop them and refit."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import transforms


@dataclass(frozen=True)
class DisparityResult:
    transform: np.ndarray
    keep: np.ndarray
    vectors: np.ndarray
    removed: int


def filter_matches(model: str, src: np.ndarray, dst: np.ndarray, h: np.ndarray, inliers: np.ndarray,
                   threshold: float, ransac_threshold: float) -> DisparityResult:
    """Remove inliers whose disparity |T·x − x'| exceeds `threshold`, then refit `model` on the rest."""
    vectors = transforms.apply(h, src) - dst
    mag = np.hypot(vectors[:, 0], vectors[:, 1])
    keep = inliers & (mag <= threshold)
    min_pts = max(transforms.MODELS[model].min_points * 3, 8)
    if keep.sum() < min_pts or keep.sum() == inliers.sum():
        return DisparityResult(h, inliers, vectors, 0)
    h2, inl2 = transforms.fit(model, src[keep], dst[keep], ransac_threshold)
    if h2 is None:
        return DisparityResult(h, inliers, vectors, 0)
    final = np.zeros_like(keep)
    final[np.flatnonzero(keep)[inl2]] = True
    return DisparityResult(h2, final, vectors, int(inliers.sum() - final.sum()))


def false_colour(vectors: np.ndarray, scale: float) -> np.ndarray:
    """Paper 002's false-colour disparity coding: R = dx, G = |d|, B = dy (uint8, 128 = zero)."""
    dx, dy = vectors[:, 0], vectors[:, 1]
    r = np.clip(128 + dx / scale * 127, 0, 255)
    g = np.clip(np.hypot(dx, dy) / scale * 255, 0, 255)
    b = np.clip(128 + dy / scale * 127, 0, 255)
    return np.stack([r, g, b], axis=1).astype(np.uint8)
