"""Terrain modelling (ground heights solved with the camera poses) against exact geometry and
against a simulated flight over rolling terrain."""
import math

import numpy as np
import pytest

from uavmosaic.core.camera.model import Camera
from uavmosaic.core.mosaic import bundle
from uavmosaic.core.mosaic import placement
from uavmosaic.core.mosaic import terrain
from uavmosaic.core import simulation as sim
from uavmosaic.core.simulation.evaluate import evaluate_mosaic
from uavmosaic.core.mosaic.matching import PairMatch
from uavmosaic.core.mosaic.config import MosaicConfig
from uavmosaic.core.mosaic.pipeline import build_orthomosaic
from uavmosaic.core.mosaic.report import MosaicReport
from uavmosaic.core.georef.quality import raster_accuracy

FX, CX, CY, W, H = 1000.0, 800.0, 600.0, 1600, 1200


def _ground(x, y):
    return 1.5 * np.sin(x / 40.0) + 1.0 * np.cos(y / 55.0)


def _block(rng):
    """Three lines of ten nadir cameras at 80 m over rolling ground; matches with 0.3 px noise."""
    poses = [np.array([line * 50.0, k * 25.0, 80.0, math.radians(rng.normal(0, 2)),
                       math.radians(rng.normal(0, 0.5)), math.radians(rng.normal(0, 0.5))])
             for line in range(3) for k in range(10)]
    P = np.c_[rng.uniform(-60, 160, 40000), rng.uniform(-50, 275, 40000)]
    P = np.c_[P, _ground(P[:, 0], P[:, 1])]

    def project(q):
        d = (P - q[:3]) @ placement.rotations(q[None])[0]
        return np.c_[FX * d[:, 0] / d[:, 2] + CX, FX * d[:, 1] / d[:, 2] + CY]

    uv = [project(q) for q in poses]
    seen = [(u[:, 0] > 0) & (u[:, 0] < W) & (u[:, 1] > 0) & (u[:, 1] < H) for u in uv]
    pairs = []
    for i in range(len(poses)):
        for j in range(i + 1, len(poses)):
            sel = np.flatnonzero(seen[i] & seen[j])[:300]
            if len(sel) < 50:
                continue
            src = uv[j][sel] + rng.normal(0, 0.3, (len(sel), 2))
            dst = uv[i][sel] + rng.normal(0, 0.3, (len(sel), 2))
            pairs.append(PairMatch(i, j, np.eye(3), src, dst, len(sel), len(sel), 5.0, 0, 0, 0.3, dst, dst * 0))
    priors = [placement.Prior(k, (CX, CY), tuple(q[:2] + rng.normal(0, 1.5, 2)), 2.0) for k, q in enumerate(poses)]
    initial = {k: placement.pose_homography(np.r_[q[:2] + rng.normal(0, 1, 2), q[2:4], 0, 0], FX, FX, CX, CY)
               for k, q in enumerate(poses)}
    return np.array(poses), pairs, priors, initial


def test_heights_solved_with_the_poses_recover_the_ground_and_the_cameras():
    rng = np.random.default_rng(0)
    truth, pairs, priors, initial = _block(rng)
    cam = Camera(W, H, FX, FX, CX, CY)
    planar, _ = bundle.refine_poses(pairs, priors, initial, cam)
    relief, _ = bundle.refine_poses(pairs, priors, initial, cam, terrain_cell=10.0)
    assert planar.heights is None and relief.heights is not None

    def shape_rms(sol):  # camera positions up to the common GPS offset, and the match residuals
        d = np.array([sol.poses[k][:2] for k in range(len(truth))]) - truth[:, :2]
        return float(np.sqrt(np.mean(np.sum((d - d.mean(0)) ** 2, 1)))), float(np.median(list(sol.pair_rms.values())))

    (xy_p, px_p), (xy_r, px_r) = shape_rms(planar), shape_rms(relief)
    assert xy_r < 0.5 * xy_p, (xy_r, xy_p)
    assert px_r < 1.0 < px_p, (px_r, px_p)  # matches meet near their 0.3 px noise only over the relief
    g = np.c_[rng.uniform(0, 100, 500), rng.uniform(0, 225, 500)]
    err = relief.heights.at(g[:, 0], g[:, 1]) - _ground(g[:, 0], g[:, 1])
    assert np.sqrt(np.mean((err - err.mean()) ** 2)) < 0.5  # shape of the ground, up to the datum
    # the surface mapping is consistent both ways
    sp = placement.SurfaceProjection(relief.poses[5], relief.heights, FX, FX, CX, CY)
    uv = np.array([[100.0, 100.0], [800.0, 600.0], [1500.0, 1100.0]])
    xy = sp.ground(uv)
    assert np.allclose(np.c_[sp.pixels(xy[:, 0], xy[:, 1])], uv, atol=0.05)


def test_node_grid_bilinear_weights_match_the_height_field():
    rng = np.random.default_rng(1)
    grid = terrain.NodeGrid(10.0, 100.0, 5.0, 12, 9)
    zn = rng.normal(0, 1, grid.size)
    x, y = rng.uniform(0, 70, 200), rng.uniform(30, 110, 200)  # partly outside: clamped at the edges
    assert np.allclose(grid.sample(zn, x, y), grid.field(zn).at(x, y))
    w, _ = grid.weights(x, y)
    assert np.allclose(w.sum(1), 1.0)
    R = grid.regulariser(0.5)
    plane = (np.arange(grid.cols)[None, :] * 0.3 + np.arange(grid.rows)[:, None] * -0.2).ravel()
    curv_rows = R.shape[0] - grid.size
    assert np.allclose((R @ plane)[:curv_rows], 0.0)  # slopes cost nothing, only bends


@pytest.fixture(scope="module")
def rolling(tmp_path_factory):
    cfg = sim.SimulationConfig(width=480, height=360, lines=3, frames_per_line=14, buildings=15, seed=5,
                               water=False, terrain_relief_m=3.0)
    return sim.run_simulation(cfg, tmp_path_factory.mktemp("rolling"))


def test_terrain_removes_relief_displacement_on_rolling_ground(rolling, tmp_path):
    acc = {}
    for on in (True, False):
        res = build_orthomosaic(MosaicConfig(images=rolling.images_dir, output=str(tmp_path / f"m{on}.tif"),
                                             camera_file=rolling.camera_json, terrain=on, workers=1))
        acc[on] = evaluate_mosaic(res.report, rolling.out_dir)
        report = MosaicReport.load(res.report)
        surfaces = [report.surface(f) for f in report.placed]
        assert all(s is not None for s in surfaces) == on and any(s is not None for s in surfaces) == on
    assert acc[True].relative_rmse_gsd < 0.7, acc
    assert acc[True].relative_rmse_gsd < 0.5 * acc[False].relative_rmse_gsd, acc
    assert acc[True].absolute_rmse_m < acc[True].gps_only_rmse_m


def test_exif_only_photos_self_calibrate_the_lens_and_get_terrain(rolling, tmp_path):
    """Issue 13: without a camera file the pose adjustment solves f, cx, cy, k1, k2 (and k3, p1, p2
    when the BIC supports them) from the EXIF start; the solved camera is written, the terrain is
    modelled, and the written raster is within a GSD (0.64 GSD measured; the true camera file: 0.55)."""
    out = tmp_path / "camera.json"
    res = build_orthomosaic(MosaicConfig(images=rolling.images_dir, output=str(tmp_path / "exif.tif"), workers=1,
                                         camera_out=str(out)))
    report = MosaicReport.load(res.report)
    assert report.calibration["solved"] and report.heights, report.calibration
    true, solved = Camera.load(rolling.camera_json), Camera.load(out)
    assert solved == report.camera and solved.source == "self-calibrated"
    # at 80 m over 3 m of relief the focal length is fixed to about 2 % (measured -2.2 %): the recorded
    # heights are above the take-off point, and the mean ground under the block is a metre off it
    assert abs(solved.fx / true.fx - 1) < 0.03 and abs(solved.k1 - true.k1) < 0.01, solved
    acc = raster_accuracy(res.output, rolling.orthophoto)
    print("rolling ground, self-calibrated:", acc.line())
    assert acc.relative_rmse_gsd < 1.0 and acc.absolute_rmse_m < 3.2, acc


def test_self_calibration_off_keeps_exif_intrinsics_and_a_planar_mosaic(rolling, tmp_path):
    res = build_orthomosaic(MosaicConfig(images=rolling.images_dir, output=str(tmp_path / "plain.tif"), workers=1,
                                         self_calibration=False))
    report = MosaicReport.load(res.report)
    assert report.calibration is None and report.heights == {} and not report.camera.has_distortion
