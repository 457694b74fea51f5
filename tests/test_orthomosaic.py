"""Orthomosaic engine against the simulator's ground truth, and on real Brighton Beach photos."""
import json
from collections import Counter

import numpy as np
import pytest
import rasterio

from uavmosaic.core import simulation as sim
from uavmosaic.core.mosaic import transforms
from uavmosaic.core.errors import InputError
from uavmosaic.core.georef.quality import raster_accuracy
from uavmosaic.core.simulation.evaluate import evaluate_mosaic
from uavmosaic.core.mosaic.config import MosaicConfig
from uavmosaic.core.mosaic.pipeline import build_orthomosaic
from uavmosaic.core.mosaic.report import MosaicReport

FLIGHT = dict(width=480, height=360, lines=3, frames_per_line=14, buildings=15, seed=5, water=False,
              terrain_relief_m=0.0, gcp_click_sigma_px=0.0)  # GCP-only placement with noisy clicks: test_accuracy
STRIP = dict(width=480, height=360, lines=1, frames_per_line=24, buildings=10, seed=11, water=False,
             terrain_relief_m=0.0)
N = 42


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

    assert mosaic.placed == N and mosaic.skipped == 0
    with rasterio.open(mosaic.output) as src:
        assert src.crs.to_epsg() == int(flight.crs.split(":")[1])
        assert src.count == 4 and src.overviews(1)
        alpha = src.read(4)
        assert 0.5 < (alpha > 0).mean() < 1.0
    fp = gpd.read_file(mosaic.footprints)
    assert len(fp) == N and fp.placed.all() and (fp.confidence > 1).all()
    assert len(gpd.read_file(mosaic.seams)) >= N
    with rasterio.open(mosaic.disparity_map) as src:
        assert src.count == 3 and src.crs is not None
    report = json.loads(open(mosaic.report).read())
    assert report["format"] == "uavmosaic-report" and len(report["frames"]) == N
    assert all(f["to_mosaic"] is not None for f in report["frames"])
    assert MosaicReport.load(mosaic.report).to_dict() == report  # the typed report reads and writes the same JSON
    header = open(mosaic.confidence_csv).readline().strip().split(",")
    assert header[0] == "file" and len(header) == N + 1


def test_geometry_against_truth(mosaic, flight):
    """Issue targets on a 3-line, 42-frame flight (GPS sigma 1.5 m, bias 1 m, 0.5 deg tilt jitter):
    relative error <= 1 GSD; absolute error better than each frame at its own GPS position (it
    cannot beat the flight's mean GPS error without GCPs)."""
    acc = evaluate_mosaic(mosaic.report, flight.out_dir)
    assert acc.points > 2000
    assert acc.relative_rmse_gsd <= 1.0, acc
    assert acc.absolute_rmse_m < 0.9 * acc.gps_only_rmse_m, acc
    assert acc.mu_mean > 0.97, acc


def test_mosaic_matches_truth_orthophoto_locally(mosaic, flight):
    from rasterio.warp import Resampling, reproject
    from uavmosaic.core.georef.quality import displacement_field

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


@pytest.fixture(scope="module")
def strip(tmp_path_factory):
    return sim.run_simulation(sim.SimulationConfig(**STRIP), tmp_path_factory.mktemp("strip"))


def test_similarity_deforms_less_than_projective_over_a_strip(strip, tmp_path):
    """Paper 002: over a loop-free incremental strip similarity keeps shape better (mu closer to 1)."""
    mu = {}
    for model in ("similarity", "projective"):
        cfg = MosaicConfig(images=strip.images_dir, output=str(tmp_path / f"{model}.tif"), model=model,
                           camera_file=strip.camera_json, global_refinement=False, workers=1)
        mu[model] = evaluate_mosaic(build_orthomosaic(cfg).report, strip.out_dir).mu_mean
    assert mu["similarity"] > mu["projective"], mu


def _metric_fit(mosaic: str, orthophoto: str):
    """Similarity from the written mosaic's map coordinates to the truth orthophoto's, fitted to SIFT
    matches between the two rasters: (scale, rotation in degrees, inlier RMS in m, inliers)."""
    import cv2

    def grey(path):
        with rasterio.open(path) as src:
            img = np.moveaxis(src.read([1, 2, 3]), 0, -1).astype(np.uint8)
            return cv2.cvtColor(img, cv2.COLOR_RGB2GRAY), src.transform, src.crs

    a, ta, crs = grey(mosaic)
    b, tb, _ = grey(orthophoto)
    sift = cv2.SIFT_create(4000)
    ka, da = sift.detectAndCompute(a, None)
    kb, db = sift.detectAndCompute(b, None)
    good = [m for m, n in cv2.BFMatcher().knnMatch(da, db, k=2) if m.distance < 0.75 * n.distance]
    pa = np.array([ta * ka[m.queryIdx].pt for m in good], np.float32)
    pb = np.array([tb * kb[m.trainIdx].pt for m in good], np.float32)
    M, inl = cv2.estimateAffinePartial2D(pa, pb, ransacReprojThreshold=3 * abs(tb.a), maxIters=5000)
    inl = inl.ravel().astype(bool)
    res = pa[inl] @ M[:, :2].T + M[:, 2] - pb[inl]
    return (float(np.sqrt(abs(np.linalg.det(M[:, :2])))), float(np.degrees(np.arctan2(M[1, 0], M[0, 0]))),
            float(np.sqrt((res ** 2).sum(1).mean())), int(inl.sum()), crs)


def test_metric_mosaic_without_gps_from_the_recorded_height(strip, tmp_path):
    """No GPS, no GCPs: the photos' recorded height scales the mosaic to metres (a local frame, no
    CRS), turned to the recorded yaw; measured on the written raster against the truth orthophoto."""
    cfg = MosaicConfig(images=strip.images_dir, output=str(tmp_path / "local.tif"), use_gps=False, workers=1)
    res = build_orthomosaic(cfg)
    assert res.crs is None and res.placed == 24
    truth = sim.Truth.load(strip.out_dir)
    assert abs(res.gsd / truth.frame_gsd - 1) < 0.03, (res.gsd, truth.frame_gsd)
    scale, rotation, rms, inliers, crs = _metric_fit(res.output, strip.orthophoto)
    assert crs is None and inliers > 100
    assert abs(scale - 1) < 0.02, scale  # EXIF focal exact here: h / f is the scale
    assert abs(rotation) < 1.0, rotation  # north up from the recorded yaw
    assert rms < 1.5 * truth.frame_gsd, (rms, truth.frame_gsd)


def test_bad_inputs_have_clear_errors(tmp_path, flight):
    with pytest.raises(InputError, match="no photos"):
        build_orthomosaic(MosaicConfig(images=str(tmp_path), output=str(tmp_path / "x.tif")))
    with pytest.raises(InputError, match="model"):
        build_orthomosaic(MosaicConfig(images=flight.images_dir, output=str(tmp_path / "x.tif"), model="warp"))
    assert not (tmp_path / "x.tif").exists()


def test_brighton_beach_real_photos(shared_data, tmp_path):
    images = shared_data / "brighton_beach" / "images"
    res = build_orthomosaic(MosaicConfig(images=str(images), output=str(tmp_path / "bb.tif"),
                                         footprints=str(tmp_path / "bb.gpkg"), megapixels=0.4, gsd_m=0.25))
    report = json.loads(open(res.report).read())
    placed = [f["file"] for f in report["frames"] if f["placed"]]
    assert res.crs == "EPSG:32615"
    assert len(placed) == 18, [(f["file"], f["reason"]) for f in report["frames"] if not f["placed"]]
    overruled = {f["file"] for f in report["frames"] if f["yaw_overruled"]}
    assert overruled & {f"DJI_00{n}.JPG" for n in range(24, 30)}
    offset = raster_accuracy(res.output, shared_data / "brighton_beach" / "reference" / "webodm_fixture_orthophoto.tif",
                             window=48)
    assert offset.windows >= 5 and offset.absolute_median_m <= 0.5, offset


def test_gcps_alone_georeference_a_flight_without_gps(flight, tmp_path):
    """Issue 3(b): GCP observations in the photos (ODM gcp_list.txt) as weighted constraints."""
    cfg = MosaicConfig(images=flight.images_dir, output=str(tmp_path / "gcp.tif"), camera_file=flight.camera_json,
                       use_gps=False, gcp_file=flight.gcp_list, workers=1)
    res = build_orthomosaic(cfg)
    assert res.crs == flight.crs and res.placed == N
    acc = evaluate_mosaic(res.report, flight.out_dir)
    assert acc.absolute_rmse_m < 1.0, acc
    report = json.loads(open(res.report).read())
    assert len(report["gcps"]) >= 20 and not any(g["flag"] for g in report["gcps"])


def test_runs_are_reproducible_whatever_the_threads(mosaic, flight, tmp_path):
    """FLANN's randomised trees are seeded per thread: one worker or two, the same placement."""
    res = build_orthomosaic(MosaicConfig(images=flight.images_dir, output=str(tmp_path / "again.tif"),
                                         camera_file=flight.camera_json, workers=2))
    first, again = (json.loads(open(r.report).read()) for r in (mosaic, res))
    assert [p["inliers"] for p in first["pairs"]] == [p["inliers"] for p in again["pairs"]]
    corners = np.array([[0.0, 0.0], [FLIGHT["width"], 0.0], [0.0, FLIGHT["height"]], [FLIGHT["width"], FLIGHT["height"]]])
    for a, b in zip(first["frames"], again["frames"]):
        assert a["placed"] == b["placed"]
        if a["placed"]:  # the same to a hundredth of a pixel (threaded BLAS may reorder sums)
            moved = transforms.apply(np.array(a["to_mosaic"]), corners) - transforms.apply(np.array(b["to_mosaic"]), corners)
            assert np.abs(moved).max() < 0.01


def test_checkpoints_in_the_gcp_list_are_held_out_and_reported(flight, tmp_path):
    """GCPs marked `check` (8th column) do not constrain the solve; the report gives their residuals,
    the honest accuracy of a GCP-only flight."""
    lines = open(flight.gcp_list).read().split("\n")
    seen = Counter(ln.split()[-1] for ln in lines[1:] if ln)
    checks = set(sorted(name for name, n in seen.items() if 2 <= n <= 4)[:2])
    marked = [lines[0]] + [ln + " check" if ln.split()[-1] in checks else ln for ln in lines[1:] if ln]
    gcp_list = tmp_path / "gcp_list.txt"
    gcp_list.write_text("\n".join(marked) + "\n", encoding="utf-8")
    res = build_orthomosaic(MosaicConfig(images=flight.images_dir, output=str(tmp_path / "chk.tif"), use_gps=False,
                                         camera_file=flight.camera_json, gcp_file=str(gcp_list), workers=1))
    rows = json.loads(open(res.report).read())["gcps"]
    held = [r for r in rows if r["role"] == "check" and r["residual_m"] is not None]
    assert {r["name"] for r in held} == checks, rows
    control = [r["residual_m"] for r in rows if r["role"] == "control" and r["residual_m"] is not None]
    rmse = float(np.sqrt(np.mean([r["residual_m"] ** 2 for r in held])))
    assert rmse < 0.5 and rmse > np.median(control) * 0.5, (rmse, np.median(control))
