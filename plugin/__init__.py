"""QGIS desktop side of UAV Mosaic: menus, toolbar and dependency checks."""
