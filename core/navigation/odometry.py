"""Visual odometry for nadir frames (paper 003 §3.1): features, filtered matches, RANSAC, Kabsch.

Frame-to-frame motion is measured in ideal (undistorted, normalised) image coordinates, so
converting it to metres only needs the height above ground h = a - e (pinhole model: one
normalised unit at nadir is h metres on the ground). Image axes map to the ground through the
heading psi of the image top: x_img -> (cos psi, -sin psi), y_img -> (-sin psi, -cos psi) (east,
north), the same convention as camera.rotation_nadir.
"""
from __future__ import annotations

import logging
import math
from dataclasses import dataclass
from typing import Dict, Optional, Tuple

import cv2
import numpy as np

from ..camera.model import Camera, rotation_nadir
from ..errors import InputError
from ..registry import FEATURES

log = logging.getLogger(__name__)


# this stage's detector settings over the registry's: a low FAST threshold so ORB finds corners on weak texture
DETECTOR_OPTIONS: Dict[str, dict] = {"orb": {"fastThreshold": 7}}
MOTION_MODELS = ("rigid", "similarity")


def make_detector(feature: str, n_features: int):
    """The registry's OpenCV detector for `feature` with this stage's settings (availability checked)."""
    return FEATURES.get(feature).create(n_features, **DETECTOR_OPTIONS.get(feature, {}))


@dataclass(frozen=True)
class OdometryConfig:
    """Frame-to-frame matching: feature type, match filtering, RANSAC and working resolution."""

    feature: str = "orb"
    n_features: int = 1000
    max_distance: Optional[float] = None  # descriptor distance threshold (Hamming for ORB); None = per-type default
    best_k: int = 300  # keep the k best matches below the threshold
    ransac_px: float = 3.0  # RANSAC inlier threshold at working resolution
    min_inliers: int = 12
    motion_model: str = "rigid"  # rigid: centroids + SVD rotation (Kabsch); similarity: also a scale ratio
    working_width: int = 640  # frames are downscaled to this width for matching

    def __post_init__(self) -> None:
        FEATURES.validate(self.feature)
        if self.motion_model not in MOTION_MODELS:
            raise InputError(f"unknown motion model {self.motion_model!r}; choose one of {', '.join(MOTION_MODELS)}")
        if self.best_k < 3 or self.n_features < 10 or self.min_inliers < 3:
            raise InputError("odometry needs best_k >= 3, n_features >= 10 and min_inliers >= 3")


@dataclass
class Features:
    """Keypoints of one frame: full-resolution distorted pixels, ideal normalised coordinates, descriptors."""

    pixels: np.ndarray
    normalized: np.ndarray
    descriptors: Optional[np.ndarray]

    def __len__(self) -> int:
        return len(self.pixels)


@dataclass(frozen=True)
class Motion:
    """Image motion from frame a to frame b: p_a ~= scale * R(rotation) p_b + t (normalised coordinates)."""

    rotation_deg: float
    scale: float
    centroid_a: np.ndarray
    centroid_b: np.ndarray
    matches: int
    inliers: int
    points_a: np.ndarray  # inlier normalised coordinates in frame a (N, 2)
    points_b: np.ndarray


def working_image(gray: np.ndarray, width: int) -> Tuple[np.ndarray, float]:
    """Downscaled copy for matching (never upscaled) and the scale factor applied."""
    factor = min(1.0, width / float(gray.shape[1])) if width > 0 else 1.0
    if factor >= 1.0:
        return gray, 1.0
    size = (max(1, int(round(gray.shape[1] * factor))), max(1, int(round(gray.shape[0] * factor))))
    return cv2.resize(gray, size, interpolation=cv2.INTER_AREA), size[0] / gray.shape[1]


def equalize(gray: np.ndarray, tile_px: int = 80) -> np.ndarray:
    """Local contrast equalisation (CLAHE on tiles of about tile_px) so low-contrast ground yields corners."""
    grid = (max(1, int(round(gray.shape[1] / tile_px))), max(1, int(round(gray.shape[0] / tile_px))))
    return cv2.createCLAHE(clipLimit=3.0, tileGridSize=grid).apply(gray)


def detect(gray: np.ndarray, camera: Camera, feature: str = "orb", n_features: int = 1000,
           working_width: int = 640, mask: Optional[np.ndarray] = None) -> Features:
    """Keypoints and descriptors of a grey frame, detected at working resolution; pixels are full-resolution.

    `gray` may be a reduced decode of the photo (cv2.IMREAD_REDUCED_*): its scale is its width over the camera's.
    """
    small, factor = working_image(gray, working_width)
    factor *= gray.shape[1] / float(camera.width)
    small = equalize(small)
    detector = make_detector(feature, n_features)
    if mask is not None and factor != 1.0:
        mask = cv2.resize(mask, (small.shape[1], small.shape[0]), interpolation=cv2.INTER_NEAREST)
    kps, desc = detector.detectAndCompute(small, mask)
    if not kps:
        return Features(np.zeros((0, 2)), np.zeros((0, 2)), None)
    pts = FEATURES.get(feature).points(kps)
    pixels = (pts + 0.5) / factor - 0.5
    return Features(pixels, camera.undistort_points(pixels), desc)


def match(a: Features, b: Features, feature: str = "orb", max_distance: Optional[float] = None,
          best_k: int = 300) -> Tuple[np.ndarray, np.ndarray]:
    """Indices (ia, ib) of cross-checked matches below the distance threshold, best k by distance."""
    if a.descriptors is None or b.descriptors is None or len(a) < 2 or len(b) < 2:
        return np.zeros(0, int), np.zeros(0, int)
    kind = FEATURES.get(feature)
    limit = kind.max_distance if max_distance is None else max_distance
    matcher = cv2.BFMatcher(kind.cv_norm, crossCheck=True)
    found = [m for m in matcher.match(a.descriptors, b.descriptors) if m.distance <= limit]
    found.sort(key=lambda m: m.distance)
    found = found[:best_k]
    return np.array([m.queryIdx for m in found], int), np.array([m.trainIdx for m in found], int)


def kabsch(p: np.ndarray, q: np.ndarray, with_scale: bool = False) -> Tuple[np.ndarray, float, np.ndarray, np.ndarray]:
    """Rotation R (2x2), scale, centroids (Cp, Cq) with p - Cp ~= scale * R (q - Cq) (paper 003 eq. 2-5)."""
    cp, cq = p.mean(axis=0), q.mean(axis=0)
    P, Q = p - cp, q - cq
    H = Q.T @ P
    U, S, Vt = np.linalg.svd(H)
    d = np.sign(np.linalg.det(Vt.T @ U.T)) or 1.0
    D = np.diag([1.0, d])
    R = Vt.T @ D @ U.T
    scale = float((S * np.diag(D)).sum() / max(1e-12, (Q * Q).sum())) if with_scale else 1.0
    return R, scale, cp, cq


def estimate_motion(a: Features, b: Features, cfg: OdometryConfig, camera: Camera) -> Optional[Motion]:
    """Motion between two frames from filtered matches, RANSAC inliers and a Kabsch fit; None if too few."""
    ia, ib = match(a, b, cfg.feature, cfg.max_distance, cfg.best_k)
    if len(ia) < cfg.min_inliers:
        return None
    pa, pb = a.normalized[ia], b.normalized[ib]
    factor = cfg.working_width / camera.width if camera.width > cfg.working_width else 1.0
    thr = cfg.ransac_px / (camera.fx * factor)
    _model, inl = cv2.estimateAffinePartial2D(pb.astype(np.float32), pa.astype(np.float32), method=cv2.RANSAC,
                                              ransacReprojThreshold=thr, maxIters=500, confidence=0.995)
    if inl is None or int(inl.sum()) < cfg.min_inliers:
        return None
    keep = inl.ravel().astype(bool)
    R, scale, ca, cb = kabsch(pa[keep], pb[keep], cfg.motion_model == "similarity")
    angle = math.degrees(math.atan2(R[1, 0], R[0, 0]))
    return Motion(angle, scale, ca, cb, len(ia), int(keep.sum()), pa[keep], pb[keep])


def ground_axes(yaw_deg: float) -> np.ndarray:
    """2x2 matrix whose columns are the image x and y directions on the ground (east, north)."""
    s, c = math.sin(math.radians(yaw_deg)), math.cos(math.radians(yaw_deg))
    return np.array([[c, -s], [-s, -c]])


def ground_offsets(normalized: np.ndarray, yaw: float, height: float,
                   tilt: Tuple[float, float] = (0.0, 0.0)) -> np.ndarray:
    """Ground offsets (east, north) in metres from the camera's nadir point to the points seen at `normalized`.

    Pinhole rays rotated by the attitude (heading, and the pitch/roll offsets from nadir when the
    IMU/gimbal reports them) and intersected with the ground plane `height` metres below.
    """
    if tilt == (0.0, 0.0):
        return height * normalized @ ground_axes(yaw).T
    R = rotation_nadir(yaw, tilt[0], tilt[1])
    rays = np.column_stack([normalized, np.ones(len(normalized))]) @ R.T
    down = np.maximum(-rays[:, 2], 0.05)
    return height * rays[:, :2] / down[:, None]


def displacement(motion: Motion, yaw_a: float, yaw_b: float, height_a: float, height_b: float,
                 tilt_a: Tuple[float, float] = (0.0, 0.0), tilt_b: Tuple[float, float] = (0.0, 0.0)) -> np.ndarray:
    """Ground displacement (east, north) in metres of the camera from frame a to frame b.

    A ground point seen in both frames satisfies C_a + offset_a = C_b + offset_b; averaged over the
    inliers this is C_b - C_a. At nadir, offset = h M(psi) n, i.e. the paper's centroid difference
    scaled by s = h / f (pinhole) and rotated by the heading.
    """
    return (ground_offsets(motion.points_a, yaw_a, height_a, tilt_a).mean(axis=0)
            - ground_offsets(motion.points_b, yaw_b, height_b, tilt_b).mean(axis=0))
