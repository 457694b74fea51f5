"""Parameters of one orthomosaic run, checked when built: a bad value fails before any photo is read."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Optional, Tuple

from pyproj import CRS
from pyproj.exceptions import CRSError

from ..errors import InputError
from ..registry import FEATURES
from .blend import BLENDS
from .cluster import parse_scheduler
from .frames import MAX_TILT
from .gains import GAINS
from .matching import MatchConfig
from .seams import SEAM_METHODS
from .transforms import MODELS


UNKNOWN_LENS_RANSAC = 2.0  # pairs are verified within this many times RANSAC_PX while the lens is unknown


def _check(ok: bool, name: str, value: object, want: str) -> None:
    if not ok:
        raise InputError(f"{name} must be {want}, got {value!r}")


@dataclass(frozen=True)
class MosaicConfig:
    """Parameters of one orthomosaic run (defaults follow papers 000/002).

    Dependencies: `estimate_tilt` needs `global_refinement` and the similarity model;
    `self_calibration` (without a camera file) and `terrain` need `estimate_tilt` (so both of those
    too) and GPS or GCPs; `terrain` needs a camera file or a successful self-calibration."""

    images: str
    output: str
    camera_file: Optional[str] = None
    hfov_deg: Optional[float] = None
    method: str = "sift"
    megapixels: float = 0.6
    max_keypoints: int = 2000
    neighbours: int = 7
    ratio: float = 0.75
    model: str = "similarity"
    ransac_px: float = 3.0
    disparity_px: Optional[float] = None
    gps_sigma_m: float = 2.0
    use_gps: bool = True
    gcp_file: Optional[str] = None
    gcp_sigma_m: float = 0.05
    global_refinement: bool = True
    estimate_tilt: bool = True
    terrain: bool = True
    self_calibration: bool = True
    height_sigma_m: float = 1.0
    attitude_sigma_deg: float = 2.0  # error of the XMP gimbal pitch/roll, the tilt prior's sigma
    free_tilt_sigma_deg: float = 25.0  # tilt prior about nadir of frames without XMP attitude
    camera_out: Optional[str] = None
    height_m: Optional[float] = None
    max_tilt_deg: float = MAX_TILT
    gsd_m: Optional[float] = None
    crs: Optional[str] = None
    feather_px: int = 24
    gain_compensation: bool = True
    gains: str = GAINS.default
    seams_method: str = SEAM_METHODS.default
    blend: str = BLENDS.default
    cog: bool = False
    footprints: Optional[str] = None
    seams: Optional[str] = None
    report: Optional[str] = None
    confidence_csv: Optional[str] = None
    disparity_map: Optional[str] = None
    dsm: Optional[str] = None
    min_sharpness_ratio: float = 0.2
    workers: int = 2
    scheduler: str = ""  # "" (threads here), "local:N" or "tcp://host:port" (cluster.parse_scheduler)

    def __post_init__(self) -> None:
        """Every choice known and available, every number in range, the output CRS projected."""
        MODELS.validate(self.model)
        FEATURES.validate(self.method)
        SEAM_METHODS.validate(self.seams_method)
        BLENDS.validate(self.blend)
        GAINS.validate(self.gains)
        _check(self.megapixels > 0, "registration megapixels", self.megapixels, "positive")
        _check(self.max_keypoints >= 1, "keypoints per frame", self.max_keypoints, "at least 1")
        _check(self.neighbours >= 1, "sequence neighbours", self.neighbours, "at least 1")
        _check(0 < self.ratio < 1, "ratio test threshold", self.ratio, "between 0 and 1")
        _check(self.ransac_px > 0, "RANSAC threshold", self.ransac_px, "positive (pixels)")
        _check(self.disparity_px is None or self.disparity_px >= 0, "disparity threshold", self.disparity_px,
               "0 (off), positive or empty (automatic)")
        _check(self.gps_sigma_m > 0, "GPS accuracy", self.gps_sigma_m, "positive (m)")
        _check(self.gcp_sigma_m > 0, "GCP accuracy", self.gcp_sigma_m, "positive (m)")
        _check(self.height_sigma_m > 0, "recorded height accuracy", self.height_sigma_m, "positive (m)")
        _check(self.attitude_sigma_deg > 0, "XMP attitude accuracy", self.attitude_sigma_deg, "positive (degrees)")
        _check(self.free_tilt_sigma_deg > 0, "tilt prior without XMP attitude", self.free_tilt_sigma_deg,
               "positive (degrees)")
        _check(self.hfov_deg is None or 0 < self.hfov_deg < 180, "horizontal field of view", self.hfov_deg,
               "between 0 and 180 degrees")
        _check(self.height_m is None or self.height_m > 0, "height above ground", self.height_m, "positive (m)")
        _check(0 <= self.max_tilt_deg <= 90, "maximum tilt", self.max_tilt_deg, "between 0 and 90 degrees")
        _check(self.gsd_m is None or self.gsd_m > 0, "output GSD", self.gsd_m, "positive (m)")
        _check(self.feather_px >= 0, "feathering width", self.feather_px, "0 or more pixels")
        _check(self.min_sharpness_ratio >= 0, "minimum sharpness ratio", self.min_sharpness_ratio, "0 or more")
        _check(self.workers >= 1, "workers", self.workers, "at least 1")
        parse_scheduler(self.scheduler)
        self.output_crs()

    @property
    def solves_lens(self) -> bool:
        """Whether the pose adjustment solves the camera (no camera file, self-calibration in effect)."""
        return (self.self_calibration and self.camera_file is None and self.estimate_tilt and self.global_refinement
                and self.model == "similarity")

    def match_config(self) -> MatchConfig:
        """Pair matching settings. While the lens is unknown, pairs are verified within twice RANSAC_PX
        (held to RANSAC_PX again if self-calibration falls back):
        the similarity fit of raw pixels leaves the unmodelled distortion at the frame edges, where the
        overlap of side lines lies (k1 = -0.12 lost 35 of 94 cross-line pairs at 3 px), and the bundle
        adjustment's lens then accounts for it (OpenSfM verifies against a fundamental matrix within
        0.4 % of the image width: 6 px at 1600)."""
        loose = UNKNOWN_LENS_RANSAC if self.solves_lens else 1.0
        return MatchConfig(self.model, self.neighbours, self.ratio, self.ransac_px * loose, self.disparity_px,
                           method=self.method)

    def output_crs(self) -> Optional[CRS]:
        """The user's output CRS (None: from the photos' GPS); InputError unless projected."""
        if not self.crs:
            return None
        try:
            crs = CRS.from_user_input(self.crs)
        except CRSError as exc:
            raise InputError(f"output CRS {self.crs!r} is not a CRS ({exc})") from None
        if not crs.is_projected:
            raise InputError(f"output CRS {self.crs} is not projected (metres needed)")
        return crs

    def ignored_options(self) -> Tuple[str, ...]:
        """Why options that cannot take effect with the others are dropped (one message each)."""
        out = []
        needs = [why for ok, why in ((self.model == "similarity", f"the similarity model (MODEL is {self.model})"),
                                     (self.global_refinement, "GLOBAL_REFINEMENT")) if not ok]
        if self.estimate_tilt and needs:
            out.append(f"ESTIMATE_TILT is ignored: it needs {' and '.join(needs)}")
        lacking = needs + ([] if self.estimate_tilt else ["ESTIMATE_TILT"])
        if self.self_calibration and self.camera_file is None and lacking:
            out.append("SELF_CALIBRATION is ignored: the camera is solved in the pose adjustment, which needs "
                       f"{' and '.join(lacking)}")
        if self.terrain:
            if not self.estimate_tilt:
                needs.append("ESTIMATE_TILT (the ground heights are solved with the camera poses)")
            if self.camera_file is None and not self.self_calibration:
                needs.append("a calibrated camera (a CAMERA file or SELF_CALIBRATION; with EXIF intrinsics "
                             "the unmodelled lens distortion would bend the ground into a dome)")
            if needs:
                out.append(f"TERRAIN is ignored, the mosaic is planar: it needs {' and '.join(needs)}")
        return tuple(out)
