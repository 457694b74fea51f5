"""Dependency check used by the plugin to explain missing packages (no QGIS needed)."""
from __future__ import annotations

from uavmosaic.processing.deps import REQUIREMENTS, Requirement, install_commands, missing_requirements, requirement_for


def test_installed_requirements_are_not_reported() -> None:
    assert missing_requirements([Requirement("json", "python3", "json")]) == []


def test_missing_requirement_is_reported_with_install_commands() -> None:
    absent = Requirement("no_such_module_xyz", "python3-nosuch", "nosuch")
    missing = missing_requirements([absent, Requirement("json", "python3", "json")])
    assert missing == [absent]
    apt, pip = install_commands(missing)
    assert apt == "sudo apt install python3-nosuch"
    assert pip == "python3 -m pip install nosuch"


def test_every_core_dependency_is_listed() -> None:
    modules = {req.module for req in REQUIREMENTS}
    assert {"cv2", "rasterio", "pyproj", "shapely", "geopandas", "PIL", "numpy", "scipy"} <= modules


def test_requirement_for_maps_modules_to_packages() -> None:
    assert requirement_for("cv2.typing").debian == "python3-opencv"
    assert requirement_for("Foo").pip == "Foo"
