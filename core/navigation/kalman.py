"""Kalman filter in the plane with an apparent position: VO and same-tilt fixes move it, a smooth path follows it.

State [px, py, vx, vy, qx, qy, bx, by, ax, ay] in metres and metres per frame (the time step is one frame). p is the
camera's true position, flown at a near-constant velocity that turns with the heading; q is where
the frame's nadir appears when cast with the estimated tilt: q = p + e, e = h tan(tilt error) being
new in every frame. Visual odometry measures q_b - q_a (the tilt errors of both frames telescope
instead of accumulating), and the prior on e (zero, one sigma h tan(tilt sigma)) pulls the
smooth p to q, so that the per-frame tilt errors average out along the path instead of entering it (q
itself is left to odometry and fixes: pulling it to the path would add the path's lag to the odometry).
Fixes measure p + b + a (a resection solving its own attitude) or q + b (eq. 11, cast with the filter's tilt).
b is the reference layer's georeferencing error, one constant for the flight (one-sigma `map_sigma`): no number
of fixes averages it out, only an absolute position (the start's GPS) measures it. a is the resection's
attitude biased by the DEM's slope errors, alike in neighbouring frames: a Gauss-Markov state of stationary
one-sigma `bias_sigma` and correlation length `bias_length_m` along the path (the DEM's errors are alike over
about a kilometre). Where both fixes of a frame are used, their difference measures a (through the white tilt
error e), so the DEM's slope does not become the path's. Fixes are gated by their Mahalanobis distance. When
the apparent position leaves the path by more than the same gate (a line change, a reversal at constant yaw),
the path's position and velocity are let go for that frame.
A Rauch-Tung-Striebel pass smooths the track afterwards.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import List, Tuple

import numpy as np

from ..errors import InputError

P_IDX, V_IDX, Q_IDX, B_IDX, A_IDX = slice(0, 2), slice(2, 4), slice(4, 6), slice(6, 8), slice(8, 10)
N = 10
H_POS = np.hstack([np.eye(2), np.zeros((2, 4)), np.eye(2), np.eye(2)])  # p + b + a
H_APP = np.hstack([np.zeros((2, 4)), np.eye(2), np.eye(2), np.zeros((2, 2))])  # q + b
H_OFFSET = np.hstack([-np.eye(2), np.zeros((2, 2)), np.eye(2), np.zeros((2, 4))])  # q - p = e
CHI2_2DOF_999 = 13.8155
MIN_OFFSET_SIGMA = 0.05  # m: exact attitude still leaves q and p a little apart (numerical conditioning)


@dataclass(frozen=True)
class KalmanConfig:
    """Noise levels: acceleration (process) per frame, start, and the gate applied to fixes."""

    accel_sigma: float = 0.5  # m / frame^2, how fast the velocity may change besides turning with the heading
    accel_fraction: float = 0.06  # ... and at least this fraction of the frame's step: faster flights wander more
    start_sigma: float = 2.0  # m, one-sigma per axis of the start position: a consumer drone's GNSS fix (DJI
    # +-1.5 m, u-blox M8 2.5 m CEP = 2.1 m per axis) before GPS is lost; the only measure of the map's shift
    gate_chi2: float = CHI2_2DOF_999
    bias_length_m: float = 1000.0  # correlation length (m flown) of the resections' DEM-biased attitude

    def __post_init__(self) -> None:
        if min(self.accel_sigma, self.start_sigma, self.gate_chi2, self.bias_length_m) <= 0 or self.accel_fraction < 0:
            raise InputError("Kalman noise levels and gate must be positive")


def _turn(deg: float) -> np.ndarray:
    """Rotation of an (east, north) vector by a heading change of `deg` (clockwise from north)."""
    c, s = math.cos(math.radians(deg)), math.sin(math.radians(deg))
    return np.array([[c, s], [-s, c]])


@dataclass
class ConstantVelocityKalman:
    """The filter state and the history needed by the smoother."""

    cfg: KalmanConfig
    x: np.ndarray
    P: np.ndarray
    history: List[Tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]] = field(default_factory=list)

    @classmethod
    def start(cls, position, cfg: KalmanConfig, speed_sigma: float = 100.0, bias_sigma: float = 0.0,
              map_sigma: float = 0.0, offset_sigma: float = 0.0) -> "ConstantVelocityKalman":
        """Filter at a known start position with an unknown velocity, the first frame's apparent position q off
        p by its tilt error (one-sigma `offset_sigma`, m), the reference map's georeferencing error of one-sigma
        `map_sigma` (m) and the resections' of `bias_sigma` (m)."""
        x = np.array([position[0], position[1], 0.0, 0.0, position[0], position[1], 0.0, 0.0, 0.0, 0.0], float)
        s2, b2 = cfg.start_sigma ** 2, max(map_sigma, MIN_OFFSET_SIGMA) ** 2
        a2 = max(bias_sigma, MIN_OFFSET_SIGMA) ** 2
        P = np.diag([s2, s2, speed_sigma ** 2, speed_sigma ** 2, s2, s2, b2, b2, a2, a2])
        P[0, 4] = P[4, 0] = P[1, 5] = P[5, 1] = s2
        P[Q_IDX, Q_IDX] += np.eye(2) * max(offset_sigma, MIN_OFFSET_SIGMA) ** 2
        kf = cls(cfg, x, P)
        kf.history.append((x.copy(), P.copy(), x.copy(), P.copy(), np.eye(N)))
        return kf

    @property
    def position(self) -> np.ndarray:
        """Estimated true position p (m)."""
        return self.x[P_IDX].copy()

    @property
    def apparent(self) -> np.ndarray:
        """Estimated apparent position q (m): the nadir as the frame's estimated tilt casts it."""
        return self.x[Q_IDX].copy()

    @property
    def covariance(self) -> np.ndarray:
        """Covariance (2, 2) of the true position, m^2."""
        return self.P[P_IDX, P_IDX].copy()

    @property
    def sigma(self) -> float:
        """One-sigma horizontal position uncertainty (m): root of the larger covariance eigenvalue."""
        return float(np.sqrt(max(np.linalg.eigvalsh(self.P[P_IDX, P_IDX]).max(), 0.0)))

    def predict(self, displacement=None, sigma: float = 0.0, offset_sigma: float = 0.0, turn_deg: float = 0.0,
                bias_sigma: float = 0.0) -> None:
        """Advance one frame. The path flies on at its velocity turned by `turn_deg`; the apparent position moves
        by the VO displacement (m, one-sigma `sigma`), or with the path when there is none. `offset_sigma` (m)
        is this frame's tilt error on the ground, h tan(tilt sigma); `bias_sigma` (m) the stationary one-sigma
        of the resections' shared attitude error (the map's error b stays as it is)."""
        step = float(np.hypot(*(self.x[V_IDX] if displacement is None else displacement)))
        accel = max(self.cfg.accel_sigma, self.cfg.accel_fraction * step)
        q = accel ** 2
        rho = math.exp(-step / self.cfg.bias_length_m)
        F = np.eye(N)
        F[A_IDX, A_IDX] = rho * np.eye(2)
        F[P_IDX, V_IDX] = np.eye(2)
        F[V_IDX, V_IDX] = _turn(turn_deg)
        G = np.zeros((N, 2))
        G[P_IDX], G[V_IDX] = 0.5 * np.eye(2), np.eye(2)
        u = np.zeros(N)
        if displacement is None:
            F[Q_IDX, V_IDX] = np.eye(2)
            G[Q_IDX] = 0.5 * np.eye(2)
        else:
            u[Q_IDX] = np.asarray(displacement, float)
        Q = q * (G @ G.T) + np.eye(N) * 1e-6
        Q[A_IDX, A_IDX] += np.eye(2) * (1.0 - rho ** 2) * max(bias_sigma, MIN_OFFSET_SIGMA) ** 2
        if displacement is not None:
            Q[Q_IDX, Q_IDX] += np.eye(2) * sigma ** 2
        x_prior, P_prior = F @ self.x + u, F @ self.P @ F.T + Q
        R = np.eye(2) * max(offset_sigma, MIN_OFFSET_SIGMA) ** 2
        gap = -(H_OFFSET @ x_prior)
        if float(gap @ np.linalg.solve(H_OFFSET @ P_prior @ H_OFFSET.T + R, gap)) > self.cfg.gate_chi2:
            # a manoeuvre the smooth path cannot follow (a line change, a reversal at constant yaw): the path
            # takes the odometry's word for where it went and learns its velocity again
            jump = float(gap @ gap) + q
            P_prior[P_IDX, P_IDX] += np.eye(2) * jump
            P_prior[V_IDX, V_IDX] += np.eye(2) * jump
        self.history.append((x_prior.copy(), P_prior.copy(), x_prior.copy(), P_prior.copy(), F))
        self.x, self.P = x_prior, P_prior
        self._update(H_OFFSET, np.zeros(2), R, path_only=True)

    def _update(self, H: np.ndarray, z: np.ndarray, R: np.ndarray, path_only: bool = False) -> None:
        """Kalman update (Joseph form, valid for any gain). `path_only`: only the path (p, v) moves, the
        apparent position and the fixes' shared errors keep what odometry and fixes made of them."""
        y = z - H @ self.x
        S = H @ self.P @ H.T + R
        K = self.P @ H.T @ np.linalg.inv(S)
        if path_only:
            K[Q_IDX.start:] = 0.0
        self.x = self.x + K @ y
        I_KH = np.eye(N) - K @ H
        self.P = I_KH @ self.P @ I_KH.T + K @ R @ K.T
        prior = self.history[-1]
        self.history[-1] = (prior[0], prior[1], self.x.copy(), self.P.copy(), prior[4])

    def update_position(self, position, sigma: float, floor: float = 0.0, apparent: bool = False,
                        commit: bool = True) -> bool:
        """Fix (m) of the true position, or of the apparent one (`apparent`: cast with the filter's tilt);
        rejected (False) when it fails the gate, whose spread is at least `floor`. `commit` False: the gate only."""
        H = H_APP if apparent else H_POS
        R = np.eye(2) * sigma ** 2
        z = np.asarray(position, float)
        y = z - H @ self.x
        S = H @ self.P @ H.T + R + np.eye(2) * floor ** 2
        if float(y @ np.linalg.solve(S, y)) > self.cfg.gate_chi2:
            return False
        if commit:
            self._update(H, z, R)
        return True

    def update_resection(self, position, sigma: float, cast, cast_sigma: float, shared_sigma: float,
                         floor: float = 0.0) -> bool:
        """A resection (m, of the true position) and its matches cast with the filter's tilt (of the apparent
        one) in one update: both carry the same matches' error, of one-sigma `shared_sigma` (m). The resection
        is gated as update_position; a cast that fails its own gate is left out."""
        if not self.update_position(position, sigma, floor, commit=False):
            return False
        H = np.vstack([H_POS, H_APP])
        R = np.block([[np.eye(2) * sigma ** 2, np.eye(2) * shared_sigma ** 2],
                      [np.eye(2) * shared_sigma ** 2, np.eye(2) * cast_sigma ** 2]])
        z = np.concatenate([np.asarray(position, float), np.asarray(cast, float)])
        if not self.update_position(cast, cast_sigma, floor, apparent=True, commit=False):
            self._update(H_POS, z[:2], R[:2, :2])
            return True
        self._update(H, z, R)
        return True

    def smoothed(self) -> Tuple[np.ndarray, np.ndarray]:
        """Rauch-Tung-Striebel smoothed true positions (N, 2) and their covariances (N, 2, 2), one per step
        (start + each predict)."""
        n = len(self.history)
        xs = [h[2] for h in self.history]
        Ps = [h[3] for h in self.history]
        out_x, out_P = xs[:], Ps[:]
        for k in range(n - 2, -1, -1):
            x_prior, P_prior, F = self.history[k + 1][0], self.history[k + 1][1], self.history[k + 1][4]
            C = Ps[k] @ F.T @ np.linalg.inv(P_prior)
            out_x[k] = xs[k] + C @ (out_x[k + 1] - x_prior)
            out_P[k] = Ps[k] + C @ (out_P[k + 1] - P_prior) @ C.T
        return np.array([x[P_IDX] for x in out_x]), np.array([P[P_IDX, P_IDX] for P in out_P])
