"""Compositing on a cluster: seams and photometry once here, output tiles on the workers.

Each worker composites one tile (composite.composite_tile) and writes it as a GeoTIFF under a
temporary name, renamed when complete, so a task retried after a lost worker never leaves a torn
tile. This process copies each tile into the final tiled GeoTIFF as it completes (while the
workers composite the rest), then adds the overviews (and the COG copy) exactly as the in-process
path does."""
from __future__ import annotations

import contextlib
import math
import os
import shutil
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Iterable, List, Optional, Sequence, Tuple

import numpy as np

from ..camera.model import Camera
from ..fileio import atomic_path
from ..io.raster import finish_geotiff
from ..progress import Monitor, as_monitor
from .composite import (GDAL_CACHE_BYTES, OutputGrid, PlacedFrame, composite_tile, photometry_for, seam_grid_for,
                        seam_labels)
from .gains import GAINS, Photometry

TILE = 2048  # output pixels each way of a worker's tile at most (a multiple of the 512 px GeoTIFF block)
BLOCK = 512  # the GeoTIFF block and the compositing strip: tile edges fall on it
PER_WORKER = 3  # tiles per worker at least, where the mosaic allows: the last ones balance the load


@dataclass(frozen=True)
class Tile:
    """Output window [r0, r1) x [c0, c1) and the GeoTIFF a worker writes it to."""

    r0: int
    r1: int
    c0: int
    c1: int
    path: str


@dataclass(frozen=True)
class TileInputs:
    """What every tile needs, sent to each worker once: placed frames, camera, grid, seam labels
    (`f` output px per cell), photometry and the blending."""

    frames: Sequence[PlacedFrame]
    camera: Camera
    grid: OutputGrid
    labels: np.ndarray
    f: int
    phot: Photometry
    feather_px: int
    blend: str
    crs_wkt: Optional[str]


def plan_tiles(grid: OutputGrid, folder: Path, size: int = TILE, count: int = 1) -> List[Tile]:
    """Tiles of at most `size` px each way covering `grid`, row by row, each named for its window in
    `folder`: of even sizes (edges on the 512 px block and strip grid), and at least `count` of them
    where the grid is tall enough, so that no worker idles while another composites a big last tile."""
    unit = min(BLOCK, size)
    across = math.ceil(grid.cols / size)
    down = max(math.ceil(grid.rows / size), math.ceil(count / across))
    return [Tile(r0, r1, c0, c1, str(folder / f"tile_{r0}_{c0}.tif"))
            for r0, r1 in _spans(grid.rows, down, size, unit) for c0, c1 in _spans(grid.cols, across, size, unit)]


def _spans(n: int, parts: int, size: int, unit: int) -> List[Tuple[int, int]]:
    """[a, b) spans cutting 0..n into about `parts` pieces of a multiple of `unit`, at most `size`."""
    step = min(size, max(unit, math.ceil(math.ceil(n / parts) / unit) * unit))
    return [(a, min(n, a + step)) for a in range(0, n, step)]


def mosaic_profile(grid: OutputGrid, crs_wkt: Optional[str], width: int, height: int, transform,
                   threads: int = 1) -> dict:
    """The RGBA GeoTIFF creation options of the mosaic (tiled 512, deflate) for a raster of that size."""
    profile = dict(driver="GTiff", width=width, height=height, count=4, dtype="uint8", transform=transform,
                   tiled=True, blockxsize=512, blockysize=512, compress="deflate", predictor=2, zlevel=1,
                   photometric="RGB", BIGTIFF="IF_SAFER", num_threads=str(max(1, threads)))
    if crs_wkt:
        profile["crs"] = crs_wkt
    return profile


def write_tile(job: Tuple[Tile, TileInputs]) -> Tile:
    """Composite one tile and write it (a worker's task); returns the tile."""
    import rasterio
    from rasterio.windows import Window, transform as window_transform

    tile, ins = job
    out = composite_tile(ins.frames, ins.camera, ins.grid, ins.labels, ins.f, ins.phot,
                         (tile.r0, tile.r1, tile.c0, tile.c1), ins.feather_px, ins.blend)
    win = Window(tile.c0, tile.r0, tile.c1 - tile.c0, tile.r1 - tile.r0)
    profile = mosaic_profile(ins.grid, ins.crs_wkt, int(win.width), int(win.height),
                             window_transform(win, ins.grid.affine))
    # a tile is read once, here: left uncompressed, the mosaic is deflated once (by _assemble) rather
    # than deflated on the worker, inflated and deflated again
    profile = {k: v for k, v in profile.items() if k not in ("predictor", "zlevel")} | {"compress": "none"}
    with rasterio.Env(GDAL_CACHEMAX=GDAL_CACHE_BYTES), atomic_path(tile.path) as tmp:
        with rasterio.open(tmp, "w", **profile) as dst:
            dst.write(out)
    return tile


def composite_tiled(frames: Sequence[PlacedFrame], camera: Camera, grid: OutputGrid, path: Path,
                    crs_wkt: Optional[str], mapper: Any, feather_px: int = 24, cog: bool = False,
                    monitor: Optional[Monitor] = None, seams: str = "voronoi", blend: str = "feather",
                    gains: str = GAINS.default, tile: int = TILE) -> np.ndarray:
    """composite() with the tiles (`tile` px each way) composited by `mapper` (a cluster): the same
    GeoTIFF, the same low-res seam labels returned. The tile folder sits beside `path` (on a remote cluster it must be
    a folder the workers share) and is removed afterwards."""
    mon = as_monitor(monitor)
    sg = seam_grid_for(frames, camera, grid)
    phot = photometry_for(frames, camera, sg, gains)
    labels = seam_labels(frames, camera, sg, phot, seams, workers=mapper.workers)
    mon.step(0.1)
    path = Path(path)
    folder = path.with_name(f".{path.stem}.tiles-{os.getpid()}")
    folder.mkdir(parents=True, exist_ok=True)
    try:
        shared = mapper.share(TileInputs(list(frames), camera, grid, labels, sg.f, phot, feather_px, blend, crs_wkt))
        plan = plan_tiles(grid, folder, tile, PER_WORKER * mapper.workers)
        with contextlib.closing(mapper.as_done(write_tile, [(t, shared) for t in plan], mon.sub(0.1, 0.8))) as done:
            _assemble((t for _, t in done), grid, path, crs_wkt, cog, mapper.workers, mon.sub(0.8, 1.0))
    finally:
        shutil.rmtree(folder, ignore_errors=True)
    mon.step(1.0)
    return labels


def _assemble(tiles: Iterable[Tile], grid: OutputGrid, path: Path, crs_wkt: Optional[str], cog: bool,
              threads: int, mon: Monitor) -> None:
    """The final GeoTIFF from the tile GeoTIFFs, each copied into its window as it arrives (while
    the workers composite the others), then overviews and COG as in-process; written to a
    temporary name and renamed when complete."""
    import rasterio
    from rasterio.enums import ColorInterp
    from rasterio.windows import Window

    with rasterio.Env(GDAL_CACHEMAX=GDAL_CACHE_BYTES), atomic_path(path) as tmp:
        with rasterio.open(tmp, "w", **mosaic_profile(grid, crs_wkt, grid.cols, grid.rows, grid.affine,
                                                      threads)) as dst:
            dst.colorinterp = [ColorInterp.red, ColorInterp.green, ColorInterp.blue, ColorInterp.alpha]
            for tile in tiles:
                with rasterio.open(tile.path) as src:
                    dst.write(src.read(), window=Window(tile.c0, tile.r0, tile.c1 - tile.c0, tile.r1 - tile.r0))
                Path(tile.path).unlink()
        mon.step(0.3)
        finish_geotiff(tmp, overviews=True, cog=cog, workers=threads)
