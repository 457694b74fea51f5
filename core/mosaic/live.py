"""The live mosaic: a thin driver over the batch stages while photos arrive in a folder.

Each new photo: features at the registration resolution (features.extract), matches against the recent
and the GPS-near earlier frames (matching.build_index / match_pair), placement by chaining onto a placed
neighbour (as placement.incremental), and the preview tile of its area (preview.Preview over
composite.composite). Every `refine_every` placed frames the batch placement (solve.place_frames) refines
all frames and the tiles of frames that moved are re-composited. A frame without a placed neighbour waits
and is placed when a later frame links it. The per-photo reading (features, the reduced copy the preview
tiles are sampled from) runs on `workers` threads ahead of the in-order registration. At the end (no photo for `idle_timeout_s`, or cancel) the batch
stages run on the photos received, so the final mosaic, footprints and report are build_orthomosaic's."""
from __future__ import annotations

import logging
import time
from collections import deque
from concurrent.futures import Future, ThreadPoolExecutor, wait
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Callable, Dict, List, Optional, Sequence, Tuple

import numpy as np

from . import layers
from . import placement
from . import transforms
from ..camera.model import Camera
from ..camera.resolve import resolve_camera
from ..errors import FileFormatError, InputError
from ..fileio import atomic_path
from ..geo import from_lonlat, utm_crs
from ..io.watch import FolderWatcher
from ..progress import Monitor, as_monitor
from .composite import frame_outline
from .config import MosaicConfig
from .features import Features, extract
from .frames import Frame, Survey, frame_reason, off_nadir_deg, read_frame_meta
from .matching import PairMatch, build_index, height_from_pairs, match_pair, overlap_reach
from .pipeline import TILTED_DEG, MosaicResult, build_orthomosaic
from .preview import Preview, reduce_photo, reduced_path, remove_reduced, tiles_folder
from .solve import anchor, place_frames

log = logging.getLogger(__name__)

WAITING = "waiting for an overlapping neighbour"
SEED_FRAMES = 3  # frames chained before the first anchoring to GPS (two close centres give a poor heading)
FULL_UPDATE_S = 2.0  # with photos waiting, stale tiles and the footprints layer wait at most this long
RECENT_PAIRS = 64  # verified pairs a frame without a recorded height takes the flying height from


@dataclass(frozen=True)
class LiveConfig:
    """A live run: the mosaic parameters, the preview VRT, when to stop and how often to refine."""

    mosaic: MosaicConfig
    preview: Optional[str] = None  # default <mosaic>_preview.vrt beside the mosaic
    idle_timeout_s: float = 15.0
    refine_every: int = 10
    poll_s: float = 0.2
    stable_s: float = 0.5
    preview_factor: float = 4.0  # preview pixel = this many frame GSDs (a 1600 x 1200 frame: a ~400 x 300 tile)
    refresh_per_photo: int = 2  # tiles of frames moved by a refinement re-composited with each new photo
    refine_window: int = 40  # a refinement re-solves the last this many frames (older linked ones held)

    def __post_init__(self) -> None:
        for name, value, ok, want in (
                ("IDLE_TIMEOUT", self.idle_timeout_s, self.idle_timeout_s > 0, "positive (seconds)"),
                ("REFINE_EVERY", self.refine_every, self.refine_every >= 1, "at least 1 frame"),
                ("refinement window", self.refine_window, self.refine_window >= 2, "at least 2 frames"),
                ("poll interval", self.poll_s, self.poll_s > 0, "positive (seconds)"),
                ("stable time", self.stable_s, self.stable_s >= 0, "0 or more seconds"),
                ("preview factor", self.preview_factor, self.preview_factor >= 1, "1 or more")):
            if not ok:
                raise InputError(f"{name} must be {want}, got {value!r}")

    @property
    def preview_path(self) -> Path:
        out = Path(self.mosaic.output)
        return Path(self.preview) if self.preview else out.with_name(out.stem + "_preview.vrt")

    @property
    def preview_footprints(self) -> Path:
        return self.preview_path.with_name(self.preview_path.stem + "_footprints.gpkg")


@dataclass(frozen=True)
class LiveStatus:
    """What the run has done so far (for the progress text)."""

    received: int
    placed: int
    waiting: int
    skipped: int
    refinements: int
    last: str

    def text(self) -> str:
        return (f"{self.received} photos received: {self.placed} placed, {self.waiting} waiting, "
                f"{self.skipped} skipped; {self.refinements} refinements (last: {self.last})")


@dataclass
class LiveState:
    """Everything the loop knows; frame indices follow arrival order."""

    frames: List[Frame] = field(default_factory=list)
    feats: List[Optional[Features]] = field(default_factory=list)  # older frames: light (points spilled)
    spilled: Dict[int, Path] = field(default_factory=dict)  # frame -> .npz of its points and descriptors
    reasons: Dict[int, str] = field(default_factory=dict)  # frames left out (read problems, blur)
    pairs: List[PairMatch] = field(default_factory=list)
    ground: Dict[int, np.ndarray] = field(default_factory=dict)  # placed frames, local ground transforms
    camera: Optional[Camera] = None
    crs: object = None
    origin: np.ndarray = field(default_factory=lambda: np.zeros(2))
    main_size: Optional[Tuple[int, int]] = None
    has_gps: bool = False
    ignored: List[Tuple[str, str]] = field(default_factory=list)  # files the watcher left out
    waited: Dict[str, int] = field(default_factory=dict)  # photo -> arrivals it waited before being placed
    refinements: int = 0
    since_refine: int = 0
    preview: Optional[Preview] = None
    small: Dict[int, str] = field(default_factory=dict)  # reduced copies of the photos (preview tiles)
    stale: List[int] = field(default_factory=list)  # placed frames whose tiles a refinement left behind
    latencies: List[float] = field(default_factory=list)
    refine_s: List[float] = field(default_factory=list)  # duration of each refinement
    footprints_due: bool = False  # the preview footprints layer is behind the placed frames
    full_update_at: float = float("-inf")  # when stale tiles and footprints were last brought up to date

    @property
    def waiting(self) -> List[int]:
        return [f.index for f in self.frames if f.index not in self.reasons and f.index not in self.ground]

    def status(self, last: str) -> LiveStatus:
        return LiveStatus(len(self.frames), len(self.ground), len(self.waiting),
                          len(self.reasons) + len(self.ignored), self.refinements, last)

    def shifted(self) -> Dict[int, np.ndarray]:
        """Ground transforms in the CRS (local origin added)."""
        shift = np.array([[1, 0, self.origin[0]], [0, 1, self.origin[1]], [0, 0, 1.0]])
        return {k: shift @ W for k, W in self.ground.items()}


@dataclass(frozen=True)
class LiveResult:
    """The final (batch) result plus what the live run did."""

    mosaic: MosaicResult
    preview: str
    received: List[str]
    ignored: List[Tuple[str, str]]
    waited: Dict[str, int]
    refinements: int
    latencies: List[float]


def _new_frame(cfg: MosaicConfig, state: LiveState, path: Path) -> Frame:
    """The frame of an arrived photo; the first readable photo sets the image size, CRS and origin."""
    meta, problem = read_frame_meta(path)
    if not problem and state.main_size is None:
        state.main_size = (meta.width, meta.height)
        state.has_gps = meta.has_gps
        if meta.has_gps and cfg.use_gps:
            state.crs = cfg.output_crs() or utm_crs(meta.lon, meta.lat)
            state.origin = np.array([float(v) for v in from_lonlat(state.crs, meta.lon, meta.lat)])
    reason = problem or frame_reason(meta, state.main_size or (0, 0), state.has_gps, cfg.max_tilt_deg)
    xy = None
    if state.crs is not None and meta.has_gps:
        xy = np.array([float(v) for v in from_lonlat(state.crs, meta.lon, meta.lat)]) - state.origin
    h = cfg.height_m if cfg.height_m is not None else meta.relative_alt
    if h is not None and h <= 0 and not reason:
        reason = f"height above ground {h:.1f} m is not positive"
    return Frame(len(state.frames), str(path), meta, xy, h, reason)


def _candidates(cfg: MosaicConfig, state: LiveState, k: int) -> List[int]:
    """Earlier read frames to match frame k with, as pairs_to_match: the last `neighbours` to arrive
    (with GPS only those within overlap reach, and always the last two), plus the `neighbours` nearest
    by GPS within reach among the others (other flight lines), or with none there the `neighbours`
    nearest within three quarters of the footprint's long side (a low sidelap's previous line)."""
    usable = [i for i in range(k) if state.feats[i] is not None]
    recent = usable[-cfg.neighbours:]
    f, cam = state.frames[k], state.camera
    # without a recorded height, the one the latest verified pairs give (matching.height_from_pairs)
    height = f.height or (height_from_pairs(state.pairs[-RECENT_PAIRS:], [g.xy for g in state.frames], cam)
                          if f.xy is not None else None)
    if f.xy is None or not height:
        return recent
    reach, across = overlap_reach(height, cam)

    def dist(i: int) -> float:
        return float(np.hypot(*(state.frames[i].xy - f.xy))) if state.frames[i].xy is not None else np.inf

    near = sorted((dist(i), i) for i in usable if i not in recent and state.frames[i].xy is not None)
    window = [i for i in recent if i in recent[-2:] or dist(i) < reach]
    others = [i for d, i in near if d < reach] or [i for d, i in near if d < across]
    return window + others[:cfg.neighbours]


def _match_new(cfg: MosaicConfig, state: LiveState, k: int) -> int:
    """Verified pairs of frame k with its candidates (index built once on frame k); how many."""
    fk, cam = state.feats[k], state.camera
    if not len(fk.points):
        return 0
    mcfg = cfg.match_config()
    tilted_cfg = replace(mcfg, verify_model="projective") if cfg.model == "similarity" else mcfg

    def tilted(i: int) -> bool:
        return (off_nadir_deg(state.frames[i].meta) or 0.0) > TILTED_DEG

    index = build_index(fk, cfg.method)
    found = [match_pair(k, i, fk, _features(state, i), tilted_cfg if tilted(k) or tilted(i) else mcfg, index,
                        (cam.cx, cam.cy)) for i in _candidates(cfg, state, k)]
    found = [p for p in found if p is not None]
    state.pairs.extend(found)
    return len(found)


def _features(state: LiveState, i: int) -> Features:
    """Frame i's features, read back from its spill file when they left memory."""
    if i not in state.spilled:
        return state.feats[i]
    with np.load(state.spilled[i]) as data:
        return replace(state.feats[i], points=data["points"], descriptors=data["descriptors"])


def spill_old(lcfg: LiveConfig, state: LiveState, k: int) -> None:
    """Bound memory by the window, not the run: the points and descriptors of frames that left the
    recent window (`neighbours` frames behind k) go to a .npz beside the preview tiles, read back only
    when a GPS-near frame of a later line needs them; the point pairs of pairs whose two frames are
    older than the refinement window (no later refinement reads them) are dropped, their scores kept."""
    old = k - max(2, lcfg.mosaic.neighbours)
    folder = tiles_folder(lcfg.preview_path) / "features"
    for i in range(max(0, old - 4), old):
        f = state.feats[i]
        if f is None or i in state.spilled or f.descriptors is None:
            continue
        folder.mkdir(parents=True, exist_ok=True)
        target = folder / f"frame{i:05d}.npz"
        with atomic_path(target) as tmp:
            with open(tmp, "wb") as fh:
                np.savez(fh, points=f.points, descriptors=f.descriptors)
        state.spilled[i] = target
        state.feats[i] = replace(f, points=np.zeros((0, 2)), descriptors=None, thumbnail=np.zeros((0, 0), np.float32))
    window = _window(lcfg, state)[0]
    cut = window[0] if window else 0
    for n, p in enumerate(state.pairs):
        if p.i < cut and p.j < cut and len(p.src) and p.i in state.ground and p.j in state.ground:
            state.pairs[n] = replace(p, src=_EMPTY, dst=_EMPTY, disparity_at=_EMPTY, disparity=_EMPTY)


_EMPTY = np.zeros((0, 2))


def _priors(cfg: MosaicConfig, state: LiveState, members) -> List[placement.Prior]:
    cam = state.camera
    return [placement.Prior(k, (cam.cx, cam.cy), tuple(state.frames[k].xy),
                            max(state.frames[k].meta.rtk_std_lat or 0, state.frames[k].meta.rtk_std_lon or 0)
                            or cfg.gps_sigma_m) for k in members if state.frames[k].xy is not None]


def _seed(cfg: MosaicConfig, state: LiveState, k: int) -> List[int]:
    """First placement: the frames chained to frame k, anchored to their GPS positions once
    SEED_FRAMES are linked (or in pixel space without GPS)."""
    cam = state.camera
    chain = placement.incremental(len(state.frames), state.pairs, k, placement.flip(cam.cx, cam.cy))
    need = SEED_FRAMES if state.crs is not None else 2
    if len(chain) < need:
        return []
    A = anchor(chain, _priors(cfg, state, chain), state.frames, cam)
    if A is None:
        return []
    state.ground.update({i: A @ W for i, W in chain.items()})
    return sorted(chain)


def _chain_waiting(state: LiveState) -> List[int]:
    """Waiting frames placed onto a placed neighbour (best confidence), repeated until none links."""
    added: List[int] = []
    progress = True
    while progress:
        progress = False
        for k in state.waiting:
            links = [p for p in state.pairs if (p.i == k and p.j in state.ground) or (p.j == k and p.i in state.ground)]
            if not links:
                continue
            p = max(links, key=lambda q: q.confidence)
            state.ground[k] = state.ground[p.i] @ p.transform if p.j == k else state.ground[p.j] @ np.linalg.inv(p.transform)
            added.append(k)
            progress = True
    return added


def _window(lcfg: LiveConfig, state: LiveState) -> Tuple[List[int], List[int]]:
    """The frames a refinement re-solves (the last `refine_window` registered) and the older placed
    frames linked to them, held where they are."""
    ready = [f.index for f in state.frames if f.index not in state.reasons and state.feats[f.index] is not None]
    window = ready[-lcfg.refine_window:]
    first = window[0] if window else 0
    held = sorted({i for p in state.pairs for i, j in ((p.i, p.j), (p.j, p.i))
                   if j >= first and i < first and i in state.ground})
    return window, held


def _hold(sol_W: Dict[int, np.ndarray], ground: Dict[int, np.ndarray], held: Sequence[int], cam: Camera) -> np.ndarray:
    """The similarity taking the window's solution onto the held frames (their outline corners)."""
    both = [k for k in held if k in sol_W and k in ground]
    if not both:
        return np.eye(3)
    corners = frame_outline(cam, 1)
    src = np.vstack([transforms.apply(sol_W[k], corners) for k in both])
    dst = np.vstack([transforms.apply(ground[k], corners) for k in both])
    return transforms.similarity_lsq(src, dst)


def _refine(lcfg: LiveConfig, state: LiveState) -> None:
    """The batch placement (similarity refinement, no tilt) over the last `refine_window` frames
    registered plus the older frames linked to them: the cost is bounded by the window, not the run
    (frames still being read are left to the next one; the final mosaic is the batch solve of all).
    With GPS the window is anchored by its own positions (fitting it onto the held frames would chain
    their errors along the flight); without, it is fitted onto the held frames, which stay where they are.
    Window frames it cannot place wait again; the tiles of frames that moved become stale."""
    t = time.perf_counter()
    cfg = replace(lcfg.mosaic, estimate_tilt=False)
    survey = Survey(state.frames, state.crs, state.origin)
    window, held = _window(lcfg, state)
    members = set(window) | set(held)
    usable = [f.index in members for f in state.frames]
    inside = set(window)
    pairs = [p for p in state.pairs if p.i in members and p.j in members and (p.i in inside or p.j in inside)
             and len(p.src)]
    sol = place_frames(cfg, survey, state.camera, pairs, usable, dict(state.reasons))
    if not sol.transforms:
        return
    A = _hold(sol.transforms, state.ground, held, state.camera) if state.crs is None else np.eye(3)
    for k in set(state.ground) & inside - set(sol.transforms):
        state.ground.pop(k)
        if state.preview is not None:
            state.preview.drop(k)
    state.ground.update({k: A @ W for k, W in sol.transforms.items() if k in inside})
    state.refinements += 1
    state.since_refine = 0
    state.refine_s.append(time.perf_counter() - t)
    if state.preview is not None:
        ground = state.shifted()
        state.stale = [k for k in sorted(ground) if state.preview.moved(k, ground[k])]
    log.info("live refinement %d: %d frames placed, %d preview tiles to refresh", state.refinements,
             len(state.ground), len(state.stale))


def update_preview(lcfg: LiveConfig, state: LiveState, ks: Sequence[int], refresh: int,
                   footprints: bool = True) -> None:
    """Tiles of frames `ks` plus up to `refresh` stale tiles (a refinement's moves are spread over the
    next photos, so one photo's latency stays bounded), and (with `footprints`) the preview footprints layer."""
    ground = state.shifted()
    if state.preview is None:
        scales = [placement.local_scale_heading(W, state.camera.cx, state.camera.cy)[0] for W in ground.values()]
        state.preview = Preview(lcfg.preview_path, state.camera, float(np.median(scales)) * lcfg.preview_factor,
                                state.crs.to_wkt() if state.crs is not None else None, lcfg.preview_factor)
    state.stale = [k for k in state.stale if k in ground and k not in ks]
    todo = [k for k in ks if k in ground and state.preview.moved(k, ground[k])] + state.stale[:refresh]
    state.stale = state.stale[refresh:]
    state.preview.update(todo, ground, state.small)
    state.footprints_due = state.footprints_due or bool(todo) or bool(ks)
    if footprints and state.footprints_due:
        reasons = {**state.reasons, **{k: WAITING for k in state.waiting}}
        layers.write_footprints(str(lcfg.preview_footprints), state.frames, ground, state.camera, reasons,
                                state.pairs, state.preview.crs_wkt)
        state.footprints_due = False


def receive(lcfg: LiveConfig, state: LiveState, path: Path) -> Frame:
    """The frame of an arrived photo, appended in arrival order (a read problem becomes its reason)."""
    cfg = lcfg.mosaic
    frame = _new_frame(cfg, state, path)
    state.frames.append(frame)
    state.feats.append(None)
    if not frame.usable:
        state.reasons[frame.index] = frame.skip_reason
        log.warning("%s skipped: %s", frame.name, frame.skip_reason)
    elif state.camera is None:
        state.camera = resolve_camera(frame.meta, cfg.camera_file, cfg.hfov_deg)
    return frame


def read_photo(lcfg: LiveConfig, camera: Camera, frame: Frame) -> Tuple[Features, str]:
    """Features at the registration resolution and the reduced copy for the preview tiles: the work on
    one photo that needs no other frame (so it runs ahead, on worker threads)."""
    cfg = lcfg.mosaic
    feats = extract(frame.path, camera, cfg.method, cfg.megapixels, cfg.max_keypoints)
    small = reduce_photo(frame.path, camera, lcfg.preview_factor, reduced_path(lcfg.preview_path, frame.index))
    return feats, str(small)


def register(lcfg: LiveConfig, state: LiveState, k: int, feats: Features, small: str,
             defer: bool = False) -> List[int]:
    """Match frame k with its candidates, place it (and the waiting frames it links) and update the
    preview (with `defer`, as photos are waiting, only the new tiles); returns the frames placed."""
    cfg = lcfg.mosaic
    state.feats[k] = feats
    state.small[k] = small
    _match_new(cfg, state, k)
    spill_old(lcfg, state, k)
    before = set(state.waiting) - {k}
    placed = _chain_waiting(state) if state.ground else _seed(cfg, state, k)
    for i in placed:
        if i in before:
            state.waited[state.frames[i].name] = len(state.frames) - 1 - i
    if not placed:
        return []
    state.since_refine += len(placed)
    if state.since_refine >= lcfg.refine_every or state.refinements == 0:
        _refine(lcfg, state)
    update_preview(lcfg, state, placed, 0 if defer else lcfg.refresh_per_photo, footprints=not defer)
    return placed


def add_photo(lcfg: LiveConfig, state: LiveState, path: Path) -> List[int]:
    """Register one arrived photo (and the waiting frames it links); returns the frames placed."""
    frame = receive(lcfg, state, path)
    if not frame.usable:
        return []
    return register(lcfg, state, frame.index, *read_photo(lcfg, state.camera, frame))


def _register_next(lcfg: LiveConfig, state: LiveState, item: Tuple[Frame, float, Optional[Future]], backlog: bool,
                   clock: Callable[[], float], on_update: Optional[Callable[[LiveStatus], None]]) -> None:
    """Register the next photo in arrival order once read (a photo that cannot be read is skipped);
    its latency runs from its arrival to its preview tile. With a `backlog` of photos behind it, stale
    tiles and the footprints layer are brought up to date only every FULL_UPDATE_S."""
    frame, arrived, future = item
    if future is not None:
        defer = backlog and clock() - state.full_update_at < FULL_UPDATE_S
        try:
            register(lcfg, state, frame.index, *future.result(), defer=defer)
            if not defer:
                state.full_update_at = clock()
        except FileFormatError as exc:
            state.reasons[frame.index] = str(exc)
            log.warning("%s skipped: %s", frame.name, exc)
        state.latencies.append(clock() - arrived)
    if on_update is not None:
        on_update(state.status(frame.name))


def run_live(lcfg: LiveConfig, monitor: Optional[Monitor] = None,
             on_update: Optional[Callable[[LiveStatus], None]] = None,
             clock: Callable[[], float] = time.monotonic, sleep: Callable[[float], None] = time.sleep) -> LiveResult:
    """Watch the folder and grow the preview until no photo arrived for `idle_timeout_s` (or cancel),
    then write the final mosaic, footprints and report by the batch stages on the photos received."""
    mon = as_monitor(monitor)
    cfg = lcfg.mosaic
    for message in cfg.ignored_options():
        log.warning(message)
    watcher = FolderWatcher(Path(cfg.images), lcfg.stable_s)
    state = LiveState()
    queue: deque = deque()  # (frame, arrival time, future of read_photo or None), in arrival order
    last = clock()
    pool = ThreadPoolExecutor(max(1, cfg.workers), thread_name_prefix="live-read")
    try:
        while not mon.cancelled():
            arrived = watcher.poll(clock())
            state.ignored.extend((p.name, r) for p, r in arrived.skipped)
            for path in arrived.photos:
                frame = receive(lcfg, state, path)
                future = pool.submit(read_photo, lcfg, state.camera, frame) if frame.usable else None
                queue.append((frame, clock(), future))
            registered = False
            while queue and (queue[0][2] is None or queue[0][2].done()) and not mon.cancelled():
                item = queue.popleft()
                _register_next(lcfg, state, item, bool(queue), clock, on_update)
                registered = True
            if arrived.photos or watcher.pending or queue or registered:  # idle counts from the last work
                last = clock()
                if queue and queue[0][2] is not None:
                    wait([queue[0][2]], timeout=lcfg.poll_s)
            elif clock() - last >= lcfg.idle_timeout_s:
                break
            elif state.stale or state.footprints_due:
                update_preview(lcfg, state, [], lcfg.refresh_per_photo)
            else:
                sleep(lcfg.poll_s)
    finally:
        pool.shutdown(wait=True, cancel_futures=True)
        remove_reduced(lcfg.preview_path)
    received = sorted((f.path for f in state.frames), key=lambda p: Path(p).name)
    if not received:
        raise InputError(f"no photo arrived in {cfg.images} within {lcfg.idle_timeout_s:g} s")
    live = {"preview": str(lcfg.preview_path), "received": len(received), "refinements": state.refinements,
            "ignored_files": [{"file": n, "reason": r} for n, r in state.ignored],
            "waited": [{"file": n, "photos": w} for n, w in state.waited.items()]}
    log.info("live run ends after %d photos (%d placed live, %d refinements): final mosaic by the batch stages",
             len(received), len(state.ground), state.refinements)
    result = build_orthomosaic(cfg, Monitor(mon.progress), paths=received, report_extra={"live": live})
    return LiveResult(result, str(lcfg.preview_path), [Path(p).name for p in received], state.ignored,
                      state.waited, state.refinements, state.latencies)
