"""The low-resolution seam grid the seam stages share: the frames on it (outline, centre, nadir and
coverage), the search options, polygon masks, nearest-frame labels, the pairs of frames whose cells
touch and their windows, and window helpers."""
from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property
from typing import Callable, Dict, List, Optional, Sequence, Tuple

import cv2
import numpy as np


# k, r0, r1, c0, c1 -> frame k's colours (float32, h x w x 3) on seam-grid rows/cols [r0, r1) x [c0, c1), to read
# only (it may be a view of the sampler's own copy)
Sampler = Callable[[int, int, int, int, int], np.ndarray]
# k, r0, r1, c0, c1 -> frame k's surface height above the local ground (m) over the same window, or None
Heights = Callable[[int, int, int, int, int], Optional[np.ndarray]]


@dataclass(frozen=True)
class SeamFrame:
    """One frame on the seam grid: its border polygon, centre and nadir (seam-grid pixels)."""

    outline: np.ndarray
    centre: np.ndarray
    nadir: np.ndarray

    def box(self, shape: Tuple[int, int]) -> Tuple[int, int, int, int]:
        """Window (r0, r1, c0, c1) of the grid of `shape` holding the frame."""
        return _bbox(self, shape)

    @cached_property
    def _inside(self) -> Tuple[int, int, np.ndarray]:
        """poly_mask over the frame's own box, drawn once: (top row, left column, mask)."""
        c0, r0 = np.floor(self.outline.min(0)).astype(int) - 1
        c1, r1 = np.ceil(self.outline.max(0)).astype(int) + 2
        return int(r0), int(c0), poly_mask(self.outline, int(r0), int(r1), int(c0), int(c1))

    def cover(self, r0: int, r1: int, c0: int, c1: int) -> np.ndarray:
        """Pixels of window [r0, r1) x [c0, c1) inside the frame (one pixel eroded), cut from its mask
        drawn once over its whole box: the searches ask for many windows of every frame, and a
        polygon drawn clipped to each window would not give every window the same pixels."""
        return _cut(*self._inside, r0, r1, c0, c1)


def _cut(br: int, bc: int, mask: np.ndarray, r0: int, r1: int, c0: int, c1: int) -> np.ndarray:
    """Window [r0, r1) x [c0, c1) of `mask` (top-left at row `br`, column `bc`), False outside it."""
    out = np.zeros((r1 - r0, c1 - c0), bool)
    a0, a1 = max(r0, br), min(r1, br + mask.shape[0])
    b0, b1 = max(c0, bc), min(c1, bc + mask.shape[1])
    if a0 < a1 and b0 < b1:
        out[a0 - r0:a1 - r0, b0 - c0:b1 - c0] = mask[a0 - br:a1 - br, b0 - bc:b1 - bc]
    return out


@dataclass(frozen=True)
class SeamOptions:
    """Band half-width around the nadir bisector where the cut may move (m); reach of
    the raised-object search either side of a cell border (m); the colour disagreement above
    which a pixel counts as off-plane (x the pair's median, and at least `min_diff`); the height
    above ground (m) that counts as raised; the weight of the bisector-distance term; the
    distance-to-edge (m) below which a raised mask is a bridge between two objects (half the
    width of the narrowest tall building worth keeping apart: 8 m); the margin
    (m) kept between a raised object and a seam; blobs whose convex hull is at most
    `hull_ratio` times their area are made convex; blobs under `min_blob_m2` are ignored; colour
    differences are smoothed and masks closed over `smooth_m`; the search runs on a grid of cells
    at least `search_m` (m) wide; `lean` is the height (x the flying height) of the tallest object
    whose lean the owner must hold; a blob no frame covers whole goes to the nearest-nadir frame
    covering at least `near_full` of it."""

    band_m: float = 10.0
    reach_m: float = 25.0
    diff_ratio: float = 3.0
    min_diff: float = 30.0
    raised_m: float = 2.0
    nadir_weight: float = 20.0
    core_m: float = 4.0
    blob_margin_m: float = 1.5
    hull_ratio: float = 1.5
    min_blob_m2: float = 1.0
    smooth_m: float = 1.25
    search_m: float = 0.5
    lean: float = 0.25
    near_full: float = 0.9


def poly_mask(outline: np.ndarray, r0: int, r1: int, c0: int, c1: int, erode: bool = True) -> np.ndarray:
    """Pixels of window [r0, r1) x [c0, c1) inside the polygon (one pixel eroded: no edge samples)."""
    mask = np.zeros((r1 - r0, c1 - c0), np.uint8)
    cv2.fillPoly(mask, [np.round((outline - [c0, r0]) * 16).astype(np.int32)], 1, shift=4)
    if erode:
        mask = cv2.erode(mask, np.ones((3, 3), np.uint8))
    return mask > 0


def _bbox(fr: SeamFrame, shape: Tuple[int, int]) -> Tuple[int, int, int, int]:
    c0, r0 = np.maximum(np.floor(fr.outline.min(0)).astype(int), 0)
    c1, r1 = np.minimum(np.ceil(fr.outline.max(0)).astype(int) + 1, [shape[1], shape[0]])
    return int(r0), int(r1), int(c0), int(c1)


def nearest_labels(frames: Sequence[SeamFrame], shape: Tuple[int, int], by: str = "centre") -> np.ndarray:
    """Owner of every seam-grid pixel: the covering frame whose centre (or nadir) is nearest (-1: none)."""
    labels = np.full(shape, -1, np.int32)
    best = np.full(shape, np.inf, np.float32)
    for k, fr in enumerate(frames):
        r0, r1, c0, c1 = _bbox(fr, shape)
        if r0 >= r1 or c0 >= c1:
            continue
        mask = poly_mask(fr.outline, r0, r1, c0, c1)
        p = fr.centre if by == "centre" else fr.nadir
        yy, xx = np.ogrid[r0:r1, c0:c1]
        d = np.square((xx - p[0]).astype(np.float32)) + np.square((yy - p[1]).astype(np.float32))
        sub_b, sub_l = best[r0:r1, c0:c1], labels[r0:r1, c0:c1]
        win = mask & (d < sub_b)
        np.copyto(sub_b, d, where=win)  # as sub_b[win] = d[win], without listing the pixels
        np.copyto(sub_l, k, where=win)
    return labels


def neighbour_pairs(labels: np.ndarray) -> List[Tuple[int, int]]:
    """Pairs of frames whose cells touch (4-neighbourhood), sorted."""
    return sorted(pair_windows(labels, 0))


def pair_windows(labels: np.ndarray, band: int) -> Dict[Tuple[int, int], Tuple[int, int, int, int]]:
    """Window (r0, r1, c0, c1) of every touching pair's border, grown by `band`, in one pass."""
    h, w = labels.shape
    codes, rows, cols = [], [], []
    for a, b, dr, dc in ((labels[:, :-1], labels[:, 1:], 0, 1), (labels[:-1], labels[1:], 1, 0)):
        rr, cc = np.nonzero((a != b) & (a >= 0) & (b >= 0))
        lo, hi = np.minimum(a[rr, cc], b[rr, cc]), np.maximum(a[rr, cc], b[rr, cc])
        code = lo.astype(np.int64) * (int(labels.max()) + 1) + hi
        codes += [code, code]
        rows += [rr, rr + dr]
        cols += [cc, cc + dc]
    if not codes:
        return {}
    code, rr, cc = np.concatenate(codes), np.concatenate(rows), np.concatenate(cols)
    order = np.argsort(code, kind="stable")
    code, rr, cc = code[order], rr[order], cc[order]
    starts = np.r_[0, np.nonzero(np.diff(code))[0] + 1]
    n = int(labels.max()) + 1
    out = {}
    for s, r_lo, r_hi, c_lo, c_hi in zip(starts, np.minimum.reduceat(rr, starts), np.maximum.reduceat(rr, starts),
                                         np.minimum.reduceat(cc, starts), np.maximum.reduceat(cc, starts)):
        i, j = divmod(int(code[s]), n)
        out[(i, j)] = (max(0, int(r_lo) - band), min(h, int(r_hi) + band + 1),
                       max(0, int(c_lo) - band), min(w, int(c_hi) + band + 1))
    return out


def fill_holes(mask: np.ndarray) -> np.ndarray:
    """The mask with its holes filled (background not 4-connected to the border), as
    scipy.ndimage.binary_fill_holes, by one flood fill from a frame around it."""
    pad = np.zeros((mask.shape[0] + 2, mask.shape[1] + 2), np.uint8)
    pad[1:-1, 1:-1] = mask > 0
    cv2.floodFill(pad, None, (0, 0), 2, flags=4)
    return pad[1:-1, 1:-1] != 2


def shrink(mask: np.ndarray, win: Tuple[int, int, int, int], pad: int):
    """The part of window `win` (r0, r1, c0, c1) holding `mask`'s pixels plus `pad` (inside `win`),
    and the slices of `mask` over it."""
    rows, cols = np.nonzero(mask.any(axis=1))[0], np.nonzero(mask.any(axis=0))[0]
    a0, a1 = max(0, int(rows[0]) - pad), min(mask.shape[0], int(rows[-1]) + 1 + pad)
    b0, b1 = max(0, int(cols[0]) - pad), min(mask.shape[1], int(cols[-1]) + 1 + pad)
    return (win[0] + a0, win[0] + a1, win[2] + b0, win[2] + b1), (slice(a0, a1), slice(b0, b1))


def to_px(metres: float, cell_m: float) -> int:
    """Seam-grid pixels (at least one) of a length in metres."""
    return max(1, int(round(metres / cell_m)))


def odd_kernel(metres: float, cell_m: float) -> int:
    """Odd kernel size (at least 3) spanning about `metres`."""
    return 2 * to_px(metres / 2, cell_m) + 1


def seam_factor(cols: int, rows: int, target_px: float = 1.5e6) -> int:
    """Output pixels per seam-grid pixel (each way) for a seam grid of about `target_px`."""
    return max(1, int(math.ceil(math.sqrt(cols * rows / target_px))))
