"""Accuracy of the written raster (issue 13): measured on its pixels against the truth orthophoto.

One unit test composites through the simulator's exact camera and poses and shows that the
measure catches a one-pixel shift and a dropped lens model; the others run the whole pipeline
as a user would: no camera file, an unknown lens, EXIF focal length off, hidden tilt, noisy
gimbal attitude in the XMP.
"""
from pathlib import Path

import cv2
import numpy as np
import pytest
import rasterio

from uavmosaic.core import simulation as sim
from uavmosaic.core.camera.model import Camera
from uavmosaic.core.georef.quality import raster_accuracy
from uavmosaic.core.mosaic.composite import PlacedFrame, composite, grid_for
from uavmosaic.core.mosaic.config import MosaicConfig
from uavmosaic.core.mosaic.intrinsics import hold_centre
from uavmosaic.core.mosaic.pipeline import build_orthomosaic
from uavmosaic.core.mosaic.report import MosaicReport
from uavmosaic.core.simulation.jpeg import drop_xmp

FLAT = dict(width=480, height=360, lines=2, frames_per_line=6, buildings=0, terrain_relief_m=0.0, water=False,
            seed=8, k1=-0.12, k2=0.05, k3=0.0, p1=0.0, p2=0.0)
# a user's flight: unknown barrel lens, EXIF focal 5 % long, 0.5 deg hidden tilt, 1 deg gimbal error
UNKNOWN_LENS = dict(width=480, height=360, lines=2, frames_per_line=12, buildings=10, terrain_relief_m=3.0,
                    water=False, seed=21, k1=-0.12, k2=0.05, k3=0.0, p1=0.0, p2=0.0, tilt_jitter_deg=0.5,
                    exif_focal_error=0.05, attitude_sigma_deg=1.0, gcp_targets=0)

# the issue's target flight at 640x480 instead of 1600x1200: two lines of 20 at 1000 m (GSD 2.0 m)
ISSUE_FLIGHT = dict(seed=5, width=640, height=480, altitude=1000.0, lines=2, frames_per_line=20, hfov_deg=65.886,
                    k1=-0.12, k2=0.05, k3=0.0, p1=0.0, p2=0.0, tilt_jitter_deg=0.5, exif_focal_error=0.05,
                    attitude_sigma_deg=1.0, buildings=20, building_max_height_m=30.0, terrain_relief_m=10.0,
                    gcp_targets=0)


@pytest.fixture(scope="module")
def flat(tmp_path_factory):
    return sim.run_simulation(sim.SimulationConfig(**FLAT), tmp_path_factory.mktemp("flat"))


@pytest.fixture(scope="module")
def unknown_lens(tmp_path_factory):
    return sim.run_simulation(sim.SimulationConfig(**UNKNOWN_LENS), tmp_path_factory.mktemp("lens"))


def _true_placement(flight, camera: Camera):
    """Frame -> ground homographies (undistorted pixels of `camera`) from the true poses over the flat ground."""
    truth = sim.Truth.load(flight.out_dir)
    with rasterio.open(flight.dsm) as dsm:
        z0 = float(np.median(dsm.read(1)[dsm.read(1) > -9000]))
    out = {}
    for f in truth.frames:
        c = np.array(f.centre)
        ground = c[:2] + np.array([[-20, -15], [20, -15], [20, 15], [-20, 15], [0, 0]], float)
        uv = camera.undistort_pixels(truth.project(f.name, np.c_[ground, np.full(5, z0)]))
        H, _ = cv2.findHomography(uv, ground)
        out[f.name] = H
    return out


def _composite(flight, camera: Camera, tmp: Path, shift_px: float = 0.0) -> Path:
    W = _true_placement(flight, camera)
    gsd = sim.Truth.load(flight.out_dir).frame_gsd
    grid = grid_for(list(W.values()), camera, gsd)
    nudge = np.array([[1, 0, shift_px], [0, 1, 0], [0, 0, 1.0]])
    placed = [PlacedFrame(k, str(Path(flight.images_dir) / name), nudge @ grid.ground_to_pixel @ H)
              for k, (name, H) in enumerate(sorted(W.items()))]
    with rasterio.open(flight.orthophoto) as ref:
        crs = ref.crs.to_wkt()
    path = tmp / f"true_{shift_px}_{camera.has_distortion}.tif"
    composite(placed, camera, grid, path, crs, workers=1)
    return path


def test_compositing_through_the_true_poses_reproduces_the_truth(flat, tmp_path):
    """Compositing alone, with the exact camera and poses: the written raster sits on the truth
    orthophoto to a fraction of a pixel; the same measure sees a 1 px shift and a dropped lens."""
    cam = Camera.load(flat.camera_json)
    good = raster_accuracy(_composite(flat, cam, tmp_path), flat.orthophoto)
    assert good.windows > 40 and good.absolute_rmse_gsd < 0.5, good  # the floor of the measure: 0.36
    assert abs(good.mean_dx_m) < 0.15 * good.gsd_m and abs(good.mean_dy_m) < 0.15 * good.gsd_m, good
    shifted = raster_accuracy(_composite(flat, cam, tmp_path, shift_px=1.0), flat.orthophoto)
    assert abs(shifted.mean_dx_m - good.gsd_m) < 0.2 * good.gsd_m, shifted  # content 1 px to the right
    assert shifted.absolute_rmse_gsd > 0.8
    no_lens = raster_accuracy(_composite(flat, cam.without_distortion(), tmp_path), flat.orthophoto)
    assert no_lens.relative_rmse_gsd > 3 * good.relative_rmse_gsd and no_lens.relative_rmse_gsd > 0.5, no_lens


def _mean_gps_error(flight) -> float:
    truth = sim.Truth.load(flight.out_dir)
    err = np.array([np.subtract(f.gps_centre[:2], f.centre[:2]) for f in truth.frames])
    return float(np.hypot(*err.mean(0)))


def test_unknown_lens_is_solved_and_the_raster_is_within_a_pixel(unknown_lens, tmp_path):
    """No camera file: the lens is self-calibrated from the EXIF start (5 % off) and the written
    mosaic is within 1 GSD relative and |mean GPS error| + 1 GSD absolute of the truth."""
    res = build_orthomosaic(MosaicConfig(images=unknown_lens.images_dir, output=str(tmp_path / "m.tif"),
                                         camera_out=str(tmp_path / "camera.json"), workers=2))
    report = MosaicReport.load(res.report)
    true, solved = Camera.load(unknown_lens.camera_json), Camera.load(tmp_path / "camera.json")
    assert report.calibration["solved"], report.calibration
    assert abs(solved.fx / true.fx - 1) < 0.01 and abs(solved.k1 - true.k1) < 0.01, (solved, true)
    acc = raster_accuracy(res.output, unknown_lens.orthophoto)
    print("unknown lens, self-calibrated:", acc.line())
    assert acc.relative_rmse_gsd <= 1.0, acc  # the target; measured 0.66 on PyPI (OpenCV 5), 0.76 on Debian (4.6)
    # measured 2.74-2.79 m against a mean GPS error of 2.37 m: the rest is the block's rotation and
    # scale, which 24 noisy GPS positions fix only to about a metre at its edges (not the issue's
    # |mean GPS error| + 1 GSD on this small block; the 40-photo bench flight is in the README)
    assert acc.absolute_rmse_m <= _mean_gps_error(unknown_lens) + 0.9, (acc, _mean_gps_error(unknown_lens))


def test_without_self_calibration_the_same_flight_is_several_pixels_off(unknown_lens, tmp_path):
    """The figure the self-calibration is measured against: EXIF intrinsics, no lens model."""
    res = build_orthomosaic(MosaicConfig(images=unknown_lens.images_dir, output=str(tmp_path / "exif.tif"),
                                         self_calibration=False, workers=2))
    acc = raster_accuracy(res.output, unknown_lens.orthophoto)
    assert acc.relative_rmse_gsd > 2.0, acc


# one strip at 80 m, the simulator's default GPS (1.5 m noise, 1 m bias: about 20 photo pixels)
STRIP = dict(width=640, height=480, lines=1, frames_per_line=12, seed=31, water=False)


def test_principal_point_is_held_only_where_headings_cannot_show_it():
    """A principal-point offset looks like a common shift when every frame looks the same way."""
    one_way, serpentine = [10.0, 12.0, 9.0, 11.0] * 3, [10.0, 190.0, 12.0, 191.0] * 3
    assert hold_centre(one_way, position_sigma_px=20.0, width=640)
    assert not hold_centre(serpentine, position_sigma_px=20.0, width=640)
    assert not hold_centre(one_way, position_sigma_px=2.0, width=640)  # high flight: GPS under a pixel or two
    assert not hold_centre([0.0, 90.0] * 6, position_sigma_px=20.0, width=640)  # cross lines


def test_single_strip_without_camera_file_holds_the_principal_point(tmp_path):
    """One strip, no camera file: solved free, the principal point took up the GPS bias and the
    written mosaic was 2.09 / 2.31 GSD off the truth (PyPI / Debian); held at the centre, 1.11 / 1.57."""
    flight = sim.run_simulation(sim.SimulationConfig(**STRIP), tmp_path / "strip")
    res = build_orthomosaic(MosaicConfig(images=flight.images_dir, output=str(tmp_path / "m.tif"), workers=2))
    report = MosaicReport.load(res.report)
    assert report.calibration["solved"] and "cx" not in report.calibration["model"], report.calibration
    acc = raster_accuracy(res.output, flight.orthophoto)
    print("single strip, self-calibrated:", acc.line())
    assert res.placed == STRIP["frames_per_line"] and acc.relative_rmse_gsd <= 1.8, acc


# two lines at 80 m whose photos carry no XMP (no relative altitude, no gimbal attitude), as most drones but DJI's
NO_XMP = dict(width=640, height=480, lines=3, frames_per_line=8, seed=41, water=False)


def test_photos_without_recorded_height_still_match_across_lines(tmp_path):
    """Without a recorded height the footprint, and so the other lines' frames to match, comes from the
    sequence pairs' image shift against their GPS shift. Before, only the sequence window was matched
    (40 pairs across lines, at the turns; now 68) and the written mosaic was 1.37 GSD off (now 0.91, PyPI)."""
    from uavmosaic.core.simulation import Truth

    flight = sim.run_simulation(sim.SimulationConfig(**NO_XMP), tmp_path / "flight")
    for p in Path(flight.images_dir).glob("*.jpg"):
        drop_xmp(p)
    res = build_orthomosaic(MosaicConfig(images=flight.images_dir, output=str(tmp_path / "m.tif"), workers=2))
    line = {f.name: f.line for f in Truth.load(Path(flight.images_dir).parent).frames}
    across = [p for p in MosaicReport.load(res.report).pairs if line[p["files"][0]] != line[p["files"][1]]]
    acc = raster_accuracy(res.output, flight.orthophoto)
    print(f"no XMP: {len(across)} pairs across lines;", acc.line())
    assert res.placed == NO_XMP["lines"] * NO_XMP["frames_per_line"] and len(across) >= 7 * NO_XMP["frames_per_line"]
    assert acc.relative_rmse_gsd <= 1.15, acc


def test_overlapping_windows_measure_the_true_shift_on_both_stacks():
    """OpenCV 4.6's phaseCorrelate writes into a non-contiguous input: with overlapping windows
    (step < window, as compare_with_reference and the coarse pass use) the field read ~0 there."""
    from uavmosaic.core.georef.quality import displacement_field

    rng = np.random.default_rng(0)
    a = cv2.GaussianBlur(rng.uniform(0, 255, (320, 320)).astype(np.float32), (0, 0), 2.0)
    b = np.roll(a, (2, 4), axis=(0, 1))  # content of b 4 px right, 2 px down of a
    f = displacement_field(a.astype(np.uint8), b.astype(np.uint8), window=64, step=16)
    assert f.dx.size > 100
    assert abs(np.median(f.dx) - 4.0) < 0.5 and abs(np.median(f.dy) - 2.0) < 0.5, (np.median(f.dx), np.median(f.dy))


def test_issue_targets_on_its_flight_at_640_px(tmp_path):
    """Issue 13's targets on its own flight (two lines of 20 at 1000 m, k1 -0.12, EXIF focal 5 % long, 0.5 deg
    hidden tilt, 1 deg gimbal error, no camera file), at 640 x 480: relative <= 1 GSD, absolute <= |mean GPS
    error| + 1 GSD, f within 1 %, k1 within 0.01. Measured 0.32 GSD, 1.69 m against 2.82 m, f +0.52 %, k1
    -0.0009 (PyPI); 0.30 GSD, 2.15 m (Debian); before SIFT's quarter-pixel bias was removed 0.46 / 0.48 GSD. Seeds 3 and 7 (HFOV 65.9, before guided matching): 0.36 /
    0.45 GSD, 3.90 / 2.37 m against 4.41 / 3.50 m (PyPI)."""
    flight = sim.run_simulation(sim.SimulationConfig(**ISSUE_FLIGHT), tmp_path / "flight")
    res = build_orthomosaic(MosaicConfig(images=flight.images_dir, output=str(tmp_path / "m.tif"), workers=1))
    report = MosaicReport.load(res.report)
    true = Camera.load(flight.camera_json)
    acc = raster_accuracy(res.output, flight.orthophoto)
    limit = _mean_gps_error(flight) + acc.gsd_m
    print(f"issue flight at 640 px: {acc.line()}; absolute target {limit:.2f} m; "
          f"f {100 * (report.camera.fx / true.fx - 1):+.2f} %, k1 {report.camera.k1 - true.k1:+.4f}")
    assert report.calibration["solved"], report.calibration
    assert abs(report.camera.fx / true.fx - 1) < 0.01 and abs(report.camera.k1 - true.k1) < 0.01, report.camera
    assert acc.relative_rmse_gsd <= 1.0 and acc.absolute_rmse_m <= limit, (acc, limit)
