"""Which required Python packages are missing, and how to install them; never imports qgis."""
from __future__ import annotations

import importlib.util
from pathlib import Path
from typing import List, NamedTuple, Optional, Sequence, Tuple


class Requirement(NamedTuple):
    """A Python package the plugin needs: import name, Debian package, pip name."""

    module: str
    debian: str
    pip: str


REQUIREMENTS: Tuple[Requirement, ...] = (
    Requirement("numpy", "python3-numpy", "numpy"),
    Requirement("scipy", "python3-scipy", "scipy"),
    Requirement("threadpoolctl", "python3-threadpoolctl", "threadpoolctl"),
    Requirement("cv2", "python3-opencv", "opencv-python-headless"),
    Requirement("rasterio", "python3-rasterio", "rasterio"),
    Requirement("pyproj", "python3-pyproj", "pyproj"),
    Requirement("shapely", "python3-shapely", "shapely"),
    Requirement("geopandas", "python3-geopandas", "geopandas"),
    Requirement("PIL", "python3-pil", "pillow"),
    Requirement("matplotlib", "python3-matplotlib", "matplotlib"),
)


def missing_requirements(requirements: Sequence[Requirement] = REQUIREMENTS) -> List[Requirement]:
    """Requirements whose module cannot be found (checked without importing it)."""
    return [req for req in requirements if _find(req.module) is None]


def _find(module: str):
    """importlib's spec for module, or None when absent or broken."""
    try:
        return importlib.util.find_spec(module)
    except (ImportError, ValueError):
        return None


def requirement_for(module: str) -> Requirement:
    """The Requirement providing a top-level module (a generic one for unlisted modules)."""
    top = module.split(".")[0]
    return next((req for req in REQUIREMENTS if req.module == top), Requirement(top, f"python3-{top.lower()}", top))


def install_commands(missing: Sequence[Requirement]) -> Tuple[str, str]:
    """Commands installing the missing packages: (apt on Debian/Ubuntu, pip in QGIS's Python)."""
    apt = "sudo apt install " + " ".join(req.debian for req in missing)
    pip = "python3 -m pip install " + " ".join(req.pip for req in missing)
    return apt, pip


def bundled_gdal(module: str = "rasterio") -> Optional[Path]:
    """The GDAL library a pip wheel of `module` bundles (found without importing it): wheels keep
    their own libraries in <module>.libs (Linux, Windows) or <module>/.dylibs (macOS)."""
    spec = _find(module)
    if spec is None or not spec.submodule_search_locations:
        return None
    package = Path(list(spec.submodule_search_locations)[0])
    for folder in (package.parent / f"{module}.libs", package / ".dylibs", package.parent / f"{module}.dylibs"):
        if folder.is_dir():
            found = sorted(p for p in folder.iterdir() if "gdal" in p.name.lower())
            if found:
                return found[0]
    return None


def rasterio_gdal_version() -> Optional[str]:
    """The GDAL version rasterio runs on, or None when rasterio cannot be imported."""
    try:
        import rasterio
    except ImportError:
        return None
    return str(rasterio.__gdal_version__)


def _release(version: str) -> Tuple[int, ...]:
    return tuple(int(part) for part in version.split(".")[:3] if part.isdigit())


def gdal_conflict(qgis_gdal: str, rasterio_gdal: Optional[str], bundled: Optional[Path]) -> Optional[str]:
    """Why rasterio's GDAL is not QGIS's (two GDAL libraries in one process can crash QGIS or
    misread files), or None when they are one: same release and no GDAL bundled in a wheel."""
    if rasterio_gdal is None:
        return None
    if _release(rasterio_gdal) != _release(qgis_gdal):
        return f"rasterio uses GDAL {rasterio_gdal} but QGIS uses GDAL {qgis_gdal}"
    if bundled is not None:
        return f"rasterio is a pip wheel with its own copy of GDAL {rasterio_gdal} ({bundled})"
    return None
