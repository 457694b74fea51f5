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
