"""QML styles applied to algorithm outputs when the toolbox, a model or runAndLoadResults loads them.

An algorithm declares OUTPUT_STYLES = {output_key: "name.qml"} (files in styles/); UavAlgorithm's
postProcessAlgorithm calls apply_output_styles, which attaches a QmlStyle post-processor to every
layer the run will load whose output key has a style.
"""
from __future__ import annotations

from pathlib import Path
from typing import List, Mapping

from qgis.core import (
    QgsMapLayer,
    QgsProcessingContext,
    QgsProcessingFeedback,
    QgsProcessingLayerPostProcessorInterface,
)
from qgis.PyQt import sip
from qgis.PyQt.QtCore import QCoreApplication

STYLES_DIR = Path(__file__).resolve().parent.parent / "styles"


def style_path(name: str) -> Path:
    """Path of a bundled style file (styles/<name>)."""
    return STYLES_DIR / name


class QmlStyle(QgsProcessingLayerPostProcessorInterface):
    """Loads one QML file into a layer after QGIS adds it to the project."""

    def __init__(self, qml: Path) -> None:
        super().__init__()
        self.qml = qml

    def postProcessLayer(self, layer: QgsMapLayer, context: QgsProcessingContext,  # noqa: N802
                         feedback: QgsProcessingFeedback) -> None:
        """Apply the style; a style that does not fit the layer is reported, never fatal."""
        message, ok = layer.loadNamedStyle(str(self.qml))
        if not ok and feedback is not None:
            text = QCoreApplication.translate("UavAlgorithm", "Could not apply style {} to {}: {}")
            feedback.pushWarning(text.format(self.qml.name, layer.name(), message))
        layer.triggerRepaint()


# The context deletes its post-processors with the run, but the Python side must stay referenced
# until then: keep each one here, dropping those whose C++ object is gone.
_LIVE: List[QmlStyle] = []


def styler(name: str) -> QmlStyle:
    """A new post-processor applying styles/<name>, kept alive until its context deletes it."""
    _LIVE[:] = [processor for processor in _LIVE if not sip.isdeleted(processor)]
    processor = QmlStyle(style_path(name))
    _LIVE.append(processor)
    return processor


def apply_output_styles(context: QgsProcessingContext, styles: Mapping[str, str]) -> List[str]:
    """Attach styles to the layers the run loads on completion, by output key; returns the paths styled.

    Layers that already have a post-processor (an algorithm's own styling) are left alone.
    """
    styled: List[str] = []
    if not styles:
        return styled
    for path, details in context.layersToLoadOnCompletion().items():
        name = styles.get(details.outputName)
        if name and details.postProcessor() is None and style_path(name).is_file():
            context.layerToLoadOnCompletionDetails(path).setPostProcessor(styler(name))
            styled.append(path)
    return styled
