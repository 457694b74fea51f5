"""Regenerate the QML styles of styles/ with PyQGIS (run with Debian's python3; the .qml files are committed).

    QT_QPA_PLATFORM=offscreen python3 styles/build_styles.py
"""
from __future__ import annotations

import sys
import tempfile
from pathlib import Path
from typing import Callable, Dict, Sequence, Tuple

from osgeo import gdal
from qgis.core import (
    QgsApplication,
    QgsArrowSymbolLayer,
    QgsCategorizedSymbolRenderer,
    QgsFillSymbol,
    QgsGraduatedSymbolRenderer,
    QgsLineSymbol,
    QgsMapLayer,
    QgsMarkerSymbol,
    QgsMultiBandColorRenderer,
    QgsPalLayerSettings,
    QgsRasterLayer,
    QgsRendererCategory,
    QgsRendererRange,
    QgsSingleSymbolRenderer,
    QgsTextBufferSettings,
    QgsTextFormat,
    QgsVectorLayer,
    QgsVectorLayerSimpleLabeling,
)
from qgis.PyQt.QtGui import QColor

HERE = Path(__file__).resolve().parent
GREEN_TO_RED = ("#1a9641", "#a6d96a", "#ffffbf", "#fdae61", "#f46d43", "#d7191c")


def labels(field: str, size: float = 8.0) -> QgsVectorLayerSimpleLabeling:
    """Labels of `field`, buffered white so they read over imagery."""
    settings = QgsPalLayerSettings()
    settings.fieldName = field
    text = QgsTextFormat()
    text.setSize(size)
    buffer = QgsTextBufferSettings()
    buffer.setEnabled(True)
    buffer.setSize(0.8)
    text.setBuffer(buffer)
    settings.setFormat(text)
    return QgsVectorLayerSimpleLabeling(settings)


def graduated(field: str, bounds: Sequence[Tuple[float, float, str]], symbol: Callable[[str], object]):
    """Graduated renderer on `field` with fixed classes (lower, upper, colour); labels show the range."""
    ranges = [QgsRendererRange(low, high, symbol(colour), f"{low:g} - {high:g}" if high < 1e9 else f"> {low:g}")
              for low, high, colour in bounds]
    return QgsGraduatedSymbolRenderer(field, ranges)


def arrow(colour: str) -> QgsLineSymbol:
    """Straight arrow from the line's first to its last vertex."""
    layer = QgsArrowSymbolLayer()
    layer.setColor(QColor(colour))
    layer.setArrowWidth(0.6)
    layer.setArrowStartWidth(0.6)
    layer.setHeadLength(2.5)
    layer.setHeadThickness(1.5)
    layer.setIsCurved(False)
    symbol = QgsLineSymbol()
    symbol.changeSymbolLayer(0, layer)
    return symbol


def footprints() -> QgsVectorLayer:
    """Frame footprints coloured by registration confidence (Brown-Lowe n_in / (8 + 0.3 n_m); > 1 is a sure match)."""
    layer = QgsVectorLayer("Polygon?field=file:string&field=confidence:double", "footprints", "memory")

    def fill(colour: str) -> QgsFillSymbol:
        return QgsFillSymbol.createSimple({"color": colour + "40", "outline_color": colour, "outline_width": "0.5"})

    layer.setRenderer(graduated("confidence", ((0.0, 0.5, "#d7191c"), (0.5, 1.0, "#fdae61"),
                                               (1.0, 2.0, "#a6d96a"), (2.0, 1e12, "#1a9641")), fill))
    return layer


def gcps() -> QgsVectorLayer:
    """GCPs as crosses coloured green to red by residual (map units), labelled with their name."""
    layer = QgsVectorLayer("Point?field=name:string&field=residual:double", "gcps", "memory")

    def marker(colour: str) -> QgsMarkerSymbol:
        return QgsMarkerSymbol.createSimple({"name": "cross2", "size": "4", "color": colour,
                                             "outline_color": colour, "outline_width": "0.7"})

    bounds = (0.0, 0.05, 0.1, 0.25, 0.5, 1.0, 1e12)
    layer.setRenderer(graduated("residual", tuple(zip(bounds[:-1], bounds[1:], GREEN_TO_RED)), marker))
    layer.setLabeling(labels("name"))
    layer.setLabelsEnabled(True)
    return layer


def arrows() -> QgsVectorLayer:
    """Displacement arrows: red for consistent measurements, grey for outliers (inlier = 0)."""
    layer = QgsVectorLayer("LineString?field=inlier:integer&field=length:double", "arrows", "memory")
    layer.setRenderer(QgsCategorizedSymbolRenderer("inlier", [
        QgsRendererCategory(1, arrow("#d7191c"), "inlier"), QgsRendererCategory(0, arrow("#969696"), "outlier")]))
    return layer


def track() -> QgsVectorLayer:
    """Flight track lines by kind: filtered (blue), smoothed (green), visual odometry only (dashed orange)."""
    layer = QgsVectorLayer("LineString?field=kind:string", "track", "memory")

    def line(colour: str, style: str = "solid") -> QgsLineSymbol:
        return QgsLineSymbol.createSimple({"line_color": colour, "line_width": "0.8", "line_style": style})

    layer.setRenderer(QgsCategorizedSymbolRenderer("kind", [
        QgsRendererCategory("filtered", line("#2b83ba"), "filtered"),
        QgsRendererCategory("smoothed", line("#1a9641"), "smoothed"),
        QgsRendererCategory("vo_only", line("#fdae61", "dash"), "visual odometry only")]))
    return layer


def track_frames() -> QgsVectorLayer:
    """Tracked frame positions: dark blue where a map fix was used, light blue for odometry only."""
    layer = QgsVectorLayer("Point?field=fix_used:integer&field=frame:integer", "frames", "memory")

    def dot(colour: str, size: str) -> QgsMarkerSymbol:
        return QgsMarkerSymbol.createSimple({"name": "circle", "size": size, "color": colour,
                                             "outline_color": "#ffffff", "outline_width": "0.2"})

    layer.setRenderer(QgsCategorizedSymbolRenderer("fix_used", [
        QgsRendererCategory(1, dot("#08306b", "2.4"), "map fix"), QgsRendererCategory(0, dot("#6baed6", "1.6"), "odometry")]))
    return layer


def checkpoints() -> QgsVectorLayer:
    """Ground checkpoints as labelled magenta triangles."""
    layer = QgsVectorLayer("Point?field=name:string", "checkpoints", "memory")
    symbol = QgsMarkerSymbol.createSimple({"name": "triangle", "size": "3.5", "color": "#e7298a",
                                           "outline_color": "#ffffff", "outline_width": "0.3"})
    layer.setRenderer(QgsSingleSymbolRenderer(symbol))
    layer.setLabeling(labels("name"))
    layer.setLabelsEnabled(True)
    return layer


def mosaic(folder: Path) -> QgsRasterLayer:
    """RGB + alpha orthomosaic: bands 1-3 as colour, band 4 as transparency (no stretch on 8-bit data)."""
    path = str(folder / "rgba.tif")
    dataset = gdal.GetDriverByName("GTiff").Create(path, 4, 4, 4, gdal.GDT_Byte)
    dataset.SetGeoTransform((0.0, 1.0, 0.0, 4.0, 0.0, -1.0))
    dataset = None
    layer = QgsRasterLayer(path, "mosaic", "gdal")
    renderer = QgsMultiBandColorRenderer(layer.dataProvider(), 1, 2, 3)
    renderer.setAlphaBand(4)
    layer.setRenderer(renderer)
    return layer


def main() -> int:
    """Write every style next to this script."""
    app = QgsApplication([], False)
    app.initQgis()
    with tempfile.TemporaryDirectory() as tmp:
        layers: Dict[str, QgsMapLayer] = {
            "mosaic_alpha": mosaic(Path(tmp)), "footprints_confidence": footprints(), "gcps_residual": gcps(),
            "displacement_arrows": arrows(), "flight_track": track(), "flight_frames": track_frames(),
            "checkpoints": checkpoints(),
        }
        for name, layer in layers.items():
            message, ok = layer.saveNamedStyle(str(HERE / f"{name}.qml"))
            print(name, "ok" if ok else message)
        layers.clear()
    app.exitQgis()
    return 0


if __name__ == "__main__":
    sys.exit(main())
