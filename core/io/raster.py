"""Opening georeferenced rasters: one place for the 'readable, with a CRS' check, and DEM sampling."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from ..errors import FileFormatError, InputError


def open_georaster(path: str, what: str = "raster"):
    """The open rasterio dataset of a raster that must carry a CRS (use it as a context manager).

    `what` names the input in messages ('reference', 'DEM'...): InputError when the file is
    missing or has no CRS, FileFormatError when it is not a readable raster.
    """
    import rasterio

    if not str(path).startswith("/vsi") and not Path(path).exists():
        raise InputError(f"{what} not found: {path}")
    try:
        src = rasterio.open(path)
    except rasterio.errors.RasterioIOError as exc:
        raise FileFormatError(f"{what} {path}: cannot be read as a raster ({exc})") from None
    if src.crs is None:
        src.close()
        raise InputError(f"{what} {path} has no CRS; georeference it first")
    return src


class DemSampler:
    """Bilinear terrain elevation e(x, y) from a DEM raster in any CRS, queried in the working CRS."""

    def __init__(self, path: str, crs: str) -> None:
        from pyproj import Transformer

        with open_georaster(path, "DEM raster") as src:
            band = src.read(1, masked=True).astype(np.float64)
            self._inverse = ~src.transform
            self._to_dem = Transformer.from_crs(crs, src.crs.to_wkt(), always_xy=True)
        if band.mask.all():
            raise InputError(f"DEM raster {path} holds no valid elevation")
        self._z = band.filled(float(band.mean()))
        self.path = path

    def __call__(self, x, y) -> np.ndarray:
        """Elevation (m) at world points; edge values outside the raster."""
        from scipy.ndimage import map_coordinates

        dx, dy = self._to_dem.transform(np.atleast_1d(np.asarray(x, float)), np.atleast_1d(np.asarray(y, float)))
        col, row = self._inverse * (np.asarray(dx), np.asarray(dy))
        return map_coordinates(self._z, [np.asarray(row) - 0.5, np.asarray(col) - 0.5], order=1, mode="nearest")


def finish_geotiff(path: Path, overviews: bool = True, cog: bool = False, workers: int = 1) -> None:
    """Internal overviews (average, down to 256 px) and, with `cog`, a Cloud-Optimized copy in place
    (deflate with predictor kept): the last steps of every GeoTIFF we deliver, on its temporary name.
    Overviews are deflated at level 1 like the full resolution (GDAL's default 6 doubles their cost for
    about 1 % less size)."""
    import rasterio
    from rasterio.enums import Resampling

    path = Path(path)
    if overviews:
        with rasterio.Env(GDAL_NUM_THREADS=str(max(1, workers)), ZLEVEL_OVERVIEW="1"), \
                rasterio.open(path, "r+") as dst:
            levels = [2 ** k for k in range(1, 8) if max(dst.width, dst.height) / 2 ** k >= 256]
            if levels:
                dst.build_overviews(levels, Resampling.average)
    if cog:
        from rasterio.shutil import copy as rio_copy

        cog_tmp = path.with_name(path.stem + ".cog" + path.suffix)
        rio_copy(path, cog_tmp, driver="COG", compress="deflate", predictor="YES")
        cog_tmp.replace(path)
