"""Seam lines between frames, computed on a low-resolution seam grid (seamgrid).

`voronoi` gives each pixel to the nearest frame centre. `graphcut` and `dp` start from the cells
of the nearest nadir (the ground point below each camera, where raised objects lean least). Raised
objects are then locked whole to one frame each (raised), and each pair's seam moves, inside a band
around the bisector of the two nadirs, onto the path where the two frames look most alike
(cv2.detail's GraphCutSeamFinder or DpSeamFinder), around the locked objects. The cost combines the
colour difference of the two frames and a term for distance from the bisector.
"""
from __future__ import annotations

from typing import Callable, Optional, Sequence, Tuple

import cv2
import numpy as np

from ..registry import Registry
from .raised import raised_owners
from .seamgrid import Heights, Sampler, SeamFrame, SeamOptions, nearest_labels, pair_windows, shrink, to_px
from .terrain import HeightField


def _finder_check(name: str) -> Callable[[], str]:
    return lambda: "" if hasattr(getattr(cv2, "detail", None), name) else f"this OpenCV lacks cv2.detail.{name}"


SEAM_METHODS: Registry = Registry("seam method", "voronoi")
SEAM_METHODS.add("voronoi", None, help="cells of the nearest frame centre")
SEAM_METHODS.add("graphcut", lambda: cv2.detail.GraphCutSeamFinder("COST_COLOR_GRAD"),
                 _finder_check("GraphCutSeamFinder"), "graph cut over colour difference, nadir distance, raised objects")
SEAM_METHODS.add("dp", lambda: cv2.detail.DpSeamFinder("COLOR_GRAD"), _finder_check("DpSeamFinder"),
                 "dynamic programming over the same cost")


def seam_labels(frames: Sequence[SeamFrame], shape: Tuple[int, int], method: str, sample: Sampler,
                heights: Optional[Heights] = None, options: SeamOptions = SeamOptions(),
                cell_m: float = 0.25, workers: int = 1) -> np.ndarray:
    """Owner frame of every seam-grid pixel (-1 = none) by `method` (SEAM_METHODS); `cell_m` is the
    seam-grid cell size, which turns the options' metres into pixels; `workers` threads look for
    raised objects (`sample` and `heights` must then be thread-safe)."""
    factory = SEAM_METHODS.get(method)
    if factory is None:
        return nearest_labels(frames, shape, "centre")
    labels = nearest_labels(frames, shape, "nadir")
    owners = raised_owners(frames, labels, sample, heights, options, cell_m, workers)
    locked = owners >= 0
    labels[locked] = owners[locked]
    finder = factory()
    band = to_px(options.band_m, cell_m)
    for (i, j), win in sorted(pair_windows(labels, band).items()):
        _refine_pair(labels, locked, frames, i, j, win, band, finder, sample, options)
    return labels


def _refine_pair(labels, locked, frames, i, j, win, band, finder, sample: Sampler, o: SeamOptions) -> None:
    """Move the i/j seam within its band (inside `win`) onto the cheapest path, around the locked
    raised blobs. The cut runs only over the bounding box of the free pixels (plus a frame of fixed
    ones): the rest of the window cannot change."""
    cur = labels[win[0]:win[1], win[2]:win[3]]
    pair = ((cur == i) | (cur == j)) & ~locked[win[0]:win[1], win[2]:win[3]]
    if pair.sum() < 16:
        return
    # the free pixels lie among the pair's: the rest of the window is not looked at
    win, crop = shrink(pair, win, 3)
    r0, r1, c0, c1 = win
    cur, pair = labels[r0:r1, c0:c1], pair[crop]
    cov_i, cov_j = frames[i].cover(*win), frames[j].cover(*win)
    xx, yy = np.arange(c0, c1, dtype=np.float32)[None, :], np.arange(r0, r1, dtype=np.float32)[:, None]
    gap = np.hypot(xx - frames[i].nadir[0], yy - frames[i].nadir[1]) - np.hypot(xx - frames[j].nadir[0],
                                                                                   yy - frames[j].nadir[1])
    free = pair & cov_i & cov_j & (np.abs(gap) < band)
    if free.sum() < 16:
        return
    sub, crop = shrink(free, win, 2)
    cur, free, cov_i, cov_j, gap = cur[crop], free[crop], cov_i[crop], cov_j[crop], gap[crop]
    img_i, img_j = sample(i, *sub).copy(), sample(j, *sub).copy()
    m_i = (((cur == i) | free) & cov_i).astype(np.uint8) * 255
    m_j = (((cur == j) | free) & cov_j).astype(np.uint8) * 255
    # distance from the bisector as a colour step between the two images: the cut prefers the middle
    pull = (o.nadir_weight * np.clip(np.abs(gap) / band, 0, 1)).astype(np.float32)
    img_i[..., 0] += pull
    img_j[..., 0] -= pull
    masks = [cv2.UMat(m_i), cv2.UMat(m_j)]
    out = finder.find([img_i, img_j], [(0, 0), (0, 0)], masks)
    out_i, out_j = [(m.get() if isinstance(m, cv2.UMat) else m) > 0 for m in (out if out is not None else masks)]
    cur[free & out_i & ~out_j] = i
    cur[free & out_j & ~out_i] = j


def above_ground(hf: HeightField, size: int = 5) -> HeightField:
    """Height of the solved surface above its local ground (the median over `size` x `size` nodes):
    what stands out of the terrain rather than the terrain's own slope."""
    from scipy import ndimage

    return HeightField(hf.x0, hf.y0, hf.cell, hf.z - ndimage.median_filter(hf.z, size=size, mode="nearest"))
