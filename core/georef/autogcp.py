"""Automatic GCPs: match a mosaic or photo to a georeferenced reference raster.

Paper 004's calibration step: the reference is cropped to the expected area plus a margin, both
images are brought to a common working resolution (multi-scale trials when the image's ground
sampling distance is unknown), features (SIFT, AKAZE or ORB) are matched with the ratio test and
filtered by a RANSAC homography. Inlier matches, spread over the image, become GCPs: pixel in
the image, map position from the reference. Where local features fail (low texture, outdated
imagery), `use_shapes` matches the image's building shapes to an outline layer rasterised on the
reference grid (core.shapes) and makes one GCP per matched building (names 'shape01'...).
"""
from __future__ import annotations

import logging
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Dict, Optional, Tuple

import numpy as np
from pyproj import CRS

from ..errors import FileFormatError, InputError, RegistrationError
from ..geo import crs_string
from ..io.gcp import GcpObservation, GcpSet, write_gcp_layer
from ..io.raster import open_georaster
from ..progress import Monitor, as_monitor
from ..registry import FEATURES

log = logging.getLogger(__name__)

MAX_KEYPOINTS = 4000  # per image, for the detectors that take a count (SIFT, ORB)
# this stage's detector settings over the registry's: ORB at OpenCV's FAST threshold, a low AKAZE threshold
DETECTOR_OPTIONS: Dict[str, dict] = {"orb": {"fastThreshold": 20}, "akaze": {"threshold": 1e-4}}


@dataclass(frozen=True)
class AutoGcpConfig:
    """Match `image` to `reference`; `expected_bounds` (reference CRS) limits the search.

    image_gsd is the image's pixel size in metres (0: from its georeference, else multi-scale).
    """

    image: str
    reference: str
    output: str
    detector: str = "sift"
    ratio: float = 0.75
    ransac_px: float = 3.0
    max_gcps: int = 40
    min_inliers: int = 10
    margin: float = 0.5
    expected_bounds: Optional[Tuple[float, float, float, float]] = None
    image_gsd: float = 0.0
    work_max_side: int = 1600
    reference_upsample: float = 2.0
    outlines: Optional[str] = None  # building outlines (vector source, any CRS) for the shape fallback
    use_shapes: bool = False  # shape-match to the outlines when feature matching fails
    expected_corners: Optional[Tuple[Tuple[float, float], ...]] = None  # TL, TR, BR, BL on the map (prior)
    shape_max_offset_m: float = 25.0  # how far the prior may place a building from its outline

    def __post_init__(self) -> None:
        FEATURES.validate(self.detector)
        if self.use_shapes and not self.outlines:
            raise InputError("shape matching (use_shapes) needs a building outline layer (outlines)")
        if self.expected_corners is not None and len(self.expected_corners) != 4:
            raise InputError(f"expected_corners must hold 4 corners, got {len(self.expected_corners)}")


@dataclass(frozen=True)
class AutoGcpResult:
    output: str
    gcps: GcpSet
    matches: int
    inliers: int
    scale: float
    homography: np.ndarray
    rmse_px: float
    method: str = "features"


def _grey8(bands: np.ndarray) -> np.ndarray:
    import cv2

    g = bands[:3].mean(axis=0) if bands.shape[0] >= 3 else bands[0].astype(np.float32)
    lo, hi = np.percentile(g, [1, 99]) if g.size else (0, 1)
    g = np.clip((g - lo) * 255.0 / max(hi - lo, 1e-6), 0, 255).astype(np.uint8)
    return cv2.createCLAHE(2.0, (8, 8)).apply(g)


def _read_image(path: str):
    """(bands, transform or None, crs or None) of the image to georeference."""
    import rasterio
    from rasterio.enums import ColorInterp

    if not Path(path).exists():
        raise InputError(f"image not found: {path}")
    try:
        with rasterio.open(path) as src:
            bands = [i for i, c in enumerate(src.colorinterp, 1) if c != ColorInterp.alpha][:3]
            data = src.read(bands)
            geo = src.crs is not None and not src.transform.is_identity
            return data, (src.transform if geo else None), (src.crs if geo else None)
    except rasterio.errors.RasterioIOError as exc:
        raise FileFormatError(f"{path}: cannot open as an image ({exc})") from None


def _reference_crop(cfg: AutoGcpConfig, image_bounds: Optional[Tuple[float, float, float, float]]):
    """Reference pixels of the expected area plus margin, as (bands, transform, crs)."""
    from rasterio.enums import ColorInterp
    from rasterio.errors import WindowError
    from rasterio.windows import Window, from_bounds

    with open_georaster(cfg.reference, "reference") as ref:
        bounds = cfg.expected_bounds or image_bounds
        win = Window(0, 0, ref.width, ref.height)
        if bounds is not None:
            x0, y0, x1, y1 = bounds
            mx, my = (x1 - x0) * cfg.margin, (y1 - y0) * cfg.margin
            win = from_bounds(x0 - mx, y0 - my, x1 + mx, y1 + my, ref.transform)
            try:
                win = win.round_offsets().round_lengths().intersection(Window(0, 0, ref.width, ref.height))
            except WindowError:
                raise RegistrationError(f"the expected area {tuple(round(v, 1) for v in bounds)} does not "
                                        f"overlap the reference {cfg.reference}") from None
        bands = [i for i, c in enumerate(ref.colorinterp, 1) if c != ColorInterp.alpha][:3]
        data = ref.read(bands, window=win)
        return data, ref.window_transform(win), ref.crs


def _resize(img: np.ndarray, factor: float) -> np.ndarray:
    import cv2

    if abs(factor - 1.0) < 1e-6:
        return img
    w, h = max(8, round(img.shape[1] * factor)), max(8, round(img.shape[0] * factor))
    return cv2.resize(img, (w, h), interpolation=cv2.INTER_AREA if factor < 1 else cv2.INTER_CUBIC)


def _match(img: np.ndarray, ref: np.ndarray, cfg: AutoGcpConfig):
    """Ratio-test matches and RANSAC homography image -> reference (working pixels)."""
    import cv2

    kind = FEATURES.get(cfg.detector)
    det, norm = kind.create(MAX_KEYPOINTS, **DETECTOR_OPTIONS.get(cfg.detector, {})), kind.cv_norm
    k1, d1 = det.detectAndCompute(img, None)
    k2, d2 = det.detectAndCompute(ref, None)
    if d1 is None or d2 is None or len(k1) < 4 or len(k2) < 4:
        return None
    pairs = cv2.BFMatcher(norm).knnMatch(d1, d2, k=2)
    good = [p[0] for p in pairs if len(p) == 2 and p[0].distance < cfg.ratio * p[1].distance]
    if len(good) < 4:
        return None
    a = kind.points(k1)[[m.queryIdx for m in good]]
    b = kind.points(k2)[[m.trainIdx for m in good]]
    H, mask = cv2.findHomography(a, b, cv2.RANSAC, cfg.ransac_px, maxIters=5000, confidence=0.999)
    if H is None:
        return None
    inl = mask.ravel().astype(bool)
    return H, a[inl], b[inl], len(good)


def _spread(pts: np.ndarray, n: int, shape: Tuple[int, int]) -> np.ndarray:
    """Indices of up to n points, at most one per cell of a grid over the image."""
    cells = max(1, int(math.ceil(math.sqrt(n))))
    h, w = shape
    seen: Dict[Tuple[int, int], int] = {}
    for i, (x, y) in enumerate(pts):
        seen.setdefault((int(y * cells / h), int(x * cells / w)), i)
    return np.array(sorted(seen.values())[:n], int)


def auto_gcps(config: AutoGcpConfig, monitor: Optional[Monitor] = None) -> AutoGcpResult:
    """Find GCPs for `config.image` in `config.reference` and write them as a GCP layer."""
    mon = as_monitor(monitor)
    data, transform, crs = _read_image(config.image)
    ref_data, ref_t, ref_crs = _reference_crop(config, _image_bounds(transform, crs, data.shape, config.reference))
    if min(ref_data.shape[1:]) < 16:
        raise RegistrationError(f"the expected area does not overlap the reference {config.reference}")
    mon.step(0.1)
    ref_gsd = abs(ref_t.a)
    up = config.reference_upsample
    ref_g = _grey8(ref_data)
    if up != 1.0 and max(ref_g.shape) * up <= config.work_max_side:
        ref_w = _resize(ref_g, up)
    else:
        up = min(1.0, config.work_max_side / max(ref_g.shape))
        ref_w = _resize(ref_g, up)
    work_gsd = ref_gsd / (ref_w.shape[1] / ref_g.shape[1])
    img_g = _grey8(data)
    gsd = config.image_gsd or (abs(transform.a) if transform is not None else 0.0)
    if gsd > 0:
        scales = [gsd / work_gsd]
    else:  # unknown scale: try a pyramid of image sizes
        top = min(1.0, config.work_max_side / max(img_g.shape))
        scales = [top / 2 ** k for k in range(6) if max(img_g.shape) * top / 2 ** k >= 48]
    best = None
    for k, s in enumerate(scales):
        s = min(s, config.work_max_side / max(img_g.shape))
        found = _match(_resize(img_g, s), ref_w, config)
        mon.step(0.1 + 0.8 * (k + 1) / len(scales))
        if found is not None and (best is None or len(found[1]) > len(best[1][1])):
            best = (s, found)
        elif best is not None and len(best[1][1]) >= 4 * config.min_inliers:
            break  # past the best scale of the pyramid
    if best is None or len(best[1][1]) < config.min_inliers:
        got = 0 if best is None else len(best[1][1])
        message = (f"{config.image}: only {got} consistent matches with {config.reference} "
                   f"(at least {config.min_inliers} needed); enlarge the search area or try another detector")
        if not config.use_shapes:
            raise RegistrationError(message + " (or use the shape-matching fallback with building outlines)")
        log.info("feature matching failed (%d consistent matches); trying the shape-matching fallback", got)
        return _shape_gcps(config, data, transform, crs, ref_data, ref_t, ref_crs, gsd, message, mon)
    s, (H, a, b, n_matches) = best
    sx, sy = _resize(img_g, s).shape[1] / img_g.shape[1], _resize(img_g, s).shape[0] / img_g.shape[0]
    fx, fy = ref_w.shape[1] / ref_g.shape[1], ref_w.shape[0] / ref_g.shape[0]
    proj = np.c_[a, np.ones(len(a))] @ H.T
    rmse = float(np.sqrt(np.mean(np.sum((proj[:, :2] / proj[:, 2:3] - b) ** 2, axis=1))))
    keep = _spread(a, config.max_gcps, _resize(img_g, s).shape)
    obs = []
    for j, i in enumerate(keep):
        u, v = (a[i, 0] + 0.5) / sx - 0.5, (a[i, 1] + 0.5) / sy - 0.5  # pixel centres, full image
        col, row = (b[i, 0] + 0.5) / fx, (b[i, 1] + 0.5) / fy  # corner-based reference pixel
        mx, my = ref_t.c + col * ref_t.a + row * ref_t.b, ref_t.f + col * ref_t.d + row * ref_t.e
        obs.append(GcpObservation(float(mx), float(my), float(u), float(v), name=f"A{j + 1:02d}"))
    gcps = GcpSet(tuple(obs), crs_string(CRS.from_user_input(ref_crs.to_wkt())), str(config.image))
    write_gcp_layer(gcps, config.output)
    mon.step(1.0)
    log.info("%d matches, %d RANSAC inliers (reprojection RMSE %.2f working px) at image scale %.3g; "
             "%d GCPs written", n_matches, len(a), rmse, s, len(obs))
    return AutoGcpResult(str(config.output), gcps, n_matches, len(a), s, H, rmse)


def _shape_prior(config: AutoGcpConfig, shape: Tuple[int, int], transform, crs, ref_t, ref_crs,
                 gsd: float, window_shape: Tuple[int, int]) -> np.ndarray:
    """Image pixels -> reference window pixels (3x3, pixel centres): from the expected corners,
    the image's own georeference, or north-up at the expected area's centre with the image GSD."""
    import cv2

    h, w = shape
    corners = np.float64([[-0.5, -0.5], [w - 0.5, -0.5], [w - 0.5, h - 0.5], [-0.5, h - 0.5]])
    if config.expected_corners is not None:
        world = np.float64(config.expected_corners)
    elif transform is not None:
        from rasterio.warp import transform as warp_points

        xs, ys = [], []
        for u, v in corners + 0.5:
            xs.append(transform.c + u * transform.a + v * transform.b)
            ys.append(transform.f + u * transform.d + v * transform.e)
        world = np.c_[warp_points(crs, ref_crs, xs, ys)]
    else:
        if not gsd:
            raise RegistrationError(f"{config.image}: the shape-matching fallback needs the image pixel size "
                                    "(image_gsd), its georeference or its expected corners")
        if config.expected_bounds is not None:
            x0, y0, x1, y1 = config.expected_bounds
            cx, cy = (x0 + x1) / 2, (y0 + y1) / 2
        else:
            c, r = window_shape[1] / 2, window_shape[0] / 2
            cx, cy = ref_t.c + c * ref_t.a + r * ref_t.b, ref_t.f + c * ref_t.d + r * ref_t.e
        world = np.c_[cx + (corners[:, 0] - (w - 1) / 2) * gsd, cy - (corners[:, 1] - (h - 1) / 2) * gsd]
    det = ref_t.a * ref_t.e - ref_t.b * ref_t.d
    dx, dy = world[:, 0] - ref_t.c, world[:, 1] - ref_t.f
    dst = np.c_[(ref_t.e * dx - ref_t.b * dy) / det, (ref_t.a * dy - ref_t.d * dx) / det] - 0.5
    return cv2.getPerspectiveTransform(corners.astype(np.float32), dst.astype(np.float32)).astype(float)


def _shape_gcps(config: AutoGcpConfig, data, transform, crs, ref_data, ref_t, ref_crs, gsd: float,
                feature_message: str, mon) -> AutoGcpResult:
    """GCPs from building shapes of the image matched to the outlines on the reference window."""
    from ..shapes.segmentation import SegmentationConfig, rasterize_outlines, segment_rgb
    from ..shapes.matching import RANSAC_M, ShapeConfig, register_by_shapes

    ref_res = abs(ref_t.a)
    if ref_crs.is_geographic:
        raise RegistrationError(f"the shape-matching fallback needs a projected reference CRS; "
                                f"{config.reference} is geographic")
    ref_mask = rasterize_outlines(config.outlines, ref_t, ref_data.shape[1:], ref_crs.to_wkt())
    if not ref_mask.any():
        raise RegistrationError(f"{feature_message}; the outline layer {config.outlines} has no building "
                                "in the search area")
    h, w = data.shape[1:]
    prior_full = _shape_prior(config, (h, w), transform, crs, ref_t, ref_crs, gsd, ref_mask.shape)
    img_gsd = gsd or float(np.sqrt(abs(np.linalg.det(prior_full[:2, :2])))) * ref_res
    f = min(1.0, config.work_max_side / max(h, w), max(img_gsd / ref_res, 1e-3) * 2.0)
    rgb = np.ascontiguousarray(np.moveaxis(data[:3] if data.shape[0] >= 3 else np.repeat(data[:1], 3, 0), 0, -1))
    rgb = _resize(np.clip(rgb, 0, 255).astype(np.uint8), f)
    sx, sy = rgb.shape[1] / w, rgb.shape[0] / h
    to_full = np.array([[1 / sx, 0, 0.5 / sx - 0.5], [0, 1 / sy, 0.5 / sy - 0.5], [0, 0, 1]])
    mask = segment_rgb(rgb, SegmentationConfig(gsd=img_gsd / sx))
    mon.step(0.95)
    shape_cfg = ShapeConfig(max_offset_px=config.shape_max_offset_m / ref_res, min_area_px=7.5 / ref_res ** 2,
                            ransac_px=max(4.0, RANSAC_M / ref_res))
    try:
        match = register_by_shapes(mask, ref_mask, prior_full @ to_full, img_gsd / sx, ref_res, shape_cfg)
    except RegistrationError as exc:
        raise RegistrationError(f"{feature_message}; shape matching failed too: {exc}") from None
    inl = [p for p in match.matches if p.inlier]
    a = (np.c_[np.float64([p.frame_xy for p in inl]), np.ones(len(inl))] @ to_full.T)[:, :2]
    b = np.float64([p.reference_xy for p in inl])
    H = match.transform @ np.linalg.inv(to_full)
    proj = np.c_[a, np.ones(len(a))] @ H.T
    rmse = float(np.sqrt(np.mean(np.sum((proj[:, :2] / proj[:, 2:3] - b) ** 2, axis=1))))
    keep = _spread(a, config.max_gcps, (h, w)) if len(a) > config.max_gcps else np.arange(len(a))
    obs = []
    for j, ((u, v), (col, row)) in enumerate(zip(a[keep], b[keep])):
        c, r = col + 0.5, row + 0.5
        mx, my = ref_t.c + c * ref_t.a + r * ref_t.b, ref_t.f + c * ref_t.d + r * ref_t.e
        obs.append(GcpObservation(float(mx), float(my), float(u), float(v), name=f"shape{j + 1:02d}"))
    gcps = GcpSet(tuple(obs), crs_string(CRS.from_user_input(ref_crs.to_wkt())), str(config.image))
    write_gcp_layer(gcps, config.output)
    mon.step(1.0)
    log.info("shape-matching fallback used: %d building pairs, %d consistent (RMSE %.2f reference px); "
             "%d GCPs written", len(match.matches), len(inl), rmse, len(obs))
    return AutoGcpResult(str(config.output), gcps, len(match.matches), len(inl), f, H, rmse, "shapes")


def _image_bounds(transform, crs, shape, reference: str) -> Optional[Tuple[float, float, float, float]]:
    """Bounds of a georeferenced image in the reference CRS (None for pixel-space images)."""
    if transform is None:
        return None
    from rasterio.warp import transform_bounds

    h, w = shape[1:]
    xs = [transform.c, transform.c + w * transform.a + h * transform.b]
    ys = [transform.f, transform.f + w * transform.d + h * transform.e]
    with open_georaster(reference, "reference") as ref:
        return transform_bounds(crs, ref.crs, min(xs), min(ys), max(xs), max(ys))


def photo_expectation(photo: str, crs: str, hfov_deg: float = 0.0,
                      altitude: float = 0.0) -> Tuple[Tuple[float, float, float, float], float]:
    """Expected ground bounds (in `crs`) and GSD of a photo from its EXIF/XMP footprint."""
    from .footprints import FootprintConfig, compute_footprints

    folder, name = str(Path(photo).parent), Path(photo).name
    fps = [f for f in compute_footprints(FootprintConfig(folder, "", hfov_deg, altitude, crs=crs)) if f.file == name]
    if not fps:
        raise InputError(f"{photo}: no GPS position in the metadata")
    c = fps[0].corners
    return (float(c[:, 0].min()), float(c[:, 1].min()), float(c[:, 0].max()), float(c[:, 1].max())), fps[0].gsd


def photo_corners(photo: str, crs: str, hfov_deg: float = 0.0,
                  altitude: float = 0.0) -> Tuple[Tuple[float, float], ...]:
    """Map positions (in `crs`) of a photo's TL, TR, BR, BL corners from its EXIF/XMP footprint."""
    from .footprints import FootprintConfig, compute_footprints

    folder, name = str(Path(photo).parent), Path(photo).name
    fps = [f for f in compute_footprints(FootprintConfig(folder, "", hfov_deg, altitude, crs=crs)) if f.file == name]
    if not fps:
        raise InputError(f"{photo}: no GPS position in the metadata")
    return tuple((float(x), float(y)) for x, y in fps[0].corners)
