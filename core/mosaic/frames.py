"""Frames of a survey: photos with metadata, GPS in a metric CRS, and the reasons frames are unusable."""
from __future__ import annotations

import logging
import math
from dataclasses import dataclass
from pathlib import Path
from typing import List, Optional, Sequence, Tuple

import numpy as np
from pyproj import CRS

from ..errors import FileFormatError, InputError
from ..geo import from_lonlat, utm_crs
from ..io.metadata import PhotoMeta, capture_order, list_photos, read_photo_meta

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class Frame:
    """One photo in flight order: metadata, local GPS position (m) and whether it may be used."""

    index: int
    path: str
    meta: PhotoMeta
    xy: Optional[np.ndarray]
    height: Optional[float]
    skip_reason: str = ""

    @property
    def name(self) -> str:
        return Path(self.path).name

    @property
    def usable(self) -> bool:
        return not self.skip_reason


@dataclass(frozen=True)
class Survey:
    """All frames plus the projected CRS and local origin their GPS positions are expressed in."""

    frames: List[Frame]
    crs: Optional[CRS]
    origin: np.ndarray

    @property
    def georeferenced(self) -> bool:
        """True when positions (GPS or GCPs) put the survey in a projected CRS."""
        return self.crs is not None


MIN_PHOTOS = 2


def decode_problem(path: Path) -> str:
    """Why the photo's pixels cannot be decoded ('' when they can): a truncated or corrupt file.
    JPEGs are decoded at 1/8 scale (the whole entropy-coded stream is read, at a fraction of the cost)."""
    from PIL import Image

    try:
        with Image.open(path) as img:
            img.draft("RGB", (max(1, img.width // 8), max(1, img.height // 8)))
            img.load()
    except (OSError, SyntaxError, ValueError) as exc:
        return f"image data cannot be decoded ({exc})"
    return ""


def read_frame_meta(path: Path) -> Tuple[PhotoMeta, str]:
    """(metadata, why the photo cannot be used or ''): an empty, non-image or truncated file is a
    reason to skip it, not an error ending the run. Unreadable photos get a 0 x 0 placeholder."""
    if path.stat().st_size == 0:
        return PhotoMeta(str(path), 0, 0), "empty file (0 bytes)"
    try:
        meta = read_photo_meta(path)
    except FileFormatError:
        return PhotoMeta(str(path), 0, 0), "not a readable image"
    return meta, decode_problem(path)


def has_exif(meta: PhotoMeta) -> bool:
    """True when the photo carries any EXIF a frame is placed with (GPS, camera, time)."""
    return meta.has_gps or any(v is not None for v in (meta.focal_mm, meta.make, meta.model, meta.time))


MAX_TILT = 30.0  # degrees off nadir: the pose adjustment models tilted frames (kites, poles, banking wings,
# 10-20 deg); beyond this the far edge nears the horizon and the planar ground model no longer holds


def off_nadir_deg(meta: PhotoMeta) -> Optional[float]:
    """Angle (deg) of the optical axis from nadir by the XMP gimbal pitch (-90 = nadir) and roll,
    None without XMP attitude."""
    if meta.gimbal_pitch is None:
        return None
    pitch, roll = math.radians(meta.gimbal_pitch + 90.0), math.radians(meta.gimbal_roll or 0.0)
    return math.degrees(math.acos(max(-1.0, min(1.0, math.cos(pitch) * math.cos(roll)))))


def frame_reason(meta: PhotoMeta, main_size: Tuple[int, int], survey_has_gps: bool, max_tilt_deg: float) -> str:
    """Why a readable photo is left out of the survey ('' when it is used)."""
    if (meta.width, meta.height) != main_size:
        return f"image size {meta.width}x{meta.height} differs from the survey's {main_size[0]}x{main_size[1]}"
    if survey_has_gps and not has_exif(meta):
        return "no EXIF (GPS position, camera), unlike the other photos"
    tilt = off_nadir_deg(meta)
    if tilt is not None and tilt > max_tilt_deg:
        return (f"oblique: {tilt:.1f} deg off nadir (gimbal pitch {meta.gimbal_pitch:.1f}, roll "
                f"{meta.gimbal_roll or 0.0:.1f}), beyond the {max_tilt_deg:g} deg limit")
    return ""


def require_usable(folder: str | Path, frames: Sequence[Frame]) -> None:
    """InputError, before any feature is computed, when fewer than MIN_PHOTOS frames can be used."""
    usable = sum(f.usable for f in frames)
    if usable >= MIN_PHOTOS:
        return
    skipped = "; ".join(f"{f.name}: {f.skip_reason}" for f in frames if not f.usable)
    raise InputError(f"{folder}: {usable} usable photo(s) of {len(frames)}, a mosaic needs at least {MIN_PHOTOS} "
                     f"(for a single photo use uavmosaic:image_footprints)" + (f"; skipped: {skipped}" if skipped else ""))


def load_survey(folder: str | Path, max_tilt_deg: float = MAX_TILT, height: Optional[float] = None,
                crs: Optional[CRS] = None, paths: Optional[Sequence[str]] = None) -> Survey:
    """Read every photo's metadata; flag unreadable, truncated, size-mismatched, EXIF-less or non-nadir
    frames with a reason (logged, and carried into the footprints layer and the report). InputError
    when fewer than two usable photos remain."""
    photos = [Path(p) for p in paths] if paths else list_photos(folder)
    read = [read_frame_meta(p) for p in photos]
    order = capture_order([m if m.width else None for m, _ in read])
    if order != sorted(order):
        log.info("photos taken in another order than their names: the sequence follows their EXIF time")
        photos, read = [photos[k] for k in order], [read[k] for k in order]
    readable = [m for m, problem in read if not problem]
    sizes = {(m.width, m.height) for m in readable}
    main_size = max(sizes, key=lambda s: sum((m.width, m.height) == s for m in readable)) if sizes else (0, 0)
    with_gps = [m for m in readable if m.has_gps and (m.width, m.height) == main_size]
    if with_gps:
        lon = float(np.median([m.lon for m in with_gps]))
        lat = float(np.median([m.lat for m in with_gps]))
        crs = crs or utm_crs(lon, lat)
        ox, oy = from_lonlat(crs, lon, lat)
        origin = np.array([float(ox), float(oy)])
    else:
        crs, origin = None, np.zeros(2)
        log.warning("no photo carries GPS: the mosaic will be in pixel space (no CRS)")
    frames = []
    for i, (p, (m, problem)) in enumerate(zip(photos, read)):
        reason = problem or frame_reason(m, main_size, bool(with_gps), max_tilt_deg)
        xy = None
        if crs is not None and m.has_gps:
            x, y = from_lonlat(crs, m.lon, m.lat)
            xy = np.array([float(x), float(y)]) - origin
        h = height if height is not None else m.relative_alt
        if h is not None and h <= 0 and not reason:
            reason = f"height above ground {h:.1f} m is not positive"
        if reason:
            log.warning("%s skipped: %s", p.name, reason)
        frames.append(Frame(i, str(p), m, xy, h, reason))
    require_usable(folder, frames)
    return Survey(frames, crs, origin)
