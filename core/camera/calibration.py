"""Camera calibration from a measured AFoV footprint (paper 000) or chessboard photos (paper 002).

Both produce a `Camera` (core/camera/model.py) written with `formats.write_camera` to our
`uavmosaic-camera` JSON (which the mosaicker and the odometry load) and optional OpenCV / ODM copies.
"""
from __future__ import annotations

import logging
import math
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Dict, List, Optional, Sequence, Tuple

import cv2
import numpy as np

from .formats import CameraOutputs, write_camera
from .model import Camera
from .undistort import UndistortConfig, undistort_files
from ..errors import FileFormatError, InputError
from ..io.metadata import list_photos
from ..io.pixels import imdecode
from ..progress import Monitor, as_monitor

log = logging.getLogger(__name__)


# AFoV from a measured footprint (paper 000, section 2.1) ------------------------------------
def afov_from_footprint(camera_height_m: float, footprint_m: float) -> float:
    """Angular field of view (degrees) of a nadir camera: theta = 2 atan(x / 2h)."""
    if not camera_height_m > 0:
        raise InputError(f"camera height above the ground must be positive, got {camera_height_m} m")
    if not footprint_m > 0:
        raise InputError(f"measured footprint must be positive, got {footprint_m} m")
    return math.degrees(2.0 * math.atan(footprint_m / (2.0 * camera_height_m)))


def swath(height_m: float, afov_deg: float) -> float:
    """Ground swath (m) of a nadir camera at `height_m`: x = 2 h tan(theta / 2)."""
    return 2.0 * height_m * math.tan(math.radians(afov_deg) / 2.0)


@dataclass(frozen=True)
class AfovConfig:
    """Indoor AFoV measurement: camera height h, footprint width x (and height y) on the floor."""

    width: int
    height: int
    camera_height_m: float
    footprint_x_m: float
    footprint_y_m: Optional[float] = None
    flying_height_m: float = 100.0
    outputs: CameraOutputs = CameraOutputs()

    def __post_init__(self) -> None:
        if self.width <= 0 or self.height <= 0:
            raise InputError(f"image size must be positive, got {self.width}x{self.height} pixels (width, height)")
        if not self.flying_height_m > 0:
            raise InputError(f"flying height for the GSD must be positive, got {self.flying_height_m} m (flying_height_m)")
        if not self.camera_height_m > 0:
            raise InputError(f"camera height above the ground must be positive, got {self.camera_height_m} m "
                             "(camera_height_m)")
        if not self.footprint_x_m > 0:
            raise InputError(f"measured footprint must be positive, got {self.footprint_x_m} m (footprint_x_m)")
        if self.footprint_y_m and not self.footprint_y_m > 0:
            raise InputError(f"measured footprint must be positive, got {self.footprint_y_m} m (footprint_y_m; "
                             "0 or None assumes square pixels)")


@dataclass(frozen=True)
class AfovResult:
    camera: Camera
    hfov_deg: float
    vfov_deg: float
    gsd_m: float
    swath_x_m: float
    swath_y_m: float
    camera_path: Optional[str]


def calibrate_afov(config: AfovConfig) -> AfovResult:
    """K from the measured footprint: fx = (W/2) / tan(theta/2); fy from y or square pixels."""
    cfg = config
    hfov = afov_from_footprint(cfg.camera_height_m, cfg.footprint_x_m)
    fx = (cfg.width / 2.0) / math.tan(math.radians(hfov) / 2.0)
    if cfg.footprint_y_m:
        vfov = afov_from_footprint(cfg.camera_height_m, cfg.footprint_y_m)
        fy = (cfg.height / 2.0) / math.tan(math.radians(vfov) / 2.0)
    else:
        fy = fx
    stats = {"camera_height_m": cfg.camera_height_m, "footprint_x_m": cfg.footprint_x_m,
             "footprint_y_m": cfg.footprint_y_m}
    cam = Camera(cfg.width, cfg.height, fx, fy, (cfg.width - 1) / 2.0, (cfg.height - 1) / 2.0,
                 source="afov", stats=stats)
    write_camera(cam, cfg.outputs)
    return AfovResult(cam, cam.hfov_deg, cam.vfov_deg, cam.gsd(cfg.flying_height_m),
                      swath(cfg.flying_height_m, cam.hfov_deg), swath(cfg.flying_height_m, cam.vfov_deg),
                      cfg.outputs.camera_path)


# chessboard calibration (paper 002, section III) -------------------------------------------------
RADIAL_ORDERS = {2: ("k1",), 4: ("k1", "k2"), 6: ("k1", "k2", "k3")}
AUTO_ORDER = 0


def _calib_flags(radial_order: int, tangential: bool) -> int:
    flags = 0
    if radial_order < 6:
        flags |= cv2.CALIB_FIX_K3
    if radial_order < 4:
        flags |= cv2.CALIB_FIX_K2
    if not tangential:
        flags |= cv2.CALIB_ZERO_TANGENT_DIST
    return flags


@dataclass(frozen=True)
class ChessboardConfig:
    """Printed chessboard: inner corners per row and column, square size; model choices.

    radial_order 2, 4 or 6 fits k1 / k1,k2 / k1,k2,k3; 0 chooses by the Bayesian information
    criterion. Views whose reprojection error exceeds `outlier_factor` x the median are dropped.
    """

    columns: int = 9
    rows: int = 6
    square_size: float = 1.0
    radial_order: int = AUTO_ORDER
    tangential: bool = True
    subpixel: bool = True
    reject_outliers: bool = True
    outlier_factor: float = 3.0
    outlier_floor_px: float = 0.25
    min_views: int = 3
    detect_max_side: int = 1200
    preview_dir: Optional[str] = None
    preview_alpha: float = 0.0
    outputs: CameraOutputs = CameraOutputs()

    def __post_init__(self) -> None:
        if self.columns < 2 or self.rows < 2:
            raise InputError(f"chessboard pattern needs at least 2x2 inner corners, got {self.columns}x{self.rows} "
                             "(columns, rows)")
        if not self.square_size > 0:
            raise InputError(f"chessboard square size must be positive, got {self.square_size} (square_size)")
        if self.radial_order != AUTO_ORDER and self.radial_order not in RADIAL_ORDERS:
            raise InputError(f"radial order must be 0 (automatic), 2, 4 or 6, got {self.radial_order} (radial_order)")
        if not self.outlier_factor > 0:
            raise InputError(f"outlier factor must be positive, got {self.outlier_factor} (outlier_factor)")
        if not self.outlier_floor_px >= 0:
            raise InputError(f"outlier floor must be at least 0 px, got {self.outlier_floor_px} (outlier_floor_px)")
        if self.min_views < 1:
            raise InputError(f"at least one view is needed, got {self.min_views} (min_views)")
        if self.detect_max_side < 1:
            raise InputError(f"detection size must be positive, got {self.detect_max_side} px (detect_max_side)")
        if not 0.0 <= self.preview_alpha <= 1.0:
            raise InputError(f"preview alpha must be between 0 and 1, got {self.preview_alpha} (preview_alpha)")

    @property
    def pattern(self) -> Tuple[int, int]:
        return (self.columns, self.rows)


@dataclass(frozen=True)
class ViewReport:
    """One photo of the calibration set: used, dropped as an outlier, or board not found."""

    name: str
    status: str
    error_px: Optional[float] = None


@dataclass(frozen=True)
class Fit:
    camera: Camera
    rms_px: float
    view_errors: np.ndarray
    bic: float
    radial_order: int


@dataclass(frozen=True)
class ChessboardResult:
    camera: Camera
    rms_px: float
    radial_order: int
    views: List[ViewReport]
    camera_path: Optional[str]
    preview_files: List[str] = field(default_factory=list)

    @property
    def used(self) -> List[str]:
        return [v.name for v in self.views if v.status == "used"]

    @property
    def skipped(self) -> List[str]:
        return [v.name for v in self.views if v.status == "not found"]

    @property
    def dropped(self) -> List[str]:
        return [v.name for v in self.views if v.status == "outlier"]


def board_points(columns: int, rows: int, square_size: float = 1.0) -> np.ndarray:
    """Object coordinates (N, 3) of the inner corners, row by row as OpenCV returns them."""
    grid = np.mgrid[0:columns, 0:rows].T.reshape(-1, 2)
    return np.hstack([grid * float(square_size), np.zeros((len(grid), 1))]).astype(np.float32)


def detect_chessboard(gray: np.ndarray, pattern: Tuple[int, int], subpixel: bool = True,
                      max_side: int = 1200) -> Optional[np.ndarray]:
    """Inner corners (N, 2) of a chessboard in a grey image, None when not found.

    Detection runs on a copy at most `max_side` pixels wide (speed on 20 MP photos); corners
    are then refined at full resolution with cornerSubPix when `subpixel` is set.
    """
    scale = min(1.0, max_side / float(max(gray.shape[:2])))
    small = gray if scale == 1.0 else cv2.resize(gray, None, fx=scale, fy=scale, interpolation=cv2.INTER_AREA)
    flags = cv2.CALIB_CB_ADAPTIVE_THRESH | cv2.CALIB_CB_NORMALIZE_IMAGE | cv2.CALIB_CB_FAST_CHECK
    found, corners = cv2.findChessboardCorners(small, pattern, flags=flags)
    if not found or corners is None:
        return None
    corners = corners.reshape(-1, 2).astype(np.float32)
    if scale != 1.0:
        corners = (corners + 0.5) / scale - 0.5
    if subpixel:
        grid = corners.reshape(pattern[1], pattern[0], 2)
        spacing = min(np.linalg.norm(np.diff(grid, axis=0), axis=2).min(),
                      np.linalg.norm(np.diff(grid, axis=1), axis=2).min())
        half = int(max(2, min(15, round(0.4 * spacing))))
        crit = (cv2.TERM_CRITERIA_EPS | cv2.TERM_CRITERIA_COUNT, 100, 1e-4)
        corners = cv2.cornerSubPix(gray, corners.reshape(-1, 1, 2), (half, half), (-1, -1), crit).reshape(-1, 2)
    return corners.astype(np.float64)


def fit_camera(object_points: Sequence[np.ndarray], image_points: Sequence[np.ndarray],
               size: Tuple[int, int], radial_order: int, tangential: bool) -> Fit:
    """One cv2.calibrateCamera run with the chosen distortion terms; per-view RMS errors and BIC."""
    if radial_order not in RADIAL_ORDERS:
        raise InputError(f"radial order must be 2, 4 or 6, got {radial_order}")
    obj = [np.asarray(o, np.float32).reshape(-1, 1, 3) for o in object_points]
    img = [np.asarray(i, np.float32).reshape(-1, 1, 2) for i in image_points]
    crit = (cv2.TERM_CRITERIA_EPS | cv2.TERM_CRITERIA_COUNT, 200, 1e-12)
    rms, K, dist, rvecs, tvecs = cv2.calibrateCamera(obj, img, size, None, None,
                                                     flags=_calib_flags(radial_order, tangential),
                                                     criteria=crit)
    dist = np.asarray(dist, float).ravel()
    errors, rss, n = [], 0.0, 0
    for o, i, r, t in zip(obj, img, rvecs, tvecs):
        proj, _ = cv2.projectPoints(o, r, t, K, dist)
        sq = np.sum((proj.reshape(-1, 2) - i.reshape(-1, 2)) ** 2, axis=1)
        errors.append(math.sqrt(float(sq.mean())))
        rss += float(sq.sum())
        n += 2 * len(sq)
    n_params = 4 + len(RADIAL_ORDERS[radial_order]) + (2 if tangential else 0) + 6 * len(obj)
    bic = n * math.log(max(rss, 1e-300) / n) + n_params * math.log(n)
    d = np.zeros(5)
    d[:min(5, dist.size)] = dist[:5]
    cam = Camera(size[0], size[1], float(K[0, 0]), float(K[1, 1]), float(K[0, 2]), float(K[1, 2]),
                 k1=float(d[0]), k2=float(d[1]), p1=float(d[2]), p2=float(d[3]), k3=float(d[4]),
                 source="chessboard")
    return Fit(cam, float(rms), np.asarray(errors), bic, radial_order)


def select_fit(object_points, image_points, size, radial_order: int, tangential: bool) -> Fit:
    """Fit at the requested radial order, or at every order keeping the lowest BIC (order 0)."""
    orders = sorted(RADIAL_ORDERS) if radial_order == AUTO_ORDER else [radial_order]
    fits = [fit_camera(object_points, image_points, size, o, tangential) for o in orders]
    for f in fits:
        log.debug("radial order %d: RMS %.4f px, BIC %.1f", f.radial_order, f.rms_px, f.bic)
    return min(fits, key=lambda f: f.bic)


def _read_grey(path: Path) -> np.ndarray:
    data = np.fromfile(str(path), dtype=np.uint8)
    img = imdecode(data, cv2.IMREAD_GRAYSCALE) if data.size else None
    if img is None:
        raise FileFormatError(f"{path}: not a readable image")
    return img


def _photo_list(photos) -> List[Path]:
    if isinstance(photos, (str, Path)):
        return list_photos(photos)
    paths = [Path(p) for p in photos]
    if not paths:
        raise InputError("no calibration photos given")
    return paths


def calibrate_chessboard(photos, config: ChessboardConfig, monitor: Optional[Monitor] = None) -> ChessboardResult:
    """K and Brown coefficients from photos of a printed chessboard (a folder or a list of files)."""
    cfg = config
    mon = as_monitor(monitor)
    paths = _photo_list(photos)
    size: Optional[Tuple[int, int]] = None
    found: Dict[str, np.ndarray] = {}
    reports: Dict[str, ViewReport] = {}
    for k, path in enumerate(paths):
        gray = _read_grey(path)
        this = (gray.shape[1], gray.shape[0])
        if size is None:
            size = this
        elif this != size:
            raise InputError(f"{path.name}: image size {this[0]}x{this[1]} differs from "
                             f"{size[0]}x{size[1]} of {paths[0].name}; calibrate one camera at one size")
        corners = detect_chessboard(gray, cfg.pattern, cfg.subpixel, cfg.detect_max_side)
        if corners is None:
            reports[path.name] = ViewReport(path.name, "not found")
            log.warning("%s: no %dx%d chessboard found, skipped", path.name, cfg.columns, cfg.rows)
        else:
            found[path.name] = corners
        mon.step(0.7 * (k + 1) / len(paths))
    if not found:
        raise InputError(f"no chessboard of {cfg.columns}x{cfg.rows} inner corners found in any of the "
                         f"{len(paths)} photos (from {paths[0].parent}); check the pattern size")
    if len(found) < cfg.min_views:
        raise InputError(f"chessboard found in only {len(found)} of {len(paths)} photos; "
                         f"at least {cfg.min_views} views are needed")
    obj = board_points(cfg.columns, cfg.rows, cfg.square_size)
    names = list(found)
    fit = select_fit([obj] * len(names), [found[n] for n in names], size, cfg.radial_order, cfg.tangential)
    while cfg.reject_outliers:
        limit = max(cfg.outlier_factor * float(np.median(fit.view_errors)), cfg.outlier_floor_px)
        worst = int(np.argmax(fit.view_errors))
        keep_min = max(cfg.min_views, int(math.ceil(2 * len(found) / 3)))
        if fit.view_errors[worst] <= limit or len(names) <= keep_min:
            break
        bad = names.pop(worst)
        reports[bad] = ViewReport(bad, "outlier", float(fit.view_errors[worst]))
        log.warning("%s: reprojection error %.3f px > %.3f px, view dropped", bad, fit.view_errors[worst], limit)
        fit = select_fit([obj] * len(names), [found[n] for n in names], size, cfg.radial_order, cfg.tangential)
    mon.step(0.9)
    for name, err in zip(names, fit.view_errors):
        reports[name] = ViewReport(name, "used", float(err))
    views = [reports[p.name] for p in paths]
    stats = {"rms_px": fit.rms_px, "radial_order": fit.radial_order, "tangential": cfg.tangential,
             "pattern": [cfg.columns, cfg.rows], "square_size": cfg.square_size,
             "views_used": len(names), "views_skipped": [v.name for v in views if v.status == "not found"],
             "views_dropped": [v.name for v in views if v.status == "outlier"],
             "view_errors_px": {v.name: v.error_px for v in views if v.error_px is not None}}
    cam = replace(fit.camera, stats=stats)
    write_camera(cam, cfg.outputs)
    previews: List[str] = []
    if cfg.preview_dir:
        used = [p for p in paths if reports[p.name].status == "used"]
        previews = undistort_files(used, cam, cfg.preview_dir, UndistortConfig(alpha=cfg.preview_alpha),
                                   mon.sub(0.9, 1.0)).files
    mon.step(1.0)
    log.info("calibrated from %d views: RMS %.3f px, radial order %d, fx %.2f fy %.2f cx %.2f cy %.2f",
             len(names), fit.rms_px, fit.radial_order, cam.fx, cam.fy, cam.cx, cam.cy)
    return ChessboardResult(cam, fit.rms_px, fit.radial_order, views, cfg.outputs.camera_path, previews)


def synthetic_chessboard_view(camera: Camera, rvec, tvec, columns: int, rows: int, square_size: float,
                              rays: Optional[np.ndarray] = None, supersample: int = 3,
                              background: int = 110) -> np.ndarray:
    """Grey image of a chessboard (one white square of margin) seen by `camera` at pose rvec/tvec.

    Rendered through the camera's own Brown model with `supersample`^2 rays per pixel, so
    the true corner positions are `camera.project` of the board points; used by tests and benches.
    """
    rays = camera.pixel_rays() if rays is None else rays
    R, _ = cv2.Rodrigues(np.asarray(rvec, float).reshape(3, 1))
    t = np.asarray(tvec, float).ravel()
    du = np.gradient(rays, axis=1)
    dv = np.gradient(rays, axis=0)
    rt = R.T @ t
    acc = np.zeros(rays.shape[:2])
    offsets = (np.arange(supersample) + 0.5) / supersample - 0.5
    for ou in offsets:
        for ov in offsets:
            d = (rays + ou * du + ov * dv) @ R  # board-frame directions (R^T d)
            with np.errstate(divide="ignore", invalid="ignore"):
                s = rt[2] / d[..., 2]
            bx = (s * d[..., 0] - rt[0]) / square_size
            by = (s * d[..., 1] - rt[1]) / square_size
            inside = (bx > -2) & (bx < columns + 1) & (by > -2) & (by < rows + 1) & (s > 0)
            board = (bx > -1) & (bx < columns) & (by > -1) & (by < rows)
            black = ((np.floor(bx) + np.floor(by)) % 2 == 0) & board
            val = np.where(inside, np.where(black, 20.0, 235.0), float(background))
            acc += val
    return np.clip(acc / supersample ** 2, 0, 255).astype(np.uint8)
