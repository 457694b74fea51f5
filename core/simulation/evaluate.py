"""Accuracy of a mosaic against a simulated flight's ground truth (absolute, relative, GPS-only)."""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from pathlib import Path

import cv2
import numpy as np

from ..mosaic import transforms
from ..errors import InputError
from ..mosaic.report import FrameRecord, MosaicReport
from ..georef.quality import mu_deformation, raster_accuracy
from .truth import Truth


@dataclass(frozen=True)
class Accuracy:
    """RMSE in metres of frame points placed by the mosaic vs their true ground positions."""

    points: int
    absolute_rmse_m: float
    relative_rmse_m: float
    relative_rmse_gsd: float
    gps_only_rmse_m: float
    checkpoint_rmse_m: float
    checkpoints: int
    frame_gsd_m: float
    mu_mean: float
    mu_min: float

    def to_dict(self) -> dict:
        return asdict(self)


def _true_ground(truth: Truth, name: str, uv: np.ndarray, dsm, dsm_affine_inv, building_mask) -> tuple:
    """Intersect the true rays of undistorted pixels `uv` with the terrain (fixed point on the DSM)."""
    f = truth.frame(name)
    cam = truth.camera
    rays = np.c_[(uv[:, 0] - cam.cx) / cam.fx, (uv[:, 1] - cam.cy) / cam.fy, np.ones(len(uv))] @ np.array(f.rotation).T
    C = np.array(f.centre)
    z = np.full(len(uv), truth.takeoff_elevation)
    ok = np.ones(len(uv), bool)
    for _ in range(8):
        t = (z - C[2]) / rays[:, 2]
        x, y = C[0] + t * rays[:, 0], C[1] + t * rays[:, 1]
        inv = dsm_affine_inv
        col, row = inv.a * x + inv.b * y + inv.c, inv.d * x + inv.e * y + inv.f
        ci = np.clip(np.asarray(col).astype(int), 0, dsm.shape[1] - 1)
        ri = np.clip(np.asarray(row).astype(int), 0, dsm.shape[0] - 1)
        z = dsm[ri, ci]
        ok &= ~building_mask[ri, ci]
    return np.c_[x, y], ok


def evaluate_mosaic(report_path: str | Path, flight_dir: str | Path) -> Accuracy:
    """Geometric error of the mosaic as composed: each sampled mosaic pixel shows content of its
    owner frame (nearest centre); compare where the mosaic puts it with where it truly is."""
    import geopandas as gpd
    import rasterio
    from rasterio.features import rasterize

    report = MosaicReport.load(report_path)
    truth = Truth.load(flight_dir)
    tdir = Path(flight_dir) / "truth"
    with rasterio.open(tdir / "dsm.tif") as src:
        dsm = src.read(1)
        aff = src.transform
    blds = gpd.read_file(tdir / "buildings.gpkg")
    shapes = [(g.buffer(2.0), 1) for g in blds.geometry]
    mask = rasterize(shapes, out_shape=dsm.shape, transform=aff).astype(bool) if shapes else np.zeros(dsm.shape, bool)
    cam = truth.camera
    frames_placed = report.placed
    H = {f.file: f.to_mosaic for f in frames_placed}
    centres = np.array([transforms.apply(H[f.file], np.array([[cam.cx, cam.cy]]))[0] for f in frames_placed])
    step = max(4, int(math.sqrt(report.width * report.height / 4000)))
    mc, mr = np.meshgrid(np.arange(step // 2, report.width, step), np.arange(step // 2, report.height, step))
    pix = np.c_[mc.ravel(), mr.ravel()].astype(float)
    ground = report.pixel_to_ground(pix)
    best = np.full(len(pix), np.inf)
    owner = np.full(len(pix), -1)
    local = np.zeros((len(frames_placed), len(pix), 2))
    surfaces = {f.file: report.surface(f) for f in frames_placed}
    for k, f in enumerate(frames_placed):
        sp = surfaces[f.file]
        uv = np.c_[sp.pixels(ground[:, 0], ground[:, 1])] if sp else transforms.apply(np.linalg.inv(H[f.file]), pix)
        local[k] = uv
        inside = (uv[:, 0] >= 0) & (uv[:, 1] >= 0) & (uv[:, 0] <= cam.width - 1) & (uv[:, 1] <= cam.height - 1)
        d = np.hypot(*(pix - centres[k]).T)
        win = inside & (d < best)
        best[win], owner[win] = d[win], k
    placed, true, gps_only = [], [], []
    for k, fr in enumerate(frames_placed):
        sel = owner == k
        if not sel.any():
            continue
        uv = local[k][sel]
        xy_true, ok = _true_ground(truth, fr.file, uv, dsm, ~aff, mask)
        placed.append(ground[sel][ok])
        true.append(xy_true[ok])
        pose = truth.frame(fr.file)
        h = math.radians((fr.yaw_recorded or 0.0))
        s = (fr.height_m or 1.0) / cam.fx
        R = np.array([[s * math.cos(h), s * math.sin(h)], [-s * math.sin(h), s * math.cos(h)]])
        p = np.c_[uv[ok, 0] - cam.cx, cam.cy - uv[ok, 1]]
        gps_only.append(p @ R.T + np.array(pose.gps_centre[:2]))
    if not placed:
        raise InputError(f"{report_path}: no placed frame to evaluate")
    P, T, G = np.concatenate(placed), np.concatenate(true), np.concatenate(gps_only)
    abs_rmse = float(np.sqrt(np.mean(np.sum((P - T) ** 2, 1))))
    S = transforms.similarity_lsq(P, T)
    rel = float(np.sqrt(np.mean(np.sum((transforms.apply(S, P) - T) ** 2, 1))))
    gps = float(np.sqrt(np.mean(np.sum((G - T) ** 2, 1))))
    cp_err = []
    gcp = tdir / "gcp_list.txt"
    frames = {f.file: f for f in frames_placed}
    if gcp.is_file():
        for line in gcp.read_text().splitlines()[1:]:
            parts = line.split()
            if len(parts) < 6 or parts[5] not in frames:
                continue
            raw = np.array([[float(parts[3]) - 0.5, float(parts[4]) - 0.5]])
            xy = _frame_to_ground(frames[parts[5]], surfaces[parts[5]], cam.undistort_pixels(raw))[0]
            cp_err.append(math.hypot(xy[0] - float(parts[0]), xy[1] - float(parts[1])))
    cp = float(np.sqrt(np.mean(np.square(cp_err)))) if cp_err else float("nan")
    mus = [_frame_mu(truth, f, surfaces[f.file], dsm, aff, mask) for f in frames_placed]
    return Accuracy(len(P), abs_rmse, rel, rel / truth.frame_gsd, gps, cp, len(cp_err), truth.frame_gsd,
                    float(np.mean(mus)), float(np.min(mus)))


def _frame_to_ground(frame: FrameRecord, surface, uv: np.ndarray) -> np.ndarray:
    """Ground positions the mosaic gives undistorted pixels of a frame: through its terrain
    `surface` (`MosaicReport.surface`) when there is one, else its plane homography."""
    return surface.ground(uv) if surface else transforms.apply(frame.to_ground, uv)


def _frame_mu(truth: Truth, frame: FrameRecord, surface, dsm, aff, mask) -> float:
    """Paper 002's mu for one frame: its width, height and diagonals as placed vs on the ground."""
    cam = truth.camera
    w, h = cam.width - 1.0, cam.height - 1.0
    corners = np.array([[0.0, 0.0], [w, 0.0], [w, h], [0.0, h]])
    placed = _frame_to_ground(frame, surface, corners)
    true, _ = _true_ground(truth, frame.file, corners, dsm, ~aff, np.zeros_like(mask))

    def lengths(c):
        return np.array([np.hypot(*(c[1] - c[0])), np.hypot(*(c[3] - c[0])),
                         np.hypot(*(c[2] - c[0])), np.hypot(*(c[3] - c[1]))])

    return mu_deformation(lengths(placed), lengths(true))


def seam_lines(seams_gpkg: str | Path, with_coverage: bool = False):
    """The seams of a seam layer (`layers.write_seams`): borders between frame regions, without the
    outer border of the mosaic, as one (multi)line geometry (and the covered area if asked)."""
    import geopandas as gpd
    from shapely.geometry import Polygon
    from shapely.ops import unary_union

    gdf = gpd.read_file(seams_gpkg)
    if gdf.empty:
        raise InputError(f"{seams_gpkg}: the seam layer is empty")
    lines = unary_union(list(gdf.geometry))
    coverage = unary_union([Polygon(g.coords).buffer(0) for g in gdf.geometry if len(g.coords) >= 4])
    seams = lines.difference(coverage.boundary.buffer(1e-6 + 0.5 * _cell(gdf)))
    return (seams, coverage) if with_coverage else seams


def _cell(gdf) -> float:
    """Seam-grid cell size of a seam layer (its lines run along cell edges)."""
    coords = np.concatenate([np.asarray(g.coords) for g in gdf.geometry])
    steps = np.abs(np.diff(coords, axis=0)).ravel()
    steps = steps[steps > 1e-9]
    return float(np.min(steps)) if steps.size else 0.0


def _regions(seams_gpkg: str | Path):
    """Frame regions of a seam layer: (file name, polygon) per region, and the seam-grid cell size."""
    import geopandas as gpd
    from shapely.geometry import Polygon

    gdf = gpd.read_file(seams_gpkg)
    if gdf.empty:
        raise InputError(f"{seams_gpkg}: the seam layer is empty")
    rings = [(str(name), Polygon(g.coords).buffer(0)) for name, g in zip(gdf["file"], gdf.geometry)
             if len(g.coords) >= 4]
    regions = []
    for name, poly in rings:  # a region's ring encloses any region inside it: cut those out
        inner = [q for _, q in rings
                 if q is not poly and q.area < poly.area and poly.contains(q.representative_point())]
        for q in inner:
            poly = poly.difference(q)
        regions.append((name, poly))
    return regions, _cell(gdf)


def building_appearance(footprint, base: float, height: float, centre) -> "Polygon":
    """Where a building shows in a frame taken from `centre` and laid on the ground: its footprint,
    its roof pushed away from the nadir by relief displacement, and the walls between (their hull).
    A mosaic sampled through a surface that partly follows the roof shows it inside this hull."""
    from shapely.geometry import MultiPoint

    cx, cy, cz = centre
    foot = np.asarray(footprint.exterior.coords)[:, :2]
    s = (cz - base) / max(cz - base - height, 1e-3)
    roof = np.array([cx, cy]) + s * (foot - [cx, cy])
    return MultiPoint([tuple(p) for p in np.r_[foot, roof]]).convex_hull


@dataclass(frozen=True)
class SeamCrossing:
    """Raised objects (truth buildings at least `min_ratio` of the flying height) inside the mosaic,
    how many a seam cuts or doubles, and how many the older footprint-only measure counted."""

    raised: int
    crossed: int
    footprint_crossed: int = 0

    @property
    def share(self) -> float:
        return self.crossed / self.raised if self.raised else float("nan")


def seam_crossing(seams_gpkg: str | Path, flight_dir: str | Path, min_ratio: float = 0.2,
                  margin_m: float = 1.0, offset_m: tuple = (0.0, 0.0)) -> SeamCrossing:
    """How many raised objects a seam spoils in the written mosaic. Each frame region shows a
    building as that frame saw it (`building_appearance`); the building is clean when exactly one
    region shows it and no seam of that region cuts its appearance. A seam through the leaning
    roof or walls, or a second frame showing part of the building (doubled), counts as crossed.
    Appearances are shrunk by `margin_m` (a seam grazing a wall or the mosaic's absolute offset
    does not count). `offset_m` (east, north) is where the mosaic shows the scene against the
    truth (raster_accuracy's mean offset): the buildings are moved by it, so seams are judged
    against the content they run through, not the georeferencing error. `footprint_crossed` is
    the share a seam through the ground footprint gives."""
    import geopandas as gpd

    truth = Truth.load(flight_dir)
    flying = float(np.median([f.centre[2] for f in truth.frames])) - truth.takeoff_elevation
    blds = gpd.read_file(Path(flight_dir) / "truth" / "buildings.gpkg")
    tall = blds[blds["height"] >= min_ratio * flying]
    dx, dy = offset_m
    lines, coverage = seam_lines(seams_gpkg, with_coverage=True)
    regions, _ = _regions(seams_gpkg)
    borders = [(name, poly, lines.intersection(poly.boundary.buffer(1e-6))) for name, poly in regions]
    raised = crossed = footprint = 0
    for foot, base, height in zip(tall.geometry.translate(dx, dy), tall["base"], tall["height"]):
        if not coverage.contains(foot):
            continue
        raised += 1
        footprint += int(lines.intersects(foot.buffer(-margin_m)))
        shown, cut = 0, False
        for name, poly, border in borders:
            if not poly.intersects(foot.buffer(3 * height)):
                continue
            cx, cy, cz = truth.frame(name).centre
            app = building_appearance(foot, float(base), float(height), (cx + dx, cy + dy, cz)).buffer(-margin_m)
            if poly.intersection(app).area > 0.25:
                shown += 1
                cut |= border.intersects(app)
        crossed += int(cut or shown != 1)
    return SeamCrossing(raised, crossed, footprint)


@dataclass(frozen=True)
class SeamStep:
    """Colour step across seams (median over seam pieces, RGB 0-255 units) and the same measure at
    positions inside the regions, where no seam runs: the floor texture and noise leave. With the
    truth orthophoto, `net` and `net_control` are the same measures of the mosaic's difference
    minus the truth's at the same pixel pairs: what the seam adds to the scene's own texture."""

    seam: float
    control: float
    net: float = float("nan")
    net_control: float = float("nan")


def seam_colour_difference(mosaic_tif: str | Path, seams_gpkg: str | Path, offset_px: float = 4.0,
                           spacing_px: float = 4.0, box_px: int = 9, piece: int = 48,
                           control_px: float = 16.0, truth_tif: str | Path | None = None,
                           offset_m: tuple = (0.0, 0.0)) -> SeamStep:
    """How visible the seams of the written mosaic are, texture aside. Along every border between
    two frames, colours are box-averaged (`box_px`) `offset_px` either side every `spacing_px`; the
    signed difference (first frame minus second) is averaged over pieces of `piece` samples and
    its RGB length taken: an exposure or colour step between the frames keeps its sign along the
    piece while texture averages out. The median over pieces is the seam step; the control is the
    same measure with both sides moved `control_px` into one region, where there is no seam.
    With `truth_tif` (moved by the mosaic's mean offset `offset_m`, east and north), the truth's
    signed difference at the same pairs is taken off first (`SeamStep.net`): texture that straddles
    the seam in the scene itself is not the seam's."""
    import rasterio
    from rasterio.features import rasterize

    regions, cell = _regions(seams_gpkg)
    with rasterio.open(mosaic_tif) as src:
        img = src.read().astype(np.float32)
        inv = ~src.transform
        res = float(src.res[0])
        tr = src.transform
    ok = img[3] > 0 if img.shape[0] >= 4 else np.ones(img.shape[1:], bool)
    smooth = np.stack([cv2.blur(img[c], (box_px, box_px)) for c in range(3)])
    if truth_tif is not None:
        ref = _truth_on(mosaic_tif, truth_tif, offset_m)
        ok &= ref.min(axis=0) > 5
        smooth = np.concatenate([smooth, np.stack([cv2.blur(ref[c], (box_px, box_px)) for c in range(3)])])
    full = cv2.erode(ok.astype(np.uint8), np.ones((box_px, box_px), np.uint8)) > 0
    owner = rasterize([(poly, k) for k, (_, poly) in enumerate(regions) if not poly.is_empty], out_shape=ok.shape,
                      transform=tr, fill=-1, dtype="int32")
    seam, control, net, net_control = [], [], [], []
    for k, part in ((k, part) for k, (_, poly) in enumerate(regions) for part in getattr(poly, "geoms", [poly])):
        ring = part.exterior
        if not ring.is_ccw:
            ring = type(ring)(list(ring.coords)[::-1])
        d = np.arange(0.0, ring.length, spacing_px * res)
        if len(d) < piece:
            continue
        a = np.array([ring.interpolate(t).coords[0] for t in d])
        b = np.array([ring.interpolate(t + res).coords[0] for t in d])
        t = (b - a) / np.maximum(np.hypot(*(b - a).T), 1e-12)[:, None]
        inward = np.c_[-t[:, 1], t[:, 0]]  # counter-clockwise ring: the interior is on the left

        def look(p):
            col, row = inv * (p[:, 0], p[:, 1])
            r, c = np.asarray(row).astype(int), np.asarray(col).astype(int)
            inside = (r >= 0) & (c >= 0) & (r < ok.shape[0]) & (c < ok.shape[1])
            r, c = np.where(inside, r, 0), np.where(inside, c, 0)
            return smooth[:, r, c].T, np.where(inside & full[r, c], owner[r, c], -1)

        near, shift = offset_px * res, control_px * res
        px_in, own_in = look(a + near * inward)
        px_out, own_out = look(a - near * inward)
        ct_in, cown_in = look(a + (shift + near) * inward)
        ct_out, cown_out = look(a + (shift - near) * inward)
        pair = np.where((own_in == k) & (own_out >= 0) & (own_out != k), own_out, -1)
        cpair = np.where((cown_in == k) & (cown_out == k), pair, -1)
        d, cd = px_in - px_out, ct_in - ct_out
        seam += _pieces(d[:, :3], pair, piece)
        control += _pieces(cd[:, :3], cpair, piece)
        if truth_tif is not None:
            net += _pieces(d[:, :3] - d[:, 3:], pair, piece)
            net_control += _pieces(cd[:, :3] - cd[:, 3:], cpair, piece)
    med = lambda v: float(np.median(v)) if v else float("nan")  # noqa: E731
    return SeamStep(med(seam), med(control), med(net), med(net_control))


def _truth_on(mosaic_tif: str | Path, truth_tif: str | Path, offset_m: tuple) -> np.ndarray:
    """The truth orthophoto's RGB (3 x rows x cols float32) on the mosaic's grid, moved by `offset_m`."""
    import rasterio
    from rasterio.transform import Affine
    from rasterio.warp import Resampling, reproject

    with rasterio.open(mosaic_tif) as src, rasterio.open(truth_tif) as ref_src:
        ref = np.zeros((3, src.height, src.width), np.float32)
        reproject(ref_src.read([1, 2, 3]).astype(np.float32), ref, src_crs=ref_src.crs, dst_crs=src.crs,
                  src_transform=Affine.translation(*offset_m) * ref_src.transform,
                  dst_transform=src.transform, resampling=Resampling.bilinear)
    return ref


def _pieces(diff: np.ndarray, pair: np.ndarray, piece: int) -> list:
    """RGB length of the mean signed difference over runs of `piece` consecutive samples along a
    ring that lie on the same border (`pair` >= 0, equal)."""
    out = []
    start = 0
    for i in range(1, len(pair) + 1):
        if i == len(pair) or pair[i] != pair[start]:
            if pair[start] >= 0:
                for s in range(start, i - piece // 2 + 1, piece):
                    e = min(i, s + piece)
                    if e - s >= piece // 2:
                        out.append(float(np.linalg.norm(diff[s:e].mean(axis=0))))
            start = i
    return out


def photometric_unevenness(mosaic_tif: str | Path, truth_tif: str | Path, sigma_px: float = 32.0) -> float:
    """RMS (in %) of the mosaic's brightness over the truth orthophoto's, per channel, smoothed over
    `sigma_px` (Gaussian) and about its median: exposure steps, seam bands and vignetting left in
    the written mosaic. The smoothing is wide against the remaining misregistration, so texture
    cancels; the truth is first moved by the mosaic's mean offset."""
    import rasterio

    acc = raster_accuracy(mosaic_tif, truth_tif)
    with rasterio.open(mosaic_tif) as src:
        img = src.read().astype(np.float32)
    ref = _truth_on(mosaic_tif, truth_tif, (acc.mean_dx_m, acc.mean_dy_m))
    ok = ((img[3] > 0 if img.shape[0] >= 4 else True) & (ref.min(axis=0) > 5)).astype(np.float32)
    den = cv2.GaussianBlur(ok, (0, 0), sigma_px) + 1e-6
    inner = cv2.erode(ok, np.ones((int(3 * sigma_px),) * 2, np.uint8)) > 0
    if not inner.any():
        return float("nan")
    ratio = np.stack([(cv2.GaussianBlur(ok * np.log(np.maximum(img[c], 1) / np.maximum(ref[c], 1)), (0, 0), sigma_px)
                       / den)[inner] for c in range(3)])
    ratio -= np.median(ratio, axis=1, keepdims=True)
    return float(100 * np.sqrt(np.mean(ratio ** 2)))


def main(argv=None) -> None:
    """python -m uavmosaic.core.simulation.evaluate FLIGHT REPORT MOSAIC [OTHER_RASTER ...]: print accuracy,
    first measured on the written rasters against the truth orthophoto, then from the report's transforms."""
    import sys

    args = list(sys.argv[1:] if argv is None else argv)
    if len(args) < 3:
        raise SystemExit(main.__doc__)
    flight, report, rasters = args[0], args[1], args[2:]
    truth_ortho = Path(flight) / "truth" / "orthophoto.tif"
    for r in rasters:
        print(f"{Path(r).name} against the truth orthophoto: {raster_accuracy(r, truth_ortho).line()}")
    acc = evaluate_mosaic(report, flight)
    print(f"second number, from the report's transforms ({acc.points} samples): relative {acc.relative_rmse_m:.3f} m "
          f"({acc.relative_rmse_gsd:.2f} GSD), absolute {acc.absolute_rmse_m:.2f} m RMSE; "
          f"each frame at its own GPS: {acc.gps_only_rmse_m:.2f} m; checkpoints {acc.checkpoint_rmse_m:.2f} m "
          f"({acc.checkpoints} obs); mu mean {acc.mu_mean:.4f}")

if __name__ == "__main__":
    main()
