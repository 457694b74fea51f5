"""Keypoint positions are unbiased: a feature and its mirror image are found at mirrored positions.

OpenCV's SIFT reports positions a quarter pixel right of and below the feature (its doubled first
octave); `FeatureKind.points` removes that. A bias of b px shows as p + p' = (W - 1) + 2b for a
keypoint p and its match p' in the image flipped about the vertical axis (rows likewise)."""
from dataclasses import replace

import cv2
import numpy as np
import pytest
from scipy.spatial import cKDTree

from uavmosaic.core.registry import FEATURES


def _texture(size=480, seed=3):
    """Blurred random blobs: corners and blobs at every scale, no symmetry."""
    rng = np.random.default_rng(seed)
    img = np.zeros((size, size), np.float32)
    for sigma in (1.0, 2.5, 6.0):
        img += cv2.GaussianBlur(rng.normal(0, 1, (size, size)).astype(np.float32), (0, 0), sigma) * sigma
    return cv2.normalize(img, None, 0, 255, cv2.NORM_MINMAX).astype(np.uint8)


def _bias(kind, img, axis):
    det = kind.create(3000)
    flipped = cv2.flip(img, 1 if axis == 0 else 0)
    p = kind.points(det.detect(img, None))
    q = kind.points(det.detect(flipped, None))
    mirrored = p.copy()
    mirrored[:, axis] = img.shape[1 - axis] - 1 - mirrored[:, axis]
    dist, idx = cKDTree(q).query(mirrored)
    near = dist < 0.75
    assert near.sum() > 100, near.sum()
    return float(np.median(p[near, axis] + q[idx[near], axis] - (img.shape[1 - axis] - 1)) / 2)


@pytest.mark.parametrize("name", [n for n in ("sift", "akaze") if n in FEATURES.available()])
def test_keypoint_positions_have_no_bias_in_either_axis(name):
    """The sub-pixel detectors (ORB's corners are whole pixels of its pyramid levels: 0.1 px here)."""
    img = _texture()
    kind = FEATURES.get(name)
    for axis in (0, 1):
        assert abs(_bias(kind, img, axis)) < 0.05, (name, axis)


def test_the_sift_correction_is_what_opencv_needs():
    """Without the correction OpenCV's SIFT is a quarter pixel off (the test above would then fail)."""
    uncorrected = replace(FEATURES.get("sift"), position_bias=0.0)
    img = _texture()
    for axis in (0, 1):
        assert abs(_bias(uncorrected, img, axis) - 0.25) < 0.05
