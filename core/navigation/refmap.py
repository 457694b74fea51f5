"""Reference-map drift correction (paper 003 §3.2-3.3, paper 004 §3.2-3.3).

Offline: the reference raster (any CRS) is resampled to the working UTM grid, its keypoints
(SIFT by default; AKAZE, absent from OpenCV 5 wheels, or ORB on request) are computed once and
cached on disk, optionally thinned along a flight-plan line by sampling with an exponential
distance model fitted by maximum likelihood (paper 003 eq. 10), and indexed with a k-d tree.
Online: keypoints near the predicted position are matched with the frame and give a
position/heading fix, either by eq. 11 (nadir offset of each match from the image centre) or by a
planar-resection (PnP) that also absorbs camera tilt; every k frames a full SIFT registration
against a reference crop gives a fix as well (paper 004).
"""
from __future__ import annotations

import hashlib
import logging
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Optional, Tuple

import cv2
import numpy as np

from ..camera.model import Camera, rotation_nadir
from ..errors import InputError
from ..fileio import atomic_path
from ..io.raster import open_georaster
from ..io.vector import read_vector, vector_source
from .odometry import Features, detect, equalize, ground_offsets, make_detector
from ..progress import Monitor, as_monitor
from ..registry import FEATURES

log = logging.getLogger(__name__)

FIX_METHODS = ("pnp", "eq11")
CACHE_VERSION = 4  # raised whenever cached keypoints would differ (4: SIFT positions unbiased)
TILE = 2048


@dataclass(frozen=True)
class ReferenceConfig:
    """Reference raster, its keypoints and how fixes are computed."""

    raster: str
    feature: str = FEATURES.default
    budget: int = 0  # keep at most this many keypoints (0 = all), sampled along the flight plan if given
    flight_plan: Optional[str] = None  # line layer (any CRS)
    cache_dir: Optional[str] = None  # where keypoints are cached; None = beside the raster, else no cache
    seed: int = 0
    fix_method: str = "pnp"
    ratio: float = 0.8  # Lowe ratio test for reference matches
    min_inliers: int = 12
    ransac_px: float = 4.0
    max_candidates: int = 3000  # reference keypoints matched per frame: the nearest to the prediction
    max_tilt_error_deg: float = 2.0  # resection attitude vs the reported one, beyond which eq. 11 is used

    def __post_init__(self) -> None:
        FEATURES.validate(self.feature)
        if self.fix_method not in FIX_METHODS:
            raise InputError(f"unknown fix method {self.fix_method!r}; choose one of {', '.join(FIX_METHODS)}")
        if self.budget < 0 or self.min_inliers < 4:
            raise InputError("keypoint budget must be >= 0 and min_inliers >= 4")


@dataclass(frozen=True)
class Fix:
    """A position (and heading) of the camera measured against the reference map."""

    x: float
    y: float
    z: Optional[float]
    yaw: float
    inliers: int
    method: str
    apparent: Optional[Tuple[float, float]] = None  # a resection's matches cast by eq. 11 with the reported tilt


@dataclass
class ReferenceImage:
    """The reference resampled to a north-up grid in the working CRS (grey uint8, 0 = no data)."""

    gray: np.ndarray
    x0: float
    y0: float
    res: float

    def to_world(self, col, row) -> Tuple[np.ndarray, np.ndarray]:
        return self.x0 + (np.asarray(col) + 0.5) * self.res, self.y0 - (np.asarray(row) + 0.5) * self.res

    def to_pixel(self, x, y) -> Tuple[np.ndarray, np.ndarray]:
        return (np.asarray(x) - self.x0) / self.res - 0.5, (self.y0 - np.asarray(y)) / self.res - 0.5


def native_resolution(path: str, crs: str) -> float:
    """Approximate pixel size (m) of a raster once reprojected to `crs`."""
    from rasterio.warp import calculate_default_transform

    with open_georaster(path, "reference raster") as src:
        transform, _, _ = calculate_default_transform(src.crs, crs, src.width, src.height, *src.bounds)
    return float(abs(transform.a))


def load_reference(path: str, crs: str, res: float) -> ReferenceImage:
    """Reproject the reference raster to `crs` at `res` metres, as grey levels with 0 for no data."""
    import rasterio
    from rasterio.warp import Resampling, reproject, transform_bounds

    with open_georaster(path, "reference raster") as src:
        left, bottom, right, top = transform_bounds(src.crs, crs, *src.bounds)
        cols, rows = int(math.ceil((right - left) / res)), int(math.ceil((top - bottom) / res))
        if cols * rows > 400e6:
            raise InputError(f"reference raster {path} at {res:.2f} m would be {cols}x{rows} px; "
                             "use a coarser resolution")
        transform = rasterio.transform.from_origin(left, top, res, res)
        bands = [1, 2, 3] if src.count >= 3 else [1]
        rgb = np.zeros((len(bands), rows, cols), np.uint8)
        for i, b in enumerate(bands):
            reproject(rasterio.band(src, b), rgb[i], dst_transform=transform, dst_crs=crs,
                      resampling=Resampling.average if res > 1.5 * _src_res(src, crs) else Resampling.bilinear)
        valid = np.zeros((rows, cols), np.uint8)
        if src.count >= 4 or src.nodata is not None or src.count in (2,):
            mask_src = src.dataset_mask()
            reproject(mask_src, valid, src_transform=src.transform, src_crs=src.crs, dst_transform=transform,
                      dst_crs=crs, resampling=Resampling.nearest)
        else:
            reproject(np.full((src.height, src.width), 255, np.uint8), valid, src_transform=src.transform,
                      src_crs=src.crs, dst_transform=transform, dst_crs=crs, resampling=Resampling.nearest)
    gray = rgb[0] if len(bands) == 1 else cv2.cvtColor(np.ascontiguousarray(rgb.transpose(1, 2, 0)), cv2.COLOR_RGB2GRAY)
    gray = np.where(valid > 0, np.maximum(equalize(gray), 1), 0).astype(np.uint8)
    return ReferenceImage(gray, float(left), float(top), float(res))


def _src_res(src, crs: str) -> float:
    from rasterio.warp import calculate_default_transform

    transform, _, _ = calculate_default_transform(src.crs, crs, src.width, src.height, *src.bounds)
    return float(abs(transform.a))


def detect_reference(ref: ReferenceImage, feature: str,
                     monitor: Optional[Monitor] = None) -> Tuple[np.ndarray, np.ndarray]:
    """World xy (N, 2) and descriptors of the reference keypoints, detected tile by tile (bounded memory)."""
    mon = as_monitor(monitor)
    detector = make_detector(feature, 100000)
    rows, cols = ref.gray.shape
    pad = 64
    xy, descs = [], []
    tiles = [(r, c) for r in range(0, rows, TILE) for c in range(0, cols, TILE)]
    for k, (r, c) in enumerate(tiles):
        r0, c0 = max(0, r - pad), max(0, c - pad)
        block = ref.gray[r0:min(rows, r + TILE + pad), c0:min(cols, c + TILE + pad)]
        mask = cv2.erode((block > 0).astype(np.uint8) * 255, np.ones((9, 9), np.uint8))
        kps, desc = detector.detectAndCompute(block, mask)
        if kps:
            pts = FEATURES.get(feature).points(kps) + [c0, r0]
            own = (pts[:, 0] >= c) & (pts[:, 0] < c + TILE) & (pts[:, 1] >= r) & (pts[:, 1] < r + TILE)
            if own.any():
                wx, wy = ref.to_world(pts[own, 0], pts[own, 1])
                xy.append(np.stack([wx, wy], axis=1))
                descs.append(desc[own])
        mon.step((k + 1) / len(tiles))
    if not xy:
        raise InputError("the reference raster has no usable texture: no keypoints found")
    return np.concatenate(xy), np.concatenate(descs)


def plan_distances(xy: np.ndarray, plan_path: str, crs: str) -> np.ndarray:
    """Distance (m) of each point to the flight-plan lines (paper 003 eq. 9, in metres)."""
    from shapely.ops import unary_union

    plan = read_vector(plan_path, what="flight plan")
    if plan.empty or plan.crs is None:
        raise InputError(f"flight plan {plan_path} is empty or has no CRS")
    lines = unary_union(list(plan.to_crs(crs).geometry))
    if lines.is_empty or lines.geom_type not in ("LineString", "MultiLineString"):
        raise InputError(f"flight plan {plan_path} must hold line geometries, found {lines.geom_type}")
    parts = list(lines.geoms) if lines.geom_type == "MultiLineString" else [lines]
    segments = np.concatenate([np.stack([np.asarray(g.coords)[:-1, :2], np.asarray(g.coords)[1:, :2]], axis=1)
                               for g in parts])
    return segment_distances(xy, segments)


def segment_distances(xy: np.ndarray, segments: np.ndarray, chunk: int = 4096) -> np.ndarray:
    """Distance of each point (N, 2) to the nearest of the segments (S, 2, 2), vectorised in chunks."""
    a, ab = segments[:, 0], segments[:, 1] - segments[:, 0]
    length2 = np.maximum((ab * ab).sum(axis=1), 1e-12)
    out = np.empty(len(xy))
    for k in range(0, len(xy), chunk):
        p = xy[k:k + chunk, None, :] - a[None]
        t = np.clip((p * ab[None]).sum(axis=2) / length2[None], 0.0, 1.0)
        d = p - t[..., None] * ab[None]
        out[k:k + chunk] = np.sqrt((d * d).sum(axis=2)).min(axis=1)
    return out


def fit_exponential(distances: np.ndarray) -> float:
    """Maximum-likelihood rate lambda of f(x) = lambda exp(-lambda x) (paper 003 eq. 10): 1 / mean."""
    mean = float(np.mean(distances)) if len(distances) else 0.0
    return 1.0 / max(mean, 1e-9)


def sample_along_plan(distances: np.ndarray, budget: int, rng: np.random.Generator) -> np.ndarray:
    """Indices of `budget` keypoints drawn without replacement with probability f(distance)."""
    if budget <= 0 or budget >= len(distances):
        return np.arange(len(distances))
    lam = fit_exponential(distances)
    weight = lam * np.exp(-lam * (distances - distances.min()))
    weight = np.maximum(weight, 1e-300)
    return np.sort(rng.choice(len(distances), size=budget, replace=False, p=weight / weight.sum()))


def _cache_key(cfg: ReferenceConfig, crs: str, res: float) -> str:
    parts = [f"v{CACHE_VERSION}", cfg.feature, crs, f"{res:.4f}", str(cfg.budget), str(cfg.seed)]
    for uri in (cfg.raster, cfg.flight_plan):
        if uri:
            path, layer = vector_source(uri)
            st = Path(path).stat()
            parts += [str(Path(path).resolve()), str(layer), str(st.st_size), str(st.st_mtime_ns)]
    return hashlib.sha1("|".join(parts).encode()).hexdigest()[:16]


class ReferenceMap:
    """Reference image, cached keypoints and their k-d tree; produces fixes for frames."""

    def __init__(self, cfg: ReferenceConfig, image: ReferenceImage, xy: np.ndarray, descriptors: np.ndarray,
                 elevation: Optional[Callable] = None) -> None:
        from scipy.spatial import cKDTree

        self.cfg, self.image, self.xy, self.descriptors = cfg, image, xy, descriptors
        self.elevation = elevation
        self.z = elevation(xy[:, 0], xy[:, 1]) if elevation is not None else np.zeros(len(xy))
        self.tree = cKDTree(xy)
        self.cache_file: Optional[str] = None

    @classmethod
    def build(cls, cfg: ReferenceConfig, crs: str, res: float, elevation: Optional[Callable] = None,
              monitor: Optional[Monitor] = None) -> "ReferenceMap":
        """Load the reference and its keypoints, from the cache when an identical build exists."""
        mon = as_monitor(monitor)
        image = load_reference(cfg.raster, crs, res)
        mon.step(0.2)
        cache = None
        if cfg.cache_dir != "":
            folder = Path(cfg.cache_dir) if cfg.cache_dir else Path(cfg.raster).parent
            cache = folder / f".uavmosaic-refkp-{_cache_key(cfg, crs, res)}.npz"
        if cache is not None and cache.is_file():
            data = np.load(cache)
            xy, desc = data["xy"], data["descriptors"]
            log.info("reference keypoints: %d loaded from cache %s", len(xy), cache)
        else:
            xy, desc = detect_reference(image, cfg.feature, mon.sub(0.2, 0.9))
            total = len(xy)
            if cfg.flight_plan:
                keep = sample_along_plan(plan_distances(xy, cfg.flight_plan, crs), cfg.budget,
                                         np.random.default_rng(cfg.seed))
            elif cfg.budget and cfg.budget < total:
                keep = np.sort(np.random.default_rng(cfg.seed).choice(total, cfg.budget, replace=False))
            else:
                keep = np.arange(total)
            xy, desc = xy[keep], desc[keep]
            log.info("reference keypoints: %d detected, %d kept", total, len(xy))
            if cache is not None:
                try:
                    with atomic_path(cache) as tmp:
                        np.savez(tmp, xy=xy, descriptors=desc)
                except OSError as exc:
                    log.warning("reference keypoint cache %s not written: %s", cache, exc)
                    cache = None
        ref = cls(cfg, image, xy, desc, elevation)
        ref.cache_file = str(cache) if cache is not None and cache.is_file() else None
        mon.step(1.0)
        return ref

    def near(self, centre, radius: float, limit: int = 0) -> np.ndarray:
        """Indices of the keypoints within `radius` metres of `centre`, at most the `limit` nearest (k-d tree)."""
        if limit <= 0:
            return np.array(self.tree.query_ball_point(np.asarray(centre, float), radius), int)
        dist, idx = self.tree.query(np.asarray(centre, float), k=min(limit, len(self.xy)), distance_upper_bound=radius)
        idx, dist = np.atleast_1d(idx), np.atleast_1d(dist)
        return idx[np.isfinite(dist)].astype(int)

    def keypoint_fix(self, frame: Features, camera: Camera, centre, radius: float, height: float,
                     yaw: float, tilt: Optional[Tuple[float, float]] = None) -> Optional[Fix]:
        """Fix from the cached keypoints near the predicted position (paper 003 §3.3)."""
        idx = self.near(centre, radius, self.cfg.max_candidates)
        if len(idx) < self.cfg.min_inliers or frame.descriptors is None or len(frame) < self.cfg.min_inliers:
            return None
        norm = FEATURES.get(self.cfg.feature).cv_norm
        fi, ri = ratio_match(frame.descriptors, self.descriptors[idx], norm, self.cfg.ratio)
        world = np.stack([self.xy[idx[ri], 0], self.xy[idx[ri], 1], self.z[idx[ri]]], axis=1)
        return locate(frame.pixels[fi], frame.normalized[fi], world, camera, height, yaw, self.cfg, tilt)

    def register_crop(self, gray: np.ndarray, camera: Camera, centre, radius: float, height: float,
                      yaw: float, tilt: Optional[Tuple[float, float]] = None) -> Optional[Fix]:
        """Full SIFT registration of the frame to a reference crop around `centre` (paper 004 calibration)."""
        col, row = self.image.to_pixel(centre[0], centre[1])
        half = int(math.ceil(radius / self.image.res))
        r0, c0 = max(0, int(row) - half), max(0, int(col) - half)
        crop = self.image.gray[r0:int(row) + half + 1, c0:int(col) + half + 1]
        if crop.size == 0 or (crop > 0).mean() < 0.2:
            return None
        sift = make_detector("sift", 4000)
        kps, desc = sift.detectAndCompute(crop, cv2.erode((crop > 0).astype(np.uint8) * 255, np.ones((9, 9), np.uint8)))
        frame = frame_features(gray, camera, "sift", height, self.image.res, 3000)
        if not kps or frame.descriptors is None or len(frame) < self.cfg.min_inliers:
            return None
        fi, ri = ratio_match(frame.descriptors, desc, cv2.NORM_L2, self.cfg.ratio)
        pts = FEATURES.get("sift").points(kps)[ri].reshape(-1, 2) + [c0, r0]
        wx, wy = self.image.to_world(pts[:, 0], pts[:, 1])
        wz = self.elevation(wx, wy) if self.elevation is not None else np.zeros(len(wx))
        world = np.stack([wx, wy, wz], axis=1)
        return locate(frame.pixels[fi], frame.normalized[fi], world, camera, height, yaw, self.cfg, tilt)


def frame_features(gray: np.ndarray, camera: Camera, feature: str, height: float, ref_res: float,
                   n_features: int = 1500) -> Features:
    """Frame keypoints detected at about the reference resolution (frames are only ever downscaled)."""
    gsd = height / camera.fx
    width = int(round(camera.width * min(1.0, gsd / ref_res)))
    return detect(gray, camera, feature, n_features, max(64, width))


def ratio_match(query: np.ndarray, train: np.ndarray, norm: int, ratio: float) -> Tuple[np.ndarray, np.ndarray]:
    """Indices of matches passing Lowe's ratio test (2 nearest neighbours)."""
    if query is None or train is None or len(query) < 2 or len(train) < 2:
        return np.zeros(0, int), np.zeros(0, int)
    if norm == cv2.NORM_L2 and len(train) > 5000:  # float descriptors: approximate k-d tree search
        matcher = cv2.FlannBasedMatcher({"algorithm": 1, "trees": 4}, {"checks": 64})
        pairs = matcher.knnMatch(np.float32(query), np.float32(train), k=2)
    else:
        pairs = cv2.BFMatcher(norm).knnMatch(query, train, k=2)
    good = [p[0] for p in pairs if len(p) == 2 and p[0].distance < ratio * p[1].distance]
    return np.array([m.queryIdx for m in good], int), np.array([m.trainIdx for m in good], int)


def locate(pixels: np.ndarray, normalized: np.ndarray, world: np.ndarray, camera: Camera, height: float,
           yaw: float, cfg: ReferenceConfig, tilt: Optional[Tuple[float, float]] = None) -> Optional[Fix]:
    """Camera position from frame-to-reference matches; None unless enough consistent inliers.

    `tilt` is the (pitch, roll) offset from nadir the IMU/gimbal reports, when known: eq. 11 then
    casts the rays with it, and a resection whose attitude disagrees with it (a tilt/translation
    ambiguity of narrow fields of view) falls back to eq. 11.
    """
    if len(world) < cfg.min_inliers:
        return None
    origin = world[:, :2].mean(axis=0)
    local = world - [origin[0], origin[1], 0.0]
    # RANSAC on the ground-plane similarity first: rejects false matches for both methods
    thr = cfg.ransac_px * height / camera.fx
    ground = (height * normalized * [1.0, -1.0]).astype(np.float32)  # y up: image -> ground is then a rotation
    model, inl = cv2.estimateAffinePartial2D(ground, local[:, :2].astype(np.float32), method=cv2.RANSAC,
                                             ransacReprojThreshold=thr, maxIters=2000, confidence=0.999)
    if model is None or inl is None or int(inl.sum()) < cfg.min_inliers:
        return None
    keep = inl.ravel().astype(bool)
    scale = math.hypot(model[0, 0], model[1, 0])
    if not 0.7 < scale < 1.4:
        return None
    if cfg.fix_method == "eq11":
        return _eq11(normalized[keep], world[keep], height, model, tilt)
    ok, rvec, tvec = cv2.solvePnP(local[keep].astype(np.float64), pixels[keep].astype(np.float64), camera.K,
                                  camera.dist, flags=cv2.SOLVEPNP_SQPNP if hasattr(cv2, "SOLVEPNP_SQPNP")
                                  else cv2.SOLVEPNP_EPNP)
    if not ok:
        return None
    ok, rvec, tvec = cv2.solvePnP(local[keep].astype(np.float64), pixels[keep].astype(np.float64), camera.K,
                                  camera.dist, rvec, tvec, useExtrinsicGuess=True, flags=cv2.SOLVEPNP_ITERATIVE)
    R = cv2.Rodrigues(rvec)[0]
    centre = -R.T @ tvec.ravel()
    up = -R.T[:, 1]  # image top direction on the ground
    ground_z = float(np.median(world[keep, 2]))
    if not 0.5 * height < centre[2] - ground_z < 1.5 * height or R.T[2, 2] > -0.8:
        return None
    yaw_fix = math.degrees(math.atan2(up[0], up[1])) % 360.0
    cast = _eq11(normalized[keep], world[keep], height, model, tilt)
    if tilt is not None:
        expected = rotation_nadir(yaw_fix, *tilt)[:, 2]
        if math.degrees(math.acos(min(1.0, float(expected @ R.T[:, 2])))) > cfg.max_tilt_error_deg:
            return cast
    return Fix(float(centre[0] + origin[0]), float(centre[1] + origin[1]), float(centre[2]), yaw_fix,
               int(keep.sum()), "pnp", (cast.x, cast.y))


def _eq11(normalized: np.ndarray, world: np.ndarray, height: float, model: np.ndarray,
          tilt: Optional[Tuple[float, float]] = None) -> Fix:
    """Paper 003 eq. 11: position = keypoint - s R(psi) (x - c), the median over the inliers.

    s R(psi) (x - c) is the keypoint's ground offset from the nadir point: h M(psi) n at nadir, or the
    ray cast with the reported tilt; h is taken per keypoint from its elevation.
    """
    rot = math.degrees(math.atan2(model[1, 0], model[0, 0]))
    yaw = (-rot) % 360.0  # ground_axes(yaw) = Rot(-yaw) diag(1, -1)
    altitude = height + float(np.median(world[:, 2]))
    heights = np.maximum(altitude - world[:, 2], 1.0)[:, None]
    est = world[:, :2] - heights * ground_offsets(normalized, yaw, 1.0, tilt or (0.0, 0.0))
    med = np.median(est, axis=0)
    return Fix(float(med[0]), float(med[1]), None, yaw, len(world), "eq11")
