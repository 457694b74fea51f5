"""Feature extraction at a working resolution, with detectors from the one feature registry
(`core.registry.FEATURES`: SIFT, ORB with fastThreshold 10, AKAZE with threshold 5e-4)."""
from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Optional, Tuple

import cv2
import numpy as np

from ..camera.model import Camera
from ..errors import FileFormatError
from ..io.pixels import imread
from ..registry import FEATURES, detector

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
    stored: Optional[str] = None  # the .npy file holding the descriptors while they are out of memory

    def without_descriptors(self) -> "Features":
        """The same features once matching is done (descriptors dominate memory)."""
        return replace(self, descriptors=None, stored=None)

    def spilled(self, path: str) -> "Features":
        """The same features with their descriptors written to `path` (.npy) and dropped from memory:
        a survey's descriptors (256 KB a photo) are then read back only by the match tasks needing them."""
        np.save(path, self.descriptors)
        return replace(self, descriptors=None, stored=path)

    def loaded(self) -> "Features":
        """The features with their descriptors in memory (read back when spilled)."""
        return self if self.stored is None else replace(self, descriptors=np.load(self.stored), stored=None)


def spread(pts: np.ndarray, response: np.ndarray, shape: tuple, cap: int, cells: int = 48) -> np.ndarray:
    """Indices of at most `cap` keypoints spread over the image: the strongest of every grid cell
    first, then the second strongest, and so on. A plain response cut puts most keypoints on
    high-contrast clutter (window grids, roof edges) and leaves the ground plane with too few."""
    if len(pts) <= cap:
        return np.arange(len(pts))
    h, w = shape[:2]
    nx = max(1, int(round(math.sqrt(cells * w / h))))
    ny = max(1, int(round(cells / nx)))
    cell = np.minimum(pts[:, 1] * ny // h, ny - 1).astype(int) * nx + np.minimum(pts[:, 0] * nx // w, nx - 1).astype(int)
    order = np.lexsort((-response, cell))
    first = np.r_[0, np.flatnonzero(np.diff(cell[order])) + 1]
    rank = np.arange(len(order)) - np.repeat(first, np.diff(np.r_[first, len(order)]))
    chosen = order[np.lexsort((-response[order], rank))[:cap]]
    return np.sort(chosen)


def working_scale(width: int, height: int, megapixels: float) -> float:
    return min(1.0, math.sqrt(megapixels * 1e6 / (width * height)))


REDUCED_COLOR = {1: cv2.IMREAD_COLOR, 2: cv2.IMREAD_REDUCED_COLOR_2, 4: cv2.IMREAD_REDUCED_COLOR_4,
                 8: cv2.IMREAD_REDUCED_COLOR_8}


def decode_factor(shrink: float) -> int:
    """The largest JPEG decode reduction (1, 2, 4 or 8) not beyond `shrink` (frame pixels per sample)."""
    return max(d for d in REDUCED_COLOR if d <= max(1.0, shrink))


def read_rgb(path: str, reduce: int = 1) -> np.ndarray:
    """RGB pixels of a photo, decoded at 1/`reduce` of its size (1, 2, 4 or 8: JPEGs are scaled in the
    DCT, several times faster than a full decode and a resize, and box-filtered as well)."""
    img = imread(path, REDUCED_COLOR[reduce])
    if img is None:
        raise FileFormatError(f"{path}: cannot be decoded as an image")
    return cv2.cvtColor(img, cv2.COLOR_BGR2RGB)


REDUCED_GRAY = {1: cv2.IMREAD_GRAYSCALE, 2: cv2.IMREAD_REDUCED_GRAYSCALE_2, 4: cv2.IMREAD_REDUCED_GRAYSCALE_4,
                8: cv2.IMREAD_REDUCED_GRAYSCALE_8}


def read_gray(path: str, camera: Camera, megapixels: float) -> Tuple[np.ndarray, int, float]:
    """Grey pixels of a photo decoded at 1/reduce of its size, reduce (1, 2, 4 or 8: the largest
    within the shrink to `megapixels`, so a 20 MP photo is decoded at 1/4 in the DCT rather than in
    full) and the working scale of the full photo."""
    s = working_scale(camera.width, camera.height, megapixels)
    reduce = decode_factor(1.0 / s)
    img = imread(path, REDUCED_GRAY[reduce])
    if img is not None and (img.shape[1], img.shape[0]) != (-(-camera.width // reduce), -(-camera.height // reduce)):
        reduce, img = 1, imread(path, cv2.IMREAD_GRAYSCALE)  # not the camera's size: scaled from its own
    if img is None:
        raise FileFormatError(f"{path}: cannot be decoded as an image")
    if reduce == 1:
        s = working_scale(img.shape[1], img.shape[0], megapixels)
    return img, reduce, s


LOWERINGS = 2
SPARSE_PX = 1000  # working pixels per keypoint beyond which a photo is detected again (under 600 in 0.6 MP)


def _detect(img: np.ndarray, method: str, max_keypoints: int):
    """Keypoints and descriptors. A photo giving fewer than one keypoint per SPARSE_PX pixels (or half
    of `max_keypoints`) is detected again with the detector's strength threshold halved, up to
    LOWERINGS times, as OpenSfM does: with low contrast or texture (haze, fields, sand, the soft
    ground of a low flight) its few strong corners leave too few matches to verify its pairs."""
    kind = FEATURES.get(method)
    wanted = min(0.5 * max_keypoints, img.size / SPARSE_PX)
    for times in range(LOWERINGS + 1):
        kps, desc = detector(method, 3 * max_keypoints, **kind.lowered(times)).detectAndCompute(img, None)
        if len(kps) >= wanted or not kind.threshold:
            break
    return kps, desc


def extract(path: str, camera: Camera, method: str = "sift", megapixels: float = 0.6,
            max_keypoints: int = 2000) -> Features:
    """Detect and describe features of one photo at the working resolution."""
    img, reduce, s = read_gray(path, camera, megapixels)
    k = s * reduce  # decoded pixels -> working pixels
    small = cv2.resize(img, None, fx=k, fy=k, interpolation=cv2.INTER_AREA) if k < 1 else img
    sharpness = float(cv2.meanStdDev(cv2.Laplacian(small, cv2.CV_32F))[1][0, 0] ** 2)  # its variance, in one pass
    t = THUMB * reduce
    thumb = cv2.GaussianBlur(cv2.resize(img, None, fx=t, fy=t, interpolation=cv2.INTER_AREA), (0, 0), 1.5)
    kps, desc = _detect(small, method, max_keypoints)
    if desc is None or not kps:
        return Features(np.zeros((0, 2)), np.zeros((0, 32), np.uint8), thumb, s, sharpness)
    pts = FEATURES.get(method).points(kps)
    keep = spread(pts, np.fromiter((k.response for k in kps), np.float64, len(kps)), small.shape, max_keypoints)
    pts, desc = pts[keep], desc[keep]
    if desc.dtype == np.float32:  # SIFT values are whole numbers in 0..255: a lossless quarter of the memory
        desc = np.clip(desc, 0, 255).astype(np.uint8)
    full = (pts + 0.5) / s - 0.5
    return Features(camera.undistort_pixels(full), desc, thumb, s, sharpness)
