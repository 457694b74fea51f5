"""uavmosaic:live_mosaic: photos arriving in a folder -> a preview growing during the flight, then the
orthomosaic of build_orthomosaic on the photos received (core.mosaic.live)."""
from __future__ import annotations

from dataclasses import fields
from typing import Any, Dict, Optional

from qgis.core import (
    QgsProcessingContext,
    QgsProcessingFeedback,
    QgsProcessingParameterDefinition,
    QgsProcessingParameterFileDestination,
    QgsProcessingParameterNumber,
)

from ...core.io.html import html_report_path
from ...core.mosaic.html_report import write_html_report
from ...core.mosaic.live import LiveConfig, LiveStatus, run_live
from .build_orthomosaic import BuildOrthomosaic

LIVE_DEFAULTS = {f.name: f.default for f in fields(LiveConfig)}


class LiveMosaic(BuildOrthomosaic):
    """The build_orthomosaic parameters, plus the preview and when to stop."""

    NAME = "live_mosaic"
    DISPLAY_NAME = "Live orthomosaic (photos arriving)"
    OUTPUT_STYLES = {"OUTPUT": "mosaic_alpha.qml", "FOOTPRINTS": "footprints_confidence.qml"}
    HELP = {
        **BuildOrthomosaic.HELP,
        "short": "Grows an orthomosaic while the photos arrive in a folder (a drone's downlink, a card reader): "
        "each photo, once its size has been stable for half a second, gets its features, is matched with the "
        "recent and the GPS-near earlier frames, placed, and composited into a preview QGIS can show during "
        "the flight; every REFINE_EVERY placed frames the last 40 frames are refined together (older frames stay "
        "where they are) and the preview tiles of frames that moved are redrawn. Temporary names (*.part, *.tmp), hidden files, non-photos and "
        "duplicates are left out, and undecodable photos skipped, each with the reason in the log and the "
        "report; a photo without an overlapping neighbour yet waits for a later one. When no photo has "
        "arrived for IDLE_TIMEOUT seconds, or on cancel, the final mosaic, footprints and report are written "
        "by the same stages as Build orthomosaic on the photos received.",
        "INPUT": "Folder the photos arrive in (JPEG/TIFF/PNG, with EXIF GPS and DJI XMP where available). "
        "Photos already there are taken first, in name order.",
        "PREVIEW": "Preview raster (GDAL VRT of one GeoTIFF tile per frame, in the mosaic's CRS, at 4 times the "
        "frame GSD), rewritten after every update; its frame footprints are beside it as "
        "<preview>_footprints.gpkg. Empty: <mosaic>_preview.vrt beside the mosaic.",
        "IDLE_TIMEOUT": "The run ends when no photo has arrived for this many seconds; the final mosaic is "
        "then written.",
        "REFINE_EVERY": "Refine the placement of the last 40 frames together (the global least-squares refinement "
        "of Build orthomosaic, without tilt; older frames stay where they are) every this many newly placed "
        "frames; the final mosaic refines all frames.",
    }

    def initAlgorithm(self, config: Optional[Dict[str, Any]] = None) -> None:  # noqa: N802
        """The build_orthomosaic parameters, the preview destination, IDLE_TIMEOUT and REFINE_EVERY."""
        super().initAlgorithm(config)
        self.addParameter(QgsProcessingParameterFileDestination("PREVIEW", self.tr("Live preview"),
                                                                self.tr("GDAL VRT files (*.vrt)"), optional=True))
        self.addParameter(QgsProcessingParameterNumber("IDLE_TIMEOUT", self.tr("End after no photo for (seconds)"),
                                                       QgsProcessingParameterNumber.Double, LIVE_DEFAULTS["idle_timeout_s"], False, 0.5,
                                                       86400.0))
        refine = QgsProcessingParameterNumber("REFINE_EVERY", self.tr("Refine every (frames)"),
                                              QgsProcessingParameterNumber.Integer, LIVE_DEFAULTS["refine_every"], False, 1,
                                              10000)
        refine.setFlags(refine.flags() | QgsProcessingParameterDefinition.FlagAdvanced)
        self.addParameter(refine)

    def status_text(self, status: LiveStatus) -> str:
        """The progress text: photos received, placed, waiting and skipped."""
        return self.tr("{} photos received: {} placed, {} waiting for a neighbour, {} skipped; last {}").format(
            status.received, status.placed, status.waiting, status.skipped, status.last)

    def processAlgorithm(self, parameters: Dict[str, Any], context: QgsProcessingContext,  # noqa: N802
                         feedback: QgsProcessingFeedback) -> Dict[str, Any]:
        """Parameters -> LiveConfig -> core run_live (until idle or cancel) -> outputs."""
        mosaic = self.run_core(feedback, self.mosaic_config, parameters, context, feedback)
        live = self.make_config(LiveConfig, mosaic,
                                self.parameterAsFileOutput(parameters, "PREVIEW", context) or None,
                                self.parameterAsDouble(parameters, "IDLE_TIMEOUT", context),
                                self.parameterAsInt(parameters, "REFINE_EVERY", context))
        feedback.pushInfo(self.tr("Watching {} for photos; preview {}").format(mosaic.images, live.preview_path))

        provider = self.provider()
        layers = provider.live_preview if provider is not None else None  # set by the plugin in the desktop

        def on_update(status: LiveStatus) -> None:
            feedback.setProgressText(self.status_text(status))
            if layers is not None and live.preview_path.is_file():
                layers.updated.emit(str(live.preview_path), str(live.preview_footprints))

        done = self.run_core(feedback, run_live, live, self.monitor(feedback), on_update)
        if done is None:
            return {}
        result = done.mosaic
        feedback.pushInfo(self.tr("{} photos received, {} files left out, {} refinements during the flight").format(
            len(done.received), len(done.ignored), done.refinements))
        html = self.run_core(feedback, write_html_report, result.report, result.output, html_report_path(result.output))
        return {"OUTPUT": result.output, "FOOTPRINTS": result.footprints, "REPORT": result.report,
                "CONFIDENCE": result.confidence_csv, "HTML_REPORT": str(html), "PLACED": result.placed,
                "SKIPPED": result.skipped, "PREVIEW": done.preview}
