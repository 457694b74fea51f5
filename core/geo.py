"""CRS helpers on pyproj: UTM zone of a point, WGS84 <-> projected transformers."""
from __future__ import annotations

from typing import Tuple

import numpy as np
from pyproj import CRS, Transformer
from pyproj.aoi import AreaOfInterest
from pyproj.database import query_utm_crs_info

from .errors import InputError

WGS84 = CRS.from_epsg(4326)


def utm_crs(lon: float, lat: float) -> CRS:
    """The WGS84 UTM zone CRS containing (lon, lat)."""
    if not (-180.0 <= lon <= 180.0 and -80.0 <= lat <= 84.0):
        raise InputError(f"position lon={lon}, lat={lat} is outside the UTM domain")
    infos = query_utm_crs_info(datum_name="WGS 84",
                               area_of_interest=AreaOfInterest(lon, lat, lon, lat))
    return CRS.from_epsg(int(infos[0].code))


def crs_string(crs: CRS) -> str:
    """'EPSG:xxxx' when the CRS has an EPSG code, else its WKT."""
    epsg = crs.to_epsg()
    return f"EPSG:{epsg}" if epsg else crs.to_wkt()


def to_lonlat(crs: CRS, x, y) -> Tuple[np.ndarray, np.ndarray]:
    t = Transformer.from_crs(crs, WGS84, always_xy=True)
    return t.transform(np.asarray(x, dtype=float), np.asarray(y, dtype=float))


def from_lonlat(crs: CRS, lon, lat) -> Tuple[np.ndarray, np.ndarray]:
    t = Transformer.from_crs(WGS84, crs, always_xy=True)
    return t.transform(np.asarray(lon, dtype=float), np.asarray(lat, dtype=float))
