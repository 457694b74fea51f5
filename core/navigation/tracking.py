"""GPS-denied flight tracking: visual odometry + reference-map fixes + Kalman filter, written as GeoPackage.

The stages (attitude, odometry, refmap, kalman, shapefix; flightlog for the altitude and truth files, trackout for
the layers written) are composed here in one visible loop:
frame features -> motion -> metres through h = a - e -> Kalman prediction -> (every few frames)
reference fix -> gated Kalman position update (and the altitude offset from the fix's height).
The filter (core.navigation.kalman) keeps each frame's tilt error apart from the smooth path, and the
error all fixes share (the reference's georeferencing) and the resections' DEM-biased attitude as states of
their own; the latter is learned from each resection's matches cast again with the frame's tilt.
Where the local-feature fixes find nothing, building shapes matched to an outline layer can give the fix
(use_shapes, core.navigation.shapefix).
A dead-reckoning track (VO only) is carried alongside for comparison, and the Kalman track is smoothed (RTS)
at the end.
"""
from __future__ import annotations

import logging
import math
import os
import time
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path
from typing import List, Optional, Sequence, Tuple

import cv2
import numpy as np
from pyproj import CRS

from ..camera.model import Camera
from ..camera.resolve import resolve_camera
from ..errors import FileFormatError, InputError
from ..geo import from_lonlat, utm_crs
from ..io.metadata import PhotoMeta, capture_order, list_photos, read_photo_meta
from ..io.pixels import imread
from ..io.raster import DemSampler
from ..progress import Monitor, as_monitor
from ..registry import FEATURES
from .attitude import attitude_estimates
from .flightlog import read_altitude_csv
from .kalman import ConstantVelocityKalman, KalmanConfig
from .odometry import OdometryConfig, detect, displacement, estimate_motion
from .refmap import FIX_METHODS, Fix, ReferenceConfig, ReferenceMap, frame_features, native_resolution
from .shapefix import outline_mask, shape_fix
from .trackout import FrameRow, TrackResult, write_outputs

log = logging.getLogger(__name__)

HEADING_SOURCES = ("auto", "xmp", "image")
PNP_TILT_SIGMA_DEG = 0.3  # resections' attitude error shared over ~1 km (DEM slope errors): measured 0.26-0.28 deg
PNP_PERSPECTIVE = 3.5  # resection's own pointing error: this x match error / (tan^2(half FOV) sqrt(inliers))
APPARENT_FIXES = ("eq11",)  # fix methods cast with the frame's estimated tilt: they measure the apparent position
ALTITUDE_SIGMA_M = 10.0  # error of the altitude (barometer, GPS or XMP relative) before any fix has measured it
ALTITUDE_DRIFT_M = 0.1  # how much the altitude offset may change per frame (barometer drift)
FIX_HEIGHT_SIGMA = (2.0, 0.01)  # error of a resection's camera height: metres + fraction of the height


@dataclass(frozen=True)
class TrackConfig:
    """Inputs and options of one tracking run (see the README section on track_flight)."""

    images_dir: str
    output: str  # GeoPackage receiving the 'frames' and 'track' layers
    camera_file: Optional[str] = None  # camera file (core.camera.resolve); else hfov_deg, else EXIF
    hfov_deg: Optional[float] = None
    start_lat: Optional[float] = None  # start position; default: first frame's EXIF GPS
    start_lon: Optional[float] = None
    start_heading: Optional[float] = None  # degrees from north; default: first frame's XMP yaw, else 0
    heading_source: str = "auto"  # auto: XMP/IMU yaw when present, else integrated image rotation
    altitude_csv: Optional[str] = None  # barometric altitude (m AMSL) by frame/name or time
    dem: Optional[str] = None  # terrain elevation raster, any CRS
    takeoff_elevation: Optional[float] = None  # ground elevation of the take-off (for XMP relative altitude)
    reference: Optional[str] = None  # georeferenced reference raster (orthophoto / satellite)
    reference_feature: str = FEATURES.default  # sift: AKAZE is missing from OpenCV 5 wheels
    reference_gsd_m: Optional[float] = None  # default: frame GSD at fix_width, at most 2x finer than the raster
    fix_width: int = 640  # frames are matched to the reference at most this wide
    keypoint_budget: int = 0
    flight_plan: Optional[str] = None
    cache_dir: Optional[str] = None  # keypoint cache; None = beside the reference if writable, else the output
    fix_method: str = "pnp"
    fix_every: int = 1  # keypoint fix attempted every n frames
    register_every: int = 3  # full SIFT registration every k frames when no keypoint fix (paper 004: 3)
    fix_sigma_m: Optional[float] = None
    reference_sigma_m: float = 2.0  # georeferencing error of the reference layer (one sigma per axis): part of the
    # error all fixes share, which the filter carries as a state (no number of fixes averages it out)
    use_attitude: bool = True  # correct VO and fixes for the XMP gimbal pitch/roll offsets from nadir
    attitude_sigma_deg: float = 1.0  # error of the XMP pitch/roll: the tilts are shrunk by how much they can be trusted
    truth_file: Optional[str] = None  # simulator poses.json or CSV name,lat,lon
    outlines: Optional[str] = None  # building outlines (vector layer, any CRS) for the shape-matching fallback
    use_shapes: bool = False  # shape-match the frame to the outlines when the local-feature fixes find nothing
    odometry: OdometryConfig = field(default_factory=OdometryConfig)
    kalman: KalmanConfig = field(default_factory=KalmanConfig)

    def __post_init__(self) -> None:
        if self.heading_source not in HEADING_SOURCES:
            raise InputError(f"unknown heading source {self.heading_source!r}; "
                             f"choose one of {', '.join(HEADING_SOURCES)}")
        if self.fix_method not in FIX_METHODS:
            raise InputError(f"unknown fix method {self.fix_method!r}; choose one of {', '.join(FIX_METHODS)}")
        if self.reference:
            FEATURES.validate(self.reference_feature)
        if (self.start_lat is None) != (self.start_lon is None):
            raise InputError("give both start latitude and longitude, or neither")
        if self.attitude_sigma_deg < 0 or self.reference_sigma_m < 0:
            raise InputError(f"attitude_sigma_deg and reference_sigma_m must be >= 0, got {self.attitude_sigma_deg} "
                             f"and {self.reference_sigma_m}")
        if self.fix_every < 0 or self.register_every < 0:
            raise InputError("fix_every and register_every must be >= 0 (0 = never)")
        if self.use_shapes and not self.outlines:
            raise InputError("shape matching (use_shapes) needs a building outline layer (outlines)")
        if self.use_shapes and not self.reference:
            raise InputError("shape matching (use_shapes) needs the reference raster that defines the map grid")
        if not str(self.output).lower().endswith(".gpkg"):
            raise InputError(f"output {self.output} must be a GeoPackage (.gpkg)")


# inputs --------------------------------------------------------------------------------------
def flight_photos(folder: str) -> Tuple[List[Path], List[PhotoMeta]]:
    """The flight's photos in the order taken and their metadata; every other file is skipped and logged with why.

    As in the mosaic's survey, images of another size than most photos (a GeoTIFF or a preview
    left in the folder) and files that are not readable images are not frames.
    """
    photos = list_photos(folder)
    for p in sorted(set(Path(folder).iterdir()) - set(photos)):
        if p.is_file():
            log.info("%s skipped: not a photo (JPEG/TIFF/PNG)", p.name)
    read = []
    for p in photos:
        try:
            read.append((p, read_photo_meta(p)))
        except FileFormatError as exc:
            log.warning("%s skipped: %s", p.name, exc)
    order = capture_order([m for _, m in read])
    if order != sorted(order):
        log.info("photos taken in another order than their names: the track follows their EXIF time")
        read = [read[k] for k in order]
    sizes = Counter((m.width, m.height) for _, m in read)
    main = max(sizes, key=sizes.get) if sizes else None
    kept = []
    for p, m in read:
        if (m.width, m.height) == main:
            kept.append((p, m))
        else:
            log.warning("%s skipped: image size %dx%d differs from the flight's %dx%d", p.name, m.width, m.height,
                        *main)
    if len(kept) < 2:
        raise InputError(f"{folder}: tracking needs at least two photos, found {len(kept)}")
    return [p for p, _ in kept], [m for _, m in kept]


# the tracking loop ---------------------------------------------------------------------------
REDUCED_READS = ((8, cv2.IMREAD_REDUCED_GRAYSCALE_8), (4, cv2.IMREAD_REDUCED_GRAYSCALE_4),
                 (2, cv2.IMREAD_REDUCED_GRAYSCALE_2))


def _gray(path: Path, width: int = 0, min_width: int = 0) -> np.ndarray:
    """The photo in grey levels; a JPEG is decoded at 1/2, 1/4 or 1/8 size (DCT scaling, several times faster)
    when that is still at least `min_width` wide (`width`: the photo's full width; 0 = always full size)."""
    flag = cv2.IMREAD_GRAYSCALE
    if width and min_width and path.suffix.lower() in (".jpg", ".jpeg"):
        flag = next((f for k, f in REDUCED_READS if width // k >= min_width), flag)
    img = imread(path, flag)
    if img is None:
        raise FileFormatError(f"{path}: not a readable image")
    return img


def _wrap(deg: float) -> float:
    return deg % 360.0


@dataclass
class _Inputs:
    """What the loop reads once: photos, camera, working CRS and start, terrain, altitude and attitude."""

    photos: List[Path]
    metas: List[PhotoMeta]
    camera: Camera
    crs: CRS
    start: np.ndarray
    dem: Optional[DemSampler]
    altitude: np.ndarray
    xmp_yaw: List[Optional[float]]
    tilt: List[Tuple[float, float]]
    tilt_sigma_deg: float  # error left in `tilt` (per axis), for the VO and fix noise models
    use_xmp: bool  # headings from the XMP/IMU yaw rather than integrated image rotation
    yaw0: float

    def ground(self, xy) -> float:
        """Terrain elevation (m) at a working-CRS point; 0 without a DEM."""
        return float(self.dem(xy[0], xy[1])[0]) if self.dem is not None else 0.0

    def height(self, i: int, bias: float, xy) -> float:
        """Height above ground (m, at least 1) of frame i over `xy`, the altitude corrected by `bias`."""
        return max(1.0, self.altitude[i] - bias - self.ground(xy))


@dataclass
class _State:
    """What the loop carries from frame to frame."""

    kf: ConstantVelocityKalman
    yaw: float
    vo_pos: np.ndarray  # dead-reckoning (VO only) position and heading
    vo_yaw: float
    vo_step: np.ndarray  # last VO displacement, repeated when a frame cannot be matched
    bias: float = 0.0  # altitude error estimated from the fixes' heights (barometer offset)
    bias_var: float = ALTITUDE_SIGMA_M ** 2  # its variance (m^2): the odometry's scale error is |d| sigma / h
    prev: Optional[tuple] = None  # (features, height, VO-only height) of the previous frame


def track_flight(config: TrackConfig, monitor: Optional[Monitor] = None) -> TrackResult:
    """Estimate the flight path of a photo sequence without GPS; write the GeoPackage layers."""
    mon = as_monitor(monitor)
    cfg = config
    prepared = time.perf_counter()
    inp = read_inputs(cfg)
    ref = _reference_map(cfg, inp, mon.sub(0.0, 0.1)) if cfg.reference else None
    outlines = outline_mask(cfg.outlines, ref.image, inp.crs.to_wkt()) if ref is not None and cfg.use_shapes else None
    loop = mon.sub(0.1 if ref else 0.0, 0.95)
    started, cpu = time.perf_counter(), time.process_time()
    rows, kf = _track(cfg, inp, ref, outlines, loop)
    timing = (started - prepared, time.perf_counter() - started, time.process_time() - cpu)
    return write_outputs(cfg.output, cfg.truth_file, inp.crs, inp.photos, inp.metas, rows, kf.smoothed(), timing,
                         ref.cache_file if ref is not None else None, ref is not None)


def read_inputs(cfg: TrackConfig) -> _Inputs:
    """Photos, camera, start position (UTM of the start), DEM, altitudes and headings of one run."""
    photos, metas = flight_photos(cfg.images_dir)
    camera = resolve_camera(metas[0], cfg.camera_file, cfg.hfov_deg)
    if cfg.start_lat is not None:
        lat0, lon0 = cfg.start_lat, cfg.start_lon
    elif metas[0].has_gps:
        lat0, lon0 = metas[0].lat, metas[0].lon
    else:
        raise InputError(f"{photos[0]}: no EXIF GPS; give the start latitude and longitude")
    crs = utm_crs(lon0, lat0)
    start = np.array([float(v) for v in from_lonlat(crs, lon0, lat0)])
    dem = DemSampler(cfg.dem, crs.to_wkt()) if cfg.dem else None
    start_ground = float(dem(start[0], start[1])[0]) if dem is not None else 0.0
    xmp_yaw = [m.yaw for m in metas]
    tilt, tilt_sigma = attitude_estimates(metas, cfg.attitude_sigma_deg if cfg.use_attitude else None)
    use_xmp = cfg.heading_source == "xmp" or (cfg.heading_source == "auto" and all(y is not None for y in xmp_yaw))
    if cfg.heading_source == "xmp" and not use_xmp:
        raise InputError(f"{cfg.images_dir}: heading source 'xmp' but some photos carry no yaw")
    yaw0 = cfg.start_heading if cfg.start_heading is not None else (xmp_yaw[0] if xmp_yaw[0] is not None else 0.0)
    return _Inputs(photos, metas, camera, crs, start, dem, _altitudes(cfg, metas, start_ground), xmp_yaw, tilt,
                   tilt_sigma, use_xmp, yaw0)


def _reference_map(cfg: TrackConfig, inp: _Inputs, monitor: Monitor) -> ReferenceMap:
    """The reference map on the working grid: frame GSD at fix_width, at most 2x finer than the raster."""
    wkt = inp.crs.to_wkt()
    h0 = inp.height(0, 0.0, inp.start)
    frame_res = h0 / inp.camera.fx * max(1.0, inp.camera.width / cfg.fix_width)
    res = cfg.reference_gsd_m or max(frame_res, native_resolution(cfg.reference, wkt) / 2.0)
    rcfg = ReferenceConfig(cfg.reference, cfg.reference_feature, cfg.keypoint_budget, cfg.flight_plan,
                           _cache_dir(cfg), fix_method=cfg.fix_method)
    return ReferenceMap.build(rcfg, wkt, res, inp.dem, monitor)


def _track(cfg: TrackConfig, inp: _Inputs, ref: Optional[ReferenceMap], outline_mask: Optional[np.ndarray],
           loop: Monitor) -> Tuple[List[FrameRow], ConstantVelocityKalman]:
    """The loop over the frames: odometry prediction, then a reference fix where one is found."""
    h0 = inp.height(0, 0.0, inp.start)
    bias = _bias_sigma(cfg, h0) if ref is not None else 0.0
    kf = ConstantVelocityKalman.start(inp.start, cfg.kalman, bias_sigma=bias,
                                      map_sigma=cfg.reference_sigma_m if ref is not None else 0.0,
                                      offset_sigma=_offset_sigma(inp, h0))
    st = _State(kf, inp.yaw0, inp.start.copy(), inp.yaw0, np.zeros(2))
    od = cfg.odometry
    rows: List[FrameRow] = []
    for i, path in enumerate(inp.photos):
        gray = _gray(path, inp.camera.width, 0 if ref is not None else od.working_width)
        feats = detect(gray, inp.camera, od.feature, od.n_features, od.working_width)
        inliers = _odometry_step(st, cfg, inp, i, feats, path.name) if st.prev is not None else 0
        height = inp.height(i, st.bias, st.kf.position)
        fix, used = None, False
        if ref is not None:
            fix, used, height = _fix_step(st, cfg, inp, ref, outline_mask, i, gray, height)
        rows.append(FrameRow(float(st.kf.x[0]), float(st.kf.x[1]), st.yaw, st.kf.covariance, height,
                         float(st.vo_pos[0]), float(st.vo_pos[1]), inliers, fix, used, st.bias))
        st.prev = (feats, height, max(1.0, inp.altitude[i] - inp.ground(st.vo_pos)))
        loop.step((i + 1) / len(inp.photos))
    return rows, st.kf


def _odometry_step(st: _State, cfg: TrackConfig, inp: _Inputs, i: int, feats, name: str) -> int:
    """Kalman prediction and dead-reckoning step by the motion from the previous frame; its VO inliers."""
    camera, tt = inp.camera, (inp.tilt[i - 1], inp.tilt[i])
    motion = estimate_motion(st.prev[0], feats, cfg.odometry, camera)
    if motion is None:
        log.warning("%s: too few matches with the previous frame; coasting on the last motion", name)
        yaw_b = inp.xmp_yaw[i] if inp.use_xmp else st.yaw
        st.kf.predict(offset_sigma=_offset_sigma(inp, st.prev[1]), turn_deg=_turn_deg(st.yaw, yaw_b),
                      bias_sigma=_bias_sigma(cfg, st.prev[1]))
        st.yaw = yaw_b
        st.vo_yaw = st.yaw if inp.use_xmp else st.vo_yaw
        st.vo_pos = st.vo_pos + st.vo_step
        return 0
    yaw_b = inp.xmp_yaw[i] if inp.use_xmp else _wrap(st.yaw + motion.rotation_deg)
    vo_yaw_b = inp.xmp_yaw[i] if inp.use_xmp else _wrap(st.vo_yaw + motion.rotation_deg)
    h_a = st.prev[1]
    ahead = st.kf.position + displacement(motion, st.yaw, yaw_b, h_a, h_a, *tt)
    h_b = max(1.0, inp.altitude[i] - st.bias - inp.ground(ahead))
    d = displacement(motion, st.yaw, yaw_b, h_a, h_b, *tt)
    gsd = h_b / camera.fx
    step = float(np.hypot(*d))
    st.bias_var += ALTITUDE_DRIFT_M ** 2
    st.kf.predict(d, 0.5 * gsd + step * (0.03 + math.sqrt(st.bias_var) / h_b), _offset_sigma(inp, h_b),
                  _turn_deg(st.yaw, yaw_b), _bias_sigma(cfg, h_b))
    vh_a = st.prev[2]
    vh_b = max(1.0, inp.altitude[i] - inp.ground(st.vo_pos + displacement(motion, st.vo_yaw, vo_yaw_b, vh_a, vh_a,
                                                                            *tt)))
    st.vo_step = displacement(motion, st.vo_yaw, vo_yaw_b, vh_a, vh_b, *tt)
    st.yaw, st.vo_yaw = yaw_b, vo_yaw_b
    st.vo_pos = st.vo_pos + st.vo_step
    return motion.inliers


def _offset_sigma(inp: _Inputs, height: float) -> float:
    """One-sigma (m) of a frame's apparent offset on the ground: its tilt error at `height`."""
    return height * math.tan(math.radians(inp.tilt_sigma_deg))


def _bias_sigma(cfg: TrackConfig, height: float) -> float:
    """One-sigma (m) of the error resections share over many frames: the attitude they solve, biased alike in
    neighbouring frames by the DEM's slope errors (the reference's georeferencing is a state of its own)."""
    return height * math.tan(math.radians(PNP_TILT_SIGMA_DEG)) if cfg.fix_method == "pnp" else 0.0


def _turn_deg(yaw_a: float, yaw_b: float) -> float:
    """Heading change (degrees, -180..180) from yaw_a to yaw_b: the path's velocity turns with it."""
    return (yaw_b - yaw_a + 180.0) % 360.0 - 180.0


def _fix_step(st: _State, cfg: TrackConfig, inp: _Inputs, ref: ReferenceMap, outline_mask: Optional[np.ndarray],
              i: int, gray: np.ndarray, height: float) -> Tuple[Optional[Fix], bool, float]:
    """Reference fix of frame i and its gated Kalman update: (fix, used, height after the altitude offset)."""
    camera = inp.camera
    known = cfg.use_attitude and inp.metas[i].gimbal_pitch is not None
    fix = _reference_fix(ref, cfg, i, gray, camera, st.kf, height, st.yaw, inp.tilt[i] if known else None)
    if fix is None and outline_mask is not None:
        fix = shape_fix(outline_mask, ref.image, inp.photos[i], camera, st.kf.position,
                        _search_radius(camera, height, st.kf.sigma), height, st.yaw, 3.0 * st.kf.sigma + 10.0)
    if fix is None:
        return None, False, height
    sigma = cfg.fix_sigma_m or fix_sigma(fix, ref.image.res, camera)
    floor = 0.01 * height + 2.0 * ref.image.res
    if fix.apparent is not None:  # the same matches cast with the filter's tilt: measures the resection's bias
        cast_sigma = cfg.fix_sigma_m or match_sigma(fix, ref.image.res)
        used = st.kf.update_resection((fix.x, fix.y), sigma, fix.apparent, cast_sigma, min(sigma, cast_sigma), floor)
    else:
        used = st.kf.update_position((fix.x, fix.y), sigma, floor=floor, apparent=fix.method in APPARENT_FIXES)
    if not used:
        log.info("%s: reference fix rejected by the Kalman gate", inp.photos[i].name)
        return fix, False, height
    if not inp.use_xmp:
        st.yaw = fix.yaw
    if fix.z is not None:
        gain = st.bias_var / (st.bias_var + (FIX_HEIGHT_SIGMA[0] + FIX_HEIGHT_SIGMA[1] * height) ** 2)
        st.bias += gain * (inp.altitude[i] - fix.z - st.bias)
        st.bias_var *= 1.0 - gain
        height = inp.height(i, st.bias, st.kf.position)
    return fix, True, height


def _cache_dir(cfg: TrackConfig) -> str:
    """Keypoint cache folder: as configured, else beside the reference when writable, else beside the output."""
    if cfg.cache_dir:
        return cfg.cache_dir
    folder = Path(cfg.reference).parent
    return str(folder if os.access(folder, os.W_OK) else Path(cfg.output).resolve().parent)


def _altitudes(cfg: TrackConfig, metas: Sequence[PhotoMeta], start_ground: float) -> np.ndarray:
    """Altitude a (m, same datum as the DEM) per frame: CSV, else XMP relative + take-off, else EXIF GPS."""
    if cfg.altitude_csv:
        return read_altitude_csv(cfg.altitude_csv, metas)
    takeoff = cfg.takeoff_elevation if cfg.takeoff_elevation is not None else start_ground
    if all(m.relative_alt is not None for m in metas):
        return np.array([takeoff + m.relative_alt for m in metas])
    if all(m.gps_alt is not None for m in metas):
        return np.array([m.gps_alt for m in metas])
    raise InputError(f"{cfg.images_dir}: photos carry no altitude (XMP RelativeAltitude or EXIF GPS); "
                     "give an altitude CSV")


def fix_sigma(fix: Fix, res: float, camera: Camera) -> float:
    """One-sigma error (m) of a fix: the matches' error (reference pixels, shrinking with the inliers), plus for a
    resection the error of its own attitude read from the perspective across the frame, whose lever is
    tan^2(half field of view) (measured: 0.4 m at 300 m and 74 deg, 5.7 m at 1000 m and 40 deg). Fixes cast with
    the filter's tilt (APPARENT_FIXES) measure the apparent position, whose tilt error the filter carries itself."""
    sigma = match_sigma(fix, res)
    if fix.method == "pnp":
        lever = (0.5 * camera.width / camera.fx) ** 2
        sigma += PNP_PERSPECTIVE * res / (lever * math.sqrt(max(fix.inliers, 1)))
    return sigma


def match_sigma(fix: Fix, res: float) -> float:
    """One-sigma error (m) of a fix's matches: reference pixels, shrinking with the inliers."""
    return 2.0 * res * (1.0 + 30.0 / max(fix.inliers, 1))


def _reference_fix(ref: ReferenceMap, cfg: TrackConfig, i: int, gray: np.ndarray, camera: Camera,
                   kf: ConstantVelocityKalman, height: float, yaw: float, tilt) -> Optional[Fix]:
    """Keypoint fix every fix_every frames, else a SIFT crop registration every register_every frames."""
    radius = _search_radius(camera, height, kf.sigma)
    fix = None
    if cfg.fix_every and i % cfg.fix_every == 0:
        feats = frame_features(gray, camera, ref.cfg.feature, height, ref.image.res)
        fix = ref.keypoint_fix(feats, camera, kf.position, radius, height, yaw, tilt)
    if fix is None and cfg.register_every and i % cfg.register_every == 0:
        fix = ref.register_crop(gray, camera, kf.position, radius, height, yaw, tilt)
    return fix


def _search_radius(camera: Camera, height: float, sigma: float) -> float:
    """Ground radius (m) around the predicted position that holds the frame footprint and 3 sigma."""
    return 0.5 * height / camera.fx * math.hypot(camera.width, camera.height) + 3.0 * sigma + 10.0
