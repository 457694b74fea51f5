"""Frame placement: incremental chaining O_i = Merge(O_{i-1}, T_i(I_i)) and a global weighted
least-squares refinement over all pairwise constraints plus position priors (GPS, GCPs).

Each frame i gets W_i mapping its undistorted pixels (u, v) to ground coordinates (x east,
y north; metres, or pixels when there is no GPS). W_i = S_i . F with F(u, v) = (u - cx, cy - v),
so S_i is a proper similarity (or affine) transform that the solve treats linearly.
"""
from __future__ import annotations

import logging
import math
from dataclasses import dataclass, field
from typing import Dict, List, Optional, Sequence

import numpy as np
from scipy import sparse
from scipy.sparse.csgraph import connected_components
from scipy.sparse.linalg import splu

from . import terrain
from . import transforms
from .matching import PairMatch

log = logging.getLogger(__name__)

@dataclass(frozen=True)
class Prior:
    """Position prior: frame pixel (u, v) lies at ground (x, y) with standard deviation sigma (m).
    A GPS prior of a frame with a recorded attitude also holds for the camera centre (`centre`):
    the pose adjustment uses that once the lens is known."""

    frame: int
    uv: tuple
    xy: tuple
    sigma: float
    label: str = "gps"
    centre: bool = False


@dataclass
class Placement:
    """Solved frame -> ground transforms and per-pair / per-prior residuals."""

    transforms: Dict[int, np.ndarray]
    pair_rms: Dict[tuple, float] = field(default_factory=dict)
    prior_residuals: Dict[int, np.ndarray] = field(default_factory=dict)
    poses: Dict[int, np.ndarray] = field(default_factory=dict)  # [x, y, h, yaw, pitch, roll] (refine_poses)
    heights: Optional[terrain.HeightField] = None  # ground surface the poses were solved over


def flip(cx: float, cy: float) -> np.ndarray:
    """F: undistorted pixel (u, v) -> centred, y-up image coordinates."""
    return np.array([[1.0, 0.0, -cx], [0.0, -1.0, cy], [0.0, 0.0, 1.0]])


def _to_matrix(q: np.ndarray) -> np.ndarray:
    a, b, tx, ty = q
    return np.array([[a, -b, tx], [b, a, ty], [0, 0, 1.0]])


def local_scale_heading(W: np.ndarray, u: float, v: float) -> tuple:
    """Ground units per pixel and compass heading (deg) of the image top at pixel (u, v) of W."""
    p0, px, pu = transforms.apply(W, np.array([[u, v], [u + 1.0, v], [u, v - 1.0]]))
    a, b = px - p0, pu - p0
    return math.sqrt(abs(a[0] * b[1] - a[1] * b[0])), math.degrees(math.atan2(b[0], b[1])) % 360.0


def components(n: int, pairs: Sequence[PairMatch], usable: Sequence[bool]) -> np.ndarray:
    """Connected segment label of each frame in the verified-pair graph (-1: unusable)."""
    if n == 0:
        return np.zeros(0, int)
    rows = [p.i for p in pairs] + [p.j for p in pairs]
    cols = [p.j for p in pairs] + [p.i for p in pairs]
    g = sparse.coo_matrix((np.ones(len(rows)), (rows, cols)), shape=(n, n))
    _, labels = connected_components(g, directed=False)
    return np.where(np.asarray(usable), labels, -1)


MATCH_CHUNK = 16384  # sampled matches whose Jacobian rows are held at once: the refinements sum their
# normal equations chunk by chunk (the whole Jacobian and its temporaries grew with the survey, to 180 MB
# in the similarity refinement and 270 MB in the pose bundle at 1,000 photos)


def normal_sum(N, g: np.ndarray, blocks: list, rhs: list):
    """(N + J^T J, g - J^T r) for the Jacobian rows `blocks` (stacked into J) and their residuals `rhs`
    (r): the normal equations summed a chunk of rows at a time; N None before the first rows."""
    if not blocks:
        return N, g
    J = sparse.vstack(blocks).tocsr()
    JtJ = (J.T @ J).tocsc()
    return (JtJ if N is None else N + JtJ), g - J.T @ np.concatenate(rhs)


def jacobian_rows(parts, n_cols: int) -> sparse.csr_matrix:
    """Jacobian rows of residuals (N, 2), rows 2n + component, from parts (columns (N, w), values
    (N, 2, w)): every row holds the same number of entries, so the CSR arrays are laid out at once
    (COO triplets of the 1,000-photo pose bundle took several hundred MB)."""
    cols = np.concatenate([np.broadcast_to(c.astype(np.int32)[:, None, :], v.shape) for c, v in parts], 2)
    vals = np.concatenate([v for _, v in parts], 2)
    n, _, w = vals.shape
    out = sparse.csr_matrix((vals.ravel(), cols.ravel(), np.arange(0, 2 * n * w + 1, w, dtype=np.int32)),
                            shape=(2 * n, n_cols))
    out.sum_duplicates()  # a height node twice in a row at a one-cell-wide grid's edge
    return out


def _params(S: np.ndarray) -> np.ndarray:
    return np.array([S[0, 0], S[1, 0], S[0, 2], S[1, 2]])


def pair_samples(pairs: Sequence[PairMatch], col: Dict[int, int], per_pair: int):
    """Up to `per_pair` inlier matches of every pair among the solved frames (deterministic):
    points in frame i, points in frame j, their column indices and the pair index."""
    rng = np.random.default_rng(0)
    di, dj, ci, cj, pair_of = [], [], [], [], []
    for idx, p in enumerate(pairs):
        if p.i not in col or p.j not in col:
            continue
        sel = np.arange(len(p.src))
        if len(sel) > per_pair:
            sel = np.sort(rng.choice(sel, per_pair, replace=False))
        di.append(p.dst[sel])
        dj.append(p.src[sel])
        ci.append(np.full(len(sel), col[p.i]))
        cj.append(np.full(len(sel), col[p.j]))
        pair_of.append(np.full(len(sel), idx))
    if not di:
        raise ValueError("no pair constraints among the frames to refine")
    return tuple(np.concatenate(a) for a in (di, dj, ci, cj, pair_of))


def _design(p: np.ndarray):
    """d S(p) / d params for the x and y components, shape (N, k) each."""
    px, py = p[:, 0], p[:, 1]
    one, zero = np.ones_like(px), np.zeros_like(px)
    return np.stack([px, -py, one, zero], 1), np.stack([py, px, zero, one], 1)


def _log_scale_grad(q: np.ndarray):
    """(scale, d log(scale) / d params) per frame."""
    s2 = q[:, 0] ** 2 + q[:, 1] ** 2
    g = np.zeros_like(q)
    g[:, 0], g[:, 1] = q[:, 0] / s2, q[:, 1] / s2
    return np.sqrt(s2), g


def sparse_solve(N, b):
    """x with N x = b for a symmetric positive definite sparse N (normal equations, damped): SuperLU in
    symmetric mode (minimum degree on N + N^T, no pivoting: the diagonal of an SPD matrix is a safe
    pivot). Its default, COLAMD ordering with partial pivoting, filled in 2.3x more and took 4x the
    time on the 300-photo terrain bundle (6,343 unknowns: 7.5 M against 3.3 M non-zeros, 1.49 against
    0.36 s), the same solution to 1e-10. `b` dense, a vector or columns. Run it on one BLAS thread
    (solve.place_frames holds that limit over the whole placement): SuperLU's small dense kernels gain
    nothing from threads, and on a busy machine (load 16 on 2 cores) Debian's OpenBLAS threads made each
    solve 0.2 -> 9 s. The limit is not set here: setting it scans every loaded library, 1.7 ms a call
    and 57 calls in a 40-photo self-calibration."""
    lu = splu(sparse.csc_matrix(N), permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0,
              options={"SymmetricMode": True})
    return lu.solve(np.asarray(b, float))


def refine(pairs: Sequence[PairMatch], priors: Sequence[Prior], initial: Dict[int, np.ndarray],
           cx: float, cy: float, match_sigma_px: float = 1.0,
           points_per_pair: int = 30, gauge: Optional[int] = None, iterations: int = 20,
           robust_scale: float = 2.0) -> Placement:
    """Robust Gauss-Newton over all frames' similarities S_i (W_i = S_i . F), analytic Jacobian, IRLS.

    Pair residuals are measured in pixels, (S_i(p_i) - S_j(p_j)) / sqrt(s_i s_j) with s the
    transforms' scales, so shrinking the block does not lower them (no scale collapse);
    priors are in ground units divided by their sigma; soft-L1 weights tame outliers.
    """
    k = 4
    frames = sorted(initial)
    col = {f: c for c, f in enumerate(frames)}
    nf = len(frames)
    F = flip(cx, cy)
    Finv = np.linalg.inv(F)
    DI, DJ, CI, CJ, PAIR = pair_samples(pairs, col, points_per_pair)
    PI, PJ = transforms.apply(F, DI), transforms.apply(F, DJ)
    pr = [p for p in priors if p.frame in col]
    PR_C = np.array([col[p.frame] for p in pr], int)
    PR_UV = transforms.apply(F, np.array([p.uv for p in pr], float)) if pr else np.zeros((0, 2))
    PR_XY = np.array([p.xy for p in pr], float).reshape(-1, 2)
    PR_S = np.array([p.sigma for p in pr], float)
    dix, diy = _design(PI)
    djx, djy = _design(PJ)
    dpx, dpy = _design(PR_UV)
    q = np.stack([_params(initial[f] @ Finv) for f in frames])
    q_gauge = q[col[gauge]].copy() if gauge is not None else None
    m = len(PI)

    def residuals(q):
        s, g = _log_scale_grad(q)
        Di = np.stack([(dix * q[CI]).sum(1), (diy * q[CI]).sum(1)], 1)
        Dj = np.stack([(djx * q[CJ]).sum(1), (djy * q[CJ]).sum(1)], 1)
        nrm = 1.0 / (np.sqrt(s[CI] * s[CJ]) * match_sigma_px)
        rp = (Di - Dj) * nrm[:, None]
        rg = np.zeros((0, 2))
        if len(pr):
            rg = (np.stack([(dpx * q[PR_C]).sum(1), (dpy * q[PR_C]).sum(1)], 1) - PR_XY) / PR_S[:, None]
        return rp, rg, Di - Dj, nrm, g

    def match_rows(c: slice, rp, D, nrm, g, wp):
        """Weighted Jacobian rows (x components, then y) and residuals of the sampled matches `c`."""
        ci, cj, sw = CI[c], CJ[c], np.sqrt(wp[c])
        rows = np.tile(np.repeat(np.arange(len(ci)), k), 2)
        cols = np.concatenate([(ci[:, None] * k + np.arange(k)).ravel(), (cj[:, None] * k + np.arange(k)).ravel()])
        blocks, rhs = [], []
        for comp, (di, dj) in enumerate(((dix, djx), (diy, djy))):
            # d r / d q_i = nrm * (dD/dq_i - 0.5 D dlogs_i), d r / d q_j = nrm * (-dD/dq_j - 0.5 D dlogs_j)
            ji = nrm[c, None] * (di[c] - 0.5 * D[c, comp:comp + 1] * g[ci])
            jj = nrm[c, None] * (-dj[c] - 0.5 * D[c, comp:comp + 1] * g[cj])
            vals = np.concatenate([(ji * sw[:, None]).ravel(), (jj * sw[:, None]).ravel()])
            blocks.append(sparse.csr_matrix((vals, (rows, cols)), shape=(len(ci), k * nf)))
            rhs.append(rp[c, comp] * sw)
        return blocks, rhs

    for _ in range(iterations):
        rp, rg, D, nrm, g = residuals(q)
        wp = 1.0 / np.sqrt(1.0 + np.sum(rp ** 2, 1) / robust_scale ** 2)
        wg = 1.0 / np.sqrt(1.0 + np.sum(rg ** 2, 1) / robust_scale ** 2) if len(pr) else np.zeros(0)
        blocks, rhs = [], []
        if len(pr):
            for comp, dp in enumerate((dpx, dpy)):
                sw = np.sqrt(wg) / PR_S
                rows = np.repeat(np.arange(len(pr)), k)
                cols = (PR_C[:, None] * k + np.arange(k)).ravel()
                blocks.append(sparse.csr_matrix(((dp * sw[:, None]).ravel(), (rows, cols)), shape=(len(pr), k * nf)))
                rhs.append(rg[:, comp] * np.sqrt(wg))
        if gauge is not None:
            c0 = col[gauge] * k
            blocks.append(sparse.csr_matrix((np.full(k, 1e3), (np.arange(k), c0 + np.arange(k))), shape=(k, k * nf)))
            rhs.append((q[col[gauge]] - q_gauge) * 1e3)
        N, b = normal_sum(None, np.zeros(k * nf), blocks, rhs)
        for s in range(0, m, MATCH_CHUNK):  # the matches' rows a chunk at a time (see normal_sum)
            N, b = normal_sum(N, b, *match_rows(slice(s, s + MATCH_CHUNK), rp, D, nrm, g, wp))
        step = sparse_solve(N + sparse.diags(N.diagonal() * 1e-9 + 1e-12), b)
        q = q + step.reshape(nf, k)
        if np.abs(step).max() < 1e-9 * max(1.0, np.abs(q).max()):
            break
    rp, rg, *_ = residuals(q)
    prior_res = {p.frame: rg[m_] * p.sigma for m_, p in enumerate(pr)}
    out = {f: _to_matrix(q[col[f]]) @ F for f in frames}
    return Placement(out, pair_rms(pairs, PAIR, rp, match_sigma_px), prior_res)


def incremental(n: int, pairs: Sequence[PairMatch], start: int, W0: np.ndarray) -> Dict[int, np.ndarray]:
    """Chain pairwise transforms in flight order: each new frame registered to the best-confidence
    already-placed frame it overlaps (T_k = T_j . H_jk)."""
    placed = {start: W0}
    by_frame: Dict[int, List[PairMatch]] = {}
    for p in pairs:
        by_frame.setdefault(p.i, []).append(p)
        by_frame.setdefault(p.j, []).append(p)
    progress = True
    while progress:  # passes in flight order until no frame can be added (links may point forward)
        progress = False
        for k in range(n):
            if k in placed:
                continue
            best = None
            for p in by_frame.get(k, []):
                other = p.i if p.j == k else p.j
                if other in placed and (best is None or p.confidence > best.confidence):
                    best = p
            if best is None:
                continue
            if best.j == k:  # the pair's transform maps frame j (= k) into frame i
                placed[k] = placed[best.i] @ best.transform
            else:
                placed[k] = placed[best.j] @ np.linalg.inv(best.transform)
            progress = True
    return placed


def _rotation_factors(q: np.ndarray):
    """The factors of the world-from-camera rotation, heading (yaw), roll about y and pitch about x,
    each (N, 3, 3), and their derivatives by their own angle."""
    yaw, a, b = q[:, 3], q[:, 4], q[:, 5]
    s, c = np.sin(yaw), np.cos(yaw)
    base, d_base = np.zeros((len(q), 3, 3)), np.zeros((len(q), 3, 3))
    base[:, 0, 0], base[:, 0, 1], base[:, 1, 0], base[:, 1, 1], base[:, 2, 2] = c, -s, -s, -c, -1.0
    d_base[:, 0, 0], d_base[:, 0, 1], d_base[:, 1, 0], d_base[:, 1, 1] = -s, -c, -c, s
    sa, ca, sb, cb = np.sin(a), np.cos(a), np.sin(b), np.cos(b)
    rx, d_rx = np.zeros_like(base), np.zeros_like(base)
    rx[:, 0, 0], rx[:, 1, 1], rx[:, 1, 2], rx[:, 2, 1], rx[:, 2, 2] = 1.0, ca, -sa, sa, ca
    d_rx[:, 1, 1], d_rx[:, 1, 2], d_rx[:, 2, 1], d_rx[:, 2, 2] = -sa, -ca, ca, -sa
    ry, d_ry = np.zeros_like(base), np.zeros_like(base)
    ry[:, 1, 1], ry[:, 0, 0], ry[:, 0, 2], ry[:, 2, 0], ry[:, 2, 2] = 1.0, cb, sb, -sb, cb
    d_ry[:, 0, 0], d_ry[:, 0, 2], d_ry[:, 2, 0], d_ry[:, 2, 2] = -sb, cb, -cb, -sb
    return (base, ry, rx), (d_base, d_ry, d_rx)


def rotations(q: np.ndarray) -> np.ndarray:
    """World-from-camera rotations (N, 3, 3) for yaw (image-top heading), pitch and roll (rad)."""
    (base, ry, rx), _ = _rotation_factors(q)
    return base @ ry @ rx


def rotation_partials(q: np.ndarray) -> tuple:
    """The rotations (N, 3, 3) and their derivatives by yaw, pitch and roll ((3, N, 3, 3)): for the
    bundle's analytic Jacobian."""
    (base, ry, rx), (d_base, d_ry, d_rx) = _rotation_factors(q)
    return base @ ry @ rx, np.stack([d_base @ ry @ rx, base @ ry @ d_rx, base @ d_ry @ rx])


def pose_homography(q: np.ndarray, fx: float, fy: float, cx: float, cy: float) -> np.ndarray:
    """Undistorted pixel -> ground (z = 0) homography of a camera pose [x, y, h, yaw, pitch, roll]."""
    R = rotations(q[None])[0]
    Kinv = np.linalg.inv(np.array([[fx, 0, cx], [0, fy, cy], [0, 0, 1.0]]))
    # ground = C + h * d_xy / (-d_z) with d = R K^-1 p  ->  [x; y; 1] ~ [h*I2 | C] stacked over -d_z
    M = np.array([[q[2], 0, 0], [0, q[2], 0], [0, 0, 0.0]]) @ R
    M[2] = -R[2]
    M[0] += q[0] * (-R[2])
    M[1] += q[1] * (-R[2])
    return M @ Kinv


@dataclass(frozen=True)
class SurfaceProjection:
    """Where ground point (x, y), at the height field's height, appears in one frame (undistorted
    pixels): the mapping compositing and evaluation use when terrain is modelled."""

    pose: np.ndarray  # [x, y, h, yaw, pitch, roll], same ground coordinates as `heights`
    heights: terrain.HeightField
    fx: float
    fy: float
    cx: float
    cy: float

    def pixels(self, x: np.ndarray, y: np.ndarray):
        """Undistorted pixel (u, v) of ground points (x, y) lifted to the surface."""
        q = self.pose
        d = np.stack([x - q[0], y - q[1], self.heights.at(x, y) - q[2]], -1) @ rotations(q[None])[0]
        return self.fx * d[..., 0] / d[..., 2] + self.cx, self.fy * d[..., 1] / d[..., 2] + self.cy

    def ground(self, uv: np.ndarray, iterations: int = 6) -> np.ndarray:
        """Ground (x, y) seen at undistorted pixels `uv` (N, 2): the ray met with the height field."""
        q = self.pose
        r = np.c_[(uv[:, 0] - self.cx) / self.fx, (uv[:, 1] - self.cy) / self.fy, np.ones(len(uv))]
        d = r @ rotations(q[None])[0].T
        a = d[:, :2] / -d[:, 2:3]
        z = np.zeros(len(uv))
        for _ in range(iterations):
            xy = q[:2] + (q[2] - z)[:, None] * a
            z = self.heights.at(xy[:, 0], xy[:, 1])
        return q[:2] + (q[2] - z)[:, None] * a

    def shifted(self, dx: float, dy: float) -> "SurfaceProjection":
        q = self.pose.copy()
        q[:2] += (dx, dy)
        return SurfaceProjection(q, self.heights.shifted(dx, dy), self.fx, self.fy, self.cx, self.cy)


def pair_rms(pairs: Sequence[PairMatch], pair_of: np.ndarray, res: np.ndarray, match_sigma_px: float) -> Dict[tuple, float]:
    """RMS residual (pixels) of every pair's sampled matches (one pass over them, not one per pair)."""
    idx, inverse = np.unique(pair_of, return_inverse=True)
    sums = np.bincount(inverse.ravel(), np.sum(res ** 2, 1), len(idx))
    counts = np.bincount(inverse.ravel(), minlength=len(idx))
    rms = np.sqrt(sums / counts) * match_sigma_px
    return {(pairs[k].i, pairs[k].j): float(v) for k, v in zip(idx, rms)}
