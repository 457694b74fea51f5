"""Shape-matching fallback fix: building shapes of a frame matched to an outline layer on the reference grid.

Where the local-feature fixes find nothing (low texture, outdated imagery), the frame's buildings
(core.shapes) registered to the outlines rasterised on the reference map give the position and heading.
"""
from __future__ import annotations

import logging
import math
from pathlib import Path
from typing import Optional

import cv2
import numpy as np

from ..camera.model import Camera
from ..errors import FileFormatError, RegistrationError
from ..io.pixels import imread
from .refmap import Fix, ReferenceImage

log = logging.getLogger(__name__)


def outline_mask(outlines: str, grid: ReferenceImage, crs: str) -> np.ndarray:
    """Building class mask of the outline layer on the reference grid (the shape-matching reference)."""
    from rasterio.transform import from_origin

    from ..shapes.segmentation import rasterize_outlines

    mask = rasterize_outlines(outlines, from_origin(grid.x0, grid.y0, grid.res, grid.res), grid.gray.shape, crs)
    if not mask.any():
        log.warning("outline layer %s has no building inside the reference map", outlines)
    return mask


def shape_fix(mask: np.ndarray, grid: ReferenceImage, photo: Path, camera: Camera, centre, radius: float,
              height: float, yaw: float, max_offset_m: float) -> Optional[Fix]:
    """Fix from the building shapes of the colour frame matched to the outline mask near `centre`.

    The camera position is the principal point carried through the frame -> map transform (a nadir
    view); the heading is the direction of the image's up axis on the map. None when matching fails.
    """
    from rasterio.transform import from_origin

    from ..shapes.matching import RANSAC_M, ShapeConfig, nadir_prior, register_by_shapes

    res = grid.res
    col, row = grid.to_pixel(centre[0], centre[1])
    half = int(math.ceil(radius / res))
    r0, c0 = max(0, int(row) - half), max(0, int(col) - half)
    crop = mask[r0:max(0, int(row) + half + 1), c0:max(0, int(col) + half + 1)]
    if crop.size == 0 or not crop.any():
        return None
    bgr = imread(photo, cv2.IMREAD_COLOR)
    if bgr is None:
        raise FileFormatError(f"{photo}: not a readable image")
    affine = from_origin(grid.x0 + c0 * res, grid.y0 - r0 * res, res, res)
    prior = nadir_prior(camera, float(centre[0]), float(centre[1]), height, yaw, affine)
    shape_cfg = ShapeConfig(max_offset_px=max_offset_m / res, min_area_px=7.5 / res ** 2,
                            ransac_px=max(4.0, RANSAC_M / res))
    try:
        match = register_by_shapes(cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB), crop, prior, height / camera.fx, res,
                                   shape_cfg)
    except RegistrationError as exc:
        log.debug("%s: no shape fix (%s)", photo.name, exc)
        return None
    (u0, v0), (u1, v1) = match.apply(np.array([[camera.cx, camera.cy], [camera.cx, camera.cy - 50.0]]))
    x, y = grid.to_world(u0 + c0, v0 + r0)
    heading = math.degrees(math.atan2(u1 - u0, -(v1 - v0)))
    inliers = sum(p.inlier for p in match.matches)
    return Fix(float(x), float(y), None, heading % 360.0, int(inliers), "shapes")
