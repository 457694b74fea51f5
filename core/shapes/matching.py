"""Semantic shape matching (paper 004 §3.5): register a UAV frame to a reference by its buildings.

Both images become building masks (core.segmentation, or a rasterised outline layer for the
reference). After closing/opening and area filtering, each connected component gets a
descriptor: area, centroid, equivalent radius, orientation, elongation and Hu moments. The
frame mask is warped into reference pixels with a prior transform (from GPS/odometry), shapes
are scored by weighted descriptor agreement, ambiguous near-equal candidates lying close to
each other are rejected, and a translation / similarity / homography is fitted to the matched
centroids with RANSAC. Matching is repeated with the refined transform and a tighter radius.
"""
from __future__ import annotations

import json
import logging
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import List, Optional, Sequence, Tuple

import cv2
import numpy as np

from ..camera.model import Camera, rotation_nadir
from ..errors import InputError, RegistrationError
from ..io.raster import open_georaster
from ..io.pixels import imread
from ..fileio import atomic_path, write_vector
from .segmentation import BUILDING, SegmentationConfig, segment_rgb

log = logging.getLogger(__name__)

MODELS = {"translation": 1, "similarity": 3, "homography": 5}  # model -> matches it needs
RANSAC_M = 2.0  # inlier tolerance on the ground: roof parallax displaces centroids by metres


@dataclass(frozen=True)
class Shape:
    """Descriptor of one connected component of a class mask (pixel units of its image)."""

    area: float
    centroid: Tuple[float, float]
    radius: float
    orientation: float
    elongation: float
    hu: Tuple[float, ...]
    touches_border: bool


@dataclass(frozen=True)
class ShapeConfig:
    """Matching parameters; pixel sizes are in reference pixels."""

    model: str = "similarity"
    max_offset_px: float = 60.0
    min_area_px: float = 30.0
    morph_px: int = 1
    min_score: float = 0.45
    ambiguity: float = 0.9
    min_matches: int = 3
    ransac_px: float = 4.0
    refine_iterations: int = 2
    weights: Tuple[float, float, float, float, float] = (0.3, 0.25, 0.2, 0.15, 0.1)  # area, distance, orient., hu, radius


@dataclass(frozen=True)
class ShapePair:
    """One matched shape: centroids in frame and reference pixels, and its score."""

    frame_xy: Tuple[float, float]
    reference_xy: Tuple[float, float]
    score: float
    frame_area: float
    reference_area: float
    inlier: bool = True


@dataclass(frozen=True)
class ShapeMatch:
    """Result of `register_by_shapes`: transform (3x3, frame pixels -> reference pixels)."""

    transform: np.ndarray
    matches: List[ShapePair] = field(default_factory=list)
    score: float = 0.0
    model: str = "similarity"
    frame_shapes: int = 0
    reference_shapes: int = 0

    def apply(self, xy: np.ndarray) -> np.ndarray:
        """Frame pixels (N, 2) -> reference pixels (N, 2)."""
        return _apply(self.transform, xy)


def _apply(h: np.ndarray, xy: np.ndarray) -> np.ndarray:
    p = np.c_[np.asarray(xy, float).reshape(-1, 2), np.ones(len(np.asarray(xy).reshape(-1, 2)))] @ h.T
    return p[:, :2] / p[:, 2:3]


def clean_mask(mask: np.ndarray, morph_px: int = 1) -> np.ndarray:
    """Closing then opening with a (2*morph_px+1) ellipse, as 0/1 uint8."""
    m = (np.asarray(mask) > 0).astype(np.uint8)
    if morph_px > 0:
        k = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (2 * morph_px + 1, 2 * morph_px + 1))
        m = cv2.morphologyEx(cv2.morphologyEx(m, cv2.MORPH_CLOSE, k), cv2.MORPH_OPEN, k)
    return m


def describe_shapes(mask: np.ndarray, min_area_px: float = 30.0, morph_px: int = 1,
                    valid: Optional[np.ndarray] = None) -> List[Shape]:
    """Descriptors of the connected components of a boolean mask larger than `min_area_px`.

    `valid` marks where the image has data; a shape touching its edge (or the image edge) is
    flagged `touches_border`, its extent being unknown.
    """
    m = clean_mask(mask, morph_px)
    count, labels, stats, _ = cv2.connectedComponentsWithStats(m, connectivity=8)
    rows, cols = m.shape
    edge = np.zeros_like(m, bool)
    edge[[0, -1], :] = True
    edge[:, [0, -1]] = True
    if valid is not None:
        edge |= cv2.dilate((~np.asarray(valid, bool)).astype(np.uint8), np.ones((3, 3), np.uint8)) > 0
    out = []
    for lab in range(1, count):
        x, y, w, h, area = stats[lab]
        if area < min_area_px:
            continue
        sel = (labels[y:y + h, x:x + w] == lab).astype(np.uint8)
        mo = cv2.moments(sel, binaryImage=True)
        cx, cy = mo["m10"] / mo["m00"], mo["m01"] / mo["m00"]
        mu20, mu02, mu11 = mo["mu20"] / mo["m00"], mo["mu02"] / mo["m00"], mo["mu11"] / mo["m00"]
        theta = 0.5 * math.degrees(math.atan2(2 * mu11, mu20 - mu02))
        common = math.sqrt(4 * mu11 ** 2 + (mu20 - mu02) ** 2)
        l1, l2 = (mu20 + mu02 + common) / 2, max((mu20 + mu02 - common) / 2, 1e-9)
        hu = cv2.HuMoments(mo).ravel()
        hu_log = tuple(float(-math.copysign(1.0, v) * math.log10(abs(v))) if v != 0 else 0.0 for v in hu)
        touches = bool(edge[y:y + h, x:x + w][sel > 0].any())
        out.append(Shape(float(area), (float(x + cx), float(y + cy)), math.sqrt(area / math.pi), theta,
                         math.sqrt(l1 / l2), hu_log, touches))
    return out


def score_matrix(frame: Sequence[Shape], reference: Sequence[Shape], cfg: ShapeConfig) -> np.ndarray:
    """Weighted descriptor agreement in [0, 1] (0 beyond max_offset_px) of every frame/reference pair."""
    wa, wd, wo, wh, wr = cfg.weights
    total = wa + wd + wo + wh + wr
    s = np.zeros((len(frame), len(reference)))
    for i, f in enumerate(frame):
        for j, r in enumerate(reference):
            d = math.hypot(f.centroid[0] - r.centroid[0], f.centroid[1] - r.centroid[1])
            if d > cfg.max_offset_px:
                continue
            area = math.exp(-abs(math.log(f.area / r.area)) / 0.25)
            dist = math.exp(-2.0 * (d / cfg.max_offset_px) ** 2)
            if min(f.elongation, r.elongation) > 1.25:
                dth = abs((f.orientation - r.orientation + 90.0) % 180.0 - 90.0)
                orient = math.exp(-(dth / 20.0) ** 2)
            else:
                orient = 0.7
            hu = math.exp(-sum(abs(a - b) for a, b in zip(f.hu[:2], r.hu[:2])))
            radius = math.exp(-abs(f.radius - r.radius) / (0.15 * max(f.radius, r.radius)))
            s[i, j] = (wa * area + wd * dist + wo * orient + wh * hu + wr * radius) / total
    return s


def select_matches(frame: Sequence[Shape], reference: Sequence[Shape], scores: np.ndarray,
                   cfg: ShapeConfig) -> List[Tuple[int, int, float]]:
    """One-to-one matches above min_score; a frame shape whose two best candidates score alike
    and lie close to each other is ambiguous and dropped."""
    picks = []
    for i in range(scores.shape[0]):
        order = np.argsort(-scores[i])
        if not len(order) or scores[i, order[0]] < cfg.min_score:
            continue
        j1 = int(order[0])
        if len(order) > 1 and scores[i, order[1]] >= cfg.ambiguity * scores[i, j1]:
            c1, c2 = reference[j1].centroid, reference[int(order[1])].centroid
            if math.hypot(c1[0] - c2[0], c1[1] - c2[1]) < cfg.max_offset_px:
                continue
        picks.append((i, j1, float(scores[i, j1])))
    picks.sort(key=lambda p: -p[2])
    used, out = set(), []
    for i, j, sc in picks:
        if j not in used:
            used.add(j)
            out.append((i, j, sc))
    return out


def fit_transform(src: np.ndarray, dst: np.ndarray, model: str, ransac_px: float) -> Tuple[np.ndarray, np.ndarray, str]:
    """Transform (3x3) src -> dst of `model` by RANSAC; (H, inliers, model used).

    A model falls back to the next simpler one when the points, or its RANSAC inliers, are fewer
    than it needs (homography 5, similarity 3): two exact matches prove nothing.
    """
    n = len(src)
    if model not in MODELS:
        raise InputError(f"unknown transform model '{model}'; choose one of {', '.join(MODELS)}")
    while MODELS[model] > n and model != "translation":
        model = "similarity" if model == "homography" else "translation"
    src32, dst32 = np.asarray(src, np.float32), np.asarray(dst, np.float32)
    h, inl = None, None
    if model == "homography":
        h, inl = cv2.findHomography(src32, dst32, cv2.RANSAC, ransac_px)
        if h is None or int(np.sum(inl)) < MODELS["homography"]:
            return fit_transform(src, dst, "similarity", ransac_px)
    elif model == "similarity":
        a, inl = cv2.estimateAffinePartial2D(src32, dst32, method=cv2.RANSAC, ransacReprojThreshold=ransac_px)
        h = None if a is None or int(np.sum(inl)) < MODELS["similarity"] else np.vstack([a, [0, 0, 1]])
    if h is None:
        model = "translation"
        shift = np.median(dst32 - src32, axis=0)
        inl = (np.hypot(*(dst32 - src32 - shift).T) <= max(ransac_px, 1e-6) * 2)
        if inl.any():
            shift = np.mean((dst32 - src32)[inl], axis=0)
        h = np.array([[1.0, 0.0, shift[0]], [0.0, 1.0, shift[1]], [0.0, 0.0, 1.0]])
    return np.asarray(h, float), np.asarray(inl).ravel().astype(bool), model


def nadir_prior(camera: Camera, x: float, y: float, height: float, yaw_deg: float, reference_affine) -> np.ndarray:
    """Frame pixels -> reference pixels (3x3) of a nadir camera at (x, y), `height` above flat ground.

    `reference_affine` is the reference raster's affine transform (rasterio Affine, pixel
    corner origin); the result uses pixel-centre coordinates on both sides.
    """
    w, h = camera.width, camera.height
    corners = np.array([[0, 0], [w - 1, 0], [w - 1, h - 1], [0, h - 1]], float)
    rays = np.c_[camera.undistort_points(corners), np.ones(4)] @ rotation_nadir(yaw_deg).T
    t = -height / rays[:, 2]
    gx, gy = x + t * rays[:, 0], y + t * rays[:, 1]
    inv = ~reference_affine
    cols, rows = inv * (gx, gy)
    dst = np.stack([np.asarray(cols) - 0.5, np.asarray(rows) - 0.5], axis=1)
    return cv2.getPerspectiveTransform(corners.astype(np.float32), dst.astype(np.float32))


def _building_mask(image: np.ndarray, gsd: Optional[float], what: str) -> np.ndarray:
    """Building mask of an RGB image (segmented) or of a class mask given as 2-D array."""
    image = np.asarray(image)
    if image.ndim == 2:
        return (image == BUILDING).astype(np.uint8)
    if not gsd:
        raise InputError(f"the {what} is an RGB image: its ground sample distance is needed to segment it")
    return (segment_rgb(image, SegmentationConfig(gsd=gsd)) == BUILDING).astype(np.uint8)


def register_by_shapes(frame: np.ndarray, reference: np.ndarray, prior: Optional[np.ndarray] = None,
                       frame_gsd: Optional[float] = None, reference_gsd: Optional[float] = None,
                       config: Optional[ShapeConfig] = None) -> ShapeMatch:
    """Frame -> reference pixel transform from matched building shapes.

    `frame` and `reference` are RGB images (segmented with core.segmentation, which needs their
    GSD in m/px) or class masks (2-D, 1 = building; e.g. `rasterize_outlines`). `prior` maps
    frame pixels to reference pixels approximately (GPS/odometry/`nadir_prior`); by default the
    GSD ratio. Raises RegistrationError with fewer than `min_matches` consistent shapes.
    """
    cfg = config or ShapeConfig()
    if cfg.model not in MODELS:
        raise InputError(f"unknown transform model '{cfg.model}'; choose one of {', '.join(MODELS)}")
    if prior is None:
        s = (frame_gsd / reference_gsd) if frame_gsd and reference_gsd else 1.0
        prior = np.diag([s, s, 1.0])
    frame_mask = _building_mask(frame, frame_gsd, "frame")
    ref_mask = _building_mask(reference, reference_gsd, "reference")
    fh, fw = frame_mask.shape
    rh, rw = ref_mask.shape
    own = describe_shapes(frame_mask, 1.0, cfg.morph_px)
    count, labels = cv2.connectedComponents(clean_mask(frame_mask, cfg.morph_px), connectivity=8)
    border = np.unique(np.r_[labels[0], labels[-1], labels[:, 0], labels[:, -1]])
    whole = np.isin(labels, border, invert=True) & (labels > 0)
    ref_shapes = describe_shapes(ref_mask, cfg.min_area_px, cfg.morph_px)
    h = np.asarray(prior, float)
    radius = cfg.max_offset_px
    best: Optional[ShapeMatch] = None
    for it in range(cfg.refine_iterations + 1):
        warped = cv2.warpPerspective(whole.astype(np.uint8), h, (rw, rh), flags=cv2.INTER_NEAREST)
        inside = cv2.warpPerspective(np.ones((fh, fw), np.uint8), h, (rw, rh), flags=cv2.INTER_NEAREST) > 0
        fs = [s for s in describe_shapes(warped, cfg.min_area_px, 0, valid=inside) if not s.touches_border]
        step_cfg = ShapeConfig(**{**cfg.__dict__, "max_offset_px": radius})
        picks = select_matches(fs, ref_shapes, score_matrix(fs, ref_shapes, step_cfg), step_cfg)
        log.debug("shape matching pass %d: %d frame shapes, %d reference shapes, %d matches",
                  it, len(fs), len(ref_shapes), len(picks))
        if len(picks) < cfg.min_matches:
            break
        src = np.array([fs[i].centroid for i, _, _ in picks])
        dst = np.array([ref_shapes[j].centroid for _, j, _ in picks])
        corr, inl, model = fit_transform(src, dst, cfg.model, cfg.ransac_px)
        if inl.sum() < cfg.min_matches:
            break
        h_inv = np.linalg.inv(h)
        pairs = [ShapePair(tuple(_apply(h_inv, src[k:k + 1])[0]), tuple(dst[k]), sc, fs[i].area, ref_shapes[j].area,
                           bool(inl[k])) for k, (i, j, sc) in enumerate(picks)]
        h = corr @ h
        h = h / h[2, 2]
        score = float(np.mean([p.score for p in pairs if p.inlier]))
        best = ShapeMatch(h.copy(), pairs, score, model, len(own), len(ref_shapes))
        radius = max(4.0 * cfg.ransac_px, radius / 3.0)
    if best is None:
        raise RegistrationError(f"shape matching found fewer than {cfg.min_matches} consistent building shapes "
                                f"({len(own)} in the frame, {len(ref_shapes)} in the reference)")
    return best


# a photo against a georeferenced reference (the match_shapes algorithm) ----------------------
@dataclass(frozen=True)
class PhotoMatchConfig:
    """A nadir photo (EXIF GPS + relative altitude + yaw) matched to a georeferenced reference.

    `outlines` (vector layer of building polygons) replaces segmenting the reference image.
    `height`/`yaw` override the photo's XMP; `camera` is a camera JSON (else EXIF 35 mm focal).
    """

    photo: str
    reference: str
    outlines: Optional[str] = None
    outlines_layer: Optional[str] = None
    camera: Optional[str] = None
    height: Optional[float] = None
    yaw: Optional[float] = None
    max_offset_m: float = 25.0
    model: str = "similarity"


@dataclass(frozen=True)
class PhotoMatchResult:
    """Ground position (working CRS) of the image centre before and after shape matching."""

    x: float
    y: float
    prior_x: float
    prior_y: float
    crs: str
    match: ShapeMatch
    frame_to_map: np.ndarray
    matches_path: Optional[str] = None
    transform_path: Optional[str] = None

    @property
    def shift(self) -> float:
        return math.hypot(self.x - self.prior_x, self.y - self.prior_y)


def _photo_camera(meta, path: Optional[str]) -> Camera:
    if path:
        return Camera.load(path)
    if not meta.focal_35mm:
        raise InputError(f"photo {meta.path} has no 35 mm equivalent focal length in its EXIF; give a camera file")
    hfov = 2.0 * math.degrees(math.atan(36.0 / (2.0 * meta.focal_35mm)))
    return Camera.from_hfov(meta.width, meta.height, hfov)


def _reference_grid(path: str, lonlat: Tuple[float, float]):
    """Working CRS (pyproj; the reference's own when projected, else UTM) and resolution (m) of a reference."""
    from pyproj import CRS

    from ..geo import utm_crs

    with open_georaster(path, "reference") as src:
        if src.crs.is_projected:
            return CRS.from_wkt(src.crs.to_wkt()), float(abs(src.transform.a))
        res = float(abs(src.transform.a)) * 111320.0 * math.cos(math.radians(lonlat[1]))
        return utm_crs(*lonlat), res


def _reference_window(path: str, crs, res: float, centre: Tuple[float, float], half: float):
    """RGB window (uint8) of the reference around `centre`, north-up in `crs` at `res`: (rgb, affine)."""
    import rasterio
    from rasterio.transform import from_origin
    from rasterio.warp import Resampling, reproject

    n = int(math.ceil(2 * half / res))
    aff = from_origin(centre[0] - half, centre[1] + half, res, res)
    out = np.zeros((3, n, n), np.uint8)
    with open_georaster(path, "reference") as src:
        bands = [1, 2, 3] if src.count >= 3 else [1, 1, 1]
        for i, b in enumerate(bands):
            reproject(rasterio.band(src, b), out[i], dst_transform=aff, dst_crs=crs.to_wkt(),
                      resampling=Resampling.bilinear)
    return np.ascontiguousarray(out.transpose(1, 2, 0)), aff


def match_photo(cfg: PhotoMatchConfig, matches_path: Optional[str] = None,
                transform_path: Optional[str] = None) -> PhotoMatchResult:
    """Correct a photo's GPS position by shape matching against the reference; write pairs and transform."""
    from rasterio.transform import Affine

    from ..geo import crs_string, from_lonlat
    from ..io.metadata import read_photo_meta

    meta = read_photo_meta(cfg.photo)
    if not meta.has_gps:
        raise InputError(f"photo {cfg.photo} has no GPS position in its EXIF")
    height = cfg.height if cfg.height else meta.relative_alt
    if not height or height <= 0:
        raise InputError(f"photo {cfg.photo}: no flight height (no XMP RelativeAltitude); set the height")
    yaw = cfg.yaw if cfg.yaw is not None else (meta.yaw or 0.0)
    camera = _photo_camera(meta, cfg.camera)
    image = imread(cfg.photo, cv2.IMREAD_COLOR)
    if image is None:
        raise InputError(f"photo {cfg.photo}: cannot be decoded as an image")
    if (image.shape[1], image.shape[0]) != (camera.width, camera.height):
        camera = camera.scaled(image.shape[1] / camera.width)
    crs, res = _reference_grid(cfg.reference, (meta.lon, meta.lat))
    px, py = (float(v) for v in from_lonlat(crs, meta.lon, meta.lat))
    half = 0.75 * math.hypot(camera.width, camera.height) * camera.gsd(height) + cfg.max_offset_m
    ref_rgb, aff = _reference_window(cfg.reference, crs, res, (px, py), half)
    if cfg.outlines:
        from .segmentation import rasterize_outlines

        reference = rasterize_outlines(cfg.outlines, aff, ref_rgb.shape[:2], crs.to_wkt(), layer=cfg.outlines_layer)
    else:
        reference = ref_rgb
    prior = nadir_prior(camera, px, py, height, yaw, aff)
    shape_cfg = ShapeConfig(model=cfg.model, max_offset_px=cfg.max_offset_m / res, min_area_px=7.5 / res ** 2,
                            ransac_px=max(4.0, RANSAC_M / res))
    match = register_by_shapes(cv2.cvtColor(image, cv2.COLOR_BGR2RGB), reference, prior,
                               camera.gsd(height), res, shape_cfg)
    to_map = np.array(Affine(*aff[:6]) * Affine.translation(0.5, 0.5)).reshape(3, 3)
    frame_to_map = to_map @ match.transform
    centre = _apply(frame_to_map, np.array([[camera.cx, camera.cy]]))[0]
    prior_centre = _apply(to_map @ prior, np.array([[camera.cx, camera.cy]]))[0]
    result = PhotoMatchResult(float(centre[0]), float(centre[1]), float(prior_centre[0]), float(prior_centre[1]),
                              crs_string(crs), match, frame_to_map, matches_path, transform_path)
    if matches_path:
        _write_pairs(matches_path, result, to_map, to_map @ prior)
    if transform_path:
        _write_transform(transform_path, result, cfg)
    log.info("shape matching: %d pairs, centre moved %.1f m from the GPS prior", len(match.matches), result.shift)
    return result


def _write_pairs(path: str, result: PhotoMatchResult, to_map: np.ndarray, prior_to_map: np.ndarray) -> None:
    """Lines from each frame shape placed by the prior to its matched reference shape (GeoPackage)."""
    import geopandas as gpd
    from shapely.geometry import LineString

    rows, geoms = [], []
    for k, p in enumerate(result.match.matches):
        a = _apply(prior_to_map, np.array([p.frame_xy]))[0]
        b = _apply(to_map, np.array([p.reference_xy]))[0]
        rows.append({"id": k + 1, "frame_u": p.frame_xy[0], "frame_v": p.frame_xy[1], "ref_x": float(b[0]),
                     "ref_y": float(b[1]), "score": p.score, "inlier": int(p.inlier),
                     "frame_area_px": p.frame_area, "ref_area_px": p.reference_area})
        geoms.append(LineString([tuple(a), tuple(b)]))
    gdf = gpd.GeoDataFrame(rows, geometry=geoms, crs=result.crs)
    target = Path(path)
    write_vector(gdf, target, layer=target.stem)


def _write_transform(path: str, result: PhotoMatchResult, cfg: PhotoMatchConfig) -> None:
    doc = {"photo": str(cfg.photo), "reference": str(cfg.reference), "crs": result.crs, "model": result.match.model,
           "frame_to_reference_px": result.match.transform.tolist(), "frame_to_map": result.frame_to_map.tolist(),
           "centre": [result.x, result.y], "prior_centre": [result.prior_x, result.prior_y], "shift_m": result.shift,
           "matches": len(result.match.matches), "score": result.match.score}
    with atomic_path(Path(path)) as tmp:
        tmp.write_text(json.dumps(doc, indent=1), encoding="utf-8")
