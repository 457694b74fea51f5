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

from . import transforms
from .matching import PairMatch

log = logging.getLogger(__name__)

N_PARAMS = {"similarity": 4, "affine": 6}


@dataclass(frozen=True)
class Prior:
    """Position prior: frame pixel (u, v) lies at ground (x, y) with standard deviation sigma (m)."""

    frame: int
    uv: tuple
    xy: tuple
    sigma: float
    label: str = "gps"


@dataclass
class Placement:
    """Solved frame -> ground transforms and per-pair / per-prior residuals."""

    transforms: Dict[int, np.ndarray]
    segment: Dict[int, int]
    pair_rms: Dict[tuple, float] = field(default_factory=dict)
    prior_residuals: Dict[int, np.ndarray] = field(default_factory=dict)
    dropped_pairs: List[tuple] = field(default_factory=list)


def flip(cx: float, cy: float) -> np.ndarray:
    """F: undistorted pixel (u, v) -> centred, y-up image coordinates."""
    return np.array([[1.0, 0.0, -cx], [0.0, -1.0, cy], [0.0, 0.0, 1.0]])


def _to_matrix(model: str, q: np.ndarray) -> np.ndarray:
    if model == "similarity":
        a, b, tx, ty = q
        return np.array([[a, -b, tx], [b, a, ty], [0, 0, 1.0]])
    a11, a12, a21, a22, tx, ty = q
    return np.array([[a11, a12, tx], [a21, a22, ty], [0, 0, 1.0]])


def components(n: int, pairs: Sequence[PairMatch], usable: Sequence[bool]) -> np.ndarray:
    """Connected segment label of each frame in the verified-pair graph (-1: unusable)."""
    if n == 0:
        return np.zeros(0, int)
    rows = [p.i for p in pairs] + [p.j for p in pairs]
    cols = [p.j for p in pairs] + [p.i for p in pairs]
    g = sparse.coo_matrix((np.ones(len(rows)), (rows, cols)), shape=(n, n))
    _, labels = connected_components(g, directed=False)
    return np.where(np.asarray(usable), labels, -1)


def _params(model: str, S: np.ndarray) -> np.ndarray:
    if model == "similarity":
        return np.array([S[0, 0], S[1, 0], S[0, 2], S[1, 2]])
    return np.array([S[0, 0], S[0, 1], S[1, 0], S[1, 1], S[0, 2], S[1, 2]])


def refine(n: int, pairs: Sequence[PairMatch], priors: Sequence[Prior], initial: Dict[int, np.ndarray],
           cx: float, cy: float, model: str = "similarity", match_sigma_px: float = 1.0,
           points_per_pair: int = 30, gauge: Optional[int] = None) -> Placement:
    """Robust non-linear least squares over all frames' S_i (W_i = S_i . F).

    Pair residuals are measured in pixels, (S_j(p_j) - S_i(p_i)) / sqrt(s_i s_j) with s the
    transforms' scales, so shrinking the block does not lower them (no scale collapse);
    priors are in ground units divided by their sigma; soft-L1 loss down-weights outliers.
    """
    from scipy.optimize import least_squares

    k = N_PARAMS[model]
    frames = sorted(initial)
    col = {f: c for c, f in enumerate(frames)}
    F = flip(cx, cy)
    Finv = np.linalg.inv(F)
    rng = np.random.default_rng(0)
    pi_l, pj_l, ci_l, cj_l, pair_of = [], [], [], [], []
    for idx, p in enumerate(pairs):
        if p.i not in col or p.j not in col:
            continue
        sel = np.arange(len(p.src))
        if len(sel) > points_per_pair:
            sel = np.sort(rng.choice(sel, points_per_pair, replace=False))
        pi_l.append(transforms.apply(F, p.dst[sel]))
        pj_l.append(transforms.apply(F, p.src[sel]))
        ci_l.append(np.full(len(sel), col[p.i]))
        cj_l.append(np.full(len(sel), col[p.j]))
        pair_of.append(np.full(len(sel), idx))
    if not pi_l:
        raise ValueError("no pair constraints among the frames to refine")
    PI, PJ = np.concatenate(pi_l), np.concatenate(pj_l)
    CI, CJ = np.concatenate(ci_l), np.concatenate(cj_l)
    PAIR = np.concatenate(pair_of)
    pr = [p for p in priors if p.frame in col]
    PR_C = np.array([col[p.frame] for p in pr], int)
    PR_UV = transforms.apply(F, np.array([p.uv for p in pr], float)) if pr else np.zeros((0, 2))
    PR_XY = np.array([p.xy for p in pr], float).reshape(-1, 2)
    PR_S = np.array([p.sigma for p in pr], float)

    def apply_params(q, c, pts):
        if model == "similarity":
            a, b, tx, ty = q[c, 0], q[c, 1], q[c, 2], q[c, 3]
            return np.stack([a * pts[:, 0] - b * pts[:, 1] + tx, b * pts[:, 0] + a * pts[:, 1] + ty], 1)
        a11, a12, a21, a22, tx, ty = (q[c, m] for m in range(6))
        return np.stack([a11 * pts[:, 0] + a12 * pts[:, 1] + tx, a21 * pts[:, 0] + a22 * pts[:, 1] + ty], 1)

    def scale(q):
        if model == "similarity":
            return np.hypot(q[:, 0], q[:, 1])
        return np.sqrt(np.abs(q[:, 0] * q[:, 3] - q[:, 1] * q[:, 2]))

    def fun(x):
        q = x.reshape(-1, k)
        s = scale(q)
        d = (apply_params(q, CI, PI) - apply_params(q, CJ, PJ)) / np.sqrt(s[CI] * s[CJ])[:, None]
        out = [d.ravel() / match_sigma_px]
        if len(pr):
            out.append(((apply_params(q, PR_C, PR_UV) - PR_XY) / PR_S[:, None]).ravel())
        if gauge is not None:
            g = q[col[gauge]]
            out.append((g - x0.reshape(-1, k)[col[gauge]]) * 1e3)
        return np.concatenate(out)

    x0 = np.concatenate([_params(model, initial[f] @ Finv) for f in frames])
    m_pairs = 2 * len(PI)
    rows = np.repeat(np.arange(m_pairs), 2 * k)
    cidx = np.stack([CI, CJ], 1).repeat(2, axis=0)
    cols = (cidx[:, :, None] * k + np.arange(k)).reshape(m_pairs, 2 * k).ravel()
    blocks = [sparse.coo_matrix((np.ones(len(rows)), (rows, cols)), shape=(m_pairs, k * len(frames)))]
    if len(pr):
        r2 = np.repeat(np.arange(2 * len(pr)), k)
        c2 = (np.repeat(PR_C, 2)[:, None] * k + np.arange(k)).ravel()
        blocks.append(sparse.coo_matrix((np.ones(len(r2)), (r2, c2)), shape=(2 * len(pr), k * len(frames))))
    if gauge is not None:
        r3 = np.arange(k)
        blocks.append(sparse.coo_matrix((np.ones(k), (r3, col[gauge] * k + r3)), shape=(k, k * len(frames))))
    sparsity = sparse.vstack(blocks)
    sol = least_squares(fun, x0, jac_sparsity=sparsity, loss="soft_l1", f_scale=2.0, x_scale="jac",
                        max_nfev=200, method="trf")
    q = sol.x.reshape(-1, k)
    res = fun(sol.x)
    pair_res = res[:m_pairs].reshape(-1, 2)
    pair_rms = {}
    for idx in np.unique(PAIR):
        sel = PAIR == idx
        pair_rms[(pairs[idx].i, pairs[idx].j)] = float(np.sqrt(np.mean(np.sum(pair_res[sel] ** 2, 1)))) * match_sigma_px
    prior_res = {}
    if len(pr):
        pres = (apply_params(q, PR_C, PR_UV) - PR_XY)
        prior_res = {p.frame: pres[m] for m, p in enumerate(pr)}
    out = {f: _to_matrix(model, q[col[f]]) @ F for f in frames}
    return Placement(out, {}, pair_rms, prior_res, [])


def incremental(n: int, pairs: Sequence[PairMatch], start: int, W0: np.ndarray) -> Dict[int, np.ndarray]:
    """Chain pairwise transforms in flight order: each new frame registered to the best-confidence
    already-placed frame it overlaps (T_k = T_j . H_jk)."""
    placed = {start: W0}
    by_frame: Dict[int, List[PairMatch]] = {}
    for p in pairs:
        by_frame.setdefault(p.i, []).append(p)
        by_frame.setdefault(p.j, []).append(p)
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
    return placed
