"""Pose bundle adjustment: camera poses (x, y, height, yaw, pitch, roll) over the ground, optionally
a grid of ground heights and the camera's own parameters (self-calibration), from the pairwise
matches plus GPS, height and GCP priors.

Residuals are the ground disagreement of the two rays of each sampled match, in pixels; GPS
fixes the ground point of the principal ray, a recorded height the camera height, a GCP the
ground point of its ray. Gauss-Newton with soft-L1 (IRLS) weights and a sparse solve; the few camera parameters are
dense columns beside the pose and height blocks.
"""
from __future__ import annotations

import logging
import math
from dataclasses import dataclass, field, replace
from typing import Dict, List, Optional, Sequence, Tuple

import numpy as np
from scipy import sparse

from ..camera.model import Camera
from . import terrain
from .intrinsics import LensModel, keeps_extension, rays
from .matching import PairMatch
from .placement import (MATCH_CHUNK, Placement, Prior, jacobian_rows, local_scale_heading, normal_sum, pair_rms,
                        pair_samples, pose_homography, rotation_partials, rotations, sparse_solve)
from . import transforms

log = logging.getLogger(__name__)

OUTLIER_REL = 0.006 * math.sqrt(2.0)  # OpenSfM's bundle outlier threshold (0.006 of the image size), for 2 rays
LM_DAMPING = 1e-6  # relative to the normal matrix's diagonal: a Gauss-Newton step while the cost falls
ACCEPT_GAIN = 0.9  # a solved lens must cut the robust cost by 10 %: less is noise fitted, not a lens
HeightPriors = Dict[int, Tuple[float, float]]  # frame -> (camera height above the datum, sigma), metres
TiltPriors = Dict[int, Tuple[float, float, float]]  # frame -> (pitch, roll off nadir, sigma), degrees


@dataclass(frozen=True)
class Calibration:
    """What self-calibration did: the camera it solved (or None when it fell back), why, and the
    robust cost with the start camera and with the solved one."""

    camera: Optional[Camera]
    model: Tuple[str, ...]
    reason: str
    cost_start: float
    cost_solved: float
    sigmas: Dict[str, float] = field(default_factory=dict)

    def to_dict(self) -> dict:
        return {"solved": self.camera is not None, "model": list(self.model), "reason": self.reason,
                "cost_start": self.cost_start, "cost_solved": self.cost_solved, "sigmas": self.sigmas}


def _slopes(q: np.ndarray, idx: np.ndarray, r: np.ndarray) -> np.ndarray:
    """Ground displacement per metre of height of rays `r` of the frames `idx` of poses `q`."""
    d = np.einsum("nij,nj->ni", rotations(q)[idx], r)
    return d[:, :2] / -d[:, 2:3]


def _ground(q: np.ndarray, idx: np.ndarray, r: np.ndarray, z) -> np.ndarray:
    """Where rays `r` of the frames `idx` meet the ground at height(s) `z`."""
    return q[idx, :2] + (q[idx, 2] - z)[:, None] * _slopes(q, idx, r)


def _ground_jacobian(q: np.ndarray, idx: np.ndarray, r: np.ndarray, z, R: np.ndarray, dR: np.ndarray):
    """d ground / d pose (N, 2, 6) of rays `r` of the frames `idx` met at height(s) `z` (see _ground),
    with `R`, `dR` the poses' rotation_partials. For a ray d = R r the ground point moves with the
    height by the slope a = d_xy / -d_z; an angle moving d by d' moves a by (d'_xy + a d'_z) / -d_z."""
    d = np.einsum("nij,nj->ni", R[idx], r)
    inv = 1.0 / -d[:, 2]
    a = d[:, :2] * inv[:, None]
    lever = (q[idx, 2] - z) * inv
    J = np.zeros((len(idx), 2, 6))
    J[:, 0, 0] = J[:, 1, 1] = 1.0
    J[:, :, 2] = a
    for p_ in range(3):
        dd = np.einsum("nij,nj->ni", dR[p_][idx], r)
        J[:, :, 3 + p_] = lever[:, None] * (dd[:, :2] + a * dd[:, 2:3])
    return J


def _pair_jacobian(pb: "_PoseProblem", q: np.ndarray, z_pair, D: np.ndarray, R: np.ndarray, dR: np.ndarray):
    """Analytic d pair_res / d pose of frame i and of frame j, (N, 2, 6) each, at the residuals `D`
    (pair_res): the rays' ground points moved by the pose, and the pixel scale sqrt(h_i h_j) / f by
    the heights."""
    Ji = _ground_jacobian(q, pb.CI, pb.RI, z_pair, R, dR)
    Jj = _ground_jacobian(q, pb.CJ, pb.RJ, z_pair, R, dR)
    nrm = pb.pair_norm(q, q)
    Ji *= nrm[:, None, None]
    Jj *= -nrm[:, None, None]
    Ji[:, :, 2] -= 0.5 * D / q[pb.CI, 2][:, None]
    Jj[:, :, 2] -= 0.5 * D / q[pb.CJ, 2][:, None]
    return Ji, Jj


def _prior_jacobian(pb: "_PoseProblem", q: np.ndarray, z_prior, R: np.ndarray, dR: np.ndarray) -> np.ndarray:
    """Analytic d prior_res / d pose of the prior's frame (N, 2, 6)."""
    J = _ground_jacobian(q, pb.PR_C, pb.PR_R, z_prior, R, dR)
    if pb.centred and pb.PR_CENTRE.any():
        J[pb.PR_CENTRE, :, 2:] = 0.0
    return J / pb.PR_S[:, None, None]


def _irls_weights(r: np.ndarray, robust_scale: float) -> np.ndarray:
    """Square roots of the soft-L1 weights of residual rows (N, 2)."""
    return np.sqrt(1.0 / np.sqrt(1.0 + np.sum(r ** 2, 1) / robust_scale ** 2))


def _robust_cost(r: np.ndarray, robust_scale: float) -> float:
    """Soft-L1 cost of residual rows (N, 2): what the IRLS iterations minimise."""
    return float(np.sum(2.0 * (np.sqrt(1.0 + np.sum(r ** 2, 1) / robust_scale ** 2) - 1.0)) * robust_scale ** 2)


@dataclass(frozen=True)
class _PoseProblem:
    """The fixed data of a pose solve: sampled matches (raw pixels DI/DJ of frames CI/CJ, and
    their rays through `camera`), position priors (frames PR_C, pixels PR_UV seen at PR_XY with
    sigma PR_S), height priors, the tilt prior of every frame (centre TILT, sigma TILT_S, radians),
    control points of known height (GZ_XY at GZ_Z, sigma GZ_S) and settings. `centred`: the priors
    flagged PR_CENTRE hold the camera centre instead of their pixel's ground point."""

    camera: Camera
    DI: np.ndarray
    DJ: np.ndarray
    CI: np.ndarray
    CJ: np.ndarray
    RI: np.ndarray
    RJ: np.ndarray
    PR_C: np.ndarray
    PR_UV: np.ndarray
    PR_R: np.ndarray
    PR_XY: np.ndarray
    PR_S: np.ndarray
    H_C: np.ndarray
    H_Z: np.ndarray
    H_S: np.ndarray
    match_sigma_px: float
    robust_scale: float
    TILT: np.ndarray
    TILT_S: np.ndarray
    GZ_XY: np.ndarray
    GZ_Z: np.ndarray
    GZ_S: float
    curvature_sigma_m: float
    gauge: Optional[int]
    q_gauge: Optional[np.ndarray]
    PR_CENTRE: np.ndarray = field(default_factory=lambda: np.zeros(0, bool))
    centred: bool = False

    def with_camera(self, camera: Camera) -> "_PoseProblem":
        """The same problem with every ray recomputed through `camera`."""
        return replace(self, camera=camera, RI=rays(camera, self.DI), RJ=rays(camera, self.DJ),
                       PR_R=rays(camera, self.PR_UV) if len(self.PR_C) else self.PR_R)

    def keeping(self, matches: np.ndarray) -> "_PoseProblem":
        """The same problem with only the sampled matches flagged in `matches`."""
        return replace(self, DI=self.DI[matches], DJ=self.DJ[matches], CI=self.CI[matches], CJ=self.CJ[matches],
                       RI=self.RI[matches], RJ=self.RJ[matches])

    def without_heights(self) -> "_PoseProblem":
        """The same problem with the camera heights left free."""
        none = np.zeros(0)
        return replace(self, H_C=none.astype(int), H_Z=none, H_S=none)

    def pair_norm(self, qi: np.ndarray, qj: np.ndarray) -> np.ndarray:
        """Metres -> pixels at the two frames' mean scale, per match."""
        f = math.sqrt(self.camera.fx * self.camera.fy)  # the current focal length: pixels stay pixels
        return f / (np.sqrt(qi[self.CI, 2] * qj[self.CJ, 2]) * self.match_sigma_px)

    def pair_res(self, qi: np.ndarray, qj: np.ndarray, z) -> np.ndarray:
        """Ground disagreement of each match's two rays (pixels), frame i posed by `qi`, j by `qj`."""
        nrm = self.pair_norm(qi, qj)
        return (_ground(qi, self.CI, self.RI, z) - _ground(qj, self.CJ, self.RJ, z)) * nrm[:, None]

    def centred_priors(self) -> "_PoseProblem":
        """The same problem with GPS held at the camera centres of frames with a recorded attitude."""
        return replace(self, centred=True)

    def prior_res(self, q: np.ndarray, z) -> np.ndarray:
        """Prior misfits in sigmas: where the prior's ray (the principal point for GPS) meets the ground,
        or, centred, the camera centre itself. GPS measures the centre, and a tilt t moves the principal
        ray's ground point by h tan t (8.7 m at 1000 m for 0.5 deg); but with an unknown lens the tilt
        trades against position, so the centre is held only once the lens is known (Brighton Beach's
        real photos, EXIF lens, went 0.23 -> 1.5 m off when it always was)."""
        if not len(self.PR_C):
            return np.zeros((0, 2))
        g = _ground(q, self.PR_C, self.PR_R, z)
        if self.centred and self.PR_CENTRE.any():
            g = np.where(self.PR_CENTRE[:, None], q[self.PR_C, :2], g)
        return (g - self.PR_XY) / self.PR_S[:, None]


def _tilt_table(frames: List[int], tilts: Optional[TiltPriors], tilt_sigma_deg: float) -> Tuple[np.ndarray, np.ndarray]:
    """Tilt prior centres (nf, 2) and sigmas (nf,) in radians: the frame's own prior, else nadir
    with `tilt_sigma_deg`."""
    table = np.array([(tilts or {}).get(f, (0.0, 0.0, tilt_sigma_deg)) for f in frames], float).reshape(-1, 3)
    return np.radians(table[:, :2]), np.radians(table[:, 2])


def _problem(pairs, priors, frames, col, camera, heights, match_sigma_px, points_per_pair, robust_scale,
             tilt: Tuple[np.ndarray, np.ndarray], curvature_sigma_m, gauge, q,
             ground=(np.zeros((0, 3)), 1.0), centred: bool = False) -> _PoseProblem:
    DI, DJ, CI, CJ, _ = pair_samples(pairs, col, points_per_pair)
    pr = [p for p in priors if p.frame in col]
    hp = sorted((col[k], h, s) for k, (h, s) in (heights or {}).items() if k in col)
    PR_UV = np.array([p.uv for p in pr], float).reshape(-1, 2)
    empty = np.zeros((0, 3))
    pb = _PoseProblem(camera, DI, DJ, CI, CJ, empty, empty, np.array([col[p.frame] for p in pr], int), PR_UV, empty,
                      np.array([p.xy for p in pr], float).reshape(-1, 2), np.array([p.sigma for p in pr], float),
                      np.array([c for c, _, _ in hp], int), np.array([h for _, h, _ in hp], float),
                      np.array([s for _, _, s in hp], float),
                      match_sigma_px, robust_scale, tilt[0], tilt[1],
                      np.asarray(ground[0], float).reshape(-1, 3)[:, :2], np.asarray(ground[0], float).reshape(-1, 3)[:, 2],
                      float(ground[1]),
                      curvature_sigma_m, col[gauge] if gauge is not None else None,
                      q[col[gauge]].copy() if gauge is not None else None,
                      np.array([p.centre for p in pr], bool), centred)
    return pb.with_camera(camera)


def _initial_poses(initial: Dict[int, np.ndarray], frames: List[int], f_mean: float, cx: float, cy: float,
                   tilt: np.ndarray) -> np.ndarray:
    """Poses [x, y, h, yaw, pitch, roll] with the given tilts (rad) whose principal ray meets the
    ground where similarity transforms `initial` put the principal point, at their scale there
    (a ray tilted by t sees a pixel footprint (h / f)^2 / cos^3 t)."""
    q = np.zeros((len(frames), 6))
    for c, f in enumerate(frames):
        s, heading = local_scale_heading(initial[f], cx, cy)
        centre = transforms.apply(initial[f], np.array([[cx, cy]]))[0]
        q[c] = [centre[0], centre[1], 0.0, math.radians(heading), tilt[c, 0], tilt[c, 1]]
        axis = rotations(q[c:c + 1])[0][:, 2]
        q[c, 2] = s * f_mean * (-axis[2]) ** 1.5
        q[c, :2] -= q[c, 2] * axis[:2] / -axis[2]
    return q


def _heights_at(pb: _PoseProblem, q: np.ndarray, grid, zn: np.ndarray):
    """Ground heights under each match (where frame i's ray meets the surface) and each prior."""
    if grid is None:
        return np.zeros(len(pb.CI)), np.zeros(len(pb.PR_C)), None, None
    wi, ni = grid.weights(*_ground(q, pb.CI, pb.RI, grid.sample(zn, *_ground(q, pb.CI, pb.RI, 0.0).T)).T)
    wpr, npr = grid.weights(*pb.PR_XY.T)
    return np.sum(wi * zn[ni], 1), np.sum(wpr * zn[npr], 1), wi, ni


def _ray_derivatives(camera: Camera, lens: LensModel, theta: np.ndarray, pixels: np.ndarray,
                     r: np.ndarray) -> np.ndarray:
    """d ray / d theta (P, N, 3) of the rays `r` through raw `pixels`, by implicit differentiation
    of the Brown model pixel = distort(ray; theta): no iterative undistortion per parameter."""
    n = r[:, :2]
    base = np.stack(camera.distort_normalized(n[:, 0], n[:, 1]), 1)
    eps = 1e-7
    jx = (np.stack(camera.distort_normalized(n[:, 0] + eps, n[:, 1]), 1) - base) / eps
    jy = (np.stack(camera.distort_normalized(n[:, 0], n[:, 1] + eps), 1) - base) / eps
    inv = np.linalg.inv(np.stack([jx, jy], 2))  # (N, 2, 2): d ray / d pixel
    out = np.zeros((len(theta), len(n), 3))
    for p_, step in enumerate(lens.steps()):
        t = theta.copy()
        t[p_] += step
        moved = lens.camera(t)
        d_pix = (np.stack(moved.distort_normalized(n[:, 0], n[:, 1]), 1) - base) / step
        out[p_, :, :2] = -np.einsum("nij,nj->ni", inv, d_pix)
    return out


def _lens_pair_columns(pb: _PoseProblem, q, z_pair, lens: LensModel, theta, r0, wp) -> np.ndarray:
    """Dense Jacobian columns (N, 2, P) of the weighted pair residuals over the P free camera parameters."""
    di = _ray_derivatives(pb.camera, lens, theta, pb.DI, pb.RI)
    dj = _ray_derivatives(pb.camera, lens, theta, pb.DJ, pb.RJ)
    cols = []
    for p_, h in enumerate(lens.steps()):
        t = theta.copy()
        t[p_] += h
        moved = replace(pb, camera=lens.camera(t), RI=pb.RI + h * di[p_], RJ=pb.RJ + h * dj[p_])
        cols.append((moved.pair_res(q, q, z_pair) - r0) / h * wp[:, None])
    return np.stack(cols, 2)


def _lens_prior_columns(pb: _PoseProblem, q, z_prior, lens: LensModel, theta, g0, wg) -> np.ndarray:
    """Dense Jacobian columns (N, 2, P) of the weighted prior residuals over the P free camera parameters."""
    dr = _ray_derivatives(pb.camera, lens, theta, pb.PR_UV, pb.PR_R)
    cols = []
    for p_, h in enumerate(lens.steps()):
        t = theta.copy()
        t[p_] += h
        moved = replace(pb, camera=lens.camera(t), PR_R=pb.PR_R + h * dr[p_])
        cols.append((moved.prior_res(q, z_prior) - g0) / h * wg[:, None])
    return np.stack(cols, 2)


def _match_rows(pb: _PoseProblem, q: np.ndarray, grid, z_pair, wi, ni, lens: Optional[LensModel],
                theta: Optional[np.ndarray], R: np.ndarray, dR: np.ndarray, n_par: int):
    """Weighted Jacobian rows (one CSR block, two rows per sampled match) and residuals of the matches of `pb`, with
    `R`, `dR` the poses' rotation_partials; columns as in _normal_equations."""
    nf, k = q.shape
    r0 = pb.pair_res(q, q, z_pair)
    wp = _irls_weights(r0, pb.robust_scale)
    Ji, Jj = _pair_jacobian(pb, q, z_pair, r0, R, dR)
    frame = np.arange(k)
    parts = [(pb.CI[:, None] * k + frame, Ji * wp[:, None, None]), (pb.CJ[:, None] * k + frame, Jj * wp[:, None, None])]
    if grid is not None:  # d r / d z_node = -(a_i - a_j) * nrm * bilinear weight
        da = -(_slopes(q, pb.CI, pb.RI) - _slopes(q, pb.CJ, pb.RJ)) * (pb.pair_norm(q, q) * wp)[:, None]
        parts.append((k * nf + ni, da[:, :, None] * wi[:, None, :]))
    if lens is not None:
        n_theta = len(theta)
        parts.append((np.broadcast_to(n_par - n_theta + np.arange(n_theta), (len(pb.CI), n_theta)),
                      _lens_pair_columns(pb, q, z_pair, lens, theta, r0, wp)))
    return [jacobian_rows(parts, n_par)], [(r0 * wp[:, None]).ravel()]


def _prior_rows(pb: _PoseProblem, q: np.ndarray, grid, zn: np.ndarray, z_prior, lens: Optional[LensModel],
                theta: Optional[np.ndarray], R: np.ndarray, dR: np.ndarray, n_par: int):
    """Weighted Jacobian rows (CSR blocks) and residuals of the position priors and the weak priors (_regularisers)."""
    k = q.shape[1]
    blocks, rhs = [], []
    if len(pb.PR_C):
        g0 = pb.prior_res(q, z_prior)
        wg = _irls_weights(g0, pb.robust_scale)
        parts = [(pb.PR_C[:, None] * k + np.arange(k), _prior_jacobian(pb, q, z_prior, R, dR) * wg[:, None, None])]
        if lens is not None:
            n_theta = len(theta)
            parts.append((np.broadcast_to(n_par - n_theta + np.arange(n_theta), (len(pb.PR_C), n_theta)),
                          _lens_prior_columns(pb, q, z_prior, lens, theta, g0, wg)))
        blocks.append(jacobian_rows(parts, n_par))
        rhs.append((g0 * wg[:, None]).ravel())
    _regularisers(pb, q, grid, zn, lens, theta, n_par, blocks, rhs)
    return [b.tocsr() for b in blocks], rhs


def _regularisers(pb: _PoseProblem, q, grid, zn, lens, theta, n_par: int, blocks: list, rhs: list) -> None:
    """Rows of the weak priors: tilt near its prior (the XMP attitude or nadir), recorded heights,
    the gauge frame (no priors), smooth ground, and the camera near its start."""
    nf, k = q.shape
    tilt_rows = np.arange(2 * nf)
    tilt_cols = (np.arange(nf)[:, None] * k + np.array([4, 5])).ravel()
    inv = np.repeat(1.0 / pb.TILT_S, 2)
    blocks.append(sparse.csr_matrix((inv, (tilt_rows, tilt_cols)), shape=(2 * nf, n_par)))
    rhs.append((q[:, 4:6] - pb.TILT).ravel() * inv)
    if len(pb.H_C):
        blocks.append(sparse.csr_matrix((1.0 / pb.H_S, (np.arange(len(pb.H_C)), pb.H_C * k + 2)),
                                        shape=(len(pb.H_C), n_par)))
        rhs.append((q[pb.H_C, 2] - pb.H_Z) / pb.H_S)
    if pb.gauge is not None:
        g_cols = pb.gauge * k + np.arange(4)
        blocks.append(sparse.csr_matrix((np.full(4, 1e3), (np.arange(4), g_cols)), shape=(4, n_par)))
        rhs.append((q[pb.gauge, :4] - pb.q_gauge[:4]) * 1e3)
    if grid is not None:
        R = grid.regulariser(pb.curvature_sigma_m)
        target = np.zeros(R.shape[0])
        if len(pb.GZ_Z) >= 3:
            R = sparse.vstack([R, _height_differences(grid, pb)]).tocsr()
            target = np.r_[target, (pb.GZ_Z - pb.GZ_Z.mean()) / pb.GZ_S]
        blocks.append(sparse.hstack([sparse.csr_matrix((R.shape[0], k * nf)), R,
                                     sparse.csr_matrix((R.shape[0], n_par - k * nf - grid.size))]).tocsr())
        rhs.append(R @ zn - target)
    if lens is not None:
        s = lens.sigmas()
        n_theta = len(theta)
        blocks.append(sparse.csr_matrix((1.0 / s, (np.arange(n_theta), n_par - n_theta + np.arange(n_theta))),
                                        shape=(n_theta, n_par)))
        rhs.append((theta - lens.values(lens.start)) / s)


def _height_differences(grid, pb: _PoseProblem) -> sparse.csr_matrix:
    """Rows (one per control point of known height, / GZ_S) of the ground height at each point less
    their mean: with GCPs alone the ground's overall slope would trade with the cameras' common tilt
    (curvature costs nothing for a plane); their heights fix it, whatever the datum."""
    w, idx = grid.weights(*pb.GZ_XY.T)
    C = np.zeros((len(w), grid.size))
    np.add.at(C, (np.repeat(np.arange(len(w)), 4), idx.ravel()), w.ravel())
    return sparse.csr_matrix((C - C.mean(0)) / pb.GZ_S)


@dataclass
class _State:
    """Where a Gauss-Newton run ended: poses, height nodes, heights under matches and priors, the
    camera parameters and the last normal matrix (for their uncertainty)."""

    q: np.ndarray
    zn: np.ndarray
    z_pair: np.ndarray
    z_prior: np.ndarray
    theta: Optional[np.ndarray] = None
    normal: Optional[sparse.csc_matrix] = None


def _objective(pb: _PoseProblem, q: np.ndarray, grid, zn: np.ndarray, lens: Optional[LensModel],
               theta: Optional[np.ndarray]) -> float:
    """The robust cost the iterations minimise: soft-L1 over matches and GCPs, squares of the weak priors."""
    if lens is not None:
        pb = pb.with_camera(lens.camera(theta))
    z_pair, z_prior, _, _ = _heights_at(pb, q, grid, zn)
    blocks: list = []
    rhs: list = []
    n_par = q.size + len(zn) + (len(theta) if lens is not None else 0)
    _regularisers(pb, q, grid, zn, lens, theta, n_par, blocks, rhs)
    cost = _robust_cost(pb.pair_res(q, q, z_pair), pb.robust_scale) + sum(float(v @ v) for v in rhs)
    return cost + (_robust_cost(pb.prior_res(q, z_prior), pb.robust_scale) if len(pb.PR_C) else 0.0)


def _normal_equations(pb: _PoseProblem, q: np.ndarray, grid, zn: np.ndarray, z_pair, z_prior, wi, ni,
                      lens: Optional[LensModel] = None, theta: Optional[np.ndarray] = None
                      ) -> Tuple[sparse.csc_matrix, np.ndarray]:
    """A^T A and -A^T r of one Gauss-Newton step over poses, height nodes and (with `lens`) the free
    camera parameters, in that column order; A the weighted Jacobian, r the weighted residuals. The
    sampled matches' rows (2 per match, 16 to 25 entries each) are built and multiplied MATCH_CHUNK
    matches at a time: the whole Jacobian and its temporaries took 270 MB at 1,000 photos, growing
    with the survey, where the normal matrix takes a tenth of that."""
    nf, k = q.shape
    n_par = k * nf + len(zn) + (len(theta) if lens is not None else 0)
    R, dR = rotation_partials(q)
    N, g = normal_sum(None, np.zeros(n_par), *_prior_rows(pb, q, grid, zn, z_prior, lens, theta, R, dR, n_par))
    for s in range(0, len(pb.CI), MATCH_CHUNK):
        part = slice(s, s + MATCH_CHUNK)
        N, g = normal_sum(N, g, *_match_rows(pb.keeping(part), q, grid, z_pair[part], None if wi is None else wi[part],
                                             None if ni is None else ni[part], lens, theta, R, dR, n_par))
    return N, g


def _solve_poses(pb: _PoseProblem, q: np.ndarray, iterations: int, grid=None, zn: Optional[np.ndarray] = None,
                 lens: Optional[LensModel] = None, theta: Optional[np.ndarray] = None) -> _State:
    """Levenberg-Marquardt over poses (and the height nodes `zn` of `grid`, and the camera parameters
    `theta` of `lens`, when given): a step is taken only when it lowers the robust cost, else the
    damping grows. Plain Gauss-Newton oscillated on a tilted GCP-only flight with the lens free
    (pitch jumping 20 deg between iterations, the cost going up)."""
    nf, k = q.shape
    zn = zn if zn is not None else np.zeros(0)
    theta = None if lens is None else (lens.values(lens.start) if theta is None else theta.copy())
    n_geo = k * nf + len(zn)
    N = None
    damping = LM_DAMPING
    cost = _objective(pb, q, grid, zn, lens, theta)
    for _ in range(iterations):
        pbi = pb.with_camera(lens.camera(theta)) if lens is not None else pb
        z_pair, z_prior, wi, ni = _heights_at(pbi, q, grid, zn)
        N0, g = _normal_equations(pbi, q, grid, zn, z_pair, z_prior, wi, ni, lens, theta)
        if lens is not None:  # kept for the camera parameters' uncertainty (_theta_sigmas)
            N = N0 + sparse.diags(N0.diagonal() * LM_DAMPING + 1e-12)
        while damping < 1e6:
            step = sparse_solve(N0 + sparse.diags(N0.diagonal() * damping + 1e-12), g)
            trial = (q + step[:k * nf].reshape(nf, k), zn + step[k * nf:n_geo],
                     None if lens is None else theta + step[n_geo:])
            trial_cost = _objective(pb, trial[0], grid, trial[1], lens, trial[2])
            if np.isfinite(trial_cost) and trial_cost <= cost:
                break
            damping *= 10.0
        else:
            break
        dq = trial[0] - q
        q, zn, theta, cost = trial[0], trial[1], trial[2], trial_cost
        damping = max(LM_DAMPING, damping / 10.0)
        if np.abs(dq[:, :3]).max() < 1e-3 and np.abs(dq[:, 3:]).max() < 1e-6 and \
                np.abs(step[k * nf:n_geo]).max(initial=0.0) < 1e-3 and \
                (lens is None or np.all(np.abs(step[n_geo:]) < lens.steps())):
            break
    if lens is not None:
        pb = pb.with_camera(lens.camera(theta))
    z_pair, z_prior, _, _ = _heights_at(pb, q, grid, zn)
    return _State(q, zn, z_pair, z_prior, theta, N)


def _finite(state: _State) -> bool:
    """Whether a solve ended on finite poses (and camera parameters)."""
    return bool(np.all(np.isfinite(state.q)) and (state.theta is None or np.all(np.isfinite(state.theta))))


def _theta_sigmas(state: _State, n_theta: int) -> np.ndarray:
    """Standard deviations of the camera parameters from the last normal matrix (unit weight)."""
    n = state.normal.shape[0]
    E = np.zeros((n, n_theta))
    E[n - n_theta + np.arange(n_theta), np.arange(n_theta)] = 1.0
    cov = sparse_solve(state.normal, E).reshape(n, n_theta)
    return np.sqrt(np.abs(np.diag(cov[n - n_theta:])))


def _self_calibrate(pb: _PoseProblem, start: _State, lens: LensModel, iterations: int) -> Tuple[_PoseProblem, _State, Calibration]:
    """Solve the camera with the poses; keep it only if it lowers the robust cost clearly and is
    well determined, then try k3, p1, p2 and keep them if they cut the cost by EXTEND_GAIN. Falls
    back to the start camera (saying why) otherwise. As OpenSfM does after a bundle, matches the
    solved model leaves far off are dropped and the camera solved again: on a town flight tilted 14 deg,
    cross-line pairs matched on a roof plane (20-30 px off the ground) pulled cy 60 px off. The problem
    returned holds the matches kept (all of them when it falls back)."""
    full = pb
    state = _solve_poses(pb, start.q, iterations, lens=lens)
    if _finite(state):
        off = np.linalg.norm(pb.with_camera(lens.camera(state.theta)).pair_res(state.q, state.q, state.z_pair), axis=1)
        keep = off <= OUTLIER_REL * max(pb.camera.width, pb.camera.height) / pb.match_sigma_px
        if not keep.all() and keep.sum() >= 0.5 * keep.size:
            log.debug("self-calibration: %d of %d sampled matches off the solved model dropped", (~keep).sum(), keep.size)
            pb = pb.keeping(keep)
            start = replace(start, z_pair=start.z_pair[keep])
            state = _solve_poses(pb, start.q, iterations, lens=lens)
    cost0 = _robust_cost(pb.pair_res(start.q, start.q, start.z_pair), pb.robust_scale)
    solved = pb.with_camera(lens.camera(state.theta))
    cost1 = _robust_cost(solved.pair_res(state.q, state.q, state.z_pair), pb.robust_scale)
    finite = _finite(state)
    sig = _theta_sigmas(state, len(state.theta)) if finite else np.full(len(state.theta), np.nan)
    named = dict(zip(lens.free, sig))
    f_rel = named.get("f", 0.0) / math.sqrt(pb.camera.fx * pb.camera.fy)
    why = ""
    if not finite or not np.all(np.isfinite(sig)):
        why = "the camera solve diverged"
    elif cost1 > ACCEPT_GAIN * cost0:
        why = (f"it did not lower the residuals clearly (robust cost {cost0:.0f} -> {cost1:.0f}, "
               f"{100 * (cost1 / cost0 - 1):+.1f} %; a solved lens must cut it by {100 * (1 - ACCEPT_GAIN):.0f} %)")
    elif abs(lens.camera(state.theta).fx / lens.start.fx - 1.0) > 2 * lens.focal_sigma:
        why = (f"the focal length went {100 * (lens.camera(state.theta).fx / lens.start.fx - 1):+.0f} % from the "
               f"EXIF value, beyond the {200 * lens.focal_sigma:.0f} % a camera's EXIF focal length is off")
    elif f_rel > 0.02 or named.get("k1", 0.0) > 0.05:
        why = f"the camera is poorly determined by these matches (sigma f {100 * f_rel:.1f} %, " \
              f"k1 {named.get('k1', 0.0):.3f})"
    if why:
        log.warning("self-calibration fell back to the %s camera: %s", lens.start.source, why)
        free = full.without_heights()  # the recorded heights were there to fix the focal length only
        return free, _solve_poses(free, start.q, iterations), Calibration(None, lens.free, why, cost0, cost1)
    model, theta, chosen, cost = lens.free, state.theta, state, cost1
    if lens.free[0] == "f":
        ext = replace(lens, free=lens.extended(), start=lens.camera(state.theta, lens.start.source))
        est = _solve_poses(pb, state.q, iterations, lens=ext)
        cost_ext = _robust_cost(pb.with_camera(ext.camera(est.theta)).pair_res(est.q, est.q, est.z_pair),
                                pb.robust_scale)
        log.debug("lens model selection: robust cost %.1f (%s) vs %.1f (%s)", cost1, "+".join(lens.free),
                  cost_ext, "+".join(ext.free))
        if np.all(np.isfinite(est.theta)) and keeps_extension(lens.camera(state.theta), ext.camera(est.theta),
                                                              cost1, cost_ext, lens.centre_sigma):
            model, theta, chosen, cost, lens = ext.free, est.theta, est, cost_ext, ext
            sig = _theta_sigmas(est, len(est.theta))
    camera = lens.camera(theta)
    log.info("self-calibrated camera (%s): f %.1f px (start %.1f), cx %.1f, cy %.1f, k1 %.4f, k2 %.4f; "
             "robust cost %.0f -> %.0f", "+".join(model), camera.fx, pb.camera.fx, camera.cx, camera.cy,
             camera.k1, camera.k2, cost0, cost)
    return pb.with_camera(camera), chosen, Calibration(camera, model, "", cost0, cost,
                                                     {n_: float(s) for n_, s in zip(model, sig)})


def refine_poses(pairs: Sequence[PairMatch], priors: Sequence[Prior], initial: Dict[int, np.ndarray],
                 camera: Camera, match_sigma_px: float = 1.0, points_per_pair: int = 30,
                 gauge: Optional[int] = None, tilt_sigma_deg: float = 3.0, iterations: int = 15,
                 robust_scale: float = 2.0, terrain_cell: Optional[float] = None, curvature_sigma_m: float = 0.5,
                 heights: Optional[HeightPriors] = None, lens: Optional[LensModel] = None,
                 tilts: Optional[TiltPriors] = None, ground_points: Optional[np.ndarray] = None,
                 ground_sigma_m: float = 0.1, lens_known: bool = False) -> Tuple[Placement, Optional[Calibration]]:
    """Bundle adjustment of camera poses over the ground, so tilts are modelled instead of absorbed
    as drift. The pairs' pixels are raw pixels of `camera` (pass the distortion-free camera when
    they were undistorted already). Starts from similarity transforms `initial`; the ground is the
    plane z = 0, then, with `terrain_cell` (m), a grid of ground heights solved jointly (bilinear,
    curvature-regularised): the rays of a match must meet on it. With `lens`, the camera's free
    parameters are solved too (self-calibration); the Calibration says what came of it. `tilts`
    gives frames their own tilt prior (start and centre, e.g. the XMP gimbal attitude); the others
    start at nadir with a nadir prior of `tilt_sigma_deg`. `ground_points` (N, 3: x, y, z of control
    points, z in any datum) hold the solved ground's height differences between them, within
    `ground_sigma_m`, when there are three or more. GPS priors flagged `centre` hold the camera
    centres once the lens is known: from the start with `lens_known` (a camera file), else after
    an accepted self-calibration."""
    frames = sorted(initial)
    col = {f: c for c, f in enumerate(frames)}
    tilt = _tilt_table(frames, tilts, tilt_sigma_deg)
    q = _initial_poses(initial, frames, math.sqrt(camera.fx * camera.fy), camera.cx, camera.cy, tilt[0])
    pb = _problem(pairs, priors, frames, col, camera, heights, match_sigma_px, points_per_pair, robust_scale,
                  tilt, curvature_sigma_m, gauge, q,
                  (ground_points if ground_points is not None else np.zeros((0, 3)), ground_sigma_m),
                  lens_known and lens is None)
    state = _solve_poses(pb, q, 5 if (terrain_cell or lens) else iterations)  # a start for what follows
    calibration = None
    if lens is not None:
        pb, state, calibration = _self_calibrate(pb, state, lens, 8 if terrain_cell else iterations)
        # over the terrain the focal length stays as solved over the plane: with free ground heights it
        # would trade against the datum (a metre of mean ground height is 1 % of f at 100 m)
        lens = replace(lens, start=calibration.camera, free=tuple(n for n in calibration.model if n != "f")) \
            if calibration.camera else None
        if calibration.camera is not None:
            # the recorded heights were there to fix the focal length: once it is solved they are left
            # out, as with a camera file. Kept, their datum (take-off) and noise fight the solved f and
            # pull the tilts, so frames follow their own GPS: 2.48 m absolute at 1000 m, 1.84 m at 5 m sigma
            pb = pb.centred_priors().without_heights()
            if not terrain_cell:
                state = _solve_poses(pb, state.q, iterations)
    if terrain_cell and calibration is not None and calibration.camera is None:
        log.warning("terrain not modelled: without a calibrated camera the unmodelled lens distortion would "
                    "bend the ground into a dome, so the mosaic is planar; a camera file (CAMERA, e.g. from "
                    "uavmosaic:calibrate_chessboard, or CAMERA_OUT of a flight that solved it) lets it be modelled")
        terrain_cell = None
    heights_field, grid = None, None
    if terrain_cell:
        grid = terrain.NodeGrid.covering(_ground(state.q, pb.CI, pb.RI, 0.0), terrain_cell)
        state = _solve_poses(pb, state.q, iterations, grid, np.zeros(grid.size), lens=lens)
        if lens is not None:
            pb = pb.with_camera(lens.camera(state.theta))
            calibration = replace(calibration, camera=pb.camera)
        heights_field = grid.field(state.zn)
    cam = pb.camera
    prior = pb.prior_res(state.q, state.z_prior)
    pr = [p for p in priors if p.frame in col]
    out = {f: pose_homography(state.q[col[f]], cam.fx, cam.fy, cam.cx, cam.cy) for f in frames}
    DI, DJ, CI, CJ, pair_of = pair_samples(pairs, col, points_per_pair)
    every = replace(pb, DI=DI, DJ=DJ, CI=CI, CJ=CJ).with_camera(cam)  # the pairs' residuals over all their matches
    z_every = _heights_at(every, state.q, grid, state.zn)[0]
    return Placement(out, pair_rms(pairs, pair_of, every.pair_res(state.q, state.q, z_every), match_sigma_px),
                     {p.frame: prior[m_] * p.sigma for m_, p in enumerate(pr)},
                     {f: state.q[col[f]].copy() for f in frames}, heights_field), calibration
