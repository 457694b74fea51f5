"""Flying the survey: flight plan, true and reported poses, rendered photos with tags, truth/ outputs."""
from __future__ import annotations

import datetime as _dt
import math
import os
import shutil
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import List, Optional

import numpy as np

from ..camera.model import Camera, rotation_nadir
from ..errors import InputError
from ..geo import crs_string, to_lonlat
from ..io.metadata import PhotoTags, write_jpeg
from ..progress import Monitor, as_monitor
from .config import SimulationConfig, make_camera
from .landscape import build_scene
from .render import photometry, render_frame
from .truth import FramePose, target_observations, write_truth


@dataclass(frozen=True)
class SimulationResult:
    out_dir: str
    images_dir: str
    poses_json: str
    camera_json: str
    orthophoto: str
    dsm: str
    checkpoints: str
    buildings: str
    gcp_list: str
    frames: int
    crs: str
    frame_gsd: float

    def to_dict(self) -> dict:
        return asdict(self)


def _ar1(rng: np.random.Generator, n: int, sigma: float, rho: float = 0.9, dims: int = 2) -> np.ndarray:
    """Stationary AR(1) random walk with standard deviation `sigma`."""
    out = np.zeros((n, dims))
    if sigma <= 0 or n == 0:
        return out
    step = sigma * math.sqrt(1.0 - rho * rho)
    out[0] = rng.normal(0.0, sigma, dims)
    for i in range(1, n):
        out[i] = rho * out[i - 1] + rng.normal(0.0, step, dims)
    return out


def plan_lawnmower(cfg: SimulationConfig, cam: Camera, rng: np.random.Generator):
    """Planned camera centres (local x, y), headings and line index of a lawnmower survey."""
    if cfg.lines < 1 or cfg.frames_per_line < 1:
        raise InputError("a flight needs at least one line and one frame per line")
    if not (0.0 <= cfg.forward_overlap < 0.98 and 0.0 <= cfg.sidelap < 0.98):
        raise InputError("overlaps must be in [0, 0.98)")
    if cfg.altitude <= 0:
        raise InputError(f"flying altitude must be positive, got {cfg.altitude}")
    gsd = cfg.altitude / cam.fx
    along = cam.height * gsd * (1.0 - cfg.forward_overlap)
    across = cam.width * gsd * (1.0 - cfg.sidelap)
    h = math.radians(cfg.heading_deg)
    fwd, right = np.array([math.sin(h), math.cos(h)]), np.array([math.cos(h), -math.sin(h)])
    wobble = _ar1(rng, cfg.lines * cfg.frames_per_line, cfg.wobble_m, rho=0.8)
    xy, yaw, line = [], [], []
    for li in range(cfg.lines):
        offs = (li - (cfg.lines - 1) / 2.0) * across
        for k in range(cfg.frames_per_line):
            kk = k if li % 2 == 0 else cfg.frames_per_line - 1 - k
            s = (kk - (cfg.frames_per_line - 1) / 2.0) * along
            xy.append(fwd * s + right * offs)
            yaw.append((cfg.heading_deg + (0.0 if li % 2 == 0 else 180.0)) % 360.0)
            line.append(li)
    xy = np.array(xy) + wobble
    return xy, np.array(yaw), np.array(line), gsd


def plan_waypoints(cfg: SimulationConfig, cam: Camera, rng: np.random.Generator):
    """Camera centres along an arbitrary polyline of waypoints, heading along the path; line = segment."""
    pts = np.asarray(cfg.waypoints, dtype=float)
    if pts.ndim != 2 or pts.shape[1] != 2 or len(pts) < 2:
        raise InputError(f"waypoints must be at least two (x, y) pairs, got {cfg.waypoints!r}")
    if cfg.altitude <= 0:
        raise InputError(f"flying altitude must be positive, got {cfg.altitude}")
    gsd = cfg.altitude / cam.fx
    spacing = cfg.frame_spacing_m or cam.height * gsd * (1.0 - cfg.forward_overlap)
    if not spacing > 0:
        raise InputError(f"frame spacing must be positive, got {spacing}")
    seg = np.diff(pts, axis=0)
    seg_len = np.hypot(seg[:, 0], seg[:, 1])
    if not (seg_len > 0).all():
        raise InputError("consecutive waypoints must differ")
    cum = np.concatenate([[0.0], np.cumsum(seg_len)])
    s = np.arange(0.0, cum[-1] + 1e-9, spacing)
    k = np.clip(np.searchsorted(cum, s, side="right") - 1, 0, len(seg) - 1)
    xy = pts[k] + seg[k] * ((s - cum[k]) / seg_len[k])[:, None]
    yaw = np.degrees(np.arctan2(seg[k, 0], seg[k, 1])) % 360.0
    return xy + _ar1(rng, len(xy), cfg.wobble_m, rho=0.8), yaw, k, gsd


def _poses(cfg, cam, scene, plan_xy, yaw, line, origin, rng) -> List[FramePose]:
    n = len(plan_xy)
    xy = plan_xy + origin
    takeoff = float(scene.terrain_at(xy[:1, 0], xy[:1, 1])[0])
    z = takeoff + cfg.altitude
    yaw_true = yaw + rng.normal(0.0, cfg.yaw_jitter_deg, n)
    tilt = rng.normal(0.0, cfg.tilt_jitter_deg, (n, 2)) + np.asarray(cfg.tilt_offset_deg, float)
    bias_dir = rng.uniform(0, 2 * math.pi)
    gps_err = _ar1(rng, n, cfg.gps_sigma_m) + cfg.gps_bias_m * np.array([math.cos(bias_dir), math.sin(bias_dir)])
    alt_err = _ar1(rng, n, cfg.alt_sigma_m, dims=1)[:, 0]
    t0 = _dt.datetime(2026, 6, 1, 10, 0, 0)
    poses = []
    for i in range(n):
        R = rotation_nadir(float(yaw_true[i]), float(tilt[i, 0]), float(tilt[i, 1]))
        gps = (float(xy[i, 0] + gps_err[i, 0]), float(xy[i, 1] + gps_err[i, 1]), float(z + alt_err[i]))
        poses.append(FramePose(i, f"frame_{i + 1:04d}.jpg", (float(xy[i, 0]), float(xy[i, 1]), z),
                               float(yaw_true[i] % 360.0), float(tilt[i, 0]), float(tilt[i, 1]),
                               tuple(map(tuple, R.tolist())), gps, float(cfg.altitude + alt_err[i]),
                               int(line[i]), (t0 + _dt.timedelta(seconds=i * cfg.frame_interval_s)).isoformat()))
    return poses, takeoff


def _photo_tags(cfg, cam, pose: FramePose, crs, rng, meta_rng) -> PhotoTags:
    """EXIF/XMP of one photo: GPS, focal length and gimbal attitude with the errors a user's camera has."""
    lon, lat = to_lonlat(crs, pose.gps_centre[0], pose.gps_centre[1])
    sensor_w = cfg.sensor_width_mm
    focal_mm = cam.fx * sensor_w / cam.width * (1.0 + cfg.exif_focal_error)
    sensor_h = sensor_w * cam.height / cam.width
    f35 = focal_mm * math.hypot(36.0, 24.0) / math.hypot(sensor_w, sensor_h)
    yaw_rep = (pose.yaw + rng.normal(0.0, 0.5) + 180.0) % 360.0 - 180.0
    pitch = roll = None
    if cfg.xmp_attitude:
        pitch, roll = (np.array([pose.pitch_offset, pose.roll]) + meta_rng.normal(0.0, cfg.attitude_sigma_deg, 2))
        pitch, roll = float(pitch) - 90.0, float(roll)
    # the sensor database knows "SimCam" at its default 6.17 mm; another sensor is told by the focal plane
    other_sensor = abs(sensor_w - SimulationConfig.sensor_width_mm) > 1e-6
    return PhotoTags(lat=float(lat), lon=float(lon), abs_alt=pose.gps_centre[2], rel_alt=pose.rel_alt,
                     focal_mm=focal_mm, focal_35mm=int(round(f35)),
                     time=_dt.datetime.fromisoformat(pose.time),
                     gimbal_pitch=pitch, gimbal_yaw=yaw_rep, gimbal_roll=roll, flight_yaw=yaw_rep,
                     model="SimCam DSLR" if other_sensor else "SimCam",
                     focal_plane_px_per_mm=cam.width / sensor_w if other_sensor else None)


def _clicks(observations, cfg, rng):
    """Each observation with the pixel error of a user's click (`gcp_click_sigma_px`)."""
    noise = rng.normal(0.0, cfg.gcp_click_sigma_px, (len(observations), 2)) if observations else np.zeros((0, 2))
    return zip(observations, noise)


def run_simulation(config: SimulationConfig, out_dir, monitor: Optional[Monitor] = None) -> SimulationResult:
    """Simulate the survey; write images/, truth/ into `out_dir` atomically (all or nothing)."""
    mon = as_monitor(monitor)
    cfg = config
    out_dir = Path(out_dir)
    rng = np.random.default_rng(cfg.seed)
    meta_rng = np.random.default_rng([cfg.seed, 2])  # metadata and click errors: their own stream
    cam = make_camera(cfg)
    plan_xy, yaw, line, gsd = (plan_waypoints if cfg.waypoints else plan_lawnmower)(cfg, cam, rng)
    scene, origin = build_scene(cfg, cam, plan_xy, rng, gsd)
    if max(scene.texture.shape[:2]) >= 32000:
        raise InputError(f"scene texture of {scene.texture.shape[1]}x{scene.texture.shape[0]} px is too "
                         "large; use fewer frames, a coarser texture_gsd_factor or a smaller area")
    mon.step(0.1)
    poses, takeoff = _poses(cfg, cam, scene, plan_xy, yaw, line, origin, rng)
    out_dir.mkdir(parents=True, exist_ok=True)
    work = Path(str(out_dir) + f".partial-{os.getpid()}")
    if work.exists():
        shutil.rmtree(work)
    try:
        images, truth = work / "images", work / "truth"
        images.mkdir(parents=True)
        truth.mkdir()
        rays = cam.pixel_rays()
        observations = []
        for i, pose in enumerate(poses):
            R, C = np.array(pose.rotation), np.array(pose.centre)
            rgb, t, kind = render_frame(scene, cam, rays, R, C)
            tags = _photo_tags(cfg, cam, pose, scene.crs, rng, meta_rng)
            write_jpeg(images / pose.name, photometry(rgb, cam, cfg, rng), tags, quality=cfg.jpeg_quality)
            observations += [(k, name, u + du, v + dv) for (k, name, u, v), (du, dv) in
                             _clicks(target_observations(scene, cam, pose, R, C, t, kind), cfg, meta_rng)]
            mon.step(0.1 + 0.8 * (i + 1) / len(poses))
        write_truth(cfg, cam, scene, poses, origin, takeoff, gsd, truth, observations)
        mon.step(0.98)
        for sub in ("images", "truth"):
            if (out_dir / sub).exists():
                shutil.rmtree(out_dir / sub)
            os.replace(work / sub, out_dir / sub)
    finally:
        if work.exists():
            shutil.rmtree(work)
    mon.step(1.0)
    t = out_dir / "truth"
    return SimulationResult(str(out_dir), str(out_dir / "images"), str(t / "poses.json"), str(t / "camera.json"),
                            str(t / "orthophoto.tif"), str(t / "dsm.tif"), str(t / "checkpoints.gpkg"),
                            str(t / "buildings.gpkg"), str(t / "gcp_list.txt"), len(poses),
                            crs_string(scene.crs), gsd)
