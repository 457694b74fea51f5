"""Flights that used to fail or go wrong without a word: hazy (low-contrast) photos, and lines that
the usual pair radius leaves apart (both stacks; the written raster against the simulator's truth)."""
from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np
import pytest

from uavmosaic.core import simulation as sim
from uavmosaic.core.camera.model import Camera
from uavmosaic.core.georef.quality import raster_accuracy
from uavmosaic.core.mosaic import features
from uavmosaic.core.mosaic.config import MosaicConfig
from uavmosaic.core.mosaic.matching import bridge_pairs
from uavmosaic.core.mosaic.pipeline import build_orthomosaic
from uavmosaic.core.registry import detector
from uavmosaic.core.simulation.jpeg import drop_xmp, segments

HAZE = 0.4  # contrast left: haze, overcast light or a dull field


def hazy(path: Path, contrast: float = HAZE) -> None:
    """The photo with its contrast cut to `contrast` about its mean, its EXIF and XMP kept."""
    img = cv2.imread(str(path), cv2.IMREAD_COLOR | cv2.IMREAD_IGNORE_ORIENTATION).astype(np.float32)
    flat = np.clip(img.mean() + (img - img.mean()) * contrast, 0, 255).astype(np.uint8)
    tags, _ = segments(path.read_bytes())
    coded, scan = segments(cv2.imencode(".jpg", flat, [cv2.IMWRITE_JPEG_QUALITY, 92])[1].tobytes())
    keep = [s for s in tags if 0xE1 <= s[1] <= 0xEF] + [s for s in coded if not 0xE1 <= s[1] <= 0xEF]
    path.write_bytes(b"\xff\xd8" + b"".join(keep) + scan)


@pytest.fixture(scope="module")
def haze_flight(tmp_path_factory: pytest.TempPathFactory):
    flight = sim.run_simulation(sim.SimulationConfig(seed=8, width=640, height=480, lines=2, frames_per_line=5,
                                                     buildings=4, water=False, gcp_targets=0),
                                tmp_path_factory.mktemp("haze") / "flight")
    for p in Path(flight.images_dir).glob("*.jpg"):
        hazy(p)
    return flight


def test_hazy_photos_keep_their_metadata_and_lose_the_default_keypoints(haze_flight) -> None:
    from uavmosaic.core.io.metadata import read_photo_meta

    photo = sorted(Path(haze_flight.images_dir).glob("*.jpg"))[0]
    meta = read_photo_meta(photo)
    assert meta.has_gps and meta.relative_alt is not None and meta.time is not None
    grey = cv2.imread(str(photo), cv2.IMREAD_GRAYSCALE)
    default = len(detector("sift", 6000).detect(grey, None))
    found = len(features.extract(str(photo), Camera.load(haze_flight.camera_json), "sift", 0.6, 2000).points)
    assert default < grey.size / features.SPARSE_PX < found  # too few to verify pairs; lowered, enough


def test_hazy_flight_is_mosaicked_as_well_as_a_clear_one(haze_flight, tmp_path: Path) -> None:
    out = tmp_path / "haze.tif"
    report = build_orthomosaic(MosaicConfig(images=haze_flight.images_dir, output=str(out)))
    assert report.placed == 10
    acc = raster_accuracy(out, Path(haze_flight.images_dir).parent / "truth" / "orthophoto.tif")
    assert acc.relative_rmse_gsd < 1.0, acc


def test_bridge_pairs_join_segments_only() -> None:
    xy = np.array([[0, 0], [0, 20], [0, 40], [50, 0], [50, 20], [50, 40], [200, 0], [25, 60.0]])
    segment = np.array([0, 0, 0, 1, 1, 1, 2, 3])  # two lines, a far segment, a lone frame
    segment[6] = 1  # the far frame belongs to line 2 but lies beyond reach
    pairs = bridge_pairs(segment, xy, reach=60.0, neighbours=2, tried={(0, 3)})
    assert pairs and all((i < 3) != (j < 3) for i, j in pairs)  # only across the two lines
    assert (0, 3) not in pairs and not any(6 in p or 7 in p for p in pairs)
    assert all(np.hypot(*(xy[i] - xy[j])) < 60.0 for i, j in pairs)
    assert bridge_pairs(np.zeros(8, int), xy, 60.0, 2, set()) == []


def _mosaic_without_xmp(cfg: "sim.SimulationConfig", tmp_path: Path):
    """The written raster's accuracy for the flight `cfg` with its XMP dropped, mosaicked with the defaults."""
    flight = sim.run_simulation(cfg, tmp_path / "flight")
    for p in Path(flight.images_dir).glob("*.jpg"):
        drop_xmp(p)
    out = tmp_path / "mosaic.tif"
    build_orthomosaic(MosaicConfig(images=flight.images_dir, output=str(out)))
    return raster_accuracy(out, tmp_path / "flight" / "truth" / "orthophoto.tif")


def test_lines_left_apart_by_a_low_sidelap_are_joined(tmp_path: Path) -> None:
    """Two lines at 34 % sidelap, 16:9 photos without XMP and a strong barrel lens: the next line lies
    beyond the pair radius and the turn's pairs fail, so the lines were placed apart by GPS alone
    (6.8 GSD relative on PyPI); the pairs tried out to the footprint's long side join them."""
    acc = _mosaic_without_xmp(sim.SimulationConfig(
        seed=107, width=960, height=540, altitude=60.0, hfov_deg=63.8, lines=2, frames_per_line=6,
        forward_overlap=0.805, sidelap=0.338, heading_deg=209.8, yaw_jitter_deg=4.5, k1=-0.135, k2=0.017, k3=0.0,
        p1=0.0, p2=0.0, buildings=3, building_max_height_m=9.9, water=True, gps_sigma_m=2.07, gps_bias_m=2.84,
        attitude_sigma_deg=1.86, xmp_attitude=False, gcp_targets=0), tmp_path)
    assert acc.relative_rmse_gsd < 2.0, acc


def test_lines_tied_only_at_their_turns_are_matched_across(tmp_path: Path) -> None:
    """Three lines at 28 % sidelap, without XMP: the next line lies beyond the pair radius, so the
    lines were tied only at their turns and drifted apart between them (3.25 GSD relative, median
    2.45 on PyPI); each frame with no other line's frame within the radius now takes its nearest
    within three quarters of the footprint's long side."""
    acc = _mosaic_without_xmp(sim.SimulationConfig(
        seed=1, width=640, height=480, altitude=120.0, hfov_deg=50.0, lines=3, frames_per_line=8, sidelap=0.28,
        forward_overlap=0.62, tilt_jitter_deg=2.0, yaw_jitter_deg=5.0, buildings=8, water=False, gcp_targets=0),
        tmp_path)
    assert acc.relative_rmse_gsd < 1.2, acc
