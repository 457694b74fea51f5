"""Blending of one output strip from the frames that own its pixels.

`feather` mixes frames with box-blurred ownership masks over a band across each seam.
`multiband` uses cv2.detail.MultiBandBlender: each Laplacian band is blended over a width that
grows with its scale, so exposure and vignetting steps fade over a wide band while detail keeps a
sharp seam. Compositing runs strip by strip, so each strip is blended with `margin` rows of context
above and below. That is enough for the coarsest band, so neighbouring strips agree where they meet.
"""
from __future__ import annotations

import math
from typing import Tuple

import cv2
import numpy as np

from ..registry import Registry

BLENDS: Registry = Registry("blending", "feather")
BLENDS.add("feather", "feather", help="linear mix over the feathering band")
BLENDS.add("multiband", "multiband", lambda: "" if hasattr(getattr(cv2, "detail", None), "MultiBandBlender")
           else "this OpenCV lacks cv2.detail.MultiBandBlender", "Laplacian-pyramid blending")


def bands_for(feather_px: int) -> int:
    """Pyramid levels whose coarsest band spans about the feathering width (at least 1)."""
    return max(1, min(7, int(round(math.log2(max(2, feather_px))))))


def margin_rows(blend: str, feather_px: int) -> int:
    """Rows of context a strip needs above and below for `blend`."""
    return max(1, int(feather_px)) if blend == "feather" else 2 ** (bands_for(feather_px) + 1)


def feather_weight(mask: np.ndarray, band: int, top: int, rows: int) -> np.ndarray:
    """Feathering weight of an ownership mask (context rows included) for `rows` rows from `top`."""
    k = 2 * band + 1
    return cv2.blur(mask.astype(np.float32), (k, k), borderType=cv2.BORDER_REPLICATE)[top:top + rows]


class FeatherBlend:
    """Weighted mean of frames over a (rows, cols) strip."""

    def __init__(self, rows: int, cols: int) -> None:
        self.acc = np.zeros((rows, cols, 3), np.float32)
        self.wsum = np.zeros((rows, cols), np.float32)

    def add(self, px: np.ndarray, weight: np.ndarray, row: int, col: int) -> None:
        h, w = weight.shape
        self.acc[row:row + h, col:col + w] += px * weight[..., None]
        self.wsum[row:row + h, col:col + w] += weight

    def result(self) -> Tuple[np.ndarray, np.ndarray]:
        """The blended strip (once: it is computed in place over the accumulator) and its coverage."""
        ok = self.wsum > 1e-6
        rgb = self.acc
        rgb /= np.maximum(self.wsum, 1e-6)[..., None]
        rgb += 0.5
        np.clip(rgb, 0, 255, out=rgb)
        return rgb.astype(np.uint8), ok


class MultiBandBlend:
    """cv2.detail.MultiBandBlender over a (rows, cols) strip with context rows (the caller crops)."""

    def __init__(self, rows: int, cols: int, bands: int) -> None:
        self.blender = cv2.detail.MultiBandBlender(0, bands)
        self.blender.prepare((0, 0, cols, rows))
        self.shape = (rows, cols)

    def add(self, px: np.ndarray, mask: np.ndarray, row: int, col: int) -> None:
        img = np.clip(px + 0.5, 0, 255).astype(np.int16)
        self.blender.feed(img, (mask > 0).astype(np.uint8) * 255, (int(col), int(row)))

    def result(self) -> Tuple[np.ndarray, np.ndarray]:
        dst, dst_mask = self.blender.blend(None, None)
        rows, cols = self.shape
        rgb = np.clip(dst[:rows, :cols], 0, 255).astype(np.uint8)
        return rgb, dst_mask[:rows, :cols] > 0
