"""Building the scene: procedural (or user-raster) texture, buildings, GCP targets and terrain."""
from __future__ import annotations

import math

import cv2
import numpy as np
from scipy.spatial import cKDTree

from ..camera.model import Camera
from ..errors import InputError
from ..geo import from_lonlat, utm_crs
from .config import SimulationConfig
from .scene import Building, Grid, Scene


FINE_TEXTURE_M = 0.05  # grass tufts and gravel: ground detail only a low flight (kite, pole) resolves
BLOCK_ROWS = 512  # rows per block of per-pixel work: a whole-grid float64 temporary of a 100 MP texture is 800 MB


def _noise(rng, rows, cols, scale_px, octaves=3):
    """Smooth multi-octave value noise in [-1, 1] (upsampled random grids)."""
    out = np.zeros((rows, cols), np.float32)
    amp, total = 1.0, 0.0
    for o in range(octaves):
        s = max(2.0, scale_px / (2 ** o))
        small = rng.standard_normal((int(rows / s) + 3, int(cols / s) + 3)).astype(np.float32)
        big = cv2.resize(small, (int((cols / s + 3) * s), int((rows / s + 3) * s)),
                         interpolation=cv2.INTER_CUBIC)[:rows, :cols]
        big *= amp  # in place: at 100 MP every whole-grid temporary is 400 MB
        out += big
        del big
        total += amp
        amp *= 0.5
    out /= total * 1.2
    return np.clip(out, -1.0, 1.0, out=out)


def _stripes(labels: np.ndarray, cos_t: np.ndarray, sin_t: np.ndarray, period: np.ndarray) -> np.ndarray:
    """Each parcel's furrows, 0.1 sin(2 pi (x cos t + y sin t) / period), by blocks of rows."""
    rows, cols = labels.shape
    out = np.empty((rows, cols), np.float32)
    rx = np.arange(cols, dtype=np.float32)
    for r0 in range(0, rows, BLOCK_ROWS):
        lab = labels[r0:r0 + BLOCK_ROWS]
        ry = np.arange(r0, r0 + len(lab), dtype=np.float32)[:, None]
        out[r0:r0 + BLOCK_ROWS] = 0.10 * np.sin(2 * np.pi * ((rx * cos_t[lab] + ry * sin_t[lab]) / period[lab]))
    return out


def _procedural_texture(cfg, rng, grid: Grid):
    """Fields, roads, water and trees painted at texture GSD; returns image, occupied mask, water."""
    rows, cols, res = grid.rows, grid.cols, grid.res
    # field parcels: Voronoi cells on a coarse grid
    cell = max(4, int(25.0 / res / 8))
    crow, ccol = rows // cell + 1, cols // cell + 1
    n_seeds = max(6, int(grid.rows * grid.cols * res * res / 1800.0))
    seeds = rng.uniform([0, 0], [crow, ccol], (n_seeds, 2))
    yy, xx = np.mgrid[0:crow, 0:ccol]
    nearest = cKDTree(seeds).query(np.stack([yy.ravel(), xx.ravel()], 1))[1].reshape(crow, ccol)
    labels = cv2.resize(nearest.astype(np.float32), (cols, rows),
                        interpolation=cv2.INTER_NEAREST).astype(np.int32)
    palette = np.array([[96, 128, 58], [140, 150, 70], [170, 150, 95], [120, 100, 70],
                        [80, 110, 50], [185, 170, 110], [105, 135, 80], [150, 120, 85]], np.float32)
    base = palette[rng.integers(0, len(palette), n_seeds)]
    theta = rng.uniform(0, math.pi, n_seeds)
    period = rng.uniform(0.8, 2.5, n_seeds) / res
    img = np.empty((rows, cols, 3), np.float32)
    stripes = _stripes(labels, np.cos(theta), np.sin(theta), period)
    n1 = _noise(rng, rows, cols, 6.0 / res, 4)
    n2 = _noise(rng, rows, cols, 0.6 / res, 2)
    shade = stripes + 1.0
    shade += 0.18 * n1
    shade += 0.12 * n2
    del n1, n2
    if res < FINE_TEXTURE_M / 2.5:
        shade += 0.2 * _noise(np.random.default_rng([cfg.seed, 3]), rows, cols, FINE_TEXTURE_M / res, 3)
    for ch in range(3):
        img[..., ch] = base[labels, ch] * shade
    del shade, stripes, labels
    for r0 in range(0, rows, BLOCK_ROWS):  # the same draws as one call over the grid
        block = img[r0:r0 + BLOCK_ROWS]
        block += rng.normal(0, 6.0, (len(block), cols, 1)).astype(np.float32)

    def px(v):
        return max(1, int(round(v / res)))

    # roads with dashed markings
    road_mask = np.zeros((rows, cols), np.uint8)
    for k in range(max(1, int(max(rows, cols) * res / 180))):
        if k % 2 == 0:
            c = int(rng.uniform(0.2, 0.8) * cols)
            p0, p1 = (c + int(rng.uniform(-0.1, 0.1) * cols), 0), (c, rows - 1)
        else:
            r = int(rng.uniform(0.2, 0.8) * rows)
            p0, p1 = (0, r), (cols - 1, r + int(rng.uniform(-0.1, 0.1) * rows))
        cv2.line(road_mask, p0, p1, 255, px(6.0))
        grey = rng.uniform(85, 110)
        cv2.line(img, p0, p1, (grey, grey, grey + 3), px(6.0))
        length = math.hypot(p1[0] - p0[0], p1[1] - p0[1])
        dvec = np.array([p1[0] - p0[0], p1[1] - p0[1]]) / length
        step, dash = px(6.0), px(3.0)
        for t in np.arange(0, length, step):
            a = np.array(p0) + dvec * t
            b = a + dvec * dash
            cv2.line(img, tuple(int(v) for v in a), tuple(int(v) for v in b), (235, 235, 235), px(0.15))
    for r0 in range(0, rows, BLOCK_ROWS):
        block, on_road = img[r0:r0 + BLOCK_ROWS], road_mask[r0:r0 + BLOCK_ROWS] > 0
        block[on_road] += rng.normal(0, 4.0, on_road.shape)[on_road, None].astype(np.float32)

    occupied = road_mask.copy()
    water_polys = []
    if cfg.water:
        cx, cy = cols * rng.uniform(0.15, 0.3), rows * rng.uniform(0.15, 0.3)
        ax, ay = cols * 0.12, rows * 0.07
        ang = float(rng.uniform(0, 180))
        water = np.zeros((rows, cols), np.uint8)
        cv2.ellipse(water, (int(cx), int(cy)), (int(ax), int(ay)), ang, 0, 360, 255, -1)
        wn = _noise(rng, rows, cols, 40.0 / res, 1)
        wet = water > 0
        img[wet] = np.array([48, 78, 92], np.float32) * (1.0 + 0.03 * wn[wet][:, None])
        occupied |= water
        cnts, _ = cv2.findContours(water, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_SIMPLE)
        water_polys = [np.array(grid.to_world(c[:, 0, 0], c[:, 0, 1])).T for c in cnts]

    # trees: clusters of shaded discs
    for _ in range(int(rows * cols * res * res / 600.0)):
        x, y = rng.uniform(0, cols), rng.uniform(0, rows)
        if occupied[int(y), int(x)]:
            continue
        r = px(rng.uniform(1.5, 3.5))
        g = rng.uniform(0.8, 1.15)
        cv2.circle(img, (int(x), int(y)), r, (38 * g, 68 * g, 30 * g), -1)
        cv2.circle(img, (int(x - r * 0.3), int(y - r * 0.3)), max(1, r // 2), (60 * g, 96 * g, 45 * g), -1)
    return img, occupied, water_polys


def _layout(cfg, rng, grid: Grid, occupied: np.ndarray):
    """Place building footprints and GCP targets on free ground (updates `occupied`)."""
    rows, cols, res = grid.rows, grid.cols, grid.res

    def px(v):
        return max(1, int(round(v / res)))

    buildings_wanted = cfg.buildings
    buildings = []
    for _ in range(buildings_wanted * 20):
        if len(buildings) >= buildings_wanted:
            break
        hl, hw = rng.uniform(4.0, 11.0), rng.uniform(3.5, 7.0)
        x, y = rng.uniform(0.05, 0.95) * cols, rng.uniform(0.05, 0.95) * rows
        ang = float(rng.choice([0.0, math.pi / 2]) + rng.normal(0, 0.3))
        wx, wy = grid.to_world(x, y)
        b = Building(float(wx), float(wy), ang, hl, hw, 0.0, 0.0, (0, 0, 0))
        poly = np.array(grid.to_pixel(*b.corners().T)).T
        pad = px(3.0)
        c0, r0 = np.floor(poly.min(axis=0)).astype(int) - pad
        c1, r1 = np.ceil(poly.max(axis=0)).astype(int) + pad
        if c0 < 0 or r0 < 0 or c1 >= cols or r1 >= rows:
            continue
        m = np.zeros((r1 - r0 + 1, c1 - c0 + 1), np.uint8)
        cv2.fillPoly(m, [np.round(poly - [c0, r0]).astype(np.int32)], 255)
        grown = cv2.dilate(m, np.ones((pad, pad), np.uint8))
        window = occupied[r0:r1 + 1, c0:c1 + 1]
        if (grown & window).any():
            continue
        window |= grown
        colour = [(165, 80, 60), (120, 120, 125), (150, 140, 130), (90, 70, 60), (175, 110, 80)][
            int(rng.integers(0, 5))]
        buildings.append((b, poly, colour))
    targets = []
    for _ in range(cfg.gcp_targets * 50):
        if len(targets) >= cfg.gcp_targets:
            break
        x, y = rng.uniform(0.08, 0.92) * cols, rng.uniform(0.08, 0.92) * rows
        r = px(1.25 * cfg.gcp_target_m)
        if occupied[max(0, int(y) - r):int(y) + r, max(0, int(x) - r):int(x) + r].any():
            continue
        targets.append((x, y))
        occupied[max(0, int(y) - 2 * r):int(y) + 2 * r, max(0, int(x) - 2 * r):int(x) + 2 * r] = 255
    return buildings, targets


def _paint_roofs_and_targets(img, grid, buildings, targets, rng, target_m):
    res = grid.res
    out = []
    for b, poly, colour in buildings:
        pts = np.round(poly).astype(np.int32)
        cv2.fillPoly(img, [pts], colour)
        # gable: one half darker, ridge line, a few roof fixtures for texture
        c, s = math.cos(b.angle), math.sin(b.angle)
        half = np.array([[-1, -1], [1, -1], [1, 0], [-1, 0]]) * [b.half_len, b.half_wid]
        hp = np.array(grid.to_pixel(*(half @ np.array([[c, s], [-s, c]]) + [b.cx, b.cy]).T)).T
        cv2.fillPoly(img, [np.round(hp).astype(np.int32)], tuple(0.78 * v for v in colour))
        for _ in range(int(rng.integers(2, 6))):
            u, v = rng.uniform(-0.8, 0.8) * b.half_len, rng.uniform(-0.8, 0.8) * b.half_wid
            wx, wy = b.cx + u * c - v * s, b.cy + u * s + v * c
            col, row = grid.to_pixel(wx, wy)
            sz = max(1, int(rng.uniform(0.4, 1.0) / res))
            tone = float(rng.uniform(40, 230))
            cv2.rectangle(img, (int(col) - sz, int(row) - sz), (int(col) + sz, int(row) + sz),
                          (tone, tone, tone), -1)
        out.append(b)
    half = max(1, int(round(target_m / 4 / res)))
    for x, y in targets:
        x, y = int(round(x)), int(round(y))
        cv2.rectangle(img, (x - 2 * half, y - 2 * half), (x + 2 * half, y + 2 * half), (250, 250, 250), -1)
        cv2.rectangle(img, (x - half * 2, y - half * 2), (x - 1, y - 1), (15, 15, 15), -1)
        cv2.rectangle(img, (x, y), (x + half * 2, y + half * 2), (15, 15, 15), -1)
    return out


def _terrain_grid(cfg, rng, extent, dem_crs_path=None, crs=None):
    """Terrain heights on a 1 m (or DEM-resolution) grid covering `extent` (xmin, ymin, xmax, ymax)."""
    xmin, ymin, xmax, ymax = extent
    if cfg.dem_raster:
        import rasterio
        from rasterio.warp import Resampling, reproject

        res = 5.0
        g = Grid(xmin, ymax, res, int(math.ceil((xmax - xmin) / res)) + 1, int(math.ceil((ymax - ymin) / res)) + 1)
        out = np.zeros((g.rows, g.cols), np.float32)
        try:
            with rasterio.open(cfg.dem_raster) as src:
                reproject(rasterio.band(src, 1), out, dst_transform=g.affine, dst_crs=crs.to_wkt(),
                          resampling=Resampling.bilinear, src_nodata=src.nodata, dst_nodata=np.nan)
        except rasterio.errors.RasterioIOError as exc:
            raise InputError(f"DEM raster {cfg.dem_raster}: cannot be read ({exc})") from None
        if np.isnan(out).any():
            if np.isnan(out).all():
                raise InputError(f"DEM raster {cfg.dem_raster} does not cover the flight area")
            out = np.where(np.isnan(out), np.nanmean(out), out).astype(np.float32)
        return out, g
    res = 1.0
    g = Grid(xmin, ymax, res, int(math.ceil((xmax - xmin) / res)) + 1, int(math.ceil((ymax - ymin) / res)) + 1)
    x, y = g.to_world(*np.meshgrid(np.arange(g.cols), np.arange(g.rows)))
    z = np.zeros_like(x)
    for _ in range(5):
        lam = rng.uniform(80.0, 300.0)
        a = rng.uniform(0, 2 * math.pi)
        z += np.sin(2 * math.pi * (x * math.cos(a) + y * math.sin(a)) / lam
                    + rng.uniform(0, 2 * math.pi)) * rng.uniform(0.5, 1.0)
    z = (z - z.min()) / max(1e-9, z.max() - z.min()) * cfg.terrain_relief_m
    return (z + 20.0).astype(np.float32), g


def _load_scene_raster(path: str, tex_res: float):
    """Reproject a georeferenced raster to the UTM zone of its centre (RGB uint8)."""
    import rasterio
    from rasterio.warp import Resampling, calculate_default_transform, reproject, transform_bounds

    try:
        src = rasterio.open(path)
    except rasterio.errors.RasterioIOError as exc:
        raise InputError(f"scene raster {path}: cannot be read ({exc})") from None
    with src:
        if src.crs is None:
            raise InputError(f"scene raster {path} has no CRS; a georeferenced raster is needed")
        w, s, e, n = transform_bounds(src.crs, "EPSG:4326", *src.bounds)
        crs = utm_crs((w + e) / 2, (s + n) / 2)
        transform, cols, rows = calculate_default_transform(src.crs, crs.to_wkt(), src.width, src.height,
                                                            *src.bounds)
        res = float(transform.a)
        bands = [1, 2, 3] if src.count >= 3 else [1, 1, 1]
        out = np.zeros((3, rows, cols), np.uint8)
        for i, b in enumerate(bands):
            reproject(rasterio.band(src, b), out[i], dst_transform=transform, dst_crs=crs.to_wkt(),
                      resampling=Resampling.bilinear)
        valid = np.ones((rows, cols), np.uint8)
        if src.count >= 4:
            alpha = np.zeros((rows, cols), np.uint8)
            reproject(rasterio.band(src, 4), alpha, dst_transform=transform, dst_crs=crs.to_wkt())
            valid = (alpha > 0).astype(np.uint8)
    grid = Grid(float(transform.c), float(transform.f), res, cols, rows)
    return crs, np.ascontiguousarray(out.transpose(1, 2, 0)), grid, valid


def build_scene(cfg: SimulationConfig, cam: Camera, plan_xy: np.ndarray, rng: np.random.Generator,
                gsd: float):
    """Scene (texture, terrain, buildings, targets) around the planned flight, in a UTM CRS."""
    fw, fh = cam.width * gsd, cam.height * gsd
    margin = 0.75 * math.hypot(fw, fh) + 3 * cfg.wobble_m + 10.0
    if cfg.scene_raster:
        crs, texture, grid, valid = _load_scene_raster(cfg.scene_raster, gsd * cfg.texture_gsd_factor)
        cx = grid.x0 + grid.cols * grid.res / 2
        cy = grid.y0 - grid.rows * grid.res / 2
        span = plan_xy.max(axis=0) - plan_xy.min(axis=0) + 2 * margin
        if span[0] > grid.cols * grid.res or span[1] > grid.rows * grid.res:
            raise InputError(f"scene raster {cfg.scene_raster} ({grid.cols * grid.res:.0f} x "
                             f"{grid.rows * grid.res:.0f} m) is smaller than the flight area "
                             f"({span[0]:.0f} x {span[1]:.0f} m): fly lower or fewer/shorter lines")
        origin = np.array([cx, cy])
        img = texture.astype(np.float32)
        occupied = np.where(valid > 0, 0, 255).astype(np.uint8)
        water = []
    else:
        lon0, lat0 = cfg.origin_lon, cfg.origin_lat
        crs = utm_crs(lon0, lat0)
        ox, oy = from_lonlat(crs, lon0, lat0)
        origin = np.array([float(ox), float(oy)])
        lo = plan_xy.min(axis=0) - margin + origin
        hi = plan_xy.max(axis=0) + margin + origin
        res = gsd * cfg.texture_gsd_factor
        grid = Grid(float(lo[0]), float(hi[1]), res, int((hi[0] - lo[0]) / res) + 1,
                    int((hi[1] - lo[1]) / res) + 1)
        img, occupied, water = _procedural_texture(cfg, rng, grid)
    building_specs, targets_px = _layout(cfg, rng, grid, occupied)
    extent = (grid.x0, grid.y0 - grid.rows * grid.res, grid.x0 + grid.cols * grid.res, grid.y0)
    terrain, tgrid = _terrain_grid(cfg, rng, extent, crs=crs)
    placed = _paint_roofs_and_targets(img, grid, building_specs, targets_px, rng, cfg.gcp_target_m)
    texture = np.clip(img, 0, 255, out=img).astype(np.uint8)
    del img
    scene = Scene(crs, texture, grid, terrain, tgrid, [], np.zeros((0, 3)), water)
    buildings = []
    for b in placed:
        base = float(scene.terrain_at(np.array([b.cx]), np.array([b.cy]))[0]) - 0.5
        height = float(rng.uniform(0.35, 1.0) * cfg.building_max_height_m)
        tone = float(rng.uniform(170, 225))
        buildings.append(Building(b.cx, b.cy, b.angle, b.half_len, b.half_wid, base, base + 0.5 + height,
                                  (tone, tone * 0.95, tone * 0.88)))
    scene.buildings = buildings
    if targets_px:
        tx, ty = grid.to_world(np.array([t[0] for t in targets_px]) - 0.5,
                               np.array([t[1] for t in targets_px]) - 0.5)
        scene.targets = np.stack([tx, ty, scene.terrain_at(tx, ty)], axis=1)
    return scene, origin
