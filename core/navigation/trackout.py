"""What a tracking run writes: the per-frame 'frames' layer, the 'track' lines and the error statistics JSON.

The errors are measured against a truth file (simulator poses.json or CSV name,lat,lon), else each frame's EXIF
GPS where present (core.navigation.tracking composes the run; this module only records it).
"""
from __future__ import annotations

import json
import logging
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Dict, List, Optional, Tuple

import numpy as np

from ..fileio import atomic_path
from ..geo import crs_string, from_lonlat, to_lonlat
from .flightlog import read_truth
from .refmap import Fix

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class ErrorStats:
    """Error of one track against the truth, in paper 003 Table 2 form."""

    accumulated: float
    rmse: float
    mean: float
    std: float
    max: float
    mean_pct: float  # mean error as % of the distance flown
    final: float


@dataclass(frozen=True)
class TrackResult:
    output: str
    frames_layer: str
    track_layer: str
    stats_json: str
    crs: str
    frames: int
    fixes: int
    distance_m: float
    seconds: float
    stats: Dict[str, ErrorStats]  # 'vo_only', 'filtered', 'smoothed' (when a truth is known)
    cache_file: Optional[str] = None
    prepare_seconds: float = 0.0  # reading inputs and building/loading the reference keypoints
    cpu_seconds: float = 0.0  # processor time of the tracking loop (all threads of the process)

    @property
    def rate_fps(self) -> float:
        """Frames per second of the tracking loop (preparation excluded)."""
        return self.frames / max(self.seconds, 1e-9)

    @property
    def cpu_rate_fps(self) -> float:
        """Frames per processor second of the loop: the rate on one free core when OpenCV runs one thread."""
        return self.frames / max(self.cpu_seconds, 1e-9)


def error_stats(est: np.ndarray, truth: np.ndarray, distance: float) -> Optional[ErrorStats]:
    """Errors (m) of positions against the truth where the truth is known."""
    ok = np.isfinite(truth).all(axis=1)
    if not ok.any():
        return None
    e = np.hypot(*(est[ok] - truth[ok]).T)
    return ErrorStats(float(e.sum()), float(np.sqrt((e ** 2).mean())), float(e.mean()), float(e.std()),
                      float(e.max()), float(100.0 * e.mean() / distance) if distance > 0 else float("nan"),
                      float(e[-1]))


@dataclass
class FrameRow:
    """What the loop records for one frame."""

    x: float
    y: float
    yaw: float
    cov: np.ndarray  # filtered position covariance (2, 2), m^2
    height: float
    vo_x: float
    vo_y: float
    vo_inliers: int
    fix: Optional[Fix] = None
    fix_used: bool = False
    alt_bias: float = 0.0


def write_outputs(output: str, truth_file: Optional[str], crs, photos, metas, rows: List[FrameRow],
                  smoothing: Tuple[np.ndarray, np.ndarray], timing: tuple, cache_file: Optional[str],
                  with_reference: bool) -> TrackResult:
    """The 'frames' and 'track' layers and the statistics JSON, with the errors against the truth."""
    prepare_seconds, seconds, cpu_seconds = timing
    smooth = smoothing[0]
    est = np.array([[r.x, r.y] for r in rows])
    vo = np.array([[r.vo_x, r.vo_y] for r in rows])
    truth = truth_positions(truth_file, photos, metas, crs)
    known = np.isfinite(truth).all(axis=1)
    path = truth[known] if known.sum() >= 2 else est
    distance = float(np.hypot(*np.diff(path, axis=0).T).sum()) if len(path) > 1 else 0.0
    stats = {k: s for k, s in (("vo_only", error_stats(vo, truth, distance)),
                               ("filtered", error_stats(est, truth, distance)),
                               ("smoothed", error_stats(smooth, truth, distance))) if s is not None}
    frames = _frames_layer(crs, [p.name for p in photos], rows, est, vo, smoothing, truth)
    track = _track_layer(crs, est, smooth, vo, stats)
    out = Path(output)
    with atomic_path(out) as tmp:
        frames.to_file(tmp, layer="frames", driver="GPKG")
        track.to_file(tmp, layer="track", driver="GPKG")
    fixes = sum(r.fix_used for r in rows)
    stats_path = out.with_name(out.stem + "_stats.json")
    doc = {"frames": len(rows), "fixes": fixes, "distance_m": distance, "seconds": seconds,
           "cpu_seconds": cpu_seconds, "prepare_seconds": prepare_seconds, "crs": crs_string(crs),
           "stats": {k: asdict(v) for k, v in stats.items()}}
    with atomic_path(stats_path) as tmp:
        tmp.write_text(json.dumps(doc, indent=1), encoding="utf-8")
    for kind, s in stats.items():
        log.info("%-9s mean %.2f m, RMSE %.2f m, max %.2f m, %.2f%% of %.0f m flown", kind, s.mean, s.rmse,
                 s.max, s.mean_pct, distance)
    log.info("%d frames in %.1f s (%.1f frames/s; %.1f s of preparation), %d reference fixes used", len(rows),
             seconds, len(rows) / max(seconds, 1e-9), prepare_seconds, fixes)
    if with_reference and fixes == 0:
        log.warning("no reference fix was accepted: check that the reference covers the flight")
    return TrackResult(str(out), f"{out}|layername=frames", f"{out}|layername=track", str(stats_path),
                       crs_string(crs), len(rows), fixes, distance, seconds, stats,
                       cache_file, prepare_seconds, cpu_seconds)


def _frames_layer(crs, names: List[str], rows: List[FrameRow], est: np.ndarray, vo: np.ndarray,
                  smoothing: Tuple[np.ndarray, np.ndarray], truth: np.ndarray):
    """Point layer (WGS 84) of the per-frame estimates, fixes and errors.

    The uncertainty is written in full: sigma_m is the one-sigma of the ellipse's major axis, and
    cov_xx, cov_xy, cov_yy (m^2, working CRS east/north) the filtered covariance whose 95 % ellipse
    is d^T C^-1 d <= 5.99; smooth_cov_* are the smoothed track's. Both include the error the fixes share
    (the reference layer's own georeferencing, reference_sigma_m), which no number of fixes averages out.
    """
    import geopandas as gpd
    from shapely.geometry import Point

    known = np.isfinite(truth).all(axis=1)
    lon, lat = to_lonlat(crs, est[:, 0], est[:, 1])
    smooth, smooth_cov = smoothing
    err = np.hypot(*(est - truth).T)
    records = []
    for i, r in enumerate(rows):
        cov = r.cov
        records.append({
            "frame": i + 1, "name": names[i], "lat": float(lat[i]), "lon": float(lon[i]), "x": r.x, "y": r.y,
            "heading": r.yaw % 360.0, "sigma_m": float(np.sqrt(np.linalg.eigvalsh(cov).max())), "height_m": r.height,
            "alt_bias_m": r.alt_bias,
            "vo_inliers": r.vo_inliers,
            "fix_used": int(r.fix_used), "fix_method": r.fix.method if r.fix else "",
            "fix_inliers": r.fix.inliers if r.fix else 0,
            "fix_x": r.fix.x if r.fix else None, "fix_y": r.fix.y if r.fix else None,
            "fix_cast_x": r.fix.apparent[0] if r.fix and r.fix.apparent else None,
            "fix_cast_y": r.fix.apparent[1] if r.fix and r.fix.apparent else None,
            "cov_xx": float(cov[0, 0]), "cov_xy": float(cov[0, 1]), "cov_yy": float(cov[1, 1]),
            "smooth_x": float(smooth[i, 0]), "smooth_y": float(smooth[i, 1]),
            "smooth_cov_xx": float(smooth_cov[i, 0, 0]), "smooth_cov_xy": float(smooth_cov[i, 0, 1]),
            "smooth_cov_yy": float(smooth_cov[i, 1, 1]),
            "vo_x": r.vo_x, "vo_y": r.vo_y,
            "true_x": float(truth[i, 0]) if known[i] else None, "true_y": float(truth[i, 1]) if known[i] else None,
            "error_m": float(err[i]) if known[i] else None,
            "smooth_error_m": float(np.hypot(*(smooth[i] - truth[i]))) if known[i] else None,
            "vo_error_m": float(np.hypot(*(vo[i] - truth[i]))) if known[i] else None,
        })
    return gpd.GeoDataFrame(records, geometry=[Point(a, b) for a, b in zip(lon, lat)], crs="EPSG:4326")


def _track_layer(crs, est: np.ndarray, smooth: np.ndarray, vo: np.ndarray, stats: Dict[str, ErrorStats]):
    """Line layer (WGS 84) of the filtered, smoothed and VO-only tracks with their error statistics."""
    import geopandas as gpd
    from shapely.geometry import LineString

    lines = []
    for kind, xy in (("filtered", est), ("smoothed", smooth), ("vo_only", vo)):
        lo, la = to_lonlat(crs, xy[:, 0], xy[:, 1])
        s = stats.get(kind)
        lines.append(({"kind": kind, "frames": len(xy), "mean_error_m": s.mean if s else None,
                       "rmse_m": s.rmse if s else None, "max_error_m": s.max if s else None,
                       "mean_error_pct": s.mean_pct if s else None}, LineString(list(zip(lo, la)))))
    return gpd.GeoDataFrame([a for a, _ in lines], geometry=[g for _, g in lines], crs="EPSG:4326")


def truth_positions(truth_file: Optional[str], photos, metas, crs) -> np.ndarray:
    """Truth file positions, else EXIF GPS of each frame, else NaN."""
    names = [p.name for p in photos]
    if truth_file:
        return read_truth(truth_file, names, crs)
    out = np.full((len(photos), 2), np.nan)
    for i, m in enumerate(metas):
        if m.has_gps:
            out[i] = [float(v) for v in from_lonlat(crs, m.lon, m.lat)]
    return out
