"""Decoding photos' pixels in their sensor's frame, whatever their EXIF Orientation tag says."""
from __future__ import annotations

from typing import Optional

import cv2
import numpy as np


def imread(path, flags: int = cv2.IMREAD_COLOR) -> Optional[np.ndarray]:
    """cv2.imread of the photo as stored (None when it cannot be decoded). The camera model, the photo's
    EXIF size and XMP attitude, and Pillow all describe the sensor's frame, but OpenCV turns a photo
    tagged Orientation 5-8 by default: a 1600x1200 photo so tagged would arrive as 1200x1600, and its
    features and pixels would no longer match the camera."""
    return cv2.imread(str(path), flags | cv2.IMREAD_IGNORE_ORIENTATION)


def imdecode(data: np.ndarray, flags: int = cv2.IMREAD_COLOR) -> Optional[np.ndarray]:
    """cv2.imdecode of a photo's bytes as stored, as `imread`."""
    return cv2.imdecode(data, flags | cv2.IMREAD_IGNORE_ORIENTATION)
