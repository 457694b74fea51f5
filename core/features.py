"""Feature extraction at a working resolution; one registry drives the user choice and the dispatch."""
from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Callable, Dict, Optional

import cv2
import numpy as np

from .camera import Camera
from .errors import FileFormatError, MissingDependencyError


def _sift(n):
    return cv2.SIFT_create(nfeatures=n)


def _orb(n):
    return cv2.ORB_create(nfeatures=n, fastThreshold=10)


def _akaze(n):
    return cv2.AKAZE_create(threshold=0.0005)


DETECTORS: Dict[str, Callable[[int], object]] = {"sift": _sift, "orb": _orb, "akaze": _akaze}
BINARY = {"orb", "akaze"}
THUMB = 0.125


@dataclass(frozen=True)
class Features:
    """Keypoints in undistorted full-resolution pixels (pixel-centre), their descriptors, and a
    smoothed thumbnail (1/8 of the full resolution, for gain estimation)."""

    points: np.ndarray
    descriptors: Optional[np.ndarray]
    thumbnail: np.ndarray
    scale: float
    sharpness: float

    def without_descriptors(self) -> "Features":
        """The same features once matching is done (descriptors dominate memory)."""
        return replace(self, descriptors=None)


def detector(method: str, max_keypoints: int):
    if method not in DETECTORS:
        raise ValueError(f"unknown feature method {method!r}; choose one of {sorted(DETECTORS)}")
    try:
        return DETECTORS[method](max_keypoints)
    except (AttributeError, cv2.error) as exc:
        raise MissingDependencyError(f"OpenCV in this Python lacks {method.upper()} ({exc})") from None


def working_scale(width: int, height: int, megapixels: float) -> float:
    return min(1.0, math.sqrt(megapixels * 1e6 / (width * height)))


def read_rgb(path: str) -> np.ndarray:
    img = cv2.imread(path, cv2.IMREAD_COLOR)
    if img is None:
        raise FileFormatError(f"{path}: cannot be decoded as an image")
    return cv2.cvtColor(img, cv2.COLOR_BGR2RGB)


def extract(path: str, camera: Camera, method: str = "sift", megapixels: float = 0.6,
            max_keypoints: int = 2000) -> Features:
    """Detect and describe features of one photo at the working resolution."""
    img = cv2.imread(path, cv2.IMREAD_GRAYSCALE)
    if img is None:
        raise FileFormatError(f"{path}: cannot be decoded as an image")
    s = working_scale(img.shape[1], img.shape[0], megapixels)
    small = cv2.resize(img, None, fx=s, fy=s, interpolation=cv2.INTER_AREA) if s < 1 else img
    sharpness = float(cv2.Laplacian(small, cv2.CV_32F).var())
    thumb = cv2.GaussianBlur(cv2.resize(img, None, fx=THUMB, fy=THUMB, interpolation=cv2.INTER_AREA), (0, 0), 1.5)
    det = detector(method, max_keypoints)
    kps, desc = det.detectAndCompute(small, None)
    if desc is None or not kps:
        return Features(np.zeros((0, 2)), np.zeros((0, 32), np.uint8), thumb, s, sharpness)
    if len(kps) > max_keypoints:
        order = np.argsort([-k.response for k in kps])[:max_keypoints]
        kps = [kps[i] for i in order]
        desc = desc[order]
    pts = np.array([k.pt for k in kps], np.float64)
    full = (pts + 0.5) / s - 0.5
    return Features(camera.undistort_pixels(full), desc, thumb, s, sharpness)
