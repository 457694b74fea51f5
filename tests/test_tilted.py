"""Tilted frames (kites, poles, banking wings: 10-20 deg off nadir) placed from matches and GCPs alone."""
import json
from collections import Counter
from dataclasses import replace

import numpy as np
import pytest

from uavmosaic.core import simulation as sim
from uavmosaic.core.io.metadata import PhotoMeta
from uavmosaic.core.georef.quality import point_offsets
from uavmosaic.core.mosaic import solve
from uavmosaic.core.mosaic.config import MosaicConfig
from uavmosaic.core.mosaic.frames import frame_reason, load_survey
from uavmosaic.core.mosaic.pipeline import build_orthomosaic
from uavmosaic.core.mosaic.placement import rotations
from uavmosaic.core.mosaic.solve import point_errors, tilt_priors

TILTED = dict(width=640, height=480, lines=2, frames_per_line=8, buildings=10, seed=3, water=False,
              terrain_relief_m=3.0, tilt_offset_deg=(14.0, 4.0), tilt_jitter_deg=3.0, gcp_targets=30,
              gcp_click_sigma_px=1.0, attitude_sigma_deg=2.0)


@pytest.fixture(scope="module")
def tilted(tmp_path_factory):
    return sim.run_simulation(sim.SimulationConfig(**TILTED), tmp_path_factory.mktemp("tilted"))


def _truth_tilts(flight):
    return json.load(open(flight.poses_json))["frames"]


def test_flight_is_tilted_10_to_20_degrees(tilted):
    off = [np.degrees(np.arccos(-np.array(f["rotation"])[2, 2])) for f in _truth_tilts(tilted)]
    assert 8.5 < min(off) and max(off) < 21.0 and 12.0 < np.median(off) < 17.0, off


def test_xmp_attitude_follows_the_pose_convention(tmp_path):
    """XMP gimbal pitch (-90 = nadir) + 90 and roll are the pose's pitch and roll: the rotation they
    give is the simulator's true one, the optical axis leaning towards the image top and right."""
    cfg = sim.SimulationConfig(width=160, height=120, lines=1, frames_per_line=3, buildings=0, water=False,
                               tilt_offset_deg=(12.0, 5.0), tilt_jitter_deg=3.0, attitude_sigma_deg=0.0,
                               gcp_targets=0, seed=2)
    flight = sim.run_simulation(cfg, tmp_path / "f")
    survey = load_survey(flight.images_dir)
    priors = tilt_priors(MosaicConfig(images=flight.images_dir, output=str(tmp_path / "m.tif")), survey.frames,
                         range(len(survey.frames)))
    for f in _truth_tilts(flight):
        pitch, roll, sigma = priors[f["index"]]
        assert sigma == 2.0 and (pitch, roll) == pytest.approx((f["pitch_offset"], f["roll"]), abs=0.01)
        q = np.array([[0.0, 0.0, 1.0, np.radians(f["yaw"]), np.radians(pitch), np.radians(roll)]])
        R = rotations(q)[0]
        assert np.abs(R - np.array(f["rotation"])).max() < 1e-3
        axis, top, right = R[:, 2], -R[:, 1], R[:, 0]  # image top is -y of the camera
        assert axis[:2] @ top[:2] > 0 and axis[:2] @ right[:2] > 0


def test_max_tilt_skips_obliques_only():
    def meta(pitch, roll):
        return PhotoMeta("a.jpg", 100, 80, gimbal_pitch=pitch, gimbal_roll=roll)

    assert frame_reason(meta(-72.0, 5.0), (100, 80), False, 30.0) == ""  # a kite frame, 19 deg off nadir
    assert frame_reason(meta(None, None), (100, 80), False, 30.0) == ""
    reason = frame_reason(meta(-70.0, 25.0), (100, 80), False, 30.0)  # 20 deg of pitch and 25 of roll
    assert reason.startswith("oblique: 31.6 deg off nadir"), reason
    assert frame_reason(meta(-50.0, 0.0), (100, 80), False, 30.0).startswith("oblique: 40.0 deg")


def _marked_gcps(flight, path, n_control=5, n_check=2):
    """5 control points spread as a surveyor would (farthest-point order) and 2 more held out as checkpoints."""
    lines = [ln for ln in open(flight.gcp_list).read().split("\n") if ln]
    seen = Counter(ln.split()[-1] for ln in lines[1:])
    xy = {ln.split()[-1]: np.array(ln.split()[:2], float) for ln in lines[1:]}
    names = sorted((n for n in seen if seen[n] >= 2), key=lambda n: (-seen[n], n))
    centre = np.mean([xy[n] for n in names], 0)
    control = [max(names, key=lambda n: np.hypot(*(xy[n] - centre)))]
    while len(control) < n_control:
        control.append(max((n for n in names if n not in control),
                           key=lambda n: min(np.hypot(*(xy[n] - xy[c])) for c in control)))
    check = [n for n in names if n not in control][:n_check]
    kept = [ln + (" check" if ln.split()[-1] in check else "") for ln in lines[1:] if ln.split()[-1] in control + check]
    path.write_text("\n".join([lines[0]] + kept) + "\n", encoding="utf-8")
    return path, check


def _checkpoint_xy(gcp_file, names):
    rows = [ln.split() for ln in open(gcp_file).read().split("\n")[1:] if ln]
    return np.array([next((float(r[0]), float(r[1])) for r in rows if r[6] == n) for n in names])


@pytest.mark.parametrize("camera", [True, False])
def test_tilted_gcp_only_flight_checkpoints(tilted, tmp_path, camera):
    """Issue 13 target: no GPS, 5 GCPs clicked with 1 px noise, 2 checkpoints held out: checkpoint RMSE
    <= 2 GSD on the written raster (where the checkpoint targets really lie in it, against the truth
    orthophoto). Measured 0.64 GSD on seed 3 with and without the camera file (PyPI).
    The report's residuals are a second number: per observation each carries its own 1 px click
    (1.4 GSD with the true poses): 1.86 GSD with the camera file, 2.04 self-calibrated; Debian's
    OpenCV 4.6 1.98 and 2.05. Averaged per point, as a multi-ray intersection does, they are smaller."""
    gcps, check = _marked_gcps(tilted, tmp_path / "gcp_list.txt")
    res = build_orthomosaic(MosaicConfig(images=tilted.images_dir, output=str(tmp_path / "m.tif"), use_gps=False,
                                         gcp_file=str(gcps), camera_file=tilted.camera_json if camera else None,
                                         workers=1))
    assert res.placed == TILTED["lines"] * TILTED["frames_per_line"]
    rows = json.loads(open(res.report).read())["gcps"]
    held = [r["residual_m"] for r in rows if r["role"] == "check" and r["residual_m"] is not None]
    assert {r["name"] for r in rows if r["role"] == "check"} == set(check) and len(held) >= 6
    d = point_offsets(res.output, tilted.orthophoto,
                      _checkpoint_xy(gcps, check))
    assert np.isfinite(d).all(), d
    raster_gsd = float(np.sqrt(np.mean(np.sum(d ** 2, 1)))) / tilted.frame_gsd
    obs_gsd = float(np.sqrt(np.mean(np.square(held)))) / tilted.frame_gsd
    points_gsd = float(np.sqrt(np.mean(point_errors(rows, "check")[0] ** 2))) / tilted.frame_gsd
    print(f"checkpoints (camera file: {camera}): written raster {raster_gsd:.2f} GSD; report {points_gsd:.2f} GSD "
          f"per point, {obs_gsd:.2f} per observation")
    assert raster_gsd <= 1.2 and points_gsd <= 2.0 and obs_gsd <= 2.2, (raster_gsd, points_gsd, obs_gsd)


def test_diverged_pose_adjustment_keeps_the_planar_placement(tilted, tmp_path, monkeypatch, caplog):
    """A pose solve that diverges (a focal length far off, say) leaves the similarity placement, with a
    warning, instead of NaN transforms that crash the mosaic's grid."""
    real = solve.bundle.refine_poses

    def diverging(*args, **kwargs):
        sol, calibration = real(*args, **kwargs)
        return replace(sol, transforms={k: np.full((3, 3), np.nan) for k in sol.transforms}), calibration

    monkeypatch.setattr(solve.bundle, "refine_poses", diverging)
    gcps, check = _marked_gcps(tilted, tmp_path / "gcp_list.txt")
    res = build_orthomosaic(MosaicConfig(images=tilted.images_dir, output=str(tmp_path / "m.tif"), use_gps=False,
                                         gcp_file=str(gcps), camera_file=tilted.camera_json, workers=1))
    assert res.placed == TILTED["lines"] * TILTED["frames_per_line"] and "diverged" in caplog.text
    d = point_offsets(res.output, tilted.orthophoto,
                      _checkpoint_xy(gcps, check))
    assert np.nanmax(np.hypot(*d.T)) < 10 * tilted.frame_gsd, d


@pytest.fixture(scope="module")
def tilted_town(tmp_path_factory):
    """The tilted flight over another town: its cross-line pairs match roof planes 20-30 px off the ground."""
    return sim.run_simulation(sim.SimulationConfig(**{**TILTED, "seed": 5}), tmp_path_factory.mktemp("town"))


def test_self_calibration_is_not_pulled_by_roof_planes(tilted_town, tmp_path):
    """Without dropping the matches the solved model leaves far off, cy came out 182 px (truth 233.5) and
    k1 +0.04 (truth -0.06), and the checkpoints were 3.6 GSD off on the written raster; now the camera is
    the true one within its noise and the checkpoints 0.72 GSD (PyPI) / 0.97 (Debian) off."""
    gcps, check = _marked_gcps(tilted_town, tmp_path / "gcp_list.txt")
    res = build_orthomosaic(MosaicConfig(images=tilted_town.images_dir, output=str(tmp_path / "m.tif"),
                                         use_gps=False, gcp_file=str(gcps), workers=1))
    report = json.loads(open(res.report).read())
    solved, truth = report["camera"], json.load(open(tilted_town.camera_json))
    assert report["calibration"]["solved"], report["calibration"]
    assert abs(solved["cx"] - truth["cx"]) < 5 and abs(solved["cy"] - truth["cy"]) < 5, (solved, truth)
    assert abs(solved["k1"] - truth["k1"]) < 0.01, (solved["k1"], truth["k1"])
    d = point_offsets(res.output, tilted_town.orthophoto, _checkpoint_xy(gcps, check))
    raster_gsd = float(np.sqrt(np.nanmean(np.sum(d ** 2, 1)))) / tilted_town.frame_gsd
    print(f"town seed 5, self-calibrated: cx {solved['cx']:.1f} cy {solved['cy']:.1f} k1 {solved['k1']:.4f}; "
          f"checkpoints {raster_gsd:.2f} GSD on the written raster")
    assert np.isfinite(d).sum() >= 2 and raster_gsd <= 1.5, raster_gsd
