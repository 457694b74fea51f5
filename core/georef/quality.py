"""Quality measures: local displacement fields between co-registered rasters, RMSE, mu deformation."""
from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np


@dataclass(frozen=True)
class Displacements:
    """Local shifts (dx, dy, in pixels) of image B relative to A at window centres (x, y)."""

    x: np.ndarray
    y: np.ndarray
    dx: np.ndarray
    dy: np.ndarray
    score: np.ndarray

    @property
    def length(self) -> np.ndarray:
        return np.hypot(self.dx, self.dy)

    def confident(self, min_score: float) -> "Displacements":
        """The windows whose correlation peak reaches `min_score`."""
        keep = self.score >= min_score
        return Displacements(self.x[keep], self.y[keep], self.dx[keep], self.dy[keep], self.score[keep])

    def rmse(self) -> float:
        return float(np.sqrt(np.mean(self.dx ** 2 + self.dy ** 2))) if self.dx.size else float("nan")


def _grey(img: np.ndarray) -> np.ndarray:
    g = cv2.cvtColor(img, cv2.COLOR_RGB2GRAY) if img.ndim == 3 else img
    return g.astype(np.float32)


def displacement_field(a: np.ndarray, b: np.ndarray, window: int = 64, step: int = 48,
                       valid: np.ndarray | None = None, min_score: float = 0.3,
                       min_std: float = 4.0) -> Displacements:
    """Phase-correlate windows of B against A; keep confident, textured, fully valid windows.

    A positive dx means content of B lies to the right of the same content in A.
    """
    ga, gb = _grey(a), _grey(b)
    if ga.shape != gb.shape:
        raise ValueError(f"images differ in size: {ga.shape} vs {gb.shape}")
    hann = cv2.createHanningWindow((window, window), cv2.CV_32F)
    out = []
    h, w = ga.shape
    for r in range(0, h - window + 1, step):
        for c in range(0, w - window + 1, step):
            if valid is not None and not valid[r:r + window, c:c + window].all():
                continue
            pa, pb = ga[r:r + window, c:c + window], gb[r:r + window, c:c + window]
            if pa.std() < min_std or pb.std() < min_std:
                continue
            # copies: OpenCV 4.6 writes into a non-contiguous input, spoiling the overlapping windows
            (dx, dy), resp = cv2.phaseCorrelate(pa.copy(), pb.copy(), hann)
            if resp >= min_score:
                out.append((c + window / 2, r + window / 2, dx, dy, resp))
    arr = np.array(out, dtype=float).reshape(-1, 5)
    return Displacements(*arr.T)


def mu_deformation(lengths: np.ndarray, reference: np.ndarray) -> float:
    """Paper 002 eq. 4: 4 / sum(max(l, l') / min(l, l')) over width, height and two diagonals."""
    lengths, reference = np.asarray(lengths, float), np.asarray(reference, float)
    ratios = np.maximum(lengths, reference) / np.minimum(lengths, reference)
    return float(len(ratios) / ratios.sum())


@dataclass(frozen=True)
class RasterAccuracy:
    """Local offsets of a written georaster against a reference raster, in metres and GSD.

    `absolute_*` are the raw offsets; `relative_*` what remains after the best similarity
    (shape error, independent of where the whole mosaic sits); `matched` the share of valid,
    textured windows that correlated confidently; `gross` the matched windows whose offset
    after the similarity exceeds a quarter window (a false peak or a gross error), left out
    of the RMSE and counted here."""

    windows: int
    matched: float
    gross: int
    gsd_m: float
    absolute_rmse_m: float
    absolute_median_m: float
    mean_dx_m: float
    mean_dy_m: float
    relative_rmse_m: float
    relative_median_m: float

    @property
    def relative_rmse_gsd(self) -> float:
        return self.relative_rmse_m / self.gsd_m

    @property
    def absolute_rmse_gsd(self) -> float:
        return self.absolute_rmse_m / self.gsd_m

    def line(self) -> str:
        """One human-readable line of the figures."""
        return (f"{self.windows} windows ({100 * self.matched:.0f}% matched, {self.gross} gross): absolute RMSE "
                f"{self.absolute_rmse_m:.2f} m (median {self.absolute_median_m:.2f}, mean dx {self.mean_dx_m:+.2f} "
                f"dy {self.mean_dy_m:+.2f}), relative RMSE {self.relative_rmse_m:.2f} m = {self.relative_rmse_gsd:.2f} "
                f"GSD (median {self.relative_median_m:.2f} m)")


def similarity_residuals(x: np.ndarray, y: np.ndarray, dx: np.ndarray, dy: np.ndarray) -> np.ndarray:
    """Residual lengths of displacements (dx, dy) at (x, y) after the best 2-D similarity."""
    if len(x) < 3:
        return np.hypot(dx, dy)
    S = _similarity(x, y, dx, dy)
    moved = np.c_[x, y, np.ones(len(x))] @ S.T
    return np.hypot(x + dx - moved[:, 0], y + dy - moved[:, 1])


def _reference_on(reference, src, warp: np.ndarray) -> np.ndarray:
    """The reference's RGB resampled onto the raster's grid through `warp` (3x3, raster pixel ->
    raster pixel): output pixel y shows the reference at raster pixel warp^-1(y)."""
    import rasterio
    from rasterio.transform import Affine
    from rasterio.warp import Resampling, reproject

    inv = np.linalg.inv(warp)
    grid = src.transform * Affine(inv[0, 0], inv[0, 1], inv[0, 2], inv[1, 0], inv[1, 1], inv[1, 2])
    ref = np.zeros((3, src.height, src.width), np.uint8)
    with rasterio.open(reference) as r:
        for b in range(3):
            reproject(rasterio.band(r, b + 1), ref[b], dst_transform=grid, dst_crs=src.crs,
                      resampling=Resampling.bilinear)
    return ref.transpose(1, 2, 0)


def _similarity(x, y, dx, dy) -> np.ndarray:
    """The 3x3 similarity taking points (x, y) to (x + dx, y + dy), least squares."""
    src = np.stack([x, y], 1)
    dst = src + np.stack([dx, dy], 1)
    A = np.zeros((2 * len(x), 4))
    A[0::2] = np.c_[src[:, 0], -src[:, 1], np.ones(len(x)), np.zeros(len(x))]
    A[1::2] = np.c_[src[:, 1], src[:, 0], np.zeros(len(x)), np.ones(len(x))]
    a, b, tx, ty = np.linalg.lstsq(A, dst.ravel(), rcond=None)[0]
    return np.array([[a, -b, tx], [b, a, ty], [0.0, 0.0, 1.0]])


def _coarse_warp(ref: np.ndarray, img: np.ndarray, valid: np.ndarray, window: int, factor: int = 4) -> np.ndarray:
    """The similarity (raster pixels) that best explains the offsets of `img` against `ref`
    measured at 1/`factor` resolution: offsets beyond the fine window's reach (a GPS bias, the
    block's rotation and scale at its edges) are found first."""
    size = (max(1, img.shape[1] // factor), max(1, img.shape[0] // factor))
    small = [cv2.resize(a, size, interpolation=cv2.INTER_AREA) for a in (ref, img)]
    ok = cv2.resize(valid.astype(np.uint8), size, interpolation=cv2.INTER_NEAREST) > 0
    f = displacement_field(small[0], small[1], window=window, step=window // 2, valid=ok)
    if f.dx.size < 3:
        return np.eye(3)
    centre = lambda v: (v + 0.5) * factor - 0.5  # noqa: E731 - small-image pixel centre -> full pixel
    x, y = centre(f.x), centre(f.y)
    return _similarity(x, y, f.dx * factor, f.dy * factor)


def raster_accuracy(raster, reference, window: int = 64, step: int = 0, min_score: float = 0.3) -> RasterAccuracy:
    """Phase-correlation offsets of the RGB(A) GeoTIFF `raster` against `reference` resampled to its
    grid: what the user received, measured on its pixels (not on the transforms that made it).
    A coarse pass first removes the overall similarity, so large offsets are measured too."""
    from ..io.raster import open_georaster

    with open_georaster(str(raster), "raster to measure") as src:
        img = src.read([1, 2, 3]).transpose(1, 2, 0)
        valid = src.read(4) > 0 if src.count >= 4 else np.ones(img.shape[:2], bool)
        res = float(src.res[0])
        ref = _reference_on(reference, src, np.eye(3))
        warp = _coarse_warp(ref, img, valid & (ref[..., 0] > 0), window)
        if not np.allclose(warp, np.eye(3)):
            ref = _reference_on(reference, src, warp)
    textured = displacement_field(ref, img, window=window, step=step or window, valid=valid & (ref[..., 0] > 0),
                                  min_score=-1.0)
    f = textured.confident(min_score)
    nan = float("nan")
    if not f.dx.size:
        return RasterAccuracy(0, 0.0, 0, res, nan, nan, nan, nan, nan, nan)
    # the warped reference at y shows the reference at x = warp^-1(y): the offset there is y + r - x
    x = np.c_[f.x, f.y, np.ones(len(f.x))] @ np.linalg.inv(warp).T
    x = x[:, :2] / x[:, 2:3]
    dx, dy = f.x + f.dx - x[:, 0], f.y + f.dy - x[:, 1]
    rel = similarity_residuals(x[:, 0], x[:, 1], dx, dy)
    keep = rel <= window / 4.0
    rel = similarity_residuals(x[keep, 0], x[keep, 1], dx[keep], dy[keep]) if keep.sum() >= 3 else rel[keep]
    dx, dy = dx[keep], dy[keep]
    length = np.hypot(dx, dy)
    return RasterAccuracy(int(keep.sum()), f.dx.size / max(1, textured.dx.size), int((~keep).sum()), res,
                          float(np.sqrt(np.mean(length ** 2))) * res if length.size else nan,
                          float(np.median(length)) * res if length.size else nan,
                          float(np.mean(dx)) * res if length.size else nan, float(-np.mean(dy)) * res if length.size else nan,
                          float(np.sqrt(np.mean(rel ** 2))) * res if rel.size else nan,
                          float(np.median(rel)) * res if rel.size else nan)


def point_offsets(raster, reference, points_xy: np.ndarray, window: int = 48) -> np.ndarray:
    """(dx, dy) in metres of the RGB(A) GeoTIFF `raster` against `reference` at each map point (x, y):
    where a checkpoint really lies in the delivered raster, by phase correlation of a window centred on
    it. NaN where the window leaves the covered area or holds no texture."""
    from ..io.raster import open_georaster

    with open_georaster(str(raster), "raster to measure") as src:
        img = _grey(src.read([1, 2, 3]).transpose(1, 2, 0))
        valid = src.read(4) > 0 if src.count >= 4 else np.ones(img.shape, bool)
        ref = _grey(_reference_on(reference, src, np.eye(3)))
        inv = ~src.transform
        res = float(src.res[0])
    hann = cv2.createHanningWindow((window, window), cv2.CV_32F)
    out = np.full((len(points_xy), 2), np.nan)
    for n, (x, y) in enumerate(np.asarray(points_xy, float)):
        c, r = (int(round(v)) - window // 2 for v in inv * (x, y))
        if r < 0 or c < 0 or r + window > img.shape[0] or c + window > img.shape[1]:
            continue
        pa, pb = ref[r:r + window, c:c + window], img[r:r + window, c:c + window]
        if not valid[r:r + window, c:c + window].all() or pa.std() < 4.0 or pb.std() < 4.0:
            continue
        (dx, dy), _ = cv2.phaseCorrelate(pa.copy(), pb.copy(), hann)
        out[n] = dx * res, -dy * res
    return out
