"""Placement of the survey's frames on the ground: GCP observations, per-segment chaining,
anchoring to GPS/GCPs, global refinement and the pose (and terrain) bundle adjustment."""
from __future__ import annotations

import logging
import math
from dataclasses import dataclass, field
from typing import Dict, List, Optional, Sequence, Tuple

import numpy as np
from pyproj import CRS, Transformer
from threadpoolctl import threadpool_limits

from ..camera.model import Camera
from ..errors import InputError
from ..io.gcp import flag_duplicates, read_gcps
from . import bundle
from . import placement
from . import transforms
from .config import MosaicConfig
from .intrinsics import BASE, CENTRE, NO_SCALE, LensModel, hold_centre
from .frames import Survey
from .matching import PairMatch, tightened

log = logging.getLogger(__name__)

FrameGcp = Tuple[int, Tuple[float, float], Tuple[float, float], str, str, Optional[float]]
# frame, photo pixel, local xy, name, role, height (None when the file gives none)


@dataclass
class Solution:
    """Frame -> local ground transforms of the placed frames, segment label of every frame, and
    the terrain mapping of the frames placed over a solved height field."""

    transforms: Dict[int, np.ndarray]
    segments: np.ndarray
    camera: Camera  # the camera the transforms' undistorted pixels belong to (lens included)
    surfaces: Dict[int, placement.SurfaceProjection] = field(default_factory=dict)
    calibration: Optional[bundle.Calibration] = None

    def undistorted(self, uv: np.ndarray) -> np.ndarray:
        """The pairs' pixels (undistorted with the start camera) as undistorted pixels of `camera`:
        only a solved lens changes them."""
        solved = self.calibration is not None and self.calibration.camera is not None
        return self.camera.undistort_pixels(np.asarray(uv, float).reshape(-1, 2)) if solved else uv


def gcp_observations(path: str, survey: Survey) -> Tuple[Survey, List[FrameGcp]]:
    """Usable GCP observations made in the photos, as (frame index, pixel, local map xy, name, role,
    height); a survey without GPS takes the GCPs' CRS, so GCPs alone georeference it. Heights all
    0 are taken as absent (layers and .points files may carry none)."""
    gcps = flag_duplicates(read_gcps(path))
    if gcps.crs is None:
        raise InputError(f"{path}: the GCPs have no CRS; put one on the first line (e.g. EPSG:32630)")
    by_name = {f.name: f.index for f in survey.frames}
    obs = [o for o in gcps.observations if o.usable and o.image in by_name]
    if not any(o.role == "control" for o in obs):
        raise InputError(f"{path}: no usable control GCP observation names a photo of this survey")
    pts = np.array([[o.map_x, o.map_y] for o in obs])
    if survey.crs is None:
        crs = CRS.from_user_input(gcps.crs)
        if not crs.is_projected:
            raise InputError(f"{path}: GCP CRS {gcps.crs} is not projected; the mosaic needs metres")
        survey = Survey(survey.frames, crs, pts.mean(axis=0))
    else:
        t = Transformer.from_crs(CRS.from_user_input(gcps.crs), survey.crs, always_xy=True)
        pts = np.stack(t.transform(pts[:, 0], pts[:, 1]), axis=1)
    local = pts - survey.origin
    control = [o for o in obs if o.role == "control"]
    log.info("%d GCP observations of %d points constrain the placement; %d checkpoint observations are held out",
             len(control), len({o.name for o in control}), len(obs) - len(control))
    has_z = any(o.map_z != 0.0 for o in obs)
    return survey, [(by_name[o.image], (o.pixel_x, o.pixel_y), tuple(xy), o.name, o.role,
                     float(o.map_z) if has_z else None) for o, xy in zip(obs, local)]


def _skip_unlinked(frames, pairs: Sequence[PairMatch], usable: List[bool], reasons: Dict[int, str]) -> None:
    """Usable frames in no verified pair are skipped; the reason gives, with GPS, how far the nearest
    other photo is (a photo whose GPS failed, e.g. at 0, 0, lies thousands of km from the rest)."""
    linked = {p.i for p in pairs} | {p.j for p in pairs}
    xy = [(k, f.xy) for k, f in enumerate(frames) if f.xy is not None and usable[k]]
    for k in range(len(frames)):
        if usable[k] and k not in linked:
            reasons[k] = "no verified overlap with any other frame (water, blur or a gap" + _nearest_text(k, frames[k].xy, xy) + ")"
            log.warning("%s skipped: %s", frames[k].name, reasons[k])


def _nearest_text(k: int, at: Optional[np.ndarray], xy) -> str:
    """'; the nearest other photo is D away by GPS' ('' without GPS)."""
    d = [float(np.hypot(*(at - v))) for j, v in xy if j != k] if at is not None else []
    if not d:
        return ""
    m = min(d)
    return f"; the nearest other photo is {m / 1000:.1f} km away by GPS" if m >= 1000 else \
        f"; the nearest other photo is {m:.0f} m away by GPS"


def _segments(survey: Survey, seg: np.ndarray, reasons: Dict[int, str]) -> List[int]:
    """Segments of two frames or more, largest first; without GPS only the largest (the others
    cannot be put beside it), the others' frames skipped with a reason."""
    sizes = {s: int((seg == s).sum()) for s in set(seg.tolist()) if s >= 0}
    segments = sorted((s for s in sizes if sizes[s] > 1), key=lambda s: -sizes[s])
    if survey.georeferenced:
        return segments
    for s in segments[1:]:
        for k in np.flatnonzero(seg == s):
            reasons[int(k)] = f"disconnected from the main block (segment {s}) and no GPS to place it"
    return segments[:1]


def _priors(cfg: MosaicConfig, frames, members: List[int], cam: Camera,
            gcps: Optional[List[FrameGcp]]) -> List[placement.Prior]:
    """GPS positions (weighted by the RTK accuracy the photo states, else the configured sigma)
    at the principal point (at the camera centre too, for frames with a recorded attitude), and
    GCP observations, of a segment's frames."""
    priors = []
    for k in members:
        f = frames[k]
        if f.xy is not None:
            sig = max(f.meta.rtk_std_lat or 0, f.meta.rtk_std_lon or 0) or cfg.gps_sigma_m
            priors.append(placement.Prior(k, (cam.cx, cam.cy), tuple(f.xy), sig,
                                          centre=f.meta.gimbal_pitch is not None))
    for k, uv, xy, name, role, _ in gcps or []:
        if k in members and role == "control":
            und = cam.undistort_pixels(np.array([uv]))[0]
            priors.append(placement.Prior(k, tuple(und), xy, cfg.gcp_sigma_m, f"gcp {name}"))
    return priors


@dataclass
class _Lens:
    """The camera of the pairs' pixels, and the self-calibration still to be done (first segment)."""

    data: Camera
    model: Optional[LensModel]
    calibration: Optional[bundle.Calibration] = None


def _lens(cfg: MosaicConfig, cam: Camera, frames) -> _Lens:
    """Pairs are in undistorted pixels of the distortion-free camera; without a camera file the
    pose adjustment solves the lens too (f only where recorded heights fix the scale)."""
    data = cam.without_distortion()
    if not cfg.solves_lens:
        return _Lens(data, None)
    heights = any(f.height for f in frames if f.xy is not None)
    return _Lens(data, LensModel(data, BASE if heights else NO_SCALE))


def tilt_priors(cfg: MosaicConfig, frames, members: Sequence[int]) -> bundle.TiltPriors:
    """Tilt prior of each frame, (pitch, roll off nadir, sigma) in degrees: its XMP gimbal attitude
    (pitch + 90, roll) within `attitude_sigma_deg`, else nadir within the loose `free_tilt_sigma_deg`
    (kites, poles and banking wings fly 10-20 deg off nadir; the matches and GCPs then find the tilt)."""
    out = {}
    for k in members:
        m = frames[k].meta
        if m.gimbal_pitch is not None:
            out[k] = (m.gimbal_pitch + 90.0, m.gimbal_roll or 0.0, cfg.attitude_sigma_deg)
        else:
            out[k] = (0.0, 0.0, cfg.free_tilt_sigma_deg)
    return out


def control_heights(gcps: Optional[List[FrameGcp]], members: Sequence[int]) -> Optional[np.ndarray]:
    """(x, y, z) of each control point seen in the segment's frames, when the GCPs have heights."""
    points = {name: (*xy, z) for k, _, xy, name, role, z in gcps or []
              if k in members and role == "control" and z is not None}
    return np.array(list(points.values()), float).reshape(-1, 3) if points else None


def _strict_pairs(cfg: MosaicConfig, pairs: Sequence[PairMatch]) -> List[PairMatch]:
    """The pairs, verified within UNKNOWN_LENS_RANSAC x RANSAC_PX while the lens was unknown, held to
    RANSAC_PX about their similarity: with the EXIF lens the bundle cannot use the distorted edge matches
    (Brighton Beach, which falls back: 0.39 m RMSE with them, 0.29 m held, 0.25 m verified at RANSAC_PX)."""
    mc = cfg.match_config()
    strict = (tightened(p, p.threshold_px * cfg.ransac_px / mc.ransac_px, mc.min_inliers) for p in pairs)
    return [p for p in strict if p is not None]


def _hold_centre(W: Dict[int, np.ndarray], priors: Sequence[placement.Prior], cam: Camera) -> bool:
    """intrinsics.hold_centre for the frames placed by `W`, their priors' median sigma in pixels."""
    scale_heading = [placement.local_scale_heading(v, cam.cx, cam.cy) for v in W.values()]
    gsd = float(np.median([s for s, _ in scale_heading]))
    sigma = float(np.median([p.sigma for p in priors])) if priors else 0.0
    return hold_centre([h for _, h in scale_heading], sigma / gsd, cam.width)


def _refine_segment(cfg: MosaicConfig, frames, sub_pairs, priors, initial, lens: _Lens, gauge: Optional[int],
                    relief: bool, surface: Dict[int, placement.SurfaceProjection],
                    ground: Optional[np.ndarray] = None) -> Dict[int, np.ndarray]:
    """Global refinement of one anchored segment, then the pose (and terrain, and lens) bundle
    adjustment; the first segment's self-calibration serves the others."""
    cam = lens.data
    if cfg.solves_lens and lens.calibration is not None and lens.calibration.camera is None:
        sub_pairs, relief = _strict_pairs(cfg, sub_pairs), False  # the lens stays unknown: see below
    sol = placement.refine(sub_pairs, priors, initial, cam.cx, cam.cy, gauge=gauge)
    if not cfg.estimate_tilt:
        return sol.transforms
    cell = terrain_cell(sol.transforms, cam) if relief else None
    heights = {k: (frames[k].height, cfg.height_sigma_m) for k in sol.transforms
               if frames[k].height and frames[k].xy is not None} if lens.model and "f" in lens.model.free else None
    planar = sol.transforms
    model = lens.model
    if model is not None and _hold_centre(sol.transforms, priors, cam):
        log.info("principal point held at the image centre: the frames all look about the same way, so an "
                 "offset of it would only take up the GPS positions' common error")
        model = model.without(CENTRE)
    sol, calibration = bundle.refine_poses(sub_pairs, priors, sol.transforms, cam, gauge=gauge, terrain_cell=cell,
                                           heights=heights, lens=model,
                                           tilts=tilt_priors(cfg, frames, list(sol.transforms)),
                                           ground_points=ground, ground_sigma_m=2.0 * cfg.gcp_sigma_m,
                                           lens_known=cfg.camera_file is not None)
    if not all(np.isfinite(W).all() for W in sol.transforms.values()):
        names = [frames[k].name for k in sorted(planar)]
        more = f" and {len(names) - 3} more" if len(names) > 3 else ""
        log.warning("the pose adjustment of frames %s%s diverged (is the camera's focal length right?): they keep "
                    "their planar placement", ", ".join(names[:3]), more)
        if lens.model is not None:
            lens.calibration, lens.model = calibration, None
        return planar
    if lens.model is not None:
        lens.calibration, lens.model = calibration, None
        if calibration.camera is not None:
            lens.data = calibration.camera
        else:  # solved again from the pairs held to RANSAC_PX: the loose inliers carry the lens it lacks
            return _refine_segment(cfg, frames, sub_pairs, priors, initial, lens, gauge, False, surface, ground)
    if sol.heights is not None:
        K = lens.data
        surface.update({k: placement.SurfaceProjection(q, sol.heights, K.fx, K.fy, K.cx, K.cy)
                        for k, q in sol.poses.items()})
    return sol.transforms


@threadpool_limits.wrap(limits=1, user_api="blas")
def place_frames(cfg: MosaicConfig, survey: Survey, cam: Camera, pairs: Sequence[PairMatch], usable: List[bool],
                 reasons: Dict[int, str], gcps: Optional[List[FrameGcp]] = None) -> Solution:
    """Solve each connected segment; frames without a verified pair are skipped with a reason. On one
    BLAS thread: the dense normal equations of the refinement (4n x 4n) and SuperLU gain nothing from
    two on 2 cores (measured under load, 40 photos: 1.1-1.2 s CPU against 1.4-1.7 s)."""
    frames = survey.frames
    n = len(frames)
    seg = placement.components(n, pairs, usable)
    _skip_unlinked(frames, pairs, usable, reasons)
    lens = _lens(cfg, cam, frames)
    W: Dict[int, np.ndarray] = {}
    surface: Dict[int, placement.SurfaceProjection] = {}
    relief = cfg.terrain and survey.georeferenced and (cfg.camera_file is not None or lens.model is not None)
    if cfg.terrain and cfg.camera_file is not None and not survey.georeferenced:
        log.warning("TERRAIN is ignored, the mosaic is planar: it needs GPS positions or GCPs")
    for s in _segments(survey, seg, reasons):
        members = [int(k) for k in np.flatnonzero(seg == s)]
        inside = set(members)
        sub_pairs = [p for p in pairs if p.i in inside and p.j in inside]
        priors = _priors(cfg, frames, members, cam, gcps)
        if survey.georeferenced and not priors:
            for k in members:
                reasons[k] = f"segment {s} has neither GPS positions nor GCPs to place it"
            continue
        chain = placement.incremental(n, sub_pairs, members[0], placement.flip(cam.cx, cam.cy))
        for k in set(members) - set(chain):
            reasons[k] = "could not be chained to the rest of its segment"
        A = anchor(chain, priors, frames, cam)
        if A is None:
            for k in members:
                reasons[k] = "segment has a single GPS position and no attitude: cannot be scaled"
            continue
        initial = {k: A @ v for k, v in chain.items()}
        if cfg.model != "similarity" or not cfg.global_refinement:
            W.update(initial)  # incremental only: chained and anchored, as compared in paper 002
            continue
        W.update(_refine_segment(cfg, frames, sub_pairs, priors, initial, lens, None if priors else members[0],
                                 relief, surface, control_heights(gcps, members)))
    for k in list(W):
        if k in reasons:
            W.pop(k)
            surface.pop(k, None)
    solved = lens.calibration.camera if lens.calibration and lens.calibration.camera else cam
    return Solution(W, seg, solved, surface, lens.calibration)


def terrain_cell(W: Dict[int, np.ndarray], cam: Camera) -> float:
    """Height-field cell: a twelfth of the median frame footprint width, so each cell holds
    matches from several pairs while rolling terrain stays resolved."""
    s = np.median([placement.local_scale_heading(v, cam.cx, cam.cy)[0] for v in W.values()])
    return float(s * cam.width / 12.0)


def anchor(chain, priors, frames, cam: Camera) -> Optional[np.ndarray]:
    """Similarity taking a chained segment to the ground: fit to GPS (2+ positions), or one GPS
    position plus recorded yaw and altitude; without GPS, metres from the recorded height (a local
    frame, no CRS), else identity (pixel space)."""
    pts = [(transforms.apply(chain[p.frame], np.array([p.uv]))[0], p.xy) for p in priors if p.frame in chain]
    if len(pts) >= 2:
        src, dst = np.array([a for a, _ in pts]), np.array([b for _, b in pts])
        if np.ptp(dst, axis=0).max() > 1e-6:
            return transforms.similarity_lsq(src, dst)
    if not pts:
        return metric_anchor(chain, frames, cam)
    k = priors[0].frame
    f = frames[k]
    if f.height is None or f.meta.yaw is None:
        return None
    A = _scaled_to_yaw(chain, k, f.height / cam.fx, f.meta.yaw, cam)
    c = transforms.apply(A @ chain[k], np.array([priors[0].uv]))[0]
    A[:2, 2] += np.asarray(priors[0].xy) - c
    return A


def metric_anchor(chain, frames, cam: Camera) -> np.ndarray:
    """Without GPS or GCPs: the chain's pixels scaled to metres by the frames' median recorded height
    (h / f at nadir) and turned to the recorded yaw of the first such frame, so the mosaic is metric
    in a local frame; identity (pixel units) when no frame records a height. The scale is only as
    good as the EXIF focal length: with no ground distance known, f and h cannot be told apart."""
    known = [k for k in chain if frames[k].height]
    if not known:
        return np.eye(3)
    s = float(np.median([frames[k].height for k in known])) / cam.fx
    return _scaled_to_yaw(chain, known[0], s, frames[known[0]].meta.yaw or 0.0, cam)


def _scaled_to_yaw(chain, k: int, scale: float, yaw_deg: float, cam: Camera) -> np.ndarray:
    """Similarity taking the chain to ground metres (`scale` m per pixel) with frame k's image top
    heading `yaw_deg`, about the origin."""
    h = math.radians(yaw_deg)
    c, sn = scale * math.cos(h), scale * math.sin(h)
    R = np.array([[c, sn, 0], [-sn, c, 0], [0, 0, 1.0]])
    return R @ placement.flip(cam.cx, cam.cy) @ np.linalg.inv(chain[k])


def gcp_residuals(gcps: List[FrameGcp], W: Dict[int, np.ndarray], surface: Dict[int, placement.SurfaceProjection],
                  cam: Camera, frames) -> List[dict]:
    """Residual of every GCP observation after placement (through the terrain surface where it was
    solved): control points, and checkpoints held out of the solve (their residuals are the
    honest accuracy); far-off control points are flagged with a warning."""
    rows = []
    for k, uv, xy, name, role, _ in gcps:
        if k not in W:
            rows.append({"name": name, "image": frames[k].name, "role": role, "residual_m": None,
                         "flag": "frame not placed"})
            continue
        und = cam.undistort_pixels(np.array([uv]))
        p = surface[k].ground(und)[0] if k in surface else transforms.apply(W[k], und)[0]
        rows.append({"name": name, "image": frames[k].name, "role": role, "dx": float(p[0] - xy[0]),
                     "dy": float(p[1] - xy[1]), "residual_m": float(np.hypot(*(p - xy))), "flag": ""})
    control = [r for r in rows if r["role"] == "control" and r["residual_m"] is not None]
    res = np.array([r["residual_m"] for r in control])
    if len(res) >= 3:
        limit = max(5.0 * float(np.median(res)), 0.5)
        for r in control:
            if r["residual_m"] > limit:
                r["flag"] = f"residual {r['residual_m']:.2f} m far above the others (median {np.median(res):.2f} m)"
                log.warning("GCP %s in %s: %s; it was down-weighted", r["name"], r["image"], r["flag"])
    for role in ("control", "check"):
        points, per_obs = point_errors(rows, role)
        if points.size:
            log.info("%s points: RMSE %.3f m over %d points (their observations averaged), %.3f m per observation "
                     "(%d, each with its own click error)", "GCP control" if role == "control" else "Checkpoint",
                     float(np.sqrt(np.mean(points ** 2))), points.size, float(np.sqrt(np.mean(per_obs ** 2))),
                     per_obs.size)
    return rows


def point_errors(rows: List[dict], role: str) -> Tuple[np.ndarray, np.ndarray]:
    """(error of each point of `role`, its observations' ground positions averaged as a multi-ray
    intersection does; error of each observation) in metres, from `gcp_residuals` rows."""
    used = [r for r in rows if r["role"] == role and r["residual_m"] is not None]
    names = sorted({r["name"] for r in used})
    points = [np.hypot(np.mean([r["dx"] for r in used if r["name"] == n]),
                       np.mean([r["dy"] for r in used if r["name"] == n])) for n in names]
    return np.array(points, float), np.array([r["residual_m"] for r in used], float)
