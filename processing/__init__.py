"""QGIS Processing layer of UAV Mosaic: a provider and one thin algorithm wrapper per core operation."""
