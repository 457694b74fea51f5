"""A kite survey as issue 13's held-out real data: a DSLR (22.2 mm sensor, 30 mm lens) 23 m up, near-nadir
but swinging, no GPS, no attitude, no camera file; 5 surveyed 0.5 m targets clicked with 1 px noise."""
import json
from pathlib import Path

import numpy as np
import pytest

from test_tilted import _checkpoint_xy, _marked_gcps
from uavmosaic.core import simulation as sim
from uavmosaic.core.camera.resolve import resolve_camera
from uavmosaic.core.georef.quality import point_offsets
from uavmosaic.core.io.metadata import read_photo_meta
from uavmosaic.core.mosaic.config import MosaicConfig
from uavmosaic.core.mosaic.pipeline import build_orthomosaic

KITE = dict(seed=3, width=720, height=480, focal_mm=30.0, sensor_width_mm=22.2, altitude=23.0, lines=3,
            frames_per_line=6, tilt_jitter_deg=4.0, yaw_jitter_deg=15.0, wobble_m=0.5, terrain_relief_m=0.3,
            buildings=4, building_max_height_m=1.5, water=False, k1=-0.05, k2=0.02, gcp_targets=120,
            gcp_target_m=0.5, gcp_click_sigma_px=1.0, xmp_attitude=False)


@pytest.fixture(scope="module")
def kite(tmp_path_factory):
    return sim.run_simulation(sim.SimulationConfig(**KITE), tmp_path_factory.mktemp("kite"))


def test_dslr_focal_length_comes_from_the_focal_plane_tags(kite):
    """The simulated DSLR is not in the sensor database: its EXIF focal-plane resolution gives the sensor
    width, as Canon's bodies write it (a 6.17 mm default would make the focal length 3.6 times too long)."""
    meta = read_photo_meta(sorted(Path(kite.images_dir).glob("*.jpg"))[0])
    cam, truth = resolve_camera(meta), json.load(open(kite.camera_json))
    assert cam.source == "exif:focal-plane" and cam.fx == pytest.approx(truth["fx"], rel=0.002), (cam, truth["fx"])


def test_kite_checkpoints_on_the_written_raster(kite, tmp_path):
    """Issue 13's real-data target is 5 cm at 4 mm GSD (12.5 GSD). Self-calibrated, the checkpoints lie
    0.33 GSD off in the written raster on PyPI, 0.85 on Debian (other renders), k1 solved within 0.001."""
    gcps, check = _marked_gcps(kite, tmp_path / "gcp_list.txt")
    res = build_orthomosaic(MosaicConfig(images=kite.images_dir, output=str(tmp_path / "m.tif"), use_gps=False,
                                         gcp_file=str(gcps), workers=1))
    assert res.placed == KITE["lines"] * KITE["frames_per_line"]
    report = json.loads(open(res.report).read())
    assert report["calibration"]["solved"], report["calibration"]
    d = point_offsets(res.output, kite.orthophoto, _checkpoint_xy(gcps, check))
    raster_gsd = float(np.sqrt(np.nanmean(np.sum(d ** 2, 1)))) / kite.frame_gsd
    print(f"kite: checkpoints {raster_gsd:.2f} GSD on the written raster ({raster_gsd * kite.frame_gsd * 100:.1f} cm "
          f"at {kite.frame_gsd * 100:.1f} cm GSD); k1 {report['camera']['k1']:.4f} (truth {KITE['k1']})")
    assert np.isfinite(d).sum() >= 2 and raster_gsd <= 2.0, d
