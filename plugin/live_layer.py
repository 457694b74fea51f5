"""The live preview in the QGIS desktop: the preview VRT and its footprints are added to the project at
the first update of a live_mosaic run, and re-read and repainted after every later one.

live_mosaic runs in a Processing task thread; project and layers belong to the main thread. The
algorithm calls `LivePreviewLayers.updated.emit(vrt, footprints)` from its thread and Qt queues the call
to `show` in the main thread."""
from __future__ import annotations

from pathlib import Path
from typing import Dict

from qgis.core import QgsFillSymbol, QgsMapLayer, QgsProject, QgsRasterLayer, QgsVectorLayer
from qgis.PyQt.QtCore import QCoreApplication, QObject, pyqtSignal


class LivePreviewLayers(QObject):
    """Preview layers of the live runs of this desktop session, by file."""

    updated = pyqtSignal(str, str)  # preview VRT, preview footprints (GeoPackage)

    def __init__(self, project: QgsProject) -> None:
        super().__init__()
        self.project = project
        self.layers: Dict[str, str] = {}  # file -> layer id
        self.updated.connect(self.show)

    def show(self, preview: str, footprints: str) -> None:
        """Add the layers of these files (footprints above the preview), or re-read and repaint them."""
        for path, make in ((preview, self._raster), (footprints, self._vector)):
            if not Path(path).is_file():
                continue
            layer = self.project.mapLayer(self.layers.get(path, ""))
            if layer is None:
                layer = make(path)
                if not layer.isValid():
                    continue
                self.project.addMapLayer(layer)
                self.layers[path] = layer.id()
            else:
                self.refresh(layer)

    def _raster(self, path: str) -> QgsRasterLayer:
        return QgsRasterLayer(path, QCoreApplication.translate("LivePreviewLayers", "Live preview"), "gdal")

    def _vector(self, path: str) -> QgsVectorLayer:
        """The footprints as outlines, so the preview shows through them."""
        layer = QgsVectorLayer(path, QCoreApplication.translate("LivePreviewLayers", "Live footprints"), "ogr")
        if layer.isValid():
            layer.renderer().setSymbol(QgsFillSymbol.createSimple(
                {"color": "0,0,0,0", "outline_color": "255,170,0,255", "outline_width": "0.5"}))
        return layer

    @staticmethod
    def refresh(layer: QgsMapLayer) -> None:
        """Re-open the layer's file (the VRT lists new tiles, the footprints new frames) and repaint it."""
        layer.dataProvider().reloadData()
        if isinstance(layer, QgsVectorLayer):
            layer.updateExtents()
        else:
            layer.setExtent(layer.dataProvider().extent())
        layer.triggerRepaint()
