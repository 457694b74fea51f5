"""Shape-matching fallback of track_flight: fixes from building outlines where local features find nothing."""
import json

import cv2
import numpy as np
import pytest
import rasterio
from rasterio.transform import from_origin

from uavmosaic.core import simulation as sim
from uavmosaic.core.errors import InputError
from uavmosaic.core.geo import from_lonlat, to_lonlat, utm_crs
from uavmosaic.core.navigation.kalman import KalmanConfig
from uavmosaic.core.navigation.tracking import TrackConfig, track_flight
from uavmosaic.core.registry import FEATURES

REF_FEATURE = "akaze" if "akaze" in FEATURES.available() else "sift"
START_OFFSET = (9.0, -8.0)  # metres east, north: a poor start position that only a map fix can correct
START_ACCURACY = 5.0  # m per axis, what the tracker is told of that start (12 m is 1.7 sigma; a GNSS is told 2 m)


def flat_sand(path, half: float = 240.0, res: float = 0.25, seed: int = 0) -> None:
    """A nearly uniform sand raster (UTM) around the simulator's default origin: a low-texture scene."""
    rng = np.random.default_rng(seed)
    crs = utm_crs(-0.14, 50.83)
    ox, oy = from_lonlat(crs, -0.14, 50.83)
    n = int(2 * half / res)
    swell = cv2.resize(rng.normal(0, 1, (10, 10)).astype(np.float32), (n, n), interpolation=cv2.INTER_CUBIC)
    img = np.array([192, 178, 145], np.float32)[:, None, None] * (1 + 0.03 * swell[None])
    img = np.clip(img + rng.normal(0, 1.0, img.shape), 0, 255).astype(np.uint8)
    with rasterio.open(path, "w", driver="GTiff", width=n, height=n, count=3, dtype="uint8", crs=crs.to_wkt(),
                       transform=from_origin(float(ox) - half, float(oy) + half, res, res)) as dst:
        dst.write(img)


def blurred_copy(src_path, dst_path, sigma: float = 6.0) -> None:
    """The reference as coarse imagery: roofs keep their outline but lose the detail keypoints need."""
    with rasterio.open(src_path) as src:
        profile, bands = src.profile, src.read()
    with rasterio.open(dst_path, "w", **profile) as dst:
        dst.write(np.stack([cv2.GaussianBlur(b, (0, 0), sigma) for b in bands]))


@pytest.fixture(scope="module")
def low_texture_flight(tmp_path_factory):
    """Flight over flat sand with box buildings; blurred reference; start position and cache."""
    root = tmp_path_factory.mktemp("shape_track")
    flat_sand(root / "sand.tif")
    flight = sim.run_simulation(sim.SimulationConfig(
        width=480, height=360, altitude=100.0, scene_raster=str(root / "sand.tif"),
        waypoints=((-80.0, -60.0), (80.0, -60.0), (80.0, 60.0)), frame_spacing_m=20.0, buildings=120, water=False,
        gcp_targets=0, building_max_height_m=6.0, terrain_relief_m=0.0, seed=4), root / "flight")
    blurred_copy(flight.orthophoto, root / "reference.tif")
    truth = sim.Truth.load(flight.out_dir)
    c0 = np.array(truth.frames[0].centre)
    lon, lat = (float(v) for v in to_lonlat(truth.crs, c0[0] + START_OFFSET[0], c0[1] + START_OFFSET[1]))
    return flight, str(root / "reference.tif"), (lat, lon), str(root / "cache")


def _config(case, out, **kw) -> TrackConfig:
    flight, reference, (lat, lon), cache = case
    return TrackConfig(images_dir=flight.images_dir, output=str(out), camera_file=flight.camera_json,
                       truth_file=flight.poses_json, reference=reference, reference_feature=REF_FEATURE,
                       start_lat=lat, start_lon=lon, cache_dir=cache, outlines=flight.buildings,
                       kalman=KalmanConfig(start_sigma=START_ACCURACY), **kw)


def test_shape_fixes_recover_the_position_where_local_features_fail(low_texture_flight, tmp_path):
    import geopandas as gpd

    flight = low_texture_flight[0]
    plain = track_flight(_config(low_texture_flight, tmp_path / "plain.gpkg"))
    assert plain.fixes == 0  # neither keypoint fixes nor crop registration hold on the blurred sand
    assert plain.stats["filtered"].mean > 5.0
    shapes = track_flight(_config(low_texture_flight, tmp_path / "shapes.gpkg", use_shapes=True))
    frames = gpd.read_file(shapes.output, layer="frames")
    used = frames[frames.fix_used == 1]
    print(f"low texture: no shapes mean {plain.stats['filtered'].mean:.2f} m; shapes mean "
          f"{shapes.stats['filtered'].mean:.2f} m, max {shapes.stats['filtered'].max:.2f} m, "
          f"{shapes.fixes}/{shapes.frames} shape fixes")
    assert shapes.fixes >= flight.frames // 2 and set(used.fix_method) == {"shapes"}
    assert (used.fix_inliers >= 3).all()
    assert shapes.stats["filtered"].mean <= 3.0
    assert frames.error_m.iloc[len(frames) // 2:].max() <= 3.0
    assert json.loads(open(shapes.stats_json).read())["fixes"] == shapes.fixes


def test_use_shapes_needs_outlines_and_a_reference(low_texture_flight, tmp_path):
    flight = low_texture_flight[0]
    with pytest.raises(InputError, match="needs a building outline layer"):
        TrackConfig(images_dir=flight.images_dir, output=str(tmp_path / "t.gpkg"), reference=flight.orthophoto,
                    use_shapes=True)
    with pytest.raises(InputError, match="needs the reference raster"):
        TrackConfig(images_dir=flight.images_dir, output=str(tmp_path / "t.gpkg"), outlines=flight.buildings,
                    use_shapes=True)


@pytest.mark.qgis
def test_shape_parameters_to_config(qgis_app, low_texture_flight, tmp_path):
    from qgis.core import QgsApplication, QgsProcessingContext

    flight, reference, _, _ = low_texture_flight
    alg = QgsApplication.processingRegistry().createAlgorithmById("uavmosaic:track_flight")
    base = {"INPUT": flight.images_dir, "REFERENCE": reference, "OUTPUT": str(tmp_path / "t.gpkg")}
    cfg = alg.track_config({**base, "OUTLINES": flight.buildings, "USE_SHAPES": True}, QgsProcessingContext())
    assert cfg.use_shapes is True and cfg.outlines.split("|")[0] == flight.buildings
    bare = alg.track_config(base, QgsProcessingContext())
    assert bare.use_shapes is False and bare.outlines is None


@pytest.mark.qgis
def test_track_flight_with_shapes_through_qgis_process(qgis_process, low_texture_flight, tmp_path):
    import geopandas as gpd

    flight, reference, (lat, lon), cache = low_texture_flight
    out = tmp_path / "qp.gpkg"
    res = qgis_process("uavmosaic:track_flight", INPUT=flight.images_dir, CAMERA=flight.camera_json,
                       START=f"{lon},{lat} [EPSG:4326]", START_ACCURACY=START_ACCURACY, REFERENCE=reference, REF_FEATURE=FEATURES.names().index(REF_FEATURE), OUTLINES=flight.buildings, USE_SHAPES=True, TRUTH=flight.poses_json,
                       CACHE_FOLDER=cache, OUTPUT=str(out))
    r = res["results"]
    assert r["OUTPUT"] == str(out) and r["FRAME_COUNT"] == flight.frames
    assert r["FIXES"] >= flight.frames // 2 and r["MEAN_ERROR"] <= 3.0 and r["VO_MEAN_ERROR"] > 5.0
    frames = gpd.read_file(out, layer="frames")
    assert set(frames[frames.fix_used == 1].fix_method) == {"shapes"}
