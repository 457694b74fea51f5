"""Orthomosaic engine against the simulator's ground truth, and on real Brighton Beach photos."""
import json

import numpy as np
import pytest
import rasterio

from uavmosaic.core import simulate as sim
from uavmosaic.core.errors import InputError
from uavmosaic.core.evaluate import evaluate_mosaic
from uavmosaic.core.orthomosaic import MosaicConfig, build_orthomosaic

FLIGHT = dict(width=480, height=360, lines=2, frames_per_line=8, buildings=6, seed=5, water=False)


@pytest.fixture(scope="module")
def flight(tmp_path_factory):
    return sim.run_simulation(sim.SimulationConfig(**FLIGHT), tmp_path_factory.mktemp("mosaic_flight"))


@pytest.fixture(scope="module")
def mosaic(flight, tmp_path_factory):
    out = tmp_path_factory.mktemp("mosaic_out")
    cfg = MosaicConfig(images=flight.images_dir, output=str(out / "mosaic.tif"), camera_file=flight.camera_json,
                       footprints=str(out / "footprints.gpkg"), seams=str(out / "seams.gpkg"),
                       disparity_map=str(out / "disparity.tif"), workers=1)
    return build_orthomosaic(cfg)


def test_outputs_are_layers_gis_can_open(mosaic, flight):
    import geopandas as gpd

    assert mosaic.placed == 16 and mosaic.skipped == 0
    with rasterio.open(mosaic.output) as src:
        assert src.crs.to_epsg() == int(flight.crs.split(":")[1])
        assert src.count == 4 and src.overviews(1)
        alpha = src.read(4)
        assert 0.5 < (alpha > 0).mean() < 1.0
    fp = gpd.read_file(mosaic.footprints)
    assert len(fp) == 16 and fp.placed.all() and (fp.confidence > 1).all()
    assert len(gpd.read_file(mosaic.seams)) >= 16
    with rasterio.open(mosaic.disparity_map) as src:
        assert src.count == 3 and src.crs is not None
    report = json.loads(open(mosaic.report).read())
    assert report["format"] == "uavmosaic-report" and len(report["frames"]) == 16
    assert all(f["to_mosaic"] is not None for f in report["frames"])
    header = open(mosaic.confidence_csv).readline().strip().split(",")
    assert header[0] == "file" and len(header) == 17


def test_geometry_against_truth(mosaic, flight):
    acc = evaluate_mosaic(mosaic.report, flight.out_dir)
    assert acc.points > 500
    # measured figures are recorded in the issue notes; these bounds fail on any real regression
    assert acc.relative_rmse_gsd < 4.0, acc
    assert acc.absolute_rmse_m < acc.gps_only_rmse_m + 0.5, acc
    assert acc.checkpoint_rmse_m < 4.0, acc


def test_mosaic_matches_truth_orthophoto_locally(mosaic, flight):
    from rasterio.warp import Resampling, reproject
    from uavmosaic.core.quality import displacement_field

    with rasterio.open(mosaic.output) as src:
        img = src.read([1, 2, 3]).transpose(1, 2, 0)
        alpha = src.read(4) > 0
        ref = np.zeros((3, src.height, src.width), np.uint8)
        with rasterio.open(flight.orthophoto) as truth:
            for b in range(3):
                reproject(rasterio.band(truth, b + 1), ref[b], dst_transform=src.transform, dst_crs=src.crs,
                          resampling=Resampling.bilinear)
    field = displacement_field(ref.transpose(1, 2, 0), img, window=64, step=64, valid=alpha)
    assert field.dx.size > 20
    offset_m = np.median(field.length) * src.res[0]
    assert offset_m < 4.0


def test_pixel_space_mosaic_without_gps(flight, tmp_path):
    cfg = MosaicConfig(images=flight.images_dir, output=str(tmp_path / "px.tif"), camera_file=flight.camera_json,
                       use_gps=False, workers=1)
    res = build_orthomosaic(cfg)
    assert res.crs is None and res.placed == 16
    with rasterio.open(res.output) as src:
        assert src.crs is None


def test_bad_inputs_have_clear_errors(tmp_path, flight):
    with pytest.raises(InputError, match="no photos"):
        build_orthomosaic(MosaicConfig(images=str(tmp_path), output=str(tmp_path / "x.tif")))
    with pytest.raises(InputError, match="model"):
        build_orthomosaic(MosaicConfig(images=flight.images_dir, output=str(tmp_path / "x.tif"), model="warp"))
    assert not (tmp_path / "x.tif").exists()


def test_brighton_beach_real_photos(shared_data, tmp_path):
    images = shared_data / "brighton_beach" / "images"
    res = build_orthomosaic(MosaicConfig(images=str(images), output=str(tmp_path / "bb.tif"),
                                         footprints=str(tmp_path / "bb.gpkg"), megapixels=0.4))
    report = json.loads(open(res.report).read())
    placed = [f["file"] for f in report["frames"] if f["placed"]]
    assert res.crs == "EPSG:32615"
    assert len(placed) >= 16, [(f["file"], f["reason"]) for f in report["frames"] if not f["placed"]]
    overruled = {f["file"] for f in report["frames"] if f["yaw_overruled"]}
    assert overruled & {f"DJI_00{n}.JPG" for n in range(24, 30)}
