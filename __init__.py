"""UAV Mosaic QGIS plugin; qgis is imported only inside classFactory so the core stays usable without QGIS."""


def classFactory(iface):  # noqa: N802 (QGIS plugin entry point)
    """Return the plugin object QGIS loads (iface may be None under qgis_process)."""
    from .plugin.main import UavMosaicPlugin

    return UavMosaicPlugin(iface)
