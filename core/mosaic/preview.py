"""The live preview: one GeoTIFF tile per placed frame (the frame's footprint, composited with the placed
frames overlapping it), all on one north-up grid, gathered by a VRT that QGIS shows and re-reads.

A VRT of tiles rather than one GeoTIFF updated in place: the extent grows with the flight (unknown at
take-off), each tile is written under a temporary name and renamed (a reader never sees half a tile),
and a frame that moves after a refinement costs one tile, not a rewrite of the whole raster.

Tiles are sampled from a reduced copy of each photo, made once on arrival at the preview resolution
(`reduce_photo`: JPEGs decoded reduced by libjpeg), through the camera scaled to it: a tile reads a few
small images instead of decoding every neighbour's full-resolution photo again."""
from __future__ import annotations

import html
from dataclasses import dataclass, field
from pathlib import Path
from typing import Dict, List, Optional, Sequence

import cv2
import numpy as np

from . import transforms
from ..camera.model import Camera
from ..errors import FileFormatError
from ..fileio import atomic_path
from ..io.pixels import imread
from .composite import OutputGrid, PlacedFrame, composite, frame_outline, grid_for

MOVED_PX = 1.0  # a frame whose outline moved more than this (preview pixels) gets its tile re-composited
REDUCED_FLAGS = {2: cv2.IMREAD_REDUCED_COLOR_2, 4: cv2.IMREAD_REDUCED_COLOR_4, 8: cv2.IMREAD_REDUCED_COLOR_8}


def tiles_folder(preview: Path) -> Path:
    """The folder of the preview's tiles (under reduced/ the reduced copies of the photos, under
    features/ the spilled features of older frames)."""
    return preview.with_name(preview.stem + "_tiles")


def reduced_path(preview: Path, k: int) -> Path:
    return tiles_folder(preview) / "reduced" / f"frame{k:05d}.jpg"


def remove_reduced(preview: Path) -> None:
    """Delete the reduced copies and the spilled features once the run is over (the tiles stay, the
    VRT needs them)."""
    for sub, pattern in (("reduced", "frame*.jpg"), ("features", "frame*.npz")):
        folder = tiles_folder(preview) / sub
        for f in folder.glob(pattern):
            f.unlink(missing_ok=True)
        if folder.is_dir() and not any(folder.iterdir()):
            folder.rmdir()


def reduced_camera(camera: Camera, shrink: float) -> Camera:
    """The camera of a photo reduced `shrink` times (the size of `reduce_photo`'s copies)."""
    return camera.scaled(1.0 / shrink)


def reduce_photo(path: str, camera: Camera, shrink: float, target: Path) -> Path:
    """A copy of photo `path` reduced `shrink` times (JPEG at `target`: a few ms to write and to read
    for every tile it is drawn in), decoded reduced by the largest
    power of two not above `shrink` (libjpeg scales while decoding) and resized to `reduced_camera`."""
    power = max([1] + [p for p in REDUCED_FLAGS if p <= shrink])
    img = imread(path, REDUCED_FLAGS.get(power, cv2.IMREAD_COLOR))
    if img is None:
        raise FileFormatError(f"{path}: cannot be decoded as an image")
    small = reduced_camera(camera, shrink)
    if img.shape[:2] != (small.height, small.width):
        img = cv2.resize(img, (small.width, small.height), interpolation=cv2.INTER_AREA)
    target.parent.mkdir(parents=True, exist_ok=True)
    with atomic_path(target) as tmp:
        if not cv2.imwrite(str(tmp), img, [cv2.IMWRITE_JPEG_QUALITY, 92]):
            raise FileFormatError(f"{target}: the reduced copy of {path} cannot be written")
    return target


def _to_reduced(camera: Camera, small: Camera) -> np.ndarray:
    """Undistorted full-resolution pixels -> undistorted pixels of the reduced copy (pixel centres kept)."""
    sx, sy = small.width / camera.width, small.height / camera.height
    return np.array([[sx, 0, 0.5 * sx - 0.5], [0, sy, 0.5 * sy - 0.5], [0, 0, 1.0]])


@dataclass(frozen=True)
class Tile:
    """A written tile: its file, its grid and the ground transform of its frame when it was composited."""

    path: Path
    grid: OutputGrid
    ground: np.ndarray


@dataclass
class Preview:
    """The tiles of the preview VRT at `path` (ground transforms in the CRS, `gsd` metres per pixel),
    sampled from photos reduced `shrink` times (`reduce_photo`)."""

    path: Path
    camera: Camera
    gsd: float
    crs_wkt: Optional[str]
    shrink: float = 1.0
    feather_px: int = 8
    tiles: Dict[int, Tile] = field(default_factory=dict)
    order: List[int] = field(default_factory=list)  # frame indices in the order their tiles are drawn
    _version: int = 0
    _boxes: Dict[int, tuple] = field(default_factory=dict)  # frame -> (ground transform, footprint box)

    @property
    def folder(self) -> Path:
        return self.path.with_name(self.path.stem + "_tiles")

    def outline(self, W: np.ndarray) -> np.ndarray:
        return transforms.apply(W, frame_outline(self.camera, 4))

    @property
    def reduced_folder(self) -> Path:
        return self.folder / "reduced"

    def moved(self, k: int, W: np.ndarray) -> bool:
        """True when frame k has no tile yet or its footprint moved by more than MOVED_PX."""
        tile = self.tiles.get(k)
        if tile is None:
            return True
        return float(np.abs(self.outline(W) - self.outline(tile.ground)).max()) > MOVED_PX * self.gsd

    def update(self, ks: Sequence[int], ground: Dict[int, np.ndarray], paths: Dict[int, str]) -> None:
        """(Re-)composite the tiles of frames `ks` (each over its own footprint) with the placed frames
        (`ground`) overlapping them, sampled from their reduced copies (`paths`), then rewrite the VRT."""
        self.folder.mkdir(parents=True, exist_ok=True)
        small = reduced_camera(self.camera, self.shrink)
        from_small = np.linalg.inv(_to_reduced(self.camera, small))
        boxes = {i: self._box(i, W) for i, W in ground.items()}
        old_paths = []
        for k in ks:
            grid = grid_for([ground[k]], self.camera, self.gsd)
            near = [i for i in ground if _overlaps(boxes[i], boxes[k])]
            near.sort(key=lambda i: (i != k, i))
            placed = [PlacedFrame(n, paths[i], grid.ground_to_pixel @ ground[i] @ from_small)
                      for n, i in enumerate(near)]
            self._version += 1
            target = self.folder / f"frame{k:05d}_{self._version}.tif"
            composite(placed, small, grid, target, self.crs_wkt, self.feather_px, overviews=False,
                      workers=1, seams="voronoi", blend="feather", gains="frame")
            old = self.tiles.get(k)
            self.tiles[k] = Tile(target, grid, ground[k].copy())
            if k in self.order:
                self.order.remove(k)
            self.order.append(k)
            if old is not None:
                old_paths.append(old.path)
        self.write_vrt()
        for path in old_paths:
            path.unlink(missing_ok=True)

    def _box(self, k: int, W: np.ndarray) -> np.ndarray:
        """Bounding box of frame k's footprint under W, kept while W stays the same (an update
        then costs the frames it composites, not an outline of every placed frame)."""
        got = self._boxes.get(k)
        if got is None or not np.array_equal(got[0], W):
            got = (W.copy(), _box(self.outline(W)))
            self._boxes[k] = got
        return got[1]

    def drop(self, k: int) -> None:
        """Remove frame k's tile (the frame is no longer placed)."""
        tile = self.tiles.pop(k, None)
        self._boxes.pop(k, None)
        if tile is not None:
            self.order.remove(k)
            self.write_vrt()
            tile.path.unlink(missing_ok=True)

    def write_vrt(self) -> None:
        """The VRT over every tile, later tiles drawn over earlier ones through their alpha masks."""
        if not self.tiles:
            return
        grids = [self.tiles[k].grid for k in self.order]
        g = self.gsd
        x0, y0 = min(t.x0 for t in grids), max(t.y0 for t in grids)
        cols = int(round(max((t.x0 - x0) / g + t.cols for t in grids)))
        rows = int(round(max((y0 - t.y0) / g + t.rows for t in grids)))
        with atomic_path(self.path) as tmp:
            tmp.write_text(vrt_xml(x0, y0, g, cols, rows, self.crs_wkt,
                                   [(self.tiles[k].path, self.tiles[k].grid) for k in self.order], self.path.parent),
                           encoding="utf-8")


def _box(pts: np.ndarray) -> np.ndarray:
    return np.r_[pts.min(0), pts.max(0)]


def _overlaps(a: np.ndarray, b: np.ndarray) -> bool:
    return bool(a[0] < b[2] and b[0] < a[2] and a[1] < b[3] and b[1] < a[3])


def vrt_xml(x0: float, y0: float, gsd: float, cols: int, rows: int, crs_wkt: Optional[str],
            tiles: Sequence[tuple], folder: Path) -> str:
    """GDAL VRT text of an RGBA mosaic of `tiles` ((path, OutputGrid) on the same grid), each source
    masked by its alpha band so a later tile covers an earlier one only where it has pixels."""
    colours = ("Red", "Green", "Blue", "Alpha")
    srs = f"  <SRS>{html.escape(crs_wkt)}</SRS>\n" if crs_wkt else ""
    out = [f'<VRTDataset rasterXSize="{cols}" rasterYSize="{rows}">\n', srs,
           f"  <GeoTransform>{x0!r}, {gsd!r}, 0.0, {y0!r}, 0.0, {-gsd!r}</GeoTransform>\n"]
    for band, colour in enumerate(colours, 1):
        out.append(f'  <VRTRasterBand dataType="Byte" band="{band}">\n    <ColorInterp>{colour}</ColorInterp>\n')
        for path, grid in tiles:
            xo, yo = int(round((grid.x0 - x0) / gsd)), int(round((y0 - grid.y0) / gsd))
            rel = Path(path).parent.parent == folder
            name = f"{Path(path).parent.name}/{Path(path).name}" if rel else str(path)
            out.append(f'    <ComplexSource>\n      <SourceFilename relativeToVRT="{int(rel)}">{html.escape(name)}'
                       f'</SourceFilename>\n      <SourceBand>{band}</SourceBand>\n'
                       f'      <SrcRect xOff="0" yOff="0" xSize="{grid.cols}" ySize="{grid.rows}"/>\n'
                       f'      <DstRect xOff="{xo}" yOff="{yo}" xSize="{grid.cols}" ySize="{grid.rows}"/>\n'
                       f'      <UseMaskBand>true</UseMaskBand>\n    </ComplexSource>\n')
        out.append("  </VRTRasterBand>\n")
    out.append("</VRTDataset>\n")
    return "".join(out)
