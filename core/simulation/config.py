"""What defines a simulated flight (camera, plan, scene, noise) and the camera it flies."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Optional

from ..camera.model import Camera
from ..errors import InputError


@dataclass(frozen=True)
class SimulationConfig:
    """Everything that defines a simulated flight; deterministic for a given seed."""

    seed: int = 1
    scene_raster: Optional[str] = None
    dem_raster: Optional[str] = None
    origin_lat: float = 50.8300
    origin_lon: float = -0.1400
    # camera
    width: int = 1600
    height: int = 1200
    hfov_deg: float = 73.7
    focal_mm: Optional[float] = None
    sensor_width_mm: float = 6.17
    principal_offset_px: tuple = (9.0, -6.0)
    k1: float = -0.06
    k2: float = 0.012
    k3: float = -0.001
    p1: float = 0.0004
    p2: float = -0.0003
    # flight
    altitude: float = 80.0
    lines: int = 3
    frames_per_line: int = 14
    forward_overlap: float = 0.75
    sidelap: float = 0.6
    heading_deg: float = 0.0
    yaw_jitter_deg: float = 2.0
    tilt_jitter_deg: float = 0.5
    tilt_offset_deg: tuple = (0.0, 0.0)  # systematic (pitch, roll) off nadir: kites, poles, banking wings
    wobble_m: float = 1.0
    frame_interval_s: float = 2.0
    waypoints: Optional[tuple] = None  # ((x, y), ...) metres from the scene centre; replaces the lawnmower
    frame_spacing_m: Optional[float] = None  # along-path frame spacing; default from forward_overlap
    # scene
    terrain_relief_m: float = 3.0
    buildings: int = 40
    building_max_height_m: float = 12.0
    water: bool = True
    texture_gsd_factor: float = 0.6
    # GPS and photometry
    gps_sigma_m: float = 1.5
    gps_bias_m: float = 1.0
    alt_sigma_m: float = 0.5
    exposure_jitter: float = 0.08
    vignetting: float = 0.3
    noise_sigma: float = 2.0
    jpeg_quality: int = 92
    gcp_targets: int = 12
    gcp_target_m: float = 2.0  # side of a painted checkerboard target (a kite survey lays ~0.5 m ones)
    # what a user's metadata and clicks really carry (drawn from their own stream: the scene and
    # photos of a seed do not change with them)
    attitude_sigma_deg: float = 1.0  # error of the XMP gimbal pitch/roll: the true tilt stays hidden
    xmp_attitude: bool = True  # False: no gimbal pitch/roll in the XMP at all
    exif_focal_error: float = 0.0  # relative error of the EXIF focal length (0.05: 5 % long)
    gcp_click_sigma_px: float = 0.7  # pixel noise of the GCP clicks in gcp_list.txt


def make_camera(cfg: SimulationConfig) -> Camera:
    """The simulated camera: pinhole from focal length or HFOV, offset principal point, Brown distortion."""
    if cfg.width < 32 or cfg.height < 32:
        raise InputError(f"frame size {cfg.width}x{cfg.height} is too small (min 32x32)")
    if cfg.focal_mm:
        base = Camera.from_focal_mm(cfg.width, cfg.height, cfg.focal_mm, cfg.sensor_width_mm)
    else:
        base = Camera.from_hfov(cfg.width, cfg.height, cfg.hfov_deg)
    dx, dy = cfg.principal_offset_px
    return Camera(base.width, base.height, base.fx, base.fy, base.cx + dx, base.cy + dy,
                  k1=cfg.k1, k2=cfg.k2, k3=cfg.k3, p1=cfg.p1, p2=cfg.p2, source="simulator")
