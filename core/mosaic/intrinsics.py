"""Self-calibration: the camera parameters the pose bundle adjustment may solve, with their priors.

Nearly every user has no calibration file; like OpenSfM's bundle adjustment, ours can estimate a
Brown lens (f, cx, cy, k1, k2, and k3, p1, p2 when the data support them) from the EXIF camera,
held by priors that keep it well posed: focal length within about 10 % of the EXIF value,
principal point near the image centre, mild distortion.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Sequence, Tuple

import numpy as np

from ..camera.model import Camera

BASE = ("f", "cx", "cy", "k1", "k2")
EXTENDED = BASE + ("k3", "p1", "p2")
NO_SCALE = ("cx", "cy", "k1", "k2")  # without a height or scale, f trades off against the heights
CENTRE = ("cx", "cy")
MIN_HEADING_SPREAD = 0.4  # 1 - R^2 of the frames' headings: a tenth of them flown the other way, or two
# perpendicular groups of lines (0.5); a single strip, or lines flown with a locked heading, have about 0
USUAL_CENTRE_OFFSET = 0.01  # of the image width: how far a camera's principal point usually is from the centre
EXTEND_GAIN = 0.95  # k3, p1, p2 are kept only when they cut the robust cost by 5 %: the matches'
# errors are correlated within a pair, so an information criterion over all samples overfits


def hold_centre(headings_deg: Sequence[float], position_sigma_px: float, width: int) -> bool:
    """Whether the principal point is better held at the image centre than solved. An offset of it
    turns every ray by the same angle in the camera's frame, so frames that all look about the same
    way (1 - R^2 of their headings under MIN_HEADING_SPREAD, R their mean resultant length: one
    strip, or lines flown with a locked heading) see it as one shift of the whole survey, as a common
    error of their positions (a GPS bias) does. Solved there, it takes up that error; when the
    positions' sigma in photo pixels exceeds a camera's usual offset, the centre errs less. Single
    strips of the simulator at 80 m (GPS 20 px): solved, 22-96 px off and the mosaic 3.3-7.2 GSD off,
    held 1.1-1.4 GSD (1.0-1.1 with the camera file); at 1000 m (GPS 2 px) solving stays right."""
    h = np.radians(np.asarray(headings_deg, float))
    spread = 1.0 - (np.mean(np.cos(h)) ** 2 + np.mean(np.sin(h)) ** 2) if h.size else 0.0
    return bool(spread < MIN_HEADING_SPREAD and position_sigma_px > USUAL_CENTRE_OFFSET * width)


@dataclass(frozen=True)
class LensModel:
    """Which parameters of `start` are free, and how far their priors let them move."""

    start: Camera
    free: Tuple[str, ...] = BASE
    focal_sigma: float = 0.05  # relative: 2 sigma = 10 % of the EXIF focal length
    centre_sigma: float = 0.02  # relative to the image width
    radial_sigma: float = 0.3
    tangential_sigma: float = 0.01

    def without(self, names: Sequence[str]) -> "LensModel":
        """The same model with `names` held at their start values."""
        return replace(self, free=tuple(n for n in self.free if n not in names))

    def extended(self) -> Tuple[str, ...]:
        """The free parameters with k3, p1 and p2 added (the model selection's larger model)."""
        return tuple(n for n in EXTENDED if n in self.free or n not in BASE)

    def values(self, camera: Camera) -> np.ndarray:
        """The free parameters of `camera` as a vector (f is the mean focal length)."""
        named = {"f": np.sqrt(camera.fx * camera.fy), "cx": camera.cx, "cy": camera.cy, "k1": camera.k1,
                 "k2": camera.k2, "k3": camera.k3, "p1": camera.p1, "p2": camera.p2}
        return np.array([named[n] for n in self.free], float)

    def camera(self, theta: np.ndarray, source: str = "self-calibrated") -> Camera:
        """`start` with the free parameters set to `theta` (square pixels: fx = fy = f)."""
        changes = dict(zip(self.free, (float(v) for v in theta)))
        f = changes.pop("f", None)
        if f is not None:
            changes.update(fx=f, fy=f)
        return replace(self.start, source=source, **changes)

    def sigmas(self) -> np.ndarray:
        """Prior standard deviation of each free parameter, in its own unit."""
        f0 = np.sqrt(self.start.fx * self.start.fy)
        table = {"f": self.focal_sigma * f0, "cx": self.centre_sigma * self.start.width,
                 "cy": self.centre_sigma * self.start.width, "k1": self.radial_sigma, "k2": self.radial_sigma,
                 "k3": self.radial_sigma, "p1": self.tangential_sigma, "p2": self.tangential_sigma}
        return np.array([table[n] for n in self.free], float)

    def steps(self) -> np.ndarray:
        """Finite-difference step of each free parameter (a hundredth of a pixel at the image edge)."""
        table = {"f": 1e-2, "cx": 1e-2, "cy": 1e-2, "k1": 1e-5, "k2": 1e-5, "k3": 1e-5, "p1": 1e-6, "p2": 1e-6}
        return np.array([table[n] for n in self.free], float)


def rays(camera: Camera, pixels: np.ndarray) -> np.ndarray:
    """Camera-frame ray directions (z = 1) through raw (distorted) pixels (N, 2)."""
    n = camera.undistort_points(np.asarray(pixels, float).reshape(-1, 2))
    return np.c_[n, np.ones(len(n))]


def keeps_extension(base: Camera, wider: Camera, cost: float, cost_wider: float, centre_sigma: float) -> bool:
    """Whether the larger lens model (k3, p1, p2) is kept: it must cut the robust cost by EXTEND_GAIN
    and leave the principal point within its prior (`centre_sigma` of the width) of the base solve.
    Tangential terms and a shifted centre bend a frame alike; a larger model that moves the centre
    further is trading the two, not measuring a lens (16 photos at 200 m: p1 -0.012, p2 0.017, the
    centre 76 px off and the survey placed 12 % small, 16.1 m absolute error; 8.7 m with the base)."""
    moved = math.hypot(wider.cx - base.cx, wider.cy - base.cy)
    return cost_wider < EXTEND_GAIN * cost and moved <= centre_sigma * base.width
