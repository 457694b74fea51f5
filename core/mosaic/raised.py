"""Raised objects on the seam grid, each locked whole to one frame before the seams are cut.

Off-plane evidence is where neighbouring frames disagree in colour (every cell's frame against each
neighbour, so an object's outline closes), or stand clearly above the solved ground. The evidence
is closed, filled and split into objects, and each object is given whole to the nearest-nadir frame
that covers it and holds its lean (the roof of a tall object is pushed away from each nadir by
relief displacement), so the seams go around it and it is sampled from its most vertical view. The
lock grows by that frame's own view of the object: within its lean, where its colours disagree with
another frame's. Two objects whose views overlap under different owners (each leans toward the seam
between them) then share one frame when one holds both.
"""
from __future__ import annotations

import itertools
import math
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from typing import List, Optional, Sequence, Tuple

import cv2
import numpy as np

from .seamgrid import (Heights, Sampler, SeamFrame, SeamOptions, fill_holes, odd_kernel, pair_windows, shrink,
                       to_px)


def raised_owners(frames: Sequence[SeamFrame], labels: np.ndarray, sample: Sampler, heights: Optional[Heights],
                  o: SeamOptions, cell_m: float = 0.25, workers: int = 1) -> np.ndarray:
    """Raised objects on the seam grid, each blob given whole to one frame (-1 elsewhere).

    A raised object leans differently in every frame, so where two neighbouring frames disagree in
    colour there is one (its edges and its lean). Comparing each cell's frame with all its
    neighbours (along and across the flight lines) closes the outline; the filled blob is then the
    object as all those frames see it, and goes to the frame whose nadir is nearest (it leans
    least there) among those that cover all of it."""
    raised = np.zeros(labels.shape, bool)
    ks = odd_kernel(o.smooth_m, cell_m)

    def evidence(item):
        (i, j), win = item
        cells = labels[win[0]:win[1], win[2]:win[3]]
        pair = (cells == i) | (cells == j)
        if pair.sum() < 16:
            return win, None
        # only the pair's cells (and the smoothing's reach) are compared: the rest of the window cannot count
        win, crop = shrink(pair, win, ks // 2 + 1)
        cov = frames[i].cover(*win) & frames[j].cover(*win) & pair[crop]
        if cov.sum() < 16:
            return win, None
        out = _disagree(sample(i, *win), sample(j, *win), cov, ks, o)
        for k in (i, j) if heights is not None else ():
            h = heights(k, *win)
            if h is not None:
                out |= cov & (h > o.raised_m)
        return win, out

    # the pairs are independent: threads share them (OpenCV and numpy release the GIL)
    with ThreadPoolExecutor(max(1, workers)) as ex:
        for win, found in ex.map(evidence, sorted(pair_windows(labels, to_px(o.reach_m, cell_m)).items())):
            if found is not None:
                raised[win[0]:win[1], win[2]:win[3]] |= found
    return _blob_owners(frames, labels, raised, o, cell_m, sample)


def _disagree(a: np.ndarray, b: np.ndarray, cov: np.ndarray, ks: int, o: SeamOptions) -> np.ndarray:
    """Where two frames' colours (float32, h x w x 3) clearly differ over `cov`: the difference,
    smoothed over `ks` pixels, above `diff_ratio` times its median there and at least `min_diff`."""
    d = cv2.GaussianBlur(cv2.subtract(a, b), (ks, ks), 0)
    diff = cv2.sqrt(cv2.transform(cv2.multiply(d, d), _SUM3))
    return cov & (diff > max(o.min_diff, o.diff_ratio * _median(diff[cov])))


_SUM3 = np.ones((1, 3), np.float32)  # cv2.transform's matrix summing three channels


def _median(v: np.ndarray) -> float:
    """np.median of a 1-d array, with less overhead (one partition, no axis handling)."""
    m = len(v) // 2
    if len(v) % 2:
        return float(np.partition(v, m)[m])
    return float(np.mean(np.partition(v, [m - 1, m])[m - 1:m + 1]))


@dataclass
class _Lock:
    """One raised object locked to a frame: the object (`blob` over window `win`), its owner, and the
    owner's view of it (`view` over `view_win`, which holds the blob). A `fixed` lock (part of an
    object no frame covers whole) is never moved."""

    win: Tuple[int, int, int, int]
    blob: np.ndarray
    owner: int
    view_win: Tuple[int, int, int, int]
    view: np.ndarray
    fixed: bool = False
    _core: Optional[Tuple[int, np.ndarray]] = field(default=None, repr=False, compare=False)

    def core(self, pad: int) -> np.ndarray:
        """The view shrunk by `pad` pixels (nothing counts beyond its window), kept once found."""
        if self._core is None or self._core[0] != pad:
            m = cv2.erode(self.view.astype(np.uint8), np.ones((2 * pad + 1,) * 2, np.uint8),
                          borderType=cv2.BORDER_CONSTANT, borderValue=0)
            self._core = (pad, m > 0)
        return self._core[1]


def _blob_owners(frames: Sequence[SeamFrame], labels: np.ndarray, raised: np.ndarray, o: SeamOptions,
                 cell_m: float, sample: Optional[Sampler] = None) -> np.ndarray:
    """Each raised object (`_objects`, grown by the margin) to one frame: among the frames whose
    nadir cells it touches and that cover all of it, the nearest on average (it leans least there)
    that holds its lean (`_holds_lean`) and whose own view of it (`_own_view`) stays inside the
    frame; else the nearest that covers it, else the one covering most of it, over its part. Two
    objects whose views clash under different owners then share one frame (`_share_clashing`).
    The lock is each object and, where no object lies, its owner's view."""
    owners = np.full(raised.shape, -1, np.int32)
    nadirs = np.array([fr.nadir for fr in frames])
    margin = to_px(o.blob_margin_m, cell_m)
    grow = np.ones((2 * margin + 1,) * 2, np.uint8)
    locks: List[_Lock] = []
    for part, (r0, r1, c0, c1) in _objects(raised, o, cell_m, margin):
        win = (r0, r1, c0, c1)
        blob = cv2.dilate(part, grow) > 0
        # what no frame covers (the blob grown past the coverage's edge) cannot be owned: it does not count
        blob &= labels[r0:r1, c0:c1] >= 0
        ks = np.unique(labels[r0:r1, c0:c1][blob])
        if not len(ks):
            continue
        rr, cc = np.nonzero(blob)
        covers = {k: frames[k].cover(r0, r1, c0, c1) for k in ks}
        share = {k: covers[k][blob].mean() for k in ks}
        near = sorted((int(k) for k in ks),
                      key=lambda k: np.hypot(cc + c0 - nadirs[k][0], rr + r0 - nadirs[k][1]).mean())
        full = [k for k in near if share[k] == 1.0]
        if not full:
            # no frame covers it all (objects merged across a coverage edge): the nearest of those
            # covering nearly all of it over its part, the rest to the frame covering most of the rest
            best = next((k for k in near if share[k] >= o.near_full), max(ks, key=share.get))
            pieces = [(blob & covers[best], best)]
            rest = blob & ~covers[best]
            if rest.any():
                other = max(ks, key=lambda k: covers[k][rest].sum())
                pieces.append((rest & covers[other], other))
            locks += [_Lock(win, m, int(k), win, m, fixed=True) for m, k in pieces]
            continue
        # the frames holding its lean, in order, tested only as far as they are needed
        holds = (k for k in full if _holds_lean(frames[k], blob, (r0, c0), o.lean))
        first = next(holds, None)
        if first is None:
            first, holds = full[0], iter(())
        lock = _Lock(win, blob, first, win, blob)
        for k in itertools.chain([first], holds) if sample is not None else ():
            seen = _own_view(frames, labels, k, blob, win, sample, o, cell_m)
            if k == first or seen[2]:
                lock = _Lock(win, blob, k, seen[0], seen[1])
            if seen[2]:
                break
        locks.append(lock)
    if sample is not None:
        _share_clashing(frames, labels, locks, sample, o, cell_m)
    for lk in locks:
        owners[lk.win[0]:lk.win[1], lk.win[2]:lk.win[3]][lk.blob] = lk.owner
    for lk in locks:
        sub = owners[lk.view_win[0]:lk.view_win[1], lk.view_win[2]:lk.view_win[3]]
        sub[lk.view & (sub < 0)] = lk.owner
    return owners


def _clash(a: _Lock, b: _Lock, pad: int) -> bool:
    """Whether two locks under different owners overlap beyond their margins: their views, each
    shrunk by `pad` pixels, share a pixel (there, whatever the seam, one object is cut)."""
    if a.owner == b.owner:
        return False
    r0, r1 = max(a.view_win[0], b.view_win[0]), min(a.view_win[1], b.view_win[1])
    c0, c1 = max(a.view_win[2], b.view_win[2]), min(a.view_win[3], b.view_win[3])
    if r1 - r0 <= 2 * pad or c1 - c0 <= 2 * pad:
        return False

    def inner(lk: _Lock) -> np.ndarray:
        v0, _, u0, _ = lk.view_win
        return lk.core(pad)[r0 - v0:r1 - v0, c0 - u0:c1 - u0]

    return bool((inner(a) & inner(b)).any())


def _share_clashing(frames: Sequence[SeamFrame], labels: np.ndarray, locks: List[_Lock], sample: Sampler,
                    o: SeamOptions, cell_m: float) -> None:
    """Two raised objects on either side of the seam between their owners lean toward each other
    there (each owner sees its object from the far side): where their views overlap, no seam
    between those owners keeps both whole. Such a pair moves to one frame: the nearest-nadir one
    (over both objects) that covers both, holds their lean, keeps both views inside it, and leaves
    them no more clashes with their other neighbours than before. One pass over the locks."""
    pad = to_px(o.blob_margin_m, cell_m)
    nadirs = np.array([fr.nadir for fr in frames])
    extent = np.array([[*fr.outline.min(0), *fr.outline.max(0)] for fr in frames])
    boxes = np.array([lk.view_win for lk in locks], np.int64).reshape(-1, 4)

    def near(m: int) -> List[int]:
        r0, r1, c0, c1 = boxes[m]
        hit = (boxes[:, 0] < r1) & (boxes[:, 1] > r0) & (boxes[:, 2] < c1) & (boxes[:, 3] > c0)
        return [int(j) for j in np.nonzero(hit)[0] if j != m]

    def covering(lk: _Lock, among: np.ndarray) -> np.ndarray:
        r0, r1, c0, c1 = lk.win
        e = extent[among]
        among = among[(e[:, 0] <= c0) & (e[:, 1] <= r0) & (e[:, 2] >= c1 - 1) & (e[:, 3] >= r1 - 1)]
        return np.array([k for k in among if frames[k].cover(*lk.win)[lk.blob].all()], int)

    def distance(lk: _Lock, ks: np.ndarray) -> np.ndarray:
        rr, cc = np.nonzero(lk.blob)
        return np.hypot(cc[None] + lk.win[2] - nadirs[ks, :1], rr[None] + lk.win[0] - nadirs[ks, 1:]).sum(1)

    def moved(lk: _Lock, k: int) -> Optional[_Lock]:
        if lk.owner == k:
            return lk
        if not _holds_lean(frames[k], lk.blob, (lk.win[0], lk.win[2]), o.lean):
            return None
        win, view, clear = _own_view(frames, labels, k, lk.blob, lk.win, sample, o, cell_m)
        return _Lock(lk.win, lk.blob, k, win, view) if clear else None

    for i in range(len(locks)):
        for j in near(i):
            x, y = locks[i], locks[j]
            if x.fixed or y.fixed or not _clash(x, y, pad):
                continue
            others = [locks[n] for n in set(near(i)) | set(near(j)) if n not in (i, j)]
            before = sum(_clash(x, z, pad) + _clash(y, z, pad) for z in others)
            ks = covering(y, covering(x, np.arange(len(frames))))
            for k in ks[np.argsort(distance(x, ks) + distance(y, ks), kind="stable")]:
                k = int(k)
                mx = moved(x, k)
                my = moved(y, k) if mx is not None else None
                if my is None or sum(_clash(mx, z, pad) + _clash(my, z, pad) for z in others) > before:
                    continue
                locks[i], locks[j], boxes[i], boxes[j] = mx, my, mx.view_win, my.view_win
                break


def _holds_lean(fr: SeamFrame, blob: np.ndarray, origin: Tuple[int, int], lean: float) -> bool:
    """Whether frame `fr` holds its own view of an object (`blob`, top-left `origin` (row, col)) up to
    `lean` times the flying height tall: its outline pushed away from the frame's nadir by the relief
    displacement of such a roof (1 / (1 - lean) times the distance) stays inside the frame."""
    contours, _ = cv2.findContours(blob.astype(np.uint8), cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_SIMPLE)
    pts = np.concatenate([c.reshape(-1, 2) for c in contours]).astype(np.float64) + [origin[1], origin[0]]
    swept = fr.nadir + (pts - fr.nadir) / (1.0 - lean)
    outline = fr.outline.astype(np.float32).reshape(-1, 1, 2)
    return all(cv2.pointPolygonTest(outline, (float(x), float(y)), True) >= 1.0 for x, y in swept)


def _own_view(frames: Sequence[SeamFrame], labels: np.ndarray, k: int, blob: np.ndarray,
              win: Tuple[int, int, int, int], sample: Sampler, o: SeamOptions, cell_m: float):
    """Frame k's own view of a raised object: the object (`blob` over `win`) and, connected to it
    and within the lean of an object `lean` times the flying height tall away from k's nadir, where
    k's colours disagree with another frame's (k shows roof or wall where that frame shows ground).
    Returns (window, mask, whether the view stays clear of k's border)."""
    r0, r1, c0, c1 = win
    rr, cc = np.nonzero(blob)
    nad = frames[k].nadir
    reach = int(math.ceil(o.lean / (1 - o.lean) * float(np.hypot(cc + c0 - nad[0], rr + r0 - nad[1]).max()))) + 1
    h, w = labels.shape
    v0, v1, u0, u1 = max(0, r0 - reach), min(h, r1 + reach), max(0, c0 - reach), min(w, c1 + reach)
    # the lean lies between the object's box and that box pushed away from the nadir: only that part is swept
    far = nad + (np.array([[c0, r0], [c1, r1]], np.float64) - nad) / (1.0 - o.lean)
    v0, v1 = max(v0, int(min(r0, far[:, 1].min())) - 4), min(v1, int(math.ceil(max(r1, far[:, 1].max()))) + 4)
    u0, u1 = max(u0, int(min(c0, far[:, 0].min())) - 4), min(u1, int(math.ceil(max(c1, far[:, 0].max()))) + 4)
    big = np.zeros((v1 - v0, u1 - u0), bool)
    big[r0 - v0:r1 - v0, c0 - u0:c1 - u0] = blob
    # the lean: pixels p whose point pulled toward k's nadir, p -> nadir + (p - nadir) / t for
    # 1 <= t <= 1 / (1 - lean), lands on the object (the roofs' relief displacement from k)
    lean_zone = np.zeros_like(big)
    src = big.astype(np.uint8)
    for t in np.linspace(1.0, 1.0 / (1.0 - o.lean), 6)[1:]:
        pull = np.array([[1 / t, 0, u0 / t + nad[0] * (1 - 1 / t) - u0],
                         [0, 1 / t, v0 / t + nad[1] * (1 - 1 / t) - v0]])
        lean_zone |= cv2.warpAffine(src, pull, (u1 - u0, v1 - v0), flags=cv2.INTER_NEAREST | cv2.WARP_INVERSE_MAP,
                                    borderMode=cv2.BORDER_CONSTANT, borderValue=0) > 0
    # the colours are compared only over the object and its lean (plus a frame of 2 pixels)
    (v0, v1, u0, u1), crop = shrink(big | lean_zone, (v0, v1, u0, u1), 2)
    big, lean_zone = big[crop], lean_zone[crop]
    cov_k = frames[k].cover(v0, v1, u0, u1)
    cells = labels[v0:v1, u0:u1]
    others = [j for j in np.unique(cells[cells >= 0]) if j != k]
    ks = odd_kernel(o.smooth_m, cell_m)
    img_k = sample(k, v0, v1, u0, u1)
    differs = np.zeros_like(cov_k)
    for j in others:
        cov = cov_k & frames[j].cover(v0, v1, u0, u1)
        if cov.sum() < 16:
            continue
        differs |= _disagree(img_k, sample(j, v0, v1, u0, u1), cov, ks, o)
    n, lab = cv2.connectedComponents((big | (differs & lean_zone)).astype(np.uint8), connectivity=4)
    keep = np.zeros(n, bool)
    keep[lab[big]] = True
    view = keep[lab]
    view = fill_holes(cv2.morphologyEx(view.astype(np.uint8), cv2.MORPH_CLOSE, np.ones((ks, ks), np.uint8))) & cov_k
    edge = cv2.erode(cov_k.astype(np.uint8), np.ones((3, 3), np.uint8)) == 0
    return (v0, v1, u0, u1), view, not bool((view & edge).any())


def _objects(raised: np.ndarray, o: SeamOptions, cell_m: float, margin_px: int):
    """Raised objects as (mask, window) pieces: the mask closed and filled, split where thin
    bridges join two objects (the cores are what lies more than `core_px` inside the mask; each
    pixel goes to the nearest core of its blob), each piece made convex when that adds little
    (`_hulls`). Windows carry room for the margin."""
    from scipy import ndimage

    core_px, ks = to_px(o.core_m, cell_m), odd_kernel(o.smooth_m, cell_m)
    closed = cv2.morphologyEx(raised.astype(np.uint8), cv2.MORPH_CLOSE, np.ones((ks, ks), np.uint8))
    filled = fill_holes(closed).astype(np.uint8)
    dist = cv2.distanceTransform(filled, cv2.DIST_L2, 5)
    # 4-connected components numbered in raster order, as ndimage.label
    n, cores = cv2.connectedComponents((dist > core_px).astype(np.uint8), connectivity=4)
    nb, blobs, stats, _ = cv2.connectedComponentsWithStats(filled, connectivity=4)
    n -= 1
    # a blob without a core stays whole (piece n + blob), a blob with one core is that core's piece
    home = np.zeros(n + 1, np.int32)
    home[cores[cores > 0]] = blobs[cores > 0]
    lut = n + np.arange(nb, dtype=np.int32)
    lut[0] = 0
    lut[home[1:]] = np.arange(1, n + 1, dtype=np.int32)
    pieces = lut[blobs]
    # in a blob with several cores, each pixel goes to the nearest of them (exact distances, over its box)
    for b in np.nonzero(np.bincount(home[1:], minlength=nb) > 1)[0]:
        x, y, bw, bh = stats[b, :4]
        box = np.s_[y:y + bh, x:x + bw]
        own = np.where(home[cores[box]] == b, cores[box], 0)
        _, (ir, ic) = ndimage.distance_transform_edt(own == 0, return_indices=True)
        inside = blobs[box] == b
        pieces[box][inside] = own[ir, ic][inside]
    h, w = raised.shape
    pad = margin_px + 1
    for c, sl in enumerate(ndimage.find_objects(pieces), start=1):
        if sl is None:
            continue
        r0, r1 = max(0, sl[0].start - pad), min(h, sl[0].stop + pad)
        c0, c1 = max(0, sl[1].start - pad), min(w, sl[1].stop + pad)
        part = _hulls(pieces[r0:r1, c0:c1] == c, o.hull_ratio)
        if part.sum() * cell_m ** 2 >= o.min_blob_m2:
            yield part, (r0, r1, c0, c1)


def _hulls(mask: np.ndarray, ratio: float) -> np.ndarray:
    """Each blob replaced by its convex hull when that is at most `ratio` times its area: a box
    building whose outline the disagreement leaves open on the sides along the baseline is closed,
    while blobs of several objects keep their shape."""
    out = mask.astype(np.uint8)
    contours, _ = cv2.findContours(out.copy(), cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_SIMPLE)
    for c in contours:
        hull = cv2.convexHull(c)
        if cv2.contourArea(hull) <= ratio * max(cv2.contourArea(c), 1.0):
            cv2.fillConvexPoly(out, hull, 1)
    return out
