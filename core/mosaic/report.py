"""The orthomosaic report (<mosaic>.json): typed, written by the pipeline and read by every consumer.

It records the output grid, the camera, the configuration, every frame (placed or skipped, with
its transforms and figures), the verified pairs, the solved ground heights and the GCP residuals.
Readers use `MosaicReport.load`; `photo_to_mosaic` / `gcps_to_mosaic` carry photo pixels into the
mosaic through it.
"""
from __future__ import annotations

import json
import logging
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple

import numpy as np

from ..camera.model import Camera
from ..errors import FileFormatError, InputError, UavMosaicError
from ..fileio import atomic_path
from ..io.gcp import GcpObservation, GcpSet
from . import placement
from .composite import OutputGrid, PlacedFrame
from .config import MosaicConfig
from .frames import Survey
from .matching import PairMatch
from .terrain import HeightField

log = logging.getLogger(__name__)

FORMAT = "uavmosaic-report"
VERSION = 1


def _matrix(value) -> Optional[np.ndarray]:
    return None if value is None else np.asarray(value, float).reshape(3, 3)


def _list(value: Optional[np.ndarray]):
    return None if value is None else value.tolist()


@dataclass(frozen=True)
class FrameRecord:
    """One photo of the run: whether and why (not) placed, its undistorted-pixel -> mosaic-pixel
    and -> ground transforms, its pose over the height field (terrain runs), and its figures."""

    file: str
    path: str = ""
    placed: bool = False
    reason: str = ""
    segment: int = -1
    to_mosaic: Optional[np.ndarray] = None
    to_ground: Optional[np.ndarray] = None
    pose: Optional[np.ndarray] = None
    inliers: int = 0
    confidence: float = 0.0
    residual_px: Optional[float] = None
    gain: float = 1.0
    yaw_recorded: Optional[float] = None
    yaw_solved: Optional[float] = None
    yaw_overruled: bool = False
    height_m: Optional[float] = None
    gps: Optional[List[float]] = None

    def to_dict(self) -> Dict[str, Any]:
        return {"file": self.file, "path": self.path, "placed": self.placed, "reason": self.reason,
                "segment": self.segment, "to_mosaic": _list(self.to_mosaic), "to_ground": _list(self.to_ground),
                "pose": _list(self.pose), "inliers": self.inliers, "confidence": self.confidence,
                "residual_px": self.residual_px, "gain": self.gain, "yaw_recorded": self.yaw_recorded,
                "yaw_solved": self.yaw_solved, "yaw_overruled": self.yaw_overruled, "height_m": self.height_m,
                "gps": self.gps}

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> "FrameRecord":
        pose = d.get("pose")
        return cls(str(d["file"]), d.get("path", ""), bool(d.get("placed", False)), d.get("reason", ""),
                   int(d.get("segment", -1)), _matrix(d.get("to_mosaic")), _matrix(d.get("to_ground")),
                   None if pose is None else np.asarray(pose, float), d.get("inliers", 0), d.get("confidence", 0.0),
                   d.get("residual_px"), d.get("gain", 1.0), d.get("yaw_recorded"), d.get("yaw_solved"),
                   bool(d.get("yaw_overruled", False)), d.get("height_m"),
                   None if d.get("gps") is None else list(d["gps"]))


@dataclass
class MosaicReport:
    """Everything a run recorded: output grid (CRS, affine `transform` of the mosaic pixels, size,
    GSD), camera, configuration, frames, pairs, ground heights by segment, timings and GCP rows."""

    crs: Optional[str]
    transform: Tuple[float, ...]
    width: int
    height: int
    camera: Camera
    frames: List[FrameRecord]
    gsd: Optional[float] = None
    config: Dict[str, Any] = field(default_factory=dict)
    pairs: List[Dict[str, Any]] = field(default_factory=list)
    heights: Dict[str, HeightField] = field(default_factory=dict)
    timings: Dict[str, float] = field(default_factory=dict)
    gcps: List[Dict[str, Any]] = field(default_factory=list)
    calibration: Optional[Dict[str, Any]] = None  # what self-calibration did (None: not attempted)
    format: str = FORMAT
    version: int = VERSION

    def to_dict(self) -> Dict[str, Any]:
        """The JSON document (keys and order as users and tests read them)."""
        return {
            "format": self.format, "version": self.version, "crs": self.crs, "transform": list(self.transform),
            "width": self.width, "height": self.height, "gsd": self.gsd, "camera": self.camera.to_dict(),
            "config": self.config, "frames": [f.to_dict() for f in self.frames], "pairs": self.pairs,
            "heights": {k: v.to_dict() for k, v in self.heights.items()}, "timings_s": self.timings,
            "gcps": self.gcps, "calibration": self.calibration,
        }

    @classmethod
    def from_dict(cls, d: Mapping[str, Any], origin: str = "orthomosaic report") -> "MosaicReport":
        """A report from its JSON document; FileFormatError naming `origin` when it is not one."""
        if not isinstance(d, Mapping) or d.get("format") != FORMAT:
            raise FileFormatError(f"{origin}: not a {FORMAT} file")
        if d.get("version") != VERSION:
            raise FileFormatError(f"{origin}: {FORMAT} version {d.get('version')!r} is not supported "
                                  f"(this UAV Mosaic reads version {VERSION})")
        try:
            return cls(d.get("crs"), tuple(float(v) for v in d["transform"][:6]), int(d["width"]), int(d["height"]),
                       Camera.from_dict(d["camera"], origin=f"{origin} camera"),
                       [FrameRecord.from_dict(f) for f in d["frames"]], d.get("gsd"), dict(d.get("config") or {}),
                       list(d.get("pairs") or []),
                       {str(k): HeightField.from_dict(v) for k, v in (d.get("heights") or {}).items()},
                       dict(d.get("timings_s") or {}), list(d.get("gcps") or []), d.get("calibration"))
        except UavMosaicError:
            raise
        except (KeyError, TypeError, ValueError, IndexError) as exc:
            raise FileFormatError(f"{origin}: malformed {FORMAT} ({type(exc).__name__}: {exc})") from None

    @classmethod
    def load(cls, path: str | Path) -> "MosaicReport":
        """Read a report file (FileFormatError naming it when unreadable or not a report)."""
        path = Path(path)
        try:
            doc = json.loads(path.read_text(encoding="utf-8-sig"))
        except (OSError, json.JSONDecodeError) as exc:
            raise FileFormatError(f"{path}: cannot read the orthomosaic report ({exc})") from None
        return cls.from_dict(doc, str(path))

    def write(self, path: str | Path, extra: Optional[dict] = None) -> None:
        """The report as JSON, with `extra` top-level sections beside it (e.g. the live run's)."""
        with atomic_path(Path(path)) as tmp:
            tmp.write_text(json.dumps({**self.to_dict(), **(extra or {})}, indent=1), encoding="utf-8")

    @property
    def placed(self) -> List[FrameRecord]:
        """The frames placed in the mosaic, in flight order."""
        return [f for f in self.frames if f.placed]

    def frame(self, file: str) -> FrameRecord:
        """The placed frame of photo `file` (matched by file name); InputError when absent or skipped."""
        name = Path(file).name
        for frame in self.frames:
            if Path(frame.file).name.lower() == name.lower():
                if not frame.placed or frame.to_mosaic is None:
                    raise InputError(f"photo {name} was not placed in the mosaic ({frame.reason or 'no reason given'})")
                return frame
        raise InputError(f"photo {name} is not in the orthomosaic report")

    def surface(self, frame: FrameRecord) -> Optional[placement.SurfaceProjection]:
        """The terrain mapping of one placed frame, or None when it was placed over the plane."""
        hf = self.heights.get(str(frame.segment))
        if frame.pose is None or not len(frame.pose) or hf is None:
            return None
        c = self.camera
        return placement.SurfaceProjection(frame.pose, hf, c.fx, c.fy, c.cx, c.cy)

    def pixel_to_ground(self, pix: np.ndarray) -> np.ndarray:
        """Ground (x, y) of mosaic pixels (N, 2), pixel-centre convention."""
        a = self.transform
        return np.c_[a[0] * (pix[:, 0] + 0.5) + a[2], a[4] * (pix[:, 1] + 0.5) + a[5]]

    def photo_to_mosaic(self, file: str, uv) -> np.ndarray:
        """Carry distorted pixel observations (N, 2) of photo `file` into mosaic pixels: undistort
        with the report's camera, then follow the frame's rays to the solved ground surface when
        terrain was modelled, else apply its `to_mosaic` homography (pixel-centre convention).
        InputError when the photo is not in the report or was not placed."""
        frame = self.frame(file)
        und = self.camera.undistort_pixels(np.asarray(uv, float).reshape(-1, 2))
        surface = self.surface(frame)
        if surface is not None:
            a = self.transform
            xy = surface.ground(und)
            return np.c_[(xy[:, 0] - a[2]) / a[0] - 0.5, (xy[:, 1] - a[5]) / a[4] - 0.5]
        p = np.c_[und, np.ones(len(und))] @ frame.to_mosaic.T
        return p[:, :2] / p[:, 2:3]


def gcps_to_mosaic(gcps: GcpSet, report: MosaicReport) -> GcpSet:
    """Photo observations -> one observation per GCP in mosaic pixels (mean over its photos).

    Observations already in raster pixels (no image) pass through. Observations in photos the
    mosaic did not place are dropped with a warning; flagged ones stay, flagged, one per photo.
    """
    groups: Dict[str, List[Tuple[GcpObservation, np.ndarray]]] = {}
    passthrough: List[GcpObservation] = []
    for o in gcps.observations:
        if not o.image:
            passthrough.append(o)
            continue
        try:
            xy = report.photo_to_mosaic(o.image, [[o.pixel_x, o.pixel_y]])[0]
        except InputError as exc:
            log.warning("GCP %s: %s; observation dropped", o.name, exc)
            continue
        if o.usable:
            groups.setdefault(o.name, []).append((o, xy))
        else:  # stays in the layer, flagged, at its mosaic position
            passthrough.append(replace(o, pixel_x=float(xy[0]), pixel_y=float(xy[1]), image="",
                                       flag=f"{o.flag or 'disabled'} (in {o.image})"))
    out = list(passthrough)
    for name, items in groups.items():
        xy = np.array([p for _, p in items])
        mean = xy.mean(axis=0)
        spread = float(np.max(np.hypot(*(xy - mean).T))) if len(xy) > 1 else 0.0
        first = items[0][0]
        if spread > 3.0:
            log.warning("GCP %s: its %d photo observations disagree by up to %.1f mosaic pixels",
                        name, len(xy), spread)
        out.append(replace(first, pixel_x=float(mean[0]), pixel_y=float(mean[1]), image=""))
    if not out:
        raise InputError("no GCP observation falls in a photo placed in the mosaic")
    return gcps.with_observations(out)


def _pair_figures(pairs: Sequence[PairMatch]) -> Tuple[Dict[int, int], Dict[int, float], Dict[int, List[float]]]:
    """Per frame: total inliers, best pair confidence, and pair residuals."""
    inl: Dict[int, int] = {}
    conf: Dict[int, float] = {}
    res: Dict[int, List[float]] = {}
    for p in pairs:
        for k in (p.i, p.j):
            inl[k] = inl.get(k, 0) + p.inliers
            conf[k] = max(conf.get(k, 0.0), p.confidence)
            res.setdefault(k, []).append(p.residual_px)
    return inl, conf, res


def run_report(cfg: MosaicConfig, survey: Survey, cam: Camera, pairs: Sequence[PairMatch], Wg: Dict[int, np.ndarray],
               seg: np.ndarray, reasons: Dict[int, str], placed: Sequence[PlacedFrame], grid: OutputGrid,
               gains: np.ndarray, timings: Dict[str, float],
               gcp_rows: List[Dict[str, Any]], calibration: Optional[Dict[str, Any]] = None) -> MosaicReport:
    """The report of a finished run: `placed` (PlacedFrame) on the output `grid`, ground
    transforms `Wg` in the survey CRS, segment labels `seg`, skip `reasons`, gains and timings."""
    frames = survey.frames
    to_mosaic = {p.index: p.to_mosaic for p in placed}
    surface = {p.index: p.surface for p in placed if p.surface is not None}
    heights: Dict[str, HeightField] = {}
    for k, sp in surface.items():
        heights.setdefault(str(seg[k]), sp.heights)
    inl, conf, res = _pair_figures(pairs)
    rows = []
    for f in frames:
        k = f.index
        yaw_solved = placement.local_scale_heading(Wg[k], cam.cx, cam.cy)[1] if k in Wg else None
        yaw_meta = f.meta.yaw
        overruled = (yaw_solved is not None and yaw_meta is not None and
                     abs((yaw_solved - yaw_meta + 180) % 360 - 180) > 20)
        if overruled:
            log.info("%s: recorded yaw %.0f deg overruled by image matching (%.0f deg)", f.name, yaw_meta, yaw_solved)
        rows.append(FrameRecord(
            f.name, f.path, k in to_mosaic, reasons.get(k, ""), int(seg[k]) if len(seg) else -1,
            to_mosaic.get(k), Wg.get(k), surface[k].pose if k in surface else None,
            inl.get(k, 0), conf.get(k, 0.0), float(np.mean(res[k])) if k in res else None, float(gains[k]),
            yaw_meta, yaw_solved, bool(overruled), f.height,
            None if f.xy is None else (f.xy + survey.origin).tolist()))
    pair_rows = [{"i": p.i, "j": p.j, "files": [frames[p.i].name, frames[p.j].name], "matches": p.matches,
                  "inliers": p.inliers, "confidence": p.confidence, "removed_by_disparity": p.removed_by_disparity,
                  "off_plane": p.off_plane, "residual_px": p.residual_px} for p in pairs]
    return MosaicReport(survey.crs.to_string() if survey.crs is not None else None, tuple(list(grid.affine)[:6]),
                        grid.cols, grid.rows, cam, rows, grid.gsd, asdict(cfg), pair_rows, heights, timings, gcp_rows,
                        calibration)
