"""UAV Mosaic science core: pure Python on numpy/OpenCV/rasterio/pyproj; never imports qgis."""
