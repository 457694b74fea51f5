"""uavmosaic:build_orthomosaic: a folder of nadir photos -> georeferenced orthomosaic (core.mosaic)."""
from __future__ import annotations

from pathlib import Path
from typing import Any, Dict, Optional

from qgis.core import (
    QgsProcessingContext,
    QgsProcessingFeedback,
    QgsProcessingOutputFile,
    QgsProcessingOutputHtml,
    QgsProcessingOutputNumber,
    QgsProcessingParameterBoolean,
    QgsProcessingParameterCrs,
    QgsProcessingParameterDefinition,
    QgsProcessingParameterEnum,
    QgsProcessingParameterFile,
    QgsProcessingParameterFileDestination,
    QgsProcessingParameterRasterDestination,
    QgsProcessingParameterString,
    QgsProcessingParameterVectorDestination,
)

from ...core.mosaic.blend import BLENDS
from ...core.mosaic.config import MosaicConfig
from ...core.io.html import html_report_path
from ...core.mosaic.html_report import write_html_report
from ...core.mosaic.pipeline import build_orthomosaic
from ...core.mosaic.seams import SEAM_METHODS
from ...core.mosaic.transforms import MODELS
from ...core.registry import FEATURES
from ..base import GCP_LAYER_HELP, Number, UavAlgorithm, crs_text

DEFAULTS = MosaicConfig(images="", output="")

NUMBERS = (
    Number("NEIGHBOURS", "neighbours", "Sequence neighbours matched (n)", True, 1, 50),
    Number("RATIO", "ratio", "Lowe ratio test threshold", False, 0.3, 0.99, advanced=True),
    Number("RANSAC_PX", "ransac_px", "RANSAC threshold (working-resolution pixels)", False, 0.5, 50.0, advanced=True),
    Number("MEGAPIXELS", "megapixels", "Registration resolution (megapixels)", False, 0.05, 20.0, advanced=True),
    Number("MAX_KEYPOINTS", "max_keypoints", "Keypoints per frame (cap)", True, 100, 50000, advanced=True),
    Number("GPS_SIGMA", "gps_sigma_m", "GPS accuracy when the photos do not state it (m)", False, 0.01, 1000.0,
           advanced=True),
    Number("MAX_TILT", "max_tilt_deg", "Maximum off-nadir gimbal tilt (degrees)", False, 0.0, 90.0, advanced=True),
    Number("FEATHER", "feather_px", "Seam feathering width (pixels)", True, 0, 500, advanced=True),
    Number("HFOV", "hfov_deg", "Horizontal field of view (degrees; instead of EXIF)", False, 1.0, 170.0,
           advanced=True, optional=True),
    Number("HEIGHT", "height_m", "Height above ground (m; instead of XMP RelativeAltitude)", False, 0.1, 20000.0,
           advanced=True, optional=True),
    Number("GSD", "gsd_m", "Output ground sampling distance (m; default: median frame GSD)", False, 0.0001, 1000.0,
           advanced=True, optional=True),
    Number("DISPARITY_PX", "disparity_px", "Disparity filter threshold (working px; 0 = off, empty = automatic)",
           False, 0.0, 1000.0, advanced=True, optional=True),
    Number("GCP_SIGMA", "gcp_sigma_m", "GCP accuracy (m)", False, 0.001, 100.0, advanced=True, optional=True),
)


def beside(output: str, suffix: str) -> str:
    """A companion file next to the mosaic: its name without extension plus suffix."""
    path = Path(output)
    return str(path.with_name(path.stem + suffix))


class BuildOrthomosaic(UavAlgorithm):
    """Incremental similarity/projective mosaicking with GPS-anchored global refinement."""

    NAME = "build_orthomosaic"
    DISPLAY_NAME = "Build orthomosaic"
    GROUP = "mosaicking"
    OUTPUT_STYLES = {"OUTPUT": "mosaic_alpha.qml", "FOOTPRINTS": "footprints_confidence.qml"}
    HELP = {
        "short": "Builds a georeferenced orthomosaic from a folder of nadir drone photos: features "
        "(SIFT/ORB/AKAZE) matched over a window of n neighbours plus GPS-nearest frames of other "
        "lines, ratio test and RANSAC, depth-disparity filtering of off-plane matches, incremental "
        "placement refined by robust least squares with each GPS position weighted by its accuracy, "
        "a bundle adjustment of camera poses over a solved grid of ground heights that also calibrates the "
        "lens when no camera file is given, "
        "seams, gain compensation and feathering. Frames that cannot be used are skipped with the "
        "reason in the log, the footprints layer and the report.",
        "INPUT": "Folder of photos (JPEG/TIFF/PNG), with EXIF GPS and DJI XMP where available. The flight sequence is the order of their EXIF time (file names break ties and serve without it).",
        "CAMERA": "Camera file (UAV Mosaic camera JSON, from the calibration algorithms). Empty: from EXIF.",
        "SELF_CALIBRATION": "Without a camera file, solve the lens in the pose bundle adjustment: focal length, "
        "principal point and radial distortion k1, k2 (and k3, p1, p2 when they cut the residuals by 5 %), "
        "starting from the EXIF camera, held within about 10 % of its focal length; the recorded heights "
        "(XMP RelativeAltitude or HEIGHT) fix the scale. On a single strip the principal point stays at the "
        "image centre: there its offset cannot be told from a GPS bias. Falls back to the EXIF camera, with the "
        "reason in the log and the report, when the solve does not lower the residuals or is poorly determined. Needs "
        "ESTIMATE_TILT (so GLOBAL_REFINEMENT and the similarity model too).",
        "CAMERA_OUT": "Optional camera file (UAV Mosaic JSON) of the self-calibrated camera, for later runs "
        "or the undistortion; written only when self-calibration succeeded.",
        "FEATURES": "Feature detector: SIFT (default, most robust), ORB (fastest) or AKAZE (not in OpenCV 5 "
        "wheels; choosing a detector this Python lacks stops with a message saying so).",
        "MODEL": "Pairwise transform model: similarity keeps distances over long strips ("
        "“Incremental, Orthorectified and Loop-independent Mosaicking of Aerial Images Taken by micro UAVs”), "
        "affine adds shear, projective models tilt but drifts. Only similarity is refined globally: with "
        "affine or projective the frames are chained only, and GLOBAL_REFINEMENT, ESTIMATE_TILT and TERRAIN "
        "are ignored (with a warning).",
        "USE_GPS": "Anchor the mosaic with the photos' GPS; off: GCPs only, or without GCPs a mosaic in metres "
                   "from the recorded height, in a local frame without CRS (pixel units without a height).",
        "GCPS": "Optional GCPs observed in the photos (ODM gcp_list.txt with an optional 8th column 'check', "
        "or a point layer file naming the photo in the fields image, pixel_x, pixel_y, name, role): weighted "
        "constraints of the refinement, so a flight without GPS comes out georeferenced; checkpoints are held "
        "out and their residuals reported. A GCP point layer, with fields picked, can be given instead; the "
        "layer wins when both are given.",
        **GCP_LAYER_HELP,
        "GCP_SIGMA": "Accuracy of the GCP observations in metres (their weight against GPS and matches).",
        "GLOBAL_REFINEMENT": "Refine all frames together by robust least squares (default; similarity model "
        "only); off: the incremental chain only, as a fast preview or to compare with the purely incremental "
        "mosaics of “Incremental, Orthorectified and Loop-independent Mosaicking of "
        "Aerial Images Taken by micro UAVs”, and "
        "ESTIMATE_TILT and TERRAIN are ignored.",
        "ESTIMATE_TILT": "Model each camera's small tilt (planar bundle adjustment of poses) after the "
        "similarity refinement. Needs GLOBAL_REFINEMENT and the similarity model; off: TERRAIN is ignored.",
        "TERRAIN": "Solve a coarse grid of ground heights with the camera poses, so the matched rays meet on "
        "the ground surface rather than a plane, and composite through it (2.5-D orthorectification: removes "
        "the relief displacement of rolling terrain). Needs ESTIMATE_TILT (so GLOBAL_REFINEMENT and the "
        "similarity model too), a calibrated camera (a CAMERA file or a successful SELF_CALIBRATION) and GPS "
        "or GCPs; otherwise the mosaic is planar and a warning says which is missing.",
        "CRS": "Output CRS (projected). Empty: the UTM zone of the photos' GPS centroid.",
        "COG": "Write a Cloud-Optimized GeoTIFF.",
        "SCHEDULER": "Where feature extraction, pair matching and the compositing of output tiles run. Empty "
        "(default): threads in this process. local:N: a dask cluster of N worker processes on this computer, "
        "started and stopped by the run. tcp://host:port: a running dask scheduler, whose workers have the "
        "plugin's parent folder on PYTHONPATH and share the output folder. Placement stays one solve here. "
        "Needs dask.distributed (Debian: python3-dask python3-distributed; pip: dask[distributed]).",
        "NEIGHBOURS": "Each frame is matched with the n frames before and after it (n = 7 in "
        "“A Robust Integrated Approach for Near "
        "Real-Time Seamless Orthomosaic Generation Using Off-the-Shelf UAVs”).",
        "RATIO": "Lowe ratio test: best match distance must be below this fraction of the second best.",
        "RANSAC_PX": "RANSAC inlier threshold in pixels at the registration resolution.",
        "MEGAPIXELS": "Registration resolution; features are found at this size (0.6 MP as OpenCV's stitcher).",
        "MAX_KEYPOINTS": "Maximum keypoints kept per frame, spread over the image (the strongest of each grid cell first).",
        "GPS_SIGMA": "Standard deviation of GPS positions used to weight them, unless the XMP states RTK accuracy.",
        "MAX_TILT": "Frames whose optical axis (XMP gimbal pitch and roll) is tilted more than this from nadir "
        "are skipped as oblique. Tilted frames below it (kites, poles, banking wings) are modelled: the XMP "
        "attitude starts each pose and centres its tilt prior.",
        "FEATHER": "Width of the blending band across seams, in output pixels (multiband: the width of its "
        "coarsest band).",
        "SEAMS_METHOD": "Where seams run: voronoi (default) gives each pixel to the nearest frame centre (fastest, "
        "most accurate, cuts through buildings); graphcut and dp (dynamic programming) move each seam, near the middle "
        "between two camera nadirs, onto the path where the two frames agree in colour, and keep raised "
        "objects (where the frames disagree, or the solved surface stands above the ground) whole in the "
        "frame whose nadir is nearest, so they lean least.",
        "BLEND": "Blending across seams: feather (default, linear mix over the feathering width) or multiband "
        "(Laplacian pyramid: exposure and vignetting steps fade over a wide band, detail stays sharp; slower, and "
        "0.02 m less accurate in the bench town).",
        "DSM": "Optional GeoTIFF of the solved ground surface (metres above the solve's reference plane) at "
        "the seam resolution, in the mosaic's CRS, nodata outside the covered area. Without TERRAIN (or "
        "where it could not be solved) it holds the reference plane (0 m).",
        "HFOV": "Horizontal field of view in degrees, used when no camera file is given.",
        "HEIGHT": "Flying height above ground in metres, overriding the XMP RelativeAltitude.",
        "GSD": "Output pixel size in metres; empty: the median frame GSD.",
        "DISPARITY_PX": "Depth-disparity filter: matches whose residual after a first fit exceeds this are "
        "removed as off-plane features (roofs, walls) before refitting, and matches explained as parallax of "
        "raised objects no longer count against a pair's confidence; empty: 3 x the median residual of the "
        "first fit (between 1 px and the RANSAC threshold); 0: off.",
        "OUTPUT": "Orthomosaic GeoTIFF (RGB + alpha, tiled, compressed, with overviews).",
        "FOOTPRINTS": "Frame footprints (GeoPackage, Shapefile or GeoJSON, by the extension): file, placed, "
        "reason, inliers, confidence, residual. Empty: <mosaic>_footprints.gpkg beside the mosaic.",
        "SEAMS": "Seam lines between frames (GeoPackage).",
        "REPORT": "Run report (JSON): per-frame transforms and figures, pairs, timings. Empty: <mosaic>.json "
        "beside the mosaic.",
        "CONFIDENCE": "Pairwise confidence matrix (CSV) written beside the mosaic.",
        "DISPARITY_MAP": "Optional false-colour disparity map (R = dx, G = |d|, B = dy) as GeoTIFF.",
        "HTML_REPORT": "Quality report (HTML, written next to the mosaic as name_report.html, shown in the "
        "Results Viewer): overview, frames placed and skipped with reasons, overlap map, GPS against solved "
        "positions, residual histogram, GCP table, camera, GSD, area and timings.",
        "PLACED": "Number of frames placed in the mosaic.",
        "SKIPPED": "Number of frames skipped (see the report for reasons).",
    }

    def initAlgorithm(self, config: Optional[Dict[str, Any]] = None) -> None:  # noqa: N802
        """Declare parameters (defaults from MosaicConfig) and outputs."""
        self.addParameter(QgsProcessingParameterFile("INPUT", self.tr("Photos folder"),
                                                     QgsProcessingParameterFile.Folder))
        self.addParameter(QgsProcessingParameterFile("CAMERA", self.tr("Camera file"), extension="json",
                                                     optional=True))
        self.addParameter(QgsProcessingParameterEnum("FEATURES", self.tr("Features"),
                                                     [m.upper() for m in FEATURES.names()],
                                                     defaultValue=FEATURES.names().index(FEATURES.default)))
        self.addParameter(QgsProcessingParameterEnum("MODEL", self.tr("Transform model"),
                                                     [self.tr(m) for m in MODELS.names()],
                                                     defaultValue=MODELS.names().index(MODELS.default)))
        self.addParameter(QgsProcessingParameterBoolean("USE_GPS", self.tr("Use GPS"), True))
        self.addParameter(QgsProcessingParameterFile("GCPS", self.tr("GCP observations"), optional=True,
                                                     fileFilter=self.tr("GCP files (*.txt *.points *.gpkg)")))
        self.add_gcp_layer_parameters()
        for key, label in (("GLOBAL_REFINEMENT", "Global refinement"), ("ESTIMATE_TILT", "Estimate camera tilt"),
                           ("TERRAIN", "Model terrain relief"), ("SELF_CALIBRATION", "Self-calibrate the lens")):
            p = QgsProcessingParameterBoolean(key, self.tr(label), True)
            p.setFlags(p.flags() | QgsProcessingParameterDefinition.FlagAdvanced)
            self.addParameter(p)
        self.addParameter(QgsProcessingParameterCrs("CRS", self.tr("Output CRS"), optional=True))
        for number in NUMBERS:
            self.addParameter(self.number_parameter(number, None if number.optional else getattr(DEFAULTS, number.field)))
        for key, label, table in (("SEAMS_METHOD", "Seam lines method", SEAM_METHODS), ("BLEND", "Blending", BLENDS)):
            p = QgsProcessingParameterEnum(key, self.tr(label), [self.tr(m) for m in table.names()],
                                           defaultValue=table.names().index(table.default))
            p.setFlags(p.flags() | QgsProcessingParameterDefinition.FlagAdvanced)
            self.addParameter(p)
        self.addParameter(QgsProcessingParameterBoolean("COG", self.tr("Cloud-Optimized GeoTIFF"), False))
        scheduler = QgsProcessingParameterString("SCHEDULER", self.tr("Scheduler (empty, local:N or tcp://host:port)"),
                                                 DEFAULTS.scheduler, optional=True)
        scheduler.setFlags(scheduler.flags() | QgsProcessingParameterDefinition.FlagAdvanced)
        self.addParameter(scheduler)
        self.addParameter(QgsProcessingParameterRasterDestination("OUTPUT", self.tr("Orthomosaic")))
        self.addParameter(QgsProcessingParameterVectorDestination("FOOTPRINTS", self.tr("Frame footprints"),
                                                                  optional=True))
        self.addParameter(QgsProcessingParameterVectorDestination("SEAMS", self.tr("Seam lines"), optional=True,
                                                                  createByDefault=False))
        self.addParameter(QgsProcessingParameterFileDestination("REPORT", self.tr("Report"),
                                                                self.tr("JSON files (*.json)"), optional=True))
        self.addParameter(QgsProcessingParameterRasterDestination("DISPARITY_MAP", self.tr("Disparity map"),
                                                                  optional=True, createByDefault=False))
        self.addParameter(QgsProcessingParameterRasterDestination("DSM", self.tr("Surface heights (DSM)"),
                                                                  optional=True, createByDefault=False))
        self.addParameter(QgsProcessingParameterFileDestination("CAMERA_OUT", self.tr("Solved camera file"),
                                                                self.tr("JSON files (*.json)"), optional=True,
                                                                createByDefault=False))
        self.addOutput(QgsProcessingOutputFile("CONFIDENCE", self.tr("Confidence matrix")))
        self.addOutput(QgsProcessingOutputHtml("HTML_REPORT", self.tr("Quality report")))
        self.addOutput(QgsProcessingOutputNumber("PLACED", self.tr("Frames placed")))
        self.addOutput(QgsProcessingOutputNumber("SKIPPED", self.tr("Frames skipped")))

    def mosaic_config(self, parameters: Dict[str, Any], context: QgsProcessingContext,
                      feedback: Optional[QgsProcessingFeedback] = None) -> MosaicConfig:
        """The MosaicConfig the parameters describe (checked by MosaicConfig before any photo is read); a GCP
        point layer is handed over as a file with the core's field names."""
        crs = self.parameterAsCrs(parameters, "CRS", context)
        numbers = {k: v for k, v in self.number_values(NUMBERS, parameters, context).items() if v is not None}

        def flag(key: str) -> bool:
            return self.parameterAsBoolean(parameters, key, context)

        def optional_output(key: str) -> Optional[str]:
            return self.parameterAsOutputLayer(parameters, key, context) or None

        output = self.parameterAsOutputLayer(parameters, "OUTPUT", context)
        return MosaicConfig(
            images=self.parameterAsFile(parameters, "INPUT", context),
            output=output,
            camera_file=self.parameterAsFile(parameters, "CAMERA", context) or None,
            gcp_file=self.gcp_layer_file(parameters, context, feedback) or self.parameterAsFile(parameters, "GCPS",
                                                                                              context) or None,
            method=FEATURES.names()[self.parameterAsEnum(parameters, "FEATURES", context)],
            model=MODELS.names()[self.parameterAsEnum(parameters, "MODEL", context)],
            seams_method=SEAM_METHODS.names()[self.parameterAsEnum(parameters, "SEAMS_METHOD", context)],
            blend=BLENDS.names()[self.parameterAsEnum(parameters, "BLEND", context)],
            use_gps=flag("USE_GPS"), global_refinement=flag("GLOBAL_REFINEMENT"), estimate_tilt=flag("ESTIMATE_TILT"),
            terrain=flag("TERRAIN"), self_calibration=flag("SELF_CALIBRATION"), cog=flag("COG"), crs=crs_text(crs),
            camera_out=self.parameterAsFileOutput(parameters, "CAMERA_OUT", context) or None,
            footprints=optional_output("FOOTPRINTS") or beside(output, "_footprints.gpkg"), seams=optional_output("SEAMS"),
            report=self.parameterAsFileOutput(parameters, "REPORT", context) or None,
            disparity_map=optional_output("DISPARITY_MAP"), dsm=optional_output("DSM"),
            scheduler=self.parameterAsString(parameters, "SCHEDULER", context).strip(), **numbers)

    def processAlgorithm(self, parameters: Dict[str, Any], context: QgsProcessingContext,  # noqa: N802
                         feedback: QgsProcessingFeedback) -> Dict[str, Any]:
        """Parameters -> MosaicConfig -> core build_orthomosaic -> outputs."""
        config = self.run_core(feedback, self.mosaic_config, parameters, context, feedback)
        result = self.run_core(feedback, build_orthomosaic, config, self.monitor(feedback))
        if result is None:
            return {}
        html = self.run_core(feedback, write_html_report, result.report, result.output,
                             html_report_path(result.output))
        out = {"OUTPUT": result.output, "FOOTPRINTS": result.footprints, "REPORT": result.report,
               "CONFIDENCE": result.confidence_csv, "HTML_REPORT": str(html), "PLACED": result.placed,
               "SKIPPED": result.skipped}
        if result.seams:
            out["SEAMS"] = result.seams
        if result.disparity_map:
            out["DISPARITY_MAP"] = result.disparity_map
        if result.dsm:
            out["DSM"] = result.dsm
        if result.camera_out:
            out["CAMERA_OUT"] = result.camera_out
        return out
