"""Compositing: seams (computed at a low seam resolution), gain compensation, blending, and a
GeoTIFF written strip by strip so memory stays bounded."""
from __future__ import annotations

import logging
import math
import threading
from collections import OrderedDict, deque
from concurrent.futures import Future, ThreadPoolExecutor
from dataclasses import dataclass, replace
from pathlib import Path
from typing import TYPE_CHECKING, Dict, Optional, Sequence

import cv2
import numpy as np

from . import transforms
from ..camera.model import Camera
from .blend import FeatherBlend, MultiBandBlend, bands_for, feather_weight, margin_rows
from .features import THUMB, decode_factor, read_rgb
from .gains import GAINS, Overlap, Photometry, estimate_photometry, radius2
from .seamgrid import SeamFrame, SeamOptions, nearest_labels, neighbour_pairs, poly_mask, seam_factor
from .seams import SEAM_METHODS, above_ground
from .seams import seam_labels as seam_grid
from .terrain import HeightField
from ..io.raster import finish_geotiff
from ..fileio import atomic_path
from ..progress import Monitor, as_monitor

if TYPE_CHECKING:
    from .placement import SurfaceProjection

log = logging.getLogger(__name__)

STRIP = 512
GDAL_CACHE_BYTES = 128 * 2 ** 20  # rasterio hands GDAL_CACHEMAX to GDALSetCacheMax64: bytes


@dataclass(frozen=True)
class OutputGrid:
    """North-up output grid: pixel (col, row) centre = (x0 + (col + .5) gsd, y0 - (row + .5) gsd)."""

    x0: float
    y0: float
    gsd: float
    cols: int
    rows: int

    @property
    def ground_to_pixel(self) -> np.ndarray:
        g = self.gsd
        return np.array([[1 / g, 0, -self.x0 / g - 0.5], [0, -1 / g, self.y0 / g - 0.5], [0, 0, 1.0]])

    @property
    def affine(self):
        from rasterio.transform import Affine

        return Affine(self.gsd, 0.0, self.x0, 0.0, -self.gsd, self.y0)


@dataclass(frozen=True)
class PlacedFrame:
    """A frame to composite: `to_mosaic` maps its undistorted pixels to mosaic pixels over the
    reference plane (seams, extents); `surface`, when terrain is modelled, maps ground points to
    its pixels over the height field and is what the pixels are sampled through."""

    index: int
    path: str
    to_mosaic: np.ndarray
    gain: float = 1.0
    surface: Optional["SurfaceProjection"] = None


def frame_outline(camera: Camera, samples: int = 8) -> np.ndarray:
    """Border of the undistorted frame (undistorted pixels), sampled along each edge."""
    w, h = camera.width - 1, camera.height - 1
    s = np.linspace(0, 1, samples, endpoint=False)
    raw = np.concatenate([np.c_[s * w, np.zeros_like(s)], np.c_[np.full_like(s, w), s * h],
                          np.c_[w - s * w, np.full_like(s, h)], np.c_[np.zeros_like(s), h - s * h]])
    return camera.undistort_pixels(raw)


def grid_for(frames: Sequence[np.ndarray], camera: Camera, gsd: float, margin_px: int = 2) -> OutputGrid:
    """Smallest north-up grid at `gsd` covering every frame (ground transforms W_i)."""
    outline = frame_outline(camera)
    pts = np.concatenate([transforms.apply(W, outline) for W in frames])
    x0, y1 = pts.min(0) - margin_px * gsd
    x1, y0 = pts.max(0) + margin_px * gsd
    x0, y0 = math.floor(x0 / gsd) * gsd, math.ceil(y0 / gsd) * gsd
    cols, rows = int(math.ceil((x1 - x0) / gsd)), int(math.ceil((y0 - y1) / gsd))
    return OutputGrid(float(x0), float(y0), gsd, max(cols, 1), max(rows, 1))


def estimate_gains(n: int, overlaps: Sequence[tuple], sigma_n: float = 10.0, sigma_g: float = 0.1) -> np.ndarray:
    """OpenCV-stitcher style gain compensation from mean intensities in pairwise overlaps.

    `overlaps` holds (i, j, count, mean_i, mean_j)."""
    A = np.zeros((n, n))
    b = np.zeros(n)
    for i, j, c, mi, mj in overlaps:
        A[i, i] += c * (mi * mi / sigma_n ** 2 + 1 / sigma_g ** 2)
        A[j, j] += c * (mj * mj / sigma_n ** 2 + 1 / sigma_g ** 2)
        A[i, j] -= c * mi * mj / sigma_n ** 2
        A[j, i] -= c * mi * mj / sigma_n ** 2
        b[i] += c / sigma_g ** 2
        b[j] += c / sigma_g ** 2
    free = np.diag(A) == 0
    A[free, free] = 1.0
    b[free] = 1.0
    return np.linalg.solve(A, b)


def pair_gains(pairs: Sequence, feats: Sequence, W, n: int) -> np.ndarray:
    """Gains of the `n` frames from the mean thumbnail brightness of both sides of every pair
    between placed frames (`W`), sampled at the pair's matched points."""
    overlaps = []
    for p in pairs:
        if p.i not in W or p.j not in W:
            continue
        vals = []
        for k, pts in ((p.i, p.dst), (p.j, p.src)):
            q = ((pts + 0.5) * THUMB - 0.5).astype(np.float32)
            s = cv2.remap(feats[k].thumbnail, q[:, 0].reshape(-1, 1), q[:, 1].reshape(-1, 1), cv2.INTER_LINEAR)
            vals.append(float(np.mean(s)))
        overlaps.append((p.i, p.j, len(p.src), vals[0], vals[1]))
    return estimate_gains(n, overlaps)


def _seam_frames(frames: Sequence[PlacedFrame], camera: Camera, low: OutputGrid, f: int):
    """Outline, centre and nadir of each frame on the seam grid (`low`, `f` output px per cell)."""
    A = np.array([[1 / f, 0, 0.5 / f - 0.5], [0, 1 / f, 0.5 / f - 0.5], [0, 0, 1.0]])
    outline = frame_outline(camera)
    centre = np.array([[camera.cx, camera.cy]])
    out = []
    for fr in frames:
        H = A @ fr.to_mosaic
        c = transforms.apply(H, centre)[0]
        nadir = c if fr.surface is None else transforms.apply(low.ground_to_pixel, fr.surface.pose[None, :2])[0]
        out.append(SeamFrame(transforms.apply(H, outline), c, nadir))
    return out, A


@dataclass(frozen=True)
class SeamGrid:
    """The low seam grid (`f` output px per cell), the frames on it and the map from output to it."""

    low: OutputGrid
    f: int
    frames: list
    to_low: np.ndarray


def seam_grid_for(frames: Sequence[PlacedFrame], camera: Camera, grid: OutputGrid,
                  target_px: float = 1.5e6) -> SeamGrid:
    f = seam_factor(grid.cols, grid.rows, target_px)
    low = OutputGrid(grid.x0, grid.y0, grid.gsd * f, int(math.ceil(grid.cols / f)), int(math.ceil(grid.rows / f)))
    sframes, A = _seam_frames(frames, camera, low, f)
    return SeamGrid(low, f, sframes, A)


def photometry_for(frames: Sequence[PlacedFrame], camera: Camera, sg: SeamGrid, gains: str = GAINS.default,
                   samples: int = 400) -> Photometry:
    """`frame`: the frames' own gains. `channels`: per-channel gains and the lens falloff, fitted on
    `samples` points of each neighbouring pair's overlap on the seam grid (gains.estimate_photometry)."""
    GAINS.validate(gains)
    n = max(fr.index for fr in frames) + 1
    scalar = np.ones(n)
    for fr in frames:
        scalar[fr.index] = fr.gain
    if gains == "frame":
        return Photometry.scalar(scalar)
    shape = (sg.low.rows, sg.low.cols)
    labels = nearest_labels(sg.frames, shape, "centre")
    cache = _FrameCache(size=8, shrink=sg.f)
    rng = np.random.default_rng(0)
    overlaps = []
    for a, b in neighbour_pairs(labels):
        win = _overlap_window(sg.frames[a], sg.frames[b], shape)
        if win is None:
            continue
        both = poly_mask(sg.frames[a].outline, *win) & poly_mask(sg.frames[b].outline, *win)
        rr, cc = np.nonzero(both)
        if len(rr) < 20:
            continue
        pick = rng.choice(len(rr), min(samples, len(rr)), replace=False)
        rows, cols = rr[pick] + win[0], cc[pick] + win[2]
        looks = [_look(camera, frames[k], sg, cache, rows, cols) for k in (a, b)]
        overlaps.append(Overlap(frames[a].index, frames[b].index, looks[0][0], looks[1][0], looks[0][1], looks[1][1]))
    phot = estimate_photometry(n, overlaps)
    g = phot.gains[[fr.index for fr in frames]]
    log.info("gain compensation per channel from %d pairs: gains %.2f to %.2f, corners brightened x%.2f",
             len(overlaps), float(g.min()), float(g.max()), float(Photometry(np.ones((1, 3)), phot.falloff)
                                                               .correction(0, np.ones(1))[0, 0]))
    return phot


def _overlap_window(a: SeamFrame, b: SeamFrame, shape):
    """Seam-grid window (r0, r1, c0, c1) where the bounding boxes of frames a and b meet, or None."""
    lo = np.maximum(np.floor(a.outline.min(0)), np.floor(b.outline.min(0)))
    hi = np.minimum(np.ceil(a.outline.max(0)), np.ceil(b.outline.max(0))) + 1
    c0, r0 = np.maximum(lo, 0).astype(int)
    c1, r1 = np.minimum(hi, [shape[1], shape[0]]).astype(int)
    return (int(r0), int(r1), int(c0), int(c1)) if r1 > r0 and c1 > c0 else None


def _look(camera: Camera, fr: PlacedFrame, sg: SeamGrid, cache, rows: np.ndarray, cols: np.ndarray):
    """Raw colours (m x 3 float64) of frame `fr` at seam-grid cells (rows, cols) and their squared radii."""
    low_fr = replace(fr, to_mosaic=sg.to_low @ fr.to_mosaic)
    mu, mv = _raw_pixels(camera, low_fr, sg.low, rows.astype(np.float64), cols.astype(np.float64))
    img = cache.get(fr.path)
    sx, sy = img.shape[1] / camera.width, img.shape[0] / camera.height
    px = cv2.remap(img, ((mu + 0.5) * sx - 0.5).reshape(-1, 1), ((mv + 0.5) * sy - 0.5).reshape(-1, 1),
                   cv2.INTER_LINEAR, borderMode=cv2.BORDER_REPLICATE).reshape(-1, 3)
    return px.astype(np.float64), radius2(mu, mv, camera.cx, camera.cy, camera.width, camera.height)


def seam_labels(frames: Sequence[PlacedFrame], camera: Camera, sg: SeamGrid, phot: Photometry,
                method: str = "voronoi", options: SeamOptions = SeamOptions(), workers: int = 1) -> np.ndarray:
    """Owner frame of every seam-grid pixel (-1 = none, see `seams`), the frames' colours compensated
    by `phot`. `graphcut` and `dp` search on a grid of at least `options.search_m` (buildings are
    metres wide; the cost falls with the square of the cell) and their labels are repeated onto the
    seam grid. Each frame is sampled once over its box on the search grid (a bounded LRU of them,
    so memory stays flat) and the height above ground once over the grid: the search only slices them."""
    step = max(1, int(round(options.search_m / sg.low.gsd)))
    if SEAM_METHODS.get(method) is None or step == 1:
        return _search(frames, camera, sg, phot, method, options, workers)
    coarse = _search(frames, camera, _coarser(frames, camera, sg, step), phot, method, options, workers)
    labels = np.repeat(np.repeat(coarse, step, axis=0), step, axis=1)[:sg.low.rows, :sg.low.cols]
    # the coarse cells lie inside their frames (eroded outlines); the rim they leave goes to the nearest nadir
    rim = labels < 0
    labels[rim] = nearest_labels(sg.frames, labels.shape, "nadir")[rim]
    return labels


def _coarser(frames: Sequence[PlacedFrame], camera: Camera, sg: SeamGrid, step: int) -> SeamGrid:
    """The seam grid coarsened `step` times each way."""
    low = replace(sg.low, gsd=sg.low.gsd * step, cols=int(math.ceil(sg.low.cols / step)),
                  rows=int(math.ceil(sg.low.rows / step)))
    sframes, A = _seam_frames(frames, camera, low, sg.f * step)
    return SeamGrid(low, sg.f * step, sframes, A)


def _search(frames: Sequence[PlacedFrame], camera: Camera, sg: SeamGrid, phot: Photometry, method: str,
            options: SeamOptions, workers: int = 1) -> np.ndarray:
    """seams.seam_labels on `sg`, with the frames' looks and the surface's height above ground."""
    low = sg.low
    looks = _SeamLooks(frames, camera, sg, phot)
    relief: dict = {}
    lock = threading.Lock()

    def heights(k, r0, r1, c0, c1):
        sp = frames[k].surface
        if sp is None:
            return None
        hf = sp.heights
        key = (hf.x0, hf.y0, hf.cell, hf.z.shape, hf.z.tobytes())  # frames carry copies of one surface
        with lock:
            if key not in relief:
                relief[key] = _on_grid(above_ground(hf), low)
        return relief[key][r0:r1, c0:c1]

    return seam_grid(sg.frames, (low.rows, low.cols), method, looks.window, heights, options, low.gsd, workers)


def _on_grid(hf: HeightField, grid: OutputGrid) -> np.ndarray:
    """hf.at every cell centre of `grid` (float32): both grids are north-up, so the bilinear
    interpolation splits into one weight matrix along the rows and one along the columns."""

    def weights(t: np.ndarray, n: int) -> np.ndarray:
        t = np.clip(t, 0.0, n - 1.0)  # beyond the grid: its edge values, as map_coordinates' "nearest"
        i0 = np.minimum(np.floor(t).astype(int), max(n - 2, 0))
        w = np.zeros((len(t), n))
        w[np.arange(len(t)), i0] = 1.0 - (t - i0)
        w[np.arange(len(t)), np.minimum(i0 + 1, n - 1)] += t - i0
        return w

    cols = (grid.x0 + (np.arange(grid.cols) + 0.5) * grid.gsd - hf.x0) / hf.cell - 0.5
    rows = (hf.y0 - (grid.y0 - (np.arange(grid.rows) + 0.5) * grid.gsd)) / hf.cell - 0.5
    return (weights(rows, hf.z.shape[0]) @ hf.z @ weights(cols, hf.z.shape[1]).T).astype(np.float32)


class _SeamLooks:
    """Compensated colours of frames on the seam grid, each sampled once over its box (LRU of `size`)."""

    def __init__(self, frames: Sequence[PlacedFrame], camera: Camera, sg: SeamGrid, phot: Photometry,
                 size: int = 48) -> None:
        self.frames, self.camera, self.sg, self.phot, self.size = frames, camera, sg, phot, size
        self.decoded = _FrameCache(size=4, shrink=sg.f)
        self.items: "OrderedDict[int, Future]" = OrderedDict()
        self.lock = threading.Lock()

    def _look(self, k: int):
        """(top-left, colours) of frame k over its box; thread-safe, each frame sampled once while kept."""
        with self.lock:
            fut = self.items.get(k)
            mine = fut is None
            if mine:
                fut = self.items[k] = Future()
            else:
                self.items.move_to_end(k)
        if mine:
            try:
                fut.set_result(self._sampled(k))
            except BaseException as e:
                fut.set_exception(e)
                raise
            with self.lock:
                while len(self.items) > self.size:
                    self.items.popitem(last=False)
        return fut.result()

    def _sampled(self, k: int):
        sg, camera = self.sg, self.camera
        r0, r1, c0, c1 = sg.frames[k].box((sg.low.rows, sg.low.cols))
        fr = replace(self.frames[k], to_mosaic=sg.to_low @ self.frames[k].to_mosaic)
        mu, mv = _source_maps(camera, fr, sg.low, r0, r1, c0, c1, step=8)
        img = self.decoded.get(fr.path)
        sx, sy = img.shape[1] / camera.width, img.shape[0] / camera.height
        px = cv2.remap(img, (mu + 0.5) * sx - 0.5, (mv + 0.5) * sy - 0.5, cv2.INTER_LINEAR,
                       borderMode=cv2.BORDER_REPLICATE)
        factor = _factor(camera, self.phot, fr.index, mu, mv)
        if factor.ndim == 1:  # one gain per channel: cv2 scales the channels in one pass, as np.multiply
            look = cv2.multiply(px.astype(np.float32), tuple(float(g) for g in factor) + (0.0,) * (4 - len(factor)))
        else:
            look = np.multiply(px, factor, dtype=np.float32)
        look.flags.writeable = False
        return (r0, c0), look

    def window(self, k: int, r0: int, r1: int, c0: int, c1: int) -> np.ndarray:
        """Frame k's colours (float32, to read only) over seam-grid window [r0, r1) x [c0, c1); 0 off its box."""
        (br, bc), img = self._look(k)
        if br <= r0 and bc <= c0 and r1 <= br + img.shape[0] and c1 <= bc + img.shape[1]:
            return img[r0 - br:r1 - br, c0 - bc:c1 - bc]  # read-only: no copy
        out = np.zeros((r1 - r0, c1 - c0, 3), np.float32)
        a0, a1 = max(r0, br), min(r1, br + img.shape[0])
        b0, b1 = max(c0, bc), min(c1, bc + img.shape[1])
        if a0 < a1 and b0 < b1:
            out[a0 - r0:a1 - r0, b0 - c0:b1 - c0] = img[a0 - br:a1 - br, b0 - bc:b1 - bc]
        return out


def _factor(camera: Camera, phot: Photometry, k: int, mu: np.ndarray, mv: np.ndarray) -> np.ndarray:
    """Compensation factors (h x w x 3, or one per channel without falloff) of frame k at raw pixels (mu, mv)."""
    a, b = phot.falloff
    if a == 0.0 and b == 0.0:  # the radii are not needed: the frame's gains alone
        return phot.gains[k].astype(np.float32)
    return phot.correction(k, radius2(mu, mv, camera.cx, camera.cy, camera.width, camera.height))


def frame_reductions(frames: Sequence[PlacedFrame], camera: Camera) -> Dict[str, int]:
    """Decode reduction (1, 2, 4, 8) of each frame for the output grid: the frame pixels one output
    pixel spans along its finest direction, at the frame's corners and centre (tilted frames vary).
    At the frames' own GSD it is 1 (full decode); at a coarser output GSD the JPEG is decoded smaller."""
    pts = np.r_[frame_outline(camera, 1), [[camera.cx, camera.cy]]]
    out = {}
    for fr in frames:
        span = min(_frame_px_per_output_px(fr.to_mosaic, p) for p in pts)
        out[fr.path] = decode_factor(span)
    return out


def _frame_px_per_output_px(H: np.ndarray, p: np.ndarray) -> float:
    """Frame pixels per output pixel along the direction where the frame is sampled most finely, at `p`:
    the inverse of the largest singular value of the Jacobian of H (frame -> output) there."""
    x, y = p
    w = H[2, 0] * x + H[2, 1] * y + H[2, 2]
    u, v = (H[0, 0] * x + H[0, 1] * y + H[0, 2]) / w, (H[1, 0] * x + H[1, 1] * y + H[1, 2]) / w
    J = np.array([[H[0, 0] - u * H[2, 0], H[0, 1] - u * H[2, 1]], [H[1, 0] - v * H[2, 0], H[1, 1] - v * H[2, 1]]]) / w
    return float(1.0 / np.linalg.svd(J, compute_uv=False)[0])


class _FrameCache:
    """Bounded, thread-safe LRU of decoded frames (memory stays flat as the survey grows), shrunk
    `shrink` times, or decoded at 1/`reduce[path]` (see `frame_reductions`)."""

    def __init__(self, size: int = 16, shrink: int = 1, reduce: Optional[Dict[str, int]] = None) -> None:
        self.size = size
        self.shrink = shrink
        self.reduce = reduce or {}
        self.items: "OrderedDict[str, np.ndarray]" = OrderedDict()
        self.lock = threading.Lock()

    def get(self, path: str) -> np.ndarray:
        with self.lock:
            if path in self.items:
                self.items.move_to_end(path)
                return self.items[path]
            d = self.reduce.get(path, decode_factor(self.shrink))
            img = read_rgb(path, d)
            if self.shrink > d:
                h, w = img.shape[:2]
                img = cv2.resize(img, (max(1, round(w * d / self.shrink)), max(1, round(h * d / self.shrink))),
                                 interpolation=cv2.INTER_AREA)
            self.items[path] = img
            if len(self.items) > self.size:
                self.items.popitem(last=False)
            return img


def _source_maps(camera: Camera, fr: PlacedFrame, grid: OutputGrid, r0: int, r1: int, c0: int, c1: int,
                 step: int = 8):
    """Raw (distorted) frame pixel of every output pixel in the window, via undistorted pixels.

    The mapping is smooth, so it is evaluated every `step` pixels and bilinearly upsampled
    (error well below 0.01 px for lens distortion at frame scale)."""
    h, w = r1 - r0, c1 - c0
    gh, gw = (h - 1) // step + 2, (w - 1) // step + 2
    mu, mv = _exact_maps(camera, fr, grid, r0 + step * np.arange(gh), c0 + step * np.arange(gw))
    gx, gy = np.meshgrid(np.arange(w, dtype=np.float32) / step, np.arange(h, dtype=np.float32) / step)
    return (cv2.remap(mu, gx, gy, cv2.INTER_LINEAR, borderMode=cv2.BORDER_REPLICATE),
            cv2.remap(mv, gx, gy, cv2.INTER_LINEAR, borderMode=cv2.BORDER_REPLICATE))


def _exact_maps(camera: Camera, fr: PlacedFrame, grid: OutputGrid, rows: np.ndarray, cols: np.ndarray):
    yy, xx = np.meshgrid(rows.astype(np.float64), cols.astype(np.float64), indexing="ij")
    return _raw_pixels(camera, fr, grid, yy, xx)


def _raw_pixels(camera: Camera, fr: PlacedFrame, grid: OutputGrid, yy: np.ndarray, xx: np.ndarray):
    """Raw (distorted) frame pixels (float32) of output pixel centres at rows `yy`, columns `xx`."""
    if fr.surface is not None:
        u, v = fr.surface.pixels(grid.x0 + (xx + 0.5) * grid.gsd, grid.y0 - (yy + 0.5) * grid.gsd)
    else:
        inv = np.linalg.inv(fr.to_mosaic)
        q = inv[0, 0] * xx + inv[0, 1] * yy + inv[0, 2], inv[1, 0] * xx + inv[1, 1] * yy + inv[1, 2]
        w = inv[2, 0] * xx + inv[2, 1] * yy + inv[2, 2]
        u, v = q[0] / w, q[1] / w
    xn = (u - camera.cx - camera.skew * (v - camera.cy) / camera.fy) / camera.fx
    yn = (v - camera.cy) / camera.fy
    mu, mv = camera.distort_normalized(xn, yn)
    return mu.astype(np.float32), mv.astype(np.float32)


def composite(frames: Sequence[PlacedFrame], camera: Camera, grid: OutputGrid, path: Path, crs_wkt: Optional[str],
              feather_px: int = 24, overviews: bool = True, cog: bool = False,
              monitor: Optional[Monitor] = None, workers: int = 2, seams: str = "voronoi",
              blend: str = "feather", gains: str = GAINS.default) -> np.ndarray:
    """Blend frames (sampled raw through `camera`) into an RGBA GeoTIFF written strip by strip;
    seams by `seams` (seams.SEAM_METHODS), blending by `blend` (blend.BLENDS), gain compensation
    by `gains` (gains.GAINS). Returns the low-res seam labels."""
    import rasterio
    from rasterio.enums import ColorInterp
    from rasterio.windows import Window

    mon = as_monitor(monitor)
    sg = seam_grid_for(frames, camera, grid)
    phot = photometry_for(frames, camera, sg, gains)
    labels, f = seam_labels(frames, camera, sg, phot, seams, workers=max(1, workers)), sg.f
    mon.step(0.1)
    cache = _FrameCache(reduce=frame_reductions(frames, camera))
    profile = dict(driver="GTiff", width=grid.cols, height=grid.rows, count=4, dtype="uint8",
                   transform=grid.affine, tiled=True, blockxsize=512, blockysize=512, compress="deflate",
                   predictor=2, zlevel=1, photometric="RGB", BIGTIFF="IF_SAFER", num_threads=str(max(1, workers)))
    if crs_wkt:
        profile["crs"] = crs_wkt
    mix = _StripBlend(blend, feather_px, phot)
    # GDAL's block cache defaults to 5% of RAM and grows with the raster; a fixed cap keeps memory flat
    with rasterio.Env(GDAL_CACHEMAX=GDAL_CACHE_BYTES), atomic_path(path) as tmp:
        with rasterio.open(tmp, "w", **profile) as dst:
            dst.colorinterp = [ColorInterp.red, ColorInterp.green, ColorInterp.blue, ColorInterp.alpha]
            n_strips = int(math.ceil(grid.rows / STRIP))

            def strip(s):
                mon.check()
                r0, r1 = s * STRIP, min(grid.rows, (s + 1) * STRIP)
                return r0, _composite_strip(frames, camera, labels, f, r0, r1, grid, mix, cache)

            # strips composed in parallel (numpy/OpenCV release the GIL), written in order in this thread
            for s, (r0, out) in enumerate(_bounded_map(strip, range(n_strips), max(1, workers))):
                dst.write(out, window=Window(0, r0, grid.cols, out.shape[1]))
                mon.step(0.1 + (s + 1) / n_strips * (0.8 if overviews else 0.9))
        finish_geotiff(tmp, overviews=overviews, cog=cog, workers=workers)
    mon.step(1.0)
    return labels


def composite_tile(frames: Sequence[PlacedFrame], camera: Camera, grid: OutputGrid, labels: np.ndarray, f: int,
                   phot: Photometry, window: tuple, feather_px: int = 24, blend: str = "feather") -> np.ndarray:
    """RGBA (4, rows, cols) of output `window` (r0, r1, c0, c1): the pixels composite() writes there, from
    the seam `labels` (`f` output px per cell) and photometry computed once by the caller. The strips
    are composited on the grid cut to the window's columns plus the blend's context (a cluster
    worker's share of the mosaic)."""
    r0, r1, c0, c1 = window
    mix = _StripBlend(blend, feather_px, phot)
    s0, s1 = max(0, (c0 - mix.margin) // f * f), min(grid.cols, c1 + mix.margin)
    sub = replace(grid, x0=grid.x0 + s0 * grid.gsd, cols=s1 - s0)
    shift = np.array([[1.0, 0, -s0], [0, 1, 0], [0, 0, 1]])
    moved = [replace(fr, to_mosaic=shift @ fr.to_mosaic) for fr in frames]
    cut = labels[:, s0 // f: int(math.ceil(s1 / f))]
    cache = _FrameCache()
    strips = [_composite_strip(moved, camera, cut, f, a, min(r1, a + STRIP), sub, mix, cache)
              for a in range(r0, r1, STRIP)]
    return np.concatenate(strips, axis=1)[:, :, c0 - s0: c1 - s0]


@dataclass(frozen=True)
class _StripBlend:
    """The blending of every strip: `feather` or `multiband`, its band and context rows."""

    kind: str
    feather_px: int
    phot: Photometry

    @property
    def band(self) -> int:
        return max(1, int(self.feather_px))

    @property
    def margin(self) -> int:
        return margin_rows(self.kind, self.feather_px)


def _bounded_map(fn, items, workers: int):
    """`map` over a thread pool yielding results in order, with at most `workers + 1` tasks in flight
    (`Executor.map` submits everything at once, so finished strips would pile up in memory)."""
    pending: deque = deque()
    with ThreadPoolExecutor(workers) as ex:
        for item in items:
            pending.append(ex.submit(fn, item))
            if len(pending) > workers:
                yield pending.popleft().result()
        while pending:
            yield pending.popleft().result()


def _composite_strip(frames, camera, labels, f, r0, r1, grid, mix: _StripBlend, cache) -> np.ndarray:
    """RGBA (4, rows, cols) of output rows [r0, r1): the owning frames blended by `mix`, which sees
    `mix.margin` rows of context above and below."""
    cols, m = grid.cols, mix.margin
    e0, e1 = max(0, r0 - m), min(grid.rows, r1 + m)
    lr0, lr1 = e0 // f, min(labels.shape[0], (e1 - 1) // f + 1)
    low = labels[lr0:lr1]
    up = np.repeat(np.repeat(low, f, axis=0), f, axis=1)[e0 - lr0 * f: e1 - lr0 * f, :cols]
    top, rows = r0 - e0, r1 - r0
    feather = mix.kind == "feather"
    acc = FeatherBlend(rows, cols) if feather else MultiBandBlend(e1 - e0, cols, bands_for(mix.feather_px))
    for idx in np.unique(low[low >= 0]):
        fr = frames[idx]
        _, cols_l = np.nonzero(low == idx)
        b0, b1 = max(0, cols_l.min() * f - m), min(cols, (cols_l.max() + 1) * f + m)
        mask = up[:, b0:b1] == idx
        if feather:
            weight = feather_weight(mask, mix.band, top, rows)
            hit = np.nonzero(weight.max(axis=1) > 1e-3)[0]
            if not len(hit):
                continue
            a0, a1 = int(hit[0]), int(hit[-1]) + 1
            px, valid = _sample(camera, fr, grid, r0 + a0, r0 + a1, b0, b1, cache, mix.phot)
            acc.add(px, weight[a0:a1] * valid, a0, b0)
        else:
            hit = np.nonzero(mask.any(axis=1))[0]
            a0, a1 = max(0, int(hit[0]) - m), min(e1 - e0, int(hit[-1]) + 1 + m)
            px, valid = _sample(camera, fr, grid, e0 + a0, e0 + a1, b0, b1, cache, mix.phot)
            acc.add(px, valid * mask[a0:a1], a0, b0)
    rgb, ok = acc.result()
    if not feather:
        rgb, ok = rgb[top:top + rows], ok[top:top + rows]
    out = np.zeros((4, rows, cols), np.uint8)
    out[:3] = rgb.transpose(2, 0, 1)
    out[3] = np.where(ok, 255, 0)
    out[:3, ~ok] = 0
    return out


def _sample(camera: Camera, fr: PlacedFrame, grid: OutputGrid, r0: int, r1: int, c0: int, c1: int, cache,
            phot: Photometry):
    """Compensated colours (float32, by `phot`) of frame `fr` over output window [r0, r1) x [c0, c1),
    raw pixels sampled through `camera`, and where they fall inside the frame (float32 0/1)."""
    mu, mv = _source_maps(camera, fr, grid, r0, r1, c0, c1)
    valid = ((mu >= 0) & (mv >= 0) & (mu <= camera.width - 1) & (mv <= camera.height - 1)).astype(np.float32)
    img = cache.get(fr.path)
    su, sv = mu, mv
    if img.shape[1] != camera.width or img.shape[0] != camera.height:  # decoded at reduced size
        sx, sy = img.shape[1] / camera.width, img.shape[0] / camera.height
        su, sv = (mu + 0.5) * sx - 0.5, (mv + 0.5) * sy - 0.5
    px = cv2.remap(img, su, sv, cv2.INTER_LINEAR, borderMode=cv2.BORDER_REPLICATE)
    return np.multiply(px, _factor(camera, phot, fr.index, mu, mv), dtype=np.float32), valid
