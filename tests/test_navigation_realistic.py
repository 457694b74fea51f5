"""GPS-denied tracking on realistic inputs (issue 18): a reference from another source, noisy XMP attitude, a DEM
that is not the rendering terrain. Drift bounds near the measured values, and honest uncertainty."""
from pathlib import Path

import numpy as np
import pytest

from uavmosaic.core import simulation as sim
from uavmosaic.core.errors import InputError
from uavmosaic.core.io.raster import DemSampler, open_georaster
from uavmosaic.core.navigation.attitude import attitude_estimates
from uavmosaic.core.navigation.tracking import TrackConfig, track_flight
from uavmosaic.core.simulation.dem import DemError, perturbed_dem
from uavmosaic.core.simulation.reference import ReferenceLook, independent_reference

SHIFT = (2.0, -1.5)  # metres east, north: the reference layer's own georeferencing error
TRUTH_BOUND = 3.5  # m, mean error against the truth (filtered and smoothed): the shift + 1 m
OWN_BOUND = 1.5  # m, mean error in the map's frame
FLIGHT = dict(width=480, height=360, altitude=120.0, waypoints=((-120.0, -80.0), (120.0, -80.0), (120.0, 80.0)),
              frame_spacing_m=20.0, buildings=6, water=False, gcp_targets=0, seed=5, attitude_sigma_deg=1.0)


@pytest.fixture(scope="module")
def case(tmp_path_factory):
    """The flight (XMP tilt off by 1 degree), its independent reference and perturbed DEM."""
    root = tmp_path_factory.mktemp("realistic")
    flight = sim.run_simulation(sim.SimulationConfig(**FLIGHT), root / "flight")
    ref = independent_reference(flight.orthophoto, str(root / "reference.tif"), ReferenceLook(coarsen=2.0,
                                                                                              shift_m=SHIFT))
    dem = perturbed_dem(str(root / "flight" / "truth" / "dsm.tif"), str(root / "dem.tif"),
                        DemError(offset_m=3.0, noise_m=2.0, coarsen=4.0))
    return flight, ref, dem, str(root / "cache")


def _run(case, out, **kw):
    flight, ref, dem, cache = case
    return track_flight(TrackConfig(images_dir=flight.images_dir, output=str(out), camera_file=flight.camera_json,
                                    truth_file=flight.poses_json, dem=dem, reference=ref,
                                    keypoint_budget=3000, cache_dir=cache, **kw))


def test_independent_reference_is_coarser_shifted_and_photometrically_different(case):
    flight, ref, _, _ = case
    with open_georaster(flight.orthophoto) as a, open_georaster(ref) as b:
        assert abs(b.res[0] / a.res[0] - 2.0) < 0.05 and b.crs == a.crs
        assert abs(b.transform.c - a.transform.c - SHIFT[0]) < 1e-6
        assert abs(b.transform.f - a.transform.f - SHIFT[1]) < 1e-6
        src = a.read(1, out_shape=(b.height, b.width)).astype(float)
        out = b.read(1).astype(float)
    ok = (src > 0) & (out > 0)
    assert out[ok].std() < src[ok].std() and abs(out[ok].mean() - src[ok].mean()) > 5.0
    with pytest.raises(InputError, match="coarsen >= 1"):
        ReferenceLook(coarsen=0.5)


def test_perturbed_dem_has_the_offset_and_noise(case):
    flight, _, dem, _ = case
    truth = sim.Truth.load(flight.out_dir)
    xy = np.array([f.centre[:2] for f in truth.frames])
    diff = DemSampler(dem, truth.crs)(*xy.T) - DemSampler(str(Path(flight.out_dir) / "truth" / "dsm.tif"), truth.crs)(*xy.T)
    assert 1.0 < diff.mean() < 5.0 and diff.std() > 0.3


def test_noisy_xmp_tilt_is_shrunk_towards_the_mean():
    class Meta:
        def __init__(self, p, r):
            self.gimbal_pitch, self.gimbal_roll = p - 90.0, r

    rng = np.random.default_rng(0)
    true = rng.normal(0.0, 0.5, (400, 2))
    metas = [Meta(*t) for t in true + rng.normal(0.0, 1.0, true.shape)]
    tilt, left = attitude_estimates(metas, 1.0)
    err_raw = np.hypot(*(np.array([(m.gimbal_pitch + 90.0, m.gimbal_roll) for m in metas]) - true).T).mean()
    err = np.hypot(*(np.array(tilt) - true).T).mean()
    assert err < 0.6 * err_raw and 0.3 < left < 0.6
    exact, left0 = attitude_estimates([Meta(*t) for t in true], 0.0)
    assert np.allclose(exact, true) and left0 == 0.05
    assert attitude_estimates(metas, None)[0][0] == (0.0, 0.0)


def _own_error(frames, shift=SHIFT) -> float:
    """Mean distance (m) of the filtered track to the truth moved by the reference's shift (the map's frame)."""
    return float(np.hypot(frames["x"] - frames["true_x"] - shift[0], frames["y"] - frames["true_y"] - shift[1]).mean())


def test_fixes_bound_the_drift_with_an_independent_reference_and_noisy_attitude(case, tmp_path):
    import geopandas as gpd

    flight = case[0]
    result = _run(case, tmp_path / "real.gpkg")
    filtered, smoothed, vo = result.stats["filtered"], result.stats["smoothed"], result.stats["vo_only"]
    frames = gpd.read_file(result.output, layer="frames")
    own = _own_error(frames)
    print(f"against the truth: filtered {filtered.mean:.2f} m, smoothed {smoothed.mean:.2f} m, VO only {vo.mean:.2f} m;"
          f" in the map's frame {own:.2f} m")
    assert result.fixes >= 0.8 * flight.frames
    # the start's GPS (START_ACCURACY 2 m; the simulator's EXIF GPS is off by 1.5 m + a 1 m bias) is the only measure
    # of the reference's own 2.5 m shift, so against the truth part of it stays: TRUTH_BOUND
    assert filtered.mean < TRUTH_BOUND and smoothed.mean < TRUTH_BOUND and filtered.max < 6.0, (filtered, smoothed)
    assert filtered.mean < 0.6 * vo.mean, (filtered, vo)
    # in the map's frame (the truth moved by the shift): what the tracker adds, OWN_BOUND
    assert own < OWN_BOUND and own < 0.35 * vo.mean, own
    fixed = frames["fix_used"] == 1
    fix_err = np.hypot(frames["fix_x"] - frames["true_x"] - SHIFT[0], frames["fix_y"] - frames["true_y"] - SHIFT[1])
    assert fixed.sum() == result.fixes and fix_err[fixed].mean() < 3.0, fix_err[fixed].mean()
    e = np.stack([frames["x"] - frames["true_x"], frames["y"] - frames["true_y"]], axis=1)
    cov = np.stack([np.stack([frames["cov_xx"], frames["cov_xy"]], 1), np.stack([frames["cov_xy"], frames["cov_yy"]],
                                                                                 1)], 1)
    nees = np.einsum("ni,nij,nj->n", e, np.linalg.inv(cov), e)
    print(f"95 % ellipses hold the truth in {100 * np.mean(nees <= 5.991):.0f} % of frames, "
          f"mean NEES {nees.mean():.2f}")
    assert np.all(np.isclose(np.sqrt(np.linalg.eigvalsh(cov).max(axis=1)), frames["sigma_m"]))
    assert np.mean(nees <= 5.991) >= 0.85 and 0.5 < nees.mean() < 4.0, nees
    # the bound is tight enough to see a track 1.5 m off: moved east by that much, the same output fails it
    moved = _own_error(frames.assign(x=frames["x"] + 1.5))
    print(f"moved 1.5 m east: {moved:.2f} m in the map's frame")
    assert moved > OWN_BOUND, moved
