"""The orthomosaic pipeline, composed in one visible place:
frames -> camera -> features -> matching (+ disparity filter) -> placement -> compositing -> outputs."""
from __future__ import annotations

import contextlib
import logging
import tempfile
import time
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Dict, List, Optional, Sequence, Tuple

import numpy as np

from . import layers
from . import placement
from ..camera.model import Camera
from ..camera.resolve import resolve_camera
from ..errors import InputError, RegistrationError
from .composite import OutputGrid, PlacedFrame, composite, grid_for, pair_gains
from .cluster import ThreadMapper, open_mapper, parse_scheduler
from .config import MosaicConfig
from .features import Features, extract
from .frames import Frame, Survey, load_survey, off_nadir_deg
from .matching import (NO_POINTS, PairMatch, bridge_pairs, build_index, candidate_pairs, height_from_pairs, match_pair,
                       overlap_query, overlap_reach, prior_to_ground)
from .report import run_report
from .tiles import composite_tiled
from .solve import FrameGcp, Solution, gcp_observations, gcp_residuals, place_frames
from ..progress import Monitor, as_monitor

log = logging.getLogger(__name__)

TILTED_DEG = 5.0  # frames further off nadir (XMP) have their pairs verified with a homography
GUIDE_MARGIN = 0.1  # share of the frame diagonal searched beyond the GPS-predicted overlap (overlap_margin_px)


@dataclass
class MosaicResult:
    output: str
    report: str
    footprints: Optional[str]
    seams: Optional[str]
    confidence_csv: Optional[str]
    disparity_map: Optional[str]
    placed: int
    skipped: int
    crs: Optional[str]
    gsd: float
    timings: Dict[str, float] = field(default_factory=dict)
    dsm: Optional[str] = None
    camera_out: Optional[str] = None  # the self-calibrated camera file, when one was solved and asked for


@dataclass
class Composed:
    """The written mosaic: its grid, ground transforms in the survey CRS, placed frames, gains and seam labels."""

    grid: OutputGrid
    ground: Dict[int, np.ndarray]
    placed: List[PlacedFrame]
    gains: np.ndarray
    labels: np.ndarray
    crs_wkt: Optional[str]


def _extract_one(job) -> Features:
    """Features of one photo (a mapper task): job = (path, camera, method, megapixels, max_keypoints,
    .npy file to spill the descriptors to or None)."""
    feats = extract(*job[:5])
    return feats.spilled(job[5]) if job[5] else feats


def _match_group(job) -> List[Optional[PairMatch]]:
    """Verified pairs of frame i with its candidates (a mapper task): its descriptor index built once.
    job = (i, [j...], features of i, [features of j...], [MatchConfig per j], method, principal point,
    [GPS prior j -> i or None per j], frame size, margin in pixels, whether to keep the disparity
    samples): the prior limits each search to the predicted overlap. Spilled descriptors are read
    back here, one frame j at a time. The disparity samples are dropped here unless the disparity
    map is asked for: neither this task's result nor the survey's pairs hold them."""
    i, js, fi, fjs, cfgs, method, centre, priors, size, margin, disparity = job
    if not len(fi.points):
        return [None] * len(js)
    fi = fi.loaded()
    index = build_index(fi, method)
    pairs = [match_pair(i, j, fi, fj.loaded(), c, index, centre, overlap_query(fj.points, prior, size, margin))
             for j, fj, c, prior in zip(js, fjs, cfgs, priors)]
    return pairs if disparity else [p and p.without_disparity() for p in pairs]


@contextlib.contextmanager
def _spill_folder(distributed: bool):
    """A temporary folder for an in-process run's descriptors, removed once they are matched (None on
    a cluster: there they stay on the workers that computed them)."""
    if distributed:
        yield None
        return
    with tempfile.TemporaryDirectory(prefix="uavmosaic-descriptors-") as folder:
        yield folder


def read_survey(cfg: MosaicConfig, paths: Optional[Sequence[str]] = None
                ) -> Tuple[Survey, Optional[List[FrameGcp]], Camera]:
    """The survey of the folder's photos, or of `paths` only (GPS dropped when not used, GCP
    observations read), and its camera."""
    survey = load_survey(cfg.images, cfg.max_tilt_deg, cfg.height_m, cfg.output_crs(), paths=paths)
    if not cfg.use_gps:
        survey = Survey([replace(f, xy=None) for f in survey.frames], None, np.zeros(2))
    gcps = None
    if cfg.gcp_file:
        survey, gcps = gcp_observations(cfg.gcp_file, survey)
    first = next((f for f in survey.frames if f.usable), survey.frames[0])
    return survey, gcps, resolve_camera(first.meta, cfg.camera_file, cfg.hfov_deg)


def _light(feats: Features) -> Features:
    """What the client keeps of a frame's features (a mapper task on a cluster; in-process once matched):
    the thumbnail and sharpness the gains and the blur test need, not the keypoints and descriptors
    (32 KB and 256 KB a photo) only matching reads."""
    return replace(feats.without_descriptors(), points=NO_POINTS)


def extract_held(cfg: MosaicConfig, frames: List[Frame], cam: Camera, mon: Monitor, mapper=None,
                 spill: Optional[str] = None):
    """extract_features() with the full features left where `mapper` computed them: returns the
    features by frame index (light copies on a cluster: thumbnail and sharpness), their handles (the
    features themselves in-process, futures on a cluster, for match_frames), the usable flags and
    the skip reasons. With `spill` (a folder), each frame's descriptors are written there as they
    are computed and read back by the match tasks: memory then holds a few frames' descriptors,
    not the survey's (256 MB at 1,000 photos)."""
    mapper = mapper or ThreadMapper(cfg.workers)
    feats: List[Optional[Features]] = [None] * len(frames)
    held: List[object] = [None] * len(frames)
    usable = [f.usable for f in frames]
    todo = [f for f in frames if f.usable]
    jobs = [(f.path, cam, cfg.method, cfg.megapixels, cfg.max_keypoints,
             str(Path(spill) / f"{f.index}.npy") if spill else None) for f in todo]
    handles, lights = mapper.map_held(_extract_one, jobs, _light, mon)
    for f, h, r in zip(todo, handles, lights):
        feats[f.index], held[f.index] = r, h
    reasons = {f.index: f.skip_reason for f in frames if not f.usable}
    sharp = np.median([feats[f.index].sharpness for f in todo]) if todo else 0.0
    for f in todo:
        if feats[f.index].sharpness < cfg.min_sharpness_ratio * sharp:
            reasons[f.index] = f"blurred (sharpness {feats[f.index].sharpness:.0f} vs survey median {sharp:.0f})"
            usable[f.index] = False
            log.warning("%s skipped: %s", f.name, reasons[f.index])
    return feats, held, usable, reasons


def extract_features(cfg: MosaicConfig, frames: List[Frame], cam: Camera, mon: Monitor, mapper=None):
    """Features of every usable frame (run by `mapper`, default threads here); blurred frames
    (sharpness far below the survey median) become unusable. Returns the features by frame index,
    the usable flags and the skip reasons."""
    mapper = mapper or ThreadMapper(cfg.workers)
    _, held, usable, reasons = extract_held(cfg, frames, cam, mon, mapper)
    kept = [k for k, h in enumerate(held) if h is not None]
    feats: List[Optional[Features]] = [None] * len(frames)
    for k, f in zip(kept, mapper.gather([held[k] for k in kept])):
        feats[k] = f
    return feats, usable, reasons


def _positions(frames: List[Frame]) -> np.ndarray:
    """The frames' GPS positions (m, survey origin), NaN where a frame has none."""
    return np.array([f.xy if f.xy is not None else [np.nan, np.nan] for f in frames])


def pairs_to_match(cfg: MosaicConfig, frames: List[Frame], usable: List[bool], cam: Camera,
                   height: Optional[float] = None) -> List[Tuple[int, int]]:
    """Candidate pairs: the sequence window, plus (with GPS) frames whose centres are close
    enough to overlap whatever the heading, and always the two nearest in sequence. The footprint
    comes from the recorded heights, else from `height` (m), else only the sequence window is matched."""
    n = len(frames)
    heights = [f.height for f in frames if f.height] or ([height] if height else [])
    if not (any(f.xy is not None for f in frames) and heights):
        return candidate_pairs(n, usable, cfg.neighbours, None, None)
    xy = _positions(frames)
    radius, across = overlap_reach(float(np.median(heights)), cam)
    usable_xy = [u and f.xy is not None for u, f in zip(usable, frames)]
    pairs_idx = candidate_pairs(n, usable_xy, cfg.neighbours, np.nan_to_num(xy), radius, across)
    seq = candidate_pairs(n, usable, min(cfg.neighbours, 2), None, None)
    return sorted(set(pairs_idx) | set(seq))


def match_frames(cfg: MosaicConfig, frames: List[Frame], feats, usable: List[bool], cam: Camera,
                 mon: Monitor, mapper=None) -> List[PairMatch]:
    """Verified pairs: each frame's descriptor index built once and matched against its candidates
    (one `mapper` task per frame, default threads here). `feats` by frame index are the features,
    or their handles from extract_held (futures on a cluster: the descriptors then move worker to
    worker, never through here)."""
    mapper = mapper or ThreadMapper(cfg.workers)
    pairs_idx = pairs_to_match(cfg, frames, usable, cam)
    heights = [f.height for f in frames if f.height]
    if heights or not any(f.xy is not None for f in frames):
        pairs = verify_pairs(cfg, frames, feats, cam, pairs_idx, mon.sub(0.0, 0.9), mapper)
        h = float(np.median(heights)) if heights else None
    else:
        # GPS but no recorded height (no XMP relative altitude: most drones but DJI's): the footprint, and so
        # the other lines' frames to match, comes from the sequence pairs' image shift against their GPS shift
        first = verify_pairs(cfg, frames, feats, cam, pairs_idx, mon.sub(0.0, 0.45), mapper)
        h = height_from_pairs(first, [f.xy for f in frames], cam)
        if not h:
            return first
        wanted = set(pairs_to_match(cfg, frames, usable, cam, h))
        more = sorted(wanted - set(pairs_idx))
        log.info("no recorded flying height: %.1f m from the GPS and image shifts of %d sequence pairs; %d pairs "
                 "across lines added", h, len(first), len(more))
        pairs = [p for p in first if (p.i, p.j) in wanted] + verify_pairs(cfg, frames, feats, cam, more,
                                                                           mon.sub(0.45, 0.9), mapper)
        pairs_idx = sorted(set(pairs_idx) | wanted)
    if not h or not any(f.xy is not None for f in frames):
        return pairs
    # a low sidelap (30-40 %) puts the next line beyond the radius of pairs_to_match: segments left apart
    # are tried again out to the footprint's long side, the farthest side-by-side frames still overlap
    reach = h / cam.fx * max(cam.width, cam.height)
    more = bridge_pairs(placement.components(len(frames), pairs, usable), _positions(frames), reach, cfg.neighbours,
                        set(pairs_idx))
    if not more:
        return pairs
    bridges = verify_pairs(cfg, frames, feats, cam, more, mon.sub(0.9, 1.0), mapper)
    log.info("%d of %d pairs tried between segments the other pairs left apart were verified", len(bridges), len(more))
    return pairs + bridges


def verify_pairs(cfg: MosaicConfig, frames: List[Frame], feats, cam: Camera, pairs_idx: Sequence[Tuple[int, int]],
                 mon: Monitor, mapper) -> List[PairMatch]:
    """The verified pairs among `pairs_idx` (one mapper task per frame i and its candidates)."""
    mcfg = cfg.match_config()
    # a pair of tilted frames is related by a homography, not a similarity: verify it so, or the
    # perspective at its edges (~15 px at 15 deg) leaves only a narrow band of inliers
    tilted = [(off_nadir_deg(f.meta) or 0.0) > TILTED_DEG for f in frames]
    tilted_cfg = replace(mcfg, verify_model="projective") if cfg.model == "similarity" else mcfg
    groups: Dict[int, List[int]] = {}
    for i, j in pairs_idx:
        groups.setdefault(i, []).append(j)
    handle = _handles(feats, sorted({k for i, js in groups.items() for k in (i, *js)}), mapper)
    prior = pair_priors(cfg, frames, cam)
    margin = overlap_margin_px(cfg, frames, cam)
    jobs = [(i, js, handle[i], [handle[j] for j in js], [tilted_cfg if tilted[i] or tilted[j] else mcfg for j in js],
             cfg.method, (cam.cx, cam.cy), [prior(i, j) for j in js], (cam.width, cam.height), margin,
             bool(cfg.disparity_map)) for i, js in sorted(groups.items())]
    return [p for grp in mapper.map(_match_group, jobs, mon) for p in grp if p is not None]


def pair_priors(cfg: MosaicConfig, frames: List[Frame], cam: Camera):
    """prior(i, j): frame j's pixels -> frame i's from the recorded GPS, height and yaw (None when
    either frame lacks one, or the GPS is not used)."""
    ground = [prior_to_ground(f.xy, f.height, f.meta.yaw, cam.fx, cam.cx, cam.cy) if cfg.use_gps else None
              for f in frames]

    def prior(i: int, j: int) -> Optional[np.ndarray]:
        if ground[i] is None or ground[j] is None:
            return None
        return np.linalg.solve(ground[i], ground[j])
    return prior


def overlap_margin_px(cfg: MosaicConfig, frames: List[Frame], cam: Camera) -> float:
    """How far (frame pixels) a match may lie outside the GPS-predicted overlap: three sigmas of the
    two positions' difference, plus a tenth of the frame diagonal for the errors of the recorded yaw
    (5.7 degrees at the far corner), tilt and height."""
    heights = [f.height for f in frames if f.height]
    metres_per_px = (np.median(heights) if heights else 1.0) / cam.fx
    return 3.0 * np.sqrt(2.0) * cfg.gps_sigma_m / metres_per_px + GUIDE_MARGIN * np.hypot(cam.width, cam.height)


def _handles(feats, used: List[int], mapper) -> Dict[int, object]:
    """Frame index -> what a match task is given: the features' handle when they are already held
    where the tasks run (futures), else the features sent there once (mapper.scatter)."""
    if mapper.distributed and any(isinstance(feats[k], Features) for k in used):
        return dict(zip(used, mapper.scatter([feats[k] for k in used])))
    return {k: feats[k] for k in used}


def compose(cfg: MosaicConfig, survey: Survey, cam: Camera, pairs: List[PairMatch], feats,
                 sol: Solution, mon: Monitor, mapper=None) -> Composed:
    """Output grid at the GSD asked for (else the median frame GSD), gains, and the written mosaic
    (tile by tile on the cluster when `mapper` is distributed)."""
    frames, W, surface = survey.frames, sol.transforms, sol.surfaces
    scales = [placement.local_scale_heading(Wi, cam.cx, cam.cy)[0] for Wi in W.values()]
    gsd = cfg.gsd_m or float(np.median(scales))
    origin = np.array([*survey.origin, 0.0])
    shift = np.array([[1, 0, origin[0]], [0, 1, origin[1]], [0, 0, 1.0]])
    Wg = {k: shift @ v for k, v in W.items()}
    grid = grid_for(list(Wg.values()), cam, gsd)
    if grid.cols * grid.rows > 2.0e9:
        raise InputError(f"output of {grid.cols}x{grid.rows} px is too large; set a coarser GSD")
    n = len(frames)
    gains = pair_gains(pairs, feats, W, n) if cfg.gain_compensation else np.ones(n)
    placed = [PlacedFrame(k, frames[k].path, grid.ground_to_pixel @ Wg[k], float(gains[k]),
                          surface[k].shifted(*origin[:2]) if k in surface else None) for k in sorted(Wg)]
    crs_wkt = survey.crs.to_wkt() if survey.crs is not None else None
    gains_kind = cfg.gains if cfg.gain_compensation else "frame"
    if mapper is not None and mapper.distributed:
        labels = composite_tiled(placed, cam, grid, Path(cfg.output), crs_wkt, mapper, cfg.feather_px, cog=cfg.cog,
                                 monitor=mon, seams=cfg.seams_method, blend=cfg.blend, gains=gains_kind)
    else:
        labels = composite(placed, cam, grid, Path(cfg.output), crs_wkt, cfg.feather_px, cog=cfg.cog, monitor=mon,
                           workers=cfg.workers, seams=cfg.seams_method, blend=cfg.blend, gains=gains_kind)
    return Composed(grid, Wg, placed, gains, labels, crs_wkt)


def write_layers(cfg: MosaicConfig, frames: List[Frame], sol: Solution, pairs: List[PairMatch], reasons: Dict[int, str],
            done: Composed) -> Tuple[Optional[str], Optional[str], Optional[str], Path]:
    """The companion layers asked for, and the confidence matrix (always)."""
    crs_wkt = done.crs_wkt
    fp = layers.write_footprints(cfg.footprints, frames, done.ground, sol.camera, reasons, pairs, crs_wkt) \
        if cfg.footprints else None
    sm = layers.write_seams(cfg.seams, done.labels, done.placed, frames, done.grid, crs_wkt) if cfg.seams else None
    if cfg.dsm:
        layers.write_dsm(cfg.dsm, done.labels, done.placed, done.grid, crs_wkt)
    dm = layers.write_disparity_map(cfg.disparity_map, pairs, done.placed, done.grid, crs_wkt, sol.undistorted) \
        if cfg.disparity_map else None
    out = Path(cfg.output)
    csv_path = Path(cfg.confidence_csv) if cfg.confidence_csv else out.with_name(out.stem + "_confidence.csv")
    layers.write_confidence(csv_path, frames, pairs)
    return fp, sm, dm, csv_path


def build_orthomosaic(cfg: MosaicConfig, monitor: Optional[Monitor] = None, paths: Optional[Sequence[str]] = None,
                      report_extra: Optional[dict] = None) -> MosaicResult:
    """Run the whole pipeline and write the mosaic, report and companion layers: over the folder's
    photos, or over `paths` only (the live mosaic's photos received); `report_extra` adds sections
    to the report."""
    mon = as_monitor(monitor)
    for message in cfg.ignored_options():
        log.warning(message)
    timings: Dict[str, float] = {}
    t = time.perf_counter()
    survey, gcps, cam = read_survey(cfg, paths)
    frames = survey.frames
    timings["frames"] = time.perf_counter() - t
    mon.step(0.02)

    scheduler = parse_scheduler(cfg.scheduler)
    t = time.perf_counter()
    with open_mapper(scheduler, cfg.workers) as mapper:  # a cluster lives for these stages
        if scheduler.distributed:
            timings["cluster"] = time.perf_counter() - t  # its start and the workers' import check
        with _spill_folder(scheduler.distributed) as spill:
            t = time.perf_counter()
            feats, held, usable, reasons = extract_held(cfg, frames, cam, mon.sub(0.02, 0.35), mapper, spill)
            mon.check()
            timings["features"] = time.perf_counter() - t

            t = time.perf_counter()
            pairs = match_frames(cfg, frames, held, usable, cam, mon.sub(0.35, 0.6), mapper)
        held = None  # the keypoints and descriptors (here or on the workers) are released once matched
        feats = [_light(f) if f is not None else None for f in feats]
        mon.check()
        timings["matching"] = time.perf_counter() - t

        t = time.perf_counter()
        sol = place_frames(cfg, survey, cam, pairs, usable, reasons, gcps)
        timings["placement"] = time.perf_counter() - t
        mon.step(0.65)
        if not sol.transforms:
            raise RegistrationError(f"no frame of {cfg.images} could be placed: " +
                                    "; ".join(f"{frames[k].name}: {r}" for k, r in sorted(reasons.items())[:5]))

        cam = sol.camera  # the solved lens when self-calibrated: every later stage samples through it
        camera_out = None
        if sol.calibration is not None and sol.calibration.camera is not None and cfg.camera_out:
            camera_out = str(cam.save(cfg.camera_out))
        t = time.perf_counter()
        done = compose(cfg, survey, cam, pairs, feats, sol, mon.sub(0.65, 0.95), mapper)
        timings["compositing"] = time.perf_counter() - t

    t = time.perf_counter()
    fp, sm, dm, csv_path = write_layers(cfg, frames, sol, pairs, reasons, done)
    timings["layers"] = time.perf_counter() - t
    report_path = Path(cfg.report) if cfg.report else Path(cfg.output).with_suffix(".json")
    report = run_report(cfg, survey, cam, pairs, done.ground, sol.segments, reasons, done.placed, done.grid,
                        done.gains, timings, gcp_residuals(gcps or [], sol.transforms, sol.surfaces, cam, frames),
                        sol.calibration.to_dict() if sol.calibration is not None else None)
    report.write(report_path, report_extra)
    mon.step(1.0)
    n_placed = len(done.placed)
    log.info("placed %d of %d frames; GSD %.3f m; output %s", n_placed, len(frames), done.grid.gsd, Path(cfg.output))
    return MosaicResult(str(Path(cfg.output)), str(report_path), fp, sm, str(csv_path), dm, n_placed, len(frames) - n_placed,
                        report.crs, done.grid.gsd, timings, cfg.dsm, camera_out)
