"""Pairwise matching: sequence window of n neighbours plus GPS-nearest frames of other lines,
Lowe's ratio test, RANSAC model fit, depth-disparity filter and pairwise confidence."""
from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import List, Optional, Sequence, Set, Tuple

import cv2
import numpy as np
from scipy.spatial import cKDTree

from . import disparity
from . import transforms
from ..registry import FEATURES
from .features import Features


FLANN_SEED = 7


@dataclass(frozen=True)
class MatchConfig:
    model: str = "similarity"
    neighbours: int = 7
    ratio: float = 0.75
    ransac_px: float = 3.0
    disparity_px: Optional[float] = None
    min_inliers: int = 15
    method: str = "sift"
    verify_model: Optional[str] = None  # verify with this model instead (tilted frames: projective)


@dataclass(frozen=True)
class PairMatch:
    """A verified pair: transform mapping points of frame j into frame i (undistorted pixels)."""

    i: int
    j: int
    transform: np.ndarray
    src: np.ndarray
    dst: np.ndarray
    matches: int
    inliers: int
    confidence: float
    removed_by_disparity: int
    off_plane: int  # unmatched by the plane but explained as parallax of raised objects
    residual_px: float
    disparity_at: np.ndarray
    disparity: np.ndarray
    threshold_px: float = 0.0  # the RANSAC threshold it was verified within (full-resolution pixels)

    def without_disparity(self) -> "PairMatch":
        """The pair without its disparity samples (the first fit's inliers and their vectors, half a
        pair's memory: 78 MB at 1,000 photos), which only the disparity map layer draws."""
        return replace(self, disparity_at=NO_POINTS, disparity=NO_POINTS)


NO_POINTS = np.zeros((0, 2))


def overlap_reach(height: float, cam) -> Tuple[float, float]:
    """(radius, across) in metres at flying height `height`: frame centres within `radius` (three
    quarters of the footprint's mean side) can overlap whatever the heading; the next line of a
    sidelap of 25-40 % lies beyond it, within `across` (three quarters of the footprint's long side)."""
    metres_px = height / cam.fx
    return 0.75 * metres_px * 0.5 * (cam.width + cam.height), 0.75 * metres_px * max(cam.width, cam.height)


def candidate_pairs(n_frames: int, usable: Sequence[bool], neighbours: int,
                    xy: Optional[np.ndarray], radius: Optional[float],
                    across: Optional[float] = None) -> List[Tuple[int, int]]:
    """Z = {A±1..A±n} in sequence (within `radius` when GPS is known), plus with GPS each frame's
    n nearest frames within `radius` outside its sequence window (the other lines): n bounds both.
    A frame with none there takes its n nearest within `across` (a low sidelap's next line)."""
    pairs: Set[Tuple[int, int]] = set()
    idx = [k for k in range(n_frames) if usable[k]]
    for a, i in enumerate(idx):
        for j in idx[a + 1:a + 1 + neighbours]:
            if xy is None or radius is None or np.hypot(*(xy[i] - xy[j])) < radius:
                pairs.add((i, j))
    if xy is None or radius is None or len(idx) < 2:
        return sorted(pairs)
    pts = xy[idx]
    tree = cKDTree(pts)
    k = min(len(idx), 3 * neighbours + 1)
    dist, near = tree.query(pts, k=k, distance_upper_bound=max(radius, across or radius))
    for a in range(len(idx)):
        found = [(d, b) for d, b in zip(np.atleast_1d(dist[a]), np.atleast_1d(near[a]))
                 if np.isfinite(d) and abs(b - a) > neighbours]
        others = [b for d, b in found if d < radius] or [b for _, b in found]
        others = others[:neighbours]
        for b in others:
            pairs.add(tuple(sorted((idx[a], idx[b]))))
    return sorted(pairs)


def bridge_pairs(segment: np.ndarray, xy: np.ndarray, reach: float, neighbours: int,
                 tried: Set[Tuple[int, int]]) -> List[Tuple[int, int]]:
    """Candidate pairs joining the segments (labels by frame, -1 unusable) that the verified pairs
    left apart: each frame's `neighbours` nearest frames of other segments within `reach` (m), not
    `tried` yet. Frames alone in their segment (water, blur) are left out: their nearest frames
    were tried already."""
    sizes = np.bincount(segment[segment >= 0]) if (segment >= 0).any() else np.zeros(0, int)
    idx = np.flatnonzero((segment >= 0) & np.isfinite(xy).all(1))
    idx = idx[sizes[segment[idx]] >= 2]
    if len(set(segment[idx])) < 2:
        return []
    dist, near = cKDTree(xy[idx]).query(xy[idx], k=min(len(idx), 4 * neighbours + 1), distance_upper_bound=reach)
    pairs: Set[Tuple[int, int]] = set()
    for a, i in enumerate(idx):
        others = [idx[b] for d, b in zip(dist[a], near[a]) if np.isfinite(d) and segment[idx[b]] != segment[i]]
        pairs.update(p for p in (tuple(sorted((int(i), int(j)))) for j in others[:neighbours]) if p not in tried)
    return sorted(pairs)


def height_from_pairs(pairs: Sequence[PairMatch], xy: Sequence[Optional[np.ndarray]], cam) -> Optional[float]:
    """Flying height (m) where none is recorded: the median over verified pairs of their GPS shift
    (`xy` by frame, None without GPS) over their image shift (metres per pixel) times the focal
    length, from pairs whose frames moved a tenth of the frame or more (GPS noise is then a small
    part of the shift); None without such a pair."""
    ratios = []
    centre = np.array([[cam.cx, cam.cy]])
    for p in pairs:
        a, b = xy[p.i], xy[p.j]
        shift = float(np.hypot(*(transforms.apply(p.transform, centre)[0] - centre[0])))
        if a is not None and b is not None and shift >= 0.1 * max(cam.width, cam.height):
            ratios.append(float(np.hypot(*(a - b))) / shift)
    return float(np.median(ratios)) * cam.fx if ratios else None


def prior_to_ground(xy: Optional[np.ndarray], height: Optional[float], yaw_deg: Optional[float],
                    fx: float, cx: float, cy: float) -> Optional[np.ndarray]:
    """Undistorted pixels -> ground metres at nadir from the recorded GPS, height and yaw (the image
    top heading `yaw_deg`), None when one of them is missing."""
    if xy is None or not height or yaw_deg is None:
        return None
    h, s = math.radians(yaw_deg), height / fx
    return np.array([[s * math.cos(h), -s * math.sin(h), s * (math.sin(h) * cy - math.cos(h) * cx) + xy[0]],
                     [-s * math.sin(h), -s * math.cos(h), s * (math.sin(h) * cx + math.cos(h) * cy) + xy[1]],
                     [0.0, 0.0, 1.0]])


def overlap_query(points: np.ndarray, j_to_i: Optional[np.ndarray], size: Tuple[int, int], margin_px: float
                  ) -> Optional[np.ndarray]:
    """Indices of frame j's points predicted (by the GPS prior `j_to_i`) to fall inside frame i of
    `size` (w, h) widened by `margin_px`: only they can match, so only they are searched (guided
    matching). None (search all) without a prior."""
    if j_to_i is None:
        return None
    p = transforms.apply(j_to_i, points)
    w, h = size
    inside = (p[:, 0] > -margin_px) & (p[:, 0] < w + margin_px) & (p[:, 1] > -margin_px) & (p[:, 1] < h + margin_px)
    return np.flatnonzero(inside)


def _descriptors(f: Features, method: str) -> np.ndarray:
    """Descriptors as the matcher wants them: bytes for binary ones, float32 for FLANN."""
    return np.ascontiguousarray(f.descriptors if FEATURES.get(method).binary else np.float32(f.descriptors))


class DescriptorIndex:
    """A frame's descriptors indexed once and queried for all its pairs: FLANN k-d trees for float
    descriptors (SIFT), brute-force Hamming for binary ones. `knn2` answers with arrays: the same
    neighbours as FlannBasedMatcher.knnMatch without its 4,000 DMatch objects per pair (21 against
    23.5 ms per pair in one loaded run; the k-d tree search itself is the rest)."""

    def __init__(self, descriptors: np.ndarray, binary: bool) -> None:
        self.binary = binary
        self.descriptors = descriptors  # FLANN may search them in place: kept alive with the index
        if binary:
            self.matcher = cv2.BFMatcher(cv2.NORM_HAMMING)
            self.matcher.add([descriptors])
            self.matcher.train()
        else:  # the k-d trees are randomised from OpenCV's RNG; seeding it makes every run match the same
            cv2.setRNGSeed(FLANN_SEED)
            self.flann = cv2.flann_Index(descriptors, {"algorithm": 1, "trees": 4})

    def knn2(self, query: np.ndarray) -> Tuple[np.ndarray, np.ndarray]:
        """(indices, distances), both (n, 2): each query's two nearest descriptors, nearest first."""
        if self.binary:
            idx, dist = np.zeros((len(query), 2), np.int64), np.full((len(query), 2), np.inf, np.float32)
            for q, m in enumerate(self.matcher.knnMatch(query, k=2)):  # fewer than 2: never passes a ratio test
                if len(m) == 2:
                    idx[q], dist[q] = (m[0].trainIdx, m[1].trainIdx), (m[0].distance, m[1].distance)
            return idx, dist
        idx, d2 = self.flann.knnSearch(query, 2, params={"checks": 32})
        return idx.astype(np.int64), np.sqrt(d2)  # FLANN gives squared L2 distances


def build_index(f: Features, method: str) -> DescriptorIndex:
    """The DescriptorIndex of a frame's features, reused for all its pairs."""
    return DescriptorIndex(_descriptors(f, method), FEATURES.get(method).binary)


def match_pair(i: int, j: int, fi: Features, fj: Features, cfg: MatchConfig, index=None,
               centre=None, query: Optional[np.ndarray] = None) -> Optional[PairMatch]:
    """Ratio-test matches j -> i, RANSAC, disparity filter; None when the pair is not verified.

    `index` is `build_index(fi, ...)` when the caller reuses it over several pairs of frame i.
    `centre` is the principal point (undistorted pixels); with the disparity filter on, matches
    explained as parallax of raised objects do not lower the confidence (see `disparity`).
    `query` (indices of fj's points, from `overlap_query`) limits the search to them."""
    if len(fi.points) < cfg.min_inliers or len(fj.points) < cfg.min_inliers:
        return None
    query = np.arange(len(fj.points)) if query is None else query
    if len(query) < cfg.min_inliers:
        return None
    index = index if index is not None else build_index(fi, cfg.method)
    nearest, dist = index.knn2(np.ascontiguousarray(_descriptors(fj, cfg.method)[query]))
    good = np.flatnonzero(dist[:, 0] < cfg.ratio * dist[:, 1])
    if len(good) < cfg.min_inliers:
        return None
    src = fj.points[query[good]]
    dst = fi.points[nearest[good, 0]]
    scale = 1.0 / fi.scale
    thresh = cfg.ransac_px * scale
    model = cfg.verify_model or cfg.model
    depth = cfg.disparity_px is None or cfg.disparity_px > 0
    fit = _verified(model, src, dst, nearest[good, 0], thresh, len(good), cfg.min_inliers,
                    centre if depth else None)
    if fit is None and model == "similarity":
        # a wide lens a degree or two off nadir (no XMP to say so), or its barrel distortion while the lens is
        # unknown, bends the overlap beyond a similarity (84 deg at 50 m, 2 deg apart: 51 of 186 matches
        # inliers, 137 of a homography): verified by a homography, as OpenCV's stitcher does
        model = "projective"
        fit = _verified(model, src, dst, nearest[good, 0], thresh, len(good), cfg.min_inliers,
                        centre if depth else None)
    if fit is None:
        return None
    h, inl, off_plane, conf = fit
    removed, first = 0, inl.copy()
    vectors = transforms.apply(h, src) - dst
    if depth:
        if cfg.disparity_px is not None:
            limit = cfg.disparity_px * scale
        else:  # from the scene: 3x the median residual of the first fit, within [1 px, RANSAC threshold]
            limit = float(np.clip(3.0 * np.median(np.hypot(*vectors[inl].T)), scale, thresh))
        res = disparity.filter_matches(model, src, dst, h, inl, limit, thresh, cfg.min_inliers)
        h, inl, removed = res.transform, res.keep, res.removed
    if model != cfg.model:  # the pair's transform stays a similarity (placement chains it), fitted to the inliers
        h = transforms.similarity_lsq(src[inl], dst[inl])
    n_in = int(inl.sum())
    resid = float(np.sqrt(np.mean(np.sum((transforms.apply(h, src[inl]) - dst[inl]) ** 2, axis=1))))
    return PairMatch(i, j, h, src[inl], dst[inl], len(good), n_in, conf, removed, off_plane, resid,
                     dst[first], vectors[first], thresh)


def _verified(model: str, src: np.ndarray, dst: np.ndarray, targets: np.ndarray, thresh: float, n_good: int,
              min_inliers: int, centre) -> Optional[Tuple[np.ndarray, np.ndarray, int, float]]:
    """(transform, inliers, off-plane count, confidence) of the RANSAC fit of `model` when it verifies
    the pair: `min_inliers` distinct `targets` (frame i's keypoints) among the inliers, and a confidence
    of 1 or more (inliers over 8 + 0.3 x the matches not explained as parallax about `centre`)."""
    h, inl = transforms.fit(model, src, dst, thresh)
    # as many distinct points of frame i: repeated texture (water, grass) can send many of frame j's
    # keypoints to one of frame i's, which a transform of scale 0 then fits exactly
    if h is None or len(np.unique(targets[inl])) < min_inliers:
        return None
    off_plane = int((disparity.parallax(h, src, dst, centre, thresh) & ~inl).sum()) if centre is not None else 0
    # verified on the RANSAC fit, as OpenCV's stitcher; the disparity filter only refines it
    conf = int(inl.sum()) / (8.0 + 0.3 * (n_good - off_plane))
    return (h, inl, off_plane, conf) if conf >= 1.0 else None


def tightened(p: PairMatch, threshold_px: float, min_inliers: int) -> Optional[PairMatch]:
    """The pair with only its inliers within `threshold_px` of its similarity (refitted to them), or
    None when fewer than `min_inliers` remain: a pair verified loosely while the lens was unknown,
    held to the strict threshold once it stays unknown."""
    keep = np.hypot(*(transforms.apply(p.transform, p.src) - p.dst).T) <= threshold_px
    if keep.sum() < min_inliers:
        return None
    h = transforms.similarity_lsq(p.src[keep], p.dst[keep])
    resid = float(np.sqrt(np.mean(np.sum((transforms.apply(h, p.src[keep]) - p.dst[keep]) ** 2, axis=1))))
    return replace(p, transform=h, src=p.src[keep], dst=p.dst[keep], inliers=int(keep.sum()), residual_px=resid,
                   threshold_px=threshold_px)
