"""GPS-denied tracking: odometry geometry, reference fixes, Kalman filter and drift bounds on simulated flights."""
import csv
import json
import math
import shutil

import cv2
import numpy as np
import pytest

from uavmosaic.core import simulation as sim
from uavmosaic.core.camera.model import Camera, rotation_nadir
from uavmosaic.core.errors import CancelledError, FileFormatError, InputError, MissingDependencyError
from uavmosaic.core.navigation.kalman import ConstantVelocityKalman, KalmanConfig
from uavmosaic.core.navigation.odometry import Motion, OdometryConfig, displacement, kabsch
from uavmosaic.core.navigation.refmap import (ReferenceConfig, ReferenceMap, fit_exponential, frame_features,
                                   sample_along_plan, segment_distances)
from uavmosaic.core.navigation.flightlog import read_altitude_csv
from uavmosaic.core.navigation.tracking import TrackConfig, track_flight
from uavmosaic.core.io.metadata import list_photos, read_photo_meta
from uavmosaic.core.progress import Monitor
from uavmosaic.core.registry import FEATURES

REF_FEATURE = "akaze" if "akaze" in FEATURES.available() else "sift"
WAYPOINTS = ((-120.0, -80.0), (120.0, -80.0), (120.0, 80.0))
SMALL = dict(width=480, height=360, altitude=120.0, waypoints=WAYPOINTS, frame_spacing_m=20.0, buildings=6,
             water=False, gcp_targets=0, seed=5)


@pytest.fixture(scope="module")
def flight(tmp_path_factory):
    out = tmp_path_factory.mktemp("track_flight")
    return sim.run_simulation(sim.SimulationConfig(**SMALL), out)


@pytest.fixture(scope="module")
def cache(tmp_path_factory):
    """One keypoint cache for the module: the reference is detected once."""
    return str(tmp_path_factory.mktemp("refcache"))


def _config(flight, out, **kw):
    kw = {"images_dir": flight.images_dir, **kw}
    return TrackConfig(output=str(out), camera_file=flight.camera_json, truth_file=flight.poses_json, **kw)


# geometry ------------------------------------------------------------------------------------
def test_simulator_waypoint_plan_spaces_frames_along_the_path():
    cfg = sim.SimulationConfig(width=96, height=72, waypoints=((0.0, 0.0), (0.0, 100.0), (50.0, 100.0)),
                               frame_spacing_m=10.0, wobble_m=0.0)
    xy, yaw, line, _ = sim.plan_waypoints(cfg, sim.make_camera(cfg), np.random.default_rng(0))
    assert len(xy) == 16 and np.allclose(np.hypot(*np.diff(xy, axis=0).T), 10.0)
    assert np.allclose(xy[-1], [50.0, 100.0]) and list(yaw[[0, -1]]) == [0.0, 90.0] and line[-1] == 1
    with pytest.raises(InputError, match="at least two"):
        sim.plan_waypoints(sim.SimulationConfig(waypoints=((0.0, 0.0),)), sim.make_camera(cfg),
                           np.random.default_rng(0))


def test_kabsch_recovers_rotation_scale_and_centroids():
    rng = np.random.default_rng(1)
    q = rng.uniform(-1, 1, (40, 2))
    a = math.radians(23.0)
    R = np.array([[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]])
    p = 1.3 * q @ R.T + [0.2, -0.1]
    R_est, scale, cp, cq = kabsch(p, q, with_scale=True)
    assert np.allclose(R_est, R, atol=1e-9) and abs(scale - 1.3) < 1e-9
    assert np.allclose(cp, p.mean(axis=0)) and np.allclose(cq, q.mean(axis=0))


@pytest.mark.parametrize("tilt", [(0.0, 0.0), (2.0, -1.5)])
def test_displacement_recovers_camera_motion_from_projected_ground_points(tilt):
    cam = Camera.from_hfov(400, 300, 60.0)
    rng = np.random.default_rng(2)
    ground = np.c_[rng.uniform(-30, 30, (50, 2)), np.zeros(50)]
    Ca, Cb = np.array([0.0, 0.0, 100.0]), np.array([12.0, 7.0, 100.0])
    Ra, Rb = rotation_nadir(30.0, *tilt), rotation_nadir(41.0, 0.0, 0.0)
    na = cam.undistort_points(cam.project((ground - Ca) @ Ra))
    nb = cam.undistort_points(cam.project((ground - Cb) @ Rb))
    R, _, ca, cb = kabsch(na, nb)
    motion = Motion(math.degrees(math.atan2(R[1, 0], R[0, 0])), 1.0, ca, cb, 50, 50, na, nb)
    d = displacement(motion, 30.0, 41.0, 100.0, 100.0, tilt, (0.0, 0.0))
    assert np.allclose(d, Cb[:2] - Ca[:2], atol=1e-6)
    if tilt == (0.0, 0.0):  # image rotation integrates to the new heading
        assert abs(30.0 + motion.rotation_deg - 41.0) < 1e-6


def test_exponential_fit_is_the_mle_and_sampling_favours_the_plan():
    rng = np.random.default_rng(3)
    d = rng.exponential(50.0, 20000)
    assert abs(fit_exponential(d) - 1 / 50.0) < 0.001
    keep = sample_along_plan(d, 2000, np.random.default_rng(0))
    assert len(keep) == len(np.unique(keep)) == 2000
    assert d[keep].mean() < 0.75 * d.mean()
    assert len(sample_along_plan(d, 0, rng)) == len(d)


def test_segment_distances_match_shapely():
    from shapely.geometry import LineString, Point

    line = [(0.0, 0.0), (100.0, 0.0), (100.0, 50.0)]
    segs = np.array([[line[0], line[1]], [line[1], line[2]]])
    pts = np.random.default_rng(4).uniform(-50, 150, (200, 2))
    expected = [LineString(line).distance(Point(p)) for p in pts]
    assert np.allclose(segment_distances(pts, segs), expected, atol=1e-9)


def test_kalman_follows_odometry_takes_fixes_and_gates_outliers():
    kf = ConstantVelocityKalman.start((0.0, 0.0), KalmanConfig(start_sigma=1.0))
    for _ in range(10):
        kf.predict((10.0, 0.0), 1.0)
    assert np.allclose(kf.position, [100.0, 0.0], atol=0.5) and kf.sigma > 3.0
    before = kf.sigma
    assert kf.update_position((104.0, 0.0), 1.0)
    assert 100.0 < kf.position[0] <= 104.0 and kf.sigma < before
    assert not kf.update_position((400.0, 0.0), 1.0)
    kf.predict()  # coasting at the odometry's velocity
    assert abs(kf.position[0] - 114.0) < 2.0
    xy, cov = kf.smoothed()
    assert xy.shape == (12, 2) and cov.shape == (12, 2, 2) and (np.linalg.eigvalsh(cov) > 0).all()


def test_kalman_averages_per_frame_tilt_offsets_along_a_smooth_path():
    """Odometry and same-tilt fixes see each frame's nadir moved by its own tilt error e (4 m here): the filter
    keeps them on the apparent position and the smooth path from it, so the path's error is well below e."""
    rng = np.random.default_rng(3)
    n, sigma_e = 120, 4.0
    heading = np.where(np.arange(n) < 60, 90.0, 0.0)  # east, then a right angle to the north
    step = np.stack([10.0 * np.sin(np.radians(heading)), 10.0 * np.cos(np.radians(heading))], axis=1)
    p = np.cumsum(np.vstack([[0.0, 0.0], step[1:]]), axis=0)
    q = p + np.vstack([[0.0, 0.0], rng.normal(0.0, sigma_e, (n - 1, 2))])
    kf = ConstantVelocityKalman.start(p[0], KalmanConfig(start_sigma=1.0))
    est = [kf.position]
    for k in range(1, n):
        kf.predict(q[k] - q[k - 1] + rng.normal(0.0, 0.3, 2), 0.3, sigma_e, heading[k] - heading[k - 1])
        assert kf.update_position(q[k] + rng.normal(0.0, 1.0, 2), 1.0, apparent=True)
        est.append(kf.position)
    filtered = np.hypot(*(np.array(est) - p).T)
    smoothed = np.hypot(*(kf.smoothed()[0] - p).T)
    raw = np.hypot(*(q - p).T)
    # measured: 0.63 and 0.39 of the raw offset; following the fixes frame by frame gives about 1
    assert filtered.mean() < 0.7 * raw.mean() and smoothed.mean() < 0.5 * raw.mean(), (filtered.mean(),
                                                                                       smoothed.mean(), raw.mean())


def test_kalman_learns_the_resection_bias_from_the_same_matches_cast_with_the_tilt():
    """A resection on a DEM whose slope is wrong is off by a bias a (3.2 m here) shared by neighbouring frames;
    the same matches cast with the reported tilt are off by each frame's tilt error e (4 m) instead. Both fixes
    each frame: the filter learns a from their difference, and its path is well below a off; on resections alone
    only the start's 5 m tells a apart from the path."""
    n, sigma_e, a = 100, 4.0, np.array([3.0, -1.0])
    p = np.stack([10.0 * np.arange(n), np.zeros(n)], axis=1)
    errors = {False: [], True: []}
    for seed in range(4):
        rng = np.random.default_rng(seed)
        e = np.vstack([[0.0, 0.0], rng.normal(0.0, sigma_e, (n - 1, 2))])
        for both in (False, True):
            kf = ConstantVelocityKalman.start(p[0], KalmanConfig(), bias_sigma=3.0, map_sigma=0.05)
            for k in range(1, n):
                kf.predict(p[k] - p[k - 1] + e[k] - e[k - 1] + rng.normal(0.0, 0.3, 2), 0.3, sigma_e, 0.0, 3.0)
                kf.update_position(p[k] + a + rng.normal(0.0, 1.0, 2), 1.0)
                if both:
                    kf.update_position(p[k] + e[k] + rng.normal(0.0, 1.0, 2), 1.0, apparent=True)
            errors[both].append(np.hypot(*(kf.smoothed()[0] - p).T)[n // 2:].mean())
    alone, both = np.mean(errors[False]), np.mean(errors[True])
    assert both < 0.35 * np.hypot(*a) and both < 0.5 * alone, errors  # measured: 2.6 m alone, 0.83 m with both


@pytest.mark.parametrize("turn", [180.0, 0.0])
def test_kalman_follows_a_line_change_with_or_without_a_yaw_flip(turn):
    """A lawnmower line change: 5 frames east, a 40 m side step north, 5 frames back west, the heading
    turned by 180 deg or held (DJI missions often keep the yaw). The path must follow the odometry there
    and take the fixes again at once (a smooth-turn model alone was 45 m off and gated them out)."""
    p = [(10.0 * k, 0.0) for k in range(5)] + [(40.0 - 10.0 * k, 40.0) for k in range(5)]
    kf = ConstantVelocityKalman.start(p[0], KalmanConfig(start_sigma=1.0))
    est, used = [kf.position], []
    for k in range(1, len(p)):
        kf.predict(np.subtract(p[k], p[k - 1]), 0.3, 1.0, turn if k == 5 else 0.0)
        used.append(kf.update_position(p[k], 1.0))
        est.append(kf.position)
    err = np.hypot(*(np.array(est) - p).T)
    assert all(used) and err.max() < 2.0, (used, err)
    assert np.hypot(*(kf.smoothed()[0] - p).T).max() < 2.0


# simulated flights ---------------------------------------------------------------------------
def test_vo_only_drift_is_small_and_outputs_open(flight, tmp_path):
    import geopandas as gpd

    result = track_flight(_config(flight, tmp_path / "vo.gpkg"))
    assert result.fixes == 0 and result.frames == flight.frames and result.distance_m > 350
    vo = result.stats["vo_only"]
    assert vo.mean_pct < 2.0, vo
    frames = gpd.read_file(result.output, layer="frames")
    track = gpd.read_file(result.output, layer="track")
    assert len(frames) == flight.frames and frames.crs.to_epsg() == 4326
    assert {"heading", "sigma_m", "fix_used", "error_m", "vo_error_m"} <= set(frames.columns)
    assert sorted(track["kind"]) == ["filtered", "smoothed", "vo_only"]
    assert json.loads(open(result.stats_json).read())["frames"] == flight.frames


def test_stray_geotiff_and_json_in_the_photo_folder_are_skipped(flight, tmp_path, caplog):
    import logging

    import rasterio
    from rasterio.transform import from_origin

    folder = tmp_path / "photos"
    shutil.copytree(flight.images_dir, folder)
    with rasterio.open(folder / "000_dem.tif", "w", driver="GTiff", width=32, height=24, count=1, dtype="float32",
                       crs="EPSG:32630", transform=from_origin(500000, 5600000, 1, 1)) as dst:
        dst.write(np.zeros((1, 24, 32), np.float32))
    (folder / "flight.json").write_text("{}", encoding="utf-8")
    with caplog.at_level(logging.INFO, logger="uavmosaic.core.navigation.tracking"):
        result = track_flight(_config(flight, tmp_path / "stray.gpkg", images_dir=str(folder)))
    assert result.frames == flight.frames and result.stats["vo_only"].mean_pct < 2.0
    skipped = [r.getMessage() for r in caplog.records if "skipped" in r.getMessage()]
    assert any(m.startswith("000_dem.tif skipped") for m in skipped), skipped
    assert any(m.startswith("flight.json skipped: not a photo") for m in skipped), skipped


def test_cancelled_run_leaves_no_output(flight, tmp_path):
    calls = []

    def cancelled():
        calls.append(1)
        return len(calls) > 4

    out = tmp_path / "cancelled.gpkg"
    with pytest.raises(CancelledError):
        track_flight(_config(flight, out), Monitor(cancelled=cancelled))
    assert not out.exists() and not list(tmp_path.iterdir())


def test_reference_fixes_bound_the_error(flight, cache, tmp_path):
    import geopandas as gpd

    result = track_flight(_config(flight, tmp_path / "ref.gpkg", reference=flight.orthophoto,
                                  reference_feature=REF_FEATURE, keypoint_budget=3000, cache_dir=cache))
    assert result.fixes >= 0.8 * flight.frames
    filtered = result.stats["filtered"]
    # the reference is exact here but the tracker is told it may be off by 2 m, as the start's EXIF GPS (START_ACCURACY
    # 2 m): part of that GPS's error stays in the track, 1.68 m PyPI, 1.53 m Debian (1.5 m bound while told 5 m)
    assert filtered.mean < 2.0 and filtered.max < 4.0, filtered
    assert filtered.mean < result.stats["vo_only"].mean
    frames = gpd.read_file(result.output, layer="frames")
    assert frames["fix_used"].sum() == result.fixes and (frames["sigma_m"] < 5.0).all()


def test_barometric_bias_drifts_vo_while_reference_bounds_it(flight, cache, tmp_path):
    truth = sim.Truth.load(flight.out_dir)
    baro = tmp_path / "baro.csv"
    with open(baro, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["name", "altitude"])
        for f in truth.frames:
            w.writerow([f.name, f.centre[2] + 18.0])  # 15% too high: VO over-scales every step
    result = track_flight(_config(flight, tmp_path / "baro.gpkg", altitude_csv=str(baro), heading_source="image",
                                  reference=flight.orthophoto, reference_feature=REF_FEATURE, fix_every=2,
                                  keypoint_budget=3000, register_every=0, cache_dir=cache))
    vo, filtered = result.stats["vo_only"], result.stats["filtered"]
    assert vo.final > 0.05 * result.distance_m, vo
    assert filtered.final < 3.0 and filtered.mean < 3.0, filtered


def test_keypoint_cache_and_both_fix_methods(flight, tmp_path):
    truth = sim.Truth.load(flight.out_dir)
    cfg = ReferenceConfig(flight.orthophoto, REF_FEATURE, budget=3000, cache_dir=str(tmp_path))
    first = ReferenceMap.build(cfg, truth.crs, truth.frame_gsd)
    second = ReferenceMap.build(cfg, truth.crs, truth.frame_gsd)
    assert first.cache_file and first.cache_file == second.cache_file and len(first.xy) == 3000
    assert np.array_equal(first.xy, second.xy)
    pose = truth.frames[4]
    gray = cv2.imread(str(list_photos(flight.images_dir)[4]), cv2.IMREAD_GRAYSCALE)
    height = pose.centre[2] - truth.takeoff_elevation
    guess = np.array(pose.centre[:2]) + [15.0, -10.0]
    for method, bound in (("pnp", 1.5), ("eq11", 5.0)):
        ref = ReferenceMap(ReferenceConfig(flight.orthophoto, REF_FEATURE, fix_method=method), first.image,
                           first.xy, first.descriptors)
        feats = frame_features(gray, truth.camera, REF_FEATURE, height, ref.image.res)
        fix = ref.keypoint_fix(feats, truth.camera, guess, 200.0, height, pose.yaw)
        assert fix is not None and fix.method == method
        assert math.hypot(fix.x - pose.centre[0], fix.y - pose.centre[1]) < bound, fix
        assert abs((fix.yaw - pose.yaw + 180) % 360 - 180) < 3.0
    crop = first.register_crop(gray, truth.camera, guess, 200.0, height, pose.yaw)  # paper 004 calibration
    assert crop is not None and crop.inliers >= 20
    assert math.hypot(crop.x - pose.centre[0], crop.y - pose.centre[1]) < 1.5, crop


# inputs and errors ---------------------------------------------------------------------------
def test_altitude_csv_by_frame_time_and_errors(flight, tmp_path):
    metas = [read_photo_meta(p) for p in list_photos(flight.images_dir)[:3]]
    by_frame = tmp_path / "f.csv"
    by_frame.write_text("frame,altitude\n1,100\n2,101\n3,102\n")
    assert list(read_altitude_csv(str(by_frame), metas)) == [100.0, 101.0, 102.0]
    by_time = tmp_path / "t.csv"
    t0 = metas[0].time.isoformat()
    t2 = metas[2].time.isoformat()
    by_time.write_text(f"time,altitude\n{t0},100\n{t2},104\n")
    assert np.allclose(read_altitude_csv(str(by_time), metas), [100.0, 102.0, 104.0])
    bad = tmp_path / "bad.csv"
    bad.write_text("frame,height\n1,100\n")
    with pytest.raises(FileFormatError, match="bad.csv.*'altitude' column"):
        read_altitude_csv(str(bad), metas)


def test_bad_inputs_raise_clear_errors(flight, tmp_path):
    bare = tmp_path / "bare"
    bare.mkdir()
    for p in list_photos(flight.images_dir)[:2]:
        cv2.imwrite(str(bare / p.name), cv2.imread(str(p)))  # no EXIF
    with pytest.raises(InputError, match="no EXIF GPS; give the start"):
        track_flight(TrackConfig(str(bare), str(tmp_path / "o.gpkg"), camera_file=flight.camera_json))
    with pytest.raises(InputError, match="must be a GeoPackage"):
        TrackConfig(flight.images_dir, str(tmp_path / "o.shp"))
    with pytest.raises(InputError, match="unknown feature method 'surf'"):
        OdometryConfig(feature="surf")
    with pytest.raises(InputError, match="unknown fix method"):
        TrackConfig(flight.images_dir, str(tmp_path / "o.gpkg"), fix_method="magic")
    if "akaze" not in FEATURES.available():  # OpenCV 5 wheels: the message names the usable choices
        with pytest.raises(MissingDependencyError, match="'akaze' is not available here.*choose one of sift, orb"):
            TrackConfig(flight.images_dir, str(tmp_path / "o.gpkg"), reference=flight.orthophoto,
                        reference_feature="akaze")
    one = tmp_path / "one"
    one.mkdir()
    shutil.copy(list_photos(flight.images_dir)[0], one)
    with pytest.raises(InputError, match="at least two photos"):
        track_flight(TrackConfig(str(one), str(tmp_path / "o.gpkg")))
    assert not (tmp_path / "o.gpkg").exists()


# processing ----------------------------------------------------------------------------------
@pytest.mark.qgis
def test_track_config_from_parameters(qgis_app, flight, tmp_path):
    from qgis.core import QgsApplication, QgsProcessingContext

    alg = QgsApplication.processingRegistry().createAlgorithmById("uavmosaic:track_flight")
    assert alg is not None and alg.groupId() == "navigation"
    params = {"INPUT": flight.images_dir, "CAMERA": flight.camera_json, "START": "-0.14,50.83 [EPSG:4326]",
              "START_HEADING": 90.0, "START_ACCURACY": 0.5, "HEADING_SOURCE": 2, "REFERENCE": flight.orthophoto,
              "FIX_METHOD": 1, "REGISTER_EVERY": 0, "BEST_K": 200, "OUTPUT": str(tmp_path / "t.gpkg")}
    cfg = alg.track_config(params, QgsProcessingContext())
    assert cfg.images_dir == flight.images_dir and cfg.camera_file == flight.camera_json
    assert abs(cfg.start_lat - 50.83) < 1e-9 and abs(cfg.start_lon + 0.14) < 1e-9 and cfg.start_heading == 90.0
    assert cfg.heading_source == "image" and cfg.fix_method == "eq11" and cfg.register_every == 0
    assert cfg.kalman.start_sigma == 0.5
    assert alg.track_config({**params, "START_ACCURACY": None}, QgsProcessingContext()).kalman.start_sigma == 2.0
    assert cfg.reference == flight.orthophoto and cfg.dem is None and cfg.altitude_csv is None
    assert cfg.odometry.best_k == 200 and cfg.odometry.feature == "orb" and cfg.odometry.max_distance is None
    assert cfg.output == str(tmp_path / "t.gpkg") and cfg.reference_feature == "sift"


@pytest.mark.qgis
def test_track_flight_through_qgis_process(qgis_process, flight, cache, tmp_path):
    import geopandas as gpd

    out = tmp_path / "qp.gpkg"
    res = qgis_process("uavmosaic:track_flight", INPUT=flight.images_dir, CAMERA=flight.camera_json,
                       REFERENCE=flight.orthophoto, TRUTH=flight.poses_json, FIX_EVERY=2, REGISTER_EVERY=0,
                       KEYPOINT_BUDGET=3000, CACHE_FOLDER=cache, OUTPUT=str(out))
    r = res["results"]
    assert r["OUTPUT"] == str(out) and r["FRAMES"] == f"{out}|layername=frames"
    assert r["FRAME_COUNT"] == flight.frames and r["FIXES"] >= flight.frames // 2 - 1
    assert r["MEAN_ERROR"] < 2.0 and r["VO_MEAN_ERROR"] > 0.0 and r["DISTANCE"] > 350
    assert len(gpd.read_file(out, layer="frames")) == flight.frames
    assert len(gpd.read_file(out, layer="track")) == 3
    assert json.loads(open(r["STATS"]).read())["fixes"] == r["FIXES"]
