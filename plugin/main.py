"""UAV Mosaic plugin object: registers the Processing provider and, in QGIS desktop, menus and toolbar."""
from __future__ import annotations

from functools import partial
from pathlib import Path
from typing import List, Optional

from qgis.core import Qgis, QgsApplication, QgsMessageLog, QgsProject, QgsRasterLayer, QgsSettings
from qgis.PyQt.QtCore import QCoreApplication, QLocale, QTranslator, QUrl
from qgis.PyQt.QtGui import QDesktopServices, QIcon
from qgis.PyQt.QtWidgets import QAction

from ..processing.provider import LOG_TAG, UavMosaicProvider
from .live_layer import LivePreviewLayers
from ..processing.deps import bundled_gdal, gdal_conflict, install_commands, missing_requirements, rasterio_gdal_version

ROOT = Path(__file__).resolve().parent.parent
README = ROOT / "README.md"
HOMEPAGE = "https://github.com/uavmosaic/uavmosaic"
OSM_URI = "type=xyz&url=https://tile.openstreetmap.org/{z}/{x}/{y}.png&zmax=19&zmin=0"
TOOLBAR_ALGORITHMS = ("build_orthomosaic", "simulate_flight")


class UavMosaicPlugin:
    """Entry object QGIS creates via classFactory; touches iface only in initGui and unload."""

    @staticmethod
    def tr(text: str) -> str:
        """Translate a plugin (non-algorithm) string, context 'UavMosaicPlugin'."""
        return QCoreApplication.translate("UavMosaicPlugin", text)

    def __init__(self, iface) -> None:
        self.iface = iface
        self.provider: Optional[UavMosaicProvider] = None
        self.translator: Optional[QTranslator] = None
        self.menu_actions: List[QAction] = []
        self.toolbar_action: Optional[QAction] = None

    def initProcessing(self) -> None:  # noqa: N802
        """Register the Processing provider (called alone by qgis_process)."""
        if self.provider is None:
            self.install_translator()
            self.provider = UavMosaicProvider()
            QgsApplication.processingRegistry().addProvider(self.provider)

    def initGui(self) -> None:  # noqa: N802
        """Provider, Raster > UAV Mosaic menu, toolbar button and dependency warnings."""
        self.initProcessing()
        self.provider.live_preview = LivePreviewLayers(QgsProject.instance())
        window = self.iface.mainWindow()
        algorithms = sorted(self.provider.algorithms(), key=lambda alg: (alg.group(), alg.displayName()))
        for alg in algorithms:
            action = QAction(alg.icon(), alg.displayName(), window)
            action.triggered.connect(partial(self.open_algorithm, alg.id()))
            self.add_menu_action(action)
        osm = QAction(self.tr("Add OpenStreetMap basemap"), window)
        osm.triggered.connect(self.add_osm_basemap)
        self.add_menu_action(osm)
        help_action = QAction(self.tr("Open UAV Mosaic help"), window)
        help_action.triggered.connect(self.open_help)
        self.add_menu_action(help_action)
        by_name = {alg.name(): alg for alg in algorithms}
        main = next((by_name[name] for name in TOOLBAR_ALGORITHMS if name in by_name), None)
        if main is not None:
            self.toolbar_action = QAction(QIcon(str(ROOT / "icon.png")), main.displayName(), window)
            self.toolbar_action.triggered.connect(partial(self.open_algorithm, main.id()))
            self.iface.addToolBarIcon(self.toolbar_action)
        self.warn_about_problems()

    def unload(self) -> None:
        """Remove menu entries, toolbar button and provider."""
        for action in self.menu_actions:
            self.iface.removePluginRasterMenu(self.menu_name(), action)
        self.menu_actions = []
        if self.toolbar_action is not None:
            self.iface.removeToolBarIcon(self.toolbar_action)
            self.toolbar_action = None
        if self.provider is not None:
            QgsApplication.processingRegistry().removeProvider(self.provider)
            self.provider = None
        if self.translator is not None:
            QCoreApplication.removeTranslator(self.translator)
            self.translator = None

    @staticmethod
    def menu_name() -> str:
        """Name of the submenu under Raster."""
        return UavMosaicPlugin.tr("&UAV Mosaic")

    def add_menu_action(self, action: QAction) -> None:
        """Add one entry to Raster > UAV Mosaic."""
        self.iface.addPluginToRasterMenu(self.menu_name(), action)
        self.menu_actions.append(action)

    def install_translator(self) -> None:
        """Load i18n/uavmosaic_<locale>.qm when a translation exists for the user's locale."""
        locale = str(QgsSettings().value("locale/userLocale", QLocale().name()) or "")[:2]
        path = ROOT / "i18n" / f"uavmosaic_{locale}.qm"
        if path.is_file():
            self.translator = QTranslator()
            self.translator.load(str(path))
            QCoreApplication.installTranslator(self.translator)

    @staticmethod
    def open_algorithm(algorithm_id: str) -> None:
        """Open the Processing dialog of one algorithm."""
        import processing

        processing.execAlgorithmDialog(algorithm_id)

    def add_osm_basemap(self) -> None:
        """Add the standard OpenStreetMap XYZ layer at the bottom of the layer tree."""
        layer = QgsRasterLayer(OSM_URI, self.tr("OpenStreetMap"), "wms")
        if not layer.isValid():
            self.iface.messageBar().pushMessage(LOG_TAG, self.tr("Could not create the OpenStreetMap layer."), Qgis.Warning)
            return
        project = QgsProject.instance()
        project.addMapLayer(layer, False)
        root = project.layerTreeRoot()
        root.insertLayer(len(root.children()), layer)

    @staticmethod
    def open_help() -> None:
        """Open the README (or the project homepage when it is not installed)."""
        QDesktopServices.openUrl(QUrl.fromLocalFile(str(README)) if README.is_file() else QUrl(HOMEPAGE))

    def warn_about_problems(self) -> None:
        """Tell the user, in the message bar, which packages are missing (and how to install them),
        when rasterio brings a GDAL other than QGIS's, or which algorithms failed to load."""
        missing = missing_requirements()
        conflict = None if missing else self.gdal_problem()
        if missing:
            apt, pip = install_commands(missing)
            names = ", ".join(req.module for req in missing)
            text = self.tr("Missing Python packages: {}. Debian/Ubuntu: {}. Windows: the OSGeo4W installer's "
                           "python3-* packages (rasterio, geopandas, pyproj, shapely: pip wheels bundle a second "
                           "GDAL/PROJ); other packages with {} in the OSGeo4W Shell; macOS: see the README. Then "
                           "restart QGIS.").format(names, apt, pip)
        elif conflict:
            text = self.tr("{}: two GDAL libraries in one QGIS can crash it or misread files. Install rasterio "
                           "built on QGIS's GDAL (Debian/Ubuntu: python3-rasterio; Windows: OSGeo4W's "
                           "python3-rasterio; conda: conda-forge rasterio in QGIS's environment) and remove the pip "
                           "wheel (python3 -m pip uninstall rasterio); see the README.").format(conflict)
        elif self.provider is not None and self.provider.load_errors:
            text = self.tr("Some algorithms could not be loaded ({}); see the UAV Mosaic tab of the Log Messages "
                           "panel.").format(", ".join(self.provider.load_errors))
        else:
            return
        QgsMessageLog.logMessage(text, LOG_TAG, Qgis.Warning)
        self.iface.messageBar().pushMessage(LOG_TAG, text, Qgis.Warning, 0)

    @staticmethod
    def gdal_problem() -> Optional[str]:
        """Why rasterio's GDAL differs from the one QGIS's Python bindings (osgeo.gdal) run on, or None."""
        from osgeo import gdal

        return gdal_conflict(gdal.VersionInfo("RELEASE_NAME"), rasterio_gdal_version(), bundled_gdal())
