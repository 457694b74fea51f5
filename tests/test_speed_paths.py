"""The fast paths give the same geometry: photos decoded at reduced size (JPEG DCT scaling) when the
output GSD is coarser than the frames', measured on the written raster against the simulator's truth."""
from pathlib import Path

import cv2
import numpy as np
import pytest

from uavmosaic.core import simulation as sim
from uavmosaic.core.camera.model import Camera
from uavmosaic.core.georef.quality import raster_accuracy
from uavmosaic.core.mosaic import composite as C
from uavmosaic.core.mosaic.config import MosaicConfig
from uavmosaic.core.mosaic.features import decode_factor, read_rgb
from uavmosaic.core.mosaic.matching import match_pair
from uavmosaic.core.mosaic.pipeline import build_orthomosaic

FLIGHT = dict(width=640, height=480, lines=2, frames_per_line=5, water=False, buildings=10, seed=5)


@pytest.fixture(scope="module")
def flight(tmp_path_factory):
    return sim.run_simulation(sim.SimulationConfig(**FLIGHT), tmp_path_factory.mktemp("speed_flight"))


def test_decode_factor_is_the_largest_reduction_within_the_shrink():
    assert [decode_factor(s) for s in (0.3, 1.0, 1.9, 2.0, 3.9, 4.0, 7.5, 8.0, 30.0)] == [1, 1, 1, 2, 2, 4, 4, 8, 8]


def test_reduced_decode_matches_a_resized_full_decode(flight):
    path = str(sorted(Path(flight.images_dir).glob("*.jpg"))[0])
    full = read_rgb(path)
    for d in (2, 4):
        small = read_rgb(path, d)
        assert small.shape == (full.shape[0] // d, full.shape[1] // d, 3)
        ref = cv2.resize(full, (small.shape[1], small.shape[0]), interpolation=cv2.INTER_AREA)
        (dx, dy), _ = cv2.phaseCorrelate(np.float32(ref[..., 1]), np.float32(small[..., 1]))
        assert np.hypot(dx, dy) < 0.1  # same pixel grid: no half-pixel shift between the two
        assert np.mean(np.abs(ref.astype(int) - small)) < 4


def test_frame_reductions_follow_the_output_gsd():
    camera = Camera(640, 480, 500.0, 500.0, 320.0, 240.0)
    frames = [C.PlacedFrame(k, f"f{k}.jpg", np.diag([1 / s, 1 / s, 1.0])) for k, s in enumerate((1.0, 1.6, 2.5, 5.0, 20.0))]
    assert C.frame_reductions(frames, camera) == {"f0.jpg": 1, "f1.jpg": 1, "f2.jpg": 2, "f3.jpg": 4, "f4.jpg": 8}
    # a frame sampled finely along one axis keeps that axis' resolution
    skew = [C.PlacedFrame(0, "a.jpg", np.diag([1 / 5, 1 / 1.5, 1.0]))]
    assert C.frame_reductions(skew, camera) == {"a.jpg": 1}


def test_coarse_gsd_mosaic_decodes_reduced_and_stays_in_place(flight, tmp_path):
    native = build_orthomosaic(MosaicConfig(images=str(flight.images_dir), output=str(tmp_path / "native.tif"),
                                            camera_file=str(flight.camera_json)))
    coarse = build_orthomosaic(MosaicConfig(images=str(flight.images_dir), output=str(tmp_path / "coarse.tif"),
                                            camera_file=str(flight.camera_json), gsd_m=3.0 * native.gsd))
    acc_native = raster_accuracy(native.output, flight.orthophoto)
    acc = raster_accuracy(coarse.output, flight.orthophoto)
    assert acc.matched > 0.8
    # the same placement at a third of the resolution: the ground offsets in metres stay those of the
    # native mosaic (reduced decoding shifts nothing), and are a small fraction of the coarse GSD
    assert abs(acc.absolute_rmse_m - acc_native.absolute_rmse_m) < 0.3 * coarse.gsd
    assert acc.relative_rmse_gsd < 0.5


def test_gps_prior_puts_the_frame_centre_on_its_gps_and_the_top_on_its_heading():
    from uavmosaic.core.mosaic.matching import prior_to_ground
    from uavmosaic.core.mosaic import transforms

    G = prior_to_ground(np.array([100.0, 200.0]), 80.0, 90.0, 800.0, 320.0, 240.0)
    centre, above = transforms.apply(G, np.array([[320.0, 240.0], [320.0, 140.0]]))
    np.testing.assert_allclose(centre, [100.0, 200.0], atol=1e-9)
    np.testing.assert_allclose(above - centre, [10.0, 0.0], atol=1e-9)  # 100 px up the image = 10 m east at yaw 90
    assert prior_to_ground(None, 80.0, 90.0, 800.0, 320.0, 240.0) is None
    assert prior_to_ground(np.zeros(2), 80.0, None, 800.0, 320.0, 240.0) is None


def test_guided_search_keeps_every_inlier_of_the_full_search(flight):
    """The predicted overlap (GPS, height, yaw, with its margin) holds all the matches a full search
    verifies, and leaves out a real share of the other points, on the simulator's flight."""
    from uavmosaic.core.mosaic import pipeline as P
    from uavmosaic.core.mosaic.matching import overlap_query
    from uavmosaic.core.progress import as_monitor

    cfg = MosaicConfig(images=str(flight.images_dir), output="unused.tif", camera_file=str(flight.camera_json))
    survey, _, cam = P.read_survey(cfg)
    feats, usable, _ = P.extract_features(cfg, survey.frames, cam, as_monitor(None))
    prior, margin = P.pair_priors(cfg, survey.frames, cam), P.overlap_margin_px(cfg, survey.frames, cam)
    unguided = P.pairs_to_match(cfg, survey.frames, usable, cam)
    mcfg = cfg.match_config()
    searched = []
    for i, j in unguided:
        full = match_pair(i, j, feats[i], feats[j], mcfg)
        query = overlap_query(feats[j].points, prior(i, j), (cam.width, cam.height), margin)
        searched.append(len(query) / len(feats[j].points))
        if full is None:
            continue
        kept = feats[j].points[query]
        assert all(np.isclose(kept, s).all(axis=1).any() for s in full.src), (i, j)
    assert np.mean(searched) < 0.9


def test_features_of_a_reduced_decode_lie_where_the_full_decode_puts_them(flight):
    """A photo far above the working resolution is decoded at 1/2 (JPEG DCT scaling) before the
    resize: its keypoints stay on the full decode's, in full-resolution pixels."""
    from scipy.spatial import cKDTree
    from uavmosaic.core.mosaic.features import extract, read_gray, working_scale
    from uavmosaic.core.registry import FEATURES, detector

    path = str(sorted(Path(flight.images_dir).glob("*.jpg"))[3])
    camera = Camera.load(flight.camera_json)
    megapixels = 0.05  # 640x480 -> 0.4 of its size: decoded at 1/2
    assert read_gray(path, camera, megapixels)[1] == 2
    reduced = extract(path, camera, megapixels=megapixels)
    full = cv2.imread(path, cv2.IMREAD_GRAYSCALE)
    s = working_scale(full.shape[1], full.shape[0], megapixels)
    kps = detector("sift", 6000).detect(cv2.resize(full, None, fx=s, fy=s, interpolation=cv2.INTER_AREA), None)
    ref = camera.undistort_pixels((FEATURES.get("sift").points(kps) + 0.5) / s - 0.5)
    dist, _ = cKDTree(ref).query(reduced.points)
    assert len(reduced.points) > 100 and reduced.scale == pytest.approx(s)
    assert np.mean(dist < 1.0) > 0.6 and np.median(dist) < 0.5
